# Both arms sweep while the gains switch joint → combined → task → joint, each change ramped over 0.5 s by
# the controller's gain schedule. The torque must never step: at most 1 N·m per 1 ms cycle.
name: mode_blend
description: sweeping motion while switching joint -> combined -> task -> joint
duration: 12.0
controller:
  config: config/frank.yaml
  profile: joint
  # Collision detection on (issue 11), the Gen3 default thresholds: a false positive stops the arm, which
  # spoils the run visibly (its tracking / return metrics) besides counting in false_positives.
  collision:
    enabled: true
    reaction: stop
    # The Gen3 defaults of collision_detector.hpp, spelled out (setup/ refuses a collision block without them)
    thresholds:
      rest: {joint: [2, 2, 2, 2, 1.5, 1.5, 1.5], force: 6, torque: 2}
      moving: {joint: [3, 3, 3, 3, 2, 2, 2], force: 10, torque: 3}
plant:
  preset: realistic       # model mismatch, elastic joints, latency, sensor errors, stiction (sim/README.md)
  model: models/frank.xml
  torque_noise_std: 0.02
initial: {keyframe: home}
arms:
  left:  {target: sine, amplitude: [0.2, 0.15, 0.0, 0.2, 0.0, 0.15, 0.0], frequency: 0.25, fade_in: 1.0}
  right: {target: sine, amplitude: [0.2, 0.15, 0.0, 0.2, 0.0, 0.15, 0.0], frequency: 0.25, fade_in: 1.0}
schedule:
  - {t: 0.0, profile: joint, ramp: 0.0, label: joint}
  - {t: 3.0, profile: combined, ramp: 0.5, label: combined}
  - {t: 6.0, profile: task, ramp: 0.5, label: task}
  - {t: 9.0, profile: joint, ramp: 0.5, label: joint_again}
metrics: [max_torque_step_nm, max_tool_jump_mm, max_tool_error_change_mm, rmse_mm_joint, rmse_mm_combined, rmse_mm_task, rmse_mm_joint_again]
