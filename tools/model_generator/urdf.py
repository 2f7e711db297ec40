"""URDF emission: the controller's model (gen3.urdf, gen3_2f85.urdf, frank.urdf).

Joints and links are written in depth-first order, each joint just before its child link, so a reader
can follow the chain top to bottom. Fixed-axis rpy as in the data; every movable joint turns about z.
"""
from .headers import SOURCE_NOTE, URDF_TITLES
from .text import fmt, fmtv


def _origin(xyz, rpy):
    return '<origin xyz="%s" rpy="%s"/>' % (fmtv(xyz), fmtv(rpy))


def _geometry(shape):
    if shape["type"] == "box":
        return '<box size="%s"/>' % fmtv(shape["size"])
    return '<cylinder radius="%s" length="%s"/>' % (fmt(shape["size"][0]), fmt(shape["size"][1]))


def _joint_lines(joint, actuators):
    out = [""]
    if joint.comment:
        out.append("  <!-- %s -->" % joint.comment)
    out += ['  <joint name="%s" type="%s">' % (joint.name, joint.type),
            '    <parent link="%s"/>' % joint.parent,
            '    <child link="%s"/>' % joint.child,
            "    " + _origin(joint.xyz, joint.rpy)]
    if joint.type != "fixed":
        a = actuators[joint.cls]
        out.append('    <axis xyz="0 0 1"/>')
        if joint.type == "revolute":
            out.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>'
                       % (fmt(-joint.limit), fmt(joint.limit), fmt(a["effort"]), fmt(a["velocity"])))
        else:
            out.append('    <limit effort="%s" velocity="%s"/>' % (fmt(a["effort"]), fmt(a["velocity"])))
    out.append("  </joint>")
    return out


def _link_lines(link):
    if not link.inertial and not link.shapes:
        return ['  <link name="%s"/>' % link.name]
    out = ['  <link name="%s">' % link.name]
    if link.inertial:
        i = link.inertial
        out += ["    <inertial>",
                "      " + _origin(i.com, i.rpy),
                '      <mass value="%s"/>' % fmt(i.mass),
                '      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>' % tuple(fmt(v) for v in i.inertia),
                "    </inertial>"]
    for tag in ("visual", "collision"):
        for s in link.shapes:
            out += ["    <%s>" % tag, "      " + _origin(s["xyz"], s["rpy"]), "      <geometry>%s</geometry>" % _geometry(s)]
            if tag == "visual":
                out.append('      <material name="%s"/>' % s["color"])
            out.append("    </%s>" % tag)
    out.append("  </link>")
    return out


def urdf_text(robot, d):
    """The whole URDF file of `robot` as text."""
    out = ['<?xml version="1.0"?>', "<!--", "  %s: %s" % (robot.name, URDF_TITLES[robot.name]), "  " + SOURCE_NOTE, "-->",
           '<robot name="%s">' % robot.name]
    for name, rgba in d["materials"].items():
        if name != "source":
            out.append('  <material name="%s"><color rgba="%s"/></material>' % (name, fmtv(rgba)))
    actuators = d["gen3"]["actuator_classes"]
    for name in robot.depth_first():
        joint = robot.joint_to(name)
        if joint is not None:
            out += _joint_lines(joint, actuators)
        out += _link_lines(robot.links[name])
    out.append("</robot>")
    return "\n".join(out) + "\n"
