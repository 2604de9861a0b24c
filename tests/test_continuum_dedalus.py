"""The Dedalus eigenvalue problem of the viscous annulus: exact limits, convergence, the
domain's width, and the comparison table (skipped without the ``continuum`` extra)."""
import numpy as np
import pytest

from ringtheory.continuum_dedalus import ContinuumSetup, spreading_rate
from ringtheory.paper_setup import ANNULUS


def _bessel_roots(a, b, count):
    """The first ``count`` k with J1(ka) Y1(kb) = J1(kb) Y1(ka) (no-slip annulus [a, b])."""
    from scipy.optimize import brentq
    from scipy.special import j1, y1

    def f(k):
        return j1(k * a) * y1(k * b) - j1(k * b) * y1(k * a)

    grid = np.linspace(0.5, 40 * np.pi / (b - a), 40000)
    v = f(grid)
    idx = np.flatnonzero(np.sign(v[1:]) != np.sign(v[:-1]))[:count]
    return np.array([brentq(f, grid[i], grid[i + 1], xtol=1e-14) for i in idx])


def test_pringle_drift_matches_spreading_module():
    """The background u_r0 here is typed from Pringle's formula; the project's SymPy one is
    ``spreading.initial_radial_velocity``: the two agree to round-off."""
    from ringtheory.spreading import initial_radial_velocity

    setup = ContinuumSetup()
    r = np.linspace(*setup.radii, 50)
    ur, uphi = setup.background(r)
    ref = initial_radial_velocity(r, nu=setup.nu, r0=setup.r0, l=setup.l)
    np.testing.assert_allclose(ur, ref, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(uphi, np.sqrt(1.0 / r), rtol=1e-14)


def test_spreading_rate_is_the_gaussians():
    # d ln Sigma/dt at the peak of the Gaussian is -div(u_r0) = -(6 nu / l^2 - 3 nu/(2 r0^2)
    # ...): the rms over [r1, r2] is a few times 6 nu / l^2 = 2.4 and scales with nu
    s1 = spreading_rate(ContinuumSetup())
    s2 = spreading_rate(ContinuumSetup(nu=2 * ANNULUS.nu))
    assert 2.4 < s1 < 12 * ANNULUS.nu / ANNULUS.l**2
    assert s2 == pytest.approx(2 * s1, rel=1e-12)


def test_lbp_profile_is_the_spreading_solution():
    """profile="lbp": ln Sigma is a Chebyshev interpolant of ``spreading.surface_density``
    (checked against it off the interpolation nodes), and that background spreads ~30 times
    slower after one revolution at r1 than the Gaussian at t = 0."""
    from ringtheory.model import rotation_period
    from ringtheory.spreading import surface_density

    t = rotation_period(ANNULUS.r1)
    setup = ContinuumSetup(profile="lbp", time=t)
    lo, hi = setup.radii
    r = np.linspace(lo, hi, 301)[1:-1] + 1e-4
    sig = surface_density(r, t, nu=setup.nu, **ANNULUS.profile)
    ref = np.log(sig)
    got = setup.log_sigma(r)
    # the same function up to its normalisation (peak 0): the interpolant's error is < 1e-8
    np.testing.assert_allclose(got - got.max(), ref - ref.max(), atol=1e-7)
    assert setup.log_sigma(lo) == pytest.approx(-25.0, abs=0.5)
    assert spreading_rate(setup) < spreading_rate(ContinuumSetup()) / 30


@pytest.mark.parametrize("bad, name", [({"nu": -1.0}, "nu"), ({"gm": float("nan")}, "gm"),
                                       ({"zeta_over_nu": -0.1}, "zeta_over_nu"),
                                       ({"half_width": 40.0}, "half_width"),
                                       ({"profile": "disc"}, "profile"),
                                       ({"profile": "lbp"}, "time")])
def test_bad_setup(bad, name):
    with pytest.raises(ValueError, match=name):
        ContinuumSetup(**bad)


def test_bad_arguments():
    from ringtheory.continuum_dedalus import compare_with, eigenmodes, leading_modes

    with pytest.raises(ValueError, match="m"):
        eigenmodes(-1)
    with pytest.raises(ValueError, match="nr"):
        eigenmodes(0, nr=4)
    with pytest.raises(ValueError, match="ms"):
        leading_modes([])
    with pytest.raises(ValueError, match="rates_by_m"):
        compare_with({})
    with pytest.raises(ValueError, match="rates_by_m"):
        compare_with({1: float("inf")})


# ---- with Dedalus ---------------------------------------------------------------------

@pytest.mark.parametrize("zeta_over_nu", [2.0, 1 / 3, 0.0])
def test_viscous_decay_of_a_uniform_annulus_at_rest(zeta_over_nu):
    """No rotation, no drift, uniform Sigma, m = 0: the azimuthal velocity decays at
    ``nu k^2`` and the radial (compressive) one at ``(nu + zeta) k^2``, k the roots of the
    no-slip Bessel cross product (scipy, independent of Dedalus).  This pins the bulk term of
    the 2D convention: ``div(Sigma nu S)/Sigma = nu lap v + zeta grad div v``."""
    pytest.importorskip("dedalus")
    from ringtheory.continuum_dedalus import eigenmodes

    setup = ContinuumSetup(profile="uniform", rotation="none", radial_flow=False,
                           zeta_over_nu=zeta_over_nu)
    a, b = setup.radii
    k = _bessel_roots(a, b, 4)
    nu = setup.nu
    expected = np.sort(np.concatenate([nu * k**2, (nu + zeta_over_nu * nu) * k**2]))[:4]
    s = eigenmodes(0, nr=32, setup=setup, candidates=1)["s"]
    decay = np.sort(-s[s.real < -1e-9].real)[:4]
    # the modes are smooth Bessel functions: 32 Chebyshev modes give them to ~1e-10
    np.testing.assert_allclose(decay, expected, rtol=1e-8,
                               err_msg=f"zeta/nu = {zeta_over_nu}")


def test_inertial_oscillation_of_solid_body_rotation():
    """Solid-body rotation Omega = 1 (epicyclic frequency 2 Omega), uniform Sigma, no bulk
    viscosity, m = 0: ``s = -nu k^2 +- 2 i Omega`` exactly (the Coriolis and curvature terms
    of the vector-form linearisation)."""
    pytest.importorskip("dedalus")
    from ringtheory.continuum_dedalus import eigenmodes

    setup = ContinuumSetup(profile="uniform", rotation="solid", radial_flow=False,
                           zeta_over_nu=0.0)
    k = _bessel_roots(*setup.radii, 3)
    s = eigenmodes(0, nr=32, setup=setup, candidates=1)["s"]
    s = s[s.imag > 1.0]
    got = np.sort(-s.real)[:3]
    np.testing.assert_allclose(got, setup.nu * k**2, rtol=1e-8)
    np.testing.assert_allclose(s[np.argsort(-s.real)[:3]].imag, 2.0, rtol=1e-10)


def test_keplerian_m0_oscillates_at_the_epicyclic_frequency():
    """Kepler rotation, uniform Sigma, small nu: the least damped oscillating m = 0 modes
    have frequencies in the band of the local epicyclic frequency kappa = Omega between the
    two walls (a continuum as nu -> 0; the no-slip walls' boundary layers damp them at
    ~ sqrt(nu Omega) / width, not nu k^2, so only the band is a sharp statement)."""
    pytest.importorskip("dedalus")
    from ringtheory.continuum_dedalus import eigenmodes

    setup = ContinuumSetup(profile="uniform", radial_flow=False, zeta_over_nu=2.0,
                           nu=1e-5)
    a, b = setup.radii
    s = eigenmodes(0, nr=48, setup=setup, candidates=1)["s"]
    osc = s[s.imag > 0.1]
    slow = osc[np.argsort(-osc.real)[:6]]
    assert slow.size == 6 and np.all(slow.real < 0)
    assert np.all((slow.imag > b**-1.5 * (1 - 1e-6)) & (slow.imag < a**-1.5 * (1 + 1e-6)))


@pytest.mark.slow
def test_leading_mode_converges():
    """The paper's annulus (zeta = 2 nu, G M = 1), m = 1: the leading rate at nr = 80 and
    96 agrees to 3 digits (its Chebyshev tail is ~1e-8 at nr = 80, 1e-9 at 96; at nr = 64
    the tail is 2e-5 and the rate is 0.5 % off, which RESOLVED_TAIL = 1e-6 rejects)."""
    pytest.importorskip("dedalus")
    from ringtheory.continuum_dedalus import leading_modes

    a = leading_modes([1], nr=80)[1]
    b = leading_modes([1], nr=96)[1]
    assert a is not None and b is not None
    assert a.rate == pytest.approx(b.rate, rel=1e-3), (a.s, b.s)
    assert a.ring_fraction > 0.9
    assert a.efolds_per_period == pytest.approx(a.rate * 2 * np.pi * ANNULUS.r1**1.5)


@pytest.mark.slow
def test_leading_mode_ignores_the_domain_width():
    """r0 +- 5 l against r0 +- 6 l (walls where Sigma < e^-25 and e^-36): the same m = 1
    rate to 3 digits (the wider domain needs nr = 96 for the same tail)."""
    pytest.importorskip("dedalus")
    from ringtheory.continuum_dedalus import leading_modes

    a = leading_modes([1], nr=96)[1]
    c = leading_modes([1], nr=96, half_width=6.0)[1]
    assert a.rate == pytest.approx(c.rate, rel=1e-3), (a.s, c.s)


def test_compare_with_reports_relative_differences():
    pytest.importorskip("dedalus")
    from ringtheory.continuum_dedalus import RESOLVED_TAIL, RING_SHARE, compare_with, leading_modes

    modes = leading_modes([0, 1], nr=80)
    ours = modes[1]
    assert ours.tail < RESOLVED_TAIL and ours.ring_fraction >= RING_SHARE
    table = compare_with({1: ours.rate * 1.01, 0: modes[0].rate}, ours=modes)
    assert table[1]["relative_difference"] == pytest.approx(0.01 / 1.01, rel=1e-6)
    assert table[0]["relative_difference"] == 0.0
    table = compare_with({1: ours.s}, ours=modes)
    assert table[1]["relative_difference"] < 1e-12
    assert table[1]["imag_relative_difference"] < 1e-12


@pytest.mark.slow
@pytest.mark.parametrize("m", [1, 8])
def test_navier_stokes_spiral_at_ten_times_re_converges(m):
    """zeta = 0 at G M = 100 (Re = 35,780): m = 8 grows; three digits from nr = 96 to 128."""
    pytest.importorskip("dedalus")
    from ringtheory.continuum_dedalus import leading_modes

    a = leading_modes([m], nr=96, zeta_over_nu=0.0, gm=100.0)[m]
    b = leading_modes([m], nr=128, zeta_over_nu=0.0, gm=100.0)[m]
    assert a.rate == pytest.approx(b.rate, rel=1e-3), (a.s, b.s)
