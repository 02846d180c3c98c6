"""Pieces rl-baselines3-zoo names by their dotted path in ``configs/rl_zoo3/ppo.yml``.

The zoo builds PPO from a hyperparameter file; two parts of ``biped-slope train`` have no zoo
hyperparameter of their own and come in as classes the file names:

- :class:`ZeroInitActorPolicy` (``policy:``): SB3's ``MlpPolicy`` with the actor's output layer at zero,
  so that the residual starts at the analytic controller (``zero_init_actor: true`` of our configs);
- :class:`CurriculumCallback` (``callback:``): the slope curriculum of our configs, widening the
  ranges of the :class:`~biped_slope_env.wrappers.curriculum.SlopeCurriculum` wrapper (``env_wrapper:``)
  as the training success rate rises, with the episode statistics in TensorBoard.
"""

from __future__ import annotations

import torch
from stable_baselines3.common.policies import ActorCriticPolicy

from biped_slope_env.training.callbacks import CurriculumSchedule, EpisodeLogger


class ZeroInitActorPolicy(ActorCriticPolicy):
    """``MlpPolicy`` whose mean action starts at exactly 0 (the actor's last layer zeroed)."""

    def _build(self, lr_schedule) -> None:
        super()._build(lr_schedule)
        with torch.no_grad():
            self.action_net.weight.zero_()
            self.action_net.bias.zero_()


class CurriculumCallback(EpisodeLogger):
    """:class:`EpisodeLogger` with a :class:`CurriculumSchedule` built from keyword arguments.

    The arguments are those of the ``curriculum`` section of ``configs/ppo_residual.yaml`` plus its
    ``success_speed``; the env must carry the ``SlopeCurriculum`` wrapper (the zoo's ``env_wrapper``).
    """

    def __init__(
        self,
        success_speed: float = 0.01,
        slope_start_deg: float = 5.0,
        slope_max_deg: float = 15.0,
        cross_start_deg: float = 0.0,
        cross_max_deg: float = 10.0,
        levels: int = 4,
        success_threshold: float = 0.7,
        window: int = 40,
        verbose: int = 0,
    ):
        schedule = CurriculumSchedule(
            slope_start_deg, slope_max_deg, cross_start_deg, cross_max_deg, levels, success_threshold, window
        )
        super().__init__(success_speed, curriculum=schedule, verbose=verbose)
