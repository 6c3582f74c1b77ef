# @package _global_
# E6, mass-constrained picks of plastic_herb (one part of experiment=e6_mass_skill): GI vs SnP at
# target masses 8,10,12 g, each with the model fitted on its own training picks.
defaults:
  - override /scene: herb_area
  - override /material: plastic_herb
  - override /strategy: gi

experiment:
  name: e6_mass_skill
  stage: target

trials: ${scaled:20}
skill:
  model: ${models_dir}/e6_plastic_herb_${strategy.name}.json

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      strategy: gi,snp
      target_mass: 8,10,12
