"""The pick-and-insert scene of models/frank_pick.xml: the right 2F-85 with moving pads, the pin as a free
body standing in a fixture on the table, and their contact pairs (the rest of the scene is frank.xml's).

The right gripper's two fingers (finger box + pad box each) are bodies on slide joints along the gripper's
y axis, each driven by a position actuator whose force limit is the grip force, both given the same target
by the gripper's own driver (the simulator's setGripper); the torque controller never sees them. Slide
coordinate = the pad face's distance from the gripper's axis = half the opening [m]. An equality keeps the
two slides equal: the 2F-85's linkage, which closes both fingers together and, not backdrivable, does not let
the closed pads slide sideways together (with two force-limited actuators alone the grasped pin moved freely
along the pads' normal: both squeeze at their limit, nothing holds the pair's position). The equality is
hard (2 ms, 0.99..0.9999): with MuJoCo's default it gave way. The fingers carry the 2F-85's finger linkages'
mass, taken from the gripper's base so the gripper weighs what frank.urdf says. The left gripper stays rigid.
Data file section `pick`. Lengths in m.
"""
import math

from . import robot, scene
from .text import fmt, fmtv

FINGERS = ("a", "b")  # finger a on +y of the gripper, b on -y


def finger_sign(f):
    return 1.0 if f == "a" else -1.0


def pin_mass_properties(d):
    """Mass [kg], COM (pin frame) and principal inertia (about the COM, pin-frame axes) of the solid steel pin:
    head box, shaft cylinder and chamfer frustum, each from its volume (the frustum as a cylinder of its mean
    radius for the inertia). The pin frame is the head's top face, z along the pin towards the tip."""
    pin, rho = d["scene"]["pin"], d["pick"]["pin_material"]["density"]
    h = pin["head_half"]
    parts = []  # (mass, z of its COM, ixx = iyy about its COM, izz)
    m = rho * 8 * h[0] * h[1] * h[2]
    parts.append((m, h[2], m * ((2 * h[1]) ** 2 + (2 * h[2]) ** 2) / 12, m * ((2 * h[0]) ** 2 + (2 * h[1]) ** 2) / 12))
    z0, L = 2 * h[2], pin["shaft_length"] - pin["chamfer_length"]
    r = pin["radius"]
    m = rho * math.pi * r * r * L
    parts.append((m, z0 + L / 2, m * (3 * r * r + L * L) / 12, m * r * r / 2))
    R, rt, c = pin["radius"], pin["tip_radius"], pin["chamfer_length"]
    m = rho * math.pi * c / 3 * (R * R + R * rt + rt * rt)
    zc = c * (R * R + 2 * R * rt + 3 * rt * rt) / (4 * (R * R + R * rt + rt * rt))  # from the wide end
    rm = (R + rt) / 2
    parts.append((m, z0 + L + zc, m * (3 * rm * rm + c * c) / 12, m * rm * rm / 2))
    mass = sum(p[0] for p in parts)
    zcom = sum(p[0] * p[1] for p in parts) / mass
    ixx = sum(p[2] + p[0] * (p[1] - zcom) ** 2 for p in parts)
    izz = sum(p[3] for p in parts)
    return mass, zcom, (ixx, ixx, izz)


def fixture_top(d):
    """Centre of the fixture's top face in base_link (the pin's head rests on it)."""
    t, f = d["scene"]["table"], d["pick"]["fixture"]
    return (f["xy"][0], f["xy"][1], t["top_z"] + 2 * f["half_height"])


def pin_home(d, yaw):
    """The pin frame (its head's top face) standing in the fixture, pointing down, its head's faces square to the
    tool's x axis at home (yaw [rad] about world z, keyframe.home): position, quat = Rz(yaw)·Rx(pi)."""
    x, y, z = fixture_top(d)
    quat = (0.0, round(math.cos(yaw / 2), 12), round(math.sin(yaw / 2), 12), 0.0)
    return (x, y, round(z + 2 * d["scene"]["pin"]["head_half"][2], 12)), quat


