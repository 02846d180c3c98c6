"""BipedSlope-v0: the six-actuator kneeless biped on a floor of random gradient."""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from typing import Any

import mujoco
import numpy as np
from gymnasium import utils
from gymnasium.envs.mujoco.mujoco_env import MujocoEnv

from biped_slope_env.envs import floor as floor_mod
from biped_slope_env.envs.falls import StepChecks
from biped_slope_env.envs.heat import Windings
from biped_slope_env.envs.info import step_info
from biped_slope_env.envs.observation import SensorObservation, fast_clip
from biped_slope_env.envs.perturbation import Perturbations
from biped_slope_env.envs.reward import RewardTerm, compile_terms
from biped_slope_env.envs.reward import total as reward_total
from biped_slope_env.envs.row_access import RowAccess
from biped_slope_env.envs.world import (
    MAX_SLOPE_DEG,
    TERRAINS,
    World,
    check_range,
    init_signature,
    pickles_by_keyword,
)
from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.sim import drive as drive_sim
from biped_slope_env.sim.accessors import BipedIndex, cop_xy
from biped_slope_env.sim.ramps import RampFloor, ramps_simulation
from biped_slope_env.sim.terrain import RampTerrain
from biped_slope_env.validation import check_flag, check_int, check_number

MAX_RESET_NOISE = 10.0  # [m/s, rad/s]: a root velocity far past anything the robot survives
_CTRL_LOW, _CTRL_HIGH = np.full(C.N_ACTUATORS, -1.0), np.full(C.N_ACTUATORS, 1.0)  # the action's bounds

DEFAULT_CAMERA_CONFIG = {
    "trackbodyid": 1,
    "distance": 1.1,
    "lookat": np.array([0.0, 0.0, 0.12]),
    "elevation": -12.0,
    "azimuth": 125.0,
}


def require_display() -> None:
    """Raise a clear error when ``render_mode="human"`` cannot open a window (no usable display).

    Gymnasium's window viewer asks GLFW for the primary monitor and, without one, GLFW aborts the whole
    interpreter (an assertion, SIGABRT). This asks GLFW first, quietly, and raises instead.
    """
    try:
        import glfw

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # GLFW reports a missing display as a warning
            usable = bool(glfw.init()) and glfw.get_primary_monitor() is not None
    except Exception:  # no GLFW library, or one that cannot start
        usable = False
    if not usable:
        raise RuntimeError(
            "render_mode='human' needs a display (a window through GLFW), and none is usable here "
            "(DISPLAY unset or no monitor); render headless instead: render_mode='rgb_array' with "
            "MUJOCO_GL=egl"
        )


def checked_action(action: Any, out: np.ndarray) -> np.ndarray:
    """``action`` checked (numeric, shape (6,), finite) and clipped to [-1, 1] into ``out``; a
    ``ValueError`` says what was wrong."""
    if type(action) is not np.ndarray or action.dtype.kind != "f":
        try:
            action = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"action must be numeric, got {type(action).__name__}") from None
    if action.shape != (C.N_ACTUATORS,):
        raise ValueError(
            f"Action dimension mismatch. Expected {(C.N_ACTUATORS,)}, found {action.shape}: "
            f"the action must have shape ({C.N_ACTUATORS},)"
        )
    if not all(map(math.isfinite, action.tolist())):  # six scalars: cheaper than np.isfinite
        raise ValueError(f"action must be finite (no NaN or inf), got {action}")
    return fast_clip(action, _CTRL_LOW, _CTRL_HIGH, out=out)


