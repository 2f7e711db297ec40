# A person pushes Frank's left hand with 30 N for 3 s; the right arm mirrors the left tool's motion through
# the platform's mid-plane (y = 0), as a teleoperation-style follower. The left arm holds a fixed target with
# the paper's "combined" profile: it should give way like a spring (deflection ≈ F / K_x), not like a wall,
# and come back when released.
name: human_push
description: 30 N on the left tool for 3 s, right arm mirrors the left tool
duration: 7.0
controller:
  config: config/frank.yaml
  profile: combined
plant:
  preset: realistic       # model mismatch, elastic joints, latency, sensor errors, stiction (sim/README.md)
  model: models/frank.xml
  torque_noise_std: 0.02
initial: {keyframe: home}
arms:
  left: {target: hold}
  right: {target: mirror, of: left}
disturbances:
  # world −x: towards the platform (horizontal, so gravity plays no part in the deflection)
  - {body: left_tool_frame, force: [-30, 0, 0], start: 1.0, end: 4.0}
metrics: [left_peak_deflection_mm, expected_deflection_mm, left_return_error_mm, left_static_error_mm, right_follow_rmse_mm]
metric_options: {return_delay: 2.0}
