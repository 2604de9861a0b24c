"""The shearing-sheet dispersion relation: derivation, roots against independent methods,
the small-nu expansion and its order, the inviscid limit, the epicyclic hypothesis and its
critical beta, the fastest growth and the annulus's local rate, bad input."""
import itertools
import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from ringtheory import shearing_sheet as SS
from ringtheory.model import kepler_frequency, rotation_period
from ringtheory.paper_setup import ANNULUS

EPS = np.finfo(float).eps
S = SS.symbols()
KEPLER = {S.c: 0, S.q: sp.Rational(3, 2)}


# ------------------------------------------------------------------ derivation

@pytest.mark.parametrize("convention", ["2d", "3d"])
def test_the_background_solves_the_sheet(convention):
    assert SS.background_residuals(convention) == [0, 0, 0]


@pytest.mark.parametrize("convention", ["2d", "3d"])
def test_dispersion_relation_is_the_characteristic_polynomial(convention):
    A = SS.linear_operator(convention)
    D = SS.dispersion_relation_symbolic(convention)
    assert sp.expand(D - A.charpoly(S.s).as_expr()) == 0
    a = SS.dispersion_coefficients_symbolic(convention)
    assert sp.expand(a[1] + A.trace()) == 0            # Vieta: sum of roots = trace A
    assert sp.expand(a[3] + A.det()) == 0              # product of roots = det A


def test_inviscid_relation_is_epicyclic_and_acoustic():
    D = SS.dispersion_relation_symbolic()
    kappa2 = 2 * (2 - S.q) * S.Omega**2
    assert sp.expand(D.subs(S.nu, 0) - S.s * (S.s**2 + kappa2 + S.c**2 * S.k**2)) == 0


@pytest.mark.parametrize("convention,longitudinal", [("2d", 1), ("3d", sp.Rational(4, 3))])
def test_without_rotation_the_sheet_damps_shear_and_compression_waves(convention, longitudinal):
    # Omega = 0: a transverse (shear) wave decays at nu k^2, a longitudinal (compression) wave
    # obeys s^2 + (longitudinal nu + zeta) k^2 s + c^2 k^2 = 0: the two damping rates that a
    # measurement of the SPH force on such waves gives (nu and zeta in this convention)
    D = SS.dispersion_relation_symbolic(convention).subs(S.Omega, 0)
    want = (S.s + S.nu * S.k**2) * (S.s**2 + (longitudinal + S.zeta_over_nu) * S.nu * S.k**2 * S.s
                                    + S.c**2 * S.k**2)
    assert sp.expand(D - want) == 0


def test_hypothesis_of_the_issue_is_the_pressureless_keplerian_limit():
    derived = SS.epicyclic_growth_symbolic("2d")
    assert sp.simplify(derived.subs(KEPLER) - SS.hypothesis_growth()) == 0
    # with pressure the hypothesis no longer holds: the pair becomes acoustic and the
    # shear-stress feedback falls off as kappa^2 / (kappa^2 + c^2 k^2)
    with_c = derived.subs(S.q, sp.Rational(3, 2))
    assert sp.simplify(with_c - SS.hypothesis_growth()) != 0
    short = sp.limit(with_c / S.k**2, S.k, sp.oo)      # c k >> Omega: -(nu + zeta)/2
    assert sp.simplify(short + S.nu * (1 + S.zeta_over_nu) / 2) == 0


def test_secular_root_is_viscous_diffusion():
    sec = SS.small_nu_rates_symbolic()[2].subs(KEPLER)
    assert sp.simplify(sec + 3 * S.nu * S.k**2 * (1 + S.beta)) == 0    # dSigma/dt = 3 d2(nu Sigma)/dx2


def test_conventions_differ_by_nu_over_three_in_zeta():
    a2 = SS.dispersion_coefficients_symbolic("2d")
    a3 = SS.dispersion_coefficients_symbolic("3d")
    shift = {S.zeta_over_nu: S.zeta_over_nu + sp.Rational(1, 3)}
    assert all(sp.expand(x.subs(shift) - y) == 0 for x, y in zip(a2, a3))
    assert SS.critical_beta_symbolic("2d") == S.zeta_over_nu / 3 - sp.Rational(1, 3)
    assert SS.critical_beta_symbolic("3d") == S.zeta_over_nu / 3 - sp.Rational(2, 9)


# ------------------------------------------------------------------ roots

