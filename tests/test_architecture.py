"""The tree's shape: no import cycles among certify's modules, no probing of its own modules."""

import ast
import functools
from pathlib import Path

import pytest

import certify

ROOT = Path(certify.__file__).parent
PACKAGES = {
    "certify": ROOT,
    "certify.derivations": ROOT.parent / "derivations",
    "certify.paper_checks": ROOT.parent / "paper_checks",
}


def modules() -> dict[str, Path]:
    out = {}
    for pkg, folder in PACKAGES.items():
        for path in folder.rglob("*.py"):
            parts = list(path.relative_to(folder).with_suffix("").parts)
            name = ".".join([pkg] + ([] if parts == ["__init__"] else parts[:-1] if parts[-1] == "__init__" else parts))
            out[name] = path
    return out


def import_graph() -> dict[str, set[str]]:
    """Module -> the certify modules it imports; a fresh copy of the tree's graph, parsed once per test run."""
    return {name: set(deps) for name, deps in _parsed_import_graph().items()}


@functools.cache
def _parsed_import_graph() -> dict[str, frozenset[str]]:
    mods = modules()
    graph = {}
    for name, path in mods.items():
        deps = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                targets = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            for t in targets:
                while t and t not in mods:
                    t = t.rpartition(".")[0]
                if t and t != name and t.startswith("certify") and not t.startswith(name + "."):
                    deps.add(t)
        graph[name] = frozenset(deps)
    return graph


def find_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Every cycle a depth-first search of ``graph`` closes, each as the path from where it closes back to it."""
    state: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        state[v] = 1
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if state.get(w) == 1:
                found.append(stack[stack.index(w) :] + [w])
            elif w not in state:
                visit(w)
        stack.pop()
        state[v] = 2

    for v in sorted(graph):
        if v not in state:
            visit(v)
    return found


def test_no_import_cycles():
    graph = import_graph()
    cycles = find_cycles(graph)
    assert not cycles, "import cycle: " + " -> ".join(cycles[0])
    assert len(graph) > 50


def test_a_module_cycle_is_found():
    assert find_cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c", "a"]]
    assert find_cycles({"a": {"b"}, "b": set()}) == []


def package_graph(graph: dict[str, set[str]]) -> dict[str, set[str]]:
    """Unit -> the other units its modules import.  A unit is certify.X (a top-level module or package), and inside
    certify.engine each module or sub-package (certify.engine.witness, certify.engine.frozen_affine): a loop
    between units is two parts reaching into each other even where no module cycle exists."""

    def package(name: str) -> str:
        parts = name.split(".")
        return ".".join(parts[:3] if len(parts) > 2 and parts[1] == "engine" else parts[:2])

    out: dict[str, set[str]] = {}
    for name, deps in graph.items():
        out.setdefault(package(name), set()).update(package(d) for d in deps if package(d) != package(name))
    return out


def package_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The cycles between units (:func:`package_graph`)."""
    return find_cycles(package_graph(graph))


def test_no_two_packages_import_each_other():
    # e.g. certify.engine.frozen_affine importing certify.engine.witness, whose modules import certify.engine's
    assert package_cycles(import_graph()) == []


def test_a_package_cycle_fails_the_rule():
    graph = import_graph()
    graph["certify.engine.frozen_affine"] = graph["certify.engine.frozen_affine"] | {
        "certify.engine.witness.ball_product"
    }
    assert any("certify.engine.witness" in cycle for cycle in package_cycles(graph))


def test_no_probing_of_certifys_own_modules():
    for name, path in modules().items():
        text = path.read_text(encoding="utf-8")
        assert 'importlib.import_module(f"certify' not in text and 'find_spec("certify' not in text, name
        assert "_engine(" not in text, name


