"""The ``Examples`` sections of the SPH, sweep and ledger layers run as written (stdlib doctest).

In the style of ``tests/test_doctests.py``: only the modules listed run, each example
prints rounded values or a comparison (ELLIPSIS and NORMALIZE_WHITESPACE only).  The SPH
examples run rings of 20 particles and a 3-ring annulus for a few steps, the ledger
examples the theory claim eq7 in tiny mode, everything into temporary directories.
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
    "ringtheory.sph.kernel",
    "ringtheory.sph.scenes.base",
    "ringtheory.sph.scenes.ring_scene",
    "ringtheory.sph.scenes.double_ring_scene",
    "ringtheory.sph.scenes.annulus_scene",
    "ringtheory.sph.scenes.registry",
    "ringtheory.sph.forces",
    "ringtheory.sph.neighbours",
    "ringtheory.sph.integrator",
    "ringtheory.sph.state",
    "ringtheory.sph.stability",
    "ringtheory.sph.snapshots",
    "ringtheory.sph.diagnostics",
    "ringtheory.sph.smoothing",
    "ringtheory.sph.periodic",
    "ringtheory.engine",
    "ringtheory.sweep",
    "ringtheory.claims",
    "ringtheory.experiments.annulus_reynolds",
    "ringtheory.claims.reynolds",
    "ringtheory.paper",
)

@pytest.mark.parametrize("name", MODULES)
def test_examples_run(name, capsys):
    check_examples_run(name, capsys)


@pytest.mark.parametrize("name", MODULES)
def test_public_objects_have_examples(name):
    check_public_objects_have_examples(name)


def test_missing_example_is_caught(monkeypatch):
    """The check above fails for a public function without an example."""
    kernel_module = importlib.import_module("ringtheory.sph.kernel")   # sph.kernel is the function
    monkeypatch.setattr(kernel_module.kernel_gradient_factor, "__doc__", "No example.")
    missing = without_examples("ringtheory.sph.kernel")
    assert missing == ["kernel_gradient_factor"]
