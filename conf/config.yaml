# pbtangle: one job = `trials` picks of one strategy from one material.
# Override anything on the command line, e.g.
#   python -m pbtangle strategy=fp material.protrusion_length=8 gripper.aperture=30 trials=10
defaults:
  - run_schema
  - scene: staple_box
  - robot: sawyer_actobotics
  - sim: default       # before material: a material may pick its own (herbs: conf/sim/herbs.yaml)
  - material: staples
  - strategy: fp
  - camera: d435i
  - _self_
  - experiment: null   # a preset of conf/experiment/ overrides everything above

trials: 1          # a trial on the 60 g pile: ~2-3 min, plus forming the pile once (README: Cost today)
seed: 0
pile_cache: runs/piles
save_maps: false   # true: PNGs of depth, GI and entanglement maps per trial (strategies that look)

gripper:
  aperture: 40.0         # mm, w: opening before closing (0 < w <= 71.12)
  squeeze_force: 13.0    # N, both jaws together; HARDWARE.md EST 10-16 N (HS-422 stall torque)
  full_stroke_time: 0.35 # s; HARDWARE.md EST 0.3-0.4 s

hydra:
  callbacks:
    report:  # a sweep writes its study-style report into its directory when it ends
      _target_: pbtangle.report.ReportCallback
  run:
    dir: runs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: runs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${sweep_subdir:${hydra.job.num},${hydra.job.override_dirname}}  # shortened past 255 bytes
  job:
    config:
      override_dirname:
        exclude_keys: [trials, seed, pile_cache, save_maps, trials_scale, models_dir, experiment, sweep_limit]  # also never report conditions (pbtangle.report)
