# @package _global_
# E6, mass-constrained picks of wild_rocket (one part of experiment=e6_mass_skill): GI vs SnP at
# target masses 15,20 g, each with the model fitted on its own training picks.
defaults:
  - override /scene: herb_area
  - override /material: wild_rocket
  - override /strategy: gi

experiment:
  name: e6_mass_skill
  stage: target

trials: ${scaled:10}
skill:
  model: ${models_dir}/e6_wild_rocket_${strategy.name}.json

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      strategy: gi,snp
      target_mass: 15,20
