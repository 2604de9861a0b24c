"""Shared fixtures.  Slow checks carry ``@pytest.mark.slow`` and are excluded
by default (``addopts`` in pyproject.toml); run them with ``python -m pytest -m slow``."""
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture
def repo_root():
    return ROOT
