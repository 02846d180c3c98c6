"""Policy names of the jobs: the analytic controllers and the shipped models, resolved to specs.

A spec is what the episode runner builds a policy from (:func:`biped_slope_env.experiments.evaluate.
build_policy`): ``"cop"``, ``"cop_fast"`` (the analytic gait with ``GAITS["fast"]``, the fastest
hand-tuned GaitConfig), ``"hold"``, ``"zero"``, or the folder of a saved model.
"""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Sequence
from pathlib import Path

from biped_slope_env.errors import UsageError
from biped_slope_env.training.saved_policy import SavedPolicy

NAMED_POLICIES = ("cop", "cop_fast", "hold", "zero")  # the analytic controllers, built by name
KNOWN = ("cop", "cop_fast", "residual", "residual_rand", "scratch", "fast", "hold", "zero")
RESIDUAL_RAND = "models/residual_rand"  # the residual trained with domain randomisation on
FAST = "models/fast"  # the policy that reshapes the gait (BipedSlopeGait-v0)
DEFAULT_POLICIES = "cop,cop_fast,residual,residual_rand,scratch,fast"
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
}


def resolve_policies(
    names: str | Sequence[str] | None, residual: str | Path, scratch: str | Path
) -> tuple[list[tuple[str, str]], dict[str, str]]:
    """[(label, spec)] of the available policies, and {label: why it is left out} of the others.

    ``names``: a sequence, a comma-separated string, or None for :data:`DEFAULT_POLICIES`.
    """
    names = DEFAULT_POLICIES if names is None else names
    names = names.split(",") if isinstance(names, str) else list(names)

    use, skipped = [], {}
    for name in names:
        name = name.strip()
        if not name:
            continue
        if name == "cop":
            if importlib.util.find_spec("biped_slope_env.policies.cop_walking") is None:
                skipped[name] = "biped_slope_env.policies.cop_walking (CoPWalkingPolicy) is not installed"
            else:
                use.append((name, "cop"))
            continue
        if name in ("cop_fast", "hold", "zero"):
            use.append((name, name))
            continue
        folders = {"residual": residual, "residual_rand": RESIDUAL_RAND, "scratch": scratch, "fast": FAST}
        path = Path(folders.get(name, name))
        if name not in KNOWN and not path.exists():
            raise UsageError(f"unknown policy {name!r}: use {list(KNOWN)} or the folder of a trained model")
        try:
            SavedPolicy(path)  # loads the files: a corrupt or incompatible model is left out, named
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
