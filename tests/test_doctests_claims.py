"""The ``Examples`` sections of the claims and experiments modules and the ``simulate`` CLI run as written.

In the style of ``tests/test_doctests_sph.py`` (stdlib doctest, ELLIPSIS and
NORMALIZE_WHITESPACE only; every example prints rounded values or a comparison).  The
verdict functions run on small made-up inputs; the claims run in the tiny framework mode
(``LedgerConfig(tiny=True)``, 3-ring annuli over fractions of a revolution) into temporary
directories, or, where even that takes more than a few seconds, show a cheaper part.  The whole
file took about 31 s on an idle core before the experiments modules were added (measured: 21
tests, 30.9 s); their 12 tests took 25.6 s more on the shared, loaded machine.
"""
import importlib

import pytest
from doctest_support import (
    check_examples_run,
    check_public_objects_have_examples,
    without_examples,
)

#: modules whose public functions and classes carry runnable Examples
MODULES = (
    "ringtheory.cli",
    "ringtheory.derive",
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
    "ringtheory.claims.rules",
    "ringtheory.experiments.config",
    "ringtheory.experiments.ring",
    "ringtheory.experiments.double_ring",
    "ringtheory.experiments.annulus",
    "ringtheory.experiments.annulus_setup",
    "ringtheory.experiments.annulus_cut",
    "ringtheory.experiments.viscosity",
    "ringtheory.experiments.edge_growth",
)

@pytest.mark.parametrize("name", MODULES)
def test_examples_run(name, capsys):
    check_examples_run(name, capsys)


@pytest.mark.parametrize("name", MODULES)
def test_public_objects_have_examples(name):
    check_public_objects_have_examples(name)


def test_missing_example_is_caught(monkeypatch):
    """The check above fails for a public function without an example."""
    ring_module = importlib.import_module("ringtheory.experiments.ring")
    monkeypatch.setattr(ring_module.onset_time, "__doc__", "No example.")
    missing = without_examples("ringtheory.experiments.ring")
    assert missing == ["onset_time"]
