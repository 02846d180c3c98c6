"""BipedSlopeGait-v0: BipedSlope-v0 driven by a policy that reshapes the paper's walking gait."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces

from biped_slope_env.control.gait import GaitConfig
from biped_slope_env.envs.biped_slope_v0 import BipedSlopeEnv
from biped_slope_env.envs.observation import (
    extended_observation,
    observed_temperatures,
    start_temperatures,
    temperature_part,
)
from biped_slope_env.envs.reward import RewardTerm
from biped_slope_env.envs.world import (
    GaitWorld,
    World,
    init_signature,
    pickles_by_keyword,
)
from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy
from biped_slope_env.policies.residual import (
    DEFAULT_RESIDUAL_SCALE,
    PHASE_HIGH,
    PHASE_LOW,
    check_residual_scale,
    checked_vector,
)
from biped_slope_env.validation import check_flag, check_number, check_pair

# The gait parameters the policy modulates, in action order after the 6 torque residuals: how each
# normalised action m in [-1, 1] maps to the value (the config's value at m = 0).
MODULATIONS = ("rate", "step_angle", "cop_x", "clearance", "sway_cop")
N_MODULATIONS = len(MODULATIONS)
ACTION_DIM = C.N_ACTUATORS + N_MODULATIONS
DEFAULT_RATE_MAX = 2.5  # the clock rate spans [1/rate_max, rate_max]
STEP_ANGLE_SPAN = 0.8  # step_angle * (1 + 0.8 m)
COP_X_SPAN = 0.03  # cop_x + 0.03 m [m]
CLEARANCE_SPAN = 0.5  # clearance * (1 + 0.5 m)
SWAY_COP_SPAN = 0.5  # sway_cop * (1 + 0.5 m)
# The largest commanded speed accepted [m/s]: a bound on the task's argument, not a cap on the robot
# (the analytic gait walks about 3 cm/s; nothing caps how fast the policy may actually walk).
MAX_COMMAND_MPS = 0.5
RESET_OPTIONS = frozenset({"command_speed_mps"})
# The continuous torque rating of each drive at the joint (T_c N eta, maxon RE25 data sheet), actuator
# order: the over-rating penalty's reference (its current is the winding's continuous current).
TORQUE_CONTINUOUS = np.array([d.torque_continuous for d in motor.DRIVES])


def modulation_values(m: list[float], cfg: GaitConfig, log_rate_max: float) -> dict[str, float]:
    """Gait parameters for the normalised modulation ``m`` (5 floats in [-1, 1], MODULATIONS order)."""
    return {
        "rate": math.exp(m[0] * log_rate_max),
        "step_angle": cfg.step_angle * (1.0 + STEP_ANGLE_SPAN * m[1]),
        "cop_x": cfg.cop_x + COP_X_SPAN * m[2],
        "clearance": cfg.clearance * (1.0 + CLEARANCE_SPAN * m[3]),
        "sway_cop": cfg.sway_cop * (1.0 + SWAY_COP_SPAN * m[4]),
    }


def reset_command(
    own: Mapping[str, Any], command_range: tuple[float, float], rng: np.random.Generator
) -> float:
    """An episode's commanded speed [m/s]: the reset option ``command_speed_mps`` if given (checked), else
    drawn uniformly from ``command_range`` with the env's ``rng``."""
    if "command_speed_mps" in own:
        return check_number("reset option command_speed_mps", own["command_speed_mps"], 0.0, MAX_COMMAND_MPS)
    lo, hi = command_range
    return float(rng.uniform(lo, hi)) if lo < hi else lo


