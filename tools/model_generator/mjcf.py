"""MJCF emission (MuJoCo 2.2): the plant, frank.xml (rigid joints) and frank_flexible.xml; gen3.xml, the
one-arm plant (gen3_2f85.urdf's tree on a fixed base, no task objects).

The body tree is frank.urdf's (gen3_2f85.urdf's in gen3.xml): body names = link names, joint names = joint names, body pos/quat = the
URDF origin (quat from rpy), inertials = the URDF tensors as fullinertia, so FK and gravity of the two
files agree (check.py verifies it). Lights, textures and the visual settings are display-only literals.
"""
import math

import numpy as np

from . import flexible, headers, meshes, pick, scene
from .spatial import is_identity_quat, quat_rpy, rot_rpy
from .text import fmt, fmtv

IND = "  "


def _header(d, name, is_flexible, is_pick=False):
    dt = d["plant"]["timestep"]["flexible" if is_flexible else "rigid"]
    pin, hole = d["scene"]["pin"], d["scene"]["hole"]
    if is_flexible:
        ac = d["gen3"]["actuator_classes"]
        joints = headers.MJCF_FLEXIBLE_JOINTS % dict(
            k_large=fmt(ac["large"]["joint_stiffness"]), k_small=fmt(ac["small"]["joint_stiffness"]),
            d_large=fmt(flexible.spring_damping(d, "large")), d_small=fmt(flexible.spring_damping(d, "small")))
        key_note = headers.MJCF_FLEXIBLE_KEY_NOTE
    else:
        joints, key_note = headers.MJCF_RIGID_JOINTS, ""
    polygon = math.cos(math.pi / hole["ring_boxes"])
    gripper_note = headers.MJCF_GRIPPER_RIGID
    if is_pick:
        pk = d["pick"]
        gripper_note = headers.MJCF_GRIPPER_PICK % dict(
            impratio=pk["impratio"]["value"], finger_kg=pk["fingers"]["mass"], half_stroke=pk["fingers"]["half_stroke"], kp=pk["fingers"]["kp"], grip_force=pk["fingers"]["grip_force"],
            pin_mass=pick.pin_mass_properties(d)[0], bore_mm=2000 * pk["fixture"]["bore_half"])
    return headers.MJCF_HEADER % dict(gripper_note=gripper_note,
        file=name, sources="\n  ".join(headers.SOURCE_NOTE.split("\n")), joints=joints,
        dt_ms=dt * 1000, substeps="1 substep" if dt == 0.001 else "%d substeps" % round(0.001 / dt),
        shaft_mm=pin["shaft_length"] * 1000, sides=pin["chamfer_sides"], clear_mm=pin["capsule_clear"] * 1000,
        tip=scene.pin_tip_in_tool(d), ring=hole["ring_boxes"], circ=hole["radius"] * 1000 / polygon,
        travel=(hole["radius"] - pin["radius"]) * 1000 / polygon,
        solref=fmtv(d["scene"]["contact"]["pinhole"]["solref"]), solimp=fmtv(d["scene"]["contact"]["pinhole"]["solimp"]),
        hover=d["scene"]["hover"]["value"], key_note=key_note, ground=scene.ground_z(d))


def _assets(d, task=True):
    """Textures and materials; task: also the pin's, block's and table's and the pin's chamfer mesh."""
    out = [IND + "<asset>",
           IND * 2 + '<texture name="sky" type="skybox" builtin="gradient" rgb1="0.6 0.7 0.8" rgb2="0.1 0.1 0.15" width="256" height="256"/>',
           IND * 2 + '<texture name="grid" type="2d" builtin="checker" rgb1="0.32 0.33 0.35" rgb2="0.26 0.27 0.29" width="512" height="512"/>',
           IND * 2 + '<material name="floor" texture="grid" texrepeat="8 8" reflectance="0.05"/>']
    out += [IND * 2 + '<material name="%s" rgba="%s"/>' % (n, fmtv(c)) for n, c in d["materials"].items() if n != "source"]
    if task:
        out += [IND * 2 + '<material name="pin" rgba="0.85 0.65 0.2 1" specular="0.8"/>',
                IND * 2 + '<material name="block" rgba="0.2 0.45 0.8 1"/>',
                IND * 2 + '<material name="table" rgba="0.55 0.42 0.3 1"/>',
                IND * 2 + meshes.chamfer_mesh_xml(d["scene"]["pin"])]
    out.append(IND + "</asset>")
    return out


