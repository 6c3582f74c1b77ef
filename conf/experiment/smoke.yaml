# @package _global_
# Every preset, shrunk: one trial per condition, every strategy and material but at most
# two values of the other sweep axes (three apertures for E6's fits), on small piles.  CI
# runs it (tests/test_smoke.py); a quick look before a long run:
#   python -m pbtangle experiment=smoke
experiment:
  name: smoke
  workers: 2  # parts at a time (E6 inherits it): the run then spreads over both cores
  herb_overrides:  # the herb parts' grip, cheaper still; staples keep theirs (at these, 3 of 6 staple picks overlapped a plate)
    - sim.grip_solver_iterations=50  # herbs grip at 300 iterations in 1/8 ms steps (conf/sim/herbs.yaml); with these two a 1.5 g
    - sim.grip_substeps=4            # GI pick at w = 40 mm took 9 s beside one other job, against 26 s alone at 100 in 1/8 ms
  parts:
    - run: e1_protrusions
      overrides: ${experiment.herb_overrides}
    - run: e2_protrusion_length
    - run: e3_snp_consistency
    - run: e4_collision_free
      overrides: ${experiment.herb_overrides}
    - run: e5_spread_direction
      overrides: ${experiment.herb_overrides}
    - run: e6_mass_skill
      sweep_limit: 1  # one target mass per method; its training keeps 3 apertures (min_sweep), the picks a fit needs
      overrides: ${experiment.herb_overrides}
    - run: e7_transfer
      needs: [e6_wild_rocket_gi, e6_wild_rocket_snp]
      sweep_limit: 1
      overrides: ${experiment.herb_overrides}
  part_overrides:
    - material.pile_mass=1.5
    - scene.vibration_sim_time=0.05
    - robot.lower_speed=0.05   # the pipeline, not a measurement: herb descents at the default 2 cm/s cost ~40 % of CI
    - robot.lift_height=40     # likewise: the herbs' 160 mm lift was 49 of a 77 s herb trial (28 of 52 at 40 mm)
trials_scale: 0.01
sweep_limit: 2
models_dir: ${hydra:runtime.output_dir}/models
