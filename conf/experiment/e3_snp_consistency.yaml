# @package _global_
# E3 (SPEC 5): does Spread-and-Pick make picking more consistent than fixed-point picking?
# As E2, FP vs SnP at w = 40 mm, 60 picks per PL per method.  The picked staples go back
# into the box: every pick starts from the job's settled pile, re-packed by vibration.
# With paired=true (default) trial i of FP and of SnP meet the very same pile.
#   python -m pbtangle experiment=e3_snp_consistency [trials_scale=0.25]
defaults:
  - override /scene: staple_box
  - override /material: staples
  - override /strategy: fp

experiment:
  name: e3_snp_consistency
  question: does SnP make picking more consistent than FP?

trials: ${scaled:60}
material:
  pile_mass: 60.0
gripper:
  aperture: 40.0

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      material.protrusion_length: 6,8,10,12
      strategy: fp,snp
