# @package _global_
# E2 (SPEC 5): is the protrusion length an informative indicator?
# Staples (crown 12 mm) with legs l = 6, 8, 10, 12 mm, 60 g in the 12.8 x 10.6 x 2 cm box on the
# scale, vibrated before every pick; fixed-point picking at w = 40 mm; 60 picks per PL.
#   python -m pbtangle experiment=e2_protrusion_length [trials_scale=0.25]
defaults:
  - override /scene: staple_box
  - override /material: staples
  - override /strategy: fp

experiment:
  name: e2_protrusion_length
  question: is PL an informative indicator of picked mass?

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
