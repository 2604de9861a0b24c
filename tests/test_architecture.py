"""The package's layers, read from the source: theory -> numerics -> SPH -> experiments ->
checks and claims -> ledger/CLI.

Every ``import`` in every module of ``ringtheory`` is collected with ``ast`` --
at module level and inside functions -- and the resulting graph between the
package's modules must have no cycle; the physics modules must not import the
experiments, the checks, the claims, the ledger or the command line; the experiments
(the SPH campaigns) must not import the checks, the claims, the ledger or the command
line; and a claims module runs no simulation (it reads an experiment's result).
"""
import ast
import pathlib

import pytest

import ringtheory

ROOT = pathlib.Path(ringtheory.__file__).parent

#: the physics and numerics layers (SymPy theory, numbers from it, particles)
PHYSICS = ("ringtheory.linear", "ringtheory.dispersion", "ringtheory.lattice",
           "ringtheory.spectrum", "ringtheory.spreading", "ringtheory.spreading_solver",
           "ringtheory.global_modes",
           "ringtheory.model", "ringtheory.thresholds", "ringtheory.paper_setup",
           "ringtheory.sph", "ringtheory.shearing_sheet", "ringtheory.viscous_stress",
           "ringtheory.continuum_dedalus")
#: the SPH campaigns: scenes, runs, series, profiles, fits and cost, no verdicts
EXPERIMENTS = "ringtheory.experiments"
#: the layers above the experiments
ABOVE_EXPERIMENTS = ("ringtheory.checks", "ringtheory.claims", "ringtheory.paper",
                     "ringtheory.derive", "ringtheory.cli", "ringtheory.sweep")
#: the layers above the physics
UPPER = (EXPERIMENTS,) + ABOVE_EXPERIMENTS
#: what running a simulation takes: the particles, the growth measurement, the run engine
SIMULATION = ("ringtheory.sph", "ringtheory.growth_measurement", "ringtheory.engine")


def _module_name(path):
    rel = path.relative_to(ROOT.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _modules():
    return {_module_name(p): p for p in ROOT.rglob("*.py")}


def _resolve(name, known):
    """The package module an imported dotted name refers to (longest known prefix)."""
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        cand = ".".join(parts[:i])
        if cand in known:
            return cand
    return None


def _imports(module, path, known):
    """Every package module that ``module`` imports, anywhere in its source."""
    tree = ast.parse(path.read_text(), filename=str(path))
    is_pkg = path.name == "__init__.py"
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".")
                base = base if is_pkg else base[:-1]
                base = base[:len(base) - (node.level - 1)]
                prefix = ".".join(base + ([node.module] if node.module else []))
            else:
                prefix = node.module or ""
            # "from pkg import sub" imports the submodule when there is one
            names = [f"{prefix}.{a.name}" for a in node.names] + [prefix]
            names = [n for n in names[:-1] if n in known] or [prefix]
        else:
            continue
        for name in names:
            target = _resolve(name, known)
            if target and target != module:
                out.add(target)
    return out


@pytest.fixture(scope="module")
def graph():
    known = _modules()
    return {m: _imports(m, p, known) for m, p in known.items()}


def test_the_walk_sees_function_level_imports(graph):
    # derive imports the checks inside its functions only: the walk must see it
    assert "ringtheory.checks" in graph["ringtheory.derive"]
    assert len(graph) > 30


def test_import_graph_has_no_cycle(graph):
    state = {}
    stack = []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for t in sorted(graph.get(m, ())):
            if state.get(t) == "open":
                cycle = stack[stack.index(t):] + [t]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if t not in state:
                visit(t)
        stack.pop()
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m)


@pytest.mark.parametrize("layer", PHYSICS)
def test_physics_layers_do_not_import_the_layers_above(graph, layer):
    for module, targets in graph.items():
        if module == layer or module.startswith(layer + "."):
            bad = sorted(t for t in targets
                         if any(t == u or t.startswith(u + ".") for u in UPPER))
            assert not bad, f"{module} imports {bad}"


def _within(name, layers):
    return any(name == u or name.startswith(u + ".") for u in layers)


def test_the_experiments_layer_exists(graph):
    mods = [m for m in graph if _within(m, (EXPERIMENTS,))]
    assert {f"{EXPERIMENTS}.{x}" for x in ("annulus", "annulus_setup", "annulus_cut",
                                           "annulus_reynolds", "ring", "double_ring",
                                           "config")} <= set(mods)


def test_experiments_do_not_import_the_layers_above(graph):
    for module, targets in graph.items():
        if _within(module, (EXPERIMENTS,)):
            bad = sorted(t for t in targets if _within(t, ABOVE_EXPERIMENTS))
            assert not bad, f"{module} imports {bad}"


def test_claims_read_experiments_and_run_nothing(graph):
    # a measured claim reads an experiment's result: no claims module imports the
    # particles, the growth measurement or the run engine
    for module, targets in graph.items():
        if _within(module, ("ringtheory.claims",)):
            bad = sorted(t for t in targets if _within(t, SIMULATION))
            assert not bad, f"{module} imports {bad}"
    readers = {m for m, ts in graph.items() if _within(m, ("ringtheory.claims",))
               and any(_within(t, (EXPERIMENTS,)) for t in ts)}
    assert {"ringtheory.claims.ring", "ringtheory.claims.double_ring",
            "ringtheory.claims.annulus_setup", "ringtheory.claims.reynolds"} <= readers
