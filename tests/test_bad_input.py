"""Bad and extreme input to the theory and numerics modules.

Three classes: results that used to be silently wrong (now correct, checked
against an independent mpmath computation, or refused); errors that used to be
bare OverflowError / ZeroDivisionError / numpy messages (now a ValueError naming
the argument); and the precision contract of ``surface_density(method="mpmath")``
(inputs taken exactly as given).
"""
import itertools
import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from ringtheory import dispersion as D
from ringtheory import growth_measurement as G
from ringtheory import lattice as La
from ringtheory import linear as Li
from ringtheory import spectrum as S
from ringtheory import spreading as Sp
from ringtheory import spreading_solver as SS

ANNULUS = {"nu": 2.5e-4, "r0": 0.85, "l": 0.025, "r1": 0.80, "r2": 0.90}   # the paper's annulus
ANNULUS_STR = {"nu": "2.5e-4", "r0": "0.85", "l": "0.025", "r1": "0.80", "r2": "0.90"}
PERMS = [list(p) for p in itertools.permutations(range(3))]


def mp_cubic_roots(x, y):
    """Roots of (15) with g = 1, Phi = x, Psi = y, by mpmath.polyroots.

    Coefficients up to 1e200 and roots of size 1 next to one of size 1e200: the working
    precision must cover the ratio (2 log10 of it) plus 30 digits."""
    dps = 30 + 2 * int(max(0.0, math.log10(max(abs(x), abs(y), 1.0))))
    with mpmath.workdps(dps):
        X, Y = mpmath.mpf(x), mpmath.mpf(y)
        r = mpmath.polyroots([1, -1j * X, 2j * Y - 1, -3j * X], maxsteps=200, extraprec=2 * dps)
        return np.array([complex(v) for v in r])


def set_error(ours, ref):
    """Largest relative error per root, for the best pairing of the two sets."""
    return min(float(np.max(np.abs(ours[p] - ref) / np.abs(ref))) for p in PERMS)


def ring_spectrum(c=0.05, n=12):
    return S.growth_rates(n, 0.9, 0.9 * 2 * np.pi / n, 0.07, c)


def mp_width(pred, spectrum, t, dps=30):
    """RMS width of :func:`predict_onset`'s model at time t from mpmath's expm of each mode
    matrix (no eigen-decomposition): w^2 = a^2 sum_k (amp^2 |P_AA|^2 + az^2 |P_AB|^2) / n."""
    ru = S.ring_units(spectrum.n, spectrum.radius, spectrum.h, spectrum.alpha, spectrum.c,
                      spectrum.eta2)
    M = Li.mode_matrix(np.arange(1, spectrum.n), spectrum.n, ru["h"], ru["g"], eta2=ru["eta2"],
                       model=spectrum.model)
    with mpmath.workdps(dps):
        tau = mpmath.mpf(t) * mpmath.mpf(spectrum.radius) ** mpmath.mpf(-1.5)
        ms = 0
        for Mk in M:
            P = mpmath.expm(mpmath.matrix(Mk.tolist()) * tau)
            ms += (mpmath.mpf(pred.amplitude) ** 2 * abs(P[0, 0]) ** 2
                   + mpmath.mpf(pred.azimuthal_amplitude) ** 2 * abs(P[0, 1]) ** 2)
        return spectrum.radius * mpmath.sqrt(ms / spectrum.n)


# --------------------------------------------------------------------------
# silent wrong numbers: now correct (against mpmath) or refused
# --------------------------------------------------------------------------
def test_dispersion_roots_large_g_phi_example():
    # the example of the report: g = 1e100, Phi = 1, Psi = 0.5 gave [1, 0, 1e100 i]
    ours = D.dispersion_roots(1e100, 1.0, 0.5)
    ref = mp_cubic_roots(1e100, 0.5e100)
    # for g Phi -> inf the two small roots solve w^2 - 2 (Psi/Phi) w + 3 = 0 (corrections 1e-100)
    limit = np.array([0.5 + 1j * math.sqrt(2.75), 0.5 - 1j * math.sqrt(2.75), -1 + 1e100j])
    assert set_error(ref, limit) <= 1e-15
    # simple, well separated roots: a few ulp from a backward-stable method with one Newton step
    assert set_error(ours, ref) <= 1e-13


@pytest.mark.parametrize("ratio", [0.5])
def test_dispersion_roots_sweep_against_mpmath(ratio):
    # g Phi log-spaced over 1e-12 .. 1e200 along Psi = ratio Phi (measured worst 2.6e-16
    # relative on a 107-point sweep; 1e-13 leaves room for the polish of near-equal roots)
    xs = np.geomspace(1e-12, 1e200, 18)
    ours = D.dispersion_roots(1.0, xs, ratio * xs)
    errs = [set_error(o, mp_cubic_roots(x, ratio * x)) for x, o in zip(xs, ours)]
    assert max(errs) <= 1e-13, list(zip(xs, errs))


