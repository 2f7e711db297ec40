"""Gym-style tasks on the simulated Frank, written against the Gymnasium API (reset(seed=, options=) ->
(obs, info), step(action) -> (obs, reward, terminated, truncated, info), observation_space / action_space,
np_random, unwrapped, spec, metadata, render_mode) without needing the gymnasium package. When gymnasium is
importable the environments derive from gymnasium.Env, the spaces are gymnasium.spaces.Box and the ids
below are registered for gymnasium.make once this module is imported:

    import gymnasium, compliant_control.env
    env = gymnasium.make("compliant_control/FrankReach-v0")
    # or, importing the module on the way: gymnasium.make("compliant_control.env:compliant_control/FrankReach-v0")

The robot is driven only through FrankSim's commands (send_target_pose: the runtime's Cartesian reference
source); each env step runs `control_steps` control periods of the C++ loop (20 ms at the default 20 x 1 ms).
Observations and actions are float64 and so are the spaces' dtypes (gymnasium's Box defaults to float32,
which would reject every observation). All positions are in the world frame, in metres.

    FrankReachEnv    move the left tool to a random goal; action: a tool displacement from where it is now
    PinInsertionEnv  insert the right arm's pin into the hole whose position is known only to +-1 mm; action:
                     a displacement of the pin tip's (accumulated) target, which the compliant arm presses on

Errors: a bad action (wrong shape, non-finite, not numbers) raises ValueError before the env changes, so the
episode goes on; step() before reset() raises ResetNeeded (a RuntimeError); render_mode other than None and
"rgb_array" is refused at construction (there is no window to show "human" frames in: render "rgb_array"
frames and show them yourself).
"""

import math
import numbers

import numpy as np

from . import HAVE_RENDERER, CollisionEvent, FrankSim, RenderError

try:  # pragma: no cover - Debian 12 has no gymnasium package
    import gymnasium as _gym
except ImportError:
    _gym = None

# The sim's run index is a C++ int: the seeds reset() takes.
MAX_SEED = 2**31 - 1

ENV_IDS = {"compliant_control/FrankReach-v0": "FrankReachEnv",
           "compliant_control/PinInsertion-v0": "PinInsertionEnv"}

if _gym is not None:  # pragma: no cover
    _Env = _gym.Env
    Box = _gym.spaces.Box

    class ResetNeeded(RuntimeError, _gym.error.ResetNeeded):
        """step() was called before reset() (catchable as gymnasium.error.ResetNeeded too)."""

else:

    class ResetNeeded(RuntimeError):
        """step() was called before reset() (gymnasium's ResetNeeded, as a RuntimeError)."""

    class _Env:
        """The part of gymnasium.Env these environments use, for when gymnasium is absent: the same attribute
        names and seeding (np_random is a PCG64 Generator over SeedSequence(seed), as gymnasium's)."""

        metadata = {"render_modes": []}
        render_mode = None
        spec = None  # set by gymnasium.make; nothing makes these envs here
        _np_random = None
        _np_random_seed = None

        def reset(self, *, seed=None, options=None):
            if seed is not None:
                self._np_random, self._np_random_seed = np.random.default_rng(seed), int(seed)

        @property
        def np_random(self):
            """The env's random generator (goals, hole offsets), seeded by reset(seed=...); drawn from a random
            seed on first use otherwise."""
            if self._np_random is None:
                seed = int(np.random.SeedSequence().entropy) % (MAX_SEED + 1)
                self._np_random, self._np_random_seed = np.random.default_rng(seed), seed
            return self._np_random

        @np_random.setter
        def np_random(self, value):
            self._np_random, self._np_random_seed = value, -1

        @property
        def np_random_seed(self):
            """The seed np_random was made from (-1 when it was assigned directly)."""
            self.np_random  # noqa: B018  (makes it on first use)
            return self._np_random_seed

        @property
        def unwrapped(self):
            return self

        def render(self):
            return None

        def close(self):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.close()
            return False

        def __str__(self):
            return f"<{type(self).__name__} instance>"

    class Box:
        """A box of vectors: the subset of gymnasium.spaces.Box these environments use, with its defaults
        (dtype float32) and its contains() (shape, bounds and a dtype that casts safely to the box's), so that
        what gymnasium would reject is rejected here too."""

        def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
            shape = tuple(shape) if shape is not None else np.shape(low)
            self.dtype = np.dtype(dtype)
            self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), shape).copy()
            self.shape = shape
            self._rng = np.random.default_rng(seed)

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)
            return [seed]

        def sample(self):
            low = np.where(np.isfinite(self.low), self.low, -1.0)
            high = np.where(np.isfinite(self.high), self.high, 1.0)
            return self._rng.uniform(low, high).astype(self.dtype)

        def contains(self, x):
            if not isinstance(x, np.ndarray):
                x = np.asarray(x, dtype=self.dtype)
            return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape and np.all(x >= self.low)
                        and np.all(x <= self.high))

        __contains__ = contains

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def register_envs():
    """Registers ENV_IDS with gymnasium (gymnasium.make(id, **constructor_kwargs)); returns the ids registered
    (none without gymnasium). Called on import; calling it again does nothing. The envs truncate their own
    episodes (max_episode_steps is a constructor argument), so no TimeLimit is registered."""
    if _gym is None:
        return []
    for env_id, cls in ENV_IDS.items():  # pragma: no cover
        if env_id not in _gym.registry:
            _gym.register(id=env_id, entry_point=f"{__name__}:{cls}")
    return list(ENV_IDS)


