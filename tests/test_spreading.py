"""Tests of ringtheory.spreading: eq. (1), Pringle's v_r, the
Green's-function solution, the small-t form (2) and their failure maps."""
import math
import warnings

import mpmath as mp
import numpy as np
import pytest
import scipy.integrate as si
import scipy.special as sc

from ringtheory import spreading as sp_mod
from ringtheory import surface_density, surface_density_small_t
from ringtheory.spreading import initial_radial_velocity, initial_surface_density

# the paper's figure-1 annulus
FIG1 = dict(r0=0.85, l=0.025, r1=0.80, r2=0.90)
NU = 2.5e-4


# ---------------------------------------------------------------- eq. (1)
def test_initial_surface_density_eq1_peak_and_window():
    r = np.linspace(0.0, 1.2, 1201)
    got = initial_surface_density(r, **FIG1)
    inside = (r > 0.8) & (r < 0.9)
    # independent evaluation with math.exp, point by point
    want = np.array([math.exp(-((x - 0.85) / 0.025) ** 2) if a else 0.0
                     for x, a in zip(r, inside)])
    # libm and NumPy exp may differ in the last ulp
    np.testing.assert_allclose(got, want, rtol=4e-16, atol=0)
    np.testing.assert_array_equal(got == 0, ~inside)
    assert initial_surface_density(0.85, **FIG1) == 1.0
    # the edges belong to "elsewhere" in (1)
    assert initial_surface_density(0.8, **FIG1) == 0.0
    assert initial_surface_density(0.9, **FIG1) == 0.0


def test_initial_surface_density_keeps_shape():
    r = np.full((3, 4, 2), 0.84)
    assert initial_surface_density(r, **FIG1).shape == (3, 4, 2)


# ---------------------------------------------------------------- Pringle v_r
def test_pringle_vr_matches_finite_difference_of_definition():
    # v_r = -3/(Sigma R^1/2) d/dR [nu Sigma R^1/2] by a 4th-order central
    # difference of the definition itself (not the closed form); step 1e-4 l
    # gives truncation ~ (h/l)^4 ~ 1e-16 and rounding ~ eps/h*l ~ 1e-11 relative
    r = np.linspace(0.801, 0.899, 50)
    h = 1e-4 * FIG1["l"]

    def F(x):
        return NU * np.exp(-((x - 0.85) / 0.025) ** 2) * np.sqrt(x)

    dF = (-F(r + 2 * h) + 8 * F(r + h) - 8 * F(r - h) + F(r - 2 * h)) / (12 * h)
    want = -3 * dF / (np.exp(-((r - 0.85) / 0.025) ** 2) * np.sqrt(r))
    got = initial_radial_velocity(r, nu=NU, r0=0.85, l=0.025)
    np.testing.assert_allclose(got, want, rtol=1e-8, atol=1e-14)


def test_pringle_vr_closed_form_is_symbolically_the_definition():
    import sympy as sp

    s = sp_mod.symbols()
    r, nu, r0, l = s["r"], s["nu"], s["r0"], s["l"]
    expected = -3 * nu * (1 / (2 * r) - 2 * (r - r0) / l**2)
    assert sp.simplify(sp_mod.radial_velocity_expression() - expected) == 0


def test_pringle_vr_shape_and_scalar():
    assert np.shape(initial_radial_velocity(0.85, nu=NU, r0=0.85, l=0.025)) == ()
    assert initial_radial_velocity(np.ones((2, 3)), nu=NU, r0=0.85, l=0.025).shape == (2, 3)


# ---------------------------------------------------------------- helpers

PARAMS = {
    "fig1": dict(nu=2.5e-4, r0=0.85, l=0.025, r1=0.80, r2=0.90),
    "wide_from_0": dict(nu=1e-3, r0=1.0, l=0.5, r1=0.0, r2=3.0),
    "broad_window": dict(nu=0.01, r0=0.3, l=0.1, r1=0.05, r2=2.0),
    "edge_cut": dict(nu=1e-5, r0=2.0, l=1e-3, r1=1.999, r2=2.5),
}


