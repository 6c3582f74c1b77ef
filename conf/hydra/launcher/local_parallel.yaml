# @package hydra.launcher
# Both cores of one machine: Hydra's joblib launcher, one worker process per core.
#   python -m pbtangle -m strategy=fp,snp hydra/launcher=local_parallel
# PyBullet steps on one thread, so a job never uses more than one core; n_jobs=-1 runs
# as many jobs at once as the machine has cores (n_jobs=2 on a 2-core machine).
# Workers are reused from job to job; every trial opens and closes its own BulletClient
# (pbtangle/sim/client.py), so no physics state carries over.
defaults:
  - joblib

n_jobs: -1
prefer: processes
verbose: 0
