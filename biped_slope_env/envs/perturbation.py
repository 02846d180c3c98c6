"""An episode's perturbations: the randomisation draw (``sim.randomization``) and the push schedule.

:class:`Perturbations` is the part of ``BipedSlope-v0``'s state that the randomisation and the pushes
own: the model's nominal values and the sensor and actuator pipelines (made once per env), the episode's
draw, its push (a constant force on the hip structure over whole control steps) and the privileged vector
of the draw that a critic observes. The env draws at reset (:meth:`Perturbations.draw`), applies the
delayed action and the push before each step's physics (:meth:`Perturbations.apply`, only while
:attr:`Perturbations.active`), and reads :attr:`Perturbations.sample` for its observation and info.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biped_slope_env.model import constants as C
from biped_slope_env.sim import fixed_order
from biped_slope_env.sim.accessors import BipedIndex, slope_rotation
from biped_slope_env.sim.randomization import (
    PRIVILEGED_DIM,
    ActionPipeline,
    ModelRandomizer,
    Randomization,
    SensorPipeline,
    sample,
)

MAX_PUSH_IMPULSE = 20.0  # [N s]: 5 m/s for the 4.12 kg robot, far past any survivable push


class Perturbations:
    """The randomisation draw and the push schedule of one env's episodes.

    Args:
        model: The env's model (the randomiser keeps its nominal values).
        index: The model's indices (bodies, pads, floor, joints).
        floor_geoms: The floor's geoms (the plane, or the ramps' boxes): their friction is drawn.
        randomization: The world's randomisation config (the sensor pipeline's noise and delays).
        dt: The control period [s] at construction (the sensor pipeline's filters).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        index: BipedIndex,
        floor_geoms: np.ndarray,
        randomization: Randomization,
        dt: float,
    ):
        self.model_rand = ModelRandomizer(
            model,
            np.array([model.body(n).id for n in C.BODIES]),
            np.concatenate([floor_geoms, index.pads]),
            index.joint_dof,
        )
        self.sensors = SensorPipeline(
            randomization, dt, C.OBS_LOAD_CELLS, C.OBS_ENCODER_POS, C.OBS_ENCODER_VEL
        )
        self.actions = ActionPipeline()
        self.sample = None  # the episode's draw; None for a nominal episode
        self.friction_insufficient = False
        self.active = False  # latency or a push: the step's slower branch (apply)
        self._privileged_of: tuple | None = None  # what privileged()'s vector was made of
        self._privileged_vec = np.zeros(PRIVILEGED_DIM)
        self.clear()

    def clear(self) -> None:
        """No push scheduled; the step count from 0."""
        self.k = 0  # control steps since reset
        self.push_at, self.push_n, self.push_left = -1, 0, 0
        self.push_force = np.zeros(3)

    def draw(
        self,
        world,
        np_random: np.random.Generator,
        slope: float,
        cross: float,
        steepest: float,
        dt: float,
        nu: int,
    ) -> None:
        """Sample this episode's randomisation (nothing is drawn for terms that are off) and apply it.

        ``slope``: the gradient at the start [rad]; ``steepest``: the steepest one of the floor (for the
        friction check; = slope on the plane); ``dt``: the control period the push is timed in."""
        self.clear()
        cfg = world.randomization
        s = sample(cfg, np_random, self.model_rand.nominal_friction, steepest, cross)
        self.friction_insufficient = s.friction_insufficient
        if not cfg.active:
            self.sample, self.active = None, False
            return
        if world.randomization_share < 1.0 and np_random.random() >= world.randomization_share:
            # a nominal episode: the model back at its nominal values
            nominal = sample(Randomization(), np_random, self.model_rand.nominal_friction, steepest, cross)
            self.model_rand.apply(nominal)
            self.actions.reset(0, nu)
            self.friction_insufficient = nominal.friction_insufficient
            self.sample, self.active = None, False
            return
        self.model_rand.apply(s)
        self.sensors.reset(s, np_random)
        self.actions.reset(s.action_latency, nu)
        self.sample = s
        if math.isfinite(s.push_time):
            self.push_n = max(1, round(cfg.push_duration / dt))
            force = fixed_order.matmul(slope_rotation(slope, cross), s.push_impulse)
            self.push_force = force / (self.push_n * dt)
            self.push_at = round(s.push_time / dt)
        self.active = s.action_latency > 0 or self.push_at >= 0

    def schedule_push(self, impulse, duration: float, slope_frame: np.ndarray, dt: float) -> None:
        """A push from the next step on: ``impulse`` (3,) [N s] in the slope frame, as a constant force
        ``impulse / T`` for ``T = n dt``, the whole control steps nearest to ``duration`` [s] (at least
        one), so the impulse is exact."""
        try:
            j = np.asarray(impulse, dtype=np.float64).reshape(3)
        except (TypeError, ValueError):
            raise ValueError(f"push impulse must be 3 numbers [N s] (slope frame), got {impulse!r}") from None
        if not np.isfinite(j).all() or np.linalg.norm(j) > MAX_PUSH_IMPULSE:
            raise ValueError(f"push impulse must be finite with |J| <= {MAX_PUSH_IMPULSE} N s, got {j}")
        try:
            duration = float(duration)
        except (TypeError, ValueError):
            raise ValueError(f"push duration must be a number of seconds, got {duration!r}") from None
        if not (math.isfinite(duration) and 0 < duration <= 1.0):
            raise ValueError(f"push duration must lie in (0, 1] s, got {duration}")
        n = max(1, round(duration / dt))
        self.push_force = fixed_order.matmul(slope_frame, j) / (n * dt)
        self.push_at, self.push_n = self.k, n
        self.active = True

    def apply(self, ctrl: np.ndarray, ctrl_view: np.ndarray, xfrc: np.ndarray, body: int) -> None:
        """Before a step: the delayed action into ``ctrl_view`` (MjData.ctrl), and the push force into
        row ``body`` (the hip structure) of ``xfrc`` (MjData.xfrc_applied) if one is due."""
        if self.actions.latency:
            ctrl_view[:] = self.actions(ctrl.copy())
        k, start = self.k, self.push_at
        if start >= 0 and start <= k < start + self.push_n:
            xfrc[body, :3] = self.push_force
            self.push_left = start + self.push_n - k
        elif self.push_left:
            xfrc[body, :3] = 0.0
            self.push_left = 0
        self.k = k + 1

    def privileged(self, slope: float, cross: float) -> np.ndarray:
        """The draw's vector (``Sample.vector``, the nominal values when nothing is drawn): one per
        episode and per slope (whose friction check it holds), made on the first step that needs it and
        kept while the draw and the slope stand."""
        of, was = (self.sample, slope, cross), self._privileged_of
        if was is None or any(a is not b for a, b in zip(of, was, strict=True)):
            if self.sample is None:  # randomisation off: the nominal values
                nominal = Randomization()
                self._privileged_vec = sample(
                    nominal, np.random.default_rng(0), self.model_rand.nominal_friction, slope, cross
                ).vector()
            else:
                self._privileged_vec = self.sample.vector()
            self._privileged_of = of
        return self._privileged_vec