def _points(P, widths=(1e-4, 1e-2, 0.3, 3.0, 300.0)):
    """(r, t) pairs covering kernel widths sqrt(12 nu t) = 1e-4 l .. 300 l,
    interior, edges, tails and r -> 0, for parameter set P."""
    out = []
    for frac_s in widths:
        s = frac_s * P["l"]
        t = s * s / (12 * P["nu"])
        for r in (P["r0"], P["r1"], P["r2"], P["r2"] + 5 * s, max(P["r1"] - 20 * s, 0.0),
                  0.0):
            out.append((float(r), t))
    return out


def _mp_value(r, t, P, dps):
    return sp_mod._sigma_mpmath_point(r, t, P["nu"], P["r0"], P["l"], P["r1"], P["r2"], dps)


# ---------------------------------------------------------------- fast vs mpmath
def _check_fast_against_mpmath(P, pts, dps):
    fast = surface_density(np.array([p[0] for p in pts]), np.array([p[1] for p in pts]), **P)
    checked = 0
    for (r, t), f in zip(pts, fast):
        ref, info = _mp_value(r, t, P, dps)
        if ref > mp.mpf("1e-300"):
            rel = float(abs(mp.mpf(f) - ref) / ref)
            assert rel <= 1e-12, f"r={r}, t={t}: fast={f!r}, mpmath={mp.nstr(ref, 20)}, rel={rel:.3g}"
            checked += 1
        else:
            assert 0.0 <= f <= 1e-290, f"r={r}, t={t}: fast={f!r} but true value {mp.nstr(ref, 5)}"
    assert checked >= len(pts) // 3


# the bar: relative error <= 1e-12 wherever the true value is > 1e-300
# (measured worst ~5e-15; scipy's ive alone is good to ~3e-14); below 1e-300
# the fast path may return 0 or a subnormal, never more.  The reference has
# dps - 5 >= 11 validated digits beyond what 1e-12 needs.
@pytest.mark.parametrize("name", list(PARAMS))
def test_fast_path_within_1e12_of_mpmath(name):
    P = PARAMS[name]
    _check_fast_against_mpmath(P, _points(P, widths=(1e-4, 0.3, 30.0)), 16)


@pytest.mark.parametrize("r0,l", [(1.0, 0.5), (0.1, 0.05)])
def test_fast_path_within_1e12_of_mpmath_near_r_zero(r0, l):
    # window reaching r' = 0: where the fast path switches to u = sqrt(r')
    # (regression: a r'^(1/4) map squeezed the Gaussian, 4e-11 errors at
    # r = 3 sqrt(12 nu t))
    P = dict(nu=1e-3, r0=r0, l=l, r1=0.0, r2=3 * r0)
    pts = [(k * frac * l, (frac * l) ** 2 / (12 * P["nu"]))
           for frac in (0.1, 1.0) for k in (0.0, 1.0, 3.0, 6.0)]
    _check_fast_against_mpmath(P, pts, 16)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("name", list(PARAMS))
def test_fast_path_within_1e12_of_mpmath_sweep(name, seed):
    P = PARAMS[name]
    rng = np.random.default_rng(seed)
    widths = tuple(10 ** rng.uniform(-5, 3, size=6))
    pts = _points(P, widths) + [
        (float(rng.uniform(0, 2 * P["r2"])), float(w * w * P["l"] ** 2 / (12 * P["nu"])))
        for w in widths]
    _check_fast_against_mpmath(P, pts, 20)


def test_fast_path_at_t0_is_sigma0_exactly():
    P = PARAMS["fig1"]
    r = np.linspace(0.0, 1.0, 301)
    prof = {k: P[k] for k in ("r0", "l", "r1", "r2")}
    np.testing.assert_array_equal(surface_density(r, 0.0, **P), initial_surface_density(r, **prof))
    assert surface_density(0.85, 0.0, method="mpmath", dps=15, **P) == 1


