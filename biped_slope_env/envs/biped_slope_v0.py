"""BipedSlope-v0: the six-actuator kneeless biped on a floor of random gradient."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import mujoco
import numpy as np
from gymnasium import spaces, utils
from gymnasium.envs.mujoco.mujoco_env import MujocoEnv

from biped_slope_env import constants as C
from biped_slope_env.sim.accessors import BipedIndex, slope_rotation

MAX_SLOPE_DEG = 30.0  # the largest |gradient| the model supports (joint ranges, contact geometry)
RESET_OPTIONS = frozenset({"slope_deg", "cross_slope_deg"})

# Physical bounds of the sensors (the observation is clipped to them): encoder angles, encoder
# velocities, load cells (one cell can carry at most ~25 times the weight on impact), gyro,
# accelerometer, quaternion.
OBS_HIGH = np.concatenate(
    [
        np.full(6, math.pi),
        np.full(6, 200.0),
        np.full(8, 1000.0),
        np.full(3, 100.0),
        np.full(3, 2000.0),
        np.ones(4),
    ]
)

DEFAULT_CAMERA_CONFIG = {
    "trackbodyid": 1,
    "distance": 1.1,
    "lookat": np.array([0.0, 0.0, 0.12]),
    "elevation": -12.0,
    "azimuth": 125.0,
}


def _check_range(name: str, value: Any) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (low, high) of degrees, got {value!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if lo > hi:
        raise ValueError(f"{name} must have low <= high, got {value!r}")
    if max(abs(lo), abs(hi)) > MAX_SLOPE_DEG:
        raise ValueError(f"{name} must lie within +-{MAX_SLOPE_DEG} degrees, got {value!r}")
    return lo, hi


def _check_positive(name: str, value: Any, allow_zero: bool = True) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise ValueError(f"{name} must be a finite number {'>=' if allow_zero else '>'} 0, got {v}")
    return v


class BipedSlopeEnv(MujocoEnv, utils.EzPickle):
    r"""
    ## Description
    The six-actuator biped of Section 2 of the paper "Design and adaptive balance control of a biped
    robot with fewer actuators for slope walking": 4.12 kg, 290 mm tall, 270 mm wide, 160 mm feet, no
    knees. Each ankle has pitch and roll; the hip structure has a differential that swings the legs in
    opposite directions and a parallel sway that keeps the legs parallel, each driven by one motor.
    The task is to walk straight ahead (+x of the slope frame) on a floor whose gradient is drawn anew
    every episode and is not observed (unless `observe_slope=True`). The floor itself tilts; gravity
    stays vertical.

    ## Action Space
    `Box(-1, 1, (6,), float32)`: motor torques normalised by each drive's peak torque (maxon RE25 data
    sheet x gear x efficiency x 2, see `biped_slope_env.motor`). Values outside [-1, 1] are clipped;
    NaN, inf or a wrong shape raise `ValueError`.

    | Num | Actuator         | Drives                                  | Peak torque (N m) |
    |-----|------------------|-----------------------------------------|-------------------|
    | 0   | hip_differential | hip_pitch_R = -hip_pitch_L (111:1)      | 4.476             |
    | 1   | hip_sway         | hip_roll_L = hip_roll_R (111:1)         | 4.476             |
    | 2   | ankle_pitch_L    | left ankle pitch (28:1)                 | 1.210             |
    | 3   | ankle_roll_L     | left ankle roll (66:1)                  | 2.661             |
    | 4   | ankle_pitch_R    | right ankle pitch (28:1)                | 1.210             |
    | 5   | ankle_roll_R     | right ankle roll (66:1)                 | 2.661             |

    Positive hip_differential swings the left foot forward; positive hip_sway moves the feet to the
    left under the body (the body to the right over the feet); positive ankle pitch puts the toe down;
    positive ankle roll raises the foot's left edge.

    ## Observation Space
    What the robot senses, `Box(low, high, (30,), float64)` (32 with `observe_slope=True`), clipped to
    the physical bounds in `OBS_HIGH` (+-pi rad, +-200 rad/s, 0-1000 N, +-100 rad/s, +-2000 m/s^2):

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

    The encoders of the two hip motors read the coupled coordinates: index 0 is -hip_pitch_L
    (= hip_pitch_R), index 1 is hip_roll_L (= hip_roll_R). Slices are in `biped_slope_env.constants`
    (`OBS_ENCODER_POS`, `OBS_LOAD_CELLS`, ...).

    ## Rewards
    `reward = reward_forward + reward_healthy - reward_ctrl` with

    - `reward_forward = forward_reward_weight * (d_t - d_{t-1}) / dt`, d the distance of the robot's
      centre of mass along the slope's walking direction since reset [m];
    - `reward_healthy = healthy_reward` each step;
    - `reward_ctrl = ctrl_cost_weight * sum(action**2)`.

    Each term is reported in `info` as `reward_forward`, `reward_healthy`, `reward_ctrl`.

    ## Starting State
    Standing in double support with both feet flat on the slope, legs vertical (the ankles take up the
    gradient, the hip sway the cross slope), zero joint velocities, and a root velocity drawn uniformly
    from +-`reset_noise_scale` (m/s and rad/s). The slope is drawn uniformly from `slope_range_deg`, the
    cross slope from `cross_slope_range_deg`; `reset(options={"slope_deg": a, "cross_slope_deg": b})`
    sets them exactly.

    ## Episode End
    Terminated on a fall: the hip structure tilts more than `max_tilt_deg` from the vertical, its
    height above the floor falls below `min_height`, or anything but the sole pads touches the floor
    (`info["termination_reason"]`: "tilt", "height" or "contact"; None while alive). Truncated by the
    `max_episode_steps` of the registration (2000 steps = 20 s), or when MuJoCo warns of an unstable
    simulation or the state diverges (`info["truncation_reason"]`).

    ## Info
    `slope_deg`, `cross_slope_deg`, `cop` (measured CoP from the load cells, eq. (D.2) in 2-D,
    `[x_forward, y_left]` in m in the slope frame at the ankle midpoint; NaN without load), `distance`
    (m along the slope), the reward terms, `termination_reason`, `truncation_reason`.

    ## Arguments
    | Argument                 | Default   | Meaning                                                    |
    |--------------------------|-----------|------------------------------------------------------------|
    | `slope_range_deg`        | (-5, 5)   | range of the gradient along the walking direction          |
    | `cross_slope_range_deg`  | (0, 0)    | range of the gradient across it (positive: left higher)    |
    | `observe_slope`          | False     | append (slope, cross slope) to the observation             |
    | `timestep`               | 0.001     | physics timestep [s]                                       |
    | `frame_skip`             | 10        | physics steps per control step (100 Hz control)            |
    | `forward_reward_weight`  | 50.0      | weight of the progress term [1/(m/s)]                      |
    | `healthy_reward`         | 0.5       | alive bonus per step                                       |
    | `ctrl_cost_weight`       | 0.01      | weight of the squared normalised action                    |
    | `max_tilt_deg`           | 40.0      | fall threshold on the hip structure's tilt                 |
    | `min_height`             | 0.15      | fall threshold on the hip height above the floor [m]       |
    | `reset_noise_scale`      | 0.01      | half-width of the initial root-velocity noise              |

    ## Version History
    * v0: initial version.
    """

    metadata = {"render_modes": ["human", "rgb_array", "depth_array"]}

    def __init__(
        self,
        slope_range_deg: tuple[float, float] = (-5.0, 5.0),
        cross_slope_range_deg: tuple[float, float] = (0.0, 0.0),
        observe_slope: bool = False,
        timestep: float = 0.001,
        frame_skip: int = 10,
        forward_reward_weight: float = 50.0,
        healthy_reward: float = 0.5,
        ctrl_cost_weight: float = 0.01,
        max_tilt_deg: float = 40.0,
        min_height: float = 0.15,
        reset_noise_scale: float = 0.01,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 360,
        camera_name: str | None = None,
        camera_id: int | None = None,
        default_camera_config: dict[str, Any] | None = None,
    ):
        utils.EzPickle.__init__(
            self,
            slope_range_deg,
            cross_slope_range_deg,
            observe_slope,
            timestep,
            frame_skip,
            forward_reward_weight,
            healthy_reward,
            ctrl_cost_weight,
            max_tilt_deg,
            min_height,
            reset_noise_scale,
            render_mode,
            width,
            height,
            camera_name,
            camera_id,
            default_camera_config,
        )
        self._slope_range_deg = _check_range("slope_range_deg", slope_range_deg)
        self._cross_slope_range_deg = _check_range("cross_slope_range_deg", cross_slope_range_deg)
        self._observe_slope = bool(observe_slope)
        timestep = _check_positive("timestep", timestep, allow_zero=False)
        if timestep > 0.005:
            raise ValueError(f"timestep must be <= 0.005 s for stable contacts, got {timestep}")
        if isinstance(frame_skip, bool) or not isinstance(frame_skip, int | np.integer):
            raise ValueError(f"frame_skip must be a positive integer, got {frame_skip!r}")
        if frame_skip < 1:
            raise ValueError(f"frame_skip must be a positive integer, got {frame_skip}")
        self._forward_reward_weight = _check_positive("forward_reward_weight", forward_reward_weight)
        self._healthy_reward = _check_positive("healthy_reward", healthy_reward)
        self._ctrl_cost_weight = _check_positive("ctrl_cost_weight", ctrl_cost_weight)
        self._max_tilt_deg = _check_positive("max_tilt_deg", max_tilt_deg, allow_zero=False)
        self._min_height = _check_positive("min_height", min_height)
        self._reset_noise_scale = _check_positive("reset_noise_scale", reset_noise_scale)
        self._cos_max_tilt = math.cos(math.radians(self._max_tilt_deg))

        high = np.concatenate([OBS_HIGH, [math.radians(MAX_SLOPE_DEG)] * 2 if self._observe_slope else []])
        low = -high
        low[C.OBS_LOAD_CELLS] = 0.0
        self._obs_low, self._obs_high = low, high
        observation_space = spaces.Box(low, high, dtype=np.float64)
        MujocoEnv.__init__(
            self,
            C.SCENE_XML,
            frame_skip,
            observation_space=observation_space,
            render_mode=render_mode,
            width=width,
            height=height,
            camera_name=camera_name,
            camera_id=camera_id,
            default_camera_config=(
                DEFAULT_CAMERA_CONFIG if default_camera_config is None else default_camera_config
            ),
        )
        self.model.opt.timestep = timestep
        self.metadata = {**self.metadata, "render_fps": int(np.round(1.0 / self.dt))}

        self.index = BipedIndex(self.model)
        key = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_KEY, C.KEYFRAME_HOME)
        self._home_qpos = self.model.key_qpos[key].copy()
        self._ctrl = np.zeros(self.model.nu)
        self._slope = 0.0
        self._cross_slope = 0.0
        self._r_slope = np.eye(3)
        self._walk_dir = np.array([1.0, 0.0, 0.0])
        self._com0 = np.zeros(3)
        self._distance = 0.0
        self._warnings = 0

    # --- properties -------------------------------------------------------------------------------
    @property
    def slope_deg(self) -> float:
        """Gradient of this episode along the walking direction [deg]."""
        return math.degrees(self._slope)

    @property
    def cross_slope_deg(self) -> float:
        """Gradient of this episode across the walking direction [deg]."""
        return math.degrees(self._cross_slope)

    @property
    def slope_frame(self) -> np.ndarray:
        """Rotation of the slope frame (x walking direction, z floor normal) in the world frame."""
        return self._r_slope

    # --- Gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        options = dict(options or {})
        unknown = set(options) - RESET_OPTIONS
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; allowed: {sorted(RESET_OPTIONS)}")
        super(MujocoEnv, self).reset(seed=seed)
        slope = self._option_angle(options, "slope_deg", self._slope_range_deg)
        cross = self._option_angle(options, "cross_slope_deg", self._cross_slope_range_deg)
        mujoco.mj_resetData(self.model, self.data)
        obs = self._reset_on_slope(slope, cross)
        if self.render_mode == "human":
            self.render()
        return obs, self._info(reset=True)

    def step(self, action):
        ctrl = self._checked_action(action)
        d_prev = self._distance
        self._step_mujoco_simulation(ctrl, self.frame_skip)

        truncation_reason = self._divergence()
        if truncation_reason is None:
            self._distance = float(self._walk_dir @ (self.data.subtree_com[self.index.torso] - self._com0))
            termination_reason = self._fall()
        else:
            termination_reason = None
        terms = {
            "reward_forward": self.reward_forward(d_prev, self._distance),
            "reward_healthy": self.reward_healthy(),
            "reward_ctrl": self.reward_ctrl(ctrl),
        }
        reward = terms["reward_forward"] + terms["reward_healthy"] - terms["reward_ctrl"]
        info = self._info()
        info.update(terms)
        info["termination_reason"] = termination_reason
        info["truncation_reason"] = truncation_reason
        if self.render_mode == "human":
            self.render()
        obs = self._get_obs() if truncation_reason is None else self._safe_obs()
        return obs, reward, termination_reason is not None, truncation_reason is not None, info

    # --- reward terms -----------------------------------------------------------------------------
    def reward_forward(self, d_prev: float, d_now: float) -> float:
        """Progress along the slope's walking direction: w_f * (d_t - d_{t-1}) / dt."""
        return self._forward_reward_weight * (d_now - d_prev) / self.dt

    def reward_healthy(self) -> float:
        """Alive bonus, paid every step."""
        return self._healthy_reward

    def reward_ctrl(self, ctrl: np.ndarray) -> float:
        """Control cost: w_c * sum(a^2) of the (clipped) normalised action."""
        return self._ctrl_cost_weight * float(ctrl @ ctrl)

    # --- internals --------------------------------------------------------------------------------
    def _option_angle(self, options: Mapping[str, Any], key: str, rng: tuple[float, float]) -> float:
        if key in options:
            try:
                deg = float(options[key])
            except (TypeError, ValueError):
                raise ValueError(
                    f"reset option {key} must be a number of degrees, got {options[key]!r}"
                ) from None
            if not math.isfinite(deg) or abs(deg) > MAX_SLOPE_DEG:
                raise ValueError(f"reset option {key} must lie within +-{MAX_SLOPE_DEG} degrees, got {deg}")
        else:
            deg = float(self.np_random.uniform(*rng)) if rng[0] < rng[1] else rng[0]
        return math.radians(deg)

    def _reset_on_slope(self, slope: float, cross: float) -> np.ndarray:
        """Tilt the floor and stand the robot on it, feet flat and legs vertical."""
        self._slope, self._cross_slope = slope, cross
        r = slope_rotation(slope, cross)
        self._r_slope = r
        self._walk_dir = r[:, 0].copy()
        mujoco.mju_mat2Quat(self.data.mocap_quat[self.index.floor_mocap], r.ravel())

        # Hip structure rolled parallel to the line between the ankles (tan a = tan c / cos s),
        # legs vertical, ankles taking up the gradient: foot = R_y(-slope) R_x(cross) = slope frame.
        alpha = math.atan2(math.tan(cross), math.cos(slope))
        qpos = self._home_qpos.copy()
        qpos[3:7] = [math.cos(alpha / 2), math.sin(alpha / 2), 0.0, 0.0]
        ix = self.index.qpos
        for side in ("L", "R"):
            qpos[ix[f"hip_roll_{side}"]] = -alpha
            qpos[ix[f"ankle_pitch_{side}"]] = -slope
            qpos[ix[f"ankle_roll_{side}"]] = cross
        qpos[0:3] = 0.0
        self.data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self.data)
        sole_mid = 0.5 * (self.data.site(C.SOLE_L).xpos + self.data.site(C.SOLE_R).xpos)
        qpos[0:3] = -sole_mid
        qvel = np.zeros(self.model.nv)
        s = self._reset_noise_scale
        if s > 0:
            qvel[0:6] = self.np_random.uniform(-s, s, size=6)
        self.set_state(qpos, qvel)
        self._com0 = self.data.subtree_com[self.index.torso].copy()
        self._distance = 0.0
        self._warnings = 0
        return self._get_obs()

    def _checked_action(self, action) -> np.ndarray:
        if type(action) is not np.ndarray or action.dtype.kind != "f":
            try:
                action = np.asarray(action, dtype=np.float64)
            except (TypeError, ValueError):
                raise ValueError(f"action must be numeric, got {type(action).__name__}") from None
        if action.shape != (C.N_ACTUATORS,):
            raise ValueError(f"action must have shape ({C.N_ACTUATORS},), got {action.shape}")
        if not np.isfinite(action).all():
            raise ValueError(f"action must be finite (no NaN or inf), got {action}")
        ctrl = self._ctrl
        np.minimum(action, 1.0, out=ctrl)
        np.maximum(ctrl, -1.0, out=ctrl)
        return ctrl

    def _step_mujoco_simulation(self, ctrl, n_frames):
        # The sensors (accelerometer, touch) are computed inside mj_step; no extra rnePostConstraint.
        self.data.ctrl[:] = ctrl
        mujoco.mj_step(self.model, self.data, nstep=n_frames)

    def _divergence(self) -> str | None:
        # MuJoCo warns and resets MjData when it meets a bad qpos/qvel/qacc; other warnings (contact
        # or constraint buffers full) also mean the step cannot be trusted.
        number = self.data.warning.number
        n = int(number.sum())
        if n > self._warnings:
            self._warnings = n
            return "mujoco_warning:" + ",".join(mujoco.mjtWarning(i).name for i, w in enumerate(number) if w)
        if not np.isfinite(self.data.qvel).all():
            return "diverged"
        return None

    def _fall(self) -> str | None:
        torso = self.index.torso
        if self.data.xmat[torso, 8] < self._cos_max_tilt:
            return "tilt"
        if self._r_slope[:, 2] @ self.data.xpos[torso] < self._min_height:
            return "height"
        if self.index.non_sole_contact(self.data):
            return "contact"
        return None

    def _get_obs(self) -> np.ndarray:
        obs = self.data.sensordata[: C.OBS_SENSOR_DIM]
        if self._observe_slope:
            obs = np.append(obs, (self._slope, self._cross_slope))
        return np.clip(obs, self._obs_low, self._obs_high)

    def _safe_obs(self) -> np.ndarray:
        return np.nan_to_num(self._get_obs(), nan=0.0, posinf=0.0, neginf=0.0)

    def _info(self, reset: bool = False) -> dict[str, Any]:
        info = {
            "slope_deg": math.degrees(self._slope),
            "cross_slope_deg": math.degrees(self._cross_slope),
            "cop": self.index.cop(self.data, self._r_slope),
            "distance": self._distance,
        }
        if reset:
            info["termination_reason"] = None
            info["truncation_reason"] = None
        return info
