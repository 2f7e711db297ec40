"""The flexible-joint variant (frank_flexible.xml): a rotor hinge per arm joint, coupled to the link hinge
by a spring tendon (Spong's reduced model).

The rotor body is a massless child of the joint's parent link, co-axial with the link hinge; the rotor
hinge carries the armature, so the reflected rotor inertia acts on the rotor coordinate only and gravity
stays the links'. The spring is the torque sensor: tau_link = K_s (theta - q) + D_s (dtheta - dq).
"""
import math

from .spatial import is_identity_quat, quat_rpy
from .text import fmt, fmtv


def spring_damping(d, cls):
    """D_s (N m s/rad) = 2 zeta sqrt(K_s B): zeta of critical damping for the rotor against a locked link."""
    a = d["gen3"]["actuator_classes"][cls]
    zeta = d["plant"]["spring_damping_ratio"]["value"]
    return round(2 * zeta * math.sqrt(a["joint_stiffness"] * a["armature"]), 4)


def rotor_defaults(d, cls, ind):
    arm = d["gen3"]["actuator_classes"][cls]["armature"]
    return (ind + '<default class="rotor_%s"><joint type="hinge" axis="0 0 1" armature="%s" damping="0" '
            'frictionloss="0" limited="false"/></default>' % (cls, fmt(arm)))


def rotor_body(d, joint, ind):
    """The rotor body of `joint`, written into the joint's parent link just before the link body."""
    q = quat_rpy(joint.rpy)
    attrs = 'name="%s_rotor" pos="%s"' % (joint.name, fmtv(joint.xyz))
    if not is_identity_quat(q):
        attrs += ' quat="%s"' % fmtv(q)
    rb = d["plant"]["rotor_body"]
    return [ind + "<body %s>" % attrs,
            ind + '  <joint name="%s_rotor" class="rotor_%s"/>' % (joint.name, joint.cls),
            ind + '  <inertial pos="0 0 0" mass="%s" diaginertia="%s"/>' % (fmt(rb["mass"]), fmtv([rb["inertia"]] * 3)),
            ind + "</body>"]


def tendons(d, robot, link_joints, ind):
    """One fixed tendon `<j>_spring` = rotor - link per arm joint."""
    cls = {j.name: j.cls for j in robot.joints}
    out = [ind + "<tendon>",
           ind * 2 + "<!-- joint springs: length = rotor angle - link angle; the torque sensor reads K_s * length + D_s * rate -->"]
    for jn in link_joints:
        k = d["gen3"]["actuator_classes"][cls[jn]]["joint_stiffness"]
        out += [ind * 2 + '<fixed name="%s_spring" stiffness="%s" damping="%s" springlength="0">'
                % (jn, fmt(k), fmt(spring_damping(d, cls[jn]))),
                ind * 3 + '<joint joint="%s_rotor" coef="1"/>' % jn,
                ind * 3 + '<joint joint="%s" coef="-1"/>' % jn,
                ind * 2 + "</fixed>"]
    out.append(ind + "</tendon>")
    return out