def test_fast_path_broadcasts():
    P = PARAMS["fig1"]
    got = surface_density(np.linspace(0.8, 0.9, 4), np.array([[0.0], [1.0], [10.0]]), **P)
    assert got.shape == (3, 4)
    assert np.shape(surface_density(0.85, 1.0, **P)) == ()
    # each entry equals the scalar evaluation (to a few ulp: the Bessel
    # interpolation is a BLAS product whose blocking depends on the batch)
    for i, t in enumerate((0.0, 1.0, 10.0)):
        for j, r in enumerate(np.linspace(0.8, 0.9, 4)):
            assert abs(got[i, j] - surface_density(r, t, **P)) <= 5e-15 * got[i, j]


def test_fast_path_overflow_safe_everywhere():
    # no inf, no nan, no floating-point warning for any t > 0, even where the
    # printed integrand's iv(1/4, x) and exp(-(r^2+r'^2)/12 nu t) are inf and 0
    r = np.concatenate([[0.0, 1e-300, 0.8, 0.9], np.geomspace(1e-5, 1e300, 25)])
    t = np.concatenate([[5e-324, 1e-300], np.geomspace(1e-200, 1.7e308, 30)])
    extreme = [dict(nu=1.0, r0=1e3, l=1e-5, r1=0.0, r2=1e4),
               dict(nu=1e-10, r0=0.0, l=10.0, r1=0.0, r2=1e-3),
               dict(nu=1e-3, r0=1e200, l=1e100, r1=0.0, r2=1e300)]
    for P in list(PARAMS.values()) + extreme:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            got = surface_density(r[:, None], t[None, :], **P)
        assert np.all(np.isfinite(got)) and np.all(got >= 0)


# ---------------------------------------------------------------- mpmath path
@pytest.mark.parametrize("r,t", [(0.85, 1e-3), (0.95, 1e-3), (0.5, 1e-3), (0.0, 0.1),
                                 (0.75, 10.0), (0.0, 1e3), (0.2, 1e5)])
def test_mpmath_path_has_dps_minus_5_digits(r, t):
    # reference: the same integral at 40 digits (independent node sets and
    # break points since the support and guard scale with dps)
    P = PARAMS["fig1"]
    lo, info = _mp_value(r, t, P, 20)
    with mp.workdps(45):
        hi, _ = _mp_value(r, t, P, 40)
        rel = abs(lo - hi) / hi
    assert rel < mp.mpf(10) ** -15, f"r={r}, t={t}: {mp.nstr(lo, 20)} vs {mp.nstr(hi, 25)}"
    assert info["rel_diff"] <= mp.mpf(10) ** -18


def test_mpmath_path_reaches_far_below_float_range():
    P = PARAMS["fig1"]
    v = surface_density(0.5, 1e-3, method="mpmath", dps=15, **P)
    assert isinstance(v, mp.mpf)
    assert v < mp.mpf("1e-3000") and v > 0
    # independent leading-order check: far outside the window the value is
    # dominated by the edge r1; log Sigma ~ -(r1 - r)^2/(12 nu t) to O(log)
    s2 = 12 * P["nu"] * 1e-3
    lead = -((0.8 - 0.5) ** 2) / s2
    assert abs(float(mp.log(v)) - lead) < 20, (float(mp.log(v)), lead)


def test_mpmath_returns_object_array_for_arrays():
    P = PARAMS["fig1"]
    got = surface_density(np.array([0.84, 0.86]), 1.0, method="mpmath", dps=15, **P)
    assert got.shape == (2,) and got.dtype == object and all(isinstance(v, mp.mpf) for v in got)


