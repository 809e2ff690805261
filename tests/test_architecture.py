"""The layers of ARCHITECTURE.md hold in the code: import direction, no cycles, file sizes.

The import graph is read from the source with ``ast`` (every ``import`` statement, also those
inside functions), so a violation is caught without importing anything.
"""

from __future__ import annotations

import ast
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGES = ("models", "trajopt", "wbc", "sim")
MAX_LINES = 460  # "no file over ~450 lines"

# who may import whom (the package itself always may)
ALLOWED = {
    "models": set(),
    "trajopt": {"models"},
    "wbc": {"models", "trajopt"},
    "sim": {"models"},  # the simulator side; sim.app below knows all four
}
APP = "quadwbc.sim.app"


def _modules() -> dict[str, pathlib.Path]:
    found = {}
    for top in PACKAGES:
        for path in sorted((ROOT / top).rglob("*.py")):
            rel = path.relative_to(ROOT).with_suffix("")
            parts = list(rel.parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join(["quadwbc", *parts])] = path
    return found


MODULES = _modules()


def _imports(name: str, path: pathlib.Path) -> list[tuple[str, int, bool]]:
    """(imported module, line, inside a function) for every quadwbc import of a module."""
    tree = ast.parse(path.read_text(), str(path))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            nested = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef))
            if isinstance(child, ast.Import):
                out.extend((a.name, child.lineno, in_function) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                base = child.module or ""
                if child.level:
                    parent = package.split(".")
                    parent = parent[: len(parent) - child.level + 1]
                    base = ".".join([*parent, *([base] if base else [])])
                for alias in child.names:
                    sub = f"{base}.{alias.name}"
                    out.append((sub if sub in MODULES else base, child.lineno, in_function))
            visit(child, nested)

    visit(tree, False)
    return [(m, line, f) for m, line, f in out if m.startswith("quadwbc.")]


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _top(module: str) -> str:
    return module.split(".")[1]


def test_every_folder_is_a_package():
    for top in PACKAGES:
        for folder in (ROOT / top).rglob("*"):
            if folder.is_dir() and any(folder.glob("*.py")) and folder.name != "__pycache__":
                assert (folder / "__init__.py").exists(), f"{folder} has modules but no __init__"


@pytest.mark.parametrize("top", PACKAGES)
def test_import_direction(top):
    bad = []
    for name, edges in GRAPH.items():
        if _top(name) != top or name.startswith(APP):
            continue
        for target, line, _ in edges:
            other = _top(target)
            if other != top and other not in ALLOWED[top]:
                bad.append(f"{MODULES[name].relative_to(ROOT)}:{line} imports {target}")
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)


def test_sim_physics_does_not_import_viewer_analysis_or_app():
    upper = ("quadwbc.sim.viz", "quadwbc.sim.analysis", APP)
    bad = [
        f"{MODULES[name].relative_to(ROOT)}:{line} imports {target}"
        for name, edges in GRAPH.items()
        if name.startswith("quadwbc.sim") and not name.startswith(upper)
        for target, line, _ in edges
        if target.startswith(upper)
    ]
    assert not bad, "\n".join(bad)


