# Robot and scene data for tools/generate_models.py: every number of models/ comes from here.
#
# Units: m, rad, kg, kg m^2, N m, s (a table's `unit` says otherwise). Angles may be written as
# pi, -pi, pi/2, -pi/2 ... (exact double precision); rpy is URDF fixed-axis roll-pitch-yaw.
#
# Provenance: every table carries `source` (a row may override it). The loader refuses a number that has
# no source above it. A source is one of
#   "gen3_parameters.md §N [TAG]"  the project fact sheet (tags = its section 9: [RK] Kinova's ros_kortex
#                                  URDF, [RK2] ros2_kortex, [CC] compliant_controllers, [DO] dynamics_observer,
#                                  [CU] curobo frank.urdf, [RB] ridgeback.urdf.xacro, [MM] mujoco_menagerie,
#                                  [MCK] mc_kinova, [EG] gen3_compliant_controllers)
#   "derived: how"                 computed from cited numbers
#   "chosen: why"                  a modelling choice of this project, not a measurement

gen3:
  joints:
    source: "gen3_parameters.md §1.1 [RK] = [RK2] = [CC]; rpy noise terms (1e-16 and below) dropped and roll
      written as exact pi or +-pi/2 (chosen: the sources' 3.1416 / 1.5708 are roundings of these)"
    # limit: symmetric lower/upper of a revolute joint; null = continuous. class: actuator class below.
    rows:
      - {name: joint_1, parent: base_link, child: shoulder_link, xyz: [0.0, 0.0, 0.15643], rpy: [pi, 0.0, 0.0], limit: null, class: large}
      - {name: joint_2, parent: shoulder_link, child: half_arm_1_link, xyz: [0.0, 0.005375, -0.12838], rpy: [pi/2, 0.0, 0.0], limit: 2.24, class: large}
      - {name: joint_3, parent: half_arm_1_link, child: half_arm_2_link, xyz: [0.0, -0.21038, -0.006375], rpy: [-pi/2, 0.0, 0.0], limit: null, class: large}
      - {name: joint_4, parent: half_arm_2_link, child: forearm_link, xyz: [0.0, 0.006375, -0.21038], rpy: [pi/2, 0.0, 0.0], limit: 2.57, class: large}
      - {name: joint_5, parent: forearm_link, child: spherical_wrist_1_link, xyz: [0.0, -0.20843, -0.006375], rpy: [-pi/2, 0.0, 0.0], limit: null, class: small}
      - {name: joint_6, parent: spherical_wrist_1_link, child: spherical_wrist_2_link, xyz: [0.0, 0.00017505, -0.10593], rpy: [pi/2, 0.0, 0.0], limit: 2.09, class: small}
      - {name: joint_7, parent: spherical_wrist_2_link, child: bracelet_link, xyz: [0.0, -0.10593, -0.00017505], rpy: [-pi/2, 0.0, 0.0], limit: null, class: small}
  end_effector_joint:
    source: "gen3_parameters.md §1.1 [RK] (z written -0.0615250000000001 there; roll pi as above)"
    name: end_effector_joint
    parent: bracelet_link
    child: end_effector_link
    xyz: [0.0, 0.0, -0.061525]
    rpy: [pi, 0.0, 0.0]

  actuator_classes:
    source: "gen3_parameters.md §1.1, §3.1 [RK]: large = J1-J4, small = J5-J7"
    large:
      effort: 39.0                  # N m
      velocity: 1.3963              # rad/s (80 deg/s)
      armature: 0.40                # kg m^2, source below
      joint_stiffness: 4000.0       # N m/rad, source below
    small:
      effort: 9.0
      velocity: 1.2218              # 70 deg/s
      armature: 0.22
      joint_stiffness: 3500.0
    armature_source: "derived: reflected rotor inertia Ir*N^2 = 0.40e-4 / 0.22e-4 kg m^2 x 100^2 [MCK]
      (gen3_parameters.md §3.1)"
    joint_stiffness_source: "gen3_parameters.md §3.1 [CC]/[EG] flexible-joint controller defaults ('not a measured
      value'); chosen: Kinova publishes no joint stiffness, so the plant matches what the controller assumes"

  inertials:
    source: "gen3_parameters.md §2 [RK] = [RK2] = [CC]; bracelet_link with the vision module (as [CC] uses)"
    # link: [mass, [com x, y, z], [ixx, ixy, ixz, iyy, iyz, izz]] in the link frame, inertia about the COM
    base_link: [1.697, [-0.000648, -0.000166, 0.084487], [0.004622, 9.0e-06, 6.0e-05, 0.004495, 9.0e-06, 0.002079]]
    shoulder_link: [1.3773, [-2.3e-05, -0.010364, -0.07336], [0.00457, 1.0e-06, 2.0e-06, 0.004831, 0.000448, 0.001409]]
    half_arm_1_link: [1.1636, [-4.4e-05, -0.09958, -0.013278], [0.011088, 5.0e-06, 0.0, 0.001072, -0.000691, 0.011255]]
    half_arm_2_link: [1.1636, [-4.4e-05, -0.006641, -0.117892], [0.010932, 0.0, -7.0e-06, 0.011127, 0.000606, 0.001043]]
    forearm_link: [0.9302, [-1.8e-05, -0.075478, -0.015006], [0.008147, -1.0e-06, 0.0, 0.000631, -0.0005, 0.008316]]
    spherical_wrist_1_link: [0.6781, [1.0e-06, -0.009432, -0.063883], [0.001596, 0.0, 0.0, 0.001607, 0.000256, 0.000399]]
    spherical_wrist_2_link: [0.6781, [1.0e-06, -0.045483, -0.00965], [0.001641, 0.0, 0.0, 0.00041, -0.000278, 0.001641]]
    bracelet_link: [0.5, [0.000281, 0.011402, -0.029798], [0.000587, 3.0e-06, 3.0e-06, 0.000369, -0.000118, 0.000609]]

  link_shapes:
    source: "chosen: primitive cylinders sized by eye, for looks only; each runs from the link origin to the next
      joint origin (bracelet: to end_effector_link)"
    # link: [radius, material]
    base_link: [0.046, dark]
    shoulder_link: [0.046, arm]
    half_arm_1_link: [0.045, arm]
    half_arm_2_link: [0.045, arm]
    forearm_link: [0.040, arm]
    spherical_wrist_1_link: [0.036, arm]
    spherical_wrist_2_link: [0.036, arm]
    bracelet_link: [0.040, dark]

  kinova_home:
    source: "gen3_parameters.md §1.3 [MM] = [MCK] (0, 15, 180, -130, 0, 55, 90 deg); the self-test's pose and the
      home keyframe of models/gen3.xml"
    q: [0.0, 0.26179939, 3.14159265, -2.26892803, 0.0, 0.95993109, 1.57079633]

gripper:
  # Robotiq 2F-85, rigid (no finger joints), in its own base frame: z out of the flange, fingers along y.
  mount:
    source: "gen3_parameters.md §6.1 [CC]/[CU] gripper_base_joint; 1.57 kept as written there, not pi/2"
    rpy: [0.0, 0.0, 1.57]
  tool_offset:
    source: "gen3_parameters.md §1.1, §6.1 [RK][CC]: tool_frame 0.120 m along end_effector_link z"
    value: 0.120
  inertial:
    source: "gen3_parameters.md §6.2 [MM] 2f85: total mass 0.900 kg with the COM and principal inertia of the
      0.777 kg base, unrotated (chosen: an approximation; the Kortex URDF's 0.364 kg is too low)"
    mass: 0.9
    com: [0.0, -2.70394e-05, 0.0354675]
    inertia: [0.000260285, 0.0, 0.0, 0.000225381, 0.0, 0.000152708]   # ixx ixy ixz iyy iyz izz
  pad:
    source: "gen3_parameters.md §6.2 [RK]/[CC]: pad box 22 x 6.35 x 37.5 mm (half sizes), pad centre 0.13032 m
      along the gripper z (derived there)"
    half: [0.011, 0.003175, 0.01875]
    z: 0.13032
  grip_half_width:
    source: "chosen: fingers frozen closed on the 29 mm pin head (half of it)"
    value: 0.0145
  boxes:
    source: "chosen: housing and finger boxes sized by eye (half sizes, centre)"
    housing: [[0.0325, 0.0425, 0.0325], [0.0, 0.0, 0.0325]]
    finger_a: [[0.011, 0.006, 0.0233], [0.0, 0.026, 0.0883]]
    finger_b: [[0.011, 0.006, 0.0233], [0.0, -0.026, 0.0883]]

frank:
  deck_height:
    source: "gen3_parameters.md §5.2, §5.3 [RB] mid_mount deck_height"
    value: 0.28
  lift:
    source: "gen3_parameters.md §5.2 [CU] ewellix_lift_top_joint origin and placeholder masses (I = 0.1 * 1,
      0.02 * 1); chosen: the prismatic lift is locked at q_lift = 0 (a fixed joint)"
    height: 0.52
    base_mass: 20.0
    base_inertia: 0.1
    top_mass: 2.0
    top_inertia: 0.02
  lift_column:
    source: "chosen: a 0.14 x 0.14 m box as tall as the lift, the footprint of the mount box"
    width: 0.14
  mount_box:
    source: "gen3_parameters.md §5.2 [CU] dual_gen3_base_link collision box (full sizes, centre)"
    size: [0.14, 0.14, 0.256]
    centre: [0.0, 0.0, 0.128]
  mounts:
    source: "gen3_parameters.md §5.1 [CC] (right) / [DO] (left), both = [CU]; roll exactly +-pi/2 as in §1.1"
    right_: {xyz: [0.0, -0.0264, 0.1914], rpy: [pi/2, 0.0, 0.0]}
    left_: {xyz: [0.0, 0.0264, 0.1914], rpy: [-pi/2, 0.0, 0.0]}
  chassis:
    source: "gen3_parameters.md §5.3 [RB] chassis size; inertial [RB] = [CU] (inertial frame rpy pi/2 0 pi/2)"
    size: [0.960, 0.793, 0.216]
    mass: 165.304
    com: [0.012, 0.002, 0.067]
    com_rpy: [pi/2, 0.0, pi/2]
    inertia: [4.4744, 0.03098, 0.003647, 7.1624, 0.1228, 4.6155]   # ixx ixy ixz iyy iyz izz
  wheels:
    source: "gen3_parameters.md §5.2, §5.3 [RB]: radius, width, rocker offset x, y = 0.472/2 + 0.079/2 (derived),
      axle 0.05 above base_link"
    radius: 0.0759
    width: 0.079
    x: 0.319
    y: 0.2755
    axle_z: 0.05

materials:
  source: "chosen: display colours (rgba) of the primitive shapes"
  arm: [0.75, 0.75, 0.78, 1.0]
  dark: [0.15, 0.15, 0.17, 1.0]
  gripper: [0.1, 0.1, 0.1, 1.0]
  platform: [0.25, 0.25, 0.28, 1.0]
  lift: [0.6, 0.6, 0.62, 1.0]
  wheel: [0.05, 0.05, 0.05, 1.0]

plant:
  # The MuJoCo plant (frank.xml, frank_flexible.xml).
  timestep:
    source: "chosen: rigid 1 ms = 1 substep per 1 kHz cycle (the contact's 2 ms time constant is still >= 2 dt);
      flexible 0.5 ms = 2 substeps, the wrist spring mode (~2000 rad/s) needs omega * dt < 2"
    rigid: 0.001
    flexible: 0.0005
  gravity:
    source: "chosen: standard gravity, -z of base_link, in the MJCF and in the generator's own gravity"
    value: 9.81
  spring_damping_ratio:
    source: "chosen: 2 % of critical damping of the rotor against a locked link, light structural damping
      (D_s = 2 * ratio * sqrt(K_s * armature), rounded to 4 decimals); not a measurement"
    value: 0.02
  rotor_body:
    source: "chosen: massless rotor bodies; MuJoCo refuses a zero mass on a moving body"
    mass: 1.0e-09
    inertia: 1.0e-12

scene:
  # The pin-in-hole task of the MuJoCo plant: made up for this project, not from any source.
  pin:
    source: "chosen: pin held by the right gripper; frame = top face of the head, at body_z along the gripper z
      (tool_frame is at 0.120); 29 x 29 x 24 mm head, shaft r 4.0 mm and 30.2 mm long below the head, the last
      3 mm a chamfer to r 2.45 mm (a 32-sided cone frustum); the capsule shaft ends capsule_clear above the
      chamfer start (its r 4 mm lower cap then lies in the tip mesh: needs >= 1.84 mm)"
    body_z: 0.126
    head_half: [0.0145, 0.0145, 0.012]
    radius: 0.004
    shaft_length: 0.0302
    chamfer_length: 0.003
    tip_radius: 0.00245
    chamfer_sides: 32
    capsule_clear: 0.002
  hole:
    source: "chosen: block 40 x 40 x 33 mm, through hole r 4.2 mm (0.2 mm radial clearance) made of 4 outline
      boxes around a 16 x 16 mm core and a ring of 12 boxes tangent to the hole circle, spanning r 4.2 .. 11.6 mm;
      ring boxes 5 % wider than the polygon side so neighbours overlap"
    radius: 0.0042
    depth: 0.033
    block_half: 0.020
    ring_boxes: 12
    ring_outer: 0.0116
    core_half: 0.008
    ring_width_margin: 1.05
  table:
    source: "chosen: table top at z 0.50 in base_link (0.526 m above the floor), in front of and to the right of
      Frank; legs 40 x 40 mm, 30 mm in from the corners; the hole top sits on the table, 0.684 m from the right
      arm's base"
    top_z: 0.50
    centre_xy: [0.40, -0.62]
    half: [0.30, 0.28, 0.015]
    leg_half: 0.02
    leg_inset: 0.03
    hole_xy: [0.32, -0.42]
  hover:
    source: "chosen: home keyframe puts the pin tip 3 cm above hole_top, pin pointing down"
    value: 0.03
  contact:
    source: "chosen: pin/hole friction 0.3 and a hard contact (solref 2 ms = 2 dt of the rigid plant, critically
      damped; solimp 0.99..0.999 within 0.5 mm); table, floor, grippers friction 0.6 with MuJoCo's default
      solref / solimp. Friction is 'slide torsion rolling'"
    pinhole: {friction: [0.3, 0.005, 0.0001], solref: [0.002, 1], solimp: [0.99, 0.999, 0.0005, 0.5, 2]}
    env: {friction: [0.6, 0.005, 0.0001], solref: [0.02, 1], solimp: [0.9, 0.95, 0.001, 0.5, 2]}
  obstacle:
    source: "derived: a person's forearm held in the right tool's path (models/frank_collision.xml only).
      mass 2 kg: the effective mass of the lower arm in the ISO/TS 15066 body model (Table A.3, as cited by
      Behrens et al. 2022 and the cobot-safety literature); the lower arm's own spring constant there is
      40 N/mm (Table A.2); padded (foam over it, as in collision-testing set-ups) about ten times softer, a few
      kN/m, twice: the padding is the contact (solref 16 ms, critically damped: MuJoCo's contact stiffness is
      1/(0.016 s)^2 = 3.9e3 1/s^2 times the contact's reduced mass, 1-1.5 kg here, so 4-6 kN/m) in series with
      the person holding the forearm, 4 kN/m on the slide joint, damping ratio 0.3 of the 2 kg / 4 kN/m
      oscillator (c = 2 * 0.3 * sqrt(k m) = 53.7 N s/m). A capsule r 40 mm (a forearm
      with its padding), 0.30 m long, horizontal along world y; it slides along world x (the tool's travel);
      its body frame is where it stands in the path; a scenario parks it away and moves it in (body_pos)"
    pos: [0.48, -0.42, 0.62]
    radius: 0.04
    half_length: 0.15
    mass: 2.0
    stiffness: 4000.0
    damping: 53.7
    solref: [0.016, 1]
    solimp: [0.95, 0.99, 0.001, 0.5, 2]
    friction: [0.5, 0.005, 0.0001]
  cameras:
    source: "chosen: viewpoints for the renders; pos and look-at target in the parent frame (overview: world,
      insertion: hole_block), vertical field of view in degrees"
    overview: {pos: [2.4, -0.9, 1.7], target: [0.15, -0.1, 0.75], fovy: 50}
    insertion: {pos: [0.22, 0.05, 0.07], target: [0.0, 0.0, 0.02], fovy: 30}

gen3_plant:
  # models/gen3.xml: one Gen3 with its rigid 2F-85 on a fixed base, no task objects (made up for this project).
  floor:
    source: "chosen: base_link (the bottom face of the arm's base) bolted to the floor at the world origin"
    z: 0.0
  cameras:
    source: "chosen: a render viewpoint in front of and to the right of the arm, looking at the workspace at
      the Kinova home pose; pos and look-at target in the world frame, vertical field of view in degrees"
    overview: {pos: [1.5, -1.1, 1.0], target: [0.25, 0.0, 0.45], fovy: 50}

keyframe:
  # Damped least-squares IK for the MJCF "home" keyframe.
  source: "chosen: deterministic random restarts (fixed seed) over tool yaws k*pi/4; the pose with the best
    score wins (joint-limit margin of J2/J4/J6 and wrist-singularity distance, minus weight x |continuous joint
    angles|, plus a bonus for the elbow outboard of the wrist by more than outboard_min)"
  seed: 20240601
  restarts: 40
  yaw_steps: [-3, -2, -1, 0, 1, 2, 3, 4]   # yaw = k * pi/4
  iterations: 300
  damping: 1.0e-06              # added to J J^T
  max_step: 0.3                 # rad, largest joint change per iteration
  tolerance: 1.0e-13            # m and rad
  continuous_weight: 0.02
  outboard_bonus: 0.3
  outboard_min: 0.1             # m
  decimals: 12                  # rad, rounding of the written angles (see keyframe.py)

pick:
  # models/frank_pick.xml: the pin picked from a fixture by the right 2F-85 (pick.py; made up for this project).
  pin_material:
    source: "chosen: the pin is solid steel (7850 kg/m^3); its mass follows from the volume of head, shaft and
      chamfer: 0.170 kg (the 29 x 29 x 24 mm head alone is 0.158 kg)"
    density: 7850.0
  fingers:
    source: "chosen: Robotiq 2F-85 (gen3_parameters.md §6: 85 mm stroke, 20-235 N grip force): half_stroke = 85 mm / 2;
      grip force 60 N per pad (a low-to-middle driver setting: with pad friction 1.0 the two pads hold 120 N
      along the pin, several times the largest insertion force, and its 1.7 N weight many times over); kp so
      that the closed target 14.5 mm inside the head's face asks for 290 N, i.e. the force limit acts, not the
      spring; each finger the mass of one 2F-85 finger linkage, 0.0612 kg (gen3_parameters.md §6.2 [MM], the
      realistic plant's distributed gripper), damping critical for kp on it (2 sqrt(kp m) = 70 N s/m)"
    half_stroke: 0.0425
    grip_force: 60.0
    kp: 20000.0
    damping: 70.0
    mass: 0.0612
    inertia: 1.0e-05
  impratio:
    source: "chosen: MuJoCo's ratio of frictional to normal constraint impedance in frank_pick.xml (frank.xml keeps
      MuJoCo's 1): with 1 the pin crept 3 mm up through the pads while the insertion pressed it on the block
      for 10 s at ~20 N, against 120 N of static friction; 10 (MuJoCo's documented remedy for slip in grasps
      with elliptic cones) keeps the grasp still"
    value: 10
  grip_contact:
    source: "chosen: pads on the steel head: friction 1.0 (rubber pad on steel) and the pin/hole contact's hard
      solref / solimp (2 ms, 0.99..0.999 within 0.5 mm)"
    friction: [1.0, 0.005, 0.0001]
    solref: [0.002, 1]
    solimp: [0.99, 0.999, 0.0005, 0.5, 2]
  finger_coupling:
    source: "chosen: the equality of the two finger slides (the 2F-85's linkage), hard: 2 ms (2 dt), impedance
      0.99..0.9999 within 0.5 mm; MuJoCo's default (20 ms, 0.9..0.95) let one pad pass into the head under
      the grip force"
    solref: [0.002, 1]
    solimp: [0.99, 0.9999, 0.0005, 0.5, 2]
  fixture:
    source: "chosen: a 40 x 40 x 40 mm block on the table, 140 mm from the hole away from Frank (towards Frank the
      right elbow, joint 4, reaches its 2.57 rad limit before the pre-grasp), with a 12 mm square through-bore: the 8 mm shaft hangs in it with 2 mm play per side, the
      head rests on the top face, the tip 9.8 mm above the table"
    xy: [0.46, -0.42]
    half_height: 0.02
    block_half: 0.02
    bore_half: 0.006
