"""BipedSlope-v0's after-physics phase as array code over the rows of N envs (a batched step), and
BipedSlopeResidual-v0's (:class:`ResidualRows`: the residual composition over the rows around it).

:meth:`BipedSlopeEnv.after_physics <biped_slope_env.envs.biped_slope_v0.BipedSlopeEnv.after_physics>`
reads one MjData into Python floats and does a step's small arithmetic on them: heat, distance, falls,
reward, CoP, info, observation. :class:`BaseRows` does the same for N envs at once: the fields the phase
reads are copied out of the N MjData in one ``np.concatenate`` (the only per-row Python besides the info
dicts and the state written back), and each quantity is one NumPy expression over the rows, in the
scalar path's order of operations: ``sim.accessors.dot3`` and ``model.motor.WindingThermalModel.advance``
called on columns, and the sums of ``sim.accessors.load_sums`` and of the control cost as
``np.add.accumulate`` (sequential, where NumPy's ``sum`` pairs the terms). So row ``i`` gets the bits of
env ``i``'s own phase (``tests/envs/test_rows.py``, and every identity test of ``tests/vector``).

The envs stay the state's owner: the rows read each env's distance, windings and warning count at the
step (and the episode's constants, cached until the env resets), and write the new state back, so that
an env's attributes, its next scalar step and its ``reset`` are what they would be alone. A row runs
here only where :meth:`~biped_slope_env.envs.biped_slope_v0.BipedSlopeEnv.rows_ready` holds (the plane,
a nominal episode, the base observation); the caller runs the env's own phase for the others, and for a
row this phase leaves to it (a new MuJoCo warning or a diverged state: ``None`` in :meth:`step`'s
list), through ``resume_step``.

The math carries over to another array backend as it is written: every expression is over a leading
axis of rows.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from biped_slope_env.envs.biped_slope_residual_v0 import BipedSlopeResidualEnv
from biped_slope_env.envs.biped_slope_v0 import BipedSlopeEnv
from biped_slope_env.model import constants as C
from biped_slope_env.sim.accessors import dot3


def running_sums(a: np.ndarray) -> np.ndarray:
    """``a``'s sums over its axis 1 as a loop ``total = 0.0; total = total + a_k`` runs them, in order
    (``np.add.accumulate`` is sequential; NumPy's ``sum`` pairs the terms), for each row and column."""
    shape = (a.shape[0], 1, *a.shape[2:])
    return np.add.accumulate(np.concatenate([np.zeros(shape), a], axis=1), axis=1)[:, -1]


class BaseRows:
    """The after-physics phase of ``BipedSlopeEnv`` envs (the exact class) as array code over rows.

    ``BaseRows(envs)``: the unwrapped envs, sharing :meth:`~biped_slope_env.envs.biped_slope_v0.
    BipedSlopeEnv.row_constants` (see :meth:`supports`). :meth:`step` runs the phase of the envs it is
    given, after their physics.
    """

    def __init__(self, envs: Sequence[BipedSlopeEnv]):
        if not self.supports(envs):
            raise ValueError(
                f"{type(self).__name__} needs envs of the class {self.ENV.__name__} itself that share their "
                "row_constants(): the same fall thresholds, reward weights, drive and ambient"
                + (" (and one residual_scale)" if self.ENV is not BipedSlopeEnv else "")
            )
        self.envs = list(envs)
        e0 = self.envs[0]
        (
            self.cos_max_tilt,
            self.min_height,
            self.w_forward,
            self.w_healthy,
            self.w_ctrl,
            self.t_max,
            amps,
            _,
        ) = e0.row_constants()
        self.amps = np.array(amps)
        self.advance = e0.thermal.advance  # one motor's heat step, on floats or rows (same constants)
        index = e0.index
        self.torso = int(index.torso)
        self.feet = [int(f) for f in index.feet]
        self.cells = np.array([3 * int(s) + j for s in index.load_cell_sites for j in range(3)])
        # the sensors' bounds (a row observes the sensors alone: rows_ready)
        self.obs_low = e0.observer.low[: C.OBS_SENSOR_DIM]
        self.obs_high = e0.observer.high[: C.OBS_SENSOR_DIM]
        n = len(self.envs)
        # Each row's state between the steps the rows run (the env holds the same, written back at every
        # step): read again from the env where ``stale`` (it ran a step of its own) or it has reset (a
        # new ``row_episode``). ``episode_rows``: the CoM at reset, the walking direction, the floor
        # normal, the slope frame (3 + 3 + 3 + 9); ``heat``: the windings' then the housings' [deg C].
        self.stale = [True] * n
        self.episode: list[Any] = [None] * n  # the env's row_episode that episode_rows holds
        self.episode_rows = np.zeros((n, 18))
        self.dt = np.zeros(n)  # each row's control period [s]
        self.distance, self.warnings = np.zeros(n), np.zeros(n)
        self.heat = np.zeros((n, 2 * C.N_ACTUATORS))
        # The gather: the fields the phase reads, each env's views of them, copied in one concatenate.
        self.views: list[Any] = [None] * n
        self.fields: list[tuple] = [()] * n
        d = e0.data
        sizes = [d.sensordata.size, d.xpos.size, d.site_xpos.size, 3, d.ctrl.size, 9, d.qvel.size]
        self.columns = np.cumsum([0, *sizes, len(d.warning)])

    ENV: type = BipedSlopeEnv  # the exact class of the rows' envs

    @classmethod
    def supports(cls, envs: Sequence[Any]) -> bool:
        """Whether these envs can be rows of one :class:`BaseRows` (each an :attr:`ENV` itself, one
        ``row_constants()``)."""
        if not envs or any(type(e) is not cls.ENV for e in envs):
            return False
        first = envs[0].row_constants()
        return all(e.row_constants() == first for e in envs[1:])

    def controls(self, actions: np.ndarray) -> np.ndarray:
        """The controls of every env's step from the vector env's ``actions`` (``(n, 6)``, finite): the
        env's own clip of its action (elementwise, the same bits), as ``before_physics`` puts it into
        ``MjData.ctrl``."""
        return np.clip(actions.astype(np.float64), -1.0, 1.0)

    def _read_rows(self, idx: Sequence[int]) -> None:
        # The state of the rows that ran a step of their own or reset since their last step here, and
        # the views of the gather where an env bound new ones (a new MjData).
        envs, episode, stale = self.envs, self.episode, self.stale
        for i in [i for i in idx if stale[i] or envs[i].row_episode is not episode[i]]:
            e = envs[i]
            ep = episode[i] = e.row_episode
            self.episode_rows[i], self.dt[i] = [*ep[0], *ep[1], *ep[2], *ep[3]], ep[6]
            self.distance[i], self.warnings[i] = e.row_state()
            self.heat[i] = [*e.thermal.winding, *e.thermal.housing]
            stale[i] = False
        for i in [i for i in idx if envs[i].views is not self.views[i]]:
            v = self.views[i] = envs[i].views
            fields = v.sensordata, v.xpos, v.site_xpos, v.torso_com, v.actuator_force, v.torso_xmat, v.qvel
            self.fields[i] = (*fields, v.warning_number)

    def step(self, idx: Sequence[int], ctrl: np.ndarray) -> list[tuple | None]:
        """The after-physics phase of envs ``idx`` (each ``rows_ready()``, its physics just run on the
        clipped action ``ctrl[k]``, shape ``(len(idx), 6)``): each env's ``(obs, reward, terminated,
        truncated, info)``, the bits of its own ``after_physics``, its state written back; ``None`` for a
        row left to the env (a new MuJoCo warning or a non-finite velocity: ``env.resume_step``)."""
        if not idx:
            return []
        envs = [self.envs[i] for i in idx]
        self._read_rows(idx)
        n, c, fields = len(idx), self.columns, self.fields
        # The gather: every field the phase reads, out of each MjData, in one copy.
        g = np.concatenate([f for i in idx for f in fields[i]]).reshape(n, -1)
        s, xpos, site_xpos, com, force, xmat = (g[:, c[k] : c[k + 1]] for k in range(6))
        every = n == len(self.envs)  # all rows: the state arrays themselves, else the rows' copies
        rows = slice(None) if every else np.asarray(idx)
        ok = np.isfinite(g[:, c[6] : c[7]]).all(axis=1) & (g[:, c[7] :].sum(axis=1) <= self.warnings[rows])
        distance_before = self.distance[rows]
        ep = self.episode_rows[rows]
        com0, walk, normal, r = ep[:, 0:3], ep[:, 3:6], ep[:, 6:9], ep[:, 9:18]
        heat = self.heat[rows]

        # Heat: the env's two-node model (its advance, motor by motor in the env) on n x 6.
        nu = C.N_ACTUATORS
        winding, housing = self.advance(heat[:, :nu], heat[:, nu:], force * self.amps)
        # Distance along the walking direction, w . (c - c_0), and the falls (BipedSlopeEnv._check).
        distance = dot3(walk.T, (com - com0).T)
        torso = xpos[:, 3 * self.torso : 3 * self.torso + 3].T
        tilt = xmat[:, 8] < self.cos_max_tilt
        low = dot3(normal.T, torso) < self.min_height  # minus the plane's floor offset, 0: x - 0.0 is x
        contact = (s[:, C.SENSOR_FALL_CONTACTS] != 0.0).any(axis=1)
        overheat = [e.world.truncate_on_overheat for e in envs]  # the env reads its world's at each step
        overheated = (
            (winding > self.t_max).any(axis=1) & np.array(overheat) if any(overheat) else np.zeros(n, bool)
        )
        # Reward: -0.0 + forward + healthy - ctrl, each term as BipedSlopeEnv's reward_<name>; the
        # control cost's sum runs from 0.0 in actuator order.
        forward = self.w_forward * (distance - distance_before) / self.dt[rows]
        ctrl_cost = self.w_ctrl * np.add.accumulate(ctrl * ctrl, axis=1)[:, -1]  # squares: 0.0 + a = a
        reward = forward + self.w_healthy - ctrl_cost  # -0.0 + x is x
        # CoP, eq. (D.2)-(D.3) (sim.accessors.cop_xy, whose load_sums and cop_of_sums these are on rows):
        # undefined where the cells carry no load.
        f = s[:, C.OBS_LOAD_CELLS]
        sums = running_sums(
            np.concatenate(
                [f[:, :, None], f[:, :, None] * site_xpos[:, self.cells].reshape(-1, 8, 3)], axis=2
            )
        )  # (f_all, x, y, z) per row
        f_all = sums[:, 0]
        loaded = ~(f_all <= 1e-9)
        f0, f1 = 3 * self.feet[0], 3 * self.feet[1]
        p = sums[:, 1:] / np.where(loaded, f_all, 1.0)[:, None] - 0.5 * (
            xpos[:, f0 : f0 + 3] + xpos[:, f1 : f1 + 3]
        )
        t = p[:, :, None] * r.reshape(-1, 3, 3)[:, :, :2]  # p_j R_jc: the slope frame's x and y axes
        cop = t[:, 0] + t[:, 1] + t[:, 2]
        cop_valid = loaded & (cop[:, 0] == cop[:, 0])
        obs = np.clip(s[:, : C.OBS_SENSOR_DIM], self.obs_low, self.obs_high)
        if overheated.any():
            obs[overheated] = np.nan_to_num(obs[overheated], nan=0.0, posinf=0.0, neginf=0.0)

        # The rows' state, and the env's (the windings into its thermal model, the rest set_row_state).
        heat = np.concatenate([winding, housing], axis=1)
        if every and ok.all():
            self.distance, self.heat = distance, heat
        else:
            kept = np.asarray(idx)[ok]
            self.distance[kept], self.heat[kept] = distance[ok], heat[ok]
        heats = heat.tolist()
        out: list[tuple | None] = [None] * len(idx)
        ctrl_lists, distances, rewards = ctrl.tolist(), distance.tolist(), reward.tolist()
        forwards, costs, valid = forward.tolist(), ctrl_cost.tolist(), cop_valid.tolist()
        tilts, lows, contacts = tilt.tolist(), low.tolist(), contact.tolist()
        hot, oks = overheated.tolist(), ok.tolist()
        for k, e in enumerate(envs):
            if not oks[k]:
                self.stale[idx[k]] = True  # the env's own phase runs this step (resume_step)
                continue
            termination = "tilt" if tilts[k] else "height" if lows[k] else "contact" if contacts[k] else None
            truncation = "overheated" if hot[k] else None  # the only truncation a row here meets
            e.set_row_state(ctrl_lists[k], distances[k], termination)
            th, h = e.thermal, heats[k]
            th.winding, th.housing = h[: C.N_ACTUATORS], h[C.N_ACTUATORS :]
            ep = self.episode[idx[k]]
            info = {
                "slope_deg": ep[4],
                "cross_slope_deg": ep[5],
                "cop": cop[k] if valid[k] else np.zeros(2),
                "cop_valid": valid[k],
                "distance": distances[k],
                "reward_forward": forwards[k],
                "reward_healthy": self.w_healthy,
                "reward_ctrl": costs[k],
                "termination_reason": termination,
                "truncation_reason": truncation,
                "push_active": False,  # a nominal episode pushed by push() is not ready
                "winding_temp_c": winding[k],
            }
            out[k] = (obs[k], rewards[k], termination is not None, truncation is not None, info)
        return out


class ResidualRows(BaseRows):
    """``BipedSlopeResidual-v0``'s step over rows: :class:`BaseRows` with the residual composition.

    - :meth:`controls`: ``a = clip(a_base + residual_scale * clip(r, -1, 1), -1, 1)`` as one expression
      over the rows (``ResidualCore.compose`` on each env's floats, elementwise: the same bits), each
      env's ``a_base`` its core's last base action.
    - :meth:`step`: ``BipedSlope-v0``'s after-physics phase over the rows (:class:`BaseRows`), then each
      env's base controller sees its row's observation (``ResidualCore.observe``: the env's own
      controller, one per env; the vectorised gait costs more than one ``WalkingGait`` per row below
      ``policies.cop_walking.VECTORIZE_FROM`` rows, ``bench-speed``'s ``cop_predict``), and each result
      is the composed env's: the phase features appended, ``base_action``, ``residual``, ``action`` and
      ``phase_features`` in the info, as ``ResidualCore.after`` makes them.

    Envs share one ``residual_scale`` (:meth:`supports`). A row left to its env (``None`` from
    :class:`BaseRows`) gets its step's composition as ``core.pending``, which its own
    ``after_physics`` (``resume_step``) reads.
    """

    ENV = BipedSlopeResidualEnv

    def __init__(self, envs: Sequence[BipedSlopeResidualEnv]):
        super().__init__(envs)
        self.scale = self.envs[0].core.residual_scale
        self.pending: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # base, residual, action

    @classmethod
    def supports(cls, envs: Sequence[Any]) -> bool:
        """:meth:`BaseRows.supports`, and one ``residual_scale``."""
        return super().supports(envs) and len({e.core.residual_scale for e in envs}) == 1

    def controls(self, actions: np.ndarray) -> np.ndarray:
        """The composed actions of every env (the residuals ``actions``, ``(n, 6)``, finite)."""
        r = np.clip(actions.astype(np.float64), -1.0, 1.0)
        base = np.array([e.core.base_action for e in self.envs])
        a = np.clip(r * self.scale + base, -1.0, 1.0)
        self.pending = (base, r, a)
        return a

    def step(self, idx: Sequence[int], ctrl: np.ndarray) -> list[tuple | None]:
        """The composed envs' results of envs ``idx`` (their controls, ``ctrl``, from this step's
        :meth:`controls`); ``None`` for a row left to its env, as :meth:`BaseRows.step`."""
        inner = super().step(idx, ctrl)
        base, r, a = self.pending
        out: list[tuple | None] = [None] * len(idx)
        for k, i in enumerate(idx):
            core = self.envs[i].core
            if inner[k] is None:  # the env's own after_physics composes it (resume_step)
                core.pending = (base[i].tolist(), r[i].tolist(), a[i].copy())
                continue
            obs, reward, terminated, truncated, info = inner[k]
            core.observe(obs)  # the base sees the observation once, in order
            phase = np.array(core.phase)
            info["base_action"], info["residual"], info["action"] = base[i], r[i], a[i]
            info["phase_features"] = phase
            out[k] = (np.concatenate([obs, phase]), reward, terminated, truncated, info)
        return out


def rows_of(envs: Sequence[Any]) -> BaseRows | None:
    """The batched after-physics step of these envs: :class:`BaseRows` (``BipedSlope-v0``) or
    :class:`ResidualRows` (``BipedSlopeResidual-v0``) where one supports them all, else None."""
    for kind in (BaseRows, ResidualRows):
        if kind.supports(envs):
            return kind(envs)
    return None


__all__ = ["BaseRows", "ResidualRows", "rows_of", "running_sums"]
