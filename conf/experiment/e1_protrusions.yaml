# @package _global_
# E1 (SPEC 5): do protrusions cause entanglement?
# Plastic herbs with vs without protrusions, 30 g on the open 30 x 25 cm area, re-formed
# from the 18 x 13.5 x 7 cm box before every pick; FP at w = 20..60 mm; 30 picks per cell.
#   python -m pbtangle experiment=e1_protrusions [trials_scale=0.25]
defaults:
  - override /scene: herb_area
  - override /material: plastic_herb
  - override /strategy: fp

experiment:
  name: e1_protrusions
  question: do protrusions cause entanglement?

trials: ${scaled:30}
scene:
  reform_box: [180.0, 135.0, 70.0]

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      material: plastic_herb,plastic_herb_bare
      gripper.aperture: 20,30,40,50,60
