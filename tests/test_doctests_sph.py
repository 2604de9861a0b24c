"""The ``Examples`` sections of the SPH, sweep and ledger layers run as written (stdlib doctest).

In the style of ``tests/test_doctests.py``: only the modules listed run, each example
prints rounded values or a comparison (ELLIPSIS and NORMALIZE_WHITESPACE only).  The SPH
examples run rings of 20 particles and a 3-ring annulus for a few steps, the ledger
examples the theory claim eq7 in tiny mode, everything into temporary directories.
"""
import doctest
import importlib
import inspect

import pytest

#: modules whose public functions and classes carry runnable Examples
MODULES = (
    "ringtheory.sph.kernel",
    "ringtheory.sph.scenes",
    "ringtheory.sph.forces",
    "ringtheory.sph.neighbours",
    "ringtheory.sph.integrator",
    "ringtheory.sph.state",
    "ringtheory.sph.stability",
    "ringtheory.sph.snapshots",
    "ringtheory.sph.diagnostics",
    "ringtheory.sph.smoothing",
    "ringtheory.sweep",
    "ringtheory.claims",
    "ringtheory.claims.annulus_reynolds",
    "ringtheory.claims.reynolds",
    "ringtheory.paper",
)

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


@pytest.mark.parametrize("name", MODULES)
def test_examples_run(name, capsys):
    module = importlib.import_module(name)
    tests = [t for t in doctest.DocTestFinder().find(module) if t.examples]
    assert tests, f"{name} has no Examples to run"
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    for test in tests:
        runner.run(test)
    report = capsys.readouterr().out
    result = runner.summarize(verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed:\n{report}"


def public_objects(name):
    """The functions and classes of ``name.__all__`` defined in that module (a re-export
    is documented where it is defined; constants carry no example)."""
    module = importlib.import_module(name)
    for attr in module.__all__:
        obj = getattr(module, attr)
        if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == name:
            yield attr, obj


@pytest.mark.parametrize("name", MODULES)
def test_public_objects_have_examples(name):
    objects = list(public_objects(name))
    assert objects, f"{name} defines nothing public"
    missing = [attr for attr, obj in objects if ">>>" not in (obj.__doc__ or "")]
    assert not missing, f"no Examples in {name}: {missing}"


def test_missing_example_is_caught(monkeypatch):
    """The check above fails for a public function without an example."""
    kernel_module = importlib.import_module("ringtheory.sph.kernel")   # sph.kernel is the function
    monkeypatch.setattr(kernel_module.kernel_gradient_factor, "__doc__", "No example.")
    missing = [attr for attr, obj in public_objects("ringtheory.sph.kernel")
               if ">>>" not in (obj.__doc__ or "")]
    assert missing == ["kernel_gradient_factor"]
