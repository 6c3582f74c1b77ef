# @package _global_
# Calibrate the plastic herbs against the rig (SPEC 6, issue: calibrate): FP on E1's
# conditions (with vs without protrusions, w = 20..60 mm, 30 g re-formed from the
# 18 x 13.5 x 7 cm box) must give a higher mean with protrusions at every aperture and a
# picked-mass variance about 76 % higher with protrusions (pbtangle/data/rig_calibration.yaml).
# An Optuna TPE search over stiffness, friction and protrusion geometry within plausible
# ranges.  Each evaluation runs all ten conditions with `trials` picks each and returns
# pbtangle.calibration.herbs_fit's loss.  Cost: 10 x trials herb picks per evaluation.
#   python -m pbtangle experiment=calibrate_herbs [trials_scale=0.5] [hydra.sweeper.n_trials=30]
defaults:
  - override /scene: herb_area
  - override /material: plastic_herb
  - override /strategy: fp
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe_parallel   # evaluations run side by side (pbtangle/config.py)

experiment:
  name: calibrate_herbs
  question: which herb stiffness, friction and protrusion geometry reproduce E1's facts?
  calibration:
    target: plastic_herbs_e1
    conditions:
      with_w20: [material=plastic_herb, gripper.aperture=20]
      with_w30: [material=plastic_herb, gripper.aperture=30]
      with_w40: [material=plastic_herb, gripper.aperture=40]
      with_w50: [material=plastic_herb, gripper.aperture=50]
      with_w60: [material=plastic_herb, gripper.aperture=60]
      without_w20: [material=plastic_herb_bare, gripper.aperture=20]
      without_w30: [material=plastic_herb_bare, gripper.aperture=30]
      without_w40: [material=plastic_herb_bare, gripper.aperture=40]
      without_w50: [material=plastic_herb_bare, gripper.aperture=50]
      without_w60: [material=plastic_herb_bare, gripper.aperture=60]

trials: ${scaled:10}
scene:
  reform_box: [180.0, 135.0, 70.0]

hydra:
  mode: MULTIRUN
  callbacks:
    report:
      _target_: pbtangle.calibration.CalibrationCallback
  sweep:
    subdir: ${hydra.job.num}
  sweeper:
    direction: minimize
    study_name: calibrate_herbs
    n_trials: 30
    n_jobs: 2
    sampler:
      # 0 plus an offset from the study's name, plus the evaluations it holds (fresh draws)
      seed: ${continued_seed:0,${hydra.sweeper.storage},${hydra.sweeper.study_name}}
    params:
      material.friction: interval(0.2, 0.6)              # plastic on plastic, HARDWARE.md 0.2-0.6
      material.plate_friction: interval(0.2, 0.6)        # plastic on aluminium, EST
      material.stem_stiffness: interval(10.0, 90.0)      # N mm^2, soft PVC rod of 2.2 mm (EST 30)
      material.protrusion_stiffness: interval(1.0, 15.0) # N mm^2 (EST 5)
      material.protrusion_length: interval(10.0, 20.0)   # mm, mean branchlet length (EST 15)
