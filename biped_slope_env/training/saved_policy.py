"""Load a trained PPO policy (model + VecNormalize statistics + the env it was trained on) for evaluation.

A model folder (a run folder ``runs/<name>/``, or a shipped one such as ``models/residual/``) holds

    model.zip          the SB3 PPO model
    vecnormalize.pkl   the VecNormalize statistics (observation normalisation)
    meta.json          env_id, env_kwargs and the training figures (steps, wall time, seed, command)

A run folder without ``model.zip`` (training still running, or killed) is loaded from its newest
complete checkpoint.
"""

from __future__ import annotations

import json
import pickle
import warnings
import zipfile
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from biped_slope_env.errors import UsageError
from biped_slope_env.provenance import version_notice
from biped_slope_env.training.checkpoint import latest_checkpoint
from biped_slope_env.training.fixed_forward import FixedOrderActor

MODEL_FILE = "model.zip"
VECNORMALIZE_FILE = "vecnormalize.pkl"
META_FILE = "meta.json"
# Rows per forward pass of a saved policy: every batch is cut (and padded) into blocks of this size, so
# an episode's actions are bitwise the same alone, in any batch and on any number of workers.
PREDICT_BLOCK = 8


class ModelFileError(UsageError):
    """A model folder whose files are missing, corrupt or incompatible (the message names the file)."""