def test_no_import_cycles():
    """Tarjan's strongly connected components over every import (also inside functions)."""
    edges = {n: sorted({t for t, _, _ in e if t in MODULES and t != n})
             for n, e in GRAPH.items()}
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []
    counter = [0]

    def connect(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in edges[v]:
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in edges:
        if v not in index:
            connect(v)
    assert not cycles, f"import cycles: {cycles}"


#: casadi: only the optimizer (trajopt.solve, SymbolicModel) needs it; trajopt exports
#: those lazily so that a run on a heuristic reference starts without loading it.
#: cyclonedds: only a bridged run (quad sim --serve, quad client) needs the DDS library.
HEAVY = ("matplotlib", "meshcat", "dask", "distributed", "casadi", "cyclonedds")


def _third_party_at_top(path: pathlib.Path) -> set[str]:
    names = set()
    pending = list(ast.parse(path.read_text()).body)
    while pending:  # module level, also inside try/with/if blocks, not inside functions
        node = pending.pop()
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            pending.extend(c for c in ast.iter_child_nodes(node) if isinstance(c, ast.stmt))
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.add(node.module.split(".")[0])
    return names


def _pulls_in_heavy(module: str, seen: set[str] | None = None) -> bool:
    """Whether importing ``module`` imports matplotlib, meshcat or dask (transitively)."""
    seen = set() if seen is None else seen
    if module in seen or module not in MODULES:
        return False
    seen.add(module)
    if _third_party_at_top(MODULES[module]) & set(HEAVY):
        return True
    return any(_pulls_in_heavy(t, seen) for t, _, inside in GRAPH[module] if not inside)


def test_package_imports_are_at_module_top():
    """Function-level imports hide the dependency graph; the only ones allowed keep a
    heavy optional import (matplotlib, meshcat, dask) out of ``quad --help`` and of
    ``import quadwbc.sim``, and must say so in a comment on the line above."""
    bad = []
    for n, edges in GRAPH.items():
        lines = MODULES[n].read_text().splitlines()
        for t, line, inside in edges:
            if not inside:
                continue
            above = line - 2  # the comment may sit above a block of consecutive imports
            while above > 0 and lines[above].lstrip().startswith(("from ", "import ")):
                above -= 1
            reason = lines[above].strip()
            if not (_pulls_in_heavy(t) and reason.startswith("#") and "heavy" in reason):
                bad.append(f"{MODULES[n].relative_to(ROOT)}:{line} imports {t} inside a function")
    assert not bad, "\n".join(bad)


#: Third-party imports allowed inside functions, and why.
LAZY_THIRD_PARTY = {
    **dict.fromkeys(HEAVY, "heavy: kept out of quad --help and import quadwbc.sim"),
    "websockets": "a dev extra (the browser tests' DevTools client)",
    "proxsuite": "imported once behind a guard against its vectorized builds",
    "qpsolvers": "comparison backends only: importing it loads scipy.linalg and every "
                 "solver it finds, which a run on ProxSuite or DAQP does not need",
}


def test_other_imports_are_at_module_top():
    bad = []
    for path in MODULES.values():
        for fn in ast.walk(ast.parse(path.read_text())):
            if not isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            for node in ast.walk(fn):
                if isinstance(node, ast.Import):
                    mods = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and not node.level:
                    mods = [node.module or ""]
                else:
                    continue
                bad += [f"{path.relative_to(ROOT)}:{node.lineno} imports {m} inside a function"
                        for m in mods if not m.startswith("quadwbc")
                        and m.split(".")[0] not in LAZY_THIRD_PARTY]
    assert not bad, "\n".join(bad)


def test_importing_the_packages_stays_light():
    """The packages and the command line (what ``quad --help`` imports) load no viewer,
    plotting or cluster library."""
    code = ("import sys; from quadwbc import models, sim, trajopt, wbc; "
            "import quadwbc.sim.app.cli; "
            f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]", out


def test_no_file_over_the_size_limit():
    long = {str(p.relative_to(ROOT)): n for p in MODULES.values()
            if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert not long, f"files over {MAX_LINES} lines: {long}"


def test_no_reference_to_files_outside_the_repository():
    """The project documents itself: no citation of steering notes it does not contain."""
    pattern = re.compile(r"DESIGN\.md|MEASURED\.md|STYLE\.md|\bseed[- ]?0{0,2}[01]\b|\bissue \d+"
                         r"|\bthe seeds?'|\bseed robots\b",
                         re.IGNORECASE)
    files = [p for top in (*PACKAGES, "tests", "benchmarks", "notebooks")
             for p in (ROOT / top).rglob("*") if p.suffix in (".py", ".md", ".ipynb")]
    files += [ROOT / "README.md", ROOT / "ARCHITECTURE.md", ROOT / "REFERENCES.md"]
    bad = [f"{p.relative_to(ROOT)}:{i}: {line.strip()[:80]}"
           for p in files if p.exists() and p != pathlib.Path(__file__)
           for i, line in enumerate(p.read_text().splitlines(), 1) if pattern.search(line)]
    assert not bad, "\n".join(bad[:40])