@pytest.mark.slow
@pytest.mark.parametrize("ratio", [0.0, 0.5, -0.5, 2.0, 1e-3, -1e3, 1e-8, 1e8])
def test_dispersion_roots_dense_sweep_against_mpmath(ratio):
    xs = np.geomspace(1e-12, 1e200, 107)
    ours = D.dispersion_roots(1.0, xs, ratio * xs)
    errs = [set_error(o, mp_cubic_roots(x, ratio * x)) for x, o in zip(xs, ours)]
    assert max(errs) <= 1e-13, list(zip(xs, errs))


def test_growth_rates_at_huge_sound_speed_against_mpmath():
    # c = 1e100 used to give all-zero growth rates through the wrong roots
    sp = ring_spectrum(c=1e100)
    for k in range(1, sp.k.size):
        ref = mp_cubic_roots(sp.g * sp.Phi[k], sp.g * sp.Psi[k])
        want = np.max(-ref.imag) * sp.radius ** -1.5
        assert sp.growth_rate[k] == pytest.approx(want, rel=1e-12), k
    assert np.all(sp.growth_rate[1:] > 0)


@pytest.mark.parametrize("kw", [{"amplitude": 1e-3, "width": 1e300},      # width_at was 1e150 there
                                {"amplitude": 1e-300, "width": 0.01}])    # was ZeroDivisionError
def test_predict_onset_extreme_width_and_amplitude(kw):
    sp = ring_spectrum()
    pred = S.predict_onset(sp, **kw)
    assert 0 < pred.time < math.inf
    # the model's own width at the predicted time, from an independent matrix exponential;
    # 1e-8: the brentq root is exact to 1e-12, the eigen-decomposition of the 4x4 mode
    # matrices (condition ~1e3 here) costs the rest
    w = mp_width(pred, sp, pred.time)
    assert float(w / kw["width"]) == pytest.approx(1.0, rel=1e-8)
    assert float(pred.width_at(pred.time)) == pytest.approx(kw["width"], rel=1e-10)
    assert pred.initial_width == pytest.approx(float(mp_width(pred, sp, 0.0)), rel=1e-10)


def test_mode_matrix_tiny_h_is_the_inviscid_matrix():
    # h = 1e-300: every pair term carries exp(-r^2/h^2) = exp(-1e599) (0 to any precision);
    # it used to be 0 * inf = NaN
    M = Li.mode_matrix(np.arange(6), 12, 1e-300, 0.01)
    np.testing.assert_array_equal(M, Li.mode_matrix(np.arange(6), 12, 1e-300, 0.0))
    assert np.all(np.isfinite(Li.ring_linear_operator(6, 1e-300, 0.01)))


def test_lattice_sums_huge_h_against_mpmath():
    # h = 1e160 raised OverflowError from the Python float h**2; the sums are subnormal
    phi, psi = La.lattice_sums(1, 200, 1e160)
    n = 200
    with mpmath.workdps(30):
        h = mpmath.mpf(1e160)
        terms = [(2 * mpmath.pi * j / n) for j in range(1, n)]
        W = [mpmath.exp(-4 * mpmath.sin(z / 2) ** 2 / h**2) / (mpmath.pi * h**2) for z in terms]
        ref_phi = sum((1 - mpmath.cos(z)) * (1 + mpmath.cos(z)) * w for z, w in zip(terms, W)) / 2
        ref_psi = sum(mpmath.sin(z) * mpmath.sin(z) * w for z, w in zip(terms, W)) / 2
    # subnormal results (~1.6e-319) keep ~4 significant digits (spacing 4.9e-324)
    assert phi == pytest.approx(float(ref_phi), rel=1e-3)
    assert psi == pytest.approx(float(ref_psi), rel=1e-3)
    assert La.ring_epsilon(200, 1e160) == pytest.approx(200 / np.pi, rel=1e-14)
    assert La.lattice_sums(1, 200, 1e-200) == (0.0, 0.0)


# --------------------------------------------------------------------------
# errors: a ValueError that names the argument
# --------------------------------------------------------------------------
RING_POS = 0.9 * np.stack([np.cos(2 * np.pi * np.arange(12) / 12),
                          np.sin(2 * np.pi * np.arange(12) / 12)], axis=1)


def test_mode_amplitude_huge_eigenvector_is_scale_free():
    # A = 1e300 overflowed |A|^2; the projection on (s A, s B) is the one on (A, B) divided by s
    pos = RING_POS * (1 + 1e-3 * np.cos(2 * 2 * np.pi * np.arange(12) / 12))[:, None]
    ref = G.mode_amplitude(pos, 0.0, 0.9, 2, 1.0, 0.5)
    assert G.mode_amplitude(pos, 0.0, 0.9, 2, 1e300, 0.5e300) * 1e300 == pytest.approx(ref, rel=1e-14)