def test_one_quadratures_own_error_estimate_is_not_to_be_trusted():
    """Two ways mpmath.quad's self-reported error lies, which is why the
    mpmath path scales the integrand and cross-validates two schemes."""
    P = PARAMS["fig1"]
    r, t = 0.95, 1e-3
    truth, _ = _mp_value(r, t, P, 30)               # ~ 2.1e-366, validated
    with mp.workdps(45):
        f = sp_mod._mp_integrand(*(mp.mpf(v) for v in (r, t, P["nu"], P["r0"], P["l"])))
        # (a) far tail: the tolerance is absolute, so an integrand of size
        # 1e-366 "converges" after a handful of nodes
        val, est = mp.quad(f, [P["r1"], P["r2"]], method="gauss-legendre", error=True)
        actual = abs(val - truth)
        assert est < mp.mpf(10) ** -300                # it reports success ...
        assert actual > 10 * est                        # ... yet is wrong by more
        assert actual / truth > 0.1                     # by tens of percent
        # (b) narrow kernel inside the window, no break points: every level of
        # tanh-sinh misses the peak, so successive levels agree and the
        # estimate is tiny while the value is far off
        r_in, t_in = 0.8437, 1e-7
        truth_in, _ = _mp_value(r_in, t_in, P, 30)
        f = sp_mod._mp_integrand(*(mp.mpf(v) for v in (r_in, t_in, P["nu"], P["r0"], P["l"])))
        val, est = mp.quad(f, [P["r1"], P["r2"]], method="tanh-sinh", error=True)
        assert abs(val - truth_in) > 1e3 * est
        assert abs(val - truth_in) / truth_in > 0.5


# ---------------------------------------------------------------- physics
def _radial_integral(P, t, weight_power, n_panels=400, nodes=16):
    """Int_0^R 2 pi r^p Sigma(r, t) dr by composite Gauss-Legendre in
    u = sqrt(r) (r^p dr = 2 u^(2p+1) du is smooth at 0), R far beyond the
    spread, with the fast path as integrand."""
    s = math.sqrt(12 * P["nu"] * max(t, 1e-300))
    R = P["r2"] + 40 * P["l"] + 12 * s
    x, w = np.polynomial.legendre.leggauss(nodes)
    edges = np.linspace(0.0, math.sqrt(R), n_panels + 1)
    h = np.diff(edges)
    u = ((x[None, :] + 1) / 2 * h[:, None] + edges[:-1, None]).ravel()
    wu = (w[None, :] / 2 * h[:, None]).ravel()
    sig = surface_density(u * u, t, **P)
    return float(np.sum(wu * 2 * np.pi * 2 * u ** (2 * weight_power + 1) * sig))


def _initial_integral(P, weight_power):
    # independent reference: scipy quad of the Gaussian over the window
    f = lambda r: 2 * np.pi * r ** weight_power * math.exp(-((r - P["r0"]) / P["l"]) ** 2)
    return si.quad(f, P["r1"], P["r2"], epsabs=0, epsrel=1e-13, limit=200,
                   points=[P["r0"]] if P["r1"] < P["r0"] < P["r2"] else None)[0]


@pytest.mark.parametrize("name", ["fig1", "wide_from_0", "broad_window"])
@pytest.mark.parametrize("t_over_visc", [1e-3, 0.1, 1.0, 10.0])
def test_angular_momentum_is_conserved(name, t_over_visc):
    # J = Int 2 pi r^(3/2) Sigma dr (G M = 1); zero torque at r = 0 and none
    # at infinity, so J is constant while mass drains inward.  Tolerance
    # 1e-10: the r-quadrature of the smooth Sigma is good to ~1e-13 and the
    # fast path to 1e-12 pointwise.
    P = PARAMS[name]
    t = t_over_visc * P["r0"] ** 2 / P["nu"]
    J0 = _initial_integral(P, 1.5)
    J = _radial_integral(P, t, 1.5)
    assert abs(J / J0 - 1) < 1e-10, (name, t, J, J0)


