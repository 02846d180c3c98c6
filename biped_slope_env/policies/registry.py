"""Every policy kind by name, with what it can do: the one table a policy spec is built from.

A policy spec is one of

- an analytic controller's name (:data:`KINDS`): ``"cop"``, the paper's CoP-feedback walking gait
  (:class:`~biped_slope_env.policies.cop_walking.CoPWalkingPolicy` with ``GAITS["paper"]``);
  ``"cop_fast"``, it with ``GAITS["fast"]``, the fastest hand-tuned GaitConfig; ``"hold"``, the joint hold
  (:class:`~biped_slope_env.policies.hold.HoldPolicy`); ``"balance"``, the paper's double-support CoP
  tracking (:class:`~biped_slope_env.policies.balance.BalancePolicy`); ``"zero"``, zero torque
  (:class:`~biped_slope_env.policies.zero.ZeroPolicy`); ``"random"``, uniform actions
  (:class:`~biped_slope_env.policies.random.RandomPolicy`);
- a shipped model's name (:data:`SHIPPED_MODELS`): the folders under ``models/``;
- the folder of a saved model (a model folder or run folder written by ``biped-slope train``) or its
  ``.zip``: the kind ``"saved"``.

Each kind declares its capabilities (:class:`PolicyKind`): whether it can be the base of the residual
env, whether it exposes a gait phase (the push job times its shoves by it), whether ``predict`` takes a
batch, whether it reads the env it runs on. A job that needs one asks :func:`names` (or
:meth:`PolicySpec.kind`) rather than listing names.

A spec is resolved once (:func:`resolve`) into a :class:`PolicySpec`, a small value that jobs and their
workers pass on; :func:`make_policy` builds the policy of a spec. Saved models are the registered loader
``"saved"``: its builder is named by an entry point (``"module:attr"``, Gymnasium's registry convention)
and imported when a saved model is first built, so this table names them without importing the training
layer; a model is loaded once per process (``load_saved_policy``'s cache).
"""

from __future__ import annotations

import importlib
import os
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, Protocol

import gymnasium as gym
import numpy as np

from biped_slope_env.control.gait import GAITS
from biped_slope_env.errors import UsageError
from biped_slope_env.policies.balance import BalancePolicy
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy
from biped_slope_env.policies.hold import HoldPolicy
from biped_slope_env.policies.random import RandomPolicy
from biped_slope_env.policies.zero import ZeroPolicy


class Policy(Protocol):
    """The Stable-Baselines3 ``predict`` interface every policy of the project has."""

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]: ...


@dataclass(frozen=True)
class PolicyKind:
    """A kind of policy: its builder ``build(env, **kwargs) -> Policy`` (or the ``"module:attr"`` entry
    point of one) and its capabilities."""

    name: str
    build: Callable[..., Policy] | str
    summary: str
    residual_base: bool = False  # has phase_features(): can be the base controller of the residual env
    gait_phase: bool = False  # its phase_features() say where the gait is (the push job reads them)
    batched: bool = True  # predict takes an (N, obs) batch and returns (N, 6)
    needs_env: bool = False  # reads the env it runs on at construction (control period, drive, spaces)
    saved: bool = False  # a trained model: the spec is a folder, the env comes with it

    def module(self):
        """The module that defines the builder (imported on first use for an entry point)."""
        if callable(self.build):
            return importlib.import_module(self.build.__module__)
        return importlib.import_module(self.build.partition(":")[0])

    def builder(self) -> Callable[..., Policy]:
        return self.build if callable(self.build) else getattr(self.module(), self.build.partition(":")[2])


def _cop_fast(env: gym.Env, **kwargs: Any) -> CoPWalkingPolicy:
    return CoPWalkingPolicy(env, **{"gait": GAITS["fast"], **kwargs})


def _zero(env: gym.Env | None = None, **kwargs: Any) -> ZeroPolicy:
    return ZeroPolicy(**kwargs)  # reads nothing of the env


def _random(env: gym.Env | None = None, **kwargs: Any) -> RandomPolicy:
    return RandomPolicy(**kwargs)  # reads nothing of the env


_GAIT = {"residual_base": True, "gait_phase": True, "needs_env": True}
KINDS: dict[str, PolicyKind] = {
    k.name: k
    for k in (
        PolicyKind("cop", CoPWalkingPolicy, "the paper's CoP-feedback walking gait", **_GAIT),
        PolicyKind("cop_fast", _cop_fast, "the walking gait with the fastest hand-tuned GaitConfig", **_GAIT),
        PolicyKind("hold", HoldPolicy, "a PD hold of the standing pose", residual_base=True, needs_env=True),
        PolicyKind(
            "balance",
            BalancePolicy,
            "the paper's double-support CoP tracking, eqs. (2)-(4) (reference= P_d [m] or P_d(t))",
            batched=False,
            needs_env=True,
        ),
        PolicyKind("zero", _zero, "zero torque: the robot's passive behaviour"),
        PolicyKind("random", _random, "uniform actions in [-1, 1] (seeded: rng= or seed=)"),
        PolicyKind(
            "saved",
            "biped_slope_env.training.saved_policy:load_saved_policy",
            "a PPO model saved by biped-slope train (a folder or its .zip)",
            saved=True,
        ),
    )
}
SAVED = KINDS["saved"]


