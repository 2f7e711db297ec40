# The gym-style environments: the Gymnasium API shape, and that the tasks can be solved through them.
import numpy as np

from compliant_control.env import Box, FrankReachEnv, PinInsertionEnv


def test_reach_env_api_and_a_proportional_policy_reaches_the_goal():
    env = FrankReachEnv(max_episode_steps=150)
    obs, info = env.reset(seed=3)
    assert obs.shape == env.observation_space.shape == (23,) and obs.dtype == np.float64
    assert env.action_space.shape == (3,) and isinstance(env.action_space, Box)
    assert info["distance"] > env.tolerance
    np.testing.assert_array_equal(obs[20:], env.goal)
    a = env.action_space.sample()
    assert env.action_space.contains(a)
    terminated = truncated = False
    steps = 0
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(obs[20:] - obs[17:20])  # goal - target, clipped
        assert reward == -info["distance"]
        steps += 1
    assert terminated and not truncated, f"distance {info['distance']:.4f} m after {steps} steps"
    assert info["status"]["reference_source_active"]


def test_reach_env_truncates_and_a_zero_action_does_not_move_the_tool():
    env = FrankReachEnv(max_episode_steps=5)
    obs, info = env.reset(seed=1)
    start = obs[14:17].copy()
    for k in range(5):
        obs, reward, terminated, truncated, info = env.step(np.zeros(3))
        assert truncated == (k == 4) and not terminated
    assert np.linalg.norm(obs[14:17] - start) < 1e-3


def centre_and_descend(obs):
    """Centre the pin tip over the believed hole (obs[21:23]: tip - estimated hole) and go down 0.5 mm a step."""
    e = obs[21:]
    return np.array([-0.5 * e[0], -0.5 * e[1], -0.0005])


def test_pin_insertion_env_goes_in_when_the_hole_is_where_believed():
    env = PinInsertionEnv(hole_error=0.0, max_episode_steps=60)
    obs, info = env.reset(seed=0)
    assert obs.shape == env.observation_space.shape == (24,)
    # After the scripted approach the tip hovers 5 mm above the estimated hole top.
    np.testing.assert_allclose(obs[21:], [0, 0, env.hover], atol=1.5e-3)
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(centre_and_descend(obs))
    assert terminated and info["success"] and info["depth"] >= env.success_depth
    assert np.linalg.norm(info["contact_force"]) < 50.0


def test_pin_insertion_env_the_same_policy_fails_on_a_misplaced_hole():
    # The ideal plant: on the realistic one the tip rests ~2 mm off where the model puts it, so whether a hole
    # 2.5 mm away is reached depends on the robot drawn.
    env = PinInsertionEnv(hole_error=0.003, max_episode_steps=40, preset="ideal")
    for seed in range(20):  # the first episode whose hole is beyond the chamfer's reach (~1.75 mm)
        obs, info = env.reset(seed=seed)
        if info["lateral_error"] > 2.5e-3:
            break
    assert info["lateral_error"] > 2.5e-3
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = env.step(centre_and_descend(obs))
    assert truncated and not info["success"] and info["depth"] < 1e-3
    assert np.linalg.norm(info["contact_force"]) > 1.0  # on the block, next to the hole