def resolve_model_files(path: str | Path) -> tuple[Path, Path | None, dict[str, Any]]:
    """(model zip, VecNormalize pickle or None, metadata) of a model folder, run folder or ``.zip`` file."""
    p = Path(path)
    if p.is_dir():
        folder = p
        if (p / MODEL_FILE).is_file():
            model, vn = p / MODEL_FILE, p / VECNORMALIZE_FILE
        else:
            ckpt = latest_checkpoint(p)
            if ckpt is None:
                raise ModelFileError(f"{str(p)!r} holds neither {MODEL_FILE} nor a complete checkpoint")
            model, vn = ckpt.model_path, ckpt.vecnormalize_path
    elif p.is_file() and p.suffix == ".zip":
        model = p
        folder = p.parent.parent if p.parent.name == "checkpoints" else p.parent
        sibling = p.with_name(p.stem + "_vecnormalize.pkl")
        vn = sibling if sibling.is_file() else p.parent / VECNORMALIZE_FILE
    else:
        raise ValueError(
            f"policy path {str(p)!r} must be a model folder (with {MODEL_FILE}, {META_FILE}), a run folder "
            "or a .zip file saved by biped-slope train"
        )
    meta_path = folder / META_FILE
    if not meta_path.is_file():
        raise ModelFileError(f"{str(meta_path)!r} is missing: it names the env the model was trained on")
    try:
        meta = json.loads(meta_path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ModelFileError(f"{str(meta_path)!r} is not a readable JSON file ({e})") from None
    if not isinstance(meta, dict):
        raise ModelFileError(f"{str(meta_path)!r} must hold a JSON object, got {type(meta).__name__}")
    for key in ("env_id", "env_kwargs"):
        if key not in meta:
            raise ModelFileError(f"{str(meta_path)!r} lacks {key!r}")
    return model, (vn if vn.is_file() else None), meta


def model_key(path: str | Path) -> tuple[str, int]:
    """The resolved model file of a model folder, run folder or ``.zip`` and its modification time
    [ns]: what a loaded model is cached by (a model written anew is loaded anew)."""
    model, _, _ = resolve_model_files(path)
    return str(model.resolve()), model.stat().st_mtime_ns


def total_steps(folder: str | Path, root: str | Path = ".") -> int | None:
    """A saved model's env steps with those of every model it was fine-tuned from: ``meta.json``'s
    ``steps``, plus ``total_steps`` of its ``init_from`` (a path relative to ``root``, the checkout the
    jobs run in). None where a ``meta.json`` of the chain, or its ``steps``, is missing."""
    seen: set[Path] = set()
    total, at = 0, Path(folder)
    while True:
        meta_path = at / META_FILE
        if at.resolve() in seen or not meta_path.is_file():  # a cycle, or no record
            return None
        seen.add(at.resolve())
        meta = json.loads(meta_path.read_text())
        if not isinstance(meta.get("steps"), int):
            return None
        total += meta["steps"]
        if not meta.get("init_from"):
            return total
        at = Path(root) / meta["init_from"]


def check_saved_model(path: str | Path) -> None:
    """A saved model checked without loading its weights: its files resolve (:func:`resolve_model_files`),
    ``model.zip`` is a readable SB3 archive (every member's CRC) whose saved observation and action
    spaces are those of the env its ``meta.json`` names, and the VecNormalize statistics unpickle;
    ModelFileError (a UsageError) naming the file otherwise. What a job's main process runs on a spec
    that its workers will load."""
    from stable_baselines3.common.save_util import json_to_data

    model, vn, meta = resolve_model_files(path)
    try:
        with zipfile.ZipFile(model) as z:
            broken = z.testzip()
            data = json_to_data(z.read("data").decode())
        spaces = {what: data[what] for what in ("observation_space", "action_space")}
    except Exception as e:  # a corrupt or foreign zip raises many kinds; name the file once
        what = f"{type(e).__name__}: {e}"
        raise ModelFileError(f"{str(model)!r} is not a readable SB3 model ({what})") from None
    if broken is not None:
        raise ModelFileError(f"{str(model)!r} is corrupt: member {broken!r} fails its CRC")
    try:
        env = gym.make(meta["env_id"], **dict(meta["env_kwargs"]))
    except Exception as e:  # an unknown id or a kwarg this version lacks
        raise ModelFileError(f"{str(model)!r} names an env this version cannot make ({e})") from None
    try:
        for what, saved in spaces.items():
            want, got = getattr(env, what).shape, getattr(saved, "shape", None)
            if want != got:
                raise ModelFileError(
                    f"{str(model)!r} is incompatible with the env: {what} of shape {got}, the env has {want}"
                )
    finally:
        env.close()
    if vn is not None:
        try:
            with open(vn, "rb") as f:
                pickle.load(f)
        except Exception as e:  # unpickling a corrupt file can raise almost anything
            what = f"{type(e).__name__}: {e}"
            raise ModelFileError(f"{str(vn)!r} is not loadable VecNormalize statistics ({what})") from None


class SavedPolicy:
    """A trained PPO model with the SB3 ``predict`` interface, on raw (unnormalised) observations.

    ``make_env(**kwargs)`` builds the env it was trained on (``meta.json``'s env id and kwargs), e.g. the
    residual env with its base controller; ``predict`` normalises the observation with the saved
    VecNormalize statistics (no update) and returns the deterministic action by default.
    """

    def __init__(self, path: str | Path, device: str = "cpu"):
        from stable_baselines3 import PPO

        self.model_path, self.vecnormalize_path, self.meta = resolve_model_files(path)
        self.path = Path(path)
        self.env_id: str = self.meta["env_id"]
        self.env_kwargs: dict[str, Any] = dict(self.meta["env_kwargs"])
        notice = version_notice(self.meta.get("versions", {}), f"the model in {str(self.path)!r}")
        if notice is not None:
            warnings.warn(notice, stacklevel=2)
        # Schedules are not needed to act; replacing them avoids unpickling training-only closures.
        custom = {"learning_rate": 0.0, "lr_schedule": lambda _: 0.0, "clip_range": lambda _: 0.0}
        try:
            self.model = PPO.load(self.model_path, device=device, custom_objects=custom)
        except Exception as e:  # SB3 raises many kinds on a corrupt or foreign zip; name the file once
            raise ModelFileError(
                f"{str(self.model_path)!r} is not a loadable SB3 PPO model ({type(e).__name__}: {e})"
            ) from None
        try:  # the deterministic forward that does not depend on the CPU's vector units
            self.actor: FixedOrderActor | None = FixedOrderActor(self.model.policy)
        except ValueError:  # another network: torch's forward
            self.actor = None
        self.vec_normalize = None
        if self.vecnormalize_path is not None:
            try:
                with open(self.vecnormalize_path, "rb") as f:
                    self.vec_normalize = pickle.load(f)
                self.vec_normalize.training = False
            except Exception as e:  # unpickling a corrupt file can raise almost anything
                raise ModelFileError(
                    f"{str(self.vecnormalize_path)!r} is not loadable VecNormalize statistics "
                    f"({type(e).__name__}: {e})"
                ) from None

    def make_env(self, **overrides: Any) -> gym.Env:

        return gym.make(self.env_id, **{**self.env_kwargs, **overrides})

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        """The action of one observation ``(obs_dim,)`` or of each row of ``(n, obs_dim)``.

        The deterministic action is :class:`~biped_slope_env.training.fixed_forward.FixedOrderActor`'s:
        the network in float64 as a fixed sequence of exactly rounded operations, the same bits on every
        CPU and for every batching (torch's float32 forward picks its kernels by CPU). The stochastic one
        is SB3's, on torch: there a row's action still does not depend on how rows are batched, since
        the network runs on blocks of exactly
        :data:`PREDICT_BLOCK` rows (zero rows pad the last), since a batched matrix product rounds
        differently for different batch sizes (a lone episode and the same episode in a batch of 8
        would otherwise part in the last bits, and walking amplifies that). The policy keeps no state
        (an MLP): ``state`` and ``episode_start`` pass through."""
        obs = np.asarray(observation, dtype=np.float64)
        if self.vec_normalize is not None and self.vec_normalize.norm_obs:
            obs = self.vec_normalize.normalize_obs(obs)
        rows = np.atleast_2d(obs)
        if deterministic and self.actor is not None:  # the same bits on every CPU (training.fixed_forward)
            actions = self.actor(rows)
            return (actions[0] if obs.ndim == 1 else actions), state
        n = rows.shape[0]
        pad = -n % PREDICT_BLOCK
        if pad:
            rows = np.concatenate([rows, np.zeros((pad, *rows.shape[1:]), dtype=rows.dtype)])
        actions = np.concatenate(
            [
                self.model.predict(rows[i : i + PREDICT_BLOCK], deterministic=deterministic)[0]
                for i in range(0, len(rows), PREDICT_BLOCK)
            ]
        )[:n]
        return (actions[0] if obs.ndim == 1 else actions), state


# SavedPolicy by (model file, modification time [ns], device): a model loads once per process, shared by
# every env and job that runs it (``predict`` keeps no state).
_LOADED: dict[tuple[str, int, str], SavedPolicy] = {}


def load_saved_policy(path: str | Path, device: str = "cpu") -> SavedPolicy:
    """The :class:`SavedPolicy` of ``path``, loaded once per process (:func:`model_key`: a model
    rewritten on disk is loaded anew); ModelFileError (a UsageError) for missing or corrupt files."""
    key = (*model_key(path), device)
    if key not in _LOADED:
        _LOADED[key] = SavedPolicy(path, device=device)
    return _LOADED[key]