class BipedSlopeGaitEnv(BipedSlopeEnv):
    r"""
    ## Description
    `BipedSlope-v0` (same robot, floor, rewards, terminations, randomisation; every keyword argument of
    `BipedSlopeEnv`) driven by a policy that reshapes the paper's CoP-feedback walking gait
    (`CoPWalkingPolicy`, :mod:`biped_slope_env.control.gait`) rather than only adding torques to it,
    after Policies Modulating Trajectory Generators (Iscen et al., 2018). Each step the policy sets

    - the gait's clock rate (every phase's duration and time-out divided by it), its step angle, its
      fore-aft CoP reference, its foot clearance and its lateral CoP reference
      (`WalkingGait.modulate`: the rate acts at once, the geometry at the next phase entry);
    - a torque residual: `a = clip(a_gait(o) + residual_scale * clip(r, -1, 1), -1, 1)`.

    The gait sees each of the robot's observations exactly once, in order, as it would running on
    `BipedSlope-v0`, so with a zero action the trajectory is that of the analytic gait on
    `BipedSlope-v0`, bit for bit (tests/envs/test_gait_env.py). Unlike `BipedSlopeResidual-v0` the gait runs
    inside `step`, after the policy has chosen the modulation, so the modulation acts on this step.

    ## Action Space
    `Box(-1, 1, (11,), float32)`: the torque residual (6, `BipedSlope-v0`'s actuator order), then the
    modulations, each 0 for the analytic gait:

    | Index | Modulation   | Value for m in [-1, 1]                       |
    |-------|--------------|----------------------------------------------|
    | 6     | clock rate   | `rate_max ** m` (default [0.4, 2.5])         |
    | 7     | step angle   | `step_angle * (1 + 0.8 m)` [rad]             |
    | 8     | CoP fore-aft | `cop_x + 0.03 m` [m]                         |
    | 9     | clearance    | `clearance * (1 + 0.5 m)` [m]                |
    | 10    | CoP lateral  | `sway_cop * (1 + 0.5 m)` [m]                 |

    Values outside [-1, 1] are clipped; NaN, inf or a non-numeric value raise `ValueError`, a wrong shape
    raises `ValueError("Action dimension mismatch ...")` as Gymnasium's MuJoCo envs do.

    With `modulation_filter_hz=f` the modulations pass a first-order low-pass of corner f before they
    reach the gait (`m_f += (1 - exp(-2 pi f dt)) (m - m_f)`, from 0 at reset), as PMTG smooths its
    trajectory generator's parameters: the policy then shapes the gait over strides rather than
    jittering it step to step. `hip_residual_scale` sets the hip differential's residual gain apart
    (default: `residual_scale`), so that step length can be left to the step-angle modulation.

    ## Observation Space
    `BipedSlope-v0`'s observation (30, or more with `observe_slope` / `observe_randomization`), then the
    gait's 3 phase features before this step (sin, cos of 2 pi phase, phase id in [0, 16]), then the
    modulation in force (5, normalised as the action: the rate, and the latched geometry); then, with a
    `command_speed_range`, the commanded speed (1, m/s); then, with `observe_temperature=True`, the six
    winding temperatures (deg C, actuator order: what a drive's on-board I^2 t model estimates).
    `observation_groups()` names the index range of each part, e.g. for a critic that alone sees the
    slope and the randomisation (`biped_slope_env.training.asymmetric`).

    ## Commanded speed
    With `command_speed_range=(lo, hi)` [m/s] each episode draws a commanded walking speed uniformly from
    it (`reset(options={"command_speed_mps": v})` sets it; v in [0, 0.5]); it is observed and reported in
    `info["command_speed_mps"]`. The measured speed is the progress along the slope low-passed with time
    constant `tracking_tau_s` (a step takes about 1 s, so the raw per-step speed swings from 0 to several
    times its mean within each step): `info["speed_mps"]`.

    ## Rewards
    `BipedSlope-v0`'s terms (progress, alive bonus, control cost on the action the motors receive), plus

    | Term (`info`)        | Value                                                              |
    |----------------------|--------------------------------------------------------------------|
    | `reward_tracking`    | `tracking_reward_weight * exp(-(v - v_cmd)^2 / tracking_sigma)`      |
    | `reward_termination` | `termination_penalty` on the step that ends in a fall (a cost)     |
    | `reward_overload`    | `overload_cost_weight * sum(max(0, abs(tau) / tau_c - 1)^2)` (cost)   |

    `reward = forward + healthy + tracking - ctrl - termination - overload`; tau_c the continuous
    torque rating of each drive (`TORQUE_CONTINUOUS`, T_c N eta), so the overload term charges torque
    that the windings cannot carry for long (the 612-s thermal time constant is far beyond an episode).
    Every new weight is 0 by default: the env is then `BipedSlope-v0`'s reward exactly. The three are the
    class's `REWARD_TERMS` (`biped_slope_env.envs.reward`), each computed and in `info` only with a
    weight > 0, summed on their own and added to `BipedSlope-v0`'s reward.

    ## Starting State
    As `BipedSlope-v0`; with `housing_temp_range_c=(lo, hi)` each motor's housing and winding start at
    a temperature drawn uniformly from it (a robot that has been walking), instead of the ambient.

    ## Info
    `BipedSlope-v0`'s info plus `base_action` (6, the gait's command this step), `residual` (6, after
    clipping), `action` (6, what the motors received), `modulation` (5, after clipping; the filtered
    one with `modulation_filter_hz`), `gait_rate` (the clock rate this step), `gait_steps` (touchdowns so
    far), `phase_features` (3), and with a command `command_speed_mps` and `speed_mps`.

    ## Arguments
    | Argument                 | Default | Meaning                                                       |
    |--------------------------|---------|---------------------------------------------------------------|
    | `residual_scale`         | 0.12    | gain of the torque residual on the drive commands, in [0, 2]  |
    | `rate_max`               | 2.5     | the clock rate spans [1/rate_max, rate_max], in [1, 4]        |
    | `hip_residual_scale`     | None    | the hip differential's residual gain (None: residual_scale)   |
    | `modulation_filter_hz`   | None    | low-pass corner of the modulations [Hz], (0, 50]; None: off   |
    | `command_speed_range`    | None    | range of the commanded speed [m/s] within [0, 0.5]; None: off |
    | `tracking_reward_weight` | 0.0     | weight of the speed-tracking term (needs a command)           |
    | `tracking_sigma`         | 0.001   | its width [(m/s)^2]                                           |
    | `tracking_tau_s`         | 1.0     | time constant of the measured speed's low-pass [s]            |
    | `termination_penalty`    | 0.0     | cost of a fall, paid once                                     |
    | `overload_cost_weight`   | 0.0     | weight of the torque-over-continuous-rating cost              |
    | `observe_temperature`    | False   | append the winding temperatures to the observation            |
    | `housing_temp_range_c`   | None    | range of the motors' start temperature [deg C]; None: ambient |
    | `world`                  | None    | a `GaitWorld`: BipedSlope-v0's world and the 4 fields above   |
    | `**env_kwargs`           |         | every `BipedSlopeEnv` argument                                |

    ## Version History
    * v0: initial version; commanded speed, tracking, fall and overload terms, the modulation filter,
      the hip residual's own gain, temperatures observed and drawn at reset (all off by default: the
      env unchanged).
    """

    WORLD = GaitWorld
    REWARD_TERMS = (  # added to BipedSlope-v0's (envs.reward), each only with a weight > 0
        RewardTerm(
            "tracking",
            "tracking_reward_weight",
            "w exp(-(v - v_cmd)^2 / tracking_sigma), v the low-passed speed",
            optional=True,
        ),
        RewardTerm("termination", "termination_penalty", "w on the step of a fall", cost=True, optional=True),
        RewardTerm(
            "overload",
            "overload_cost_weight",
            "w sum(max(0, |tau| / tau_c - 1)^2), tau_c the continuous torque",
            cost=True,
            optional=True,
        ),
    )

    @pickles_by_keyword
    def __init__(
        self,
        world: World | None = None,
        *,
        residual_scale: float = DEFAULT_RESIDUAL_SCALE,
        rate_max: float = DEFAULT_RATE_MAX,
        hip_residual_scale: float | None = None,
        modulation_filter_hz: float | None = None,
        command_speed_range: tuple[float, float] | None = None,
        tracking_sigma: float = 0.001,
        tracking_tau_s: float = 1.0,
        observe_temperature: bool = False,
        **env_kwargs: Any,
    ):
        residual_scale = check_residual_scale(residual_scale)
        if isinstance(rate_max, bool) or not isinstance(rate_max, int | float) or not 1.0 <= rate_max <= 4.0:
            raise ValueError(f"rate_max must be a number in [1, 4], got {rate_max!r}")
        hip_scale = residual_scale if hip_residual_scale is None else check_residual_scale(hip_residual_scale)
        if modulation_filter_hz is not None:
            modulation_filter_hz = check_number(
                "modulation_filter_hz", modulation_filter_hz, 0.0, 50.0, open_low=True
            )
        if command_speed_range is not None:
            command_speed_range = check_pair("command_speed_range", command_speed_range, 0.0, MAX_COMMAND_MPS)
        fields = GaitWorld.field_names()
        world = GaitWorld.of(world, **{k: env_kwargs.pop(k) for k in list(env_kwargs) if k in fields})
        if world.tracking_reward_weight > 0 and command_speed_range is None:
            raise ValueError("tracking_reward_weight > 0 needs a command_speed_range (the speed to track)")
        tracking_sigma = check_number("tracking_sigma", tracking_sigma, 0.0, math.inf, open_low=True)
        tracking_tau_s = check_number("tracking_tau_s", tracking_tau_s, 0.0, 60.0, open_low=True)
        observe_temperature = check_flag("observe_temperature", observe_temperature)
        super().__init__(world, **env_kwargs)
        self.residual_scale = residual_scale
        self._scales = [hip_scale] + [residual_scale] * (C.N_ACTUATORS - 1)
        self.rate_max = float(rate_max)
        self._log_rate_max = math.log(self.rate_max)
        dt = self.dt
        self._mod_alpha = (
            None if modulation_filter_hz is None else 1.0 - math.exp(-2 * math.pi * modulation_filter_hz * dt)
        )
        self._command_range = command_speed_range
        self._sigma_track = tracking_sigma
        self._speed_alpha = 1.0 - math.exp(-dt / tracking_tau_s)
        self._inv_tau_c = (1.0 / TORQUE_CONTINUOUS).tolist()
        self._observe_temp = observe_temperature
        # The analytic gait, built on the plain env's spaces (it reads the 30 sensor values).
        self.base = CoPWalkingPolicy(self)
        self.sensor_observation_space = inner = self.observation_space
        parts = [
            ("phase", PHASE_LOW, PHASE_HIGH),
            ("modulation", -np.ones(N_MODULATIONS), np.ones(N_MODULATIONS)),
        ]
        if command_speed_range is not None:
            parts.append(("command", [0.0], [MAX_COMMAND_MPS]))
        if self._observe_temp:
            parts.append(temperature_part())
        self.observation_space, self._groups = extended_observation(
            inner, self._observe_slope, self._observe_rand, parts
        )
        self.action_space = spaces.Box(-1.0, 1.0, (ACTION_DIM,), np.float32)
        self._sensor_obs: np.ndarray | None = None
        self._episode_start = True
        self._phase = [0.0, 1.0, 0.0]
        self._mod_obs = [0.0] * N_MODULATIONS
        self._mod_f = [0.0] * N_MODULATIONS
        self._command = 0.0 if command_speed_range is None else command_speed_range[0]
        self._speed = 0.0

    @property
    def gait(self):
        """The running :class:`~biped_slope_env.control.gait.WalkingGait` (None before the first step)."""
        ctrls = self.base.controllers
        return ctrls[0] if ctrls else None

    @property
    def command_speed_mps(self) -> float | None:
        """This episode's commanded speed [m/s] (None without a ``command_speed_range``)."""
        return None if self._command_range is None else self._command

    @property
    def command_speed_range(self) -> tuple[float, float] | None:
        return self._command_range

    def observation_groups(self) -> dict[str, tuple[int, int]]:
        """Index range ``[start, stop)`` of each part of the observation, by name: "sensors", "slope",
        "randomization", "phase", "modulation", "command", "temperature" (those present)."""
        return dict(self._groups)

    def _observation(self, obs: np.ndarray) -> np.ndarray:
        parts = [obs, self._phase, self._mod_obs]
        if self._command_range is not None:
            parts.append([self._command])
        if self._observe_temp:
            parts.append(observed_temperatures(self.heat.thermal.winding))
        return np.concatenate(parts)

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        options = dict(options or {})
        own = {k: options.pop(k) for k in RESET_OPTIONS if k in options}
        if "command_speed_mps" in own and self._command_range is None:
            raise ValueError("reset option command_speed_mps needs an env built with a command_speed_range")
        obs, info = super().reset(seed=seed, options=options)
        if self._command_range is not None:
            self._command = reset_command(own, self._command_range, self.np_random)
            info["command_speed_mps"] = self._command
            info["speed_mps"] = 0.0
        start_temperatures(self.heat.thermal, self.np_random, self.world.housing_temp_range_c, info)
        self._sensor_obs = obs
        self._episode_start = True
        self._phase = [0.0, 1.0, 0.0]  # START, phase 0
        self._mod_obs = [0.0] * N_MODULATIONS
        self._mod_f = [0.0] * N_MODULATIONS
        self._speed = 0.0
        info["phase_features"] = np.array(self._phase)
        return self._observation(obs), info

    def before_physics(self, action) -> None:
        """:meth:`BipedSlopeEnv.step`'s first phase: the modulations into the gait, its command plus the
        scaled residual into ``ctrl``."""
        if self._sensor_obs is None:
            raise RuntimeError("call reset() before step()")
        u = checked_vector(action, "action", ACTION_DIM)
        residual, m = u[: C.N_ACTUATORS], u[C.N_ACTUATORS :]
        if self._mod_alpha is not None:  # the modulations' low-pass (PMTG-style smoothing)
            k = self._mod_alpha
            self._mod_f = m = [f + k * (x - f) for f, x in zip(self._mod_f, m, strict=True)]
        base = self.base
        start = self._episode_start
        if start:  # the gait's first update builds (or restarts) its controller; modulate after it
            base_action, _ = base.predict(self._sensor_obs, episode_start=_START, deterministic=True)
            self._episode_start = False
            mod = self._modulate(m)  # acts from the next step on (the first step is START anyway)
        else:
            mod = self._modulate(m)
            base_action, _ = base.predict(self._sensor_obs, episode_start=_RUNNING, deterministic=True)
        b = base_action.tolist()
        a = [_clip1(r * k + x) for r, k, x in zip(residual, self._scales, b, strict=True)]
        self._pending = (residual, m, mod, start, base_action, a)
        super().before_physics(np.array(a))

    def after_physics(self):
        """:meth:`BipedSlopeEnv.step`'s last phase, then the gait's phase and this step's info."""
        obs, reward, terminated, truncated, info = super().after_physics()
        residual, m, mod, start, base_action, a = self._pending
        base, gait = self.base, self.gait
        if self._command_range is not None:
            info["command_speed_mps"] = self._command
            info["speed_mps"] = self._speed
        self._sensor_obs = obs
        self._phase = base.phase_features()[0].tolist()
        info["base_action"] = base_action.astype(np.float64)
        info["residual"] = np.array(residual)
        info["action"] = np.array(a)
        info["modulation"] = np.array(m)
        info["gait_rate"] = mod["rate"] if not start else 1.0
        info["gait_steps"] = gait.steps
        info["phase_features"] = np.array(self._phase)
        return self._observation(obs), reward, terminated, truncated, info

    def _get_rew(self) -> tuple[float, dict[str, float]]:
        """BipedSlope-v0's, after the measured speed (which the tracking term reads) has taken this step."""
        if self._command_range is not None:
            v = (self._distance - self._d_prev) / self._dt
            self._speed += self._speed_alpha * (v - self._speed)
        return super()._get_rew()

    def reward_tracking(self, w: float) -> float:
        """Speed tracking: w exp(-(v - v_cmd)^2 / tracking_sigma), v the low-passed speed [m/s]."""
        err = self._speed - self._command
        return w * math.exp(-err * err / self._sigma_track)

    def reward_termination(self, w: float) -> float:
        """The fall's cost: w on the step that ends in a fall, else 0."""
        return w if self._termination_reason is not None else 0.0

    def reward_overload(self, w: float) -> float:
        """Torque over the continuous rating: w sum(max(0, abs(tau) / tau_c - 1)^2)."""
        over = 0.0
        for f, inv in zip(self._views.actuator_force.tolist(), self._inv_tau_c, strict=True):
            x = abs(f) * inv - 1.0
            if x > 0.0:
                over += x * x
        return over * w

    def _modulate(self, m: list[float]) -> dict[str, float]:
        gait = self.gait
        values = modulation_values(m, gait.cfg, self._log_rate_max)
        gait.modulate(**values)
        # In force: the rate now, the geometry latched at the last phase entry (normalised back).
        cfg = gait.cfg
        self._mod_obs = [
            _clip1(v)
            for v in (
                m[0],
                (gait.step_angle / cfg.step_angle - 1.0) / STEP_ANGLE_SPAN,
                (gait.cop_x - cfg.cop_x) / COP_X_SPAN,
                (gait.clearance / cfg.clearance - 1.0) / CLEARANCE_SPAN,
                (gait.sway_cop / cfg.sway_cop - 1.0) / SWAY_COP_SPAN,
            )
        ]
        return values

    def zero_action(self) -> np.ndarray:
        """The action under which the env runs the analytic gait unchanged."""
        return np.zeros(ACTION_DIM, dtype=np.float32)


def _clip1(x: float) -> float:
    return 1.0 if x > 1.0 else -1.0 if x < -1.0 else x


_START, _RUNNING = np.array([True]), np.array([False])
# The signature lists GaitWorld's own fields as keywords (the base env's, World's, pass on in **env_kwargs).
BipedSlopeGaitEnv.__init__.__signature__ = init_signature(
    BipedSlopeGaitEnv.__init__, GaitWorld.own_field_names(), GaitWorld, keep_var=True
)
__all__ = [
    "ACTION_DIM",
    "MAX_COMMAND_MPS",
    "MODULATIONS",
    "TORQUE_CONTINUOUS",
    "BipedSlopeGaitEnv",
    "modulation_values",
    "reset_command",
]