def _cardano():
    """The closed-form roots of the monic cubic (SymPy's Cardano formulas), in mpmath."""
    a2, a1, a0, s = sp.symbols("a2 a1 a0 s")
    closed = list(sp.roots(s**3 + a2 * s**2 + a1 * s + a0, s, cubics=True).keys())
    assert len(closed) == 3
    from ringtheory._lambdify import numeric

    return numeric((a2, a1, a0), closed, modules=["mpmath"], cse=False)


def _mp_coefficients(convention):
    from ringtheory._lambdify import numeric

    return numeric(S.args, SS.dispersion_coefficients_symbolic(convention)[1:],
                   modules=["mpmath"], cse=False)


GRID = list(itertools.product([0.5, 10.0, 31.4, 100.0, 1000.0], [2.5e-4, 1e-2],
                              [0.0, 1 / 3, 2.0], [0.0, 1.0, -0.5], [0.0, 0.05], ["2d", "3d"]))


def test_roots_agree_with_the_closed_form_at_50_digits():
    cardano = _cardano()
    coeff = {c: _mp_coefficients(c) for c in ("2d", "3d")}
    worst = 0.0
    for k, nu, z, beta, c, conv in GRID:
        omega = kepler_frequency(ANNULUS.r0)
        ours = SS.growth_rates(k, omega=omega, nu=nu, zeta_over_nu=z, beta=beta, c=c,
                               convention=conv)
        with mpmath.workdps(50):
            a = coeff[conv](*[mpmath.mpf(x) for x in (k, omega, nu, z, beta, c, 1.5)])
            ref = [complex(r) for r in cardano(*a)]
            poly = [complex(r) for r in mpmath.polyroots([1, *a], maxsteps=200, extraprec=100)]
        ref, poly = np.array(ref), np.array(poly)
        # the closed form and mpmath's polynomial roots are the same set (50-digit check)
        assert np.abs(ref[:, None] - poly[None, :]).min(axis=1).max() <= 1e-30 * (1 + abs(ref).max())
        # a root's forward error is its condition number times the float coefficients'
        # rounding (eps); well-separated roots here: 1e-12 relative, the brief's tolerance,
        # with the conditioning allowance only for nearly double roots
        af = np.array([1.0, *[float(x) for x in a]])
        for r in ref:
            d = np.abs(ours - r).min()
            cond = sum(abs(af[3 - j]) * abs(r) ** j for j in range(4)) / max(
                abs(3 * r**2 + 2 * af[1] * r + af[2]), 1e-300)
            tol = 1e-12 * abs(r) + 20 * EPS * cond
            worst = max(worst, d / max(abs(r), 1e-300))
            assert d <= tol, (k, nu, z, beta, c, conv, r, ours, d, tol)
    assert worst < 1e-12


def test_roots_agree_with_numpy_roots_of_the_expanded_determinant():
    for k, nu, z, beta, c, conv in GRID[::7]:
        omega = 1.3
        coeffs = SS.dispersion_coefficients(k, omega=omega, nu=nu, zeta_over_nu=z, beta=beta,
                                            c=c, convention=conv)
        ref = np.roots(coeffs)
        ours = SS.growth_rates(k, omega=omega, nu=nu, zeta_over_nu=z, beta=beta, c=c,
                               convention=conv)
        # numpy.roots is backward stable: absolute errors ~ eps |largest root|
        d = np.abs(ours[:, None] - ref[None, :]).min(axis=1)
        assert np.all(d <= 1e-12 * np.abs(ref).max()), (k, nu, z, beta, c, conv, ours, ref)


def test_roots_are_the_eigenvalues_of_the_linearised_operator():
    k = np.array([0.3, 3.0, 30.0, 300.0])
    kw = dict(omega=1.1, nu=3e-3, zeta_over_nu=0.5, beta=0.7, c=0.05)
    ours = SS.growth_rates(k, **kw)
    ev = SS.operator_eigenvalues(k, **kw)
    for i in range(k.size):
        d = np.abs(ours[i][:, None] - ev[i][None, :]).min(axis=1)
        # eigenvalues of the non-normal 3x3 A: backward stable, so ~ eps ||A||
        assert np.all(d <= 1e-11 * np.abs(ev[i]).max()), (k[i], ours[i], ev[i])


@settings(max_examples=60, deadline=None)
@given(logk=st.floats(-2, 3), lognu=st.floats(-6, -1), z=st.floats(0, 3),
       beta=st.floats(-1.5, 2), c=st.floats(0, 0.2), lam=st.floats(0.1, 10))
