"""Self-test of the written files (--check): reads them back with kinematics.Tree, not from the data
tables, and compares against the fact sheet's derived numbers (gen3_parameters.md §2, §8) and the URDF
against the MJCF (every link pose at q = 0 and at home, gravity torques at home), for frank and for the one-arm
gen3.xml against gen3_2f85.urdf.
"""
import os
import xml.etree.ElementTree as ET

import numpy as np

from . import scene, spatial
from .kinematics import Tree
from .keyframe import ARM_JOINTS


class Report:
    def __init__(self):
        self.ok = True

    def expect(self, label, got, want, tol):
        good = all(abs(a - b) <= tol for a, b in zip(got, want))
        self.ok = self.ok and good
        print("  %-52s %s   (expected %s, tol %g)  %s" % (label, " ".join("%.6f" % v for v in got),
                                                          " ".join("%.5f" % v for v in want), tol, "ok" if good else "FAIL"))


def _rel(tree, base, link, q=None):
    return tree.pose(link, q or {}, base)


def check_urdfs(d, folder, r):
    tool = d["gripper"]["tool_offset"]["value"]
    home = dict(zip(ARM_JOINTS, d["gen3"]["kinova_home"]["q"]))
    print("gen3.urdf")
    gen3 = Tree.from_urdf(os.path.join(folder, "gen3.urdf"))
    r.expect("end_effector_link at q = 0", _rel(gen3, "base_link", "end_effector_link")[:3, 3], (0.0, -0.02486, 1.18738), 1e-5)
    r.expect("end_effector_link at Kinova home", _rel(gen3, "base_link", "end_effector_link", home)[:3, 3],
             (0.4567, 0.0014, 0.4337), 5e-5)
    r.expect("arm mass base_link..bracelet_link [kg]", [sum(m for m, _ in gen3.masses.values())], [8.188], 5e-4)
    print("gen3_2f85.urdf")
    g2 = Tree.from_urdf(os.path.join(folder, "gen3_2f85.urdf"))
    r.expect("tool_frame at q = 0", _rel(g2, "base_link", "tool_frame")[:3, 3], (0.0, -0.02486, 1.18738 + tool), 1e-5)
    ee_tool = _rel(g2, "end_effector_link", "tool_frame", home)
    r.expect("tool_frame - end_effector_link in EE frame (home)", ee_tool[:3, 3], (0.0, 0.0, tool), 1e-12)
    r.expect("|log(R_ee^T R_tool)| [rad] (home)", [np.linalg.norm(spatial.rot_log(ee_tool[:3, :3]))], [0.0], 1e-12)
    r.expect("mass incl. 2F-85 [kg]", [sum(m for m, _ in g2.masses.values())], [9.088], 5e-4)
    print("frank.urdf")
    frank = Tree.from_urdf(os.path.join(folder, "frank.urdf"))
    for side, y in (("right_", -0.0264), ("left_", 0.0264)):
        r.expect(side + "base_link in base_link", _rel(frank, "base_link", side + "base_link")[:3, 3], (0.0, y, 0.9914), 1e-9)
        # q = 0: the arm points sideways, along -y (right) / +y (left) of base_link
        r.expect(side + "end_effector_link in its base at q = 0",
                 _rel(frank, side + "base_link", side + "end_effector_link")[:3, 3], (0.0, -0.02486, 1.18738), 1e-5)
    r.expect("right_end_effector_link in base_link at q = 0", _rel(frank, "base_link", "right_end_effector_link")[:3, 3],
             (0.0, -0.0264 - 1.18738, 0.9914 - 0.02486), 1e-5)


def compare_link_poses(urdf, mj, configurations, r):
    """Every URDF link as an MJCF body at each configuration: prints the worst pose errors, fails above 1e-9."""
    worst_p = worst_r = 0.0
    for q in configurations:
        pu, pm = urdf.poses(q), mj.poses(q)
        for link in urdf.links:
            if link not in pm:
                print("  body missing in MJCF:", link)
                r.ok = False
                continue
            worst_p = max(worst_p, np.linalg.norm(pu[link][:3, 3] - pm[link][:3, 3]))
            worst_r = max(worst_r, np.linalg.norm(spatial.rot_log(pu[link][:3, :3].T @ pm[link][:3, :3])))
    print("  all %d URDF links as MJCF bodies, q = 0 and home: max position error %.2e m, rotation %.2e rad"
          % (len(urdf.links), worst_p, worst_r))
    r.ok = r.ok and worst_p < 1e-9 and worst_r < 1e-9