def _plain(value):
    """A status value as plain data (a CollisionEvent as a dict of its fields): observations and infos of two
    identical episodes then compare equal, as gymnasium's determinism checks require."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, CollisionEvent):  # compares by identity
        return {k: getattr(value, k) for k in ("kind", "time", "joint", "magnitude", "threshold", "moving")}
    return value


class _FrankEnv(_Env):
    """The episode machinery both tasks share: one FrankSim, seeding, step counting, checks, rendering."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}  # the instance's: 1 / (control_steps period)
    render_camera = "overview"  # the MJCF camera render() shows

    def __init__(self, scenario, arm, control_steps, max_episode_steps, render_mode, preset=None):
        name = type(self).__name__
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"{name}: render_mode must be None or 'rgb_array', got {render_mode!r} (no window "
                             "is opened: render 'rgb_array' frames and show them yourself)")
        if render_mode == "rgb_array" and not HAVE_RENDERER:
            raise RenderError(f"{name}: render_mode 'rgb_array' needs the renderer, and this build has none (EGL, "
                              "OpenGL and libpng were not found)")
        if int(control_steps) < 1 or int(max_episode_steps) < 1:
            raise ValueError(f"{name}: control_steps and max_episode_steps must be >= 1, got {control_steps} and "
                             f"{max_episode_steps}")
        self.sim = FrankSim(scenario, targets=False, preset=preset)
        self.arm = arm
        self.control_steps = int(control_steps)
        self.max_episode_steps = int(max_episode_steps)
        self.render_mode = render_mode
        self.metadata = dict(type(self).metadata, render_fps=1.0 / (self.control_steps * self.sim.period))
        self._steps = 0
        self._episode = -1  # the run index of the episode (FrankSim's seed)
        self._needs_reset = True

    def _reset_sim(self, seed, options):
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, numbers.Integral)
                                 or not 0 <= seed <= MAX_SEED):
            raise ValueError(f"{type(self).__name__}.reset: seed must be None or an integer in [0, {MAX_SEED}], "
                             f"got {seed!r}")
        seed = None if seed is None else int(seed)
        super().reset(seed=seed, options=options)  # seeds np_random, as gymnasium.Env does
        self._episode = seed if seed is not None else (self._episode + 1) % (MAX_SEED + 1)
        if not (self.sim.cycles == 0 and self.sim.seed == self._episode):  # else: already fresh (~2 s saved)
            self.sim.reset(seed=self._episode)
        self._steps = 0
        self._needs_reset = False
        obs = self.sim.observe()["arms"][self.arm]
        self._orientation = obs["tool_pose"]["quaternion"].copy()
        return obs

    def _action(self, action):
        """The action as a (3,) float64 displacement [m] clipped to +-max_step; raises before anything changes."""
        name = type(self).__name__
        if self._needs_reset:
            raise ResetNeeded(f"{name}.step: call reset() first (the episode has not started)")
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{name}.step: action must be 3 numbers [m], got {action!r}") from e
        if a.shape != (3,):
            raise ValueError(f"{name}.step: action must have shape (3,), got shape {a.shape}: {action!r}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name}.step: action must be finite, got {action!r}")
        return np.clip(a, -self.max_step, self.max_step)

    def _advance(self, n):
        self.sim.step(n)
        return self.sim.observe()["arms"][self.arm]

    def render(self):
        """render_mode "rgb_array": the scene from `render_camera`, (480, 640, 3) uint8; None otherwise."""
        if self.render_mode == "rgb_array":
            return self.sim.render(self.render_camera)
        return None

    def close(self):
        pass


