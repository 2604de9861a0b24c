"""The ``Examples`` sections of the public API run as written (stdlib doctest).

Only the modules listed here are run, so the rest of the collection is unchanged; each
example prints rounded values or a comparison, so no float-repr option is needed
(ELLIPSIS and NORMALIZE_WHITESPACE only).  The whole file takes about 15 s, most of it
the first SymPy derivations and lambdified closed forms, and three short SPH runs in
``growth_measurement``.
"""
import importlib

import pytest
from doctest_support import check_examples_run

#: modules whose public functions carry runnable Examples
MODULES = (
    "ringtheory.model",
    "ringtheory.spreading",
    "ringtheory.dispersion",
    "ringtheory.lattice",
    "ringtheory.spectrum",
    "ringtheory.growth_measurement",
    "ringtheory.paper_setup",
    "ringtheory.criteria",
    "ringtheory.thresholds",
    "ringtheory.checks",
    "ringtheory.checks.rules",
    "ringtheory.spreading_solver",
    "ringtheory.global_modes",
    "ringtheory.linear",
    "ringtheory.shearing_sheet",
    "ringtheory.viscous_stress",
    "ringtheory.continuum_dedalus",
)

@pytest.mark.parametrize("name", MODULES)
def test_examples_run(name, capsys):
    check_examples_run(name, capsys)


def test_public_objects_have_examples():
    """Every public function and class in ``__all__`` of these modules shows an example.

    Constants in ``__all__`` are skipped; a class counts by its own docstring.
    """
    missing = []
    for name in MODULES:
        module = importlib.import_module(name)
        for attr in getattr(module, "__all__", ()):
            obj = getattr(module, attr)
            if callable(obj) and ">>>" not in (obj.__doc__ or ""):
                missing.append(f"{name}.{attr}")
    assert not missing, f"no Examples: {missing}"


def test_top_level_functions_have_examples():
    """Every function of the top-level API in these modules shows an example."""
    import ringtheory

    missing = []
    for name, module in ringtheory._PUBLIC.items():
        obj = getattr(ringtheory, name)
        if module in MODULES and callable(obj) and not isinstance(obj, type):
            if ">>>" not in (obj.__doc__ or ""):
                missing.append(f"{module}.{name}")
    assert not missing, f"no Examples: {missing}"
