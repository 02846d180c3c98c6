"""BipedSlopeLoco-v0's commanded speed and the gait clock it sets, as one component of the env.

:class:`SpeedCommand` holds the task's settings (checked once) and one episode's state: the command
asked for, the speed the policy sees and is paid to track (the command ramped up from standing, through
the governor and the climb cap), the low-passed speed it is measured against, and the clock's phase and
frequency. The env starts it at reset (:meth:`SpeedCommand.start`), advances it with each step's progress
(:meth:`SpeedCommand.advance`, before the reward) and ticks the clock after the step
(:meth:`SpeedCommand.tick`). The gradient it caps on is the one under the ankles, passed in at each call.
With ``clock_modulation`` m > 0 the policy sets the clock's rate each step (:meth:`SpeedCommand.modulate`):
the phase advances at (1 + m a) times the command's frequency, a in [-1, 1] the action's last entry.

The caps share one law, :func:`power_capped`: on a climb of gradient s the speed at which lifting the
robot's nominal weight m g up the gradient takes P watts, P / (m g sin s). The descent governor
(``descent_governor_w``) applies it to a descent, gradient -s: the speed at which gravity does P watts of
work on the robot going down, which the gait has to take out (at its impacts and through the drives).
"""

from __future__ import annotations

import math

from biped_slope_env.envs.biped_slope_gait_v0 import MAX_COMMAND_MPS
from biped_slope_env.validation import check_flag, check_number, check_pair

MAX_CLOCK_HZ = 5.0  # the clock's largest frequency at any command [Hz]
MAX_CLOCK_MODULATION = 0.9  # the clock's rate stays within (0.1, 1.9) times the command's frequency


def power_capped(v: float, power: float, weight_n: float, slope: float) -> float:
    """The speed ``v`` [m/s] capped on a climb of gradient ``slope`` [rad] at ``power`` > 0 [W]: at most
    P / (m g sin s), ``weight_n`` = m g [N] (0 W, or no climb: no cap)."""
    if power <= 0.0 or slope <= 0.0:
        return v
    return min(v, power / (weight_n * math.sin(slope)))


