# tests/python: the compliant_control package from the build tree (ctest sets PYTHONPATH=<build>/python and
# COMPLIANT_BUILD_DIR). Run: cd build && ctest -L python, or
#   PYTHONPATH=build/python COMPLIANT_BUILD_DIR=build /usr/bin/python3 -m pytest tests/python
import os
import pathlib

import pytest

import compliant_control as cc

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
PARITY_SCENARIO = HERE / "data" / "parity.yaml"


def build_dir():
    d = os.environ.get("COMPLIANT_BUILD_DIR")
    if not d:
        pytest.skip("COMPLIANT_BUILD_DIR is not set (ctest sets it)")
    return pathlib.Path(d)


@pytest.fixture(scope="session")
def frank_setup():
    return cc.load_setup("frank")


@pytest.fixture(scope="module")
def sim():
    """One commanded Frank (no scenario targets) per test module; tests reset() it as they need. On the ideal
    plant: these tests check what the binding does (periods, commands reaching the arm) to tight bounds, which
    the realistic plant's period jitter and model error would blur (test_realistic_plant_by_default checks it)."""
    return cc.FrankSim("tracking", targets=False, preset="ideal")
