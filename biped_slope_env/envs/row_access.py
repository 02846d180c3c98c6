"""What a batched step reads and writes of a ``BipedSlopeEnv``: its side of the rows' contract.

:class:`~biped_slope_env.envs.rows.BaseRows` runs the after-physics phase of N envs as array code, and the
vector engine (``biped_slope_env.vector.engine``) runs the phases of N envs itself. Both read an env's
state through :class:`RowAccess`, a base class of ``BipedSlopeEnv``: the views of its MjData and its
thermal model, whether a step can run as a row, the constants of the env's life and of its episode, and
the state a row step reads and writes back. An env stays the owner of its state: its next scalar step
and its ``reset`` are what they would be alone.
"""

from __future__ import annotations

from biped_slope_env.model import motor


class RowAccess:
    """The batched step's reads and writes of a ``BipedSlopeEnv`` (mixed into it; every attribute it
    reads is the env's)."""

    row_episode: tuple | None = None  # the episode's constants of the rows (start_row_episode)

    @property
    def views(self):
        """The per-step views of ``self.data`` (:class:`~biped_slope_env.sim.accessors.BipedViews`)."""
        return self._views

    @property
    def thermal(self) -> motor.WindingThermalModel:
        """The six windings' thermal model (its ``winding`` and ``housing`` lists are the state)."""
        return self.heat.thermal

    def rows_ready(self) -> bool:
        """Whether this step's after-physics phase can run as a row of :class:`~biped_slope_env.envs.rows
        .BaseRows`: the plane, a nominal episode (no randomisation draw, push or latency), no appended
        observation, no human rendering. The rows take the exact classes they know only
        (``BaseRows.ENV``: ``BipedSlope-v0``'s, and ``BipedSlopeResidual-v0``'s for ``ResidualRows``): another
        subclass extends the phase."""
        return not (
            self._ramps
            or self.perturbations.active
            or self.perturbations.sample is not None
            or self._observe_slope
            or self._observe_rand
            or self.render_mode == "human"
        )

    def row_constants(self) -> tuple:
        """What the rows' math reads that is fixed for the env's life: fall thresholds, reward weights
        (compiled at ``__init__``), winding limit, the drive's amperes per unit of force, the ambient
        temperature. Envs stepped as rows of one :class:`~biped_slope_env.envs.rows.BaseRows` share it.
        (The control period is the episode's, ``row_episode``; the overheat switch is read at each step.)"""
        w = self.world
        return (
            self.checks.cos_max_tilt,
            self.checks.min_height,
            float(w.forward_reward_weight),
            float(w.healthy_reward),
            float(w.ctrl_cost_weight),
            self.heat.t_max,
            tuple(self.heat.amps_per_force),
            float(w.ambient_temp_c),
        )

    def row_state(self) -> tuple[float, int]:
        """The distance [m] and MuJoCo's warning count: the step's state the rows read (with the windings,
        :attr:`thermal`)."""
        return self._distance, self.checks.warnings

    def set_row_state(self, ctrl: list[float], distance: float, termination_reason: str | None) -> None:
        """A step run as a row: its clipped action, the new distance and the termination, as
        :meth:`before_physics` and :meth:`after_physics` leave them (the rows write the windings into
        :attr:`thermal`)."""
        self._ctrl_list, self._d_prev = ctrl, self._distance
        self._distance, self._termination_reason = distance, termination_reason
        self.elapsed_steps += 1

    def resume_step(self, ctrl: list[float]):
        """:meth:`after_physics` of a step whose action (clipped, ``ctrl``) the rows put into ``ctrl``:
        the scalar phase, where the rows leave a row to it (a MuJoCo warning, a diverged state)."""
        self._ctrl_list, self._d_prev = ctrl, self._distance
        return self.after_physics()

    def take_step(self, result: tuple) -> None:
        """The result of this step's phases, run by the vector engine: the next :meth:`step` returns it
        (the action it gets is the one the phases ran on)."""
        self._taken = result

    def start_row_episode(self) -> None:
        """At each reset, once the robot stands on the floor: the episode's constants of the rows."""
        # What the rows' math (envs.rows) reads that is fixed for the episode on the plane, a new tuple
        # at every reset: the CoM at reset, the walking direction, the floor normal, the slope frame
        # (flat, row-major), the slope and cross slope [deg], the control period [s].
        f = self.floor
        self.row_episode = (
            self._com0_list,
            f.walk_dir_list,
            f.normal_list,
            f.frame_list,
            f.slope_deg,
            f.cross_deg,
            self._dt,
        )


__all__ = ["RowAccess"]
