# @package _global_
# E5 (SPEC 5): is spreading along the line of entanglement better than spreading at random?
# As E4: random spread vs SnP, both at the GI point, w = 40 mm; 30 picks each.
#   python -m pbtangle experiment=e5_spread_direction [trials_scale=0.25]
defaults:
  - override /scene: herb_area
  - override /material: plastic_herb
  - override /strategy: snp

experiment:
  name: e5_spread_direction
  question: is spreading along the line of entanglement better than spreading at random?

trials: ${scaled:30}
scene:
  reform_box: [185.0, 135.0, 45.0]
gripper:
  aperture: 40.0

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      strategy: random_spread,snp