def test_mass_drains_through_r0_only_once_the_spread_reaches_it():
    # dM/dt = -3 pi nu Sigma(0, t): the mass flux 6 pi nu (r dSigma/dr + Sigma/2) at r = 0.
    P = PARAMS["fig1"]
    M0 = _initial_integral(P, 1.0)

    def drained(t):
        # 3 pi nu Int_0^t Sigma(0, t') dt' by GL in log t' (integrand -> 0 fast)
        x, w = np.polynomial.legendre.leggauss(200)
        lt = np.log(1e-12) + (np.log(t) - np.log(1e-12)) * (x + 1) / 2
        jac = (np.log(t) - np.log(1e-12)) / 2
        tt = np.exp(lt)
        return 3 * np.pi * P["nu"] * float(np.sum(w * jac * tt * surface_density(0.0, tt, **P)))

    # before the spread reaches r = 0 (sqrt(12 nu t) << r1) nothing is lost
    t_early = 1.0
    assert surface_density(0.0, t_early, **P) < 1e-80
    assert drained(t_early) < 1e-80 * M0
    assert abs(_radial_integral(P, t_early, 1.0) / M0 - 1) < 1e-12
    # later the loss is large and equals the integrated inner flux
    for t in (1e3, 3e3, 1e4):
        M = _radial_integral(P, t, 1.0)
        loss = M0 - M
        assert loss > 1e-3 * M0
        assert abs(drained(t) / loss - 1) < 1e-6, (t, drained(t), loss)


def test_sigma_tends_to_sigma0_linearly_in_t():
    P = PARAMS["fig1"]
    prof = {k: P[k] for k in ("r0", "l", "r1", "r2")}
    r = np.linspace(0.81, 0.89, 17)
    s0 = initial_surface_density(r, **prof)
    dev = [np.max(np.abs(surface_density(r, t, **P) - s0)) for t in (1e-3, 1e-4, 1e-5)]
    # O(t): each decade in t gives a decade in the deviation (to 5%)
    assert 9.5 < dev[0] / dev[1] < 10.5 and 9.5 < dev[1] / dev[2] < 10.5, dev
    assert dev[2] < 1e-4
    # on an edge the limit is half the one-sided value (the kernel is a
    # Gaussian of width sqrt(12 nu t) cut in half)
    edge = surface_density(0.8, 1e-10, **P)
    assert abs(edge / (0.5 * math.exp(-4.0)) - 1) < 1e-3


def test_sigma_stays_positive():
    rng = np.random.default_rng(7)
    for _ in range(20):
        l = 10 ** rng.uniform(-3, 0)
        r1 = rng.uniform(0, 2)
        r2 = r1 + 10 ** rng.uniform(-3, 0.5)
        r0 = rng.uniform(r1, r2)
        nu = 10 ** rng.uniform(-6, -1)
        P = dict(nu=nu, r0=r0, l=l, r1=r1, r2=r2)
        s = l * 10 ** rng.uniform(-3, 2, size=50)
        t = s * s / (12 * nu)
        # points within a few widths of the peak (true value > ~1e-10):
        # strictly positive, whatever the kernel width
        r = np.clip(r0 + np.minimum(s, l) * rng.uniform(-3, 3, size=50), 0, None)
        got = surface_density(r, t, **P)
        assert np.all(got > 0), P
        # anywhere: non-negative
        far = surface_density(rng.uniform(0, 10, size=50), t, **P)
        assert np.all(far >= 0)


# ---------------------------------------------------------------- eq. (2)
def test_small_t_prefactor_root_covers_12_nu_t():
    import sympy as sp

    s = sp_mod.symbols()
    r, rp, t, nu = s["r"], s["rp"], s["t"], s["nu"]
    pre, expr = sp_mod.small_t_kernel_expression()
    assert not pre.has(sp.exp) and not pre.has(sp.besseli)
    settled = rp ** sp.Rational(3, 4) / (r ** sp.Rational(3, 4) * sp.sqrt(sp.pi) * sp.sqrt(12 * nu * t))
    literal = rp ** sp.Rational(3, 4) / (r ** sp.Rational(3, 4) * sp.sqrt(sp.pi) * 12 * nu * t)
    assert sp.simplify(pre - settled) == 0
    assert sp.simplify(pre - literal) != 0          # the printed reading is wrong