def test_the_verify_path_loads_no_solver_and_no_sympy():
    import subprocess
    import sys

    code = (
        "import sys, json; from certify.cli.app import build_parser; from certify.engine import exact; "
        "print(json.dumps(sorted(m for m in ('cvxpy', 'sympy', 'torch', 'matplotlib', 'clarabel') if m in sys.modules)))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


# --- layers: engine < sim/learn < application < report < cli, nothing imports upward -----------------------

#: the layer of each part of certify, lowest first; a module's layer is that of its longest matching prefix
LAYERS: dict[str, int] = {
    # 0: the building blocks every layer uses (numbers, errors, files, the generated derivations, display)
    "certify": 0,
    "certify.numbers": 0,
    "certify.errors": 0,
    "certify.verdict": 0,
    "certify.tolerances": 0,
    "certify.display": 0,
    "certify.input_files": 0,
    "certify.output_marker": 0,
    "certify.atomic": 0,
    "certify.console": 0,
    "certify.tomlfile": 0,
    "certify.codegen": 0,
    "certify.derived": 0,
    "certify.derived_specs": 0,
    "certify.derivations": 0,
    # 1: the engine (everything that decides a verdict) and the observer's exact stability map
    "certify.engine": 1,
    "certify.observer": 1,
    # 2: the simulator and the learning pipeline (learn uses sim)
    "certify.sim": 2,
    "certify.learn": 2,
    # 3: the use-cases: the audit, the deployed loop, falsification runs, sweeps
    "certify.application": 3,
    "certify.auditing": 3,
    "certify.deployed_loop": 3,
    "certify.deployed_convex": 3,
    "certify.sweep": 3,
    # 4: rendering
    "certify.report": 4,
    # 5: the entry points
    "certify.api": 5,
    "certify.cli": 5,
    "certify.__main__": 5,
    "certify.paper_checks": 5,
}

#: imports allowed against the order, each with its reason (none today)
UPWARD_ALLOWED: dict[tuple[str, str], str] = {}


def layer_of(module: str) -> int:
    # "certify" itself is the package's face only; every other entry covers its submodules too
    matches = (p for p in LAYERS if module == p or (p != "certify" and module.startswith(p + ".")))
    best = max(matches, key=len, default=None)
    if best is None:
        raise AssertionError(f"{module} has no layer: add its package to LAYERS in tests/test_architecture.py")
    return LAYERS[best]


def upward_imports(graph: dict[str, set[str]]) -> list[str]:
    """Every edge from a module to a module of a higher layer (the package's __init__ re-exporting the API is
    the one face of the package, layer 0, and imports nothing at module level)."""
    out = []
    for module, deps in sorted(graph.items()):
        for dep in sorted(deps):
            if layer_of(dep) > layer_of(module) and (module, dep) not in UPWARD_ALLOWED:
                out.append(f"{module} (layer {layer_of(module)}) imports {dep} (layer {layer_of(dep)})")
    return out


def test_every_module_has_a_layer():
    for module in import_graph():
        layer_of(module)


def test_nothing_imports_upward():
    assert upward_imports(import_graph()) == []


def test_an_upward_import_fails_the_rule():
    """A synthetic graph: the simulator importing the audit config is reported; the audit importing sim is not."""
    graph = {
        "certify.sim.runner": {"certify.auditing.config", "certify.engine.system"},
        "certify.auditing.context": {"certify.sim.falsify", "certify.learn.model"},
        "certify.engine.decide": {"certify.report.json"},
    }
    assert upward_imports(graph) == [
        "certify.engine.decide (layer 1) imports certify.report.json (layer 4)",
        "certify.sim.runner (layer 2) imports certify.auditing.config (layer 3)",
    ]
    with pytest.raises(AssertionError, match="certify.elsewhere has no layer"):
        layer_of("certify.elsewhere")


def _long_functions(limit: int = 80) -> list[str]:
    """Functions longer than ``limit`` lines, outside numba kernels and data registries (EXEMPT_LONG)."""
    out = []
    for name, path in modules().items():
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                jit = any("jit" in ast.unparse(d) for d in node.decorator_list)
                if lines > limit and not jit and f"{name}.{node.name}" not in EXEMPT_LONG:
                    out.append(f"{name}.{node.name}: {lines} lines")
    return out


#: long functions allowed, each with its reason
EXEMPT_LONG = {
    "certify.paper_checks.claims._section7_claims": "a data registry: one entry per claim of Section 7",
    "certify.sim.engine._kernel": "a numba kernel factory: the step loop is one njit function inside it",
}


def test_no_function_is_over_80_lines():
    assert _long_functions() == []
