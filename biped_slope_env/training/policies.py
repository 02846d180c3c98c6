"""The one policy factory, :func:`make_policy`, and the policy names of the jobs.

A policy spec is one of

- an analytic controller by name (:data:`biped_slope_env.policies.registry.ANALYTIC_POLICIES`):
  ``"cop"``, ``"cop_fast"`` (the analytic gait with ``GAITS["fast"]``, the fastest hand-tuned
  GaitConfig), ``"hold"``, ``"zero"``;
- a shipped model by name (:data:`SHIPPED_MODELS`): ``"residual"``, ``"residual_rand"``, ``"scratch"``,
  ``"fast"``, the folders under ``models/``;
- the folder of a saved model (a model folder or run folder written by ``biped-slope train``) or its
  ``.zip``.

The factory lives here, in the training layer, because saved models do
(:mod:`biped_slope_env.training.saved_policy`); ``policies/`` is below and holds the analytic ones.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym

from biped_slope_env.errors import UsageError
from biped_slope_env.policies.registry import ANALYTIC_POLICIES, Policy
from biped_slope_env.training.saved_policy import load_saved_policy, model_key

# The shipped models by name, relative to the checkout (the jobs run from its root).
SHIPPED_MODELS = {
    "residual": "models/residual",
    "residual_rand": "models/residual_rand",  # the residual trained with domain randomisation on
    "scratch": "models/scratch",
    "fast": "models/fast",  # the policy that reshapes the gait (BipedSlopeGait-v0)
    "dynamic": "models/dynamic",  # the learned clock-driven gait (BipedSlopeLoco-v0)
}
RESIDUAL_RAND = SHIPPED_MODELS["residual_rand"]
FAST = SHIPPED_MODELS["fast"]
KNOWN = (*ANALYTIC_POLICIES, *SHIPPED_MODELS)  # every policy name (the other specs are folders)
DEFAULT_POLICIES = "cop,cop_fast,residual,residual_rand,scratch,fast,dynamic"
# The other training seeds of a shipped model's config (its own folder first): the benchmark reports
# the policy across them (rliable's IQM) beside the shipped seed.
SEED_MODELS = {"fast": (FAST, "models/fast_seeds/seed1", "models/fast_seeds/seed2")}
TRAIN_HINT = {
    "residual": "biped-slope train --config configs/ppo_residual.yaml --export models/residual",
    "residual_rand": (
        "biped-slope train --config configs/ppo_residual_rand.yaml --export models/residual_rand"
    ),
    "scratch": "biped-slope train --config configs/ppo_scratch.yaml --export models/scratch",
    "fast": "biped-slope train --config configs/ppo_gait.yaml --export models/fast",
    "dynamic": "biped-slope train --config configs/ppo_loco.yaml --export models/dynamic",
}


def saved_model_path(spec: str | os.PathLike[str]) -> Path | None:
    """The folder (or ``.zip``) of a saved-model spec, None for an analytic controller's name.

    UsageError naming the allowed specs for a name that is neither a policy nor an existing path, and
    for a shipped model's name whose folder is not there (with the command that trains it).
    """
    if not isinstance(spec, str | os.PathLike):
        raise _unknown(spec)
    name = os.fspath(spec)
    if name in ANALYTIC_POLICIES:
        return None
    path = Path(SHIPPED_MODELS.get(name, name))
    if not path.exists():
        if name in SHIPPED_MODELS:
            hint = f"; train it with `{TRAIN_HINT[name]}`" if name in TRAIN_HINT else ""
            raise UsageError(f"no model at {str(path)!r} for {name!r}{hint}")
        raise _unknown(spec)
    return path


def _unknown(spec: Any) -> UsageError:
    return UsageError(f"policy must be one of {list(KNOWN)} or the folder of a trained model, got {spec!r}")


def policy_key(spec: str | os.PathLike[str]) -> tuple:
    """What a policy built from ``spec`` depends on: () for an analytic controller, the model file and
    its modification time for a saved model (:func:`~biped_slope_env.training.saved_policy.model_key`)."""
    path = saved_model_path(spec)
    return () if path is None else model_key(path)


def make_policy(spec: str | os.PathLike[str], env: gym.Env | None = None, **kwargs: Any) -> Policy:
    """The policy of ``spec``, with the SB3 ``predict(obs, state=None, episode_start=None,
    deterministic=True)`` interface.

    Args:
        spec: ``"cop"``, ``"cop_fast"``, ``"hold"``, ``"zero"``, a shipped model's name
            (:data:`SHIPPED_MODELS`) or the folder (or ``.zip``) of a saved model.
        env: The env the policy runs on (a BipedSlope env, a wrapper or a VecEnv of them): ``"cop"`` and
            ``"cop_fast"`` read its control period, spaces and drive, ``"hold"`` its drive (the default
            drive without one); a saved model checks that its spaces are the model's (it brings its own
            env: ``SavedPolicy.make_env``).
        **kwargs: Constructor arguments: ``gait``, ``gains``, ``params``, ``vectorize_from`` of
            :class:`~biped_slope_env.policies.cop_walking.CoPWalkingPolicy`; ``kp``, ``kd`` of
            :class:`~biped_slope_env.policies.hold.HoldPolicy`; ``device`` of a saved model.

    Returns:
        The policy. A saved model is loaded once per process and shared
        (:func:`~biped_slope_env.training.saved_policy.load_saved_policy`; ``predict`` keeps no state).

    Raises:
        UsageError: A spec that is none of these (the message names the allowed ones), a shipped model
            that is not there, a saved model whose files are missing or corrupt
            (:class:`~biped_slope_env.training.saved_policy.ModelFileError`) or whose spaces are not
            ``env``'s.
    """
    path = saved_model_path(spec)
    if path is None:
        return ANALYTIC_POLICIES[os.fspath(spec)](env, **kwargs)
    try:
        policy = load_saved_policy(path, **kwargs)
    except UsageError:
        raise
    except ValueError as e:  # not a model folder, run folder or .zip
        raise UsageError(str(e)) from None
    if env is not None:
        for what in ("observation_space", "action_space"):
            want, got = getattr(env, what).shape, getattr(policy.model, what).shape
            if want != got:
                raise UsageError(
                    f"{str(policy.model_path)!r} is incompatible with the env: {what} of shape {got}, the "
                    f"env has {want}"
                )
    return policy


def resolve_policies(
    names: str | Sequence[str] | None, residual: str | Path, scratch: str | Path
) -> tuple[list[tuple[str, str]], dict[str, str]]:
    """[(label, spec)] of the available policies, and {label: why it is left out} of the others.

    ``names``: a sequence, a comma-separated string, or None for :data:`DEFAULT_POLICIES`; ``residual``,
    ``scratch``: the folders of those two names. A saved model is loaded to check it (a corrupt or
    incompatible one is left out, named) into the process's cache, so that the job's episodes in this
    process do not load it again.
    """
    names = DEFAULT_POLICIES if names is None else names
    names = names.split(",") if isinstance(names, str) else list(names)

    use, skipped = [], {}
    for name in names:
        name = name.strip()
        if not name:
            continue
        if name in ANALYTIC_POLICIES:
            use.append((name, name))
            continue
        folders = {**SHIPPED_MODELS, "residual": residual, "scratch": scratch}
        path = Path(folders.get(name, name))
        if name not in KNOWN and not path.exists():
            raise UsageError(f"unknown policy {name!r}: use {list(KNOWN)} or the folder of a trained model")
        try:
            load_saved_policy(path)
        except (ValueError, OSError) as e:
            hint = f"; train it with `{TRAIN_HINT[name]}`" if name in TRAIN_HINT else ""
            skipped[name] = f"no model at {str(path)!r} ({e}){hint}"
            continue
        use.append((name, str(path)))
    return use, skipped


def available_policies(
    job: str, names: str | Sequence[str] | None, residual: str | Path, scratch: str | Path
) -> tuple[list[tuple[str, str]], dict[str, str]]:
    """:func:`resolve_policies` for a job: says on stderr which policies it leaves out, and why, and
    raises UsageError when none is left."""
    use, skipped = resolve_policies(names, residual, scratch)
    for label, why in skipped.items():
        print(f"{job}: leaving out {label!r}: {why}", file=sys.stderr)
    if not use:
        raise UsageError(f"no policy to run: {skipped}")
    return use, skipped