def test_bessel_asymptotic_next_order_is_plus_3_over_32x():
    # the small-t error estimate below rests on I_{1/4}(x) e^{-x} sqrt(2 pi x)
    # = 1 + 3/(32 x) + O(x^-2) (DLMF 10.40.1); checked against mpmath here
    # because SymPy 1.x's besseli(1/4, x).series(x, oo) prints -3/(32 x).
    with mp.workdps(30):
        for x in (1e3, 1e4):
            x = mp.mpf(x)
            c1 = (mp.besseli(mp.mpf(1) / 4, x) * mp.exp(-x) * mp.sqrt(2 * mp.pi * x) - 1) * x
            assert abs(c1 - mp.mpf(3) / 32) < 1 / x


def test_small_t_form_matches_its_own_quadrature():
    # (2) by scipy quad of the derived integrand, independently of the fast
    # quadrature it shares with surface_density (epsrel 1e-13 -> tolerance 1e-11)
    P = PARAMS["fig1"]
    for r, t in [(0.82, 1e-3), (0.85, 1.0), (0.9, 10.0), (0.7, 30.0)]:
        s2 = 12 * P["nu"] * t
        f = lambda rp: (rp / r) ** 0.75 * math.exp(-((rp - P["r0"]) / P["l"]) ** 2
                                                   - (rp - r) ** 2 / s2) / math.sqrt(math.pi * s2)
        want = si.quad(f, P["r1"], P["r2"], epsabs=0, epsrel=1e-13, limit=200, points=[r, P["r0"]]
                       if P["r1"] < r < P["r2"] else [P["r0"]])[0]
        got = surface_density_small_t(r, t, **P)
        assert abs(got / want - 1) < 1e-11, (r, t, got, want)


@pytest.mark.parametrize("t", [0.1, 1.0, 10.0])
def test_small_t_error_is_next_hankel_order(t):
    # with the root settled, (2) drops only the 3/(32 x) term of I_{1/4}:
    # relative error -> -3/(32 x) = -9 nu t/(16 r r') ~ -9 nu t/(16 r^2) at
    # small nu t/r^2.  Agreement to 10% of the estimate (the next order and
    # the spread of r' over the kernel make the rest).
    P = PARAMS["fig1"]
    r = np.array([0.83, 0.85, 0.87])
    rel = surface_density_small_t(r, t, **P) / surface_density(r, t, **P) - 1
    est = -9 * P["nu"] * t / (16 * r * r)
    np.testing.assert_allclose(rel, est, rtol=0.1)


def test_small_t_form_fails_where_x_is_small():
    # near r = 0 and at large t, x = r r'/(6 nu t) is O(1) or less and (2) is
    # wrong by order unity: the map of its failure
    P = PARAMS["fig1"]
    t = 0.3 * P["r0"] ** 2 / P["nu"]          # 0.3 viscous times
    r = np.array([0.01, 0.05, 0.1])
    rel = np.abs(surface_density_small_t(r, t, **P) / surface_density(r, t, **P) - 1)
    assert np.all(rel > 0.1), rel
    assert rel[0] > rel[1] > rel[2]


# ---------------------------------------------------------------- failure maps
def test_unscaled_bessel_overflows_where_scaled_path_is_fine():
    # the printed integrand evaluated literally: iv(1/4, x) is inf from
    # x ~ 713 and exp(-(r^2+r'^2)/12 nu t) is 0 from ~745, so their product is
    # nan or 0 while the true value is O(1)
    P = PARAMS["fig1"]
    t = 1e-3                                    # x = r r'/(6 nu t) ~ 5e5
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert np.isinf(sc.iv(0.25, 0.85 * 0.85 / (6 * P["nu"] * t)))
        naive = sp_mod._surface_density_quad(0.85, t, naive=True, **P)
    assert not np.isfinite(naive) or naive == 0
    good = surface_density(0.85, t, **P)
    assert 0.99 < good < 1.0
    # where it does not overflow the naive quad agrees with the fast path
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        naive = sp_mod._surface_density_quad(0.85, 50.0, naive=True, **P)
    assert abs(naive / surface_density(0.85, 50.0, **P) - 1) < 1e-8