class FrankReachEnv(_FrankEnv):
    """Reach a random goal with the left tool (scenario "tracking"; the tool keeps its start orientation).

    Action (3,) float64 [m], world frame: where the tool should go, relative to where it IS at the start of the
    step; clipped per axis to +-max_step. Each step commands the tool target tool + action (it does not
    accumulate: a zero action holds the tool where it is, and the greedy policy clip(goal - tool) converges).
    Observation (23,) float64, world frame:
        [0:7]   q           joint angles [rad]
        [7:14]  dq          joint velocities [rad/s]
        [14:17] tool        tool position [m]
        [17:20] target      the tool target the last step commanded [m] (the start position after reset)
        [20:23] goal        the goal position [m] (also env.goal)
    Reward: -distance [m]. terminated when distance < tolerance; truncated after max_episode_steps.
    Info: distance |tool - goal| [m], time (the sim's clock) [s], status (the arm's controller / follower
    status, FrankSim.observe()'s, the collision event as a dict).

    Arguments: control_steps control periods per env step (1 ms each); goal_range [m] the goal's offset from
    the start, uniform per axis in +-goal_range (drawn from np_random); tolerance [m]; max_step [m] per axis;
    preset "ideal"/"realistic" (the scenario's plant otherwise); render_mode None or "rgb_array".
    """

    def __init__(self, scenario="tracking", arm="left", control_steps=20, max_episode_steps=200, max_step=0.01,
                 goal_range=0.08, tolerance=0.01, render_mode=None, preset=None):
        super().__init__(scenario, arm, control_steps, max_episode_steps, render_mode, preset)
        self.max_step = float(max_step)
        self.goal_range = float(goal_range)
        self.tolerance = float(tolerance)
        self.action_space = Box(-self.max_step, self.max_step, shape=(3,), dtype=np.float64)
        self.observation_space = Box(-np.inf, np.inf, shape=(23,), dtype=np.float64)

    def reset(self, *, seed=None, options=None):
        """Starts an episode: the sim rebuilt as run `seed` (None: the next run), a new goal. -> (obs, info)"""
        obs = self._reset_sim(seed, options)
        self._start = obs["tool_pose"]["position"].copy()
        self._target = self._start.copy()
        self.goal = self._start + self.np_random.uniform(-self.goal_range, self.goal_range, 3)
        return self._obs(obs), self._info(obs)

    def step(self, action):
        """Commands the tool target tool + clip(action) and runs control_steps periods.
        -> (obs, reward, terminated, truncated, info)"""
        a = self._action(action)
        tool = self.sim.observe()["arms"][self.arm]["tool_pose"]["position"]
        self._target = tool + a
        self.sim.send_target_pose(self.arm, self._target, self._orientation)
        obs = self._advance(self.control_steps)
        self._steps += 1
        info = self._info(obs)
        terminated = info["distance"] < self.tolerance
        truncated = self._steps >= self.max_episode_steps
        return self._obs(obs), -info["distance"], terminated, truncated, info

    def _obs(self, obs):
        return np.concatenate([obs["q"], obs["dq"], obs["tool_pose"]["position"], self._target, self.goal])

    def _info(self, obs):
        return {"distance": float(np.linalg.norm(obs["tool_pose"]["position"] - self.goal)),
                "time": self.sim.observe()["time"], "status": _plain(obs["status"])}