def _defaults(d, is_flexible, task=True, is_pick=False):
    """Geom, contact and joint classes; task: also the pin/hole classes and the collision-bit comment."""
    c = d["scene"]["contact"]
    env, ph = c["env"], c["pinhole"]
    out = [IND + "<default>",
           IND * 2 + '<geom contype="0" conaffinity="0" condim="3"/>',
           IND * 2 + '<default class="visual"><geom contype="0" conaffinity="0"/></default>',
           IND * 2 + '<default class="env"><geom contype="1" conaffinity="1" friction="%s"/>' % fmtv(env["friction"]),
           IND * 3 + '<pair condim="3" friction="%s" solref="%s" solimp="%s"/>'
           % (fmtv(scene.pair_friction(env["friction"])), fmtv(env["solref"]), fmtv(env["solimp"])),
           IND * 2 + '</default>']
    if not task:
        out.append(IND * 2 + '<default class="gripper"><geom contype="1" conaffinity="1" friction="%s"/></default>'
                   % fmtv(env["friction"]))
    else:
        out += [
           # Collision bits (contype/conaffinity): 1 = table, floor, grippers; 2 = the block's outer boxes (top face,
           # sides); 4 = the bore's wall boxes. The pin's shaft and tip collide with all three, its head and the
           # grippers only with 1 and 2, so the bore's boxes are never tested against anything but the shaft and tip.
           IND * 2 + '<default class="gripper"><geom contype="3" conaffinity="1" friction="%s"/></default>' % fmtv(env["friction"]),
           IND * 2 + '<default class="pinhole"><geom condim="3" friction="%s" solref="%s" solimp="%s"/>'
           % (fmtv(ph["friction"]), fmtv(ph["solref"]), fmtv(ph["solimp"])),
           IND * 3 + '<pair condim="3" friction="%s" solref="%s" solimp="%s"/>'
           % (fmtv(scene.pair_friction(ph["friction"])), fmtv(ph["solref"]), fmtv(ph["solimp"])),
           IND * 3 + '<default class="pin"><geom contype="7" conaffinity="0"/></default>',
           IND * 3 + '<default class="pin_head"><geom contype="3" conaffinity="0"/></default>',
           IND * 3 + '<default class="block_face"><geom contype="0" conaffinity="2"/></default>',
           IND * 3 + '<default class="bore"><geom contype="0" conaffinity="4"/></default>',
           IND * 2 + '</default>']
        if is_pick:
            out += pick.grip_default_xml(d, IND * 2)
    for cls in ("large", "small"):
        arm = d["gen3"]["actuator_classes"][cls]["armature"]
        out.append(IND * 2 + '<default class="%s"><joint type="hinge" axis="0 0 1" armature="%s" damping="0" frictionloss="0"/></default>'
                   % (cls, fmt(0.0 if is_flexible else arm)))
        if is_flexible:
            out.append(flexible.rotor_defaults(d, cls, IND * 2))
    out.append(IND + "</default>")
    return out


def _geom(shape, cls, name, ind):
    attrs = ['name="%s"' % name] if name else []
    attrs.append('class="%s"' % cls)
    if shape["type"] == "box":
        attrs.append('type="box" size="%s"' % fmtv([v / 2 for v in shape["size"]]))
    else:
        attrs.append('type="cylinder" size="%s %s"' % (fmt(shape["size"][0]), fmt(shape["size"][1] / 2)))
    attrs.append('pos="%s"' % fmtv(shape["xyz"]))
    if any(abs(v) > 0 for v in shape["rpy"]):
        attrs.append('quat="%s"' % fmtv(quat_rpy(shape["rpy"])))
    attrs.append('material="%s"' % shape["color"])
    return ind + "<geom %s/>" % " ".join(attrs)