def _onset(**kw):
    return S.predict_onset(ring_spectrum(), **{"amplitude": 1e-3, "width": 0.01, **kw})


NAMED = [
    # refused ranges that used to give wrong numbers
    ("dispersion_roots g Phi > 1e300", lambda: D.dispersion_roots(1e200, 1e200, 1.0), r"g \* Phi"),
    ("growth_rates c=1e306", lambda: ring_spectrum(c=1e306), "c"),
    ("initial_radial_velocity l=1e-200",
     lambda: Sp.initial_radial_velocity(0.86, nu=2.5e-4, r0=0.85, l=1e-200), "l="),
    ("initial_radial_velocity r=1e-320",
     lambda: Sp.initial_radial_velocity(1e-320, nu=2.5e-4, r0=0.85, l=0.025), "r="),
    ("solve_spreading r_in > r1", lambda: SS.solve_spreading([1.0], **ANNULUS, n=8, r_in=0.85), "r_in"),
    ("convergence_order repeated n", lambda: SS.convergence_order([1e-2, 1e-3], [10, 10]), "n_values"),
    ("convergence_order decreasing n", lambda: SS.convergence_order([1e-2, 1e-3], [20, 10]), "n_values"),
    ("second_order_roots overflow", lambda: D.second_order_roots(1e300, 1.0, 0.5), "g"),
    ("cubic_residual overflow", lambda: D.cubic_residual(1e300, 0.1, 1.0, 0.5), "omega"),
    # bare OverflowError / ZeroDivisionError / numpy messages before
    ("ring_units radius=1e-300", lambda: S.ring_units(12, 1e-300, 0.5, 0.07, 0.05), "radius"),
    ("ring_g radius=1e300", lambda: S.ring_g(12, 1e300, 0.5, 0.07, 0.05), "radius"),
    ("growth_rates h=1e300", lambda: S.growth_rates(12, 0.9, 1e300, 0.07, 0.05), "h"),
    ("eigenmode radius=1e-300", lambda: S.eigenmode(12, 1e-300, 0.5, 0.07, 0.05, 3), "radius"),
    ("ring_units alpha c overflow", lambda: S.ring_units(12, 0.9, 0.5, 1e300, 1e300), "alpha"),
    ("mode_matrix shape mismatch", lambda: Li.mode_matrix(np.arange(2), 12, np.ones(3), 0.01), "k, h"),
    ("mode_matrix force overflow", lambda: Li.mode_matrix(1, 12, 0.5, 1e308), "g"),
    ("growth_rates full alpha=1e300", lambda: S.growth_rates(12, 0.9, 0.47, 1e300, 0.05, model="full"),
     "alpha"),
    ("eigenmode alpha=1e300", lambda: S.eigenmode(12, 0.9, 0.47, 1e300, 0.05, 3), "alpha"),
    ("first_order_growth not a spectrum", lambda: S.first_order_growth(1.0), "spectrum"),
    ("pair_coefficients zeta=0", lambda: Li.pair_coefficients(0.0, 0.5, 0.01), "zeta_values"),
    ("pair_coefficients h=None", lambda: Li.pair_coefficients(0.5, None, 0.01), "h_value"),
    ("measure_growth_rate alpha=1e-300 (a run of 1e14 orbits)",
     lambda: G.measure_growth_rate(12, 0.9, 0.47, 1e-300, 0.05, 3), "orbits"),
    ("keep_modes radius='x'", lambda: G.keep_modes(RING_POS, RING_POS, 0.0, "x", 1), "radius"),
    ("keep_modes k=nan", lambda: G.keep_modes(RING_POS, RING_POS, 0.0, 0.9, np.nan), "k"),
    ("keep_modes theta shape", lambda: G.keep_modes(RING_POS, RING_POS, 0.0, 0.9, 1, theta=[1, 2]),
     "theta"),
    ("ring_perturbations radius=1e-300", lambda: G.ring_perturbations(RING_POS, 0.0, 1e-300), "radius"),
    ("fit_exponential_rate amplitude=None", lambda: G.fit_exponential_rate([0, 1, 2], None),
     "amplitude"),
    ("predict_onset bad dict", lambda: S.predict_onset({"n": 12, "bogus": 1}, 1e-3, 0.01), "spectrum"),
    # wrong types
    ("dispersion_roots g=True", lambda: D.dispersion_roots(True, 1.0, 0.5), "g"),
    ("dispersion_roots ragged g", lambda: D.dispersion_roots([1.0, [2.0]], 1.0, 0.5), "g"),
    ("dispersion_roots complex Phi", lambda: D.dispersion_roots(0.1, 1 + 1j, 0.5), "Phi"),
    ("lattice_sums h=None", lambda: La.lattice_sums(1, 12, None), "h"),
    ("lattice_sums h=True", lambda: La.lattice_sums(1, 12, True), "h"),
    ("lattice_sums k=True", lambda: La.lattice_sums(True, 12, 0.5), "k"),
    ("ring_epsilon h='x'", lambda: La.ring_epsilon(12, "x"), "h"),
    ("phi_long_wavelength h=[]", lambda: La.phi_long_wavelength(1, 12, []), "h"),
    ("predict_onset amplitude=True", lambda: _onset(amplitude=True), "amplitude"),
    ("predict_onset t_max=nan", lambda: _onset(t_max=float("nan")), "t_max"),
    ("surface_density nu=True", lambda: Sp.surface_density(0.85, 0.1, **{**ANNULUS, "nu": True}), "nu"),
    ("convergence_order errors=None", lambda: SS.convergence_order(None, [10, 20]), "errors"),
]