def check_mjcf(d, folder, name, q_home, r):
    g = d["plant"]["gravity"]["value"]
    urdf = Tree.from_urdf(os.path.join(folder, "frank.urdf"))
    mj = Tree.from_mjcf(os.path.join(folder, name))
    print("%s (the MJCF read back as a tree vs frank.urdf)" % name)
    compare_link_poses(urdf, mj, ({}, q_home), r)
    for side in ("right_", "left_"):
        tau_u = urdf.gravity(side + "tool_frame", q_home, g)
        # the MJCF's own masses and joint frames, over the URDF's links (the flexible rotors' 1e-9 kg left out)
        tau_m = mj.gravity(side + "tool_frame", q_home, g, only=set(urdf.links))
        err = max(abs(a - b) for a, b in zip(tau_u, tau_m))
        r.ok = r.ok and err < 1e-9
        print("  %s gravity torque at home (URDF): %s   max |URDF - MJCF| %.1e N m"
              % (side, " ".join("%.4f" % v for v in tau_u), err))
    pm = mj.poses(q_home)
    hole = np.array(scene.hole_top(d))
    tip = pm["right_pin"] @ np.array([0.0, 0.0, scene.pin_tip_in_pin(d), 1.0])
    print("  right_pin_tip at home: %s   tip - hole_top %s"
          % (" ".join("%.6f" % v for v in tip[:3]), " ".join("%.6f" % v for v in tip[:3] - hole)))
    r.ok = r.ok and np.linalg.norm(tip[:3] - hole - [0.0, 0.0, d["scene"]["hover"]["value"]]) < 1e-9
    hb = spatial.inverse(urdf.pose("right_base_link", {})) @ np.append(hole, 1.0)
    print("  hole_top in right_base_link: %s (distance %.4f m)" % (" ".join("%.4f" % v for v in hb[:3]), np.linalg.norm(hb[:3])))
    for side in ("right_", "left_"):
        t = pm[side + "tool_frame"]
        print("  %stool site at home: pos %s  z axis %s" % (side, " ".join("%.6f" % v for v in t[:3, 3]),
                                                          " ".join("%.6f" % v for v in t[:3, 2])))


def check_gen3_mjcf(d, folder, r):
    """gen3.xml against gen3_2f85.urdf (the model config/gen3.yaml loads): every link pose at q = 0 and at
    the Kinova home keyframe, the gravity torque at home, the keyframe itself."""
    g = d["plant"]["gravity"]["value"]
    urdf = Tree.from_urdf(os.path.join(folder, "gen3_2f85.urdf"))
    mj = Tree.from_mjcf(os.path.join(folder, "gen3.xml"))
    home = dict(zip(ARM_JOINTS, d["gen3"]["kinova_home"]["q"]))
    print("gen3.xml (the MJCF read back as a tree vs gen3_2f85.urdf)")
    compare_link_poses(urdf, mj, ({}, home), r)
    tau_u = urdf.gravity("tool_frame", home, g)
    tau_m = mj.gravity("tool_frame", home, g, only=set(urdf.links) - {"base_link"})
    err = max(abs(a - b) for a, b in zip(tau_u, tau_m))
    r.ok = r.ok and err < 1e-9
    print("  gravity torque at home (URDF): %s   max |URDF - MJCF| %.1e N m" % (" ".join("%.4f" % v for v in tau_u), err))
    key = ET.parse(os.path.join(folder, "gen3.xml")).getroot().find("keyframe/key")
    r.expect("home keyframe = Kinova home [rad]", [float(v) for v in key.get("qpos").split()],
             d["gen3"]["kinova_home"]["q"], 0.0)
    r.expect("tool site at home", mj.pose("tool_frame", home)[:3, 3], urdf.pose("tool_frame", home)[:3, 3], 1e-12)


def run(d, folder, q_home):
    """All checks on the files in `folder`; True if every one passed."""
    r = Report()
    check_urdfs(d, folder, r)
    for name in ("frank.xml", "frank_flexible.xml"):
        check_mjcf(d, folder, name, q_home, r)
    check_gen3_mjcf(d, folder, r)
    return r.ok
