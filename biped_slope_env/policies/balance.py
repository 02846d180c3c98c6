"""The paper's double-support balance controller as a policy: CoP tracking with gravity compensation
(eqs. (2)-(4), :class:`~biped_slope_env.control.balance.CoPBalanceController`) toward a desired lateral
CoP ``P_d(t)``, with the SB3 ``predict`` interface."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from biped_slope_env.control.balance import CoPBalanceController
from biped_slope_env.policies.env_info import env_drive, env_dt


class BalancePolicy:
    """Track ``reference`` (a constant ``P_d`` [m], positive towards the right foot, or a function of
    the episode's time [s]) in double support, one env at a time: ``predict`` takes one observation (or
    a batch of one) and acts on ``P_d`` at the step's time, ``k dt`` for the episode's ``k``-th step.

    ``controller``: a :class:`CoPBalanceController` to run (its gains, hold, start time); by default one
    with the paper's gains on the env's control period and drive. ``episode_start`` (the runner's) resets
    it and the clock."""

    def __init__(
        self,
        env: Any = None,
        controller: CoPBalanceController | None = None,
        reference: float | Callable[[float], float] = 0.0,
        **controller_kwargs: Any,
    ):
        if controller is None:
            if env is None:
                raise ValueError("BalancePolicy needs the env it runs on (its control period and drive)")
            scale = env_drive(env).action_scale
            controller = CoPBalanceController(env_dt(env), action_scale=scale, **controller_kwargs)
        elif controller_kwargs:
            raise ValueError(
                f"pass either a controller or its arguments, got both ({sorted(controller_kwargs)})"
            )
        if not callable(reference):
            p = float(reference)
            if not math.isfinite(p):
                raise ValueError(
                    f"reference must be a finite P_d [m] or a function of time, got {reference!r}"
                )
            reference = lambda t, p=p: p  # noqa: E731
        self.controller, self.reference, self.dt, self.k = controller, reference, controller.dt, 0

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=float)
        if obs.ndim == 2 and obs.shape[0] != 1:
            raise ValueError(f"BalancePolicy runs one env: a batch of one observation, got {obs.shape[0]}")
        if episode_start is not None and np.asarray(episode_start).reshape(-1)[0]:
            self.controller.reset()
            self.k = 0
        action = self.controller.act(obs.reshape(-1).copy(), self.reference(self.k * self.dt))
        self.k += 1
        return (action[None] if obs.ndim == 2 else action), state