@pytest.mark.parametrize("name,call,match", NAMED, ids=[c[0] for c in NAMED])
def test_value_error_names_the_argument(name, call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --------------------------------------------------------------------------
# the mpmath path takes its inputs exactly
# --------------------------------------------------------------------------
MP_BAD = [
    ({"nu": None}, "nu"), ({"nu": "abc"}, "nu"), ({"nu": True}, "nu"), ({"nu": 1 + 1j}, "nu"),
    ({"nu": "-1e-4"}, "nu"), ({"l": "0"}, "l"), ({"r1": "-0.1"}, "r1"), ({"r0": "inf"}, "r0"),
    ({"r1": "0.95"}, "r1"), ({"r": "nan"}, "r"), ({"r": ["0.3", "x"]}, "r"), ({"t": "-1"}, "t"),
    ({"r": np.ones(2), "t": np.ones(3)}, "broadcast"),
]


@pytest.mark.parametrize("kw,match", MP_BAD, ids=[f"{next(iter(k))}={k[next(iter(k))]!r}"[:30]
                                                  for k, _ in MP_BAD])
def test_mpmath_path_validates_at_working_precision(kw, match):
    args = {"r": "0.3", "t": "0.01", **ANNULUS_STR, **kw}
    with pytest.raises(ValueError, match=match):
        Sp.surface_density(method="mpmath", dps=15, **args)


def test_mpmath_path_honours_exact_inputs_in_the_far_tail():
    """t = 0.01, r = 0.3 of the paper's annulus: Sigma ~ 9e-3624.

    The reference is computed at 40 digits from decimal strings.  At dps = 20 the string
    inputs must agree to dps - 5 = 15 digits; the float inputs (0.3 is 0.2999...989 in
    binary) give the value for the nearest doubles, 1.5e-12 relative away (measured),
    which is the float64 conversion the path used to make.
    """
    dps = 20
    ref = Sp.surface_density("0.3", "0.01", **ANNULUS_STR, method="mpmath", dps=40)
    from_str = Sp.surface_density("0.3", "0.01", **ANNULUS_STR, method="mpmath", dps=dps)
    from_float = Sp.surface_density(0.3, 0.01, **ANNULUS, method="mpmath", dps=dps)
    with mpmath.workdps(50):
        assert abs(from_str / ref - 1) <= mpmath.mpf(10) ** -(dps - 5)
        assert abs(from_float / ref - 1) > 1e-13            # nearest doubles: a different point
    assert mpmath.mpf("1e-3700") < ref < mpmath.mpf("1e-3600")
    assert Sp.surface_density(0.3, 0.01, **ANNULUS) == 0.0  # far below the float range


@pytest.mark.slow
def test_mpmath_path_takes_mpf_fraction_and_int_exactly():
    # the same point at dps = 30 against dps = 60, from mpf (made at 60 digits) and Fraction
    ref = Sp.surface_density("0.3", "0.01", **ANNULUS_STR, method="mpmath", dps=60)
    with mpmath.workdps(60):
        as_mpf = {k: mpmath.mpf(v) for k, v in ANNULUS_STR.items()}
        r_mpf, t_mpf = mpmath.mpf("0.3"), mpmath.mpf("0.01")
    frac = {"nu": Fraction(1, 4000), "r0": Fraction(85, 100), "l": Fraction(1, 40), "r1": Fraction(4, 5),
                "r2": Fraction(9, 10)}
    got = [Sp.surface_density(r_mpf, t_mpf, **as_mpf, method="mpmath", dps=30),
           Sp.surface_density(Fraction(3, 10), Fraction(1, 100), **frac, method="mpmath", dps=30)]
    with mpmath.workdps(70):
        for v in got:
            assert abs(v / ref - 1) <= mpmath.mpf(10) ** -25
