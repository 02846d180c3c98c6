"""Soak script: a few thousand steps of each mode (the 1 M-step run itself is not part of the suite)."""

import json

import pytest

from biped_slope_env.errors import UsageError
from biped_slope_env.experiments.soak import _within, rss_bytes, soak, speed_trend


def test_rss_reads_this_process():
    import mmap

    rss = rss_bytes()
    # A fresh anonymous mapping: new pages (a bytearray may reuse memory the process freed earlier, which
    # is already resident and would not grow the RSS).
    block = mmap.mmap(-1, 64 * 2**20)
    for i in range(0, len(block), 4096):  # touch every page, so it is resident
        block[i] = 1
    assert rss > 10 * 2**20 and rss_bytes() - rss > 48 * 2**20
    block.close()


def test_within_tolerance_and_trend():
    assert _within(104.9, 100.0, 0.05) and _within(95.1, 100.0, 0.05)
    assert not _within(105.1, 100.0, 0.05) and not _within(94.0, 100.0, 0.05)
    assert speed_trend([100.0, 98.0, 96.0, 94.0]) == pytest.approx(-0.06)  # a line: end / start - 1
    # Noise around 100: least squares gives slope = cov / var = -8 / 17.5 and the line's start
    # 100 - slope * 2.5; the change over the 5 block steps is 5 slope / start.
    slope = -8 / 17.5
    assert speed_trend([100.0, 104.0, 96.0, 100.0, 104.0, 96.0]) == pytest.approx(
        5 * slope / (100 - 2.5 * slope)
    )
    assert speed_trend([100.0]) == 0.0


@pytest.mark.parametrize("policy", ["random", "cop"])
def test_soak_blocks_and_verdict(tmp_path, policy):
    out = tmp_path / "soak.json"
    status = soak(steps=1500, policy=policy, report_every=500, seed=3, json_path=out)
    res = json.loads(out.read_text())
    assert status == (0 if res["ok"] else 1)
    assert [b["steps"] for b in res["blocks"]] == [500, 1000, 1500]
    assert res["errors"] == [] and res["episodes"] >= 1
    assert all(b["steps_per_s_cpu"] > 0 and b["rss_mb"] > 0 for b in res["blocks"])
    assert res["rss_start_mb"] == res["blocks"][0]["rss_mb"]
    assert res["rss_end_mb"] == res["blocks"][-1]["rss_mb"]
    assert res["rss_flat"] == (abs(res["rss_change"]) <= 0.05)
    assert res["speed_flat"] == (abs(res["speed_change"]) <= 0.05)
    assert res["ok"] == (res["rss_flat"] and res["speed_flat"])
    assert res["meta"]["randomization"] == "default" and res["meta"]["policy"] == policy
    if policy == "random":  # random torques topple the robot: many short episodes
        assert res["falls"] >= 1 and res["episodes"] > 3
    # Seeded: the same run again has the same episodes.
    soak(steps=1500, policy=policy, report_every=1500, seed=3, json_path=tmp_path / "again.json")
    again = json.loads((tmp_path / "again.json").read_text())
    keys = ("episodes", "falls", "pushes")
    assert [again[k] for k in keys] == [res[k] for k in keys]


def test_bad_arguments():
    for kwargs, match in (
        ({"steps": 0}, "steps"),
        ({"steps": 10, "report_every": 20}, "report_every"),
        ({"policy": "ppo"}, "policy"),
        ({"seed": -1}, "seed"),
        ({"randomization": ["gravity"]}, "unknown randomization terms"),
    ):
        with pytest.raises(UsageError, match=match):
            soak(**{"steps": 10, "report_every": 10, **kwargs})