class SpeedCommand:
    """The commanded speed, its tracking and the gait clock of one env (the env's keywords of the same
    names; see ``BipedSlopeLocoEnv``'s docstring). :meth:`bind` gives it the control period and the
    robot's nominal weight once the model exists; :meth:`start` begins each episode (and must come first)."""

    def __init__(
        self,
        command_speed_range: tuple[float, float],
        clock_hz: float,
        clock_hz_per_mps: float,
        tracking_sigma_rel: float,
        tracking_sigma_floor_mps: float,
        tracking_sigma_capped: bool,
        command_governor_w: float,
        tracking_tau_s: float,
        command_ramp_s: float,
        clock_modulation: float = 0.0,
        descent_governor_w: float = 0.0,
    ):
        self.range = check_pair("command_speed_range", command_speed_range, 0.0, MAX_COMMAND_MPS)
        self.clock_hz = check_number("clock_hz", clock_hz, 0.0, MAX_CLOCK_HZ, open_low=True)
        self.clock_hz_per_mps = check_number("clock_hz_per_mps", clock_hz_per_mps, 0.0, 100.0)
        if self.clock_freq(self.range[1]) > MAX_CLOCK_HZ:
            raise ValueError(
                f"the clock at the top command, clock_hz + clock_hz_per_mps * {self.range[1]}, must "
                f"be <= {MAX_CLOCK_HZ} Hz"
            )
        self.sigma_rel = check_number("tracking_sigma_rel", tracking_sigma_rel, 0.0, 10.0, open_low=True)
        self.sigma_floor = check_number(
            "tracking_sigma_floor_mps", tracking_sigma_floor_mps, 0.0, MAX_COMMAND_MPS, open_low=True
        )
        self.sigma_capped = check_flag("tracking_sigma_capped", tracking_sigma_capped)
        self.governor_w = check_number("command_governor_w", command_governor_w, 0.0, 100.0)
        self.descent_w = check_number("descent_governor_w", descent_governor_w, 0.0, 100.0)
        self.tau_s = check_number("tracking_tau_s", tracking_tau_s, 0.0, 60.0, open_low=True)
        self.ramp_s = check_number("command_ramp_s", command_ramp_s, 0.0, 60.0)
        self.modulation = check_number("clock_modulation", clock_modulation, 0.0, MAX_CLOCK_MODULATION)
        self.alpha, self.weight_n = 0.0, 1.0  # bind() sets them; start() each episode's state

    def bind(self, dt: float, weight_n: float) -> None:
        """The low-pass of the measured speed at the control period ``dt`` [s]; the nominal weight m g
        [N] that the caps lift."""
        self.alpha = 1.0 - math.exp(-dt / self.tau_s)
        self.weight_n = weight_n

    def start(self, command: float, slope: float) -> None:
        """An episode at ``command`` [m/s] from standing, the clock at phase 0, on gradient ``slope``."""
        self.command = command
        self.steps = 0
        self.v_target = 0.0
        self.sigma_track = self.tracking_sigma(command)
        self.freq = self.clock_freq(self.governed(command, slope))
        self.phase = 0.0
        self.speed = 0.0
        self.rate = 1.0  # the clock's rate over the command's frequency (clock_modulation)

    def clock_freq(self, v: float) -> float:
        """The clock's frequency [Hz] at the speed ``v``: clock_hz + clock_hz_per_mps v."""
        return self.clock_hz + self.clock_hz_per_mps * v

    def tracking_sigma(self, v: float) -> float:
        """The tracking width's square at the speed ``v``: max(rel v, floor)^2 [m^2/s^2]."""
        s = max(self.sigma_rel * v, self.sigma_floor)
        return s * s

    def ramped(self, n: int, dt: float) -> float:
        """The speed tracked on the episode's step ``n`` (from 1): the command, ramped up from 0 over
        ``command_ramp_s``."""
        ramp = self.ramp_s
        return self.command if ramp <= 0.0 else self.command * min(1.0, n * dt / ramp)

    def governed(self, v: float, slope: float) -> float:
        """The command ``v`` through the governors: ``command_governor_w`` on a climb,
        ``descent_governor_w`` on a descent (the same law on the gradient -s)."""
        v = power_capped(v, self.governor_w, self.weight_n, slope)
        return power_capped(v, self.descent_w, self.weight_n, -slope)

    def observed(self, slope: float, dt: float) -> float:
        """The command the next step's observation shows: the ramped command, governed."""
        return self.governed(self.ramped(self.steps + 1, dt), slope)

    def advance(self, v: float, slope: float, dt: float, climb_power_w: float) -> None:
        """A step's measured speed ``v`` [m/s] into the low-pass; the step's tracked speed (ramped,
        governed, under the climb cap ``climb_power_w``); with a governor on, the clock of the
        governed command on the gradient under the ankles now."""
        self.speed += self.alpha * (v - self.speed)
        self.steps += 1
        self.v_target = power_capped(
            self.governed(self.ramped(self.steps, dt), slope), climb_power_w, self.weight_n, slope
        )
        if self.governor_w > 0.0 or self.descent_w > 0.0:
            self.freq = self.clock_freq(self.governed(self.command, slope))

    def tracking(self, w: float, slope: float, climb_power_w: float) -> float:
        """The tracking reward: w exp(-(v - v_target)^2 / s^2); with ``tracking_sigma_capped`` on a
        climb cap, s that of the capped command."""
        err = self.speed - self.v_target
        if self.sigma_capped and climb_power_w > 0.0:
            capped = power_capped(self.command, climb_power_w, self.weight_n, slope)
            return w * math.exp(-err * err / self.tracking_sigma(capped))
        return w * math.exp(-err * err / self.sigma_track)

    def modulate(self, a: float) -> None:
        """The clock's rate for the next step, 1 + m a (``a`` in [-1, 1], m ``clock_modulation``)."""
        self.rate = 1.0 + self.modulation * a

    def next_phase(self, dt: float) -> float:
        """The phase one control step on, unwrapped (in [0, 2))."""
        return self.phase + self.freq * self.rate * dt

    def tick(self, dt: float) -> None:
        """The clock one control step on."""
        self.phase = self.next_phase(dt) % 1.0

    def info(self) -> dict[str, float]:
        """The command's entries of the env's info."""
        return {
            "command_speed_mps": self.command,
            "target_speed_mps": self.v_target,
            "speed_mps": self.speed,
            "clock_phase": self.phase,
            "clock_hz": self.freq * self.rate,
        }


__all__ = ["MAX_CLOCK_HZ", "MAX_CLOCK_MODULATION", "SpeedCommand", "power_capped"]
