"""The paper's scenes as data, and the diagnostics that read them."""
import math

import numpy as np
import pytest

from ringtheory import lattice, sph, spreading


def test_ring_geometry_and_defaults():
    sc = sph.ring()
    assert sc.n == 200 and sc.alpha == 0.07 and sc.c == 0.05
    r = np.hypot(*sc.positions.T)
    np.testing.assert_allclose(r, 0.9, rtol=1e-15)
    # equally spaced, default h = spacing, eta^2 = 0.01 h^2
    np.testing.assert_allclose(sc.h, 2 * math.pi * 0.9 / 200, rtol=1e-15)
    np.testing.assert_allclose(sc.eta2, 0.01 * sc.h ** 2, rtol=1e-15)
    # circular Keplerian velocity v = a^{-1/2}, tangential
    np.testing.assert_allclose(np.hypot(*sc.velocities.T), 0.9 ** -0.5, rtol=1e-14)
    np.testing.assert_allclose(np.sum(sc.positions * sc.velocities, axis=1), 0, atol=1e-15)
    assert np.all(sph.eccentricities(sc) < 1e-14)
    with pytest.raises(ValueError):
        sc.positions[0, 0] = 1.0          # scenes are data: read-only arrays


def test_ring_epsilon_matches_lattice_module():
    for h_over in (0.787, 1.0):
        sc = sph.ring(n=200, radius=0.9, h=h_over * 2 * math.pi * 0.9 / 200)
        eps = lattice.ring_epsilon(200, sc.h / 0.9)
        # the sph sum stops at KERNEL_SUPPORT = 4 h: for h = spacing the first
        # lost neighbour (5 spacings) weighs e^-25 = 1.4e-11 (measured 9e-12)
        np.testing.assert_allclose(sc.params["epsilon"], eps, rtol=1e-10)
    # the paper's epsilon ~ 4/9 corresponds to h ~ 0.79 spacing
    sc = sph.ring(h=0.787 * 2 * math.pi * 0.9 / 200)
    assert abs(sc.params["epsilon"] - 4 / 9) < 0.01


def test_noise_is_seeded_locally_and_relative():
    a = sph.ring(noise=1e-3, seed=5)
    b = sph.ring(noise=1e-3, seed=5)
    c = sph.ring(noise=1e-3, seed=6)
    assert np.array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, c.positions)
    _, q, sigma = sph.ring_displacements(a)
    # q and sigma ~ noise * N(0,1): RMS within 15 % of 1e-3 for 200 samples
    assert abs(np.std(q) / 1e-3 - 1) < 0.15 and abs(np.std(sigma) / 1e-3 - 1) < 0.15
    # ring width = a * rms(q - mean q)
    np.testing.assert_allclose(sph.ring_width(a, 0), 0.9 * np.std(q * 0.9) / 0.9 * 1, rtol=1e-10)


def test_double_ring_separation_in_units_of_h():
    sc = sph.double_ring(3.0, n=100, radius=0.9)
    h = sc.h
    r = np.hypot(*sc.positions.T)
    inner, outer = r[sc.ring_index == 0], r[sc.ring_index == 1]
    np.testing.assert_allclose(outer.mean() - inner.mean(), 3.0 * h, rtol=1e-12)
    np.testing.assert_allclose(0.5 * (outer.mean() + inner.mean()), 0.9, rtol=1e-14)
    np.testing.assert_allclose(sph.ring_width(sc), [0, 0], atol=1e-15)


