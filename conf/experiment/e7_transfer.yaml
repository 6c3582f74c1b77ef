# @package _global_
# E7 (SPEC 5): does the picking model transfer to an unseen plant?
# The wild-rocket models of E6 (saved in ${models_dir}), applied unchanged to flat-leaf
# parsley: GI vs SnP at target masses 15 and 20 g, 10 trials each.  Run E6 first.
#   python -m pbtangle experiment=e7_transfer [trials_scale=0.25]
defaults:
  - override /scene: herb_area
  - override /material: parsley
  - override /strategy: gi

experiment:
  name: e7_transfer
  question: does the picking model transfer to an unseen plant?

trials: ${scaled:10}
skill:
  model: ${models_dir}/e6_wild_rocket_${strategy.name}.json

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      strategy: gi,snp
      target_mass: 15,20
