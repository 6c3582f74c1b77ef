# @package _global_
# Every preset, shrunk: one trial per condition, every strategy and material but at most
# two values of the other sweep axes (three apertures for E6's fits), on small piles.  CI
# runs it (tests/test_smoke.py); a quick look before a long run:
#   python -m pbtangle experiment=smoke
experiment:
  name: smoke
  workers: 2  # parts at a time (E6 inherits it): the run then spreads over both cores
  parts:
    - run: e1_protrusions
    - run: e2_protrusion_length
    - run: e3_snp_consistency
    - run: e4_collision_free
    - run: e5_spread_direction
    - run: e6_mass_skill
      sweep_limit: 3  # 3 apertures, one trial each: the 3 training picks a method's fit needs
    - run: e7_transfer
      needs: [e6_wild_rocket_gi, e6_wild_rocket_snp]
  part_overrides:
    - material.pile_mass=1.5
    - scene.vibration_sim_time=0.05
    - robot.lower_speed=0.05   # the pipeline, not a measurement: herb descents at the default 2 cm/s cost ~40 % of CI
    - robot.lift_height=40     # likewise: the herbs' 160 mm lift was 49 of a 77 s herb trial (28 of 52 at 40 mm)
    - sim.grip_solver_iterations=100  # likewise: herbs grip at 300 (conf/sim/herbs.yaml); a 1.5 g pick took 0.43 times as long at 100
trials_scale: 0.01
sweep_limit: 2
models_dir: ${hydra:runtime.output_dir}/models