class BipedSlopeEnv(RowAccess, MujocoEnv, utils.EzPickle):
    r"""
    ## Description
    The six-actuator biped of Section 2 of the paper "Design and adaptive balance control of a biped
    robot with fewer actuators for slope walking": 4.12 kg, 290 mm tall, 270 mm wide, 160 mm feet, no
    knees. Each ankle has pitch and roll; the hip structure has a differential that swings the legs in
    opposite directions and a parallel sway that keeps the legs parallel, each driven by one motor.
    The task is to walk straight ahead (+x of the slope frame) on a floor whose gradient is drawn anew
    every episode and is not observed (unless `observe_slope=True`). The floor itself tilts; gravity
    stays vertical. With `terrain="ramps"` the floor is a chain of planar segments whose gradient
    changes along the walk (`biped_slope_env.envs.floor`).

    ## Action Space
    `Box(-1, 1, (6,), float32)`: the six drives' normalised commands u (`biped_slope_env.model.motor`,
    maxon RE25 data sheet). With `drive="voltage"` u is the terminal voltage over the 24 V supply and the
    joint torque is `clip(G u - b omega, -tau_peak, tau_peak)` (G the stall torque, b the back-EMF
    damping, tau_peak the current limit); with `drive="current"` u is the current over that limit. A
    torque tau is the action `tau / env.unwrapped.drive.action_scale`. Values outside [-1, 1] are
    clipped; NaN, inf or a wrong shape raise `ValueError`.

    | # | Actuator         | Drives                             | G, 24 V (N m) | b (N m s/rad) | Peak, N m |
    |---|------------------|------------------------------------|---------------|---------------|-----------|
    | 0 | hip_differential | hip_pitch_R = -hip_pitch_L (111:1) | 18.89         | 2.059         | 4.476     |
    | 1 | hip_sway         | hip_roll_L = hip_roll_R (111:1)    | 18.89         | 2.059         | 4.476     |
    | 2 | ankle_pitch_L    | left ankle pitch (28:1)            | 5.105         | 0.140         | 1.210     |
    | 3 | ankle_roll_L     | left ankle roll (66:1)             | 11.23         | 0.728         | 2.661     |
    | 4 | ankle_pitch_R    | right ankle pitch (28:1)           | 5.105         | 0.140         | 1.210     |
    | 5 | ankle_roll_R     | right ankle roll (66:1)            | 11.23         | 0.728         | 2.661     |

    Positive hip_differential swings the left foot forward; positive hip_sway moves the feet to the
    left under the body (the body to the right over the feet); positive ankle pitch puts the toe down;
    positive ankle roll raises the foot's left edge.

    ## Observation Space
    What the robot senses, `Box(low, high, (30,), float64)` (32 with `observe_slope=True`), clipped to
    the physical bounds `envs.observation.OBS_HIGH`:

    | Index  | Observation                                                      | Unit   |
    |--------|------------------------------------------------------------------|--------|
    | 0-5    | motor-axis encoder angles, actuator order above                  | rad    |
    | 6-11   | motor-axis encoder velocities                                    | rad/s  |
    | 12-15  | left sole load cells: front-outer, front-inner, rear-outer, rear-inner | N |
    | 16-19  | right sole load cells, same order                                | N      |
    | 20-22  | IMU gyro (hip structure frame)                                   | rad/s  |
    | 23-25  | IMU accelerometer, specific force (hip structure frame)          | m/s^2  |
    | 26-29  | IMU orientation quaternion (w, x, y, z) in the world frame       | -      |
    | 30-31  | slope, cross slope (only with `observe_slope=True`)              | rad    |

    The hip encoders read the coupled coordinates: index 0 is -hip_pitch_L (= hip_pitch_R), index 1 is
    hip_roll_L (= hip_roll_R). Slices are in `biped_slope_env.model.constants` (`OBS_LOAD_CELLS`, ...).

    ## Rewards
    `reward = reward_forward + reward_healthy - reward_ctrl`, each term in `info`: `reward_forward =
    forward_reward_weight * (d_t - d_{t-1}) / dt` (d the CoM's distance along the slope since reset [m]),
    `reward_healthy = healthy_reward` each step, `reward_ctrl = ctrl_cost_weight * sum(action**2)`. The
    terms are the class's `REWARD_TERMS` (`biped_slope_env.envs.reward`), each computed by one method
    `reward_<name>(w)`; a subclass adds its own the same way.

    ## Starting State
    Standing in double support with both feet flat on the slope, legs vertical (the ankles take up the
    gradient, the hip sway the cross slope), zero joint velocities, and a root velocity drawn uniformly
    from +-`reset_noise_scale` (m/s and rad/s). The slope is drawn uniformly from `slope_range_deg`, the
    cross slope from `cross_slope_range_deg`; `reset(options={"slope_deg": a, "cross_slope_deg": b})`
    sets them exactly, and on ramps `options={"profile": [[length_m, slope_deg], ...]}` the segments.

    ## Episode End
    Terminated on a fall: the hip structure tilts more than `max_tilt_deg` from the vertical, its
    height above the floor falls below `min_height`, or anything but the sole pads touches the floor
    (`info["termination_reason"]`: "tilt", "height" or "contact"; None while alive). Truncated by the
    registration's `max_episode_steps` (2000 = 20 s), when MuJoCo warns of an unstable simulation or the
    state diverges, or with `truncate_on_overheat=True` past the winding's 125 deg C ("overheated").

    ## Info
    Every value is finite and a copy (`biped_slope_env.envs.info`, which defines each entry):
    `slope_deg`, `cross_slope_deg`, `cop` (the measured CoP of eq. (D.2), slope frame at the ankle
    midpoint [m]) and `cop_valid`, `distance` [m along the slope], the reward terms,
    `termination_reason`, `truncation_reason`, `push_active` and `winding_temp_c` (the six windings
    [deg C], the maxon RE25's two-node model of `biped_slope_env.model.motor`); on ramps also `profile`
    and `segment`; at reset also `randomization` and `friction_insufficient`.

    ## Randomisation
    `randomization=None | "default" | {term: range}`, every term off by default
    (`biped_slope_env.sim.randomization` lists the terms, their default ranges and why), drawn at every
    reset from the episode's seed in a share `randomization_share` of the episodes.
    `observe_randomization=True` appends the draw (44 values) for a privileged critic;
    `push(impulse, duration)` pushes the hip structure now (`env.perturbations`, `envs.perturbation`).

    ## Arguments
    The world (terrain, randomisation, reward weights, thermal, drive) is one value,
    `world=biped_slope_env.envs.world.World(...)` (`env.world`). Each of its fields, documented there,
    is also a keyword of its own (`gym.make("BipedSlope-v0", slope_range_deg=(-2, 2))`) that overrides
    the field of `world`: `terrain` ("plane"), `slope_range_deg` ((-5, 5)), `cross_slope_range_deg`
    ((0, 0)), `ramp_length_m` ((0.3, 1.0)), `randomization` (None), `randomization_share` (1.0),
    `forward_reward_weight` (50), `healthy_reward` (0.5), `ctrl_cost_weight` (0.01), `ambient_temp_c`
    (25), `truncate_on_overheat` (False), `drive` ("voltage"), `supply_voltage` (24 V). The env's own:

    | Argument                 | Default   | Meaning                                                    |
    |--------------------------|-----------|------------------------------------------------------------|
    | `observe_slope`          | False     | append (slope, cross slope) to the observation             |
    | `timestep`               | 0.001     | physics timestep [s]                                       |
    | `frame_skip`             | 10        | physics steps per control step (100 Hz control)            |
    | `max_tilt_deg`           | 40.0      | fall threshold on the hip structure's tilt                 |
    | `min_height`             | 0.15      | fall threshold on the hip height above the floor [m]       |
    | `reset_noise_scale`      | 0.01      | half-width of the initial root-velocity noise, <= 10       |
    | `observe_randomization`  | False     | append the sampled values to the observation               |

    ## Version History
    * v0: initial version; `terrain="ramps"` added (the plane env unchanged); the drives' torque-speed
      envelope (`drive`, `supply_voltage`: the action became the normalised voltage of a 24 V drive,
      whose current limit rather than its back-EMF caps the torque).
    """

    metadata = {"render_modes": ["human", "rgb_array", "depth_array"]}

    WORLD = World  # the dataclass of this env's world (its flat keywords; eval.runner resets them)
    REWARD_TERMS = (  # the reward, term by term (envs.reward): each computed by reward_<name>(w)
        RewardTerm("forward", "forward_reward_weight", "w (d_t - d_{t-1}) / dt, progress along the slope"),
        RewardTerm("healthy", "healthy_reward", "w each step, the alive bonus"),
        RewardTerm("ctrl", "ctrl_cost_weight", "w sum(a^2) of the clipped normalised action", cost=True),
    )

    @pickles_by_keyword
    def __init__(
        self,
        world: World | None = None,
        *,
        observe_slope: bool = False,
        timestep: float = 0.001,
        frame_skip: int = 10,
        max_tilt_deg: float = 40.0,
        min_height: float = 0.15,
        reset_noise_scale: float = 0.01,
        observe_randomization: bool = False,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 360,
        camera_name: str | None = None,
        camera_id: int | None = None,
        default_camera_config: dict[str, Any] | None = None,
        **world_fields: Any,
    ):
        world = self.WORLD.of(world, **world_fields)  # checks every field (envs.world)
        self.world = world
        self._ramps = world.terrain == "ramps"
        thermal = motor.ThermalParameters(ambient=world.ambient_temp_c)
        self.drive = motor.Drive(world.drive, world.supply_voltage)
        self._current_drive = self.drive.mode == "current"
        self._observe_slope = bool(observe_slope)
        # <= 5 ms for stable contacts; below 1e-5 s the control rate (render_fps) is no longer a number
        timestep = check_number("timestep", timestep, 1e-5, 0.005)
        frame_skip = check_int("frame_skip", frame_skip, 1)
        self.checks = StepChecks(max_tilt_deg, min_height)  # the falls (envs.falls)
        self._reset_noise_scale = check_number("reset_noise_scale", reset_noise_scale, 0.0, MAX_RESET_NOISE)
        self._observe_rand = check_flag("observe_randomization", observe_randomization)
        if render_mode == "human":
            require_display()

        self.observer = SensorObservation(self._observe_slope, self._observe_rand)  # envs.observation
        camera = DEFAULT_CAMERA_CONFIG if default_camera_config is None else default_camera_config
        MujocoEnv.__init__(
            self,
            C.SCENE_XML,
            frame_skip,
            observation_space=self.observer.space(),
            render_mode=render_mode,
            width=width,
            height=height,
            camera_name=camera_name,
            camera_id=camera_id,
            default_camera_config=camera,
        )
        self.model.opt.timestep = timestep
        self.metadata = {**self.metadata, "render_fps": int(np.round(1.0 / self.dt))}

        self.index = BipedIndex(self.model)
        key = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_KEY, C.KEYFRAME_HOME)
        self._home_qpos = self.model.key_qpos[key].copy()
        self._ctrl = np.zeros(self.model.nu)
        self._dt = self.dt  # read again at every reset (self.dt costs an MjOption wrapper per call)
        self.floor = floor_mod.Floor(RampFloor(self.model) if self._ramps else None)  # envs.floor
        self._set_slope(0.0, 0.0)
        self._com0_list = [0.0, 0.0, 0.0]
        self._distance = 0.0
        drive_sim.apply_drive(self.model, self.drive)  # the MJCF's actuators are the default drive
        self._bind_views()
        self.heat = Windings(self.drive, self.model.nu, self._dt, thermal)  # the windings (envs.heat)

        # Randomisation and pushes (envs.perturbation): the model's nominal values, the sensor and
        # actuator pipelines, the episode's draw and push.
        floor_geoms = self.floor.ramp_floor.geoms if self._ramps else np.array([self.index.floor])
        self.perturbations = Perturbations(self.model, self.index, floor_geoms, world.randomization, self._dt)
        self.observer.attach(self.perturbations.sensors.active)
        # The reward's terms, looked up once (envs.reward); what they read of a step: the distance before
        # it, the action the motors got, the termination.
        self._reward_groups = compile_terms(self, world)
        self._d_prev = 0.0
        self._ctrl_list = [0.0] * self.model.nu
        self._taken: tuple | None = None  # a step result handed over by the vector engine (take_step)
        self._termination_reason: str | None = None
        self.elapsed_steps = 0  # the episode's steps so far (a vector env's time limit reads it)

    # --- properties -------------------------------------------------------------------------------
    @property
    def slope_deg(self) -> float:
        """This episode's gradient along the walking direction [deg]."""
        return math.degrees(self.floor.slope)

    @property
    def cross_slope_deg(self) -> float:
        """This episode's gradient across the walking direction [deg]."""
        return math.degrees(self.floor.cross)

    @property
    def slope_frame(self) -> np.ndarray:
        """Rotation of the slope frame (x walking direction, z floor normal) in the world frame."""
        return self.floor.frame

    @property
    def terrain_kind(self) -> str:
        """The ``terrain`` kwarg: "plane" or "ramps"."""
        return self.world.terrain

    @property
    def terrain(self) -> RampTerrain | None:
        """This episode's ramps (:class:`biped_slope_env.sim.terrain.RampTerrain`); None on the plane."""
        return self.floor.terrain

    def set_ranges(self, slope_range_deg: Any = None, cross_slope_range_deg: Any = None) -> None:
        """New ``slope_range_deg`` / ``cross_slope_range_deg`` (None: unchanged) for the next resets; on
        ramps the slope range is that of the segments' gradients (a curriculum widens them so). The env's
        ``world`` is what changes (checked as a World's): every read of a range is a read of it."""
        ranges = {"slope_range_deg": slope_range_deg, "cross_slope_range_deg": cross_slope_range_deg}
        world = self.world.replace(**{k: v for k, v in ranges.items() if v is not None})
        if world != self.world:
            self.world = world

    def _initialize_simulation(self) -> tuple[mujoco.MjModel, mujoco.MjData]:
        # MujocoEnv's hook: on ramps the scene's floor plane becomes the segment boxes (sim.ramps).
        if not self._ramps:
            return super()._initialize_simulation()
        return ramps_simulation(self.fullpath, self.width, self.height)

    # --- Gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        options = floor_mod.check_options(options, self._ramps)
        super(MujocoEnv, self).reset(seed=seed)
        slope, cross, steepest, profile = floor_mod.draw(options, self.world, self.np_random, self._ramps)
        if self._views.data is not self.data:
            self._bind_views()
        mujoco.mj_resetData(self.model, self.data)
        self.perturbations.draw(self.world, self.np_random, slope, cross, steepest, self._dt, self.model.nu)
        self.heat.reset()
        obs = self._reset_on_slope(slope, cross)
        if self._ramps:
            obs = self._place_ramps(profile, cross)
        if self.render_mode == "human":
            self.render()
        cop, windings = self._views.cop(self.floor.frame_list), self.heat.thermal.winding
        return obs, step_info(self.floor, self.perturbations, self._distance, cop, windings, reset=True)

    def step(self, action):
        """One control step: :meth:`before_physics`, :meth:`physics` and :meth:`after_physics`. The vector
        engine (:mod:`biped_slope_env.vector`) runs the same phases over its envs, then hands each its
        result (:meth:`take_step`) and calls its ``step`` through its wrappers: one path for both."""
        if self._taken is not None:  # this step's phases ran in the vector engine
            result, self._taken = self._taken, None
            return result
        self.before_physics(action)
        self.physics()
        return self.after_physics()

    def before_physics(self, action) -> None:
        """The first phase of :meth:`step`: the checked, clipped action into ``MjData.ctrl``, and the
        randomisation's action latency and push if on."""
        # The hot path (`biped-slope bench-speed`): views bound once, read with tolist(); any other action
        # than a float array of shape (6,) goes through checked_action.
        views = self._views
        if type(action) is np.ndarray and action.shape == (C.N_ACTUATORS,) and action.dtype.kind == "f":
            if not all(map(math.isfinite, action.tolist())):
                raise ValueError(f"action must be finite (no NaN or inf), got {action}")
            ctrl = fast_clip(action, _CTRL_LOW, _CTRL_HIGH, out=views.ctrl)  # into MjData.ctrl
        else:
            ctrl = checked_action(action, self._ctrl)
        # the action for the control cost, before MuJoCo can zero ctrl (it resets MjData on a bad state)
        self._ctrl_list = ctrl.tolist()
        self._d_prev = self._distance
        self._apply_ctrl(ctrl)

    def physics(self) -> None:
        """The second phase of :meth:`step`: ``frame_skip`` physics steps (``mj_step`` releases the GIL;
        with ``drive="current"`` the supply's voltage limit at every physics step, sim.drive)."""
        drive_sim.step(self.model, self.data, self.drive, self.frame_skip)

    def after_physics(self):
        """The last phase of :meth:`step`: sensors, heat, checks, reward, info and observation; returns
        ``step``'s ``(obs, reward, terminated, truncated, info)``."""
        views, self.elapsed_steps = self._views, self.elapsed_steps + 1
        sensors, xpos = views.sensordata.tolist(), views.xpos.tolist()
        windings = self.heat.step(views.actuator_force.tolist())
        if self._ramps and self.floor.track(views.ankles_of(xpos)):
            self.observer.floor(self.floor.slope, self.floor.cross)
        # the reasons the episode ends, None while it goes on (envs.falls)
        distance, termination, truncation = self.checks(views, sensors, xpos, self.floor, self._com0_list)
        if distance is not None:
            self._distance = distance
        if self.world.truncate_on_overheat and truncation is None and self.heat.overheated(windings):
            truncation = "overheated"
        self._termination_reason = termination
        reward, terms = self._get_rew()
        loads, cells = sensors[C.OBS_LOAD_CELLS], views.load_cells_of(views.site_xpos.tolist())
        cop = cop_xy(loads, cells, views.ankles_of(xpos), self.floor.frame_list)
        info = step_info(
            self.floor, self.perturbations, self._distance, cop, windings, terms, termination, truncation
        )
        if self.render_mode == "human":
            self.render()
        obs = self._get_obs(safe=truncation is not None)
        return obs, reward, termination is not None, truncation is not None, info

    def _get_rew(self) -> tuple[float, dict[str, float]]:
        """This step's reward and its terms (as Gymnasium's ``walker2d_v5``), from ``REWARD_TERMS``: each
        class's gains minus its costs, added to the reward of the class it extends (envs.reward)."""
        return reward_total(self, self._reward_groups)

    # --- reward terms -----------------------------------------------------------------------------
    def reward_forward(self, w: float) -> float:
        """Progress along the slope's walking direction: w (d_t - d_{t-1}) / dt."""
        return w * (self._distance - self._d_prev) / self._dt

    def reward_healthy(self, w: float) -> float:
        """Alive bonus, paid every step: w."""
        return w

    def reward_ctrl(self, w: float) -> float:
        """Control cost: w sum(a^2) of the (clipped) normalised action."""
        total = 0.0
        for a in self._ctrl_list:
            total += a * a
        return w * total

    # --- perturbations ----------------------------------------------------------------------------
    def push(self, impulse, duration: float = 0.05) -> None:
        """Push the hip structure from the next step on: ``impulse`` (3,) [N s] in the slope frame, over the
        whole control steps nearest to ``duration`` [s] (``Perturbations.schedule_push``)."""
        self.perturbations.schedule_push(impulse, duration, self.floor.frame, self._dt)

    # --- internals --------------------------------------------------------------------------------
    def _bind_views(self) -> None:
        """Bind the per-step numpy views of self.data (again if self.data was replaced)."""
        self._views = self.index.views(self.data)

    def _set_slope(self, slope: float, cross: float) -> None:
        """The episode's start floor (envs.floor) and the observation's buffer with its slope part."""
        self.floor.set(slope, cross)
        self.observer.start(slope, cross)

    def _reset_on_slope(self, slope: float, cross: float) -> np.ndarray:
        """Tilt the floor and stand the robot on it, feet flat and legs vertical."""
        self._set_slope(slope, cross)
        mujoco.mju_mat2Quat(self.data.mocap_quat[self.index.floor_mocap], self.floor.frame.ravel())
        qpos = floor_mod.stance(self.model, self.data, self._home_qpos, self.index.qpos, slope, cross)
        qvel = np.zeros(self.model.nv)
        s = self._reset_noise_scale
        if s > 0:
            qvel[0:6] = self.np_random.uniform(-s, s, size=6)
        self.set_state(qpos, qvel)
        self._com0_list = self.data.subtree_com[self.index.torso].tolist()
        self._dt = self.dt
        self._distance, self.elapsed_steps = 0.0, 0
        self.checks.start()
        self.start_row_episode()
        return self._get_obs()

    def _get_obs(self, safe: bool = False) -> np.ndarray:
        """The observation of the current state (MujocoEnv's hook; envs.observation.SensorObservation);
        ``safe``: NaN and inf as 0 (a step that ends the episode on a bad state)."""
        observe = self.observer.safe if safe else self.observer
        return observe(self._views.obs, self.perturbations, self.floor)

    def _place_ramps(self, profile: tuple[tuple[float, float], ...], cross: float) -> np.ndarray:
        """After the robot stands on the first segment: lay the ramps from its ankles' midpoint on."""
        ankles = self.data.xpos[self.index.feet]
        self.floor.lay(self.model, self.data, profile, cross, x0=0.5 * float(ankles[0, 0] + ankles[1, 0]))
        if self.floor.track(self._views.ankles_of(self._views.xpos.tolist())):
            self.observer.floor(self.floor.slope, self.floor.cross)
        self.floor.s0 = self.floor.terrain.arc_length(self._com0_list[0])
        return self._get_obs()

    def _apply_ctrl(self, ctrl) -> None:
        # The (clipped) action into MjData.ctrl, then the randomisation's action latency and push if on.
        if ctrl is not self._views.ctrl:
            self._views.ctrl[:] = ctrl
        if self.perturbations.active:
            self.perturbations.apply(ctrl, self._views.ctrl, self.data.xfrc_applied, self.index.torso)

    def _step_mujoco_simulation(self, ctrl, n_frames):
        # MujocoEnv.do_simulation's hook: the action into ctrl, then n_frames physics steps
        self._apply_ctrl(ctrl)
        drive_sim.step(self.model, self.data, self.drive, n_frames)


# The signature lists every World field as a keyword (help(), inspect, the training config's checks).
BipedSlopeEnv.__init__.__signature__ = init_signature(
    BipedSlopeEnv.__init__, World.field_names(), World, keep_var=False
)
__all__ = ["MAX_SLOPE_DEG", "TERRAINS", "BipedSlopeEnv", "check_range", "require_display"]
