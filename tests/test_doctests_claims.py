"""The ``Examples`` sections of the claims modules and the ``simulate`` CLI run as written.

In the style of ``tests/test_doctests_sph.py`` (stdlib doctest, ELLIPSIS and
NORMALIZE_WHITESPACE only; every example prints rounded values or a comparison).  The
verdict functions run on small made-up inputs; the claims run in the tiny framework mode
(``LedgerConfig(tiny=True)``, 3-ring annuli over fractions of a revolution) into temporary
directories, or, where even that takes more than a few seconds, show a cheaper part.  The whole
file takes about 31 s on an idle core (measured: 21 tests, 30.9 s).
"""
import doctest
import importlib
import inspect

import pytest

#: modules whose public functions and classes carry runnable Examples
MODULES = (
    "ringtheory.sph.cli",
    "ringtheory.claims.theory",
    "ringtheory.claims.numbers",
    "ringtheory.claims.ring",
    "ringtheory.claims.double_ring",
    "ringtheory.claims.annulus",
    "ringtheory.claims.annulus_analysis",
    "ringtheory.claims.annulus_plots",
    "ringtheory.claims.annulus_cut",
    "ringtheory.claims.annulus_setup",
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
    ring_module = importlib.import_module("ringtheory.claims.ring")
    monkeypatch.setattr(ring_module.onset_time, "__doc__", "No example.")
    missing = [attr for attr, obj in public_objects("ringtheory.claims.ring")
               if ">>>" not in (obj.__doc__ or "")]
    assert missing == ["onset_time"]
