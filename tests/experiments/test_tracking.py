"""The tracking job: a commanded model runs at each command (its top one by default in evaluate), the
cells compare the mean speed with the command, and a model without a command is refused clearly."""

import json
from pathlib import Path

import pytest

from biped_slope_env.errors import UsageError
from biped_slope_env.eval.runner import run_tasks
from biped_slope_env.experiments.tracking import tracking
from biped_slope_env.experiments.train import train

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def commanded_model(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cmd")
    over = [
        "n_envs=2",
        "hyperparameters.n_steps=64",
        "hyperparameters.batch_size=64",
        "vec_env=dummy",
        "n_timesteps=128",
        "progress_bar=false",
        "env_kwargs.command_speed_range=[0.02,0.05]",
    ]
    return train(ROOT / "configs" / "ppo_gait.yaml", over, runs_dir=tmp, run_name="m")


def test_tracking_reports_each_command_and_slope(commanded_model, tmp_path):
    res = tracking(
        str(commanded_model), slopes=[0.0], multiples=[1.0], episodes=1, seconds=2.0, workers=1, out=tmp_path
    )
    cells = res["cells"]
    assert [c["command"] for c in cells] == ["1x", "top"]
    assert cells[1]["command_mps"] == 0.05 and cells[0]["command_mps"] == pytest.approx(
        res["meta"]["cop_flat_speed_mps"]
    )
    for c in cells:
        assert c["ratio"] == pytest.approx(c["mean_speed_mps"] / c["command_mps"])
        assert c["tracks"] == (abs(c["ratio"] - 1) <= 0.15 and c["falls"] == 0)
    ran = [r["command_speed_mps"] for r in res["episodes"]]
    assert ran == [c["command_mps"] for c in cells]  # each episode ran at its cell's command
    assert json.loads((tmp_path / "tracking.json").read_text())["cells"] == json.loads(json.dumps(cells))
    assert "| top (5.00 cm/s) |" in (tmp_path / "tracking.md").read_text()


def test_evaluation_runs_a_commanded_model_at_its_top_command_unless_told(commanded_model):
    spec = str(commanded_model)
    top, told = run_tasks(
        [(spec, 0.0, 0.0, 0), (spec, 0.0, 0.0, 0, {"command_speed_mps": 0.03})], 1.0, 0.0, workers=1
    )
    assert top["command_speed_mps"] == 0.05 and told["command_speed_mps"] == 0.03


def test_a_model_without_a_command_is_refused():
    with pytest.raises(UsageError, match="not trained at a commanded speed"):
        tracking(str(ROOT / "models" / "residual"), slopes=[0.0], episodes=1, seconds=1.0, workers=1)
    with pytest.raises(UsageError, match="not trained at a commanded speed"):
        run_tasks([(str(ROOT / "models" / "residual"), 0.0, 0.0, 0, {"command_speed_mps": 0.03})], 1.0, 0.0)


def test_evaluate_refuses_a_command_for_the_analytic_controllers():
    from biped_slope_env.experiments.evaluate import evaluate

    with pytest.raises(UsageError, match="command_speed is for models"):
        evaluate("cop", [0.0], episodes=1, seconds=1.0, command_speed=0.03)
