"""BipedSlopeResidual-v0: BipedSlope-v0 driven by a residual on top of the paper's walking gait."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from biped_slope_env.envs.biped_slope_v0 import BipedSlopeEnv
from biped_slope_env.envs.world import pickles_by_keyword
from biped_slope_env.policies.residual import (
    DEFAULT_RESIDUAL_SCALE,
    BasePolicy,
    ResidualComposition,
    ResidualCore,
    check_residual_arguments,
)


class BipedSlopeResidualEnv(ResidualComposition, BipedSlopeEnv):
    r"""
    ## Description
    `BipedSlope-v0` (same robot, floor, rewards, terminations, randomisation; every keyword argument of
    `BipedSlopeEnv`) with residual control: the action is a correction added to what an
    observation-only base controller commands, by default the paper's CoP-feedback walking gait
    (`CoPWalkingPolicy`), residual policy learning style:

    `a = clip(a_base(o) + residual_scale * clip(r, -1, 1), -1, 1)`

    is what the motors receive. The base controller sees each of the robot's observations exactly
    once, in order, as it would running on `BipedSlope-v0` directly, so with `residual_scale = 0` or
    `r = 0` the trajectory is that of the base controller on `BipedSlope-v0`, bit for bit. The base's gait
    phase is appended to the observation, so that a memoryless policy can act on it.

    ## Action Space
    `Box(-1, 1, (6,), float32)`: the residual, in `BipedSlope-v0`'s actuator order. Values outside
    [-1, 1] are clipped; NaN, inf or a non-numeric value raise `ValueError`, a wrong shape raises
    `ValueError("Action dimension mismatch ...")` as Gymnasium's MuJoCo envs do.

    ## Observation Space
    `BipedSlope-v0`'s observation (30, or more with `observe_slope` / `observe_randomization`) followed
    by the base controller's 3 phase features:

    | Index   | Observation                                              | Unit |
    |---------|----------------------------------------------------------|------|
    | 0-29    | as `BipedSlope-v0` (then its optional slope, privileged) |      |
    | -3      | sin(2 pi phase) of the stride                            | -    |
    | -2      | cos(2 pi phase)                                          | -    |
    | -1      | phase id in [0, 16] (0 start, 1 shift, 2 lift, 3 swing, 4 land); zeros for "hold" | - |

    ## Rewards, Starting State, Episode End
    As `BipedSlope-v0`; the control cost is on the action the motors receive.

    ## Info
    `BipedSlope-v0`'s info plus `base_action` (6, the base controller's command this step),
    `residual` (6, after clipping), `action` (6, what the motors received) and `phase_features` (3).

    ## Arguments
    | Argument         | Default | Meaning                                                          |
    |------------------|---------|------------------------------------------------------------------|
    | `residual_scale` | 0.12    | gain of the residual on the drive commands, in [0, 2]; the shipped |
    |                  |         | models' (half the peak torque at stall)                          |
    | `base_policy`    | "cop"   | a registry kind with `residual_base` ("cop", "cop_fast": the gait |
    |                  |         | with GAITS["fast"], "hold"), a policy object with predict() and  |
    |                  |         | phase_features(), or a callable env -> policy                    |
    | `**env_kwargs`   |         | every `BipedSlopeEnv` argument                                   |

    ## Version History
    * v0: initial version (a `ResidualAction` wrapper registered as an id, an env of its own since).
    """

    @pickles_by_keyword
    def __init__(
        self,
        residual_scale: float = DEFAULT_RESIDUAL_SCALE,
        base_policy: str | BasePolicy | Callable[[Any], BasePolicy] = "cop",
        **env_kwargs: Any,
    ):
        residual_scale = check_residual_arguments(residual_scale, base_policy)  # before the model is built
        super().__init__(**env_kwargs)
        # The base controller is built on the plain env's spaces (it reads the sensor observation).
        self.core = ResidualCore.of(base_policy, self, residual_scale)
        self.sensor_observation_space = self.observation_space
        self.observation_space, self.action_space = ResidualCore.composed_spaces(self.observation_space)

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        return self.core.reset(*super().reset(seed=seed, options=options))

    def before_physics(self, action) -> None:
        """:meth:`BipedSlopeEnv.step`'s first phase on the composed action ``a_base + scale r``."""
        self.core.pending = self.core.before(action)
        super().before_physics(self.core.pending[2])

    def after_physics(self):
        """:meth:`BipedSlopeEnv.step`'s last phase, then the base sees the observation."""
        return self.core.after(super().after_physics(), self.core.pending)
