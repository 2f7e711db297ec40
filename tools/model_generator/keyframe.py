"""The MJCF "home" keyframe: the right pin tip `hover` above hole_top, pin pointing straight down; the
left arm is the mirror image. Found by damped least-squares IK with deterministic random restarts on the
written frank.urdf (so the keyframe is exact for the file the controller loads).

The angles are rounded to `decimals` (1e-12 rad, ~1e-12 m at the tip): the last bits of an IK solution
depend on the floating-point library (numpy, BLAS), and rounded text keeps the generated files the same
on another machine.
"""
import math
import random

import numpy as np

from . import kinematics, scene, spatial

ARM_JOINTS = ["joint_%d" % i for i in range(1, 8)]


def _limits(d):
    return [r["limit"] for r in d["gen3"]["joints"]["rows"]]


def tool_target(d, yaw, mirror=False):
    """Tool-frame pose (4x4, base_link) that puts the pin tip `hover` above hole_top, pin (tool z) down,
    tool x at `yaw`. mirror: reflected through the xz plane of base_link (p -> M p, R -> M R M)."""
    x = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    z = np.array([0.0, 0.0, -1.0])
    rot = np.column_stack((x, np.cross(z, x), z))
    tip = np.array(scene.hole_top(d)) + np.array([0.0, 0.0, d["scene"]["hover"]["value"]])
    pos = tip - z * scene.pin_tip_in_tool(d)
    if mirror:
        m = np.diag([1.0, -1.0, 1.0])
        rot, pos = m @ rot @ m, m @ pos
    return spatial.transform(rot, pos)


def pose_score(d, tree, prefix, q, outboard_sign):
    """Larger is better: joint-limit margin of J2/J4/J6 and distance from the wrist singularity (q6 = 0),
    small continuous-joint angles, and a bonus for the elbow outboard of the wrist (away from the centre)."""
    k = d["keyframe"]
    lim = _limits(d)
    poses = tree.poses(dict(zip([prefix + j for j in ARM_JOINTS], q)),
                       [prefix + "forearm_link", prefix + "spherical_wrist_2_link"])
    elbow_y, wrist_y = poses[prefix + "forearm_link"][1, 3], poses[prefix + "spherical_wrist_2_link"][1, 3]
    margin = min(lim[i] - abs(q[i]) for i in (1, 3, 5))
    s = min(margin, abs(math.sin(q[5]))) - k["continuous_weight"] * sum(abs(q[i]) for i in (0, 2, 4, 6))
    if outboard_sign * (elbow_y - wrist_y) > k["outboard_min"]:
        s += k["outboard_bonus"]
    return s


def solve_home(d, tree):
    """(right angles, left angles, tool yaw) of the home keyframe, unrounded."""
    k = d["keyframe"]
    lim = _limits(d)
    rng = random.Random(k["seed"])

    def ik(prefix, target, q0):
        return kinematics.ik(tree, prefix + "tool_frame", [prefix + j for j in ARM_JOINTS], lim, target, q0, k)

    def best(prefix, yaws, mirror, outboard_sign):
        cands = []
        for yaw in yaws:
            target = tool_target(d, yaw, mirror)
            for _ in range(k["restarts"]):
                q0 = [rng.uniform(-math.pi, math.pi) if l is None else rng.uniform(-l, l) for l in lim]
                q = ik(prefix, target, q0)
                if q is not None:
                    cands.append((pose_score(d, tree, prefix, q, outboard_sign), yaw, q))
        cands.sort(key=lambda c: -c[0])
        return cands[0]

    _, yaw, q_right = best("right_", [s * math.pi / 4 for s in k["yaw_steps"]], False, -1.0)
    # Mirroring through the base xz plane negates the joints whose axes lie in that plane at q = 0 (J1, J3,
    # J5, J7) and keeps J2, J4, J6; the Gen3's small lateral offsets are not mirror-symmetric, so that guess
    # only seeds an IK on the reflected target.
    seed = [(-1.0 if i in (0, 2, 4, 6) else 1.0) * q_right[i] for i in range(7)]
    q_left = ik("left_", tool_target(d, yaw, True), seed)
    if q_left is None:
        _, _, q_left = best("left_", [yaw], True, +1.0)
    return q_right, q_left, yaw


def home(d, tree):
    """The keyframe as {joint name: angle (rad)} (both arms, rounded) and the tool yaw (rad)."""
    q_right, q_left, yaw = solve_home(d, tree)
    n = d["keyframe"]["decimals"]
    q = {"right_" + j: round(v, n) for j, v in zip(ARM_JOINTS, q_right)}
    q.update({"left_" + j: round(v, n) for j, v in zip(ARM_JOINTS, q_left)})
    return q, yaw


def rotor_equilibrium(d, tree, robot, q_home):
    """Rotor angles of the flexible plant at static equilibrium with the links at q_home:
    theta = q + g(q) / K_s, g the gravity torque of the written frank.urdf."""
    g = d["plant"]["gravity"]["value"]
    cls = {j.name: j.cls for j in robot.joints}
    n = d["keyframe"]["decimals"]
    out = {}
    for side in ("right_", "left_"):
        tau = tree.gravity(side + "tool_frame", q_home, g)
        for j, t in zip(ARM_JOINTS, tau):
            jn = side + j
            out[jn + "_rotor"] = round(q_home[jn] + t / d["gen3"]["actuator_classes"][cls[jn]]["joint_stiffness"], n)
    return out
