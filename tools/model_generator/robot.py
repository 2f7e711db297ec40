"""The link/joint trees of the three robots, built from the data file.

The Gen3 arm is defined once (add_arm) and prefixed `left_` / `right_` for Frank, so the single-arm URDFs,
the two Frank arms and the MuJoCo plant cannot drift apart. Shapes are primitives: a dict with type
"box" (size = full lengths) or "cylinder" (size = radius, length), xyz, rpy and a material name.
"""
import math
from dataclasses import dataclass, field
from typing import Optional

HALF_PI = math.pi / 2.0


@dataclass
class Inertial:
    mass: float
    com: tuple                  # m, in the link frame
    inertia: tuple              # kg m^2, ixx ixy ixz iyy iyz izz about the COM
    rpy: tuple = (0.0, 0.0, 0.0)    # orientation of the inertia frame in the link frame


@dataclass
class Link:
    name: str
    inertial: Optional[Inertial] = None
    shapes: list = field(default_factory=list)
    collide: bool = False       # MJCF: do this link's shapes take part in contacts?


@dataclass
class Joint:
    name: str
    parent: str
    child: str
    xyz: tuple
    rpy: tuple
    type: str = "fixed"         # fixed, revolute, continuous
    limit: Optional[float] = None   # symmetric limit of a revolute joint (rad)
    cls: Optional[str] = None   # actuator class: "large" or "small"
    comment: Optional[str] = None


class Robot:
    def __init__(self, name):
        self.name = name
        self.links = {}
        self.joints = []

    def add_link(self, link):
        assert link.name not in self.links, link.name
        self.links[link.name] = link
        return link

    def add_joint(self, joint):
        assert joint.parent in self.links and joint.child in self.links, joint.name
        joint.xyz = tuple(float(v) for v in joint.xyz)
        joint.rpy = tuple(float(v) for v in joint.rpy)
        self.joints.append(joint)
        return joint

    def root(self):
        children = {j.child for j in self.joints}
        roots = [n for n in self.links if n not in children]
        assert len(roots) == 1, roots
        return roots[0]

    def children(self, link):
        return [j for j in self.joints if j.parent == link]

    def joint_to(self, link):
        return next((j for j in self.joints if j.child == link), None)

    def depth_first(self):
        """Link names, root first, each link's subtree before its next sibling (the order of the files)."""
        order = []

        def visit(link):
            order.append(link)
            for j in self.children(link):
                visit(j.child)
        visit(self.root())
        return order


def _inertial(row, rpy=(0.0, 0.0, 0.0)):
    mass, com, inertia = row
    return Inertial(mass, tuple(com), tuple(inertia), rpy)


def _box(size, centre, material, name=None):
    shape = dict(type="box", size=tuple(size), xyz=tuple(centre), rpy=(0.0, 0.0, 0.0), color=material)
    if name:
        shape["name"] = name
    return shape


def _link_cylinder(radius, material, offset):
    """A cylinder from the link origin to `offset` (the next joint origin) along its dominant axis."""
    k = max(range(3), key=lambda i: abs(offset[i]))
    centre = [0.0, 0.0, 0.0]
    centre[k] = offset[k] / 2
    rpy = {0: (0.0, HALF_PI, 0.0), 1: (HALF_PI, 0.0, 0.0), 2: (0.0, 0.0, 0.0)}[k]
    return dict(type="cylinder", size=(radius, abs(offset[k])), xyz=tuple(centre), rpy=rpy, color=material)


