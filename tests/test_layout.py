"""The package's structure: no import cycles, the engine independent of traffic and study,
imports at module level unless they defer a heavy dependency, lazy names that match their
type-checking imports. A structural regression fails here, not in a user's job."""

import ast
import importlib
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "src" / "bridgevbi"
ENGINE = (
    "bridgevbi.config",
    "bridgevbi.bridge",
    "bridgevbi.vehicles",
    "bridgevbi.road",
    "bridgevbi.solve",
    "bridgevbi.simulation",
)

#: Modules that may import inside functions, and why (the heavy dependency they defer).
DEFERRED = {
    "bridgevbi.cli": "each command imports its own modules, so `bridgevbi --help` or `warmup` "
    "loads neither xarray, numba nor matplotlib",
    "bridgevbi.warmup": "numba and the kernels load only when the warm-up runs",
    "bridgevbi.io": "dask, only to take a local NetCDF lock when it is installed",
    "bridgevbi.road.features": "pandas, only for a measured-profile CSV",
    "bridgevbi.road.stored": "xarray, only for a stored realization",
    "bridgevbi.traffic.sampler": "scipy.optimize, only when fitting empty/loaded weights",
    "bridgevbi.traffic.table": "pyarrow, only for Parquet files",
    "bridgevbi.traffic.vehicles": "numba (smoothing), only for automaton trajectories",
    "bridgevbi.study.cluster": "dask/distributed, only for a parallel solve",
    "bridgevbi.study.runner": "distributed, only for a parallel solve; the engine (numba, the "
    "kernels, through bridgevbi.study.lean), only when a chunk is solved",
    "bridgevbi.study.roughness": "scipy.signal, only for the periodogram check",
    "bridgevbi.study.pipeline": "scipy.stats (sampler, tables), matplotlib (figures), "
    "scipy.linalg (beam): each stage job loads only its own",
    "bridgevbi.study.lifetime": "matplotlib, only in the lifetime figures job",
}


def _modules():
    for path in sorted(PKG.rglob("*.py")):
        name = "bridgevbi." + ".".join(path.relative_to(PKG).with_suffix("").parts)
        yield name.removesuffix(".__init__"), ast.parse(path.read_text(encoding="utf-8"))


def _imported(node):
    if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
        return [node.module]
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    return []


def _is_type_checking(node):
    return isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)


def _module_level_imports(tree):
    """Imports that run when the module is imported (top level, not under TYPE_CHECKING)."""
    for node in tree.body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield from _imported(node)
        elif isinstance(node, (ast.If, ast.Try)) and not _is_type_checking(node):
            for sub in ast.walk(node):
                yield from _imported(sub)


def _function_imports(tree):
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for sub in ast.walk(node):
                for target in _imported(sub):
                    yield sub.lineno, target


MODULES = dict(_modules())


def test_no_import_cycles():
    graph = {
        name: {t for t in _module_level_imports(tree) if t in MODULES and t != name}
        for name, tree in MODULES.items()
    }
    # a package's own __init__ is run before any of its modules: not an edge back
    graph = {m: {t for t in ts if not m.startswith(t + ".")} for m, ts in graph.items()}
    state, cycles = {}, []

    def visit(node, stack):
        state[node] = "open"
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                cycles.append(stack[stack.index(nxt) :] + [nxt])
            elif nxt not in state:
                visit(nxt, [*stack, nxt])
        state[node] = "done"

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert not cycles, cycles


def test_engine_imports_neither_traffic_nor_study():
    for name, tree in MODULES.items():
        if name.startswith(ENGINE):
            targets = set(_module_level_imports(tree)) | {t for _, t in _function_imports(tree)}
            bad = sorted(t for t in targets if t.startswith(("bridgevbi.traffic", "bridgevbi.study")))
            assert not bad, f"{name} imports {bad}"


def test_imports_inside_functions_only_where_they_defer_a_heavy_dependency():
    found = {name: sorted(set(_function_imports(tree))) for name, tree in MODULES.items()}
    unexpected = {name: imports for name, imports in found.items() if imports and name not in DEFERRED}
    assert not unexpected, unexpected
    stale = sorted(name for name in DEFERRED if not found.get(name))
    assert not stale, f"listed as deferring imports but has none: {stale}"


def _lazy_table(tree):
    for node in tree.body:
        if (
            isinstance(node, ast.Assign)
            and isinstance(node.value, ast.Call)
            and getattr(node.value.func, "id", "") == "lazy_exports"
        ):
            return ast.literal_eval(node.value.args[1])
    return None


@pytest.mark.parametrize("package", sorted(n for n, t in MODULES.items() if _lazy_table(t) is not None))
def test_lazy_names_resolve_and_match_their_type_checking_imports(package):
    table = _lazy_table(MODULES[package])
    module = importlib.import_module(package)
    for name, where in table.items():
        target = package + where if where.startswith(".") else where
        assert getattr(module, name) is getattr(importlib.import_module(target), name), name
    checked = [node for node in MODULES[package].body if _is_type_checking(node)]
    if checked:
        seen = {
            a.asname or a.name: (n.module if n.level == 0 else package + "." * 0 + "." + n.module)
            for n in ast.walk(checked[0])
            if isinstance(n, ast.ImportFrom)
            for a in n.names
        }
        expected = {
            name: (package + where if where.startswith(".") else where) for name, where in table.items()
        }
        assert seen == expected
