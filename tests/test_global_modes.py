"""Global modes of the viscous annulus (ringtheory.global_modes): the SymPy linearisation's
inviscid limits, the m = 0 viscous-diffusion limit, convergence in radial resolution,
independence of the boundary condition and the domain, and bad input."""
import math

import numpy as np
import pytest

from ringtheory import global_modes as G
from ringtheory.paper_setup import ANNULUS


def test_inviscid_coefficients_are_kepler():
    """With nu0 = c = 0 the linear forms reduce to the inviscid Keplerian ones: Coriolis
    -2 Omega in the radial equation, kappa^2 / (2 Omega) = Omega / 2 in the azimuthal."""
    import sympy as sp

    eq = G.perturbation_equations()
    r, m, s, nu0, beta, z, c, gm = eq["symbols"][:8]
    unk = dict((str(u), u) for u in eq["unknowns"])
    cont, mom_r, mom_p = (e.subs({nu0: 0, c: 0}) for e in eq["equations"])
    om = sp.sqrt(gm) * r**sp.Rational(-3, 2)
    assert sp.simplify(mom_r.diff(unk["v0"]) + 2 * om) == 0
    assert sp.simplify(mom_p.diff(unk["u0"]) - om / 2) == 0
    assert sp.simplify(mom_r.diff(unk["u0"]) - (s + sp.I * m * om)) == 0
    assert sp.simplify(cont.diff(unk["u1"]) - 1) == 0


def _diffusion_rates(a, b, nu, count):
    """-3 nu k^2 of d_t Sigma = (3/r) d_r[r^1/2 d_r(nu Sigma r^1/2)] with zero mass flux at a
    and b: f = nu Sigma r^1/2 = r^1/4 Z_1/4(k r), f'(a) = f'(b) = 0 (Bessel roots)."""
    import scipy.optimize as so
    import scipy.special as sc

    def fprime(k, r, z):
        return k * r**0.25 * z(-0.75, k * r)

    def det(k):
        return fprime(k, a, sc.jv) * fprime(k, b, sc.yv) - fprime(k, b, sc.jv) * fprime(k, a, sc.yv)

    grid = np.linspace(1.0, 40 * count / (b - a), 20000)
    vals = det(grid)
    roots = [so.brentq(det, grid[i], grid[i + 1])
             for i in np.nonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))[0][:count]]
    return -3 * nu * np.array(roots) ** 2


def test_m0_modes_of_a_uniform_ring_are_viscous_diffusion():
    """Sigma0 ~ r^-1/2 is the steady (zero-flux, u_r0 = 0) 'uniform' ring: its slow m = 0
    modes are the Lynden-Bell & Pringle diffusion modes.  The corrections are O(nu k^2 /
    Omega) <= 4e-4 here (the measured differences are ~1e-4 of the rate), hence 1e-3."""
    a, b, nu = 0.8, 0.9, 1e-7
    sp = G.global_modes(0, profile=lambda r: r**-0.5, domain=(a, b), nu=nu, n_r=40)
    real = sp.s[np.abs(sp.s.imag) < 1e-9]
    slow = np.sort(real.real[np.abs(real) > 1e-10])[::-1][:4]
    expected = _diffusion_rates(a, b, nu, 4)
    np.testing.assert_allclose(slow, expected, rtol=1e-3)
    # the mass shift (q = const) is the exact zero mode
    assert np.min(np.abs(sp.s)) < 1e-10


def test_fastest_mode_converges_in_resolution():
    """m = 1, Navier-Stokes-like zeta = 0, G M = 1e4 (Re = 3.6e5): three digits between
    n_r and 1.5 n_r, and the same rate at 2.5 times the resolution to the digits the pair
    claims (within a factor 10: the pair's difference estimates the coarse grid's error;
    measured 6e-6 against digits = 5.5)."""
    g = G.fastest_mode(1, gm=1e4, zeta_over_nu=0.0, n_r=48)
    assert g.converged and g.digits >= 3
    fine = G.fastest_mode(1, gm=1e4, zeta_over_nu=0.0, n_r=120)
    assert fine.converged
    err = abs(g.rate - fine.rate) / abs(fine.rate)
    assert err <= 1e-3 and err <= 10 * 10**-g.digits
    assert g.rate > 0                      # the zeta = 0 disc is overstable at m = 1
    assert abs(g.r_peak - ANNULUS.r0) < 2 * ANNULUS.l