CAPABILITIES = ("residual_base", "gait_phase", "batched", "needs_env", "saved")


def names(**capabilities: bool) -> tuple[str, ...]:
    """The names of the kinds built by name (every kind but ``"saved"``) with these capabilities, e.g.
    ``names(residual_base=True)``; TypeError for a capability that is not one of :data:`CAPABILITIES`."""
    unknown = sorted(set(capabilities) - set(CAPABILITIES))
    if unknown:
        raise TypeError(f"no policy capability {unknown[0]!r}; the capabilities: {list(CAPABILITIES)}")
    return tuple(
        n
        for n, k in KINDS.items()
        if not k.saved and all(getattr(k, c) == v for c, v in capabilities.items())
    )


NAMED_POLICIES = names()  # every kind built by name (no model file)
NamedPolicy = Literal[NAMED_POLICIES]  # a job argument that takes any of them (the CLI lists the choices)


@dataclass(frozen=True)
class ShippedModel:
    """A model shipped under ``models/``: its name (a policy spec), folder (relative to the checkout, where
    the jobs run), the command(s) that train it, and its other training seeds' folders."""

    name: str
    folder: str
    train: str
    summary: str
    seeds: tuple[str, ...] = ()


SHIPPED: dict[str, ShippedModel] = {
    m.name: m
    for m in (
        ShippedModel(
            "residual",
            "models/residual",
            "biped-slope train --config configs/ppo_residual.yaml --export models/residual",
            "PPO residual on the CoP walking gait (BipedSlopeResidual-v0)",
        ),
        ShippedModel(
            "residual_rand",
            "models/residual_rand",
            "biped-slope train --config configs/ppo_residual_rand.yaml --export models/residual_rand",
            "the residual trained with domain randomisation on",
        ),
        ShippedModel(
            "scratch",
            "models/scratch",
            "biped-slope train --config configs/ppo_scratch.yaml --export models/scratch",
            "PPO from scratch on the torques (BipedSlope-v0)",
        ),
        ShippedModel(
            "fast",
            "models/fast",
            "biped-slope train --config configs/ppo_gait.yaml --export models/fast",
            "the policy that reshapes the gait, at a commanded speed (BipedSlopeGait-v0)",
            seeds=("models/fast_seeds/seed1", "models/fast_seeds/seed2"),
        ),
        ShippedModel(
            "dynamic",
            "models/dynamic",
            "biped-slope train --config configs/ppo_loco_governor25.yaml "
            "init_from=models/dynamic_cross/seed1 seed=1 --export models/dynamic",
            "the learned clock-driven gait (BipedSlopeLoco-v2)",
            seeds=("models/dynamic_seeds/seed0", "models/dynamic_seeds/seed2"),
        ),
    )
}
SHIPPED_MODELS = {n: m.folder for n, m in SHIPPED.items()}  # name -> folder
RESIDUAL_RAND = SHIPPED_MODELS["residual_rand"]
FAST = SHIPPED_MODELS["fast"]
KNOWN = (*NAMED_POLICIES, *SHIPPED_MODELS)  # every policy name (the other specs are folders)
# The benchmark's policies: the two analytic gaits and every shipped model.
DEFAULT_POLICIES = ",".join(("cop", "cop_fast", *SHIPPED))
# The other training seeds of a shipped model's config (its own folder first): the benchmark reports
# the policy across them (rliable's IQM) beside the shipped seed.
SEED_MODELS = {n: (m.folder, *m.seeds) for n, m in SHIPPED.items() if m.seeds}
TRAIN_HINT = {n: m.train for n, m in SHIPPED.items()}


@dataclass(frozen=True)
class PolicySpec:
    """A resolved policy spec: the kind's name and, for a saved model, its path. Hashable, picklable:
    what jobs and their workers pass on."""

    kind_name: str
    path: str | None = None

    @property
    def kind(self) -> PolicyKind:
        return KINDS[self.kind_name]

    def __str__(self) -> str:
        return self.path if self.path is not None else self.kind_name


def _unknown(spec: Any) -> UsageError:
    return UsageError(f"policy must be one of {list(KNOWN)} or the folder of a trained model, got {spec!r}")


def _hint(name: str) -> str:
    return f"; train it with `{TRAIN_HINT[name]}`" if name in TRAIN_HINT else ""


