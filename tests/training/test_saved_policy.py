"""A saved model records the versions it was made with; loading it on others says so in one line."""

import json
import shutil
import warnings
from pathlib import Path

import pytest

from biped_slope_env.provenance import MODEL_DEPENDENCIES, version_notice, versions
from biped_slope_env.training.saved_policy import SavedPolicy, total_steps

RESIDUAL = Path(__file__).resolve().parents[2] / "models" / "residual"


def test_a_model_made_with_other_releases_warns_in_one_line(tmp_path):
    folder = tmp_path / "model"
    shutil.copytree(RESIDUAL, folder)
    meta = json.loads((folder / "meta.json").read_text())
    meta["versions"] = {**versions(), "mujoco": "0.0.1"}
    (folder / "meta.json").write_text(json.dumps(meta))
    with pytest.warns(UserWarning) as record:
        SavedPolicy(folder)
    (w,) = record
    text = str(w.message)
    assert "\n" not in text and "mujoco 0.0.1 (now " in text and str(folder) in text


def test_the_same_releases_load_silently(tmp_path):
    folder = tmp_path / "model"
    shutil.copytree(RESIDUAL, folder)
    meta = json.loads((folder / "meta.json").read_text())
    meta["versions"] = {**versions(), "biped_slope_env": "0.0.1", "python": "2.7"}  # not model-bearing
    (folder / "meta.json").write_text(json.dumps(meta))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        SavedPolicy(folder)


def test_the_notice_names_every_differing_dependency():
    made = {k: "0" for k in MODEL_DEPENDENCIES}
    notice = version_notice(made, "x")
    assert all(f"{k} 0 (now " in notice for k in MODEL_DEPENDENCIES)
    assert version_notice({}, "x") is None


def test_total_steps_counts_the_models_a_fine_tune_started_from(tmp_path):
    def write(name, steps, init_from=None):
        (tmp_path / name).mkdir()
        meta = {"steps": steps, **({"init_from": init_from} if init_from else {})}
        (tmp_path / name / "meta.json").write_text(json.dumps(meta))

    write("base", 3_000_000)
    write("tune", 1_000_000, "base")
    write("tune2", 500_000, "tune")
    write("orphan", 7, "missing")
    write("loop", 1, "loop")
    assert total_steps(tmp_path / "base", tmp_path) == 3_000_000
    assert total_steps(tmp_path / "tune2", tmp_path) == 4_500_000
    assert total_steps(tmp_path / "orphan", tmp_path) is None  # a record of the chain is missing
    assert total_steps(tmp_path / "loop", tmp_path) is None
    assert total_steps(tmp_path / "nothing", tmp_path) is None
