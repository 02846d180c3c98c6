"""Domain randomisation of BipedSlope-v0: every term off by default, re-sampled every episode.

Each term is a range (or a scale) in :class:`Randomization`; ``None`` switches it off. The env samples
all terms at every reset from the episode's generator (``env.np_random``, seeded by ``reset(seed=...)``),
applies the physical ones to its MjModel (from the nominal values it kept at construction), and runs the
sensor and actuator ones in :class:`SensorPipeline` / :class:`ActionPipeline`. What was sampled is in
``info["randomization"]`` at reset and, with ``observe_randomization=True``, appended to the observation
(:meth:`Sample.vector`, for a privileged critic).

Default ranges (:data:`DEFAULT_RANGES`, what "all randomisation on" means in the benchmark), with the
reason for each:

=====================  ==================  ======================================================
term                   default             why
=====================  ==================  ======================================================
friction               (0.5, 1.2)          rubber soles on wood, vinyl, concrete
mass_scale             (0.85, 1.15)        +-15 % per link: batteries, wiring, the paper's unknown split
com_offset             0.01 m              +-1 cm per link and axis
motor_strength         (0.8, 1.1)          the torque constant (magnet temperature, wear): stall
                                           torque and current limit x s, back-EMF damping x s^2
joint_damping_scale    (0.7, 1.3)          the drives' damping (back-EMF, friction) varies with
                                           temperature and wear; one scale per drive (6)
load_cell_noise        0.3 N (std)         LMA-A-50N strain amplifier noise after A/D
load_cell_bias         0.3 N (+-)          drift of the zero offset
load_cell_lowpass_hz   5.0                 the paper's filter (Section 4.2)
encoder_noise          0.001 rad (std)     quantisation of the motor encoders behind the gears
action_latency         (0, 2) steps        driver and bus latency at 100 Hz
obs_delay              (0, 1) steps        A/D and counter-board read-out
push_impulse           (0.0, 0.4) N s      a light shove (0.1 m/s for the 4.12 kg robot)
=====================  ==================  ======================================================
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import mujoco
import numpy as np

PUSH_DIRECTIONS = ("lateral", "fore_aft", "any")

DEFAULT_RANGES: dict[str, Any] = {
    "friction": (0.5, 1.2),
    "mass_scale": (0.85, 1.15),
    "com_offset": 0.01,
    "motor_strength": (0.8, 1.1),
    "joint_damping_scale": (0.7, 1.3),
    "load_cell_noise": 0.3,
    "load_cell_bias": 0.3,
    "load_cell_lowpass_hz": 5.0,
    "encoder_noise": 0.001,
    "action_latency": (0, 2),
    "obs_delay": (0, 1),
    "push_impulse": (0.0, 0.4),
}


def _as_range(name: str, v: Any, lo_b: float, hi_b: float) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in v)
    except (TypeError, ValueError):
        raise ValueError(f"randomization.{name} must be a pair (low, high) or None, got {v!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"randomization.{name} must be finite, got {v!r}")
    if lo > hi:
        raise ValueError(f"randomization.{name} must have low <= high, got {v!r}")
    if lo < lo_b or hi > hi_b:
        raise ValueError(f"randomization.{name} must lie within [{lo_b}, {hi_b}], got {v!r}")
    return lo, hi


def _term(kind: str, lo: float, hi: float, default: Any = None) -> Any:
    """A field of :class:`Randomization`: its default (None: off) and the physical bounds [lo, hi] it is
    checked against at construction, as a ``kind``: "range" (a pair low <= high), "steps" (a pair of
    whole control steps) or "scalar" (a number)."""
    return field(default=default, metadata={"kind": kind, "bounds": (lo, hi)})


@dataclass(frozen=True)
class Randomization:
    """Ranges of the randomised terms; ``None`` = off. See the module docstring for units and defaults.

    ``push_time`` is the window [s] in which the push happens at a uniformly random time;
    ``push_direction`` is "lateral", "fore_aft" or "any" (uniform heading in the slope plane);
    ``push_duration`` [s] spreads the impulse over that time (a constant force of impulse/duration);
    ``mass_scale_common`` draws one ``mass_scale`` factor for all five bodies (a heavier robot, as the
    envelope's and the hard cells' mass axis scales it) instead of one per body.
    """

    friction: tuple[float, float] | None = _term("range", 0.05, 3.0)
    mass_scale: tuple[float, float] | None = _term("range", 0.2, 3.0)
    com_offset: float | None = _term("scalar", 0.0, 0.05)
    motor_strength: tuple[float, float] | None = _term("range", 0.1, 2.0)
    joint_damping_scale: tuple[float, float] | None = _term("range", 0.0, 5.0)
    load_cell_noise: float | None = _term("scalar", 0.0, 20.0)
    load_cell_bias: float | None = _term("scalar", 0.0, 20.0)
    load_cell_lowpass_hz: float | None = _term("scalar", 0.1, 500.0)
    encoder_noise: float | None = _term("scalar", 0.0, 0.1)
    action_latency: tuple[int, int] | None = _term("steps", 0, 5)
    obs_delay: tuple[int, int] | None = _term("steps", 0, 5)
    push_impulse: tuple[float, float] | None = _term("range", 0.0, 5.0)
    push_time: tuple[float, float] = _term("range", 0.0, 3600.0, (2.0, 10.0))
    push_direction: str = "any"
    push_duration: float = _term("scalar", 0.001, 0.5, 0.05)
    friction_margin: float = _term("scalar", 0.0, 1.0, 0.05)
    mass_scale_common: bool = False

    def __post_init__(self):
        if not isinstance(self.mass_scale_common, bool):
            raise ValueError(
                f"randomization.mass_scale_common must be true or false, got {self.mass_scale_common!r}"
            )
        for name in ("push_time", "push_direction", "push_duration", "friction_margin"):
            if getattr(self, name) is None:
                raise ValueError(
                    f"randomization.{name} cannot be None (it is a setting, not a term to switch off)"
                )
        for f in fields(self):  # each term against its physical bounds (_term)
            v, kind = getattr(self, f.name), f.metadata.get("kind")
            if v is None or kind is None:
                continue
            name, (lo_b, hi_b) = f.name, f.metadata["bounds"]
            if kind == "scalar":
                try:
                    x = float(v)
                except (TypeError, ValueError):
                    raise ValueError(f"randomization.{name} must be a number or None, got {v!r}") from None
                if not (math.isfinite(x) and lo_b <= x <= hi_b):
                    raise ValueError(f"randomization.{name} must lie within [{lo_b}, {hi_b}], got {v!r}")
                object.__setattr__(self, name, x)
                continue
            lo, hi = _as_range(name, v, lo_b, hi_b)
            if kind == "steps":
                if lo != int(lo) or hi != int(hi):
                    raise ValueError(f"randomization.{name} must be whole control steps, got {v!r}")
                lo, hi = int(lo), int(hi)
            object.__setattr__(self, name, (lo, hi))
        if self.push_direction not in PUSH_DIRECTIONS:
            raise ValueError(
                f"randomization.push_direction must be one of {PUSH_DIRECTIONS}, got {self.push_direction!r}"
            )

    @classmethod
    def from_any(cls, value: Randomization | dict | str | None) -> Randomization:
        """From a Randomization, a dict of ranges (YAML), "default" (all terms at DEFAULT_RANGES) or None."""
        if value is None:
            return cls()
        if isinstance(value, cls):
            return value
        if isinstance(value, str):
            if value != "default":
                raise ValueError(f"randomization must be a dict of ranges, 'default' or None, got {value!r}")
            return cls(**DEFAULT_RANGES)
        if not isinstance(value, dict):
            raise ValueError(
                f"randomization must be a dict of ranges, 'default' or None, got {type(value).__name__}"
            )
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(value) - known)
        if unknown:
            raise ValueError(f"unknown randomization terms {unknown}; allowed: {sorted(known)}")
        return cls(**value)

    @classmethod
    def single(cls, term: str) -> Randomization:
        """Only ``term`` on, at its default range (the robustness table's rows)."""
        if term not in DEFAULT_RANGES:
            raise ValueError(f"unknown randomization term {term!r}; allowed: {sorted(DEFAULT_RANGES)}")
        return cls(**{term: DEFAULT_RANGES[term]})

    @property
    def active(self) -> bool:
        return any(getattr(self, n) is not None for n in DEFAULT_RANGES)


N_BODIES_RANDOMISED = 5  # torso, two legs, two feet
N_ACTUATORS = 6


@dataclass
class Sample:
    """What was drawn for one episode (nominal values where a term is off)."""

    friction: float
    mass_scale: np.ndarray  # (5,) torso, leg_L, leg_R, foot_L, foot_R
    com_offset: np.ndarray  # (5, 3) [m]
    motor_strength: np.ndarray  # (6,)
    joint_damping_scale: np.ndarray  # (6,) the drives' velocity bias, actuator order
    load_cell_bias: np.ndarray  # (8,) [N]
    action_latency: int
    obs_delay: int
    push_time: float  # [s], inf = no push
    push_impulse: np.ndarray  # (3,) [N s] in the slope frame (x forward, y left, z normal)
    friction_insufficient: bool = False

    def as_info(self) -> dict[str, Any]:
        d = asdict(self)
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in d.items()}

    def vector(self) -> np.ndarray:
        """Fixed-length privileged vector (44 values) for an asymmetric critic."""
        return np.concatenate(
            [
                [self.friction],
                self.mass_scale,
                self.com_offset.ravel(),
                self.motor_strength,
                self.joint_damping_scale,
                self.load_cell_bias,
                [self.action_latency, self.obs_delay, float(self.friction_insufficient)],
            ]
        )