def finger_bodies_xml(d, prefix, ind):
    """The two finger bodies of `prefix`'s gripper, each with its slide joint, its finger and pad boxes (the
    names frank.xml gives them as gripper geoms) placed so that slide q = the pad face's distance from the axis."""
    gr, pk = d["gripper"], d["pick"]["fingers"]
    pad = gr["pad"]
    grip = gr["grip_half_width"]["value"]
    out = []
    for f in FINGERS:
        s = finger_sign(f)
        fh, fc = gr["boxes"]["finger_" + f]
        out += [ind + '<body name="%sfinger_%s">' % (prefix, f),
                ind + '  <joint name="%sfinger_%s_slide" type="slide" axis="0 %s 0" limited="true" range="0 %s" damping="%s"/>'
                % (prefix, f, fmt(s), fmt(pk["half_stroke"]), fmt(pk["damping"])),
                ind + '  <inertial pos="0 %s %s" mass="%s" diaginertia="%s"/>'
                % (fmt(s * pad["half"][1]), fmt(pad["z"]), fmt(pk["mass"]), fmtv([pk["inertia"]] * 3)),
                # finger box: as far outside the pad face as in frank.xml (there the face sits at grip_half_width)
                ind + '  <geom name="%srobotiq_2f85_finger_%s" class="gripper" type="box" size="%s" pos="0 %s %s" material="gripper"/>'
                % (prefix, f, fmtv(fh), fmt(round(fc[1] - s * grip, 12)), fmt(fc[2])),
                ind + '  <geom name="%srobotiq_2f85_pad_%s" class="grip" type="box" size="%s" pos="0 %s %s" material="gripper"/>'
                % (prefix, f, fmtv(pad["half"]), fmt(s * pad["half"][1]), fmt(pad["z"])),
                ind + "</body>"]
    return out


def free_pin_xml(d, yaw, ind):
    """The pin as a free body (same geometry as frank.xml's right_pin), standing in the fixture."""
    pin = d["scene"]["pin"]
    h = pin["head_half"]
    shaft_z0 = 2 * h[2]
    cap_z1 = shaft_z0 + pin["shaft_length"] - pin["chamfer_length"] - pin["capsule_clear"]
    mass, zcom, inertia = pin_mass_properties(d)
    pos, quat = pin_home(d, yaw)
    return [ind + '<body name="pin" pos="%s" quat="%s">' % (fmtv(pos), fmtv(quat)),
            ind + "  <!-- a free body: solid steel, its mass from its volume (an unmodelled payload for the controller) -->",
            ind + '  <freejoint name="pin_free"/>',
            ind + '  <inertial pos="0 0 %s" mass="%s" diaginertia="%s"/>'
            % (fmt(round(zcom, 9)), fmt(round(mass, 6)), fmtv(round(v, 12) for v in inertia)),
            ind + '  <geom name="pin_head" class="pin_head" type="box" size="%s" pos="0 0 %s" material="pin"/>' % (fmtv(h), fmt(h[2])),
            ind + '  <geom name="pin_shaft" class="pin" type="capsule" size="%s %s" pos="0 0 %s" material="pin"/>'
            % (fmt(pin["radius"]), fmt(round((cap_z1 - shaft_z0) / 2, 12)), fmt(round((shaft_z0 + cap_z1) / 2, 12))),
            ind + '  <geom name="pin_chamfer" class="pin" type="mesh" mesh="pin_chamfer" material="pin"/>',
            ind + '  <site name="pin_tip" pos="0 0 %s" size="0.0015" rgba="1 0 0 1"/>' % fmt(scene.pin_tip_in_pin(d)),
            ind + "</body>"]


def fixture_xml(d, ind):
    """Static body whose frame is the centre of its top face: four boxes around a square through-bore that
    the pin's shaft hangs in while its head rests on the top face."""
    f = d["pick"]["fixture"]
    b, hz = f["bore_half"], f["half_height"]
    w = (f["block_half"] - b) / 2
    c = round(b + w, 12)
    out = [ind + '<body name="pin_fixture" pos="%s">' % fmtv(fixture_top(d)),
           ind + '  <site name="pin_fixture_top" pos="0 0 0" size="0.002" rgba="0 1 0 1"/>']
    walls = (((0, c), (f["block_half"], w)), ((0, -c), (f["block_half"], w)), ((c, 0), (w, b)), ((-c, 0), (w, b)))
    for k, ((x, y), (hx, hy)) in enumerate(walls):
        out.append(ind + '  <geom name="pin_fixture_%d" class="block_face" type="box" size="%s %s %s" pos="%s %s %s" material="block"/>'
                   % (k, fmt(hx), fmt(hy), fmt(hz), fmt(x), fmt(y), fmt(-hz)))
    out.append(ind + "</body>")
    return out