def _inertial(inertial, ind):
    """fullinertia = the URDF tensor, rotated into the body frame if the URDF inertial frame is rotated."""
    ixx, ixy, ixz, iyy, iyz, izz = inertial.inertia
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float)
    if any(inertial.rpy):
        r = rot_rpy(inertial.rpy)
        tensor = r @ tensor @ r.T
    full = (tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2])
    return ind + '<inertial pos="%s" mass="%s" fullinertia="%s"/>' % (fmtv(inertial.com), fmt(inertial.mass),
                                                                      fmtv(float(v) for v in full))


class _BodyWriter:
    """Writes the body tree depth first and records the qpos order (a rotor before its link joint)."""

    def __init__(self, d, robot, is_flexible, is_pick=False):
        self.d, self.robot, self.flexible, self.pick = d, robot, is_flexible, is_pick
        self.out, self.qpos_order = [], []

    def body(self, link, joint, depth):
        b = IND * depth
        attrs = 'name="%s"' % link
        if joint is not None:
            attrs += ' pos="%s"' % fmtv(joint.xyz)
            q = quat_rpy(joint.rpy)
            if not is_identity_quat(q):
                attrs += ' quat="%s"' % fmtv(q)
        self.out.append(b + "<body %s>" % attrs)
        if joint is not None and joint.comment:
            self.out.append(b + IND + "<!-- %s: %s -->" % (joint.name, joint.comment))
        if joint is not None and joint.type != "fixed":
            if joint.type == "revolute":
                self.out.append(b + IND + '<joint name="%s" class="%s" limited="true" range="%s %s"/>'
                                % (joint.name, joint.cls, fmt(-joint.limit), fmt(joint.limit)))
            else:
                self.out.append(b + IND + '<joint name="%s" class="%s" limited="false"/>' % (joint.name, joint.cls))
            self.qpos_order.append(joint.name)
        L = self.robot.links[link]
        moving = self.pick and link == "right_robotiq_2f85"  # frank_pick.xml: its fingers are bodies below
        if L.inertial:
            self.out.append(_inertial(pick.gripper_base_inertial(self.d, L.inertial) if moving else L.inertial, b + IND))
        for s in L.shapes:
            if moving and s.get("name", "").startswith(("finger_", "pad_")):
                continue
            self.out.append(_geom(s, "gripper" if L.collide else "visual", (link + "_" + s["name"]) if "name" in s else None, b + IND))
        if link.endswith("tool_frame"):
            self.out.append(b + IND + '<site name="%s" size="0.005" rgba="0 0.6 1 0.8"/>' % link.replace("tool_frame", "tool"))
        if moving:
            self.out += pick.finger_bodies_xml(self.d, "right_", b + IND)
            self.qpos_order += ["right_finger_%s_slide" % f for f in pick.FINGERS]
        elif link == "right_robotiq_2f85":
            self.out += scene.pin_xml(self.d, b + IND)
        for child in self.robot.children(link):
            if self.flexible and child.type != "fixed":
                self.out += flexible.rotor_body(self.d, child, b + IND)
                self.qpos_order.append(child.name + "_rotor")
            self.body(child.child, child, depth + 1)
        self.out.append(b + "</body>")