PRIVILEGED_DIM = 1 + 5 + 15 + 6 + 6 + 8 + 3


def sample(
    cfg: Randomization, rng: np.random.Generator, nominal_friction: float, slope: float, cross: float
) -> Sample:
    """Draw one episode's values. Terms that are off draw nothing (so they leave ``rng`` untouched)."""

    def u(r, size=None):
        return rng.uniform(r[0], r[1], size)

    friction = float(u(cfg.friction)) if cfg.friction else nominal_friction
    if not cfg.mass_scale:
        mass_scale = np.ones(5)
    elif cfg.mass_scale_common:
        mass_scale = np.full(5, u(cfg.mass_scale))
    else:
        mass_scale = u(cfg.mass_scale, 5)
    s = Sample(
        friction=friction,
        mass_scale=mass_scale,
        com_offset=rng.uniform(-cfg.com_offset, cfg.com_offset, (5, 3))
        if cfg.com_offset
        else np.zeros((5, 3)),
        motor_strength=u(cfg.motor_strength, 6) if cfg.motor_strength else np.ones(6),
        joint_damping_scale=u(cfg.joint_damping_scale, 6) if cfg.joint_damping_scale else np.ones(6),
        load_cell_bias=rng.uniform(-cfg.load_cell_bias, cfg.load_cell_bias, 8)
        if cfg.load_cell_bias
        else np.zeros(8),
        action_latency=int(rng.integers(cfg.action_latency[0], cfg.action_latency[1] + 1))
        if cfg.action_latency
        else 0,
        obs_delay=int(rng.integers(cfg.obs_delay[0], cfg.obs_delay[1] + 1)) if cfg.obs_delay else 0,
        push_time=math.inf,
        push_impulse=np.zeros(3),
    )
    if cfg.push_impulse:
        s.push_time = float(u(cfg.push_time))
        s.push_impulse = push_vector(float(u(cfg.push_impulse)), cfg.push_direction, rng)
    # The friction cone must hold the steepest gradient of the floor plane, with a margin.
    steepest = math.acos(min(1.0, math.cos(slope) * math.cos(cross)))
    s.friction_insufficient = friction < math.tan(steepest) + cfg.friction_margin
    return s


