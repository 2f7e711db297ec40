# The gym-style environments: the Gymnasium API (checked by gymnasium's own check_env where gymnasium is
# installed, by env_checker.check_env_api everywhere), bad input, and that the tasks can be solved through them.
import importlib.util

import numpy as np
import pytest
from env_checker import check_env_api

import compliant_control as cc
from compliant_control import env as envs
from compliant_control.env import Box, FrankReachEnv, PinInsertionEnv, ResetNeeded

HAVE_GYMNASIUM = importlib.util.find_spec("gymnasium") is not None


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


def test_reach_env_greedy_policy_on_the_tool_solves_the_task_on_three_seeds():
    # The action is a displacement from where the tool is: clip(goal - tool) is the obvious policy (with the
    # action moving an accumulated target it wound up and oscillated: 0 of 3 seeds solved in 200 steps).
    env = FrankReachEnv()
    for seed in range(3):
        obs, info = env.reset(seed=seed)
        terminated = truncated = False
        while not (terminated or truncated):
            tool, goal = obs[14:17], obs[20:23]
            action = np.clip(goal - tool, -env.max_step, env.max_step)
            obs, reward, terminated, truncated, info = env.step(action)
            np.testing.assert_allclose(obs[17:20], tool + action, atol=1e-12)  # the target commanded
        assert terminated, f"seed {seed}: {info['distance']:.4f} m from the goal after {env.max_episode_steps} steps"


@pytest.fixture(scope="module", params=[FrankReachEnv, PinInsertionEnv])
def env(request):
    return request.param()


@pytest.mark.parametrize("action, reason", [
    ([np.nan, 0.0, 0.0], "finite"), ([0.0, np.inf, 0.0], "finite"), ([0.0, 0.0], r"shape \(3,\)"),
    (np.zeros((1, 3)), r"shape \(3,\)"), (["a", "b", "c"], "3 numbers"), (None, "shape"),
])
def test_a_bad_action_is_refused_before_it_changes_the_env(env, action, reason):
    # A NaN action used to be added to the target before anything looked at it: every later step() raised
    # until reset(). Refused first, the episode goes on as if the bad call had not been made.
    obs, start = env.reset(seed=2)
    cycles = env.sim.cycles
    with pytest.raises(ValueError, match=f"step: action .*{reason}"):
        env.step(action)
    assert env.sim.cycles == cycles
    after, reward, terminated, truncated, info = env.step(np.zeros(3))
    assert env.sim.cycles == cycles + env.control_steps and np.all(np.isfinite(after)) and np.isfinite(reward)
    assert info["status"]["control_status"] == cc.ControlStatus.ok
    if isinstance(env, FrankReachEnv):
        np.testing.assert_allclose(after[17:20], obs[14:17], atol=1e-4)  # the zero action: target = tool
    else:
        np.testing.assert_array_equal(info["tip_target"], start["tip_target"])  # the target did not move


def test_step_before_reset_says_call_reset_first():
    for cls in (FrankReachEnv, PinInsertionEnv):
        env = cls()
        with pytest.raises(ResetNeeded, match=r"call reset\(\) first"):
            env.step(np.zeros(3))
        assert issubclass(ResetNeeded, RuntimeError)
        env.reset(seed=0)
        env.step(np.zeros(3))  # and then it runs


def test_spaces_are_float64_like_the_observations():
    # gymnasium's Box defaults to float32 and its contains() rejects float64 arrays; the fallback Box does the
    # same, so the envs must (and do) ask for float64 whichever Box they get.
    default = Box(-1.0, 1.0, shape=(3,))
    assert default.dtype == np.float32 and np.zeros(3) not in default and np.zeros(3, np.float32) in default
    for cls in (FrankReachEnv, PinInsertionEnv):
        env = cls()
        assert env.observation_space.dtype == env.action_space.dtype == np.float64
        obs, _ = env.reset(seed=0)
        assert obs.dtype == np.float64 and obs in env.observation_space
        assert env.action_space.sample().dtype == np.float64


def test_gymnasium_attributes_seeding_and_render_modes():
    env = FrankReachEnv(control_steps=10)
    assert env.unwrapped is env and env.spec is None
    assert env.metadata["render_modes"] == ["rgb_array"] and env.metadata["render_fps"] == pytest.approx(100.0)
    assert FrankReachEnv.metadata["render_fps"] == 50  # the class's, for the default 20 periods per step
    env.reset(seed=7)
    assert isinstance(env.np_random, np.random.Generator)
    goal = env.goal.copy()
    np.testing.assert_array_equal(FrankReachEnv().reset(seed=7)[0][20:], goal)  # the goal comes from np_random
    np.testing.assert_array_equal(env.reset(seed=7)[0][20:], goal)
    assert not np.array_equal(env.reset(seed=8)[0][20:], goal)
    for seed in (-1, 2**31, 1.5, True, "3"):
        with pytest.raises(ValueError, match="reset: seed must be"):
            env.reset(seed=seed)
    assert env.render() is None  # no render_mode
    with pytest.raises(ValueError, match="render_mode must be None or 'rgb_array', got 'human'"):
        FrankReachEnv(render_mode="human")
    assert envs.register_envs() == (list(envs.ENV_IDS) if HAVE_GYMNASIUM else [])


@pytest.mark.skipif(not cc.HAVE_RENDERER, reason="this build has no renderer")
def test_rgb_array_render_mode_returns_frames():
    env = PinInsertionEnv(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8 and frame.std() > 1.0


def test_the_envs_keep_the_gymnasium_env_contract(env):
    check_env_api(env)


def test_the_env_checker_catches_what_it_checks():
    # The checker's own power: an env with gymnasium's float32 default space, one that does not seed
    # np_random in reset(), one whose step() returns a 4-tuple.
    class Float32Space(FrankReachEnv):
        def __init__(self):
            super().__init__()
            self.observation_space = Box(-np.inf, np.inf, shape=(23,))

    class Unseeded(FrankReachEnv):
        def reset(self, *, seed=None, options=None):
            return super().reset(seed=None, options=options)

    class OldStepApi(FrankReachEnv):
        def step(self, action):
            obs, reward, terminated, truncated, info = super().step(action)
            return obs, reward, terminated or truncated, info

    for cls, message in ((Float32Space, "dtype"), (Unseeded, "np_random"), (OldStepApi, "expected \\(obs, reward")):
        with pytest.raises(AssertionError, match=message):
            check_env_api(cls())


@pytest.mark.skipif(not HAVE_GYMNASIUM, reason="gymnasium is not installed (Debian 12 has no package; "
                                               "pip install gymnasium to run gymnasium's own check_env)")
@pytest.mark.parametrize("env_id", sorted(envs.ENV_IDS))
def test_gymnasium_check_env_passes_on_the_registered_envs(env_id):  # pragma: no cover
    import gymnasium
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(env_id)
    assert isinstance(env.unwrapped, getattr(envs, envs.ENV_IDS[env_id])) and env.unwrapped.spec.id == env_id
    check_env(env.unwrapped)
    env.close()
