# Bad arguments raise a ValueError / TypeError that names the argument (issue 19 item 10), not pybind11's
# generic "incompatible function arguments" or "Unable to cast Python instance to C++ type"; and the joint
# array dtypes: any real dtype is converted to float64, bool is refused (python/README.md says so).
import numpy as np
import pytest

import compliant_control as cc


@pytest.fixture(scope="module")
def gen3():
    return cc.Gen3Sim()


@pytest.mark.parametrize("n, error, text", [
    (-1, ValueError, r"step: n: expected an integer >= 0, got -1"),
    (1.5, TypeError, r"step: n: expected an integer, got float"),
    (True, TypeError, r"step: n: expected an integer, got bool"),
    ("3", TypeError, r"step: n: expected an integer, got str"),
])
def test_step_count_is_checked(gen3, n, error, text):
    with pytest.raises(error, match=text):
        gen3.step(n)


def test_step_takes_numpy_integers(gen3):
    assert gen3.step(np.int64(3)) == 3 and gen3.step(np.uint8(2)) == 2 and gen3.step(0) == 0


@pytest.mark.parametrize("seed, error, text", [
    (-1, ValueError, r"reset: seed: expected an integer in \[0, 2\*\*31\), got -1"),
    (2**31, ValueError, r"reset: seed: expected an integer in \[0, 2\*\*31\)"),
    (0.5, TypeError, r"reset: seed: expected an integer, got float"),
])
def test_reset_seed_is_checked(gen3, seed, error, text):
    with pytest.raises(error, match=text):
        gen3.reset(seed=seed)
    gen3.reset(seed=np.int32(4))
    assert gen3.seed == 4


@pytest.mark.parametrize("seed, error", [(-1, ValueError), (1.5, TypeError), (True, TypeError)])
def test_constructor_seed_is_checked(seed, error):
    with pytest.raises(error, match="seed"):
        cc.Gen3Sim(seed=seed)


@pytest.mark.parametrize("plant, error, text", [
    ({"torque_noise_std": "high"}, TypeError, r"plant: torque_noise_std: expected a number, got str"),
    ({"torque_noise_std": True}, TypeError, r"plant: torque_noise_std: expected a number, got bool"),
    ({"torque_noise_std": 1j}, TypeError, r"plant: torque_noise_std: expected a number, got complex"),
    ({"substeps": 2.5}, ValueError, r"plant: substeps: expected an integer"),
    ({"flexible_joints": 1}, TypeError, r"plant: flexible_joints: expected True or False, got int"),
    ({"model": 3}, TypeError, r"plant: model: expected a string, got int"),
    ({"preset": None}, TypeError, r"plant: preset: expected a string, got NoneType"),
    ({1: 0.0}, TypeError, r"plant: option names are strings, got int"),
])
def test_plant_dict_types_name_the_key(plant, error, text):
    with pytest.raises(error, match=text):
        cc.Gen3Sim(plant=plant)


def test_plant_dict_takes_numpy_scalars():
    s = cc.Gen3Sim(plant={"torque_noise_std": np.float32(0.0), "substeps": np.int64(1), "flexible_joints": np.bool_(False)})
    assert s.step(2) == 2


def test_joint_array_dtypes(gen3):
    q = gen3.observe()["arms"]["arm"]["q"]
    for dtype in (np.float32, np.float16, np.int32, np.int64, np.uint8):
        gen3.send_setpoint("arm", q.astype(dtype))  # converted to float64 (integers: whole radians)
    gen3.send_setpoint("arm", list(q))  # sequences of numbers too
    with pytest.raises(TypeError, match=r"q: expected real numbers, got bool"):
        gen3.send_setpoint("arm", np.zeros(7, dtype=bool))
    with pytest.raises(TypeError, match=r"q: expected real numbers, got complex128"):
        gen3.send_setpoint("arm", q.astype(complex))
