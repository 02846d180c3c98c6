"""BipedSlopeLoco-v0: the field's clock-driven locomotion task (joint targets, a gait clock, a commanded
speed) on BipedSlope-v0's robot, floor and drives."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from gymnasium import logger, spaces

from biped_slope_env.control.reference import ReferenceGait
from biped_slope_env.control.servo import MAX_ACTION_SCALE, JointTargets, ServoGains, pd_command
from biped_slope_env.envs.biped_slope_gait_v0 import (
    MAX_COMMAND_MPS,
    TORQUE_CONTINUOUS,
    BipedSlopeGaitEnv,
    reset_command,
)
from biped_slope_env.envs.biped_slope_v0 import BipedSlopeEnv
from biped_slope_env.envs.command import SpeedCommand
from biped_slope_env.envs.floor import restand
from biped_slope_env.envs.observation import (
    History,
    extended_observation,
    observed_temperatures,
    start_temperatures,
    temperature_part,
)
from biped_slope_env.envs.reward import RewardTerm
from biped_slope_env.envs.world import (
    LocoWorld,
    World,
    init_signature,
    pickles_by_keyword,
)
from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.policies.residual import checked_vector
from biped_slope_env.sim import drive as drive_sim
from biped_slope_env.sim.accessors import heading_cos, swing_share
from biped_slope_env.validation import check_flag, check_int, check_number

PD_RATES = ("physics", "control")
# The analytic gait's stride as a function of the clock's phase (biped-slope reference-gait).
REFERENCE_GAIT = Path(__file__).resolve().parents[1] / "model" / "assets" / "reference_gait.npz"
RESET_OPTIONS = frozenset({"command_speed_mps"})
MAX_HISTORY_STEPS = 10  # the longest observation history [control steps]


def load_reference() -> ReferenceGait:
    """The shipped reference gait; one line of warning when it was recorded on another MuJoCo release
    (its table is the analytic gait's stride on that release)."""
    ref = ReferenceGait.load(REFERENCE_GAIT)
    made = ref.meta.get("versions", {}).get("mujoco")
    if made != mujoco.__version__:
        logger.warn(
            f"{REFERENCE_GAIT.name} was recorded on mujoco {made}, this is {mujoco.__version__}: re-record "
            f"it with `biped-slope reference-gait --out {REFERENCE_GAIT}`"
        )
    return ref


def servo_steps(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    axes: tuple[np.ndarray, np.ndarray],
    target: Sequence[float],
    gains: ServoGains,
    drive: motor.Drive | None,
    n: int,
) -> None:
    """``n`` physics steps with the joint servo (``control.servo.pd_command``) before each: the command
    toward ``target`` [rad] from the drives' own axis angles and rates ``axes`` (views of ``data``'s
    ``actuator_length``, ``actuator_velocity``) into ``data.ctrl``; with ``drive`` (the current drive)
    bounded by the supply's voltage limit there, as ``sim.drive.step`` bounds it."""
    (q, qd), ctrl = axes, data.ctrl
    for _ in range(n):
        u = pd_command(target, q.tolist(), qd.tolist(), gains)
        if drive is not None:
            lo, hi = drive.command_limits(qd.tolist())
            u = [min(max(x, a), b) for x, a, b in zip(u, lo, hi, strict=True)]
        ctrl[:] = u
        mujoco.mj_step(model, data)


def task_observation(
    inner: spaces.Box, observe_slope: bool, observe_rand: bool, observe_temp: bool, history: History
) -> tuple[spaces.Box, dict[str, tuple[int, int]]]:
    """The task's observation space (BipedSlope-v0's ``inner``, then the clock, the previous action, the
    command and, where on, the temperatures and the history) and its groups."""
    n_act = C.N_ACTUATORS
    parts = [
        ("clock", -np.ones(2), np.ones(2)),
        ("previous_action", -np.ones(n_act), np.ones(n_act)),
        ("command", [0.0], [MAX_COMMAND_MPS]),
    ]
    if observe_temp:
        parts.append(temperature_part())
    if history.steps:
        parts.append(history.part(inner))
    return extended_observation(inner, observe_slope, observe_rand, parts)


class BipedSlopeLocoEnv(BipedSlopeEnv):
    r"""
    ## Description
    `BipedSlope-v0`'s robot, floor, drives, terminations, randomisation and pushes (every keyword
    argument of `BipedSlopeEnv`) as the field's velocity-tracking locomotion task (legged_gym, MuJoCo
    Playground's joystick tasks, Siekmann et al. 2021): the policy sets joint-angle targets around the
    standing pose, a PD servo tracks them through the drive model, a gait clock whose frequency the
    command sets tells the policy which foot should swing, and the reward tracks a commanded walking
    speed. No analytic gait runs underneath: the gait is learned.

    ## Action Space
    `Box(-1, 1, (6,), float32)`, `BipedSlope-v0`'s actuator order (7 with `clock_modulation` m > 0: the
    7th, a, sets the clock's rate, the phase advancing at (1 + m a) f), the joint targets

    `q* = q_stand + action_scale * clip(a, -1, 1)` [rad]

    on the six motor-axis angles (the encoders' coordinates), q_stand the pose the robot stands in at
    reset (legs vertical, feet flat on the slope); on ramps it follows the segment under the ankles
    (`envs.floor.restand`). The servo (`biped_slope_env.control.servo`) turns them into the drive
    command `u = clip(servo_kp (q* - q) - servo_kd qdot, -1, 1)`, which goes through the drive model
    exactly as `BipedSlope-v0`'s action does (torque-speed envelope, current limit, heat, the
    randomisation's motor strength and latency). With `pd_rate="physics"` (the default) the servo
    runs at every physics step (1 kHz) on the drive's own axis angle and rate (MuJoCo's actuator length
    and velocity of the step before: one physics step of lag), as a servo drive does; the randomisation's
    action latency delays the action (the targets). With `pd_rate="control"` it runs once per control
    step on the observed encoders (their noise, filter and delay included), and the latency delays u.
    A zero action holds the standing pose. NaN, inf, a non-numeric value or a wrong shape raise
    `ValueError`.

    ## Observation Space
    `BipedSlope-v0`'s observation (30 sensors, then the slope (2) and the randomisation draw (44) with
    `observe_slope` / `observe_randomization`, both on by default for a privileged critic), then

    | Part              | Size | Value                                                  | Unit  |
    |-------------------|------|--------------------------------------------------------|-------|
    | `clock`           | 2    | sin, cos of 2 pi phase (phase in [0, 1); module text)  | -     |
    | `previous_action` | 6    | a past action, clipped (zeros after reset; text below) | -     |
    | `command`         | 1    | the speed to track next step, v_target (text below)    | m/s   |
    | `temperature`     | 6    | winding temperatures (only with `observe_temperature`) | deg C |
    | `history`         | 18 k | k = `history_steps` past frames (text below)           | mixed |

    `previous_action` is a_{t-d}, d = `previous_action_delay`, in the observation o_t that follows
    action a_{t-1}: d = 1 is the last action. v0's default is d = 2 (the action before the last: its
    shipped models were trained so); `BipedSlopeLoco-v1` observes the last one (d = 1).
    `history` holds, for j = 1 ... k, the encoders' angles and rates of o_{t-j} (12 values) and the action
    a_{t-j-1} that preceded it (6; zeros before the first step, and frame j repeats the reset's
    observation while t - j < 0), most recent first: with it the actor sees how the drives answered its
    last commands (a weak drive, a delay), as the field's locomotion policies do with a short history.

    `observation_groups()` names each part's index range (for `training.asymmetric`: by default the
    critic alone sees "slope", "randomization" and "temperature").

    ## Gait clock and command
    Each episode draws v_cmd uniformly from `command_speed_range` [m/s] (0: stepping in place);
    `reset(options={"command_speed_mps": v})` sets it (v in [0, 0.5]). The clock's phase advances by
    `f dt` each step with `f = clock_hz + clock_hz_per_mps * v_cmd` [Hz] (faster steps at higher speed, as
    the probe of this recipe found best: 1.5-2.5 Hz for 7.5-25 cm/s), from 0 at reset.
    The speed tracked, v_target, rises from 0 to v_cmd over the first `command_ramp_s` seconds
    (`v_target = v_cmd min(1, t / command_ramp_s)`, `info["target_speed_mps"]`; 0: no ramp), and it is
    what the observation's command is: launching from standing at once to the full speed was what
    fell most under randomisation (15 of 21 falls in the first 2 s). With `climb_power_w` P > 0 the
    tracking term's target is also capped on a climb, `min(v_target, P / (m g sin s))` for a gradient
    s > 0 under the ankles (m the nominal mass): the robot is asked no faster than lifting it takes P,
    so a steep climb does not reward a speed the drives cannot hold; the observed command is not
    capped. With `tracking_sigma_capped` the tracking width on a climb is that of the capped command,
    `max(tracking_sigma_rel min(v_cmd, P / (m g sin s)), tracking_sigma_floor_mps)`, so that a capped
    climb is tracked to the same relative error as any other command. With `command_governor_w` P > 0
    the command itself is governed so on a climb: the observed command, the clock's frequency and the
    tracked speed are those of `min(v_cmd, P / (m g sin s))`, s the gradient under the ankles at each
    step (which a robot reads off its feet: the IMU's attitude and the encoders, soles flat), while
    `info["command_speed_mps"]` stays the command asked for. A policy shown the full command on a steep
    climb runs the clock of a speed it cannot climb at; governed, it is asked for the speed it is paid
    for. `descent_governor_w` P > 0 governs it alike on a descent, `min(v_cmd, P / (m g sin |s|))`: the
    speed at which gravity does P watts of work on the robot. The measured speed v is the progress along
    the slope, low-passed with time constant `tracking_tau_s` (`info["speed_mps"]`).

    ## Rewards
    `BipedSlope-v0`'s terms (`reward_forward`, `reward_healthy`, `reward_ctrl`; by default only the alive
    bonus is on) plus

    | Term (`info`)        | Value                                                              |
    |----------------------|--------------------------------------------------------------------|
    | `reward_tracking`    | `tracking_reward_weight * exp(-(v - v_target)^2 / s^2)`            |
    | `reward_swing_load`  | `swing_load_weight * F_swing / (F_L + F_R)` (cost)                 |
    | `reward_action_rate` | `action_rate_weight * sum((a_t - a_{t-1})^2)` (cost)               |
    | `reward_heading`     | `heading_weight * (1 - cos psi)` (cost)                            |
    | `reward_overload`    | `overload_cost_weight * sum(max(0, abs(tau) / tau_c - 1)^2)` (cost) |
    | `reward_current_limit` | `current_limit_weight * n_limit / 6` (cost; 0 by default)        |
    | `reward_imitation`   | `imitation_weight * exp(-|q - q_stand - q_ref|^2 / sigma^2)` (0 by default)  |
    | `reward_termination` | `termination_penalty` on the step that ends in a fall (cost)      |

    with `s = max(tracking_sigma_rel v_cmd, tracking_sigma_floor_mps)`, F_swing the load on the foot
    the clock swings (the left one while the phase is in [0, 0.5), the right one after), and psi the
    hip structure's heading off the walking direction: the yaw of its x axis in the horizontal plane
    (the walking direction is world +x on every slope; the policy senses psi through the IMU's
    quaternion). Without the heading term the robot walks its gait in a slow curve: 25 deg in 20 s.
    `reward = forward + healthy + tracking + imitation - ctrl - swing_load - action_rate - heading -
    overload - current_limit - termination`; n_limit is the number of drives whose force the actuator's force
    range (the peak torque) clipped on the step's last physics step. q_ref(phase) is the analytic gait's
    stride (`cop` on flat ground: the axis angles' offsets from its standing pose, each step stretched
    onto half a stride, `biped_slope_env.control.reference`) at the clock's phase at the end of the step,
    sigma = `imitation_sigma_rad`: the reference is time-scaled by the command through the clock, and
    the clock is in the observation, so the policy sees the reference's phase.
    F_L, F_R are the sums of each sole's four load cells (the true forces, not the noisy observation;
    the share is 0 without load); tau_c is each drive's continuous torque (`TORQUE_CONTINUOUS`), so the
    overload term charges torque the windings cannot carry for long. The tracking width scales with the
    command, so that every command is tracked to the same relative error. The weights are the fields of
    `LocoWorld` (`biped_slope_env.envs.world`), each a keyword; every term is computed each step and
    reported in `info`.

    ## Starting State
    As `BipedSlope-v0`; with `housing_temp_range_c=(lo, hi)` each motor's housing and winding start at a
    temperature drawn uniformly from it.

    ## Episode End
    As `BipedSlope-v0`.

    ## Info
    `BipedSlope-v0`'s info (every value finite: `cop` [0, 0] without load, `cop_valid` False then), plus
    `command_speed_mps`, `target_speed_mps`, `speed_mps`, `clock_phase` (the phase during the step),
    `clock_hz`, `target` (6, q* [rad]), `action` (6, the drive command u of the step's last physics
    step), `swing_load_share` (F_swing / (F_L + F_R) this step).

    ## Arguments
    | Argument                   | Default    | Meaning                                                  |
    |----------------------------|------------|----------------------------------------------------------|
    | `action_scale`             | 0.25       | joint-target range around the standing pose [rad], (0, 1] |
    | `servo_kp`                 | 1.5        | K_p of the servo [1/rad of normalised command]           |
    | `servo_kd`                 | 0.0        | K_d of the servo [s/rad], on top of the back-EMF damping |
    | `pd_rate`                  | "physics"  | the servo's rate: "physics" (1 kHz) or "control" (100 Hz) |
    | `command_speed_range`      | (0, 0.2)   | range of the commanded speed [m/s] within [0, 0.5]       |
    | `clock_hz`                 | 1.25       | the clock's frequency at v_cmd = 0 [Hz]                   |
    | `clock_hz_per_mps`         | 5.0        | its rise with the command [Hz per m/s]                   |
    | `clock_modulation`         | 0.0        | m: the policy sets the clock's rate 1 + m a, m in [0, 0.9] |
    | `tracking_sigma_rel`       | 0.4        | tracking width relative to v_cmd [-]                     |
    | `tracking_sigma_floor_mps` | 0.02       | its smallest value [m/s]                                 |
    | `tracking_sigma_capped`    | False      | the width of the capped command on a climb (text above)  |
    | `command_governor_w`       | 0.0        | the command's power cap on a climb [W] (text above)      |
    | `descent_governor_w`       | 0.0        | the command's cap on a descent [W] (text above)          |
    | `tracking_tau_s`           | 0.1        | time constant of the measured speed's low-pass [s]       |
    | `command_ramp_s`           | 1.0        | the tracked speed's ramp from 0 to v_cmd at the start [s] |
    | `observe_slope`            | True       | the slope in the observation (for the critic)            |
    | `observe_randomization`    | True       | the randomisation draw in the observation (critic)       |
    | `observe_temperature`      | True       | the winding temperatures in the observation (critic)     |
    | `previous_action_delay`    | 2          | `previous_action` is a_{t-d}: 1 the last action, or 2    |
    | `history_steps`            | 0          | past frames in the observation, 0 ... 10                 |
    | `world`                    | None       | a `LocoWorld`: the world and every reward weight         |
    | `**env_kwargs`             |            | every `BipedSlopeEnv` argument and `LocoWorld` field     |

    ## Version History
    * v2: commanded 0-0.25 m/s (`command_speed_range=(0.0, 0.25)`), with the climb cap and the command
      governor at 1.5 W (`climb_power_w=1.5`, `command_governor_w=1.5`); everything else as v0. The env
      `models/dynamic` was trained on.
    * v1: the observation's `previous_action` is the last action (`previous_action_delay=1`) and the
      observation ends with a history of 3 frames (`history_steps=3`); everything else as v0.
    * v0: initial version.
    """

    WORLD = LocoWorld
    REWARD_TERMS = (  # added to BipedSlope-v0's (envs.reward); the text's table gives each in full
        RewardTerm("tracking", "tracking_reward_weight", "w exp(-(v - v_target)^2 / s^2), v low-passed"),
        RewardTerm("swing_load", "swing_load_weight", "w F_swing / (F_L + F_R), the clock's", cost=True),
        RewardTerm("action_rate", "action_rate_weight", "w sum((a_t - a_{t-1})^2)", cost=True),
        RewardTerm("heading", "heading_weight", "w (1 - cos psi), psi the yaw off the walk", cost=True),
        RewardTerm("overload", "overload_cost_weight", "w sum(max(0, |tau| / tau_c - 1)^2)", cost=True),
        RewardTerm(
            "current_limit", "current_limit_weight", "w x the share of drives at the limit", cost=True
        ),
        RewardTerm("imitation", "imitation_weight", "w exp(-|q - q_stand - q_ref(phase)|^2 / sigma^2)"),
        RewardTerm("termination", "termination_penalty", "w on the step of a fall", cost=True),
    )

    @pickles_by_keyword
    def __init__(
        self,
        world: World | None = None,
        *,
        action_scale: float = 0.25,
        servo_kp: float = 1.5,
        servo_kd: float = 0.0,
        pd_rate: str = "physics",
        command_speed_range: tuple[float, float] = (0.0, 0.2),
        clock_hz: float = 1.25,
        clock_hz_per_mps: float = 5.0,
        tracking_sigma_rel: float = 0.4,
        tracking_sigma_floor_mps: float = 0.02,
        tracking_sigma_capped: bool = False,
        command_governor_w: float = 0.0,
        tracking_tau_s: float = 0.1,
        command_ramp_s: float = 1.0,
        clock_modulation: float = 0.0,
        descent_governor_w: float = 0.0,
        observe_slope: bool = True,
        observe_randomization: bool = True,
        observe_temperature: bool = True,
        previous_action_delay: int = 2,
        history_steps: int = 0,
        **env_kwargs: Any,
    ):
        scale = check_number("action_scale", action_scale, 0.0, MAX_ACTION_SCALE, open_low=True)
        self.servo = JointTargets(scale, ServoGains(kp=servo_kp, kd=servo_kd))  # q* = q_stand + s a
        if pd_rate not in PD_RATES:
            raise ValueError(f"pd_rate must be one of {list(PD_RATES)}, got {pd_rate!r}")
        self.pd_rate = pd_rate
        # The command, its tracking and the clock (envs.command), checked before the model is built.
        self.speed_command = SpeedCommand(
            command_speed_range,
            clock_hz,
            clock_hz_per_mps,
            tracking_sigma_rel,
            tracking_sigma_floor_mps,
            tracking_sigma_capped,
            command_governor_w,
            tracking_tau_s,
            command_ramp_s,
            clock_modulation,
            descent_governor_w,
        )
        self._observe_temp = check_flag("observe_temperature", observe_temperature)
        self.previous_action_delay = check_int("previous_action_delay", previous_action_delay, 1, 2)
        self.history_steps = check_int("history_steps", history_steps, 0, MAX_HISTORY_STEPS)
        self.history = History(self.history_steps)
        fields = LocoWorld.field_names()
        world = LocoWorld.of(world, **{k: env_kwargs.pop(k) for k in list(env_kwargs) if k in fields})
        super().__init__(
            world, observe_slope=observe_slope, observe_randomization=observe_randomization, **env_kwargs
        )
        self._inv_tau_c = (1.0 / TORQUE_CONTINUOUS).tolist()  # reward_overload's (BipedSlopeGaitEnv's)
        self._physics_pd = pd_rate == "physics"
        # The robot's nominal weight m g [N] (before any randomisation): what the governors and the climb
        # cap lift. The robot's subtree alone: on ramps the model's total mass has the floor's boxes too.
        self.speed_command.bind(
            self.dt, float(self.model.body_subtreemass[self.index.torso] * -self.model.opt.gravity[2])
        )

        self.sensor_observation_space = self.observation_space
        self.observation_space, self._groups = task_observation(
            self.observation_space, self._observe_slope, self._observe_rand, self._observe_temp, self.history
        )
        self._n_act = C.N_ACTUATORS + (self.speed_command.modulation > 0.0)  # the clock's rate: a 7th entry
        self.action_space = spaces.Box(-1.0, 1.0, (self._n_act,), np.float32)
        self._sensor_obs: np.ndarray | None = None
        self._reference: ReferenceGait | None = None  # loaded on the imitation term's first use
        self._start_episode(self.speed_command.range[0], [0.0] * C.N_ACTUATORS)

    def _start_episode(self, command: float, q_stand: list[float]) -> None:
        """The episode's state at its start: the command, the clock, the standing pose's targets."""
        self.speed_command.start(command, self.floor.slope)
        self.servo.stand(q_stand)
        self._act = self._prev_act = [0.0] * C.N_ACTUATORS  # each step replaces _act by a new list
        self._swing_share = 0.0

    # --- the command and the clock (envs.command) --------------------------------------------------
    @property
    def command_speed_mps(self) -> float:
        """This episode's commanded speed [m/s] (drawn at reset, or the reset option)."""
        return self.speed_command.command

    @property
    def command_speed_range(self) -> tuple[float, float]:
        return self.speed_command.range

    @property
    def clock_phase(self) -> float:
        """The gait clock's phase in [0, 1) for the next step (the left foot swings in [0, 0.5))."""
        return self.speed_command.phase

    def observation_groups(self) -> dict[str, tuple[int, int]]:
        """Index range ``[start, stop)`` of each part of the observation, by name: "sensors", "slope",
        "randomization", "clock", "previous_action", "command", "temperature" (those present)."""
        return dict(self._groups)

    def zero_action(self) -> np.ndarray:
        """The action that holds the standing pose."""
        return np.zeros(self.action_space.shape, dtype=np.float32)

    def _observation(self, obs: np.ndarray) -> np.ndarray:
        angle = 2.0 * math.pi * self.speed_command.phase
        seen = self._prev_act if self.previous_action_delay == 2 else self._act
        command = self.speed_command.observed(self.floor.slope, self._dt)
        parts = [obs, [math.sin(angle), math.cos(angle)], seen, [command]]
        if self._observe_temp:
            parts.append(observed_temperatures(self.heat.thermal.winding))
        if self.history_steps:
            parts.extend(self.history.frames)
        return np.concatenate(parts)

    # --- Gymnasium API ----------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        options = dict(options or {})
        own = {k: options.pop(k) for k in RESET_OPTIONS if k in options}
        obs, info = super().reset(seed=seed, options=options)
        command = reset_command(
            own, self.speed_command.range, self.np_random
        )  # drawn before the temperatures
        start_temperatures(self.heat.thermal, self.np_random, self.world.housing_temp_range_c, info)
        # The drives' own axis angles and rates (the servo's, at the physics rate): views of MjData.
        self._axes = self.data.actuator_length, self.data.actuator_velocity
        self._start_episode(command, self._axes[0].tolist())
        self._stand_segment = self.floor.segment  # the ramps' segment q_stand is the pose of
        self._sensor_obs = obs
        self.history.push(obs, self._act, reset=True)
        info.update(self.speed_command.info())
        return self._observation(obs), info

    def before_physics(self, action) -> None:
        """:meth:`BipedSlopeEnv.step`'s first phase: the targets; with ``pd_rate="control"`` the servo's
        command from the observed encoders into ``ctrl``, with "physics" the action itself (the servo
        runs in :meth:`physics`, on the action after the randomisation's latency)."""
        if self._sensor_obs is None:
            raise RuntimeError("call reset() before step()")
        a = checked_vector(action, "action", self._n_act)
        if len(a) > C.N_ACTUATORS:  # the clock's rate (clock_modulation)
            self.speed_command.modulate(a.pop())
        self._prev_act, self._act = self._act, a
        self.servo.target = self.servo.of(a)
        if self._physics_pd:
            super().before_physics(np.array(a))
            return
        obs = self._sensor_obs
        q, qd = obs[C.OBS_ENCODER_POS].tolist(), obs[C.OBS_ENCODER_VEL].tolist()
        super().before_physics(np.array(pd_command(self.servo.target, q, qd, self.servo.gains)))

    def physics(self) -> None:
        """:meth:`BipedSlopeEnv.step`'s second phase; with ``pd_rate="physics"`` the servo before every
        physics step, on the action in ``ctrl`` (after the latency), bounded by the current drive's
        supply limit where that drive is on."""
        if not self._physics_pd:
            super().physics()
            return
        target = self.servo.of(self._views.ctrl.tolist())
        drive = self.drive if self._current_drive else None  # its supply limit, where it is on
        servo_steps(self.model, self.data, self._axes, target, self.servo.gains, drive, self.frame_skip)

    def after_physics(self):
        """:meth:`BipedSlopeEnv.step`'s last phase, then the clock and this step's info."""
        obs, reward, terminated, truncated, info = super().after_physics()
        f = self.floor
        if f.terrain is not None and f.segment != self._stand_segment:  # ramps: q_stand follows the floor
            self.servo.q_stand = restand(self.servo.q_stand, f.terrain, self._stand_segment, f.segment)
            self._stand_segment = f.segment
        info.update(self.speed_command.info())
        info["target"] = np.array(self.servo.target)
        info["action"] = self._views.ctrl.copy()
        info["swing_load_share"] = self._swing_share
        self.speed_command.tick(self._dt)
        self._sensor_obs = obs
        self.history.push(obs, self._act)
        return self._observation(obs), reward, terminated, truncated, info

    # --- reward terms -----------------------------------------------------------------------------
    def _get_rew(self) -> tuple[float, dict[str, float]]:
        """BipedSlope-v0's, after the measured speed and the swing foot's load share have taken this step."""
        v = (self._distance - self._d_prev) / self._dt
        self.speed_command.advance(v, self.floor.slope, self._dt, self.world.climb_power_w)
        # the clock's swing foot: the left in the first half of the cycle
        self._swing_share = swing_share(self._views.sensordata, self.speed_command.phase < 0.5)
        return super()._get_rew()

    def reward_tracking(self, w: float) -> float:
        """Speed tracking: w exp(-(v - v_target)^2 / s^2), v the low-passed speed, v_target the ramped
        command [m/s]."""
        return self.speed_command.tracking(w, self.floor.slope, self.world.climb_power_w)

    reward_overload = BipedSlopeGaitEnv.reward_overload
    reward_termination = BipedSlopeGaitEnv.reward_termination

    def reward_current_limit(self, w: float) -> float:
        """The drives at their current limit: w n / 6, n the drives whose force this step's last physics
        step clipped at the actuator's force range (the peak torque, motor strength included); off (0,
        the default) it costs no work on the step."""
        if w == 0.0:
            return 0.0
        return w * drive_sim.at_force_limit(self.model, self.data) / C.N_ACTUATORS

    def reward_imitation(self, w: float) -> float:
        """The reference gait: w exp(-sum((q - q_stand - q_ref(phase))^2) / sigma^2), q the six drives'
        axis angles at the end of the step, q_ref the analytic gait's offsets from its standing pose
        (``model/assets/reference_gait.npz``, ``biped-slope reference-gait``) at the clock's phase then;
        off (0, the default) it costs no work on the step."""
        if w == 0.0:
            return 0.0
        if self._reference is None:
            self._reference = load_reference()
        clock, sigma = self.speed_command, self.world.imitation_sigma_rad
        q = self._axes[0].tolist()
        return w * self._reference.similarity(q, self.servo.q_stand, clock.next_phase(self._dt), sigma)

    def reward_swing_load(self, w: float) -> float:
        """The clock's periodic foot term: w F_swing / (F_L + F_R), the swing foot's share of the load."""
        return w * self._swing_share

    def reward_heading(self, w: float) -> float:
        """Heading: w (1 - cos psi), psi the hip structure's yaw off the walking direction (world +x):
        cos psi = x_x / sqrt(x_x^2 + x_y^2), x the hip structure's x axis in the world frame."""
        return w * (1.0 - heading_cos(self._views.torso_xmat))

    def reward_action_rate(self, w: float) -> float:
        """Action rate: w sum((a_t - a_{t-1})^2) of the clipped actions."""
        return w * sum((a - b) * (a - b) for a, b in zip(self._act, self._prev_act, strict=True))  # in order


# The signature lists the fields LocoWorld adds to World or gives another default, with its defaults
# (World's others pass on in **env_kwargs).
_LOCO_FIELDS = tuple(
    n for n, d in LocoWorld.defaults().items() if n not in World.defaults() or World.defaults()[n] != d
)
BipedSlopeLocoEnv.__init__.__signature__ = init_signature(
    BipedSlopeLocoEnv.__init__, _LOCO_FIELDS, LocoWorld, keep_var=True
)
__all__ = ["PD_RATES", "BipedSlopeLocoEnv"]
