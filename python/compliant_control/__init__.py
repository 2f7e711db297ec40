"""compliant_control: the compliant controller for torque-controlled arms and the simulated Frank (and one
Gen3), in Python.

The objects are the C++ library's (the ``_core`` extension); this package adds path handling only.

    import numpy as np
    import compliant_control as cc

    sim = cc.FrankSim("tracking")                    # a scenario name or file; its arms hold their start
    q0 = sim.observe()["arms"]["left"]["q"]
    for k in range(2000):                              # 2 s at 1 kHz
        sim.send_setpoint("left", q0 + 0.2 * np.sin(2 * np.pi * 0.5 * k * sim.period) * np.eye(7)[3])
        sim.step()
    print(sim.observe()["arms"]["left"]["tool_pose"]["position"])

Errors are Python exceptions carrying the C++ message: ValueError subclasses for bad input
(InvalidArgument, ConfigError, ScenarioError, ModelError, TrajectoryError), RuntimeError subclasses for the
rest (SimError, RenderError, RuntimeSetupError); all derive from CompliantError.
"""

import os as _os

from . import _core, _paths
from ._core import (  # noqa: F401  (re-exported)
    HAVE_RENDERER,
    HAVE_SIM,
    ArmSetup,
    CollisionDetectorOptions,
    CollisionEvent,
    CollisionKind,
    CollisionOptions,
    CollisionReaction,
    CollisionThresholds,
    CompliantController,
    CompliantError,
    ConfigError,
    ControllerOptions,
    ControllerSetup,
    ControlOutput,
    ControlStatus,
    GainSet,
    InvalidArgument,
    JointKind,
    ModelError,
    MomentumObserver,
    ObserverStatus,
    RenderError,
    RobotModel,
    RuntimeSetupError,
    ScenarioError,
    SimError,
    TrajectoryError,
    __version__,
    gen3_collision_defaults,
)

__all__ = [
    "ArmSetup", "CollisionDetectorOptions", "CollisionEvent", "CollisionKind", "CollisionOptions",
    "CollisionReaction", "CollisionThresholds", "CompliantController", "CompliantError", "ConfigError",
    "ControllerOptions", "ControllerSetup", "ControlOutput", "ControlStatus", "GainSet", "InvalidArgument",
    "JointKind", "ModelError", "MomentumObserver", "ObserverStatus", "RenderError", "RobotModel",
    "RuntimeSetupError", "ScenarioError", "SimError", "TrajectoryError", "data_dir", "load_setup", "scenario_path",
    "FrankSim", "Gen3Sim", "run_scenario", "gen3_collision_defaults", "HAVE_SIM", "HAVE_RENDERER",
]


def data_dir():
    """The directory holding config/, models/ and scenarios/: $COMPLIANT_DATA_DIR, else the build tree's or
    the installed share/compliant_control."""
    env = _os.environ.get("COMPLIANT_DATA_DIR")
    if env:
        path = env
    elif _paths.DATA_DIR:
        path = _paths.DATA_DIR
    else:
        path = _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), _paths.DATA_RELATIVE)
    path = _os.path.normpath(path)
    if not (_os.path.isdir(_os.path.join(path, "config")) and _os.path.isdir(_os.path.join(path, "models"))):
        raise ConfigError(f"compliant_control data directory {path}: expected config/ and models/ in it "
                          "(set COMPLIANT_DATA_DIR)")
    return path


def _resolve(path, folder, suffix=".yaml"):
    """`path` if it exists, else DATA/folder/path[.yaml]; unchanged otherwise (the C++ loader names it)."""
    path = _os.fspath(path)
    if _os.path.exists(path):
        return path
    for name in (path, path + suffix):
        candidate = _os.path.join(data_dir(), folder, name)
        if _os.path.exists(candidate):
            return candidate
    return path


def scenario_path(scenario):
    """A scenario file, or the name of one in the data directory's scenarios/ ("tracking")."""
    return _resolve(scenario, "scenarios")


def load_setup(yaml):
    """The controller set-up of a configuration file (a path, or a name in config/: "frank", "gen3"):
    every arm with its RobotModel, ControllerOptions and gain profiles."""
    return _core._load_setup(_resolve(yaml, "config"))