def push_vector(magnitude: float, direction: str, rng: np.random.Generator | None = None) -> np.ndarray:
    """Impulse [N s] in the slope frame: "lateral" (+-y), "fore_aft" (+-x) or "any" (uniform heading)."""
    if direction not in PUSH_DIRECTIONS:
        raise ValueError(f"push direction must be one of {PUSH_DIRECTIONS}, got {direction!r}")
    rng = rng or np.random.default_rng()
    if direction == "any":
        h = rng.uniform(-math.pi, math.pi)
        return magnitude * np.array([math.cos(h), math.sin(h), 0.0])
    sign = 1.0 if rng.uniform() < 0.5 else -1.0
    return (
        magnitude
        * sign
        * (np.array([0.0, 1.0, 0.0]) if direction == "lateral" else np.array([1.0, 0.0, 0.0]))
    )


class ModelRandomizer:
    """Applies a :class:`Sample`'s physical terms to an MjModel, from the nominal values kept at init.

    ``bodies``: the five randomised body ids (torso, leg_L, leg_R, foot_L, foot_R); ``friction_geoms``:
    the floor and the sole pads (MuJoCo takes the larger friction of a pair, so all get the sample);
    ``hinge_dofs``: the eight joint dofs. The motor strength s scales each actuator's gear, which is
    what a torque constant s k_t does to the drive: stall torque and current limit by s, back-EMF
    damping by s^2. The damping scale multiplies the actuators' velocity bias (the back-EMF).

    After the new masses, inertias and CoM offsets, ``mj_setConst`` recomputes the model's derived
    constants at qpos0 (``body_invweight0``, ``dof_invweight0``, ``tendon_invweight0``, ...), as the
    compiler does. The constraint solver scales every constraint's impedance by them; left at the
    nominal values, a 1 cm CoM offset of the feet made the double-support ankle loop oscillate and the
    walking gait fall (12 of 12 episodes walk with the recomputation, 4 of 12 without;
    ``tests/sim/test_randomization.py``).
    """

    def __init__(self, model, bodies: np.ndarray, friction_geoms: np.ndarray, hinge_dofs: np.ndarray):
        self.model = model
        self.bodies, self.friction_geoms, self.hinge_dofs = bodies, friction_geoms, hinge_dofs
        self.mass = model.body_mass[bodies].copy()
        self.inertia = model.body_inertia[bodies].copy()
        self.ipos = model.body_ipos[bodies].copy()
        self.friction = model.geom_friction[friction_geoms, 0].copy()
        self.gear = model.actuator_gear[:, 0].copy()
        self.bias = model.actuator_biasprm[:, 2].copy()
        self._scratch = None  # MjData for mj_setConst, made on the first apply

    @property
    def nominal_friction(self) -> float:
        return float(self.friction[0])

    def apply(self, s: Sample) -> None:
        m = self.model
        m.body_mass[self.bodies] = self.mass * s.mass_scale
        m.body_inertia[self.bodies] = self.inertia * s.mass_scale[:, None]
        m.body_ipos[self.bodies] = self.ipos + s.com_offset
        m.geom_friction[self.friction_geoms, 0] = s.friction
        m.actuator_gear[:, 0] = self.gear * s.motor_strength
        m.actuator_biasprm[:, 2] = self.bias * s.joint_damping_scale
        if self._scratch is None:
            self._scratch = mujoco.MjData(m)
        mujoco.mj_setConst(m, self._scratch)  # derived constants of the new inertial parameters


