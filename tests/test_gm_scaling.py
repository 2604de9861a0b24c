"""G M (``gm``) as a parameter: the Kepler frequency and period, and the scaling of runs.

The code units had G M = 1; ``gm`` (default 1) now enters everywhere the orbit does.
"""
import math

import numpy as np
import pytest

from ringtheory.model import kepler_frequency, rotation_period

BAD_GM = [0.0, -1.0, math.nan, math.inf]


# ------------------------------------------------------------------ model
def test_kepler_frequency_and_period_with_gm():
    r = np.array([0.5, 0.9, 2.0])
    # default: the code units G M = 1, the formulas of before written out
    np.testing.assert_array_equal(kepler_frequency(r), r ** -1.5)
    np.testing.assert_array_equal(rotation_period(r), 2.0 * math.pi * r ** 1.5)
    # Omega = sqrt(GM / r^3): GM = 4 doubles it and halves the period (exact in binary)
    np.testing.assert_array_equal(kepler_frequency(r, gm=4.0), 2.0 * r ** -1.5)
    np.testing.assert_array_equal(rotation_period(r, gm=4.0), math.pi * r ** 1.5)
    # Omega P = 2 pi for any GM (round-off: two roundings on each side)
    for gm in (1e-3, 0.37, 10.0, 1e4):
        assert kepler_frequency(0.9, gm) * rotation_period(0.9, gm) == pytest.approx(
            2.0 * math.pi, rel=1e-15)
    assert isinstance(kepler_frequency(0.9, 2.0), float)


@pytest.mark.parametrize("gm", BAD_GM)
@pytest.mark.parametrize("fn", [kepler_frequency, rotation_period])
def test_model_refuses_bad_gm(fn, gm):
    with pytest.raises(ValueError, match="gm"):
        fn(0.9, gm)
