"""The command line: every README command parses to its job, every option has help, errors are one line."""

from __future__ import annotations

import inspect
import re
import shlex
from pathlib import Path

import docstring_parser
import pytest

from biped_slope_env import cli

ROOT = Path(__file__).resolve().parents[1]
# Placeholders of the README's command lines, and a value that stands for each.
PLACEHOLDERS = {
    "DIR": "/tmp/out",
    "FILE": "/tmp/out.json",
    "N": "2",
    "ADDR": "127.0.0.1:6379",
    "V": "0.05",
    "POLICY": "cop",
    "RUN": "runs/x",
    "LOW": "-5",
    "HIGH": "5",
    "PATH": "models/fast",
    "key=value": "seed=1",
}


# What "..." after a flag stands for.
ELLIPSIS = {"--slopes": "0", "--cross-slopes": "0", "--policies": "cop", "--axes": "slope"}


def readme_commands() -> list[str]:
    """Every ``biped-slope ...`` code span of the README, its optional parts filled in."""
    spans = re.findall(r"`(biped-slope [^`]+)`", (ROOT / "README.md").read_text())
    out = []
    for span in spans:
        line = span.replace("\\|", "|")
        line = re.sub(r"\{(\w+),[^}]*\}", r"\1", line)  # {fig5,fig6} -> fig5
        line = re.sub(r"(\w+)\|\w+", r"\1", line)  # paper|lqr -> paper
        words = shlex.split(line.replace("[", " ").replace("]", " "))[1:]
        # "--flag ..." stands for values of the flag; "key=value ..." for more of the same
        words = [
            ELLIPSIS.get(prev, "") if w == "..." else w for prev, w in zip(["", *words], words, strict=False)
        ]
        words = [PLACEHOLDERS.get(w, w) for w in words if w]
        out.append(" ".join(words))
    return sorted(set(out))


@pytest.mark.parametrize("line", readme_commands())
def test_readme_command_parses_to_its_job(line):
    name, *args = shlex.split(line)
    assert name in cli.JOBS, f"the README names an unknown job {name!r}"
    kwargs = cli.parse(name, args)
    assert set(kwargs) <= set(inspect.signature(cli.job_function(name)).parameters)


@pytest.mark.parametrize("name", list(cli.JOBS))
def test_every_option_has_type_and_help(name):
    fn = cli.job_function(name)
    documented = {p.arg_name for p in docstring_parser.parse(fn.__doc__ or "").params}
    for p in inspect.signature(fn).parameters.values():
        assert p.annotation is not inspect.Parameter.empty, f"{name}: {p.name} has no type"
        assert p.name in documented, f"{name}: {p.name} has no help line in the docstring's Args"


def test_usage_and_unknown_job(capsys):
    assert cli.main(["--help"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in cli.JOBS)
    assert cli.main([]) == 2
    assert cli.main(["nope"]) == 2
    assert "unknown job 'nope'" in capsys.readouterr().err


def test_a_bad_argument_is_one_line_and_exit_2(capsys):
    assert cli.main(["evaluate", "--policy", "no_such_policy", "--episodes", "1", "--seconds", "0.1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("biped-slope evaluate: error:"), err
    assert "no_such_policy" in err[0]


def test_a_bad_type_is_refused_before_the_job_runs(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["evaluate", "--policy", "cop", "--episodes", "many"])
    assert e.value.code == 2
