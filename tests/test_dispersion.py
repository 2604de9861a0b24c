"""Numeric roots of (15): lambdified closed form vs numpy.roots vs mpmath; order; perturbative roots."""
import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ringtheory.dispersion import (
    UNPERTURBED,
    cubic_residual,
    dispersion_roots,
    error_crossing,
    first_order_error,
    perturbative_roots,
    second_order_roots,
)


def printed_cubic_coefficients(g, Phi, Psi):
    # (15) as printed: omega^3 - i g Phi omega^2 + (2 i g Psi - 1) omega - 3 i g Phi
    return [1.0, -1j * g * Phi, 2j * g * Psi - 1.0, -3j * g * Phi]


def random_parameters(seed, size):
    rng = np.random.default_rng(seed)
    g = 10 ** rng.uniform(-4, 0.5, size)
    Phi = 10 ** rng.uniform(-2, 1, size)
    Psi = rng.uniform(-2, 2, size) * Phi
    return g, Phi, Psi


def test_roots_agree_with_numpy_roots():
    g, Phi, Psi = random_parameters(1, 200)
    ours = dispersion_roots(g, Phi, Psi)
    for i in range(g.size):
        ref = np.roots(printed_cubic_coefficients(g[i], Phi[i], Psi[i]))
        # as sets: every root of ours has a numpy partner; numpy.roots (companion eigenvalues)
        # is backward stable, roots are well separated here, so 1e-9 relative is ample
        d = np.abs(ours[i][:, None] - ref[None, :])
        assert np.all(d.min(axis=1) <= 1e-9 * (1 + np.abs(ours[i]))), (g[i], Phi[i], Psi[i], ours[i], ref)
        assert sorted(np.argmin(d, axis=1)) == [0, 1, 2]


def test_roots_agree_with_mpmath_at_50_digits():
    g, Phi, Psi = random_parameters(2, 25)
    ours = dispersion_roots(g, Phi, Psi)
    with mpmath.workdps(50):
        for i in range(g.size):
            coeffs = [mpmath.mpc(c) for c in printed_cubic_coefficients(g[i], Phi[i], Psi[i])]
            ref = np.array([complex(r) for r in mpmath.polyroots(coeffs, maxsteps=200, extraprec=100)])
            d = np.abs(ours[i][:, None] - ref[None, :]).min(axis=1)
            # Newton-polished double precision roots: relative error a few ulp
            assert np.all(d <= 1e-13 * (1 + np.abs(ours[i]))), (g[i], Phi[i], Psi[i], d)


def test_roots_satisfy_the_cubic():
    g, Phi, Psi = random_parameters(3, 100)
    r = dispersion_roots(g, Phi, Psi)
    res = cubic_residual(r, g[:, None], Phi[:, None], Psi[:, None])
    assert np.all(np.abs(res) <= 1e-13 * (1 + np.abs(r)) ** 3)


def test_inviscid_limit_and_order():
    r = dispersion_roots(0.0, 1.0, 0.5)
    np.testing.assert_allclose(r, UNPERTURBED, atol=1e-15)


@pytest.mark.parametrize("Phi,Psi", [(1.0, 0.3), (0.5, -0.4), (2.0, 1.9), (0.1, 0.0)])
def test_order_matches_perturbative_partner_with_second_order_error(Phi, Psi):
    """The exact root in slot n minus the second-order series shrinks like g^3 (branch identity)."""
    gs = np.array([1e-2, 1e-3])
    exact = dispersion_roots(gs, Phi, Psi)
    second = second_order_roots(gs, Phi, Psi)
    first = perturbative_roots(gs, Phi, Psi)
    err2 = np.abs(exact - second)
    err1 = np.abs(exact - first)
    # first-order error is O(g^2) (O(g^3) where the g^2 term vanishes, e.g. Psi = 0 on the
    # growth branch): ratio >= ~100 per decade, allow > 70 for next-order contamination;
    # a mislabelled branch would give an O(1) error that does not shrink at all.
    # second-order error ~ g^3: ratio ~1000 (allow > 500) or already at rounding level
    ratio1 = err1[0] / err1[1]
    assert np.all(ratio1 > 70), (ratio1, err1)
    assert np.all((err2[0] / np.maximum(err2[1], 1e-300) > 500) | (err2[0] < 1e-12)), err2


def test_perturbative_roots_are_the_printed_16_17_18():
    g, Phi, Psi = random_parameters(4, 50)
    got = perturbative_roots(g, Phi, Psi)
    printed = np.stack([-3j * g * Phi,                      # (18)
                        1 + 1j * g * (2 * Phi - Psi),       # (16)
                        -1 + 1j * g * (2 * Phi + Psi)],     # (17)
                       axis=-1)
    np.testing.assert_allclose(got, printed, rtol=1e-14, atol=1e-15)


def test_mirror_symmetry_psi_to_minus_psi():
    """Conjugating (15) and omega -> -conj(omega) maps Psi -> -Psi: roots swap the +-1 branches."""
    g, Phi, Psi = random_parameters(5, 100)
    a = dispersion_roots(g, Phi, Psi)
    b = dispersion_roots(g, Phi, -Psi)
    # only meaningful where the branches are well separated (continuation unambiguous)
    ok = np.abs(g * Phi) < 0.3
    np.testing.assert_allclose(b[ok][:, [0, 2, 1]], -np.conj(a[ok]), rtol=1e-10, atol=1e-14)


