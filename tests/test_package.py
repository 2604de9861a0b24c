"""The package surface: lazy import, CLI dispatch, input validation helpers."""
import subprocess
import sys

import numpy as np
import pytest

from ringtheory import _validation as v


def test_import_is_light():
    # `import ringtheory` must not import SymPy or matplotlib (STYLE: no import-time work)
    code = "import sys, ringtheory; print('sympy' in sys.modules, 'matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_cli_help_and_unknown_command():
    ok = subprocess.run([sys.executable, "-m", "ringtheory", "--help"], capture_output=True, text=True)
    assert ok.returncode == 0 and "derive" in ok.stdout
    bad = subprocess.run([sys.executable, "-m", "ringtheory", "nonsense"], capture_output=True, text=True)
    assert bad.returncode == 2 and "unknown command" in bad.stderr


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, [1.0, np.nan], "abc"])
def test_as_finite_names_argument(bad):
    with pytest.raises(ValueError, match="h must"):
        v.as_finite(bad, "h")


@pytest.mark.parametrize("bad", [0.0, -1.0, [1.0, 0.0]])
def test_as_positive(bad):
    with pytest.raises(ValueError, match="nu must be > 0"):
        v.as_positive(bad, "nu")


def test_as_integer():
    assert v.as_integer([1, 2.0], "k").dtype == np.int64
    for bad in (1.5, True, np.nan):
        with pytest.raises(ValueError, match="k must"):
            v.as_integer(bad, "k")


def test_scalars_and_shapes():
    assert v.positive_scalar(2, "h") == 2.0
    with pytest.raises(ValueError, match="h must be a scalar"):
        v.positive_scalar([1.0, 2.0], "h")
    assert v.integer_scalar(5, "n", minimum=3) == 5
    with pytest.raises(ValueError, match="n must be >= 3"):
        v.integer_scalar(2, "n", minimum=3)
    v.check_shape(np.zeros((4, 2)), "positions", (None, 2))
    with pytest.raises(ValueError, match=r"positions must have shape \(any, 2\)"):
        v.check_shape(np.zeros((4, 3)), "positions", (None, 2))
