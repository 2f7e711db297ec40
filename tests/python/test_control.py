# RobotModel, load_setup and CompliantController from Python: shapes, dtypes, the C++ errors, properties.
import numpy as np
import pytest

import compliant_control as cc

from conftest import ROOT

URDF = """<robot name="planar">
  <link name="base"/><link name="l1"><inertial><mass value="1"/><origin xyz="0.5 0 0"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <joint name="fixed" type="fixed"><parent link="l1"/><child link="tip"/><origin xyz="1 0 0"/></joint>
</robot>"""


def test_model_from_string_matches_the_planar_arm():
    m = cc.RobotModel.from_urdf_string(URDF, "base", "tip")
    assert m.dof == 1 and m.joint_names == ["j1"]
    for a in (0.0, 0.3, -1.2):
        T = m.fk(np.array([a]))
        assert T.shape == (4, 4) and T.dtype == np.float64
        np.testing.assert_allclose(T[:3, 3], [np.cos(a), np.sin(a), 0.0], atol=1e-12)
        J = m.jacobian([a])
        np.testing.assert_allclose(J[:, 0], [-np.sin(a), np.cos(a), 0, 0, 0, 1], atol=1e-12)
    # Gravity along -z, axis along z: no torque; the model's gravity vector is the URDF's.
    np.testing.assert_allclose(m.gravity([0.4]), [0.0], atol=1e-12)
    np.testing.assert_allclose(m.gravity_acceleration, [0, 0, -9.81])


def test_jacobian_is_the_derivative_of_fk(frank_setup):
    m = frank_setup.arm("left").model
    rng = np.random.default_rng(3)
    q = 0.5 * rng.standard_normal(m.dof)
    J = m.jacobian(q)
    assert J.shape == (6, m.dof)
    h = 1e-7
    for j in range(m.dof):
        dq = np.zeros(m.dof)
        dq[j] = h
        dp = (m.fk(q + dq)[:3, 3] - m.fk(q - dq)[:3, 3]) / (2 * h)
        np.testing.assert_allclose(J[:3, j], dp, atol=1e-6)


def test_model_from_file_and_its_errors():
    m = cc.RobotModel.from_urdf_file(str(ROOT / "models" / "gen3.urdf"), "base_link", "end_effector_link")
    assert m.dof == 7 and m.gravity(np.zeros(7)).shape == (7,)
    with pytest.raises(cc.ModelError, match="no link 'nowhere'"):
        cc.RobotModel.from_urdf_file(str(ROOT / "models" / "gen3.urdf"), "base_link", "nowhere")
    with pytest.raises(ValueError, match="could not be parsed"):  # ModelError is a ValueError
        cc.RobotModel.from_urdf_string("<robot", "a", "b")


@pytest.mark.parametrize("bad, error, message", [
    (np.zeros(6), ValueError, r"q: expected shape \(7,\), got \(6,\)"),
    (np.zeros((7, 1)), ValueError, r"q: expected shape \(7,\), got \(7, 1\)"),
    (np.zeros(7, dtype=complex), TypeError, "q: expected real numbers, got complex128"),
    (np.array(["a"] * 7), TypeError, "q: expected real numbers"),
    (np.full(7, np.nan), ValueError, r"q\[0\] is not finite"),
])
def test_bad_arrays_raise_naming_the_argument(frank_setup, bad, error, message):
    m = frank_setup.arm("left").model
    for f in (m.fk, m.jacobian, m.gravity):
        with pytest.raises(error, match=message):
            f(bad)


def test_other_real_dtypes_and_sequences_are_converted(frank_setup):
    m = frank_setup.arm("left").model
    q = np.array([0, 1, 0, -1, 0, 1, 0])
    ref = m.gravity(q.astype(np.float64))
    np.testing.assert_array_equal(m.gravity(q), ref)  # int64
    np.testing.assert_array_equal(m.gravity(list(q)), ref)
    np.testing.assert_allclose(m.gravity(q.astype(np.float32)), ref)
    strided = np.zeros(14)
    strided[::2] = q
    np.testing.assert_array_equal(m.gravity(strided[::2]), ref)  # non-contiguous view


