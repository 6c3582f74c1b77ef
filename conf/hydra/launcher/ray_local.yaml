# @package hydra.launcher
# Ray: the jobs of a sweep become Ray tasks. Needs `pip install '.[ray]'`
# (or `pip install hydra-ray-launcher`).
#   python -m pbtangle -m strategy=fp,snp hydra/launcher=ray_local
# By default ray.init() starts a local Ray instance using every core; point it at a running
# cluster with hydra.launcher.ray.init.address=auto (on a cluster node) or
# hydra.launcher.ray.init.address=ray://<head>:10001.
# (Not named ray.yaml: that name would hide the plugin's own `ray` config it extends.)
defaults:
  - ray

ray:
  init:
    address: null       # null: start a local Ray; "auto": join the cluster this node belongs to
    num_cpus: null      # null: all cores; set it to cap how many jobs run at once locally
  remote:
    num_cpus: 1         # PyBullet is single-threaded: one core per job