def add_arm(robot, d, prefix, parent=None, mount=None, gripper=False):
    """The Gen3 chain with prefixed names, attached to `parent` by `<prefix>mount_joint` (mount: xyz, rpy)."""
    g3 = d["gen3"]
    rows = g3["joints"]["rows"]
    ee = g3["end_effector_joint"]
    offsets = {r["parent"]: r["xyz"] for r in rows}
    offsets[ee["parent"]] = ee["xyz"]
    for name in [rows[0]["parent"]] + [r["child"] for r in rows]:
        radius, material = g3["link_shapes"][name]
        robot.add_link(Link(prefix + name, _inertial(g3["inertials"][name]),
                            [_link_cylinder(radius, material, offsets[name])]))
    if parent is not None:
        robot.add_joint(Joint(prefix + "mount_joint", parent, prefix + rows[0]["parent"], mount["xyz"], mount["rpy"]))
    for r in rows:
        robot.add_joint(Joint(prefix + r["name"], prefix + r["parent"], prefix + r["child"], r["xyz"], r["rpy"],
                              "continuous" if r["limit"] is None else "revolute", r["limit"], r["class"]))
    robot.add_link(Link(prefix + ee["child"]))
    robot.add_joint(Joint(prefix + ee["name"], prefix + ee["parent"], prefix + ee["child"], ee["xyz"], ee["rpy"]))
    robot.add_link(Link(prefix + "tool_frame"))
    if not gripper:
        robot.add_joint(Joint(prefix + "tool_frame_joint", prefix + ee["child"], prefix + "tool_frame",
                              (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
        return
    gr = d["gripper"]
    pad = gr["pad"]
    pad_y = gr["grip_half_width"]["value"] + pad["half"][1]
    halves = dict(gr["boxes"])
    halves.pop("source")
    halves["pad_a"] = [pad["half"], [0.0, pad_y, pad["z"]]]
    halves["pad_b"] = [pad["half"], [0.0, -pad_y, pad["z"]]]
    boxes = [_box([2 * h for h in half], centre, "gripper", name) for name, (half, centre) in halves.items()]
    gi = gr["inertial"]
    robot.add_link(Link(prefix + "robotiq_2f85", Inertial(gi["mass"], tuple(gi["com"]), tuple(gi["inertia"])),
                        boxes, collide=True))
    mount_rpy = gr["mount"]["rpy"]
    robot.add_joint(Joint(prefix + "gripper_base_joint", prefix + ee["child"], prefix + "robotiq_2f85",
                          (0.0, 0.0, 0.0), mount_rpy,
                          comment="rigid Robotiq 2F-85 (no finger joints); inertial ~ menagerie 2f85 base, see README"))
    # tool_frame hangs off the gripper link (not off end_effector_link as in [CC]) so that a KDL chain
    # base_link -> tool_frame contains the gripper mass; the yaw undoes the mount yaw, so the tool frame
    # is end_effector_link translated along its z, with the same orientation.
    robot.add_joint(Joint(prefix + "tool_frame_joint", prefix + "robotiq_2f85", prefix + "tool_frame",
                          (0.0, 0.0, gr["tool_offset"]["value"]), (0.0, 0.0, -mount_rpy[2]),
                          comment="tool_frame = end_effector_link + 0.120 m along z, same orientation; child of the "
                                  "gripper so a base->tool_frame chain includes the gripper mass"))


def gripper_box_names(d):
    """Names of the gripper's boxes, in the order of the link's shapes (for the MJCF contact pairs)."""
    return [n for n in d["gripper"]["boxes"] if n != "source"] + ["pad_a", "pad_b"]


def build_gen3(d, gripper):
    r = Robot("gen3_2f85" if gripper else "gen3")
    add_arm(r, d, "", gripper=gripper)
    return r


def build_frank(d):
    """Ridgeback base_link (massless root) -> chassis, deck, locked lift, dual mount -> two arms with grippers."""
    fr = d["frank"]
    deck = fr["deck_height"]["value"]
    lift = fr["lift"]
    ch = fr["chassis"]
    wh = fr["wheels"]
    r = Robot("frank")
    r.add_link(Link("base_link"))   # massless root (KDL ignores a root inertia anyway)
    wheels = [dict(type="cylinder", size=(wh["radius"], wh["width"]), xyz=(sx * wh["x"], sy * wh["y"], wh["axle_z"]),
                   rpy=(HALF_PI, 0.0, 0.0), color="wheel") for sx in (1, -1) for sy in (1, -1)]
    chassis_box = _box(ch["size"], (0.0, 0.0, deck - ch["size"][2] / 2), "platform")
    r.add_link(Link("chassis_link", Inertial(ch["mass"], tuple(ch["com"]), tuple(ch["inertia"]), tuple(ch["com_rpy"])),
                    [chassis_box] + wheels))
    r.add_joint(Joint("base_link_joint", "base_link", "chassis_link", (0, 0, 0), (0, 0, 0)))
    r.add_link(Link("mid_mount"))
    r.add_joint(Joint("mid_mount_joint", "base_link", "mid_mount", (0, 0, deck), (0, 0, 0)))
    width = fr["lift_column"]["width"]
    ib, it = lift["base_inertia"], lift["top_inertia"]
    r.add_link(Link("ewellix_lift_base_link", Inertial(lift["base_mass"], (0, 0, 0), (ib, 0, 0, ib, 0, ib)),
                    [_box((width, width, lift["height"]), (0.0, 0.0, lift["height"] / 2), "lift")]))
    r.add_joint(Joint("ewellix_lift_base_joint", "mid_mount", "ewellix_lift_base_link", (0, 0, 0), (0, 0, 0)))
    r.add_link(Link("ewellix_lift_top_link", Inertial(lift["top_mass"], (0, 0, 0), (it, 0, 0, it, 0, it))))
    r.add_joint(Joint("ewellix_lift_top_joint", "ewellix_lift_base_link", "ewellix_lift_top_link",
                      (0, 0, lift["height"]), (0, 0, 0),
                      comment="prismatic on the real robot (0..0.5 m [CU]); LOCKED here at q_lift = 0 (fixed joint)"))
    r.add_link(Link("dual_gen3_base_link", None, [_box(fr["mount_box"]["size"], fr["mount_box"]["centre"], "platform")]))
    r.add_joint(Joint("dual_gen3_base_joint", "ewellix_lift_top_link", "dual_gen3_base_link", (0, 0, 0), (0, 0, 0)))
    for prefix in ("right_", "left_"):
        add_arm(r, d, prefix, "dual_gen3_base_link", fr["mounts"][prefix], gripper=True)
    return r