def resolve(spec: str | os.PathLike[str] | PolicySpec) -> PolicySpec:
    """The :class:`PolicySpec` of a name, a shipped model's name or a model path.

    UsageError naming the allowed specs for a name that is neither a policy nor an existing path, and
    for a shipped model's name whose folder is not there (with the command that trains it).
    """
    if isinstance(spec, PolicySpec):
        return spec
    if not isinstance(spec, str | os.PathLike):
        raise _unknown(spec)
    name = os.fspath(spec)
    if name in NAMED_POLICIES:
        return PolicySpec(name)
    path = Path(SHIPPED_MODELS.get(name, name))
    if not path.exists():
        if name in SHIPPED_MODELS:
            raise UsageError(f"no model at {str(path)!r} for {name!r}{_hint(name)}")
        raise _unknown(spec)
    return PolicySpec("saved", str(path))


def saved_model_path(spec: str | os.PathLike[str] | PolicySpec) -> Path | None:
    """The folder (or ``.zip``) of a saved-model spec, None for a kind built by name (see :func:`resolve`)."""
    r = resolve(spec)
    return None if r.path is None else Path(r.path)


def check_saved(spec: str | os.PathLike[str] | PolicySpec) -> None:
    """UsageError unless ``spec`` resolves to a saved model whose files read and whose spaces are its
    env's (the saved loader's ``check_saved_model``: the weights are not loaded), or to a kind built by
    name (nothing to check)."""
    r = resolve(spec)
    if r.path is not None:
        try:
            SAVED.module().check_saved_model(r.path)
        except UsageError:
            raise
        except ValueError as e:  # not a model folder, run folder or .zip
            raise UsageError(str(e)) from None


def trained_env(spec: str | os.PathLike[str] | PolicySpec) -> tuple[str, dict[str, Any]] | None:
    """(env id, env kwargs) a saved model was trained on (its ``meta.json``, read by the saved loader's
    ``resolve_model_files``), None for a kind built by name."""
    r = resolve(spec)
    if r.path is None:
        return None
    _, _, meta = SAVED.module().resolve_model_files(r.path)
    return meta["env_id"], dict(meta.get("env_kwargs") or {})


def policy_key(spec: str | os.PathLike[str] | PolicySpec) -> tuple:
    """What a policy built from ``spec`` depends on: () for a kind built by name, the model file and
    its modification time for a saved model (the saved loader's ``model_key``)."""
    r = resolve(spec)
    if r.path is None:
        return ()
    return SAVED.module().model_key(r.path)


def make_policy(
    spec: str | os.PathLike[str] | PolicySpec, env: gym.Env | None = None, **kwargs: Any
) -> Policy:
    """The policy of ``spec``, with the SB3 ``predict(obs, state=None, episode_start=None,
    deterministic=True)`` interface.

    Args:
        spec: a kind's name (:data:`NAMED_POLICIES`), a shipped model's name (:data:`SHIPPED_MODELS`),
            the folder (or ``.zip``) of a saved model, or a :class:`PolicySpec`.
        env: The env the policy runs on (a BipedSlope env, a wrapper or a VecEnv of them): the kinds that
            ``needs_env`` read its control period, spaces and drive; a saved model checks that its spaces
            are the model's (it brings its own env: ``SavedPolicy.make_env``).
        **kwargs: Constructor arguments: ``gait``, ``gains``, ``params``, ``vectorize_from`` of
            :class:`~biped_slope_env.policies.cop_walking.CoPWalkingPolicy`; ``kp``, ``kd`` of
            :class:`~biped_slope_env.policies.hold.HoldPolicy`; ``rng`` or ``seed`` of
            :class:`~biped_slope_env.policies.random.RandomPolicy`; ``device`` of a saved model.

    Returns:
        The policy. A saved model is loaded once per process and shared (``predict`` keeps no state).

    Raises:
        UsageError: A spec that is none of these (the message names the allowed ones), a shipped model
            that is not there, a saved model whose files are missing or corrupt or whose spaces are not
            ``env``'s.
    """
    r = resolve(spec)
    if r.path is None:
        return r.kind.builder()(env, **kwargs)
    try:
        policy = SAVED.builder()(Path(r.path), **kwargs)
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
    ``scratch``: the folders of those two names. A saved model is checked without loading its weights
    (``check_saved_model``: a missing, corrupt or incompatible one is left out, named); the job's
    episodes load it, once per process.
    """
    names = DEFAULT_POLICIES if names is None else names
    names = names.split(",") if isinstance(names, str) else list(names)

    use, skipped = [], {}
    for name in names:
        name = name.strip()
        if not name:
            continue
        if name in NAMED_POLICIES:
            use.append((name, name))
            continue
        folders = {**SHIPPED_MODELS, "residual": residual, "scratch": scratch}
        path = Path(folders.get(name, name))
        if name not in KNOWN and not path.exists():
            raise UsageError(f"unknown policy {name!r}: use {list(KNOWN)} or the folder of a trained model")
        try:
            SAVED.module().check_saved_model(path)
        except (ValueError, OSError) as e:
            skipped[name] = f"no model at {str(path)!r} ({e}){_hint(name)}"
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