class PinInsertionEnv(_FrankEnv):
    """Insert the right arm's pin into the hole (scenario "pin_insertion"). The policy knows the hole's
    estimated position (the MJCF's); the real hole is moved by up to +-hole_error [m] per axis (x, y) each
    episode (drawn from np_random). reset() brings the pin tip to `hover` [m] above the estimate (a scripted
    approach through send_target_pose, 2.5 s) and switches the arm's collision detection off for the episode
    (the pin presses on the block by design).

    Action (3,) float64 [m], world frame: a displacement of the pin tip's TARGET, clipped per axis to
    +-max_step; the target accumulates (it starts at the hover point) and the tool keeps its orientation. The
    target is where the compliant arm's spring pulls the tip: target - tip is what presses the pin into the
    chamfer or the block (force ~ task stiffness x offset), which is why it is not reset to the tip each step.
    Observation (24,) float64:
        [0:7]   q           joint angles [rad]
        [7:14]  dq          joint velocities [rad/s]
        [14:21] tau_J       joint torques the controller read [N m]
        [21:24] tip         the pin tip relative to the ESTIMATED hole top [m] (world axes)
    Reward: -lateral_error + max(depth, 0) [m]. terminated when depth >= success_depth (info["success"]);
    truncated after max_episode_steps.
    Info: depth of the tip below the real hole top [m] (negative above it), lateral_error |tip - hole axis|
    in x, y [m], success (bool), contact_force on the pin (3,) [N] world, tip_target (3,) the accumulated tip
    target relative to the estimated hole top [m], status (as FrankReachEnv's).
    """

    render_camera = "insertion"  # the MJCF's close-up of the hole

    def __init__(self, scenario="pin_insertion", arm="right", control_steps=20, max_episode_steps=400,
                 max_step=0.002, hole_error=0.001, hover=0.005, success_depth=0.005, render_mode=None, preset=None):
        super().__init__(scenario, arm, control_steps, max_episode_steps, render_mode, preset)
        self.max_step = float(max_step)
        self.hole_error = float(hole_error)
        self.hover = float(hover)
        self.success_depth = float(success_depth)
        self.action_space = Box(-self.max_step, self.max_step, shape=(3,), dtype=np.float64)
        self.observation_space = Box(-np.inf, np.inf, shape=(24,), dtype=np.float64)

    def reset(self, *, seed=None, options=None):
        """Starts an episode: the sim rebuilt as run `seed` (None: the next run), the hole moved, the scripted
        approach to the hover point. -> (obs, info)"""
        obs = self._reset_sim(seed, options)
        self.estimated_hole = self.sim.site_position("hole_top")
        err = np.array([*self.np_random.uniform(-self.hole_error, self.hole_error, 2), 0.0])
        self.sim.offset_body("hole_block", err)
        self.hole = self.sim.site_position("hole_top")  # the real one
        # The pin is rigid in the gripper and the tool keeps its orientation: tip = tool + a fixed offset.
        self._tip_offset = self.sim.site_position(f"{self.arm}_pin_tip") - obs["tool_pose"]["position"]
        start = obs["tool_pose"]["position"] + self._tip_offset
        hover = self.estimated_hole + np.array([0.0, 0.0, self.hover])
        approach = int(round(2.0 / self.sim.period))
        for k in range(0, approach, 10):  # a straight line in 2 s, then 0.5 s to settle
            s = min(1.0, (k + 10) / approach)
            self._send_tip(start + s * (hover - start))
            self.sim.step(10)
        self._tip_target = hover
        # From the hover on the pin presses on the block by design: intentional contact, so the inserting
        # arm's collision detection (on in the pin-insertion scenario) is switched off for the episode.
        self.sim.set_contact_scale(self.arm, math.inf)
        obs = self._advance(int(round(0.5 / self.sim.period)))
        self._steps = 0
        return self._obs(obs), self._info(obs)

    def step(self, action):
        """Moves the tip target by clip(action) and runs control_steps periods.
        -> (obs, reward, terminated, truncated, info)"""
        a = self._action(action)
        self._tip_target = self._tip_target + a
        self._send_tip(self._tip_target)
        obs = self._advance(self.control_steps)
        self._steps += 1
        info = self._info(obs)
        reward = -info["lateral_error"] + max(info["depth"], 0.0)
        return self._obs(obs), reward, info["success"], self._steps >= self.max_episode_steps, info

    def _send_tip(self, tip):
        self.sim.send_target_pose(self.arm, tip - self._tip_offset, self._orientation)

    def _tip(self):
        return self.sim.site_position(f"{self.arm}_pin_tip")

    def _obs(self, obs):
        return np.concatenate([obs["q"], obs["dq"], obs["tau_J"], self._tip() - self.estimated_hole])

    def _info(self, obs):
        tip = self._tip()
        depth = float(self.hole[2] - tip[2])
        return {"depth": depth, "lateral_error": float(np.linalg.norm((tip - self.hole)[:2])),
                "success": depth >= self.success_depth, "contact_force": self.sim.contact_force(f"{self.arm}_pin"),
                "tip_target": self._tip_target - self.estimated_hole, "status": _plain(obs["status"])}


register_envs()