def contact_pairs(d):
    """frank.xml's pairs with the free pin's geoms, plus the pin in its fixture, the pads and fingers on the
    pin's head (class grip / env) and the gripper on the fixture."""
    pin = ["pin_head", "pin_shaft", "pin_chamfer"]
    boxes = robot.gripper_box_names(d)
    right = ["right_robotiq_2f85_" + b for b in boxes]
    pads = ["right_robotiq_2f85_pad_a", "right_robotiq_2f85_pad_b"]
    fingers = ["right_robotiq_2f85_finger_a", "right_robotiq_2f85_finger_b"]
    fixture = ["pin_fixture_%d" % k for k in range(4)]
    rename = {"right_pin_head": "pin_head", "right_pin_shaft": "pin_shaft", "right_pin_chamfer": "pin_chamfer"}
    pairs = [(c, rename.get(a, a), rename.get(b, b)) for c, a, b in scene.contact_pairs(d)]
    pairs += [("pinhole", g, f) for g in pin for f in fixture]
    pairs += [("grip", p, "pin_head") for p in pads]
    pairs += [("env", g, "pin_head") for g in fingers + ["right_robotiq_2f85_housing"]]
    pairs += [("env", g, f) for g in right for f in fixture]
    return pairs


def contact_xml(d, ind):
    return scene.pairs_xml(contact_pairs(d), 'collision="predefined": these are the only contacts. pinhole: the pin'
                           " in the hole and in its fixture; grip: the pads on the pin's head; env: table, floor,"
                           " grippers (MuJoCo's default solref/solimp)", ind)


def grip_default_xml(d, ind):
    g = d["pick"]["grip_contact"]
    return [ind + '<default class="grip"><geom contype="3" conaffinity="1" condim="3" friction="%s" solref="%s" solimp="%s"/>'
            % (fmtv(g["friction"]), fmtv(g["solref"]), fmtv(g["solimp"])),
            ind + '  <pair condim="3" friction="%s" solref="%s" solimp="%s"/>'
            % (fmtv(scene.pair_friction(g["friction"])), fmtv(g["solref"]), fmtv(g["solimp"])),
            ind + "</default>"]


def equality_xml(d, ind):
    e = d["pick"]["finger_coupling"]
    return [ind + "<equality>",
            ind * 2 + "<!-- the 2F-85's linkage: both fingers at the same opening, not backdrivable -->",
            ind * 2 + '<joint name="right_fingers_coupled" joint1="right_finger_b_slide" joint2="right_finger_a_slide" polycoef="0 1 0 0 0" solref="%s" solimp="%s"/>'
            % (fmtv(e["solref"]), fmtv(e["solimp"])),
            ind + "</equality>"]


def gripper_actuators_xml(d, ind):
    """The position actuators right_gripper_a / _b of the two slides (ctrl = half opening [m], force limit = the
    grip force each pad squeezes with)."""
    pk = d["pick"]["fingers"]
    return [ind + '<position name="right_gripper_%s" joint="right_finger_%s_slide" kp="%s" ctrllimited="true" ctrlrange="0 %s" forcelimited="true" forcerange="%s %s"/>'
            % (f, f, fmt(pk["kp"]), fmt(pk["half_stroke"]), fmt(-pk["grip_force"]), fmt(pk["grip_force"])) for f in FINGERS]


def gripper_base_inertial(d, inertial):
    """The gripper's base without the two fingers: mass less 2 finger masses, inertia scaled alike."""
    from .robot import Inertial
    m, fm = inertial.mass, d["pick"]["fingers"]["mass"]
    k = (m - 2 * fm) / m
    return Inertial(round(m - 2 * fm, 12), inertial.com, tuple(round(v * k, 15) for v in inertial.inertia), inertial.rpy)


def key_extra(d, yaw):
    """qpos of the fingers (open) and of the free pin, in their qpos order; ctrl of each finger (open)."""
    pk = d["pick"]["fingers"]
    pos, quat = pin_home(d, yaw)
    return ({"right_finger_a_slide": [pk["half_stroke"]], "right_finger_b_slide": [pk["half_stroke"]],
             "pin_free": list(pos) + list(quat)}, pk["half_stroke"])