def test_rates_scale_with_omega(logk, lognu, z, beta, c, lam):
    # s(k; lam Omega, lam nu, lam c) = lam s(k; Omega, nu, c): the sheet has one time unit
    kw = dict(zeta_over_nu=z, beta=beta)
    s1 = SS.growth_rates(10**logk, omega=1.0, nu=10**lognu, c=c, **kw)
    s2 = SS.growth_rates(10**logk, omega=lam, nu=lam * 10**lognu, c=lam * c, **kw)
    assert np.allclose(s2, lam * s1, rtol=1e-9, atol=1e-12 * lam * np.abs(s1).max())


@settings(max_examples=60, deadline=None)
@given(logk=st.floats(-2, 3), lognu=st.floats(-6, -1), z=st.floats(0, 3),
       beta=st.floats(-1.5, 2), c=st.floats(0, 0.2))
def test_root_order_pairs_and_real_secular_root(logk, lognu, z, beta, c):
    s = SS.growth_rates(10**logk, omega=1.0, nu=10**lognu, zeta_over_nu=z, beta=beta, c=c)
    assert s[2].imag == 0
    if s[0].imag != 0:
        assert s[0].imag > 0 and s[1] == np.conj(s[0])
    else:
        assert s[1].imag == 0 and abs(s[2]) <= min(abs(s[0]), abs(s[1]))


def test_inviscid_limit():
    k = np.array([0.0, 1.0, 10.0, 100.0])
    for c, q in [(0.0, 1.5), (0.05, 1.5), (0.1, 1.0)]:
        s = SS.growth_rates(k, omega=1.3, nu=0.0, zeta_over_nu=2.0, c=c, q=q)
        w0 = np.sqrt(2 * (2 - q) * 1.3**2 + c**2 * k**2)
        # exact zeros of s (s^2 + w0^2): only rounding of w0^2 (relative eps)
        assert np.allclose(s[:, 0], 1j * w0, rtol=4 * EPS, atol=0)
        assert np.allclose(s[:, 1], -1j * w0, rtol=4 * EPS, atol=0)
        assert np.all(s[:, 2] == 0)


# ------------------------------------------------------------------ small nu

@pytest.mark.parametrize("z,beta,c,conv", [(2.0, 0.0, 0.0, "2d"), (0.0, 0.0, 0.0, "2d"),
                                           (0.0, 1.0, 0.05, "3d"), (1.0, -0.5, 0.05, "2d")])
def test_small_nu_expansion_is_first_order(z, beta, c, conv):
    kw = dict(omega=kepler_frequency(ANNULUS.r1), zeta_over_nu=z, beta=beta, c=c,
              convention=conv)
    k = 30.0
    nus = 1e-4 * 2.0 ** -np.arange(6)
    exact = SS.growth_rates(k, nu=nus, **kw)
    err = exact - SS.small_nu_rates(k, nu=nus, **kw)
    # D(-s; -nu) = -D(s; nu) (test_parity_in_nu), so Re s is odd in nu and Im s even: the
    # first order leaves an O(nu^2) frequency shift and an O(nu^3) error in the rates.
    # Halving nu divides them by 4 and 8 (ratios tend to 4, 8; at nu k^2 / Omega ~ 0.06 ...
    # 0.002 the next order moves them by well under 1 %).  A part the first order gives
    # exactly (zeta = 2 nu, beta = 0, c = 0: all the rates, test_sph_stress_factorises_the_cubic)
    # shows rounding only.
    floor = 8 * EPS * np.abs(exact).max(axis=1, keepdims=True)
    orders = []
    for part, want in ((np.abs(err.real), 8), (np.abs(err.imag[:, :2]), 4)):
        live = ~np.all(part <= floor, axis=0)
        ratio = part[:-1, live] / part[1:, live]
        assert np.all(np.abs(ratio[-3:] - want) < 0.1 * want / 4), (want, ratio)
        orders.append(np.count_nonzero(live))
    exact_rates = c == 0 and z == 2.0 and beta == 0.0
    assert orders == ([0, 2] if exact_rates else [3, 2]), orders


def test_parity_in_nu():
    D = SS.dispersion_relation_symbolic()
    assert sp.expand(D.subs({S.s: -S.s, S.nu: -S.nu}, simultaneous=True) + D) == 0