def mjcf_text(d, robot, name, q_home, rotors=None, obstacle=False, is_pick=False, pin_yaw=0.0):
    """The MJCF file `name` as text. q_home: the keyframe's link angles; rotors: the flexible plant's rotor
    angles (None for the rigid plant); obstacle: add the padded forearm of the collision scenario; is_pick: the
    pick-and-insert scene (moving right fingers, the pin a free body in its fixture; pick.py), the pin's head
    turned by pin_yaw [rad] to face the fingers at home."""
    is_flexible = rotors is not None
    dt = d["plant"]["timestep"]["flexible" if is_flexible else "rigid"]
    ground = scene.ground_z(d)
    model = "frank_flexible" if is_flexible else ("frank_collision" if obstacle else ("frank_pick" if is_pick else "frank"))
    impratio = ' impratio="%s"' % fmt(d["pick"]["impratio"]["value"]) if is_pick else ""
    out = ['<mujoco model="%s">' % model, _header(d, name, is_flexible, is_pick),
           IND + '<compiler angle="radian" inertiafromgeom="false"/>',
           IND + '<option timestep="%s" integrator="implicit" gravity="0 0 %s" cone="elliptic"%s collision="predefined"/>'
           % (fmt(dt), fmt(-d["plant"]["gravity"]["value"]), impratio),
           # The pin in the 12-box bore is the most contact there is (the search runs give the same numbers to
           # the last digit with 1000 / 200 as with 4000 / 1000); MuJoCo zeroes the whole arena on every reset.
           IND + '<size njmax="1000" nconmax="200"/>',
           IND + "<visual>",
           IND * 2 + '<global offwidth="1280" offheight="960"/>',
           IND * 2 + '<headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>',
           IND * 2 + '<map znear="0.01"/>',
           IND + "</visual>"]
    out += _assets(d)
    out += _defaults(d, is_flexible, is_pick=is_pick)
    w = IND * 2
    # no light casts shadows: MuJoCo's shadow maps give shadow acne on the millimetre-sized pin/hole geometry
    out += ["", IND + "<worldbody>",
            w + '<light name="sun" directional="true" pos="0 0 4" dir="-0.3 0.25 -1" diffuse="0.45 0.45 0.45" specular="0.2 0.2 0.2" castshadow="false"/>',
            w + '<light name="key" pos="0.9 -0.5 2.6" dir="-0.3 0.05 -1" cutoff="50" exponent="2" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1" castshadow="false"/>',
            w + '<light name="fill" pos="1.8 -1.6 2.2" dir="-0.6 0.5 -0.6" diffuse="0.2 0.2 0.2" specular="0 0 0" castshadow="false"/>',
            w + '<geom name="floor" class="env" type="plane" size="4 4 0.05" pos="0 0 %s" material="floor"/>' % fmt(ground),
            scene.camera_xml("overview", d["scene"]["cameras"]["overview"], w)]
    bodies = _BodyWriter(d, robot, is_flexible, is_pick)
    bodies.body(robot.root(), None, 2)
    out += bodies.out
    out += scene.table_xml(d, w) + scene.hole_block_xml(d, w)
    extra_q, gripper_ctrl = {}, None
    if is_pick:
        out += pick.fixture_xml(d, w) + pick.free_pin_xml(d, pin_yaw, w)
        bodies.qpos_order.append("pin_free")
        extra_q, gripper_ctrl = pick.key_extra(d, pin_yaw)
    if obstacle:
        out += scene.obstacle_xml(d, w)
        bodies.qpos_order.append("obstacle_slide")
        q_home = dict(q_home, obstacle_slide=0.0)
    out += [IND + "</worldbody>", ""] + (pick.contact_xml(d, IND) if is_pick else scene.contact_xml(d, IND)) + [""]
    if is_pick:
        out += pick.equality_xml(d, IND) + [""]
    if obstacle:
        out += scene.obstacle_contact_xml(d, IND) + [""]
    links = [j for j in bodies.qpos_order if not j.endswith(("_rotor", "_slide", "_free"))]
    if is_flexible:
        out += flexible.tendons(d, robot, links, IND) + [""]
    out.append(IND + "<actuator>")
    out += [IND * 2 + '<motor name="%s_motor" joint="%s" gear="1" ctrllimited="false"/>'
            % (jn, jn + "_rotor" if is_flexible else jn) for jn in links]
    if is_pick:
        out += pick.gripper_actuators_xml(d, IND * 2)
    out += [IND + "</actuator>", ""]
    key = dict(q_home, **(rotors or {}))
    qpos = " ".join(" ".join(fmt(v) for v in extra_q[j]) if j in extra_q else repr(key[j]) for j in bodies.qpos_order)
    ctrl = "" if gripper_ctrl is None else ' ctrl="%s"' % " ".join(["0"] * len(links) + [fmt(gripper_ctrl)] * 2)
    out += [IND + "<keyframe>",
            IND * 2 + "<!-- qpos order: %s -->" % " ".join(bodies.qpos_order),
            IND * 2 + '<key name="home" qpos="%s"%s/>' % (qpos, ctrl),
            IND + "</keyframe>",
            "</mujoco>"]
    return "\n".join(out) + "\n"


