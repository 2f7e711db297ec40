"""Load robot_data.yaml: the only place a number of models/ is written down.

Why a loader and not a bare yaml.safe_load: angles are written as `pi/2` so that the files carry exact
double-precision roll angles, and every number must name its source (the provenance rule of the data
file's header). The loader enforces that rule, so a number cannot slip in without one.
"""
import math
import os
import re

import yaml

DATA_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "robot_data.yaml")

_PI_EXPR = re.compile(r"^(-?)pi(?:/([0-9]+))?$")
_LOOKS_NUMERIC = re.compile(r"^[-+]?[0-9.]+(e[-+]?[0-9]+)?$", re.IGNORECASE)
SOURCE_PREFIXES = ("gen3_parameters.md", "derived:", "chosen:")


class DataError(ValueError):
    """The data file breaks one of its own rules (missing source, unreadable number)."""


def _resolve(node, path, sourced):
    """Return node with pi expressions turned into floats; check that every number has a source above it."""
    if isinstance(node, dict):
        here = sourced
        for key, value in node.items():
            if key.endswith("source"):
                if not isinstance(value, str) or not value.startswith(SOURCE_PREFIXES):
                    raise DataError("%s.%s: a source starts with one of %s" % (path, key, SOURCE_PREFIXES))
                here = True
        return {k: (v if k.endswith("source") else _resolve(v, "%s.%s" % (path, k), here)) for k, v in node.items()}
    if isinstance(node, list):
        return [_resolve(v, "%s[%d]" % (path, i), sourced) for i, v in enumerate(node)]
    if isinstance(node, str):
        m = _PI_EXPR.match(node)
        if m:
            node = (-1.0 if m.group(1) else 1.0) * (math.pi / int(m.group(2)) if m.group(2) else math.pi)
        elif _LOOKS_NUMERIC.match(node):
            raise DataError("%s: %r is read as text by YAML; write the number with a '.' and a signed exponent"
                            % (path, node))
        else:
            return node
    if isinstance(node, (int, float)) and not isinstance(node, bool) and not sourced:
        raise DataError("%s: number without a source" % path)
    return node


def load(path=DATA_FILE):
    """The data file as nested dicts and lists (numbers as int/float, angles resolved)."""
    with open(path) as f:
        raw = yaml.safe_load(f)
    return _resolve(raw, os.path.basename(path), False)
