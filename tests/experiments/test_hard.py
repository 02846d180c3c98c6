"""The hard section: its cells lie past the envelope, its JSON has the documented shape, the CLI runs."""

import json
import subprocess
import sys

import pytest

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import hard as hd
from biped_slope_env.eval.envelope import AXES
from biped_slope_env.experiments.hard import plot


def test_cells_lie_past_the_gaits_50_percent_points_on_three_axes():
    assert len(hd.CELLS) >= 4 and len({c.axis for c in hd.CELLS}) >= 3
    for c in hd.CELLS:
        a = AXES[c.axis]
        sign = 1 if a.bad > a.good else -1
        assert sign * c.value > sign * c.p50, c  # beyond the 50 % point, away from the nominal end


def test_section_json_shape_and_same_seeds(tmp_path):
    use = [("hold", "hold"), ("zero", "zero")]
    section = hd.run_section(use, {"episodes": 10, "seconds": 0.2, "cells": ["uphill", "latency"]})
    assert len(section["episodes"]) == 2 * 2 * 10
    rows = section["summary"]
    assert [(r["cell"], r["policy"]) for r in rows] == [
        ("uphill", "hold"),
        ("uphill", "zero"),
        ("latency", "hold"),
        ("latency", "zero"),
    ]
    for r in rows:
        assert {"cell", "policy", "episodes", "successes", "falls", "speed_mps"} <= set(r)
        assert r["episodes"] == 10
        assert (r["speed_mps"] is None) == (r["successes"] == 0)
    seeds = {}
    for e in section["episodes"]:
        seeds.setdefault((e["cell"], e["policy"]), []).append(e["seed"])
    assert all(s == list(range(10)) for s in seeds.values())
    late = [e for e in section["episodes"] if e["cell"] == "latency"]
    assert all(e["randomization"]["action_latency"] == 3 for e in late)
    assert "`hold`" in hd.markdown(section)
    plot(section, tmp_path / "hard.png")
    assert (tmp_path / "hard.png").read_bytes()[:4] == b"\x89PNG"


def test_a_command_speed_reaches_the_commanded_models_alone():
    # models/dynamic at 0.05 m/s against its top command (0.25): the same seeds walk shorter; hold has
    # no command and runs as without one. 1.5 s: the command ramps over the first second.
    use = [("dynamic", "models/dynamic"), ("hold", "hold")]
    opts = {"episodes": 10, "seconds": 1.5, "cells": ["cross_slope"]}
    top = hd.run_section(use, opts)
    slow = hd.run_section(use, {**opts, "command_speed": 0.05})
    assert "command_speed_mps" not in top["meta"]
    assert slow["meta"]["command_speed_mps"] == 0.05 and slow["meta"]["commanded"] == ["dynamic"]
    assert "Commanded 0.05 m/s: dynamic." in hd.markdown(slow)

    def dist(section, policy):
        return [e["distance_m"] for e in section["episodes"] if e["policy"] == policy]

    assert dist(slow, "hold") == dist(top, "hold")
    assert sum(dist(slow, "dynamic")) < 0.6 * sum(dist(top, "dynamic"))
    with pytest.raises(UsageError, match="command_speed must be a speed in"):
        hd.run_section(use, {**opts, "command_speed": 2.0})


@pytest.mark.parametrize(
    "options, match",
    [({"episodes": 5}, ">= 10"), ({"cells": ["nowhere"]}, "cells must name"), ({"size": 3}, "unknown")],
)
def test_bad_options_raise(options, match):
    with pytest.raises(UsageError, match=match):
        hd.run_section([("hold", "hold")], options)


def test_cli_hard_writes_json_markdown_and_plot(tmp_path):
    out = tmp_path / "hard"
    args = ["hard", "--policies", "hold", "--episodes", "10", "--seconds", "0.2", "--out", str(out)]
    r = subprocess.run(
        [sys.executable, "-m", "biped_slope_env.cli", *args, "--workers", "1"],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    data = json.loads((out / "hard.json").read_text())
    assert set(data) == {"meta", "episodes", "summary"}
    assert data["meta"]["command"].startswith("biped-slope hard")
    assert len(data["summary"]) == len(hd.CELLS)
    assert "hard.png" in (out / "hard.md").read_text() and (out / "hard.png").exists()
