"""A privileged critic for SB3's PPO: the actor sees the robot's own observation, the critic all of it.

SB3 has no asymmetric actor-critic built in. :class:`AsymmetricActorCriticPolicy` is the smallest one
that fits its ``ActorCriticPolicy``: separate feature extractors for the actor and the critic
(``share_features_extractor=False``), the actor's a flatten that zeroes the critic-only entries
(:class:`MaskedFlattenExtractor`). The actor's output therefore does not depend on them, at training and
at deployment (the robot has no slope sensor and no randomisation readout), while the value function is
trained on everything the simulator knows (the slope, the randomisation draw, the temperatures), as in
the asymmetric actor-critic of Pinto et al. (2018) and legged_gym's privileged critic. The observation
keeps its layout, so VecNormalize, saving and loading work as for ``MlpPolicy``.

``critic_only`` is the list of observation indices the actor must not see; training derives it from the
env's ``observation_groups()`` and the config's ``policy_kwargs.critic_only`` group names
(:func:`critic_only_indices`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import gymnasium as gym
import torch as th
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import FlattenExtractor


class MaskedFlattenExtractor(FlattenExtractor):
    """Flatten, with the entries ``hidden`` set to 0 (a fixed mask: no parameter, no gradient)."""

    def __init__(self, observation_space: gym.Space, hidden: Sequence[int] = ()):
        super().__init__(observation_space)
        mask = th.ones(self.features_dim)
        n = self.features_dim
        for i in hidden:
            if not 0 <= int(i) < n:
                raise ValueError(f"critic_only index {i} is outside the observation (size {n})")
            mask[int(i)] = 0.0
        self.register_buffer("mask", mask)

    def forward(self, observations: th.Tensor) -> th.Tensor:
        return super().forward(observations) * self.mask


class AsymmetricActorCriticPolicy(ActorCriticPolicy):
    """``MlpPolicy`` whose actor does not see the observation entries ``critic_only`` (module docstring)."""

    def __init__(self, *args: Any, critic_only: Sequence[int] = (), **kwargs: Any):
        if kwargs.pop("share_features_extractor", False):
            raise ValueError("an asymmetric policy needs share_features_extractor=False")
        self.critic_only = sorted({int(i) for i in critic_only})
        super().__init__(*args, share_features_extractor=False, **kwargs)
        # The actor's extractor, replaced after the base class built both (a flatten has no parameters,
        # so the optimizer built there is unchanged). extract_features, get_distribution, evaluate_actions
        # and predict all read pi_features_extractor / vf_features_extractor.
        self.pi_features_extractor = MaskedFlattenExtractor(self.observation_space, self.critic_only)
        self.features_extractor = self.pi_features_extractor

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.pop("share_features_extractor", None)
        data["critic_only"] = self.critic_only
        return data


def critic_only_indices(groups: Mapping[str, tuple[int, int]], names: Iterable[str]) -> list[int]:
    """The observation indices of the groups ``names`` (an env's ``observation_groups()``).

    ValueError if a name is not a group of this env's observation (the message lists those it has).
    """
    out: list[int] = []
    for name in names:
        if name not in groups:
            raise ValueError(
                f"critic_only group {name!r} is not in this env's observation; it has {sorted(groups)} "
                "(slope and randomization need observe_slope / observe_randomization, temperature "
                "observe_temperature)"
            )
        if name in ("sensors", "phase", "modulation", "command"):
            raise ValueError(f"critic_only group {name!r} is what the robot itself senses or is told")
        lo, hi = groups[name]
        out.extend(range(lo, hi))
    return out


__all__ = ["AsymmetricActorCriticPolicy", "MaskedFlattenExtractor", "critic_only_indices"]