def gen3_mjcf_text(d, robot, q_home):
    """models/gen3.xml: the rigid plant of one Gen3 with its 2F-85 (robot: gen3_2f85, base_link fixed at the
    world origin), a floor and a camera; the same joint classes, actuators (<joint>_motor) and tool site
    naming as frank.xml. q_home: the keyframe's angles by joint name."""
    dt = d["plant"]["timestep"]["rigid"]
    g3 = d["gen3_plant"]
    out = ['<mujoco model="gen3">',
           headers.GEN3_MJCF_HEADER % dict(sources="\n  ".join(headers.SOURCE_NOTE.split("\n")), dt_ms=dt * 1000,
                                           floor=fmt(g3["floor"]["z"])),
           IND + '<compiler angle="radian" inertiafromgeom="false"/>',
           IND + '<option timestep="%s" integrator="implicit" gravity="0 0 %s" cone="elliptic" collision="predefined"/>'
           % (fmt(dt), fmt(-d["plant"]["gravity"]["value"])),
           # a few gripper-floor contacts at most: a small arena
           IND + '<size njmax="500" nconmax="100"/>',
           IND + "<visual>",
           IND * 2 + '<global offwidth="1280" offheight="960"/>',
           IND * 2 + '<headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>',
           IND * 2 + '<map znear="0.01"/>',
           IND + "</visual>"]
    out += _assets(d, task=False)
    out += _defaults(d, False, task=False)
    w = IND * 2
    out += ["", IND + "<worldbody>",
            w + '<light name="sun" directional="true" pos="0 0 4" dir="-0.3 0.25 -1" diffuse="0.45 0.45 0.45" specular="0.2 0.2 0.2" castshadow="false"/>',
            w + '<light name="key" pos="0.9 -0.5 2.6" dir="-0.3 0.05 -1" cutoff="50" exponent="2" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1" castshadow="false"/>',
            w + '<geom name="floor" class="env" type="plane" size="2 2 0.05" pos="0 0 %s" material="floor"/>'
            % fmt(g3["floor"]["z"]),
            scene.camera_xml("overview", g3["cameras"]["overview"], w)]
    bodies = _BodyWriter(d, robot, False)
    bodies.body(robot.root(), None, 2)
    out += bodies.out
    out += [IND + "</worldbody>", ""] + scene.gen3_contact_xml(d, IND) + [""]
    out.append(IND + "<actuator>")
    out += [IND * 2 + '<motor name="%s_motor" joint="%s" gear="1" ctrllimited="false"/>' % (jn, jn)
            for jn in bodies.qpos_order]
    out += [IND + "</actuator>", "",
            IND + "<keyframe>",
            IND * 2 + "<!-- qpos order: %s -->" % " ".join(bodies.qpos_order),
            IND * 2 + '<key name="home" qpos="%s"/>' % " ".join(repr(q_home[j]) for j in bodies.qpos_order),
            IND + "</keyframe>",
            "</mujoco>"]
    return "\n".join(out) + "\n"
