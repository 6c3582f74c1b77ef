hydra:
  run:
    dir: runs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: runs/cal10/s2
    subdir: ${hydra.job.num}
  launcher:
    _target_: hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher
    n_jobs: -1
    backend: null
    prefer: processes
    require: null
    verbose: 0
    timeout: null
    pre_dispatch: 2*n_jobs
    batch_size: auto
    temp_folder: null
    max_nbytes: null
    mmap_mode: r
  sweeper:
    sampler:
      _target_: optuna.samplers.TPESampler
      seed: ${continued_seed:0,${hydra.sweeper.storage},${hydra.sweeper.study_name}}
      consider_prior: true
      prior_weight: 1.0
      consider_magic_clip: true
      consider_endpoints: false
      n_startup_trials: 10
      n_ei_candidates: 24
      multivariate: false
      warn_independent_sampling: true
      constant_liar: true
    _target_: hydra_plugins.hydra_optuna_sweeper.optuna_sweeper.OptunaSweeper
    direction: minimize
    storage: sqlite:///runs/cal10/study.db
    study_name: calibrate_staples_10s
    n_trials: 2
    n_jobs: 2
    max_failure_rate: 0.0
    search_space: null
    params:
      material.friction: interval(0.4, 0.6)
      material.plate_friction: interval(0.3, 0.6)
      material.wire_thickness: interval(0.45, 0.65)
      material.restitution: interval(0.0, 0.3)
      scene.vibration_amplitude: interval(0.05, 0.3)
      sim.contact_erp: interval(0.1, 0.4)
      robot.press_limit: interval(3.0, 25.0)
    custom_search_space: null
  help:
    app_name: ${hydra.job.name}
    header: '${hydra.help.app_name} is powered by Hydra.

      '
    footer: 'Powered by Hydra (https://hydra.cc)

      Use --hydra-help to view Hydra specific help

      '
    template: '${hydra.help.header}

      == Configuration groups ==

      Compose your configuration from those groups (group=option)


      $APP_CONFIG_GROUPS


      == Config ==

      Override anything in the config (foo.bar=value)


      $CONFIG


      ${hydra.help.footer}

      '
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][HYDRA] %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    loggers:
      logging_example:
        level: DEBUG
    disable_existing_loggers: false
  job_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][%(name)s][%(levelname)s] - %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
      file:
        class: logging.FileHandler
        formatter: simple
        filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
    root:
      level: INFO
      handlers:
      - console
      - file
    disable_existing_loggers: false
  env: {}
  mode: MULTIRUN
  searchpath: []
  callbacks:
    report:
      _target_: pbtangle.calibration.CalibrationCallback
  output_subdir: .hydra
  overrides:
    hydra:
    - hydra.sweeper.n_trials=2
    - hydra.sweeper.n_jobs=2
    - hydra/launcher=local_parallel
    - hydra.sweeper.storage=sqlite:///runs/cal10/study.db
    - hydra.sweep.dir=runs/cal10/s2
    task:
    - material.friction=0.44144857562763734
    - material.plate_friction=0.31544016099024896
    - material.wire_thickness=0.5381619687301273
    - material.restitution=0.008962863263570086
    - scene.vibration_amplitude=0.16420830609867776
    - sim.contact_erp=0.2947432142844283
    - robot.press_limit=9.126720218255457
    - experiment=calibrate_staples
    - trials_scale=0.2
  job:
    name: __main__
    chdir: null
    override_dirname: material.friction=0.44144857562763734,material.plate_friction=0.31544016099024896,material.restitution=0.008962863263570086,material.wire_thickness=0.5381619687301273,robot.press_limit=9.126720218255457,scene.vibration_amplitude=0.16420830609867776,sim.contact_erp=0.2947432142844283
    id: __main___1
    num: 1
    config_name: config
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys:
        - trials
        - seed
        - pile_cache
        - save_maps
        - trials_scale
        - models_dir
        - experiment
        - sweep_limit
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /work/cal10b
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: /work/cal10b/conf
      schema: file
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: /work/cal10b/runs/cal10/s2/1
    choices:
      experiment: calibrate_staples
      camera: d435i
      strategy: fp
      material: staples
      sim: default
      robot: sawyer_actobotics
      scene: staple_box
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: default
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: optuna
      hydra/sweeper/sampler: tpe_parallel
      hydra/launcher: local_parallel
      hydra/output: default
  verbose: false