def test_adaptive_quad_misses_the_narrow_kernel_without_break_points():
    # scipy quad over [r1, r2] of the (scaled) integrand at small t: the
    # kernel is 1e-6 of the window wide and quad's 21-point rule never sees
    # it, returning 0 with a tiny error estimate.  The fast path places its
    # nodes on the kernel.
    P = PARAMS["fig1"]
    r, t = 0.8437, 1e-9
    s2 = 12 * P["nu"] * t
    f = lambda rp: (rp ** 1.5 * float(sp_mod._bessel_ratio(np.array(r * rp / (s2 / 2))))
                    * math.exp(-((rp - P["r0"]) / P["l"]) ** 2 - (rp - r) ** 2 / s2))
    val, est = si.quad(f, P["r1"], P["r2"])
    want = surface_density(r, t, **P) / math.exp(math.log(2) - 1.25 * math.log(s2))
    assert abs(val - want) > 1e3 * est
    # the method="quad" baseline is told where the peak is and gets it, but
    # with a kernel 2e-6 of the window its adaptive rule stops at ~3e-11
    # (measured against mpmath), while the fast path stays at ~2e-14
    ref, _ = _mp_value(r, t, P, 20)
    q = surface_density(r, t, method="quad", **P)
    assert 1e-13 < abs(q / ref - 1) < 1e-9
    assert abs(surface_density(r, t, **P) / ref - 1) < 1e-12


# ---------------------------------------------------------------- bad input
GOOD = dict(nu=2.5e-4, r0=0.85, l=0.025, r1=0.8, r2=0.9)


@pytest.mark.parametrize("func", ["surface_density", "surface_density_small_t"])
@pytest.mark.parametrize("name,value", [
    ("nu", 0.0), ("nu", -1e-3), ("nu", np.nan), ("nu", np.inf),
    ("l", 0.0), ("l", -0.1), ("l", np.nan),
    ("r0", np.nan), ("r0", np.inf),
    ("r1", -0.1), ("r1", np.nan), ("r2", np.inf), ("r2", np.nan),
])
def test_bad_parameters_raise_naming_them(func, name, value):
    kw = dict(GOOD, **{name: value})
    with pytest.raises(ValueError, match=name):
        getattr(sp_mod, func)(0.85, 1.0, **kw)


@pytest.mark.parametrize("func", ["surface_density", "surface_density_small_t"])
def test_bad_window_r_t_raise(func):
    f = getattr(sp_mod, func)
    for r1, r2 in [(0.9, 0.9), (0.9, 0.8)]:
        with pytest.raises(ValueError, match="r1"):
            f(0.85, 1.0, **dict(GOOD, r1=r1, r2=r2))
    for bad in (-0.1, np.nan, np.inf, [0.8, np.nan]):
        with pytest.raises(ValueError, match="r"):
            f(bad, 1.0, **GOOD)
    for bad in (-1.0, np.nan, np.inf, [1.0, -1e-300]):
        with pytest.raises(ValueError, match="t"):
            f(0.85, bad, **GOOD)
    with pytest.raises(ValueError, match="broadcast"):
        f(np.ones(3), np.ones(4), **GOOD)


def test_bad_method_and_dps_raise():
    with pytest.raises(ValueError, match="method"):
        sp_mod.surface_density(0.85, 1.0, method="magic", **GOOD)
    for dps in (2.5, 5, "x", True):
        with pytest.raises(ValueError, match="dps"):
            sp_mod.surface_density(0.85, 1.0, method="mpmath", dps=dps, **GOOD)


def test_small_t_refuses_r0_and_sigma0_functions_refuse_bad_input():
    with pytest.raises(ValueError, match="r"):
        sp_mod.surface_density_small_t(0.0, 1.0, **GOOD)
    prof = {k: GOOD[k] for k in ("r0", "l", "r1", "r2")}
    with pytest.raises(ValueError, match="r"):
        initial_surface_density(-0.1, **prof)
    with pytest.raises(ValueError, match="l"):
        initial_surface_density(0.85, **dict(prof, l=0.0))
    with pytest.raises(ValueError, match="r1"):
        initial_surface_density(0.85, **dict(prof, r1=0.95))
    with pytest.raises(ValueError, match="nu"):
        initial_radial_velocity(0.85, nu=0.0, r0=0.85, l=0.025)
    with pytest.raises(ValueError, match="r"):
        initial_radial_velocity(0.0, nu=1e-3, r0=0.85, l=0.025)
    with pytest.raises(ValueError, match="l"):
        initial_radial_velocity(0.85, nu=1e-3, r0=0.85, l=np.inf)


