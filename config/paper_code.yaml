# The paper's published controller as a baseline: CompliantController set up to compute, cycle for cycle, what
# applied-ai-lab/compliant_controllers (joint_task_space) computes (../../shared/reference/prior_art.md §1,
# "Control law as coded"). Same robot as config/frank.yaml (URDF, arms, rotor inertia, torque sign, gravity
# source, K_s) and the same profile names, initial profile and blend, so any scenario runs with it by swapping
# the config path. The deliberate differences from frank.yaml, each what the paper's code does:
#   cycle_order: paper_code           the law at the previous nominal state, then the nominal motor integrated
#                                     with that cycle's unsaturated command, then τ̂f at the updated state
#                                     (ours: integrate with the torque actually applied, then τ̂f and the law)
#   desired_tip_velocity: feedback_jacobian   ẋ* = Jn·q̇* (ours: J(q*)·q̇*)
#   orientation_error: quaternion_vector      e_R = vec(q q*⁻¹) = sin(θ/2)·k, hence the RAW rotational gains
#                                     45 / 25 / 25 and 100 below (frank.yaml: 22.5 / 12.5 / 12.5 and 50 on θ)
#   fixed_period: true                Δt = nominal_period (0.001 s) in the observer, whatever the real period
#   observer.integral_clamp: 0        its clamp e_max stays 0 (a bug), so the integral S never acts
#   flexible_joint_offset: true       τ_q uses q* + K_s⁻¹·g
#   the guards it does not have: torque_rate_limit .inf, max_stiffening_power .inf, min_damping_ratio 0,
#   velocity_limiting false.
# Kept from our side, not the paper's: the torque saturation at the URDF effort limits and the finite check
# (the safety pipeline), gain ramps of ramp_time (its dynamic_reconfigure swaps gains at once), restarts from
# the measured state, continuous joints compared on one branch (its missing unwrap gives kN·m torques).
# Run as published: the scenarios apply none of their controller overrides to it (observer ablations, rate
# limits, reactions) and add no layer of ours; where a scenario measures collisions its detector watches with
# reaction ignore, which changes no command (tests/sim/test_baseline_as_published.cpp).
as_published: true
urdf: ../models/frank.urdf
arms:
  left: {base_link: left_base_link, tip_link: left_tool_frame}
  right: {base_link: right_base_link, tip_link: right_tool_frame}
options:
  rotor_inertia: [0.3, 0.3, 0.3, 0.3, 0.18, 0.18, 0.18]   # the paper's defaults, as frank.yaml
  torque_sensor_sign: -1          # Kinova reports the joint torque with the opposite sign
  torque_rate_limit: .inf         # none in the paper's controller (frank.yaml: 1000 N·m/s)
  gravity_source: controller      # as frank.yaml; the paper's set-up has the driver add it ("driver")
  gravity_at: measured            # g(θ), θ measured
  feedback: nominal               # q_fb = θn
  cycle_order: paper_code
  desired_tip_velocity: feedback_jacobian
  fixed_period: true
  # e_max = 0: S is clamped to 0, τ̂f = B·L·((θ̇n − θ̇) + Lp(θn − θ)). The window is then irrelevant.
  observer: {enabled: true, window: 0.5, integral_clamp: 0}
  flexible_joint_offset: true     # −Kj(θn − q_d − K_s⁻¹g)
  motor_angle_from_torque: false  # it feeds the measured (link) angle θ to the observer
  joint_stiffness: [4000, 4000, 4000, 4000, 3500, 3500, 3500]   # K_s, its defaults (as frank.yaml)
  orientation_error: quaternion_vector
  velocity_feedforward: true
  null_space_projection: false    # it has none
  nominal_period: 0.001           # its hard-coded Δt
  max_period: 0.05
  fault_damping: 2.0
  ramp_time: 0.5
  max_stiffening_power: .inf      # off
  min_damping_ratio: 0            # off
  velocity_limiting: false        # off

# Its observer defaults (JointTaskSpaceParams.cfg). Li = 60 is carried but never acts (integral_clamp 0).
observer_gains:
  L: [75, 75, 75, 75, 40, 40, 40]
  Lp: [20, 20, 20, 20, 15, 15, 15]
  Li: [60, 60, 60, 60, 60, 60, 60]

# Its three profiles, raw: the rotational task gains act on the quaternion vector part (orientation_error above).
profiles:
  combined:
    joint_stiffness: [6.5, 5.6, 5.0, 3.9, 2.9, 1.8, 1.7]
    joint_damping: 1.8
    task_stiffness: [1000, 1000, 650, 45, 25, 25]
    task_damping: [4.6, 4.6, 4.6, 2.0, 2.0, 2.0]
  joint:
    joint_stiffness: [120, 80, 80, 120, 25, 20, 15]
    joint_damping: [8, 6, 6, 8, 3.5, 3.5, 3.0]
    task_stiffness: 0
    task_damping: 0
  task:
    joint_stiffness: 0
    joint_damping: 2.3
    task_stiffness: [330, 340, 450, 100, 100, 100]
    task_damping: [8.2, 8.0, 7.8, 6.8, 6.8, 6.8]
initial_profile: combined
blend: {joint: joint, task: task}