def test_annulus_paper_case_counts_and_surface_density():
    sc = sph.annulus()
    p = sc.params
    assert sc.n == 22420 and p["n_rings"] == 21 and len(p["n_per_ring"]) == 21
    # uniform number density: particles per ring proportional to radius
    counts = np.array(p["n_per_ring"])
    share = 22420 * sc.ring_radii / sc.ring_radii.sum()
    assert np.all(np.abs(counts - share) < 1)
    # the operator's nu = (alpha h c / 8) f(eta^2/h^2) (3.5 h cut) is the asked 2.5e-4 with
    # the documented choice h = 1.5 dr, alpha = 1; the paper's alpha h c / 8 is 2.5e-4 / f
    from ringtheory.viscous_stress import sph_viscosity, viscosity_factor

    assert sph_viscosity(sc.alpha, sc.c, sc.h, sc.eta2, sc.support) == pytest.approx(
        2.5e-4, rel=1e-14)
    np.testing.assert_allclose(sc.alpha * sc.h * sc.c / 8,
                               2.5e-4 / viscosity_factor(0.01, support=3.5), rtol=1e-14)
    assert sc.h == pytest.approx(1.5 * 0.1 / 21)
    # binned Sigma on the ring cells equals eq. (1) at the cell centres (exactly:
    # each cell's area is 2 pi r_k dr), normalised to peak 1 like the spreading module
    r, S = sph.binned_surface_density(sc)
    want = spreading.initial_surface_density(r, r0=0.85, l=0.025, r1=0.8, r2=0.9)
    # round-off of ~1000-term mass sums and annulus areas: measured 4e-12
    np.testing.assert_allclose(S, want, rtol=1e-10)
    # velocities: Keplerian azimuthal plus Pringle's v_r
    x, v = sc.positions, sc.velocities
    rr = np.hypot(*x.T)
    vr = np.sum(x * v, axis=1) / rr
    vphi = (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]) / rr
    np.testing.assert_allclose(vphi, rr ** -0.5, rtol=1e-13)
    np.testing.assert_allclose(vr, spreading.initial_radial_velocity(rr, nu=2.5e-4, r0=0.85,
                                                                     l=0.025), rtol=1e-9,
                               atol=1e-15)


def test_small_annulus_mass_and_angular_momentum_in_a_run():
    sc = sph.annulus(n_rings=5, n_particles=600)
    st = sph.run(sc, 0.2, progress=False)
    assert sph.total_mass(st) == sph.total_mass(sc)
    np.testing.assert_allclose(sph.angular_momentum(st), sph.angular_momentum(sc), rtol=1e-13)