@pytest.mark.parametrize("m, zeta", [(0, 2.0), (1, 0.0), (2, 1 / 3)])
def test_rates_do_not_depend_on_bc_or_domain(m, zeta):
    """u = v = 0 against stress-free ends, and r0 +- 4 l against r0 +- 5 l (Sigma0 = e^-16
    and e^-25 at the ends): the rates agree to 1e-4.  The refinement stops at the first
    pair agreeing to three digits, so each carries its grid's error (the wider domain's
    coarser spacing: 2e-5 measured; at n_r = 128 both agree to 1e-7)."""
    base = G.fastest_mode(m, gm=1e4, zeta_over_nu=zeta, n_r=64)
    free = G.fastest_mode(m, gm=1e4, zeta_over_nu=zeta, n_r=64, bc="free")
    wide = G.fastest_mode(m, gm=1e4, zeta_over_nu=zeta, n_r=64,
                          domain=(ANNULUS.r0 - 5 * ANNULUS.l, ANNULUS.r0 + 5 * ANNULUS.l))
    for other in (free, wide):
        assert other.converged
        assert other.rate == pytest.approx(base.rate, rel=1e-4)
        assert other.frequency == pytest.approx(base.frequency, rel=1e-4, abs=1e-5)


def test_gaussian_spreading_rate_is_6nu_over_l2():
    """|d ln Sigma / dt| at the peak of exp(-((r - r0)/l)^2) under the thin-disc diffusion
    is 6 nu / l^2 exactly (the curvature terms cancel at r0), from the same SymPy form."""
    g = G.fastest_mode(2, gm=100.0, n_r=32)
    assert g.spreading_rate == pytest.approx(6 * ANNULUS.nu / ANNULUS.l**2, rel=1e-12)
    assert g.slower_than_spreading == (abs(g.rate) < g.spreading_rate)


def test_lbp_profile_spreading_rate_matches_the_solution():
    """The LBP ring's d ln Sigma0 / dt at its peak, from the fitted profile and Pringle's
    u_r0, against a centred time difference of spreading.surface_density (1 %: the
    difference's own error is ~(dt)^2 and the Chebyshev fit of ln Sigma ~1e-6)."""
    from ringtheory.spreading import surface_density

    t, nu = 20.0, ANNULUS.nu
    g = G.fastest_mode(1, profile=("lbp", t), gm=1e4, n_r=48)
    fine = np.linspace(0.75, 0.95, 4001)
    rp = fine[np.argmax(surface_density(fine, t, nu=nu, **ANNULUS.profile))]
    dt = 0.05
    lo, hi = (surface_density(np.array([rp]), tt, nu=nu, **ANNULUS.profile)[0]
              for tt in (t - dt, t + dt))
    rate = abs(math.log(hi / lo) / (2 * dt))
    assert g.spreading_rate == pytest.approx(rate, rel=1e-2)
    assert np.isfinite(g.rate)


def test_growth_spectrum_and_plot(tmp_path):
    spec = G.growth_spectrum([0, 1, 2], gm=100.0, n_r=32)
    assert [g.m for g in spec] == [0, 1, 2]
    assert all(g.rate_per_rev_r1 == pytest.approx(g.rate * 2 * math.pi * ANNULUS.r1**1.5 / 10)
               for g in spec)
    out = G.plot_growth_spectrum({"zeta = 2 nu": spec}, sph_points=[(1, 0.1)],
                                 path=tmp_path / "g.png")
    assert out.exists() and out.stat().st_size > 1000


@pytest.mark.parametrize("kwargs, name", [
    (dict(m=-1), "m"), (dict(m=1.5), "m"), (dict(nu=0.0), "nu"), (dict(nu=math.nan), "nu"),
    (dict(gm=-1.0), "gm"), (dict(gm=math.inf), "gm"), (dict(zeta_over_nu=-1.0), "zeta_over_nu"),
    (dict(beta=math.nan), "beta"), (dict(c=-0.1), "c"), (dict(n_r=4), "n_r"),
    (dict(profile="box"), "profile"), (dict(profile=lambda r: r), "domain"),
    (dict(domain=(0.9, 0.8)), "domain"), (dict(domain=(0.8, 0.85, 0.9)), "domain"),
    (dict(bc="periodic"), "bc"), (dict(profile=("lbp", -1.0)), "profile"),
    (dict(profile=lambda r: r - 0.85, domain=(0.8, 0.9)), "profile"),
])
def test_bad_input_names_the_argument(kwargs, name):
    kw = dict(m=1, n_r=16)
    kw.update(kwargs)
    m = kw.pop("m")
    with pytest.raises(ValueError, match=name):
        G.fastest_mode(m, **kw)


def test_bad_spectrum_input():
    with pytest.raises(ValueError, match="m_values"):
        G.growth_spectrum([])
    with pytest.raises(ValueError, match="n_max"):
        G.fastest_mode(1, n_r=16, n_max=20)
    with pytest.raises(ValueError, match="spectra"):
        G.plot_growth_spectrum({})