class SensorPipeline:
    """Load-cell noise, bias and 5 Hz low-pass; encoder noise; observation delay (whole control steps).

    Applied to the clean observation in this order: bias + noise on the load cells, the low-pass, encoder
    noise (angles; velocities get the noise differentiated over one control step), then the delay line.
    """

    def __init__(self, cfg: Randomization, dt: float, load_cells: slice, enc_pos: slice, enc_vel: slice):
        self.cfg, self.dt = cfg, dt
        self.lc, self.ep, self.ev = load_cells, enc_pos, enc_vel
        self.alpha = (
            1.0 - math.exp(-2.0 * math.pi * cfg.load_cell_lowpass_hz * dt)
            if cfg.load_cell_lowpass_hz
            else None
        )
        self.active = any(
            getattr(cfg, n) is not None
            for n in (
                "load_cell_noise",
                "load_cell_bias",
                "load_cell_lowpass_hz",
                "encoder_noise",
                "obs_delay",
            )
        )

    def reset(self, s: Sample, rng: np.random.Generator) -> None:
        self.sample, self.rng = s, rng
        self._filtered = None
        self._prev_enc_noise = None
        self._queue: deque = deque(maxlen=s.obs_delay + 1)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        if not self.active:
            return obs
        obs = obs.copy()
        cfg = self.cfg
        f = obs[self.lc] + self.sample.load_cell_bias
        if cfg.load_cell_noise:
            f = f + self.rng.normal(0.0, cfg.load_cell_noise, f.shape)
        if self.alpha is not None:
            self._filtered = (
                f if self._filtered is None else self._filtered + self.alpha * (f - self._filtered)
            )
            f = self._filtered
        obs[self.lc] = f
        if cfg.encoder_noise:
            n = self.rng.normal(0.0, cfg.encoder_noise, obs[self.ep].shape)
            obs[self.ep] += n
            if self._prev_enc_noise is not None:
                obs[self.ev] += (n - self._prev_enc_noise) / self.dt
            self._prev_enc_noise = n
        if not self._queue:
            self._queue.extend([obs] * self._queue.maxlen)  # the first read fills the delay line
        else:
            self._queue.append(obs)
        return self._queue[0]


class ActionPipeline:
    """Action latency: the action applied is the one commanded ``latency`` control steps earlier."""

    latency = 0

    def reset(self, latency: int, n_act: int) -> None:
        self._queue: deque = deque([np.zeros(n_act)] * latency, maxlen=latency + 1)
        self.latency = latency

    def __call__(self, action: np.ndarray) -> np.ndarray:
        if self.latency == 0:
            return action
        self._queue.append(action.copy())
        return self._queue.popleft()