def test_broadcasting_shapes():
    g = np.full((2, 1), 0.01)
    Phi = np.linspace(0.1, 1, 5)
    out = dispersion_roots(g, Phi, 0.3)
    assert out.shape == (2, 5, 3) and out.dtype == complex
    assert perturbative_roots(g, Phi, 0.3).shape == (2, 5, 3)
    assert dispersion_roots(0.01, 1.0, 0.3).shape == (3,)
    np.testing.assert_allclose(out[1, 2], dispersion_roots(0.01, Phi[2], 0.3), rtol=1e-14)


def test_growth_branch_is_unstable_and_others_damped_for_small_g():
    g, Phi, Psi = 1e-3, 1.0, 0.4          # 2 Phi -+ Psi > 0: (16), (17) stable, (18) unstable
    r = dispersion_roots(g, Phi, Psi)
    growth = -r.imag
    assert growth[0] > 0 and growth[1] < 0 and growth[2] < 0
    assert growth[0] == pytest.approx(3 * g * Phi, rel=5 * g)     # relative error ~ 2 g Psi


def test_first_order_error_small_g_follows_second_order_term():
    """At small g the relative error of gamma is |gamma2/gamma1| from the symbolic second order."""
    x, y = 1e-3, 0.5e-3                     # g Phi, g Psi
    err = first_order_error(x, y)
    # second-order coefficients from ringtheory.linear.perturbative_gammas (g = 1, Phi = x, Psi = y)
    s2 = second_order_roots(1.0, x, y) - perturbative_roots(1.0, x, y)
    g1 = perturbative_roots(1.0, x, y) - UNPERTURBED
    predicted = np.abs(s2 / g1)
    # the neglected third order is O(x) smaller again
    np.testing.assert_allclose(err, predicted, rtol=5e-3)
    # and the growth branch: |gamma2/gamma1| = 2 g Psi
    assert err[0] == pytest.approx(2 * y, rel=5e-3)


def test_error_crossing_brackets_the_level():
    x1 = error_crossing(1.0, 0.01, 0)
    e_lo = first_order_error(0.98 * x1, 0.98 * x1)[0]
    e_hi = first_order_error(1.02 * x1, 1.02 * x1)[0]
    assert e_lo < 0.01 < e_hi
    assert np.isnan(error_crossing(1.0, 10.0, 0, gPhi_max=1e-3))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, "x", [1.0, np.nan]])
@pytest.mark.parametrize("arg", ["g", "Phi", "Psi"])
def test_bad_input_names_argument(arg, bad):
    kw = {"g": 0.01, "Phi": 1.0, "Psi": 0.5}
    kw[arg] = bad
    for f in (dispersion_roots, perturbative_roots):
        with pytest.raises(ValueError, match=arg):
            f(kw["g"], kw["Phi"], kw["Psi"])


def test_shape_mismatch_is_a_value_error():
    with pytest.raises(ValueError, match="broadcast"):
        dispersion_roots(np.ones(3), np.ones(4), 0.5)


def test_first_order_error_bad_input():
    with pytest.raises(ValueError, match="gPhi"):
        first_order_error(np.nan, 0.1)
    with pytest.raises(ValueError, match="gPsi"):
        first_order_error(0.1, np.inf)
    with pytest.raises(ValueError, match="branch"):
        error_crossing(1.0, 0.01, 3)
    with pytest.raises(ValueError, match="level"):
        error_crossing(1.0, -0.01, 0)


@pytest.mark.parametrize("g,Phi,Psi", [("1/100", "3/2", "1/3"), ("1/5", "1", "-7/10"), ("3", "2", "1")])
def test_lambdified_roots_equal_sympy_closed_form_at_30_digits(g, Phi, Psi):
    """The closed form evaluated by SymPy at 30 digits (no lambdify, no float Cardano)."""
    import sympy as sp

    w = sp.Symbol("omega")
    gs, Ps, Ss = (sp.Rational(v) for v in (g, Phi, Psi))
    printed = w**3 - sp.I * gs * Ps * w**2 + (2 * sp.I * gs * Ss - 1) * w - 3 * sp.I * gs * Ps
    ref = np.array([complex(sp.N(r, 30)) for r in sp.solve(printed, w)])
    ours = dispersion_roots(float(gs), float(Ps), float(Ss))
    d = np.abs(ours[:, None] - ref[None, :]).min(axis=1)
    assert np.all(d <= 1e-13 * (1 + np.abs(ours))), (ours, ref)


@settings(max_examples=60, deadline=None)
@given(g=st.floats(0.0, 2.0), Phi=st.floats(0.0, 5.0), Psi=st.floats(-5.0, 5.0))
def test_vieta_relations_hold(g, Phi, Psi):
    """Sum, pairwise sum and product of the roots against the coefficients of (15)."""
    r = dispersion_roots(g, Phi, Psi)
    s1 = r.sum()
    s2 = r[0] * r[1] + r[0] * r[2] + r[1] * r[2]
    s3 = r.prod()
    scale = (1 + np.abs(r).max()) ** 3
    # polished double-precision roots: Vieta sums are accurate to a few ulp of the largest term
    assert abs(s1 - 1j * g * Phi) <= 1e-12 * scale
    assert abs(s2 - (2j * g * Psi - 1)) <= 1e-12 * scale
    assert abs(s3 - 3j * g * Phi) <= 1e-12 * scale
