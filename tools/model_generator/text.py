"""Number text shared by the URDF and MJCF emitters.

Shortest round-trip text (repr) keeps the data file's numbers exactly as written there (0.15643 stays
0.15643) and integers without a trailing '.0'; zero is always '0' (never '-0.0').
"""


def fmt(x):
    """One number as text; strings pass through unchanged."""
    if isinstance(x, str):
        return x
    if x == 0:
        return "0"
    if x == int(x) and abs(x) < 1e6:
        return str(int(x))
    return repr(float(x))


def fmtv(values):
    """A space-separated list of numbers (URDF xyz, MJCF pos, ...)."""
    return " ".join(fmt(x) for x in values)


def fixed(values, digits=6):
    """Fixed-point text, for derived values whose last bits are not meaningful (camera axes, normals)."""
    return " ".join("%.*f" % (digits, v) for v in values)