def _local_max_rate(nu, zeta, omega):
    """Fastest growth of the axisymmetric pressureless shearing sheet (Keplerian, beta = 0),
    written independently of the module: sigma = dSigma/Sigma, (u, v) the velocity,
    s sigma = -i k u; s u = 2 Omega v - (nu + zeta) k^2 u;
    s v = -(Omega/2) u - nu k^2 v - (3/2) i k nu Omega sigma; maximised over k."""
    best = -np.inf
    for k in np.logspace(0, 4, 1500):
        mat = np.array([[0, -1j * k, 0], [0, -(nu + zeta) * k**2, 2 * omega],
                        [-1.5j * k * nu * omega, -omega / 2, -nu * k**2]])
        best = max(best, np.linalg.eigvals(mat).real.max())
    return best


@pytest.mark.parametrize("zeta", [0.0, 1 / 3, 2.0])
def test_uniform_annulus_against_the_local_relation(zeta):
    """A steady 'uniform' annulus (Sigma0 ~ r^-1/2 on [0.8, 0.9], G M = 1e4): the global
    m = 0 rate is bounded by the local shearing-sheet maximum at the inner edge (where
    Omega, and so the local rate ~ 0.075 Omega, is largest) and has its sign: overstable
    for zeta < nu, stable for zeta = 2 nu.  It does not reach the local value (measured:
    0.77 of it for zeta = 0, 0.54 for 1/3): Omega varies by 3 % over one overstable
    wavelength, which detunes a global mode; the bound, not equality, is what is tested."""
    nu, gm = ANNULUS.nu, 1e4
    g = G.fastest_mode(0, profile=lambda r: r**-0.5, domain=(0.8, 0.9), nu=nu, gm=gm,
                       zeta_over_nu=zeta, n_r=64)
    local = _local_max_rate(nu, zeta * nu, math.sqrt(gm) * 0.8**-1.5)
    if zeta < 1:
        assert g.converged and 0.5 * local < g.rate <= local
    else:
        # stable; not "converged": real eigenvalues creep up to 0 from below as n_r grows
        # (-0.17, -0.011, -0.002 at n_r = 64, 128, 192: the neutral orbit-shift family
        # of the inviscid problem), so a finer grid always has a slightly faster one
        assert local <= 0 and g.rate <= 1e-9


def test_isothermal_pressure_enters():
    """c > 0 (isothermal) enters the background rotation and the perturbation.  At the
    overstable wavelength (k ~ 400) c k / Omega = 0.16 for c = 0.05, so pressure lowers
    the m = 1 rate (measured 4.8 %); the change goes as c^2, so c = 0.005 moves it by
    < 1e-3."""
    g0 = G.fastest_mode(1, gm=1e4, zeta_over_nu=0.0, n_r=48)
    g1 = G.fastest_mode(1, gm=1e4, zeta_over_nu=0.0, n_r=48, c=0.005)
    g2 = G.fastest_mode(1, gm=1e4, zeta_over_nu=0.0, n_r=48, c=0.05)
    assert g1.converged and g2.converged
    assert g1.rate == pytest.approx(g0.rate, rel=1e-3)
    assert g2.rate < g0.rate * 0.99


def test_continuity_forms_agree_only_on_a_steady_background():
    """'absolute' (dSigma perturbed about a frozen Sigma0) differs from the default 'log'
    form by q d ln Sigma0/dt: identical on the steady r^-1/2 ring (d ln Sigma0/dt = 0 to
    round-off), different on the spreading Gaussian -- there the m = 1 eccentric rate of
    the SPH stress changes sign (measured 1.85e-4 log, -5.7e-4 absolute): a rate below the
    spreading rate is not decided by a frozen profile."""
    kw = dict(profile=lambda r: r**-0.5, domain=(0.8, 0.9), gm=1e4, zeta_over_nu=0.0,
              n_r=48)
    a = G.fastest_mode(1, **kw)
    b = G.fastest_mode(1, continuity="absolute", **kw)
    assert a.rate == pytest.approx(b.rate, rel=1e-9)
    log = G.fastest_mode(1, gm=1e4, zeta_over_nu=2.0, n_r=48)
    ab = G.fastest_mode(1, gm=1e4, zeta_over_nu=2.0, n_r=48, continuity="absolute")
    assert log.slower_than_spreading and abs(log.rate - ab.rate) > abs(log.rate)
    with pytest.raises(ValueError, match="continuity"):
        G.fastest_mode(1, n_r=16, continuity="mass")
