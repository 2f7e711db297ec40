# 20 N on the left forearm (near joint 4) while the tool target stays fixed: with the "combined" profile the
# task spring holds the hand, the soft joint springs let the elbow swing in the null space, and the arm
# returns to its configuration once released.
name: elbow_push
description: 20 N at the left forearm, tool target fixed
duration: 8.0
controller:
  config: config/frank.yaml
  profile: combined
plant:
  model: models/frank.xml
  torque_noise_std: 0.02
initial: {keyframe: home}
arms:
  left: {target: hold}
  right: {target: hold}
disturbances:
  # Applied 0.1 m down the forearm from joint 4, pushing the elbow down along its swivel direction: the
  # direction the elbow point moves for a joint motion in the null space of the tool Jacobian at the home
  # pose, (0.21, 0.105, 0.972) in the world (computed off-line with mj_jac + SVD). A push across that
  # direction cannot be absorbed by a 7-joint arm without moving the hand, whatever the gains.
  - {body: left_forearm_link, force: [-4.19, -2.11, -19.44], offset: [0, -0.1, 0], start: 1.0, end: 3.0}
metrics: [tool_peak_deviation_mm, elbow_peak_displacement_mm, joint_return_error_rad]
metric_options: {return_delay: 4.0}
