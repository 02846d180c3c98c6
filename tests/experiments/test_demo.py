"""The demo job: any policy of the registry, episodes as long as asked (past the ids' 20-s limit)."""

import pytest

from biped_slope_env.errors import UsageError
from biped_slope_env.experiments.demo import run_demo


def test_an_episode_runs_past_the_registered_time_limit():
    (row,) = run_demo("hold", episodes=1, seconds=20.5)  # the ids' TimeLimit is 2000 steps (20 s)
    assert row["steps"] == 2050 and row["end"] == "time limit"


def test_a_saved_model_runs_on_its_own_env():
    rows = run_demo("residual", episodes=2, seconds=0.2, seed=3)
    assert [r["seed"] for r in rows] == [3, 4] and all(r["steps"] == 20 for r in rows)


def test_an_unknown_policy_names_the_allowed_ones():
    with pytest.raises(UsageError, match="policy must be one of .*'random'"):
        run_demo("walker", episodes=1)
