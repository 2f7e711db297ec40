"""check_env_api: the Gymnasium Env contract checked without gymnasium (Debian 12 has no package), the same
ground gymnasium.utils.env_checker.check_env covers: the spaces (shape, a dtype equal to what the env
returns, observations inside them), reset()'s keyword-only seed/options and (obs, info), seeding
determinism (the same seed: the same observations and the same np_random state; another seed: another
state), step()'s five-tuple and its types, step determinism, render() against render_mode and metadata, and
the attributes (np_random, unwrapped, spec, metadata["render_fps"]). Assertion messages say what was wrong.
"""

import inspect
import numbers

import numpy as np


def same(a, b):
    """Exact equality of observations / infos (nested dicts, lists, arrays; NaN equals NaN), types included."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
    if isinstance(a, float) and np.isnan(a):
        return np.isnan(b)
    return bool(a == b)


def _rng_state(env):
    return env.unwrapped.np_random.bit_generator.state


def _check_obs(env, obs, where):
    space = env.observation_space
    assert isinstance(obs, np.ndarray), f"{where}: the observation is a {type(obs)}, expected a numpy array"
    assert obs.dtype == space.dtype, f"{where}: observation dtype {obs.dtype}, observation_space's {space.dtype}"
    assert obs.shape == space.shape, f"{where}: observation shape {obs.shape}, observation_space's {space.shape}"
    assert np.all(np.isfinite(obs)), f"{where}: non-finite observation {obs}"
    assert obs in space, f"{where}: the observation is not in observation_space"


def _check_spaces(env):
    for name in ("action_space", "observation_space"):
        space = getattr(env, name, None)
        assert space is not None, f"the env has no {name}"
        for attr in ("shape", "dtype", "low", "high", "sample", "contains", "seed"):
            assert hasattr(space, attr), f"{name} has no {attr}"
        assert space.low.shape == space.shape and space.high.shape == space.shape, f"{name}: bounds' shapes"
        assert np.all(space.low <= space.high), f"{name}: low above high"
        assert space.dtype == np.float64, f"{name}.dtype is {space.dtype}: the env works in float64"
    space = env.action_space
    space.seed(1)
    a = space.sample()
    assert a.dtype == space.dtype and a in space, "action_space.sample() is not in action_space"
    space.seed(1)
    assert np.array_equal(space.sample(), a), "action_space.seed() does not make sample() repeatable"


def _check_attributes(env):
    assert env.unwrapped is env, "env.unwrapped is not the env itself"
    assert hasattr(env, "spec"), "the env has no spec attribute (None unless made by gymnasium.make)"
    modes = env.metadata.get("render_modes")
    assert isinstance(modes, (list, tuple)) and all(isinstance(m, str) for m in modes), \
        f"metadata['render_modes'] must be a list of strings, got {modes!r}"
    fps = env.metadata.get("render_fps")
    assert isinstance(fps, numbers.Real) and fps > 0, f"metadata['render_fps'] must be a positive number, got {fps!r}"
    assert env.render_mode is None or env.render_mode in modes, f"render_mode {env.render_mode!r} not in {modes}"
    assert isinstance(env.np_random, np.random.Generator), "env.np_random is not a numpy Generator"


def _check_reset(env, seed):
    params = inspect.signature(env.reset).parameters
    for name in ("seed", "options"):
        assert name in params, f"reset() takes no {name}"
        assert params[name].kind is inspect.Parameter.KEYWORD_ONLY, f"reset()'s {name} is not keyword-only"
        assert params[name].default is None, f"reset()'s {name} defaults to {params[name].default!r}, not None"
    result = env.reset()
    assert isinstance(result, tuple) and len(result) == 2, f"reset() returned {type(result)}, expected (obs, info)"
    _check_obs(env, result[0], "reset()")
    assert isinstance(result[1], dict), f"reset()'s info is a {type(result[1])}, expected a dict"
    env.reset(options={})

    obs_1, info_1 = env.reset(seed=seed)
    rng_1 = _rng_state(env)
    obs_2, _ = env.reset()
    obs_3, info_3 = env.reset(seed=seed)
    rng_3 = _rng_state(env)
    obs_4, _ = env.reset()
    for obs, where in ((obs_1, "reset(seed)"), (obs_2, "reset()"), (obs_3, "reset(seed) again"), (obs_4, "reset()")):
        _check_obs(env, obs, where)
    assert rng_1 == rng_3, "reset(seed=s) twice: different np_random states (reset must seed np_random)"
    assert same(obs_1, obs_3) and same(info_1, info_3), "reset(seed=s) twice: different observations or infos"
    assert same(obs_2, obs_4), "reset(seed=s) then reset(): different observations on two runs"
    env.reset(seed=seed + 333)
    assert _rng_state(env) != rng_1, "another seed gives the same np_random state"


def _check_step(env, seed):
    env.action_space.seed(seed)
    action = env.action_space.sample()
    runs = []
    for _ in range(2):
        env.reset(seed=seed)
        result = env.step(action)
        assert isinstance(result, tuple) and len(result) == 5, \
            f"step() returned {type(result)} of {len(result)}, expected (obs, reward, terminated, truncated, info)"
        obs, reward, terminated, truncated, info = result
        _check_obs(env, obs, "step()")
        assert isinstance(reward, (numbers.Real, np.floating)) and not isinstance(reward, (bool, np.bool_)), \
            f"the reward is a {type(reward)}, expected a float"
        assert np.isfinite(reward), f"non-finite reward {reward}"
        for name, flag in (("terminated", terminated), ("truncated", truncated)):
            assert isinstance(flag, (bool, np.bool_)), f"{name} is a {type(flag)}, expected a bool"
        assert not truncated, "the episode truncates after one step"
        assert isinstance(info, dict), f"step()'s info is a {type(info)}, expected a dict"
        runs.append((result, _rng_state(env)))
    (first, rng_first), (second, rng_second) = runs
    assert rng_first == rng_second, "the same seed and action: different np_random states after step()"
    for k, name in enumerate(("observation", "reward", "terminated", "truncated", "info")):
        assert same(first[k], second[k]), f"the same seed and action: different {name}s\n{first[k]}\n{second[k]}"


def _check_render(env):
    frame = env.render()
    if env.render_mode is None:
        assert frame is None, f"render() without a render_mode returned {type(frame)}"
    elif env.render_mode == "rgb_array":
        assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8, "rgb_array: expected a uint8 array"
        assert frame.ndim == 3 and frame.shape[2] == 3, f"rgb_array: expected (height, width, 3), got {frame.shape}"


def check_env_api(env, seed=123):
    """Asserts that `env` (a fresh or used env, not wrapped) keeps the Gymnasium Env contract; leaves it reset."""
    _check_spaces(env)
    _check_attributes(env)
    _check_reset(env, seed)
    _check_step(env, seed)
    _check_render(env)
    env.reset(seed=seed)
