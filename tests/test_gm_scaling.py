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


# ------------------------------------------------------------------ linear theory
def test_spectrum_depends_on_gm_through_g_and_the_orbital_frequency():
    """c -> K c with G M -> K^2 G M keeps the ring-unit c sqrt(a/GM), hence g, omega and the
    e-folding in periods; the rates per code time grow by K, the code times shrink by K."""
    from ringtheory import spectrum as S

    n, a, alpha, c, K = 40, 0.9, 0.07, 0.05, 10.0
    h = 2 * math.pi * a / n
    base = S.growth_rates(n, a, h, alpha, c, model="full")
    fast = S.growth_rates(n, a, h, alpha, K * c, model="full", gm=K * K)
    # c sqrt(a/GM) is rounded differently (sqrt(a/100) against sqrt(a)), so the
    # ring-unit numbers agree to a few ulps, which the eigenvalues amplify little
    assert fast.g == pytest.approx(base.g, rel=1e-15)
    np.testing.assert_allclose(fast.omega, base.omega, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(fast.growth_rate, K * base.growth_rate, rtol=1e-12, atol=1e-14)
    assert fast.efolding_periods == pytest.approx(base.efolding_periods, rel=1e-12)
    assert fast.period == pytest.approx(base.period / K, rel=1e-15)
    assert fast.efolding_time == pytest.approx(base.efolding_time / K, rel=1e-12)
    np.testing.assert_allclose(S.first_order_growth(fast), K * S.first_order_growth(base),
                               rtol=1e-12)
    em0 = S.eigenmode(n, a, h, alpha, c, 7)
    em1 = S.eigenmode(n, a, h, alpha, K * c, 7, gm=K * K)
    assert (em1.omega, em1.A, em1.B) == pytest.approx((em0.omega, em0.A, em0.B), rel=1e-12)
    assert em1.growth_rate == pytest.approx(K * em0.growth_rate, rel=1e-12)
    on0 = S.predict_onset(base, 1e-4, 1e-2)
    on1 = S.predict_onset(fast, 1e-4, 1e-2)
    assert on1.time == pytest.approx(on0.time / K, rel=1e-9)
    assert on1.periods == pytest.approx(on0.periods, rel=1e-9)
    # at fixed code-unit c, g falls as GM^-1/2
    assert S.ring_g(n, a, h, alpha, c, gm=4.0) == pytest.approx(0.5 * base.g, rel=1e-15)


@pytest.mark.parametrize("gm", BAD_GM)
def test_spectrum_refuses_bad_gm(gm):
    from ringtheory import spectrum as S

    with pytest.raises(ValueError, match="gm"):
        S.growth_rates(20, 0.9, 0.3, 0.07, 0.05, gm=gm)
    with pytest.raises(ValueError, match="gm"):
        S.eigenmode(20, 0.9, 0.3, 0.07, 0.05, 3, gm=gm)
