"""Sharding: backend choice and its errors; serial, process and Ray runs give the same records; a sweep.

The Ray tests share one local Ray (2 CPUs, started once, about 6 s) and skip, with the reason, only when
ray is not importable (it is in the dev extra).
"""

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import distributed as D
from biped_slope_env.eval.runner import run_tasks
from biped_slope_env.experiments.evaluate import evaluate

ROOT = Path(__file__).resolve().parents[2]


# --- backend choice, without Ray ----------------------------------------------------------------------
def test_wants_ray_rule_and_bad_workers(monkeypatch):
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    assert not D.wants_ray(1, None) and D.wants_ray(2, None) and D.wants_ray(1, "auto")
    monkeypatch.setenv("RAY_ADDRESS", "127.0.0.1:6379")
    assert D.wants_ray(1, None) and D.ray_address() == "127.0.0.1:6379"
    for bad in (0, -1, 1.5, True, "2"):
        with pytest.raises(ValueError, match="workers must be an integer >= 1"):
            D.wants_ray(bad, None)


def test_resolve_backend(monkeypatch):
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    assert D.resolve_backend("auto", 1) == "serial"
    assert D.resolve_backend("auto", 2) == "process"
    assert D.resolve_backend("serial", 4) == "serial"
    with pytest.raises(ValueError, match=r"backend must be one of \['auto', 'serial', 'process', 'ray'\]"):
        D.resolve_backend("dask", 2)
    with pytest.raises(ValueError, match="needs the ray backend"):
        D.resolve_backend("process", 2, "10.0.0.1:6379")
    with pytest.raises(ValueError, match="workers"):
        D.resolve_backend("auto", 0)
    with pytest.raises(ValueError, match="num_cpus_per_task"):
        D.parallel_map(abs, [(1,)], num_cpus_per_task=0)
    # RAY_ADDRESS alone: auto goes to Ray; an explicit local backend wins over the variable.
    monkeypatch.setenv("RAY_ADDRESS", "127.0.0.1:6379")
    monkeypatch.setattr(D, "require_ray", lambda: None)
    assert D.resolve_backend("auto", 1) == "ray"
    assert D.resolve_backend("process", 2) == "process"


def test_without_ray_the_commands_say_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    with pytest.raises(ImportError) as e:
        D.require_ray()
    assert str(e.value) == D.INSTALL_HINT and 'pip install -e ".[ray]"' in str(e.value)
    with pytest.raises(ImportError, match="pip install"):
        D.parallel_map(abs, [(1,), (2,)], workers=2)
    with pytest.raises(UsageError, match=r"pip install -e \"\.\[ray\]\""):
        evaluate("zero", slopes=[0.0], episodes=1, seconds=0.1, backend="ray")
    # Without Ray, the local backends work.
    assert D.parallel_map(abs, [(-1,), (-2,)], workers=2, backend="serial") == [1, 2]


def test_cli_without_ray_prints_the_install_line(tmp_path):
    code = (
        "import sys; sys.modules['ray'] = None; from biped_slope_env.cli import main; "
        "sys.exit(main(['evaluate', '--policy', 'zero', '--episodes', '1', '--seconds', '0.1', "
        "'--address', 'auto']))"
    )
    cmd = [sys.executable, "-c", code]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 2 and D.INSTALL_HINT in r.stderr


def test_process_backend_keeps_the_order():
    assert D.parallel_map(divmod, [(7, 2), (9, 4), (1, 1)], workers=2, backend="process") == [
        (3, 1),
        (2, 1),
        (1, 0),
    ]


# --- on a local Ray -----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def local_ray():
    ray = pytest.importorskip("ray", reason='ray is not installed (pip install -e ".[ray]")')
    D.init_ray(2)
    yield ray
    ray.shutdown()


def test_ray_sharded_evaluate_gives_the_serial_records(local_ray):
    args = {"slopes": [0.0, 3.0], "cross_slopes": [0.0, -2.0], "episodes": 2, "seconds": 0.3, "seed": 4}
    serial = evaluate("hold", workers=1, backend="serial", **args)
    sharded = evaluate("hold", workers=2, backend="ray", **args)
    assert sharded["meta"]["backend"] == "ray" and serial["meta"]["backend"] == "serial"
    assert sharded["episodes"] == serial["episodes"] and len(serial["episodes"]) == 8
    assert sharded["summary"] == serial["summary"]
    # Randomised episodes too (the draw comes from the seed, in whichever process runs it).
    tasks = [("hold", 0.0, 0.0, i, {"randomization": "default"}) for i in range(3)]
    one = run_tasks(tasks, 0.3, 0.0, workers=1, backend="serial")
    ray = run_tasks(tasks, 0.3, 0.0, workers=2, backend="ray")
    assert one == ray and one[0]["randomization"] != one[1]["randomization"]


def test_sweep_of_two_tiny_trials_on_local_ray(local_ray, tmp_path):
    from biped_slope_env.experiments.sweep import sweep

    cfg = yaml.safe_load((ROOT / "configs/sweep_smoke.yaml").read_text())
    cfg["base_config"] = str(ROOT / cfg["base_config"])
    cfg["out"] = str(tmp_path / "sweep")
    cfg["overrides"] += ["n_timesteps=128", "checkpoint_freq=128"]  # one rollout per trial
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(cfg))
    results = sweep(path)
    assert [r["trial"] for r in results] == ["trial000_seed0", "trial001_seed1"]
    out = tmp_path / "sweep"
    data = json.loads((out / "sweep.json").read_text())
    assert [r["params"] for r in data["results"]] == [{"seed": 0}, {"seed": 1}]
    for r in results:
        run = out / r["trial"]
        assert (run / "model.zip").is_file() and (run / "config.yaml").is_file()
        assert any((run / "tb").iterdir())
        assert r["train_steps"] == 128 and r["success_by_band"]["flat"] == 1.0  # standing, no fall
        assert "seed=" + str(r["params"]["seed"]) in r["overrides"]
    md = (out / "sweep.md").read_text()
    assert "| trial000_seed0 | 0 | 100 % |" in md and "Spread across trials" in md
    # Resumed: a finished trial is kept; one killed after its checkpoint resumes from it (train --resume).
    for name in ("model.zip", "vecnormalize.pkl", "result.json"):
        (out / "trial001_seed1" / name).unlink()
    (out / "sweep.json").unlink()
    again = sweep(path, workers=1)  # in this process this time
    assert again[0] == results[0] and again[1]["trial"] == "trial001_seed1"
    assert again[1]["train_steps"] == 128 and (out / "sweep.json").is_file()
    assert "resume from step 128" in (out / "trial001_seed1" / "command.txt").read_text()
    # A changed evaluation re-evaluates the trained models without training them again.
    model_mtime = (out / "trial000_seed0" / "model.zip").stat().st_mtime_ns
    cfg["eval"]["slopes"] = [0]
    path.write_text(yaml.safe_dump(cfg))
    third = sweep(path, workers=1)
    assert [len(r["episodes"]) for r in third] == [1, 1] and third[0]["eval"]["slopes"] == [0]
    assert (out / "trial000_seed0" / "model.zip").stat().st_mtime_ns == model_mtime
    assert third[0]["train_steps"] == 128
    # A changed config does not silently reuse old trials.
    cfg["overrides"] = [o for o in cfg["overrides"] if o != "n_timesteps=128"] + ["n_timesteps=256"]
    path.write_text(yaml.safe_dump(cfg))
    with pytest.raises(ValueError, match="was run with the overrides"):
        sweep(path, workers=1)
