# The gain rules at both Python doors (issue 19, items 1 and 2): FrankSim.set_gains and CompliantController
# (constructor, set_gains) refuse a gain set that breaks them with a ValueError naming the field, the element
# and the value, and the arm keeps its gains (and stays where it is).
import numpy as np
import pytest

import compliant_control as cc


@pytest.fixture(scope="module")
def frank_setup():
    return cc.load_setup("frank")


def test_frank_sim_refuses_a_negative_task_stiffness_and_the_arm_stays_put(frank_setup):
    sim = cc.FrankSim("tracking", targets=False, preset="ideal")
    sim.reset(seed=0)
    sim.step(200)
    before = sim.observe()["arms"]["left"]
    g = frank_setup.arm("left").profile("combined").copy()
    g.task_stiffness = -1000.0 * np.eye(6)
    with pytest.raises(ValueError, match=r"task_stiffness: not positive semi-definite \(eigenvalue -1000\)"):
        sim.set_gains("left", g, 0.0)
    peak_speed = 0.0
    for _ in range(20):  # 2 s, as the issue ran it
        sim.step(100)
        peak_speed = max(peak_speed, float(np.max(np.abs(sim.observe()["arms"]["left"]["dq"]))))
    after = sim.observe()["arms"]["left"]
    moved = np.linalg.norm(after["tool_pose"]["position"] - before["tool_pose"]["position"])
    assert moved < 2e-3, f"the tool moved {moved * 1e3:.1f} mm"
    assert peak_speed < 0.05, f"|dq| reached {peak_speed:.3f} rad/s"
    assert after["status"]["control_status"] == cc.ControlStatus.ok
    assert after["status"]["commands_rejected"] == before["status"]["commands_rejected"]


@pytest.mark.parametrize(
    "field, value, reason",
    [
        ("gravity_scale", 2.0, r"gravity_scale: 2 is outside \[0, 1\]"),
        ("feedforward_scale", -1.0, r"feedforward_scale: -1 is outside \[0, 1\]"),
    ],
)
def test_frank_sim_refuses_scales_outside_0_1_with_the_real_reason(frank_setup, field, value, reason):
    sim = cc.FrankSim("tracking", targets=False, preset="ideal")
    g = frank_setup.arm("right").profile("combined").copy()
    setattr(g, field, value)
    with pytest.raises(ValueError, match=reason):
        sim.set_gains("right", g)
    sim.step(5)
    assert sim.observe()["arms"]["right"]["status"]["commands_rejected"] == 0  # refused when sent, not in the loop


def test_compliant_controller_refuses_negative_gains_naming_them(frank_setup):
    arm = frank_setup.arm("left")
    c = cc.CompliantController(arm, "combined")
    before = c.active_gains
    g = arm.profile("combined").copy()
    d = g.joint_damping.copy()
    d[2] = -1.0
    g.joint_damping = d
    with pytest.raises(ValueError, match=r"joint_damping\[2\]: -1 is outside \[0, 10000\]"):
        c.set_gains(g, 0.0)
    np.testing.assert_array_equal(c.active_gains.joint_damping, before.joint_damping)
    g = arm.profile("combined").copy()
    g.gravity_scale = 2.0
    with pytest.raises(ValueError, match=r"gravity_scale: 2 is outside \[0, 1\]") as refused:
        c.set_gains(g)
    assert "shape" not in str(refused.value) and "non-finite" not in str(refused.value)

    for field, spoil, reason in [
        ("task_stiffness", lambda g: -1000.0 * np.eye(6), r"task_stiffness: not positive semi-definite"),
        ("joint_stiffness", lambda g: -g.joint_stiffness, r"joint_stiffness\[0\]: -6.5 is outside"),
        ("joint_damping", lambda g: -g.joint_damping, r"joint_damping\[0\]: -1.8 is outside"),
    ]:
        g = arm.profile("combined").copy()
        setattr(g, field, spoil(g))
        with pytest.raises(ValueError, match=reason):
            c.set_gains(g)
        with pytest.raises(ValueError, match=reason):
            cc.CompliantController(arm.model, arm.options, g)
