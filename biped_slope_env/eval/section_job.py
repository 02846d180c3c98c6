"""The jobs that run one section on its own (``biped-slope push-recovery``, ``robustness``, ``hard``): the
policy selection (:class:`PolicyChoice`, a parameter whose fields are the jobs' flat flags ``--policies``,
``--residual``, ``--scratch``: :data:`Policies`) and the job's body (:meth:`SectionJob.run_job`):
resolve the policies, run the section, write ``<job>.json`` and ``<job>.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Annotated, Any

import tyro

from biped_slope_env.eval.outputs import output_folder, write_files
from biped_slope_env.eval.sections import Execution
from biped_slope_env.policies.registry import DEFAULT_POLICIES, available_policies
from biped_slope_env.provenance import command_line, versions


@dataclass(frozen=True)
class PolicyChoice:
    """The policies a job runs.

    Args:
        policies: comma-separated policy names (the kinds built by name, the shipped models of
            `policies.registry.SHIPPED`) or model folders (a model that is not there is left out)
        residual: folder of the shipped residual model
        scratch: folder of the shipped from-scratch model
    """

    policies: str = DEFAULT_POLICIES
    residual: str = "models/residual"
    scratch: str = "models/scratch"

    def available(self, job: str) -> tuple[list[tuple[str, str]], dict[str, str]]:
        """([(label, spec)] of the policies there are, {label: why left out}); says on stderr which are
        left out, and why."""
        return available_policies(job, self.policies, self.residual, self.scratch)


# Parameters of a job whose fields are its flags, without a prefix (--policies, --workers ...), and
# their defaults.
Policies = Annotated[PolicyChoice, tyro.conf.arg(name="")]
DEFAULT_CHOICE = PolicyChoice()


def left_out_lines(skipped: Mapping[str, str]) -> str:
    """Markdown lines naming the policies left out, and why."""
    return "".join(f"- `{k}` left out: {v}\n" for k, v in skipped.items())


JOB_ARGS = ("select", "where", "full", "out", "argv")  # a section job's arguments that are not options


@dataclass(frozen=True)
class SectionJob:
    """A job that runs one section and writes ``<job>.json`` and ``<job>.md`` (:meth:`run_job`).

    Args:
        job: its command (``push-recovery``; the files and the run folder are named with ``_``)
        title: the markdown's heading (`` (quick)`` added without ``full``)
        quick_size: the section's default size (a dataclass: its fields are the options)
        full_size: the size with ``full``
        run: the section, ``run(use, options, where)`` -> its JSON section
        markdown: the section's text, ``markdown(section)`` (printed, and the markdown's body)
        meta_from_run: which of ``"backend"`` (the one that ran) and ``"workers"`` ``meta`` records
        layout: the JSON, ``layout(section, meta)`` (default: ``{"meta": meta, <job>: section}``)
        figure: (file, caption, ``plot(section, path)``): a figure written beside them and shown at
            the markdown's top
    """

    job: str
    title: str
    quick_size: Any
    full_size: Any
    run: Callable[[Sequence[tuple[str, str]], dict[str, Any], Execution], dict[str, Any]]
    markdown: Callable[[dict[str, Any]], str]
    meta_from_run: tuple[str, ...] = ("backend",)
    layout: Callable[[dict[str, Any], dict[str, Any]], dict[str, Any]] | None = None
    figure: tuple[str, str, Callable[[dict[str, Any], Path], None]] | None = None

    def run_job(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """Resolve the policies, run the section, write the files; returns the JSON written.

        ``args``: the job's arguments by name (its ``locals()`` on entry): :data:`JOB_ARGS` (``select``: a
        :class:`PolicyChoice`, ``where``: an :class:`Execution`, ``full``, ``out``: the folder or None,
        ``argv``) and the section's options, which take the size's value where None. ``meta`` records the
        command, ``full``, the policies run and left out, :attr:`meta_from_run` and the versions. Prints
        the section's text and the files written.

        Raises:
            UsageError: a bad option (the message names what is allowed).
        """
        select, where, full, out, argv = (args[k] for k in JOB_ARGS)
        given = {k: v for k, v in args.items() if k not in JOB_ARGS}
        kind = where.check()
        size = self.full_size if full else self.quick_size
        options = {**asdict(size), **{k: v for k, v in given.items() if v is not None}}
        use, skipped = select.available(self.job)
        section = self.run(use, options, where)
        command = command_line(argv)
        from_run = {"backend": kind, "workers": where.workers}
        meta = {
            "command": command,
            "full": full,
            "policies": dict(use),
            "skipped": skipped,
            **{k: from_run[k] for k in self.meta_from_run},
            "versions": versions(),
        }
        name = self.job.replace("-", "_")
        result = {"meta": meta, name: section} if self.layout is None else self.layout(section, meta)
        folder = output_folder(out, name)
        paths = [folder / f"{name}.json", folder / f"{name}.md"]
        write_files(result, None, paths[0])
        head = f"# {self.title}{'' if full else ' (quick)'}\n\nCommand: `{command}`\n\n"
        head += f"{left_out_lines(skipped)}\n"
        if self.figure is not None:
            file, caption, plot = self.figure
            paths.append(folder / file)
            plot(section, paths[-1])
            head += f"![{caption}]({file})\n\n"
        text = self.markdown(section)
        write_files(md=head + text, md_path=paths[1])
        print(text)
        print("wrote " + ", ".join(map(str, paths)))
        return result
