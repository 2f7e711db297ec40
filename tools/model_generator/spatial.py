"""Rotations and rigid transforms with numpy.

Transforms are 4x4 homogeneous matrices (compose with @). Rotations follow the URDF convention: rpy is
fixed-axis roll about x, then pitch about y, then yaw about z, R = Rz(yaw) Ry(pitch) Rx(roll). Quaternions
are MuJoCo's (w, x, y, z).
"""
import math

import numpy as np


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_rpy(rpy):
    """Rotation matrix of URDF roll-pitch-yaw (rad)."""
    r, p, y = rpy
    return rot_z(y) @ rot_y(p) @ rot_x(r)


def quat_rpy(rpy):
    """Quaternion (w, x, y, z) of URDF roll-pitch-yaw, from the half angles directly: the MJCF body quat is
    then exact (no matrix round trip), e.g. roll pi/2 gives (cos pi/4, sin pi/4, 0, 0)."""
    r, p, y = rpy
    cr, sr = math.cos(r / 2), math.sin(r / 2)
    cp, sp = math.cos(p / 2), math.sin(p / 2)
    cy, sy = math.cos(y / 2), math.sin(y / 2)
    return (cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy)


def is_identity_quat(q):
    return q[0] == 1.0 and tuple(q[1:]) == (0.0, 0.0, 0.0)


def rot_quat(q):
    """Rotation matrix of a quaternion (w, x, y, z); normalised first, as MuJoCo does."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rot_axis(axis, angle):
    """Rotation by angle (rad) about a unit axis (Rodrigues)."""
    k = skew(axis)
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def rot_log(r):
    """Rotation vector (axis * angle, rad) of a rotation matrix; robust near 0 and near pi."""
    c = min(1.0, max(-1.0, (np.trace(r) - 1.0) / 2.0))
    angle = math.acos(c)
    v = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    if angle < 1e-9:
        return 0.5 * v
    if math.pi - angle < 1e-6:
        # near pi the antisymmetric part vanishes: take the axis from the symmetric part R + I = 2 a a^T
        b = (r + np.eye(3)) / 2.0
        k = int(np.argmax(np.diag(b)))
        a = b[:, k] / math.sqrt(max(b[k, k], 1e-300))
        if a @ v < 0:
            a = -a
        return angle * a / np.linalg.norm(a)
    return angle / (2.0 * math.sin(angle)) * v


def transform(rot=None, pos=(0.0, 0.0, 0.0)):
    """4x4 rigid transform from a rotation matrix (default identity) and a translation (m)."""
    t = np.eye(4)
    if rot is not None:
        t[:3, :3] = rot
    t[:3, 3] = pos
    return t


def inverse(t):
    r, p = t[:3, :3], t[:3, 3]
    return transform(r.T, -r.T @ p)


def look_at_xyaxes(pos, target, up=(0.0, 0.0, 1.0)):
    """MJCF camera xyaxes (camera x and y axes in the parent frame) for a camera at pos looking at target."""
    f = np.subtract(target, pos)
    f = f / np.linalg.norm(f)
    x = np.cross(f, up)
    x = x / np.linalg.norm(x)
    return tuple(x) + tuple(np.cross(x, f))
