trials: ${scaled:15}
seed: 0
pile_cache: runs/piles
gripper:
  aperture: 40.0
  squeeze_force: 13.0
  full_stroke_time: 0.35
sim:
  time_step: 0.001
  solver_iterations: 50
  contact_erp: 0.2947432142844283
  contact_breaking_threshold: 0.001
  settle_speed: 0.005
  settle_max_time: 3.0
  blowup_speed: 5.0
  grip_substeps: 8
  grip_solver_iterations: 100
  grip_contact_erp: 0.8
  grip_split_impulse: true
  grip_erp_ramp: 0.0
  grip_refine_descent: true
  rest_margin: 5.0
  wake_travel: 0.5
  wake_check_time: 0.0005
  rest_after: 0.02
  wake_force: 0.02
scene:
  name: staple_box
  kind: box
  table_height: 0.75
  centre_x: 0.65
  centre_y: 0.0
  box_inner:
  - 128.0
  - 106.0
  - 20.0
  box_wall: 3.0
  box_mass: 0.25
  scale_platform:
  - 180.0
  - 180.0
  - 30.0
  vibration_time: 10.0
  vibration_sim_time: ${scene.vibration_time}
  vibration_frequency: 50.0
  vibration_amplitude: 0.16420830609867776
  scale_capacity: 10000.0
  scale_error: 0.0005
  scale_noise: 0.15
  scale_resolution: 0.2
  area:
  - 300.0
  - 250.0
  area_board: 5.0
  reform_box: null
  reform_tip_angle: 135.0
  reform_tip_speed: 90.0
  reform_hold: 1.0
  reform_clearance: 10.0
robot:
  name: sawyer_actobotics
  base:
  - 0.0
  - 0.0
  - 0.0
  neutral:
  - 0.0
  - -1.18
  - 0.0
  - 2.18
  - 0.0
  - 0.57
  - 3.3161
  approach_clearance: 3.0
  approach_above_material: false
  lower_speed: 0.02
  lift_speed: 0.2
  max_acceleration: 1.0
  lift_height: 40.0
  tip_clearance: 0.1
  press_limit: 9.126720218255457
  hold_time: 0.1
material:
  _target_: pbtangle.materials.staples.StapleMaterial
  name: staples
  protrusion_length: 10.0
  crown: 12.0
  wire_width: 0.75
  wire_thickness: 0.5381619687301273
  density: 7850.0
  pile_mass: 60.0
  friction: 0.44144857562763734
  plate_friction: 0.31544016099024896
  restitution: 0.008962863263570086
  bulk_packing: 0.1
strategy:
  _target_: pbtangle.strategies.FixedPoint
  name: fp
  yaw_deg: 90.0
camera:
  _target_: pbtangle.sim.camera.CameraSpec
  width: 424
  height: 240
  hfov_deg: 87.0
  near: 0.1
  far: 2.0
  noise: true
  subpixel: 0.08
  baseline: 0.05
  min_height: 0.2
experiment:
  name: calibrate_staples
  question: which staple and contact parameters make FP reproduce the rig's E2 table?
  calibration:
    target: staples_e2
    conditions:
      l6:
      - material.protrusion_length=6
      l8:
      - material.protrusion_length=8
      l10:
      - material.protrusion_length=10
      l12:
      - material.protrusion_length=12
save_maps: false
trials_scale: 0.2
paired: true
target_mass: null
skill:
  kind: linear
  model: null
models_dir: runs/models
sweep_limit: null
