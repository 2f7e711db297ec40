# The Python package against the C++ programs, on the same inputs:
#   * FrankSim(targets=True) stepped one cycle at a time from Python gives compliant_sim's per-cycle
#     torques and joint angles (log.csv, 7 significant digits);
#   * run_scenario() gives compliant_sim's metrics.json (10 significant digits) to 1e-9;
#   * CompliantController.update() over a recorded CSV gives compliant_replay's output (10 digits) to 1e-9.
import csv
import json
import subprocess

import numpy as np
import pytest

import compliant_control as cc

from conftest import PARITY_SCENARIO, ROOT, build_dir

TIMING = {"realtime_factor", "controller_us_p50", "controller_us_p99", "cycle_us_p50", "cycle_us_p99",
          "physics_us_per_cycle", "loop_us_per_cycle"}  # wall-clock figures: differ from run to run


@pytest.fixture(scope="module")
def cpp_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cpp_run")
    subprocess.run([str(build_dir() / "compliant_sim"), "run", str(PARITY_SCENARIO), "--out", str(out),
                    "--no-plots", "--quiet"], check=True, capture_output=True, timeout=120)
    with open(out / "log.csv") as f:
        rows = list(csv.DictReader(f))
    with open(out / "metrics.json") as f:
        metrics = json.load(f)
    return rows, metrics


def log_columns(rows, arm, field):
    return np.array([[float(r[f"{arm}.{field}.{j}"]) for j in range(7)] for r in rows])


def python_cycles(seed=0, chunks=None):
    """Per-cycle t, tau and q of both arms, stepping FrankSim one cycle (or `chunks`) at a time."""
    sim = cc.FrankSim(str(PARITY_SCENARIO), targets=True, seed=seed)
    total = int(round(sim.duration / sim.period))
    t, tau, q = [], {"left": [], "right": []}, {"left": [], "right": []}
    while sim.cycles < total:
        sim.step(1)
        o = sim.observe()
        t.append(o["time"])
        for arm in ("left", "right"):
            tau[arm].append(o["arms"][arm]["tau"])
            q[arm].append(o["arms"][arm]["q"])
    return np.array(t), {a: np.array(v) for a, v in tau.items()}, {a: np.array(v) for a, v in q.items()}


def test_per_cycle_torques_match_compliant_sim(cpp_run):
    rows, _ = cpp_run
    t, tau, q = python_cycles()
    assert len(rows) == len(t) == 1500
    np.testing.assert_allclose(t, [float(r["t"]) for r in rows], rtol=1e-6, atol=1e-9)
    for arm in ("left", "right"):
        # log.csv keeps 7 significant digits: |x| <= 100 N·m gives an absolute error < 5e-5.
        np.testing.assert_allclose(tau[arm], log_columns(rows, arm, "tau"), rtol=1e-6, atol=5e-5)
        np.testing.assert_allclose(q[arm], log_columns(rows, arm, "q"), rtol=1e-6, atol=1e-6)
    # The comparison can tell runs apart: the push and the blend change moved the torques by far more.
    assert np.ptp(tau["right"], axis=0).max() > 1.0 and np.ptp(tau["left"], axis=0).max() > 1.0


def test_another_seed_does_not_match(cpp_run):
    """The tolerance above is tight enough to see the sensor noise of another seed."""
    rows, _ = cpp_run
    _, tau, _ = python_cycles(seed=1)
    assert np.max(np.abs(tau["left"] - log_columns(rows, "left", "tau"))) > 1e-3


def test_metrics_match_compliant_sim(cpp_run):
    _, cpp = cpp_run
    py = cc.run_scenario(str(PARITY_SCENARIO))["metrics"]
    assert set(py) == set(cpp)
    compared = [k for k in cpp if k not in TIMING]
    assert {"joint_rmse_rad", "tool_rmse_mm"} <= set(compared)
    for k in compared:
        assert py[k] == pytest.approx(cpp[k], rel=1e-9, abs=1e-12), k


def test_controller_matches_compliant_replay(tmp_path, frank_setup):
    # A recording of the simulated left arm (sine target, noisy sensor), replayed through both.
    sim = cc.FrankSim(str(PARITY_SCENARIO), targets=True)
    rows = []
    for _ in range(400):
        sim.step(1)
        o = sim.observe()
        a = o["arms"]["left"]
        rows.append([o["time"], *a["q_d"], *a["dq_d"], *a["q"], *a["dq"], *a["tau_J"]])
    states = tmp_path / "states.csv"
    with open(states, "w") as f:
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")
    out = tmp_path / "torques.csv"
    subprocess.run([str(build_dir() / "compliant_replay"), "--config", str(ROOT / "config" / "frank.yaml"),
                    "--arm", "left", "--input", str(states), "--output", str(out)], check=True,
                   capture_output=True, timeout=60)
    with open(out) as f:
        cpp = list(csv.DictReader(f))
    arm = frank_setup.arm("left")
    c = cc.CompliantController(arm.model, arm.options, arm.profile(arm.initial_profile))
    prev = None
    for r, ref in zip(rows, cpp):
        v = np.array(r[1:]).reshape(5, 7)
        dt = arm.options.nominal_period if prev is None else r[0] - prev
        prev = r[0]
        out_py = c.update(v[2], v[3], v[4], v[0], v[1], dt=dt)
        for name, col in (("tau", "tau"), ("tau_joint", "tau_joint"), ("tau_friction", "tau_friction"),
                          ("tau_task", "tau_task"), ("gravity", "gravity")):
            expected = [float(ref[f"{col}_{j}"]) for j in range(1, 8)]
            np.testing.assert_allclose(getattr(out_py, name), expected, rtol=1e-9, atol=1e-9, err_msg=name)
    assert len(cpp) == len(rows)
