# @package hydra.launcher
# A Slurm cluster through submitit: every job of a sweep becomes one task of a Slurm job array.
#   python -m pbtangle -m material.protrusion_length=6,8,10,12 hydra/launcher=slurm hydra.launcher.partition=<yours>
# Needs a file system shared by the login and compute nodes (the sweep dir, the pile cache
# and the installed package) and the same Python environment on the compute nodes.
defaults:
  - submitit_slurm

# PyBullet is single-threaded: one core per job, and as many jobs as the array allows.
cpus_per_task: 1
tasks_per_node: 1
nodes: 1
# GB per job. A job on a 1.5 g pile peaks at ~200 MB RSS and one on a 30 g staple pile at
# ~315 MB; 2 GB is meant as ample headroom. Raise it if Slurm reports OOM.
mem_gb: 2
# Minutes per job: the pile's pour plus all `trials` picks. A 60 g staple trial takes
# 1-5 min on one core (median 2.3), and a 30 g plastic-herb trial 2.3-2.4 h (its pile 11-13 min,
# its pick 95-124 min; README "Cost today"), so 60 fits a dozen staple trials; for herbs give
# each trial 150 min, e.g. trials=5 -> hydra.launcher.timeout_min=750. With the rig's 10 s of
# shaking before every pick (experiment=calibrate_staples) a 60 g staple trial takes 6-17 min
# (docs/calibration/third_search), and one evaluation runs 4 x trials of them in one job: give it
# 20 min a pick, e.g. trials_scale=0.2 (12 picks) -> hydra.launcher.timeout_min=240.
timeout_min: 60
# Jobs of the array running at once.
array_parallelism: 64
# Your cluster's partition (also qos/account if it needs them), given on the command line:
# hydra.launcher.partition=cpu hydra.launcher.account=myproject
partition: null
# submitit's logs and pickles of each job, under the sweep dir.
submitit_folder: ${hydra.sweep.dir}/.submitit/%j
# Timed-out jobs are not resubmitted automatically; rerun the sweep with the same
# hydra.sweep.dir and every job resumes after its finished trials.
max_num_timeout: 0
