# @package _global_
# E4 (SPEC 5): is a collision-free (GI) point better than a random one?
# Plastic herbs with protrusions, 30 g, open area 30 x 25 cm, re-formed from the
# 18.5 x 13.5 x 4.5 cm box; random point vs GI point at w = 40 mm; 30 picks each.
#   python -m pbtangle experiment=e4_collision_free [trials_scale=0.25]
defaults:
  - override /scene: herb_area
  - override /material: plastic_herb
  - override /strategy: gi

experiment:
  name: e4_collision_free
  question: is a collision-free point better than a random one?

trials: ${scaled:30}
scene:
  reform_box: [185.0, 135.0, 45.0]
gripper:
  aperture: 40.0

hydra:
  mode: MULTIRUN
  sweeper:
    params:
      strategy: random,gi
