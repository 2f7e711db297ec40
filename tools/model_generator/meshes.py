"""The pin's chamfer as an inline convex mesh (MJCF <mesh vertex=... normal=...>), so no mesh file is needed.

Three rings of CHAMFER_SIDES vertices: the cylinder band that the capsule shaft's lower cap sits in, the
chamfer start, and the tip. The tip ring is circumscribed (r / cos(pi/n)) so the polygonal cone is never
thinner than the round one. Lengths in m, in the pin frame (z along the pin, from the head's top face).
"""
import math

import numpy as np


def chamfer_rings(pin):
    """(radius, z, normal tilt weight) of each ring; the weight scales the cone slope in the normal."""
    z1 = 2 * pin["head_half"][2] + pin["shaft_length"]
    z0 = z1 - pin["chamfer_length"]
    return [(pin["radius"], z0 - pin["capsule_clear"], 0.0), (pin["radius"], z0, 0.5),
            (pin["tip_radius"] / math.cos(math.pi / pin["chamfer_sides"]), z1, 1.0)]


def _angles(pin):
    n = pin["chamfer_sides"]
    return [2 * math.pi * k / n for k in range(n)]


def chamfer_vertices(pin):
    v = []
    for r, z, _ in chamfer_rings(pin):
        for a in _angles(pin):
            v += [r * math.cos(a), r * math.sin(a), z]
    return v


def chamfer_normals(pin):
    """Per-vertex unit normals, for shading only (collision uses the convex hull): radial on the band, tilted
    by the cone slope on the tip ring, half of that on the ring where band and cone meet."""
    slope = (pin["radius"] - pin["tip_radius"]) / pin["chamfer_length"]
    n = []
    for _, _, w in chamfer_rings(pin):
        for a in _angles(pin):
            v = np.array([math.cos(a), math.sin(a), w * slope])
            n += list(v / np.linalg.norm(v))
    return n


def chamfer_mesh_xml(pin):
    return '<mesh name="pin_chamfer" vertex="%s" normal="%s"/>' % (
        " ".join("%.9g" % v for v in chamfer_vertices(pin)), " ".join("%.6f" % v for v in chamfer_normals(pin)))
