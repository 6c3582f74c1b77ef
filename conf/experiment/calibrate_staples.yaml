# @package _global_
# Calibrate the staples against the rig (SPEC 6, issue: calibrate): FP at w = 40 mm from a
# 60 g pile must give each PL's mean within 15 % and s.d. within 20 % of the rig's E2
# table, with the peak at l = 10 mm (pbtangle/data/rig_calibration.yaml).
# An Optuna TPE search over the uncertain parameters, within HARDWARE.md's ranges (EST
# where it gives none).  Each evaluation runs all four PLs with `trials` picks each and
# returns pbtangle.calibration.staples_fit's loss; the sweep writes
# calibration_report/calibration.md when it ends.  The pile is shaken for the rig's full
# 10 s before every pick, not the scene's compressed 0.3 s: searched over 0.1-0.6 s, no
# parameter set of 31 evaluations moved the peak to 10 mm (docs/calibration/second_search),
# and the best of them peaked there once shaken for 10 s (docs/calibration/long_vibration).
# So the duration is the rig's, not a searched value.  Cost: 4 x trials picks per
# evaluation (6-34 core-minutes each at 60 g with 10 s of shaking; about 2 core-hours an
# evaluation at trials_scale=0.2, docs/calibration/third_search), n_jobs evaluations at a
# time: a cluster job (hydra/launcher=slurm with hydra.launcher.timeout_min of 20 min a pick,
# conf/hydra/launcher/slurm.yaml).
#   python -m pbtangle experiment=calibrate_staples [trials_scale=0.5] [hydra.sweeper.n_trials=40]
# To continue a search in a later run, keep the Optuna study in a database and give each run
# its own sweep dir (job numbers restart at 0); the sampler's seed moves on by the study's
# length, so each run draws fresh parameters; the report takes all the dirs:
#   ... hydra.sweeper.storage=sqlite:///runs/calibrate_staples.db hydra.sweep.dir=runs/cal/2
#   python -m pbtangle.calibration runs/cal/1 runs/cal/2 --out docs/calibration/NAME
defaults:
  - override /scene: staple_box
  - override /material: staples
  - override /strategy: fp
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe_parallel   # evaluations run side by side (pbtangle/config.py)

experiment:
  name: calibrate_staples
  question: which staple and contact parameters make FP reproduce the rig's E2 table?
  calibration:
    target: staples_e2   # a section of pbtangle/data/rig_calibration.yaml
    conditions:          # name: the overrides that make the rig's condition
      l6: [material.protrusion_length=6]
      l8: [material.protrusion_length=8]
      l10: [material.protrusion_length=10]
      l12: [material.protrusion_length=12]

trials: ${scaled:15}     # per PL and evaluation: the s.d. is then known within ~19 %
material:
  pile_mass: 60.0
scene:
  vibration_sim_time: ${scene.vibration_time}   # the rig's 10 s, simulated in full
gripper:
  aperture: 40.0

hydra:
  mode: MULTIRUN
  callbacks:
    report:
      _target_: pbtangle.calibration.CalibrationCallback
  sweep:
    subdir: ${hydra.job.num}   # evaluation N in N/, as Optuna numbers it (its sampled floats would make unreadable names)
  sweeper:
    direction: minimize
    study_name: calibrate_staples_10s   # a new study: the search before it (docs/calibration/second_search) drew the duration
    n_trials: 30
    n_jobs: 2                  # evaluations per batch: one per core with a parallel launcher
    sampler:
      # 0 plus an offset from the study's name, plus the evaluations it holds (fresh draws)
      seed: ${continued_seed:0,${hydra.sweeper.storage},${hydra.sweeper.study_name}}
    params:
      material.friction: interval(0.4, 0.6)          # steel on steel, HARDWARE.md μk 0.4-0.6
      material.plate_friction: interval(0.3, 0.6)    # steel on aluminium, EST
      material.wire_thickness: interval(0.45, 0.65)  # mm, HARDWARE.md "about 0.55" (0.75 x 0.55 section)
      material.restitution: interval(0.0, 0.3)       # EST
      scene.vibration_amplitude: interval(0.05, 0.3) # mm, the coin motor's shaking (EST)
      sim.contact_erp: interval(0.1, 0.4)            # contact settings (resting penetration vs bounce)
      robot.press_limit: interval(3.0, 25.0)         # N the sprung mount presses the plates down with (EST; the arm
                                                     # is commanded to "tips just touch the floor", SPEC 4.1): the
                                                     # parameter that moves the picked mass most (docs/calibration/press_limit)
