"""The generator's one FK / Jacobian / gravity / IK implementation, over a kinematic tree read back from
a written file (URDF or MJCF). Reading the written file, not the data tables, is the point: the keyframe
and the self-test then see exactly what the controller and the simulator will load.

Convention (URDF and MuJoCo agree): a link's frame is its parent's frame, times the joint origin, times a
rotation by q about the joint axis. Gravity is -z of the root frame; gravity torques are those that hold
the chain still. Units: m, rad, kg, N m.
"""
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from . import spatial

MOVABLE = ("revolute", "continuous", "hinge")


@dataclass
class Node:
    """The joint into one link (keyed by that link's name)."""
    name: str
    type: str
    parent: str
    origin: np.ndarray      # 4x4, parent frame -> joint frame
    axis: np.ndarray        # unit axis in the joint frame


def _floats(text, default):
    return [float(v) for v in (text if text is not None else default).split()]


class Tree:
    def __init__(self):
        self.root = None
        self.nodes = {}     # child link -> Node
        self.masses = {}    # link -> (mass kg, COM in the link frame)
        self.links = []     # every link, root first

    # ---- readers -------------------------------------------------------------------------------------

    @classmethod
    def from_urdf(cls, path):
        t = cls()
        root = ET.parse(path).getroot()
        for link in root.findall("link"):
            t.links.append(link.get("name"))
            inert = link.find("inertial")
            if inert is not None:
                o = inert.find("origin")
                com = _floats(o.get("xyz") if o is not None else None, "0 0 0")
                t.masses[link.get("name")] = (float(inert.find("mass").get("value")), np.array(com))
        for j in root.findall("joint"):
            o = j.find("origin")
            xyz = _floats(o.get("xyz") if o is not None else None, "0 0 0")
            rpy = _floats(o.get("rpy") if o is not None else None, "0 0 0")
            ax = j.find("axis")
            axis = _floats(ax.get("xyz") if ax is not None else None, "1 0 0")
            t.nodes[j.find("child").get("link")] = Node(j.get("name"), j.get("type"), j.find("parent").get("link"),
                                                         spatial.transform(spatial.rot_rpy(rpy), xyz), np.array(axis))
        t.root = next(n for n in t.links if n not in t.nodes)
        return t

    @classmethod
    def from_mjcf(cls, path):
        """Bodies as links; a body's first joint (hinge about its axis, default z) is the joint into it."""
        t = cls()
        t.root = "world"
        t.links.append("world")

        def walk(el, parent):
            for b in el.findall("body"):
                name = b.get("name")
                t.links.append(name)
                origin = spatial.transform(spatial.rot_quat(_floats(b.get("quat"), "1 0 0 0")),
                                           _floats(b.get("pos"), "0 0 0"))
                j = b.find("joint")
                if j is None:
                    t.nodes[name] = Node(name + "_fixed", "fixed", parent, origin, np.array([0.0, 0.0, 1.0]))
                else:
                    t.nodes[name] = Node(j.get("name"), "hinge", parent, origin, np.array(_floats(j.get("axis"), "0 0 1")))
                inert = b.find("inertial")
                if inert is not None:
                    t.masses[name] = (float(inert.get("mass")), np.array(_floats(inert.get("pos"), "0 0 0")))
                walk(b, name)
        walk(ET.parse(path).getroot().find("worldbody"), "world")
        return t

    # ---- kinematics ----------------------------------------------------------------------------------

    def path(self, base, tip):
        """Links from just below base down to tip."""
        chain = []
        while tip != base:
            chain.append(tip)
            tip = self.nodes[tip].parent
        return chain[::-1]

    @staticmethod
    def _local(node, q):
        """Parent frame -> child frame: the joint origin, then the rotation by q about the axis."""
        if node.type in MOVABLE:
            return node.origin @ spatial.transform(spatial.rot_axis(node.axis, q.get(node.name, 0.0)))
        return node.origin

    def poses(self, q, links=None):
        """Root-frame 4x4 pose of every link (or of `links` and their ancestors only, e.g. for the IK);
        q: joint name -> angle (rad), a missing joint is at 0."""
        out = {self.root: np.eye(4)}

        def get(link):
            if link not in out:
                node = self.nodes[link]
                out[link] = get(node.parent) @ self._local(node, q)
            return out[link]
        for link in self.links if links is None else links:
            get(link)
        return out

    def pose(self, link, q, base=None):
        """4x4 pose of link in the root frame, or in the frame of `base`."""
        poses = self.poses(q)
        return poses[link] if base is None else spatial.inverse(poses[base]) @ poses[link]

    def axes(self, tip, q, poses=None):
        """(joint name, child link, point on the axis, unit axis) of each movable joint root -> tip, root frame."""
        poses = poses or self.poses(q, [tip])
        out = []
        for child in self.path(self.root, tip):
            n = self.nodes[child]
            if n.type in MOVABLE:
                frame = poses[n.parent] @ n.origin
                out.append((n.name, child, frame[:3, 3], frame[:3, :3] @ n.axis))
        return out

    def subtree(self, link):
        out = [link]
        for child, n in self.nodes.items():
            if n.parent == link:
                out += self.subtree(child)
        return out

    def gravity(self, tip, q, g, only=None):
        """Joint torques (N m) that hold the chain root -> tip still against gravity g (m/s^2) along -z, from all
        links below each joint (restricted to the names in `only` if given)."""
        poses = self.poses(q)
        tau = []
        for _, child, point, axis in self.axes(tip, q, poses):
            t = 0.0
            for link in self.subtree(child):
                if link in self.masses and (only is None or link in only):
                    m, com = self.masses[link]
                    c = poses[link][:3, :3] @ com + poses[link][:3, 3]
                    t += np.cross(axis, c - point) @ np.array([0.0, 0.0, m * g])
            tau.append(float(t))
        return tau


def ik(tree, tip, joints, limits, target, q0, settings):
    """Damped least-squares IK of tip (root frame) to the 4x4 target, from q0 (list, one per name in joints).

    limits: per joint the symmetric limit (rad) or None for a continuous joint (wrapped to (-pi, pi]).
    settings: the data file's keyframe table (iterations, damping, max_step, tolerance).
    Returns the joint list, or None if it did not converge.
    """
    q = np.array(q0, dtype=float)
    rd, pd = target[:3, :3], target[:3, 3]
    for _ in range(settings["iterations"]):
        qd = dict(zip(joints, q))
        poses = tree.poses(qd, [tip])
        t = poses[tip]
        ep = pd - t[:3, 3]
        ew = spatial.rot_log(rd @ t[:3, :3].T)
        if np.linalg.norm(ep) < settings["tolerance"] and np.linalg.norm(ew) < settings["tolerance"]:
            return [float(v) for v in q]
        jac = np.array([np.concatenate((np.cross(z, t[:3, 3] - o), z)) for _, _, o, z in tree.axes(tip, qd, poses)]).T
        y = np.linalg.solve(jac @ jac.T + settings["damping"] * np.eye(6), np.concatenate((ep, ew)))
        dq = jac.T @ y
        big = np.max(np.abs(dq))
        if big > settings["max_step"]:
            dq *= settings["max_step"] / big
        q += dq
        for i, lim in enumerate(limits):
            q[i] = math.atan2(math.sin(q[i]), math.cos(q[i])) if lim is None else min(lim, max(-lim, q[i]))
    return None
