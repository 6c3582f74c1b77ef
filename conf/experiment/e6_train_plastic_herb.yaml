# @package _global_
# E6, training picks of plastic_herb (one part of experiment=e6_mass_skill): GI and SnP at w = 20,30,40,50,60 mm.
defaults:
  - override /scene: herb_area
  - override /material: plastic_herb
  - override /strategy: gi

experiment:
  name: e6_mass_skill
  stage: train

trials: ${scaled:20}

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      strategy: gi,snp
      gripper.aperture: 20,30,40,50,60