def _seed_arg(seed, where):
    """A run index: an integer in [0, 2**31) (what reset(seed=) takes; the envs' seeds are the same)."""
    if isinstance(seed, bool) or not hasattr(type(seed), "__index__"):
        raise TypeError(f"{where}: seed: expected an integer, got {type(seed).__name__}")
    seed = seed.__index__()
    if not 0 <= seed < 2**31:
        raise ValueError(f"{where}: seed: expected an integer in [0, 2**31), got {seed}")
    return seed


if HAVE_SIM:

    class FrankSim(_core.FrankSim):
        """The simulated Frank of a scenario: MuJoCo plant, one CompliantController + ArmRuntime per arm, the
        ControlLoop on the simulated clock (sim/scenario_run.hpp), stepped from Python.

        FrankSim(scenario, targets=False, seed=0, preset=None)
          scenario  a scenario file or a name in scenarios/ (its controller, plant, initial configuration,
                    schedule and disturbances are used; the plant is the realistic one unless the file says
                    otherwise)
          targets   False: the arms hold their start and take commands from Python (send_setpoint,
                    send_trajectory, send_target_pose); True: the scenario's own targets drive them
          seed      the run index: sensor-noise seed (plant.seed + seed), as compliant_sim's repetitions
          preset    "ideal" or "realistic" replaces the file's plant preset (compliant_sim run --preset)
        FrankSim(config="frank", plant={...}, profile="combined", keyframe="home", seed=0)
          a controller configuration (a file or a name in config/) and plant options (model,
          control_period, substeps, torque_noise_std, friction_scale, seed, flexible_joints) instead of a
          scenario, on the ideal (rigid) plant, where the controllers run without the motor-angle estimate;
          the arms hold their start in the MJCF keyframe.

        step(n) runs n control periods with the GIL released; observe() reports the last cycle: per arm q,
        dq, tau_J (what the controller read), q_d, dq_d, the command tau and its terms, the collision
        observer's external_torque (n,) and external_wrench (6,), the tool pose (world), the contact force on
        the arm's bodies and the controller / follower status (with collision, collision_reacting and
        collision_event when the configuration's options.collision enables them).
        reset(seed=None) rebuilds the run (None: the next run index).
        """

        def __init__(self, scenario=None, targets=False, seed=0, *, config=None, plant=None, profile="combined",
                     keyframe="home", preset=None):
            if (scenario is None) == (config is None):
                raise InvalidArgument("FrankSim: give a scenario or a config (with plant options), not both")
            if scenario is not None:
                super().__init__(scenario_path(scenario), data_dir(), bool(targets), _seed_arg(seed, "FrankSim"),
                                 preset or "")
            else:
                if targets:
                    raise InvalidArgument("FrankSim: targets=True needs a scenario")
                super().__init__(_resolve(config, "config"), data_dir(), dict(plant or {}), profile, keyframe,
                                 _seed_arg(seed, "FrankSim"))

    class Gen3Sim(FrankSim):
        """One simulated Kinova Gen3 with its rigid 2F-85 on a fixed base: FrankSim's machinery (the same
        ScenarioRun, runtime and methods) on the one-arm plant models/gen3.xml, with config/gen3.yaml's
        controller (one arm, named "arm"; joints joint_1 .. joint_7; MuJoCo bodies and the tool site "tool"
        unprefixed). The arm starts at the MJCF's "home" keyframe, the Kinova home pose.

        Gen3Sim(config="gen3", plant={...}, profile="combined", keyframe="home", seed=0)
          plant: FrankSim's plant options; "model" defaults to models/gen3.xml.
        """

        def __init__(self, config="gen3", plant=None, profile="combined", keyframe="home", seed=0):
            options = {"model": "models/gen3.xml"}
            options.update(plant or {})
            super().__init__(config=config, plant=options, profile=profile, keyframe=keyframe, seed=seed)

    def run_scenario(scenario, out_dir=None):
        """The scenario as `compliant_sim run` runs it (every repetition and variant): {"metrics": {...},
        "notes": [...]}; with out_dir, metrics.json, log.csv and notes.txt are written there."""
        return _core._run_scenario(scenario_path(scenario), data_dir(), _os.fspath(out_dir) if out_dir else "")
