# pin_insertion on the realistic plant (sim/README.md "The realistic plant": model mismatch, elastic joints,
# one cycle of latency, jitter, lost cycles, torque-sensor offsets and drift, encoder counts, stiction, load-
# dependent and per-joint friction). The controller feeds its observer the motor angle the torque sensor
# implies (motor_angle_from_torque, with the K_s^-1 g offset): with the shipped link angle the observer rings
# the joint springs (3.9 N·m RMS above 10 Hz, contact force up to 260 N over 3 seeds). Many robots:
#   compliant_sim run scenarios/pin_insertion_realistic.yaml --seeds N --out DIR
# (3 seeds: 10/10 each, RMSE 0.092 / 0.076 / 0.141 cm mean, 0.147 / 0.088 / 0.189 worst, <= 31 N).
name: pin_insertion_realistic
description: pin_insertion on the realistic plant, observer on the motor angle from the torque sensor
duration: 16.0            # per repetition [s]
repetitions: 10
log_decimation: 10        # log.csv at 100 Hz (metrics use every 1 kHz cycle)
controller:
  config: config/frank.yaml
  profile: combined
  motor_angle_from_torque: true
plant:
  preset: realistic
  model: models/frank.xml
  friction_scale: 1.0
  torque_noise_std: 0.02  # N·m, joint torque sensor noise
  seed: 1
initial: {keyframe: home}
arms:
  left: {target: hold}
  right: {target: pin_insertion}
pin_insertion:
  approach_time: 2.0
  settle_time: 0.5
  hover_mm: 5.0
  descend_speed_mm_s: 5.0
  force_threshold_n: 4.0
  press_mm: 3.0           # while searching, z* sits 3 mm below the contact height (about 2 N on the block)
  entry_drop_mm: 2.0
  success_depth_mm: 5.0
  insert_depth_mm: 20.0
  hold_time: 1.0
  # RAMP's spiral r = 5 mm·e^(0.02θ) starts 5 mm off centre and grows to only 5.9 mm over its 120 steps, so
  # it circles a hole that is closer than 5 mm without passing over it. Here r = 1 mm·e^(0.05θ): the chamfer
  # catches the pin within ~1.75 mm of the hole axis, and at the outer radius (4.4 mm after 170 steps of 10°)
  # the turns are 1.7 mm apart, so no hole within 4 mm of the estimate is stepped over.
  spiral: {r0_mm: 1.0, growth: 0.05, step_deg: 10, steps: 170, step_time: 0.05}
  hole_error_mm: 1.0
  hole_seed: 7
metrics: [success_rate, insertion_depth_mm, min_insertion_depth_mm, rmse_cm_x, rmse_cm_y, rmse_cm_z,
          max_contact_force_n, searches]
metric_options: {rmse_window_start: 0.0, rmse_window_length: 24.0}