def _azimuthal_viscous_force_ratio(sc):
    """Per-ring mean SPH azimuthal viscous acceleration over the continuum
    (1/(Sigma r^2)) d/dr(nu Sigma r^3 dOmega/dr) of a Keplerian disc, at t = 0."""
    from ringtheory.sph.forces import sph_accelerations
    from ringtheory.sph.neighbours import build_pairs

    p = sc.params
    pl = build_pairs(sc.positions, sc.support * sc.h, 0.0)
    a, _ = sph_accelerations(sc.positions, sc.velocities, sc.masses, pl, **sc.physics(),
                             gravity=False)
    x = sc.positions
    r = np.hypot(*x.T)
    aphi = (x[:, 0] * a[:, 1] - x[:, 1] * a[:, 0]) / r
    R = sc.ring_radii
    nu, r0, l = p["nu"], p["r0"], p["l"]
    # d/dr (Sigma r^{1/2}) analytically for the Gaussian
    S = np.exp(-((R - r0) / l) ** 2)
    dS = S * (0.5 * R ** -0.5 - 2 * (R - r0) / l ** 2 * R ** 0.5)
    F = -1.5 * nu * dS / (S * R ** 2)
    per_ring = np.array([aphi[sc.ring_index == k].mean() for k in range(len(R))])
    mid = slice(len(R) // 2 - 5, len(R) // 2 + 6)          # the well-resolved centre
    return per_ring[mid] / F[mid]


@pytest.mark.parametrize("h_over_dr, lo, hi", [(1.0, 0.86, 0.93), (1.5, 0.97, 1.09)])
def test_annulus_viscosity_against_continuum_torque(h_over_dr, lo, hi):
    """The scene's c gives the SPH operator's continuum nu = (alpha h c / 8) f the asked
    value (ringtheory.viscous_stress); the discrete annulus with h = dr carries only
    0.88-0.91 of the continuum viscous torque (the spacing is not << h), h = 1.5 dr (the
    default) 0.99-1.07.  Measured ranges over the central rings; the bounds allow ~2 %
    either side."""
    sc = sph.annulus(radial_velocity=False, h=h_over_dr * 0.1 / 21)
    ratio = _azimuthal_viscous_force_ratio(sc)
    assert lo < ratio.min() and ratio.max() < hi, ratio


def test_square_lattice_viscosity_at_h_equal_spacing():
    """nu = alpha h c / 8 (section 2) needs spacing << h: the shear flow
    v_y = x^2 on a square lattice gives a_y = 2 nu_eff with nu_eff / nu =
    0.80 at spacing h, 0.95 at 0.7 h and 0.99 at 0.1 h (eta^2 = 0.01 h^2
    removes the last 1 %)."""
    h = 1.0
    out = {}
    for dxl in (1.0, 0.1):
        g = np.arange(-int(7 / dxl) * dxl, 7 + dxl / 2, dxl)
        X, Y = np.meshgrid(g, g, indexing="ij")
        pos = np.stack((X.ravel(), Y.ravel()), axis=1)
        vel = np.stack((np.zeros(len(pos)), pos[:, 0] ** 2), axis=1)
        k0 = np.argmin(np.hypot(*pos.T))
        d = pos - pos[k0]
        r2 = np.sum(d * d, axis=1)
        sel = (r2 > 0) & (r2 < 36)
        W = np.exp(-r2[sel]) / np.pi
        vr = np.sum((vel[k0] - vel[sel]) * d[sel], axis=1)
        a = np.sum(dxl ** 2 * h * (vr / (r2[sel] + 0.01))[:, None] * (-2 * d[sel]) * W[:, None],
                   axis=0)
        out[dxl] = a[1] / (2 * h / 8)
    assert 0.78 < out[1.0] < 0.82, out
    assert 0.985 < out[0.1] < 0.995, out


def test_fourier_amplitudes_recover_a_planted_mode():
    n, a = 64, 0.9
    sc = sph.ring(n=n, radius=a)
    th = sc.theta0
    A, B, k = 2e-4 * np.exp(0.3j), 5e-4 * np.exp(-1.1j), 7
    q = np.real(A * np.exp(1j * k * th))
    s = np.real(B * np.exp(1j * k * th)) + 1e-4 * np.cos(n // 2 * th)
    r = a * (1 + q)
    pos = np.stack((r * np.cos(th + s), r * np.sin(th + s)), axis=1)
    fa = sph.fourier_amplitudes(sc.with_(positions=pos))
    # q is recovered exactly by the DFT; sigma is exact too (angles are exact)
    np.testing.assert_allclose(fa.A[k], A, rtol=1e-10)
    np.testing.assert_allclose(fa.B[k], B, rtol=1e-10)
    np.testing.assert_allclose(fa.B[n // 2], 1e-4, rtol=1e-9)
    others = np.delete(np.abs(fa.A), k)
    assert others.max() < 1e-12


def test_eccentricity_energy_momentum_of_known_orbits():
    e = 0.4
    rp = 1 - e
    sc = sph.Scene("k", [[rp, 0.0], [0, -2.0]], [[0.0, math.sqrt((1 + e) / rp)], [0.5, 0.0]],
                   [1.0, 2.0], h=0.01, alpha=0.0, c=0.0, eta2=0.0)
    ecc = sph.eccentricities(sc)
    np.testing.assert_allclose(ecc[0], e, rtol=1e-14)
    # second orbit: r = 2, v = 0.5 tangential; e = |v^2 r - 1| = 0.5 at apocentre
    np.testing.assert_allclose(ecc[1], 0.5, rtol=1e-14)
    E = sph.energy(sc)
    np.testing.assert_allclose(E, 1.0 * (-0.5) + 2.0 * (0.125 - 0.5), rtol=1e-14)
    np.testing.assert_allclose(sph.linear_momentum(sc), [1.0, math.sqrt((1 + e) / rp)],
                               rtol=1e-14)
    np.testing.assert_allclose(sph.angular_momentum(sc),
                               rp * math.sqrt((1 + e) / rp) + 2.0 * (0 - (-2.0) * 0.5),
                               rtol=1e-14)


@pytest.mark.parametrize("k", [50, 100])
def test_seeded_eigenmode_grows_at_the_linear_rate(k):
    """The ring seeded with linear eigenmode k (ringtheory.spectrum, model "full")
    grows in the SPH run at the predicted rate (a short check; the 1 % measurement
    belongs to ringtheory.growth_measurement)."""
    sc = sph.ring(n=200, mode=k, amplitude=1e-7)
    rate = sc.params["mode_growth_rate"]
    a0 = abs(sph.fourier_amplitudes(sc).B[k])
    st = sph.run(sc, 2.0, progress=False)
    a1 = abs(sph.fourier_amplitudes(st).B[k])
    measured = math.log(a1 / a0) / st.time
    # one seeded mode, amplitude 1e-7 (nonlinear terms ~1e-7 relative); the
    # other roots of the same k were not excited; dt = period/200 errors
    # O((Omega dt)^2) ~ 1e-3: measured 0.1 %
    np.testing.assert_allclose(measured, rate, rtol=5e-3)


@pytest.mark.parametrize("bad", [dict(n=1), dict(n=2.5), dict(radius=-1.0), dict(h=0.0),
                                 dict(alpha=float("nan")), dict(noise=-1.0), dict(mode=0),
                                 dict(mode=200), dict(seed=-3), dict(eta2=-1.0)])
def test_ring_rejects_bad_input(bad):
    name = list(bad)[0]
    with pytest.raises(ValueError, match=name):
        sph.ring(**bad)


def test_scene_rejects_bad_arrays():
    with pytest.raises(ValueError, match="positions"):
        sph.Scene("x", [[0.0, np.nan]], [[0, 1]], [1.0], h=0.1, alpha=0, c=0, eta2=0)
    with pytest.raises(ValueError, match="velocities"):
        sph.Scene("x", [[1.0, 0]], [[0, 1, 2]], [1.0], h=0.1, alpha=0, c=0, eta2=0)
    with pytest.raises(ValueError, match="masses"):
        sph.Scene("x", [[1.0, 0]], [[0, 1]], [-1.0], h=0.1, alpha=0, c=0, eta2=0)
    with pytest.raises(ValueError, match="separation"):
        sph.double_ring(0.0)
    with pytest.raises(ValueError, match="n_particles"):
        sph.annulus(n_rings=5, n_particles=3)


@pytest.mark.parametrize("kw", [dict(n=200, radius=0.9, h=0.02217, alpha=0.07, c=0.05, k=100),
                                dict(n=60, radius=1.1, h=0.1, alpha=0.1, c=0.08, k=7,
                                     eta2=2e-4, gm=2.5, model="paper")])
def test_ring_seeded_with_the_callers_eigenmode_is_bit_identical(kw):
    """ring(eigenmode=em) (the measurement's path) gives the scene ring(mode=k) computes."""
    from ringtheory.spectrum import eigenmode

    kw = dict(kw)
    k, model, gm, eta2 = kw.pop("k"), kw.pop("model", "full"), kw.pop("gm", 1.0), kw.pop("eta2", None)
    n, radius, h, alpha, c = (kw[x] for x in ("n", "radius", "h", "alpha", "c"))
    em = eigenmode(n, radius, h, alpha, c, k, eta2=eta2, model=model, gm=gm)
    build = dict(h=h, alpha=alpha, c=c, eta2=eta2, mode=k, amplitude=1e-7, mode_model=model,
                 gm=gm)
    own = sph.ring(n, radius, **build)
    held = sph.ring(n, radius, eigenmode=em, **build)
    for a in ("positions", "velocities", "masses", "theta0"):
        assert np.array_equal(getattr(own, a), getattr(held, a)), a
    assert own.params_json() == held.params_json()
    # mode defaults to the eigenmode's k
    assert sph.ring(n, radius, eigenmode=em, **{**build, "mode": None}).params_json() == \
        own.params_json()


def test_ring_refuses_another_rings_eigenmode():
    from ringtheory.spectrum import eigenmode

    em = eigenmode(40, 0.9, 0.14, 0.07, 0.05, 5)
    with pytest.raises(ValueError, match="eigenmode is not this ring's: its n is 40, the ring's "
                                         "n is 41"):
        sph.ring(41, 0.9, h=0.14, eigenmode=em)
    with pytest.raises(ValueError, match="its k is 5, the ring's mode is 6"):
        sph.ring(40, 0.9, h=0.14, mode=6, eigenmode=em)
    with pytest.raises(ValueError, match="its model is 'full', the ring's mode_model is 'paper'"):
        sph.ring(40, 0.9, h=0.14, mode_model="paper", eigenmode=em)
    with pytest.raises(ValueError, match="eigenmode must be a ringtheory.spectrum.Eigenmode"):
        sph.ring(40, 0.9, eigenmode=5)