def test_load_setup_and_its_errors(tmp_path, frank_setup):
    assert [a.name for a in frank_setup.arms] == ["left", "right"]
    arm = frank_setup.arm("right")
    assert set(arm.profiles) >= {"joint", "task", "combined"}
    assert arm.profile("combined").joint_stiffness.shape == (7,)
    assert arm.profile("combined").task_stiffness.shape == (6, 6)
    with pytest.raises(cc.ConfigError, match="no arm 'middle'; arms are: left, right"):
        frank_setup.arm("middle")
    with pytest.raises(cc.ConfigError, match="has no gain profile 'wobbly'"):
        arm.profile("wobbly")
    bad = tmp_path / "bad.yaml"
    bad.write_text((ROOT / "config" / "gen3.yaml").read_text().replace("urdf: ../models/", f"urdf: {ROOT}/models/")
                   .replace("torque_rate_limit: 1000", "torque_rate_limit: fast"))
    with pytest.raises(ValueError, match=r"bad.yaml:\d+: options.torque_rate_limit"):
        cc.load_setup(str(bad))
    with pytest.raises(cc.ConfigError, match="cannot open controller configuration"):
        cc.load_setup(str(tmp_path / "missing.yaml"))


def test_controller_update_shapes_status_and_terms(frank_setup):
    arm = frank_setup.arm("left")
    c = cc.CompliantController(arm)
    m = arm.model
    q = np.array([0.0, 0.26, 3.14, -2.27, 0.0, 0.96, 1.57])
    tau_J = -m.gravity(q)  # Kinova sign: the sensor reads -tau_link
    z = np.zeros(7)
    c.start(q, z, tau_J)
    out = c.update(q, z, tau_J, q + 1e-4, dt=0.001)  # small: the first command is rate limited from g
    for name in ("tau", "tau_joint", "tau_task", "tau_friction", "gravity", "tau_velocity"):
        v = getattr(out, name)
        assert v.shape == (7,) and v.dtype == np.float64 and np.all(np.isfinite(v))
    assert out.status == cc.ControlStatus.ok
    np.testing.assert_allclose(out.gravity, m.gravity(q), atol=1e-12)
    # The command is the sum of its terms (nothing saturated or limited here).
    assert not (out.saturated or out.rate_limited)
    np.testing.assert_allclose(out.tau, out.tau_joint + out.tau_task + out.tau_friction + out.gravity
                               + out.tau_velocity, atol=1e-9)
    # The joint term pulls towards q_d.
    assert np.all(out.tau_joint > 0)
    with pytest.raises(ValueError, match=r"q_d: expected shape \(7,\), got \(3,\)"):
        c.update(q, z, tau_J, np.zeros(3))


def test_controller_nan_gives_the_safe_command_as_in_cpp(frank_setup):
    arm = frank_setup.arm("left")
    c = cc.CompliantController(arm)
    q = np.array([0.0, 0.26, 3.14, -2.27, 0.0, 0.96, 1.57])
    z = np.zeros(7)
    c.update(q, z, z, q)
    bad = q.copy()
    bad[2] = np.nan
    out = c.update(bad, z, z, q)
    assert out.status == cc.ControlStatus.non_finite_input and out.status.is_fault
    assert out.status.description == "NaN or Inf in the state or target"
    assert np.all(np.isfinite(out.tau)) and c.fault_count == 1


def test_set_gains_and_blend(frank_setup):
    arm = frank_setup.arm("left")
    c = cc.CompliantController(arm, "joint")
    g = arm.profile("joint").copy()
    g.joint_stiffness = 2 * g.joint_stiffness
    c.set_gains(g, 0.0)
    q = np.array([0.0, 0.26, 3.14, -2.27, 0.0, 0.96, 1.57])
    z = np.zeros(7)
    c.update(q, z, z, q)
    np.testing.assert_allclose(c.active_gains.joint_stiffness, g.joint_stiffness)
    with pytest.raises(ValueError, match="does not have the controller's shape"):
        c.set_gains(cc.GainSet(3))
    with pytest.raises(ValueError, match=r"joint_stiffness: expected shape \(n,\)"):
        g.joint_stiffness = np.zeros((2, 2))
    c.set_blend(1.0, 0.0)
    c.update(q, z, z, q)
    np.testing.assert_allclose(c.active_gains.task_stiffness, arm.profile(arm.blend_task_profile).task_stiffness)


def test_outputs_do_not_alias_the_controllers_storage(frank_setup):
    c = cc.CompliantController(frank_setup.arm("left"))
    q = np.array([0.0, 0.26, 3.14, -2.27, 0.0, 0.96, 1.57])
    z = np.zeros(7)
    first = c.update(q, z, z, q)
    tau = first.tau.copy()
    assert not first.tau.flags.writeable  # a read-only view into the output object
    c.update(q + 0.05, z, z, q)  # the controller's own output changes ...
    np.testing.assert_array_equal(first.tau, tau)  # ... the earlier output object does not
    assert not np.array_equal(c.last_output.tau, tau)