def test_sph_stress_factorises_the_cubic():
    # zeta = 2 nu, beta = 0, c = 0, Keplerian: D = (s + 3 nu k^2)(s^2 + nu k^2 s + Omega^2),
    # so the secular -3 nu k^2 holds at every k, the epicyclic damping nu k^2 / 2 while
    # nu k^2 < 2 Omega (here nu k^2 / Omega <= 0.9)
    D = SS.dispersion_relation_symbolic().subs(KEPLER | {S.zeta_over_nu: 2, S.beta: 0})
    x = S.nu * S.k**2
    assert sp.expand(D - (S.s + 3 * x) * (S.s**2 + x * S.s + S.Omega**2)) == 0
    s = SS.growth_rates(np.array([1.0, 30.0, 60.0]), omega=1.0, nu=2.5e-4)
    assert np.allclose(s[:, 0].real, -2.5e-4 * np.array([1.0, 30.0, 60.0]) ** 2 / 2, rtol=1e-12)


@pytest.mark.parametrize("conv,z", [("2d", 2.0), ("2d", 0.0), ("3d", 0.0), ("3d", 5 / 3)])
def test_epicyclic_growth_changes_sign_at_the_critical_beta(conv, z):
    from scipy.optimize import brentq

    beta_c = float(SS.critical_beta_symbolic(conv).subs(S.zeta_over_nu, z))
    omega, k = 1.0, 1.0

    def growth(beta, nu):
        return SS.growth_rates(k, omega=omega, nu=nu, zeta_over_nu=z, beta=beta,
                               convention=conv)[0].real

    nu = 1e-3                                      # nu k^2 / Omega = 1e-3
    assert growth(beta_c - 0.05, nu) < 0 < growth(beta_c + 0.05, nu)
    # the exact critical beta tends to the first-order one as nu -> 0; Re s is odd in nu
    # (test_parity_in_nu), so the shift is O(nu^2): halving nu quarters it
    shifts = [brentq(growth, beta_c - 0.5, beta_c + 0.5, args=(n,), xtol=1e-14) - beta_c
              for n in (1e-2, 5e-3, 2.5e-3)]
    assert abs(shifts[-1]) < 1e-2
    assert np.allclose(shifts[0] / shifts[1], 4, rtol=0.02) and np.allclose(
        shifts[1] / shifts[2], 4, rtol=0.02), shifts


@pytest.mark.parametrize("beta", [0.0, 1.0])
def test_epicyclic_growth_changes_sign_at_the_critical_zeta(beta):
    # first order: zeta_c = nu (1 + 3 beta) (2d); at nu k^2 / Omega = 1e-3 the exact roots
    # shift it by O(1e-6) (Re s odd in nu), far inside +-2 %
    zc = 1 + 3 * beta
    assert float(sp.solve(SS.epicyclic_growth_symbolic().subs(KEPLER | {S.beta: beta}),
                          S.zeta_over_nu)[0]) == pytest.approx(zc, rel=1e-15)
    s = SS.growth_rates(1.0, omega=1.0, nu=1e-3, zeta_over_nu=np.array([0.98, 1.02]) * zc,
                        beta=beta)
    assert s[0, 0].real > 0 > s[1, 0].real


def test_sph_stress_is_stable_and_navier_stokes_overstable():
    kw = dict(omega=1.0, nu=1e-4, beta=0.0)
    k = np.geomspace(1, 300, 50)
    sph = SS.growth_rates(k, zeta_over_nu=2.0, **kw)            # the SPH pair operator
    ns2 = SS.growth_rates(k, zeta_over_nu=0.0, **kw)            # zero bulk, 2D convention
    ns3 = SS.growth_rates(k, zeta_over_nu=0.0, convention="3d", **kw)
    assert np.all(sph.real.max(axis=1) < 0)
    # overstable up to nu k^2 / Omega ~ 0.7 (2D, zeta = 0) and ~ 0.45 (3D, zeta = 0)
    long = 1e-4 * k**2 < 0.4
    assert np.all(ns2[long, 0].real > 0) and np.all(ns3[long, 0].real > 0)
    assert ns3[~long, 0].real.min() < 0
    small = k[k < 10]          # nu k^2 / Omega < 0.01: first order, nu k^2 / 2 and nu k^2 / 3
    assert np.allclose(ns2[:len(small), 0].real, 1e-4 * small**2 / 2, rtol=0.05)
    assert np.allclose(ns3[:len(small), 0].real, 1e-4 * small**2 / 3, rtol=0.05)


# ------------------------------------------------------------------ fastest growth

