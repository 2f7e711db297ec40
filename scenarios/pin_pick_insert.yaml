# The paper's experiment as the paper ran it (Mitchell et al. 2025 on RAMP, issue 20 item 3): the right arm
# picks the pin standing in its fixture with the 2F-85, lifts it out, carries it to the block and inserts it
# there with the RAMP routine (hover 5 mm above where it believes the hole is, step down until the force
# estimated from its joint torques exceeds 4 N, spiral search, insert), then releases it and retracts. Both
# poses come from tags: the planner's estimate of the pin and of the hole is off by N(0, 1 mm) per axis, drawn
# per repetition. Ten repetitions from the same initial state, the pin back in its fixture each time. RMSE of
# commanded vs measured tool position over the paper's 24 s window, from the lift-off. The pin (solid steel,
# 0.170 kg) is a payload the controller's model does not have, as on the real robot.
name: pin_pick_insert
description: right arm picks the pin from its fixture and inserts it (8 mm pin, 8.4 mm hole), tags +-1 mm, 10 repetitions
duration: 34.0            # per repetition [s]: the lift-off comes ~7.5 s in, then the 24 s window
repetitions: 10
log_decimation: 10        # log.csv at 100 Hz (metrics use every 1 kHz cycle)
controller:
  config: config/frank.yaml
  profile: combined
  # Collision detection on, as in pin_insertion.yaml (the Gen3 defaults of collision_detector.hpp); the
  # routine declares its intentional contact (pin_insertion.contact_scale) from the descent to the grasp until
  # the pin is out of the fixture, and from the descent to the hole on. The carry runs with detection armed.
  collision:
    enabled: true
    reaction: stop
    thresholds:
      rest: {joint: [2, 2, 2, 2, 1.5, 1.5, 1.5], force: 6, torque: 2}
      moving: {joint: [3, 3, 3, 3, 2, 2, 2], force: 10, torque: 3}
plant:
  preset: realistic       # the calibrated plant: model mismatch, elastic joints, latency, sensor errors (sim/README.md)
  model: models/frank_pick.xml
  friction_scale: 1.0
  torque_noise_std: 0.02  # N·m, joint torque sensor noise
  seed: 1
initial: {keyframe: home}
arms:
  left: {target: hold}
  right: {target: pin_pick_insert}
pin_pick:
  grasp_depth_mm: 10.0    # the head's top 10 mm below the tool frame: the pads cover 19 of its 24 mm and end
                          # 5 mm above the fixture's top face (5 sigma of the tag's height error)
  pregrasp_mm: 60.0
  lift_mm: 60.0           # the shaft hangs 30 mm in the fixture
  above_hole_mm: 40.0
  retract_mm: 60.0
  # A motion planner's speeds (MoveIt-like scaled moves): 0.15 m/s peak in free space, 0.03 m/s near the parts.
  speed: 0.15
  slow_speed: 0.03
  open_time: 0.5
  grip_time: 1.0          # the driver closes at 0.1 m/s of opening, then squeezes with its 60 N force limit
  release_time: 1.0
  open_mm: 85.0
  # AprilTag pose error at ~0.5 m range: about 1 mm in position (and ~0.5 deg in orientation, which over the
  # 29 mm head is 0.13 mm: below the position error, so not drawn).
  tag_sigma_mm: 1.0
  tag_seed: 11
  # While it holds the pin (0.170 kg, 1.67 N, which the controller's model lacks) the detector's thresholds are
  # widened by half, declared like a contact: at the rest set's 6 N the pin's weight plus a robot's model and
  # sensor error latched false positives on 4 of 20 realistic robots (tool force 6.0-6.3 N, joint 1 2.0 N·m,
  # as the carry came to rest above the hole). A latch there still counts as a false positive.
  holding_contact_scale: 1.5
pin_insertion:
  settle_time: 0.5
  hover_mm: 5.0
  descend_speed_mm_s: 5.0
  force_threshold_n: 4.0
  press_mm: 3.0
  entry_drop_mm: 1.2
  success_depth_mm: 5.0
  insert_depth_mm: 20.0
  hold_time: 1.0
  spiral: {r0_mm: 1.0, growth: 0.05, step_deg: 10, steps: 170, step_time: 0.05}
  contact_scale: inf
metrics: [success_rate, grasp_success_rate, insertion_depth_mm, min_insertion_depth_mm, rmse_cm_x, rmse_cm_y,
          rmse_cm_z, max_contact_force_n, searches]
metric_options: {rmse_window_start: 0.0, rmse_window_length: 24.0}
