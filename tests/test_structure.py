"""The package's layering, read from its source: no import cycle, no job importing a job, no private
access across modules, a command line derived from the jobs (no hand-declared options), and no class over
MAX_CLASS_LINES lines."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "biped_slope_env"
# Private names of other libraries that a module may use, each with its reason.
FOREIGN_PRIVATE = {
    "_core",  # numpy._core.umath.clip: the clip ufunc without np.clip's argument handling
    "_get_obs",  # Gymnasium MujocoEnv's documented hook for subclasses
}


def modules() -> dict[str, ast.Module]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = ast.parse(path.read_text(), filename=str(path))
    return out


def imports(tree: ast.Module, known: set[str]) -> dict[str, list[str]]:
    """{module of the package imported: [names imported from it]}, at any depth of the file (the
    package uses absolute imports only)."""
    out: dict[str, list[str]] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "biped_slope_env":
                    out.setdefault(a.name, [])
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"relative import of {node.module!r}"
            base = node.module or ""
            if base.split(".")[0] != "biped_slope_env":
                continue
            for a in node.names:
                sub = f"{base}.{a.name}"
                out.setdefault(sub if sub in known else base, []).append(a.name)
    return out


@pytest.fixture(scope="module")
def graph() -> dict[str, dict[str, list[str]]]:
    mods = modules()
    return {name: imports(tree, set(mods)) for name, tree in mods.items()}


def test_no_import_cycle(graph):
    # Tarjan's strongly connected components over "imports" (a package's __init__ counts as a module).
    index, low, stack, on, cycles, counter = {}, {}, [], set(), [], [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, {}):
            if w not in graph:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    assert cycles == []


def job_of(module: str) -> str | None:
    """The job a module belongs to: ``biped_slope_env.experiments.<job>``, a module or a package whose
    submodules are the job's own code (``experiments/bench_speed/``)."""
    parts = module.split(".")
    return ".".join(parts[:3]) if parts[:2] == ["biped_slope_env", "experiments"] and len(parts) > 2 else None


def test_no_job_imports_a_job(graph):
    jobs = {m for m in graph if job_of(m)}
    bad = {
        m: sorted(d for d in set(graph[m]) & jobs if job_of(d) != job_of(m))
        for m in jobs
        if any(job_of(d) != job_of(m) for d in set(graph[m]) & jobs)
    }
    assert bad == {}
    assert any(job_of(m) != m for m in jobs), "no job package: the rule for a job's own modules is untested"
    below = {m: sorted(set(graph[m]) & jobs) for m in graph if m not in jobs and set(graph[m]) & jobs}
    assert set(below) <= {"biped_slope_env.cli", "biped_slope_env.experiments"}, below


def test_no_private_access_across_modules(graph):
    private_imports = {
        (m, f"{src}.{n}")
        for m, deps in graph.items()
        for src, names in deps.items()
        for n in names
        if n.startswith("_") and not n.startswith("__")
    }
    assert private_imports == set()
    bad = []
    for name, tree in modules().items():
        for node in ast.walk(tree):
            attr = None
            if isinstance(node, ast.Attribute) and not (
                (isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"))
                or (isinstance(node.value, ast.Call) and ast.unparse(node.value.func) == "super")
            ):
                attr = node.attr
            elif (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id in ("getattr", "setattr", "hasattr")
                and len(node.args) >= 2
                and isinstance(node.args[1], ast.Constant)
                and isinstance(node.args[1].value, str)
            ):
                attr = node.args[1].value
            if attr and attr.startswith("_") and not attr.startswith("__") and attr not in FOREIGN_PRIVATE:
                bad.append(f"{name}:{node.lineno} .{attr}")
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                # getattr(other, name) over a list of private names ("_x", ...) written in the function
                foreign = any(
                    isinstance(c, ast.Call)
                    and ast.unparse(c.func) in ("getattr", "setattr")
                    and not (isinstance(c.args[0], ast.Name) and c.args[0].id in ("self", "cls"))
                    for c in ast.walk(node)
                )
                own = {  # self.__dict__["_x"]: the instance's own attributes
                    id(c.slice)
                    for c in ast.walk(node)
                    if isinstance(c, ast.Subscript) and ast.unparse(c.value) == "self.__dict__"
                }
                names = [
                    c.value
                    for c in ast.walk(node)
                    if isinstance(c, ast.Constant)
                    and id(c) not in own
                    and isinstance(c.value, str)
                    and c.value.startswith("_")
                    and not c.value.startswith("__")
                    and c.value.isidentifier()
                ]
                if foreign and names:
                    bad.append(f"{name}:{node.lineno} {node.name}() reads {names[:3]} by name")
    assert bad == []


MAX_CLASS_LINES = 400  # the env redesign's bound: a class that grows past it wants a component


def test_no_class_is_over_max_class_lines():
    long = [
        f"{name}.{node.name}: {node.end_lineno - node.lineno + 1} lines"
        for name, tree in modules().items()
        for node in ast.walk(tree)
        if isinstance(node, ast.ClassDef) and node.end_lineno - node.lineno + 1 > MAX_CLASS_LINES
    ]
    assert not long, long


def test_cli_is_derived_from_the_jobs():
    sources = {p: p.read_text() for p in PACKAGE.rglob("*.py")}
    assert [str(p) for p, s in sources.items() if "add_argument(" in s] == []
    assert len((PACKAGE / "cli.py").read_text().splitlines()) <= 120


# The layers, from the bottom up (docs/architecture.md): a module imports its own layer and those below.
LAYERS = ("errors", "validation", "provenance", "model", "sim", "control", "policies", "envs", "wrappers",
          "vector", "training", "eval", "experiments", "cli")  # fmt: skip


def test_imports_go_downwards(graph):
    def layer(module: str) -> str:
        return (module.split(".") + ["__init__"])[1]

    assert {layer(m) for m in graph} <= {*LAYERS, "__init__"}, "a module outside the layers"
    upward = sorted(
        (m, d)
        for m, deps in graph.items()
        for d in deps
        if layer(m) in LAYERS and layer(d) in LAYERS and LAYERS.index(layer(d)) > LAYERS.index(layer(m))
    )
    assert upward == []


def test_the_test_folders_are_the_package_folders():
    """tests/<folder>/ for each folder of the package (and clients/, the peers' use of the whole); no test
    folder for a folder the package lacks."""
    package = {p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").is_file()}
    tests = PACKAGE.parent / "tests"
    folders = {p.name for p in tests.iterdir() if p.is_dir() and any(p.glob("test_*.py"))}
    assert folders == package | {"clients"}