def test_fastest_growth_is_the_maximum_over_a_dense_grid():
    kw = dict(omega=1.2, nu=2e-4, zeta_over_nu=0.0, beta=0.0)
    f = SS.fastest_growth(**kw)
    k = np.geomspace(f.k / 3, f.k * 3, 20001)
    brute = SS.growth_rates(k, **kw).real.max(axis=1)
    assert f.grows and not f.at_edge and f.branch == 0
    # the grid's own resolution (dk/k ~ 1e-4) bounds how close it gets to the maximum
    assert f.rate >= brute.max() - 1e-12 and f.rate <= brute.max() * (1 + 1e-7)
    assert abs(math.log(f.k / k[np.argmax(brute)])) < 1e-3


@pytest.mark.parametrize("z", [0.0, 1.0])
def test_pressureless_fastest_growth_scales_with_omega_at_nu_k2_fixed(z):
    # c = 0: s / Omega is a function of nu k^2 / Omega alone
    a = SS.fastest_growth(omega=1.0, nu=1e-4, zeta_over_nu=z)
    b = SS.fastest_growth(omega=3.0, nu=1e-6, zeta_over_nu=z)
    assert np.isclose(b.rate / 3.0, a.rate, rtol=1e-8)
    assert np.isclose(b.k**2 * 1e-6 / 3.0, a.k**2 * 1e-4, rtol=1e-4)


def test_stable_sheet_reports_no_growth_at_the_edge():
    f = SS.fastest_growth(omega=1.0, nu=1e-4, zeta_over_nu=2.0)
    assert not f.grows and f.at_edge and f.rate < 0 and f.k == pytest.approx(f.k_range[0])


# ------------------------------------------------------------------ annulus

def test_annulus_local_growth_at_the_longest_wavelength_that_fits():
    g = SS.annulus_local_growth(zeta_over_nu=0.0)
    assert g.width == pytest.approx(ANNULUS.r2 - ANNULUS.r1)
    assert g.k_fit == pytest.approx(math.pi / g.width)
    s = SS.growth_rates(g.k_fit, omega=kepler_frequency(ANNULUS.r1), nu=ANNULUS.nu,
                        zeta_over_nu=0.0)
    assert np.array_equal(g.rates, s) and g.rate_fit == s.real.max()
    assert g.efolds_fit == pytest.approx(g.rate_fit * rotation_period(ANNULUS.r1))
    assert g.fastest.k >= g.k_fit and g.fastest.rate >= g.rate_fit
    d = g.as_dict()
    import json

    assert json.loads(json.dumps(d)) == d and d["rates"][0] == [s[0].real, s[0].imag]


def test_annulus_local_growth_keeps_the_reynolds_symmetry():
    # (K^2 gm, K nu) at t equals (gm, nu) at t / K: pressureless e-folds per period agree
    a = SS.annulus_local_growth(zeta_over_nu=0.0, gm=1.0, nu=2.5e-4)
    b = SS.annulus_local_growth(zeta_over_nu=0.0, gm=9.0, nu=7.5e-4)
    assert b.efolds_fit == pytest.approx(a.efolds_fit, rel=1e-12)


# ------------------------------------------------------------------ bad input

@pytest.mark.parametrize("kwargs,name", [
    (dict(k=-1.0), "k"), (dict(k=np.nan), "k"), (dict(omega=0.0), "omega"),
    (dict(nu=-1e-3), "nu"), (dict(nu=np.inf), "nu"), (dict(zeta_over_nu=-1.0), "zeta_over_nu"),
    (dict(beta=np.nan), "beta"), (dict(c=-0.1), "c"), (dict(q=2.0), "q"),
    (dict(convention="4d"), "convention"), (dict(k=[1.0, 2.0], nu=[1e-3, 2e-3, 3e-3]), "broadcast"),
])
@pytest.mark.parametrize("func", [SS.growth_rates, SS.dispersion_coefficients,
                                  SS.small_nu_rates, SS.operator_eigenvalues])
def test_bad_input_names_the_argument(func, kwargs, name):
    args = dict(k=1.0, omega=1.0, nu=1e-3) | kwargs
    k = args.pop("k")
    with pytest.raises(ValueError, match=name):
        func(k, **args)


@pytest.mark.parametrize("kwargs,name", [(dict(nu=0.0), "nu"), (dict(k_range=(1.0, 0.5)), "k_range"),
                                         (dict(k_range=(0.0, 1.0)), "k_range"),
                                         (dict(k_range=5.0), "k_range"),
                                         (dict(k_range=(1.0, np.nan)), "k_range"),
                                         (dict(convention="2D"), "convention"),
                                         (dict(points=3), "points"), (dict(omega=-1.0), "omega")])
