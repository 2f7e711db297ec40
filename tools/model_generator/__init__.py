"""Generator of the robot description files in models/ (URDF for the controller, MJCF for the plant).

One data file (robot_data.yaml) holds every number with its source; the modules turn it into text:

    data        load robot_data.yaml, resolve pi, refuse numbers without a source
    text        number formatting shared by all emitters (shortest round-trip text)
    spatial     rotations and rigid transforms (numpy)
    robot       the link/joint tree of gen3, gen3_2f85 and frank, built from the data
    urdf        URDF emission
    kinematics  the one FK / Jacobian / gravity / IK implementation (reads written URDF or MJCF)
    keyframe    the MJCF "home" keyframe (IK) and the flexible plant's spring pre-load
    meshes      the pin's chamfer mesh (inline vertices)
    scene       pin, hole block, table and contact pairs of the MJCF
    flexible    the rotor hinges and spring tendons of frank_flexible.xml
    mjcf        MJCF emission
    headers     the comment blocks at the top of the generated files
    check       the self-test: re-reads the written files and compares URDF and MJCF
    cli         the command line (tools/generate_models.py)
"""
