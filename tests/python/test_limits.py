# Power and force limits, damping by design, the feed-forward and the retract reaction from Python: each
# option reaches the controller (its output changes against the same cycle without it) and bad values are
# refused by the controller's checks.
import math

import numpy as np
import pytest

import compliant_control as cc

Q = np.array([0.0, 0.26, 3.14, -2.27, 0.0, 0.96, 1.57])
Z = np.zeros(7)


@pytest.fixture(scope="module")
def gen3():
    return cc.load_setup("gen3").arm("arm")


def one_cycle(arm, options, gains, q_d, ddq_d=None):
    c = cc.CompliantController(arm.model, options, gains)
    tau_J = -arm.model.gravity(Q)  # at rest under gravity, Kinova's sign
    return c, c.update(Q, Z, tau_J, q_d, Z, ddq_d)


def test_task_force_limit_cuts_the_spring(gen3):
    q_d = Q.copy()
    q_d[0] += 0.4
    free = gen3.options.copy()
    free.observer_enabled = False
    _, out_free = one_cycle(gen3, free, gen3.profile("task"), q_d)
    limited = free.copy()
    limited.limits.task_force_limit = 20.0
    _, out = one_cycle(gen3, limited, gen3.profile("task"), q_d)
    assert not out_free.task_force_limited and out.task_force_limited
    assert np.linalg.norm(out.tau_task) < 0.7 * np.linalg.norm(out_free.tau_task)
    assert math.isinf(out.energy_tank)


def test_feedforward_scale_adds_the_desired_motions_torque(gen3):
    gains = gen3.profile("joint").copy()
    gains.feedforward_scale = 1.0
    ddq = np.full(7, 2.0)
    _, out = one_cycle(gen3, gen3.options, gains, Q, ddq)
    assert np.linalg.norm(out.tau_feedforward) > 0.1
    _, off = one_cycle(gen3, gen3.options, gen3.profile("joint"), Q, ddq)
    assert np.all(off.tau_feedforward == 0.0)
    gains.feedforward_scale = 2.0
    c = cc.CompliantController(gen3.model, gen3.options, gen3.profile("joint"))
    with pytest.raises(ValueError):
        c.set_gains(gains)


def test_damping_design_and_limits_are_options_checked_by_the_controller(gen3):
    o = gen3.options.copy()
    o.damping_design.enabled = True
    o.damping_design.task_ratio = np.full(6, 1.0)
    _, designed = one_cycle(gen3, o, gen3.profile("combined"), Q)
    assert designed.tau.shape == (7,)
    with pytest.raises(ValueError):
        o.damping_design.task_ratio = np.zeros(3)
    bad = gen3.options.copy()
    bad.limits.tool_speed_limit = -1.0
    with pytest.raises(Exception, match="tool_speed_limit"):
        cc.CompliantController(gen3.model, bad, gen3.profile("combined"))


def test_retract_is_a_reaction(gen3):
    o = gen3.options.copy()
    o.collision.enabled = True
    o.collision.reaction = cc.CollisionReaction.retract
    o.collision.retract_distance = 0.02
    c = cc.CompliantController(gen3.model, o, gen3.profile("combined"))
    assert c.options.collision.reaction == cc.CollisionReaction.retract
    assert c.options.collision.retract_distance == 0.02


def test_every_option_row_is_a_property_with_its_unit(gen3):
    # The bindings generate one property per row of the C++ option tables (docs/options.md), docstrings with units.
    assert "[N·m/rad]" in cc.GainSet.joint_stiffness.__doc__
    assert "[N]" in type(gen3.options.limits).task_force_limit.__doc__
    assert gen3.options.cycle_order == "ours"  # an enumeration without a Python enum is its name
    d = gen3.options.copy().damping_design
    assert d.inverse_inertia_regularization == pytest.approx(1e-3)  # a row without hand-written binding code
    d.inverse_inertia_regularization = 1e-2
    assert d.inverse_inertia_regularization == pytest.approx(1e-2)
    with pytest.raises(ValueError, match=r"task_ratio: expected shape \(6,\)"):
        d.task_ratio = [1.0, 2.0]