def test_fastest_growth_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        SS.fastest_growth(**(dict(omega=1.0, nu=1e-3) | kwargs))


@pytest.mark.parametrize("kwargs,name", [(dict(width=0.0), "width"), (dict(radius=-1.0), "radius"),
                                         (dict(gm=0.0), "gm"), (dict(nu=np.nan), "nu")])
def test_annulus_local_growth_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        SS.annulus_local_growth(**kwargs)


# ------------------------------------------------------------------ an independent method

def _sheet_rhs(k, omega, nu0, z, beta, c, q, lam, n):
    """The axisymmetric sheet's full (nonlinear) equations on a periodic grid of n points over
    one wavelength, written by hand in flux form (Sigma, u_x, w = v_y + q Omega x), with
    Fourier derivatives: independent of the SymPy linearisation.  State (..., 3, n)."""
    kk = k * np.fft.fftfreq(n, d=1.0 / n)

    def dx(f):
        return np.fft.ifft(1j * kk * np.fft.fft(f, axis=-1), axis=-1).real

    def rhs(state):
        sigma, u, w = state[..., 0, :], state[..., 1, :], state[..., 2, :]
        nu = nu0 * sigma**beta                                  # Sigma_0 = 1
        zeta = z * nu
        txx = sigma * (nu * (2 - lam) + zeta) * dx(u)           # Sigma nu (2 u_x - lam u_x) + ...
        txy = sigma * nu * (dx(w) - q * omega)                  # Sigma nu d v_y / dx
        ds = -dx(sigma * u)
        du = -u * dx(u) + 2 * omega * w - c**2 * dx(sigma) / sigma + dx(txx) / sigma
        dw = -u * dx(w) - (2 - q) * omega * u + dx(txy) / sigma
        return np.stack([ds, du, dw], axis=-2)

    return rhs


def _propagator_rates(k, omega, nu, z, beta, c, q, lam, T=1.0, steps=500, n=8, amp=1e-5):
    """s from the eigenvalues of the k-component propagator over T (three runs at once: a
    perturbation amp cos(k x) of one field each)."""
    rhs = _sheet_rhs(k, omega, nu, z, beta, c, q, lam, n)
    x = np.arange(n) / n * 2 * np.pi / k
    background = np.zeros((3, 3, n))
    background[:, 0, :] = 1.0
    y = background + amp * np.eye(3)[:, :, None] * np.cos(k * x)
    dt = T / steps
    for _ in range(steps):                                       # classical RK4
        k1 = rhs(y)
        k2 = rhs(y + dt / 2 * k1)
        k3 = rhs(y + dt / 2 * k2)
        k4 = rhs(y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    P = (2 * np.fft.fft(y - background, axis=-1)[..., 1] / n / amp).T   # P[:, j]: run j
    return np.log(np.linalg.eigvals(P)) / T


@pytest.mark.parametrize("convention,lam", [("2d", 1.0), ("3d", 2 / 3)])
@pytest.mark.parametrize("params", [dict(k=1.0, omega=1.0, nu=0.2, z=0.5, beta=0.7, c=0.3, q=1.5),
                                    dict(k=2.0, omega=1.3, nu=0.05, z=2.0, beta=-0.5, c=0.0, q=1.5),
                                    dict(k=1.5, omega=0.8, nu=0.1, z=0.0, beta=1.0, c=0.1, q=1.0)])
def test_roots_match_the_full_equations_integrated_in_time(params, convention, lam):
    p = dict(params)
    ours = SS.growth_rates(p["k"], omega=p["omega"], nu=p["nu"], zeta_over_nu=p["z"],
                           beta=p["beta"], c=p["c"], q=p["q"], convention=convention)
    got = _propagator_rates(p["k"], p["omega"], p["nu"], p["z"], p["beta"], p["c"], p["q"], lam)
    # the k component is odd in the amplitude, so the nonlinear feedback is ~ amp^2 = 1e-10
    # relative; rounding of the O(1) background ~ 1e-16 / amp per step over 500 steps
    # ~ 2e-10; RK4 at |s| dt ~ 2e-3 ~ 1e-11: 2e-9 absolute on rates of order 0.1-1
    d = np.abs(ours[:, None] - got[None, :]).min(axis=1)
    assert np.all(d <= 2e-9), (p, convention, ours, got, d)
