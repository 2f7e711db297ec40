# tests/python: a short scenario for the parity of the Python package with compliant_sim (per-cycle torques
# and metrics): a sine on the left arm, a push on the right forearm, a blend change, sensor noise.
name: python_parity
description: 1.5 s sine (left) and push (right), for tests/python/test_parity.py
duration: 1.5
log_decimation: 1
controller:
  config: config/frank.yaml
  profile: combined
plant:
  model: models/frank.xml
  torque_noise_std: 0.02
  seed: 3
initial: {keyframe: home}
arms:
  left:  {target: sine, amplitude: [0.15, 0.1, 0.1, 0.15, 0.2, 0.2, 0.2], frequency: 1.0, fade_in: 0.3}
  right: {target: hold}
disturbances:
  - {body: right_forearm_link, force: [0, 0, -15], offset: [0, 0, 0], start: 0.4, end: 0.9}
schedule:
  - {t: 0.6, arm: left, blend: 1.0, ramp: 0.3}
metrics: [joint_rmse_rad, tool_rmse_mm]