# ---------------------------------------------------------------- checks
def test_section1_checks_ids_and_verdicts():
    from ringtheory import checks as registry

    checks = {row.id: registry.result(row.id) for row in registry.section_rows("section1")}
    assert set(checks) == {"greens_function_solution", "eq2", "pringle_vr"}
    assert checks["greens_function_solution"].verdict == "confirmed"
    assert checks["eq2"].verdict == "corrected"
    assert checks["pringle_vr"].verdict == "confirmed"
    # the printed (literal) reading of (2) is off by 1/sqrt(12 nu t) ~ 8.6 at
    # one period at r1 for figure 1: computed, not typed
    assert 8 < checks["eq2"].data["literal_factor"] < 9.5


def test_greens_kernel_solves_the_diffusion_equation():
    assert all(c == 0 for c in sp_mod.greens_pde_residual())


def test_scaled_bessel_ratio_against_mpmath_on_every_branch():
    # g(x) = e^-x I_1/4(x) / (x/2)^1/4 by the 36-term power series (x < 20)
    # and the 25-term Hankel sum (x >= 20), directly and from log x; 5e-15:
    # a Horner sum of ~30 positive terms and one exp, measured ~2e-16
    x = np.concatenate([np.geomspace(1e-12, 1e-6, 5), np.geomspace(1e-6, 20, 40),
                        np.geomspace(20, 1e15, 30), [19.999999, 20.0, 1e300]])
    got = np.exp(sp_mod._log_bessel_ratio(np.log(x)))
    direct = sp_mod._bessel_ratio(x[:-1])
    with mp.workdps(30):
        for xi, gi, di in zip(x, got, list(direct) + [None]):
            X = mp.mpf(xi)
            if xi < 1e200:
                ref = mp.besseli(mp.mpf(1) / 4, X) * mp.exp(-X) / (X / 2) ** (mp.mpf(1) / 4)
            else:     # leading Hankel term is exact to 1e-300 there
                ref = 1 / mp.sqrt(2 * mp.pi * X) / (X / 2) ** (mp.mpf(1) / 4)
            # from log x: exp(log g) adds |log g| eps ~ 1e-14 at x = 1e15
            assert abs(gi / ref - 1) < 5e-14, (xi, gi, ref)
            if di is not None:
                assert abs(di / ref - 1) < 5e-15, (xi, di, ref)


def test_mpmath_hankel_branch_matches_besseli():
    with mp.workdps(40):
        for x in (121, 500, 1e4, 1e8):
            X = mp.mpf(x)
            ref = mp.besseli(mp.mpf(1) / 4, X) * mp.exp(-X)
            assert abs(sp_mod._mp_scaled_bessel(X) / ref - 1) < mp.mpf(10) ** -38


def test_mpmath_path_refuses_when_the_two_schemes_disagree(monkeypatch):
    # the cross-validation is live: perturb the Gauss-Legendre result by one
    # part in 1e12 and the path must refuse rather than return 20 digits
    real_quad = mp.quad

    def skewed(f, pts, method="tanh-sinh", **kw):
        val, err = real_quad(f, pts, method=method, **kw)
        return (val * (1 + mp.mpf("1e-12")), err) if method == "gauss-legendre" else (val, err)

    monkeypatch.setattr(mp, "quad", skewed)
    with pytest.raises(RuntimeError, match="could not validate"):
        _mp_value(0.85, 1.0, PARAMS["fig1"], 20)
    # at dps 10 (validated to 8 digits) the same skew is tolerated
    v, info = _mp_value(0.85, 1.0, PARAMS["fig1"], 10)
    assert info["rel_diff"] > 0
