"""Vectorised SPH forces against an explicit double loop, and their symmetries."""
import math

import mpmath
import numpy as np
import pytest
from sph_reference import FIXED_FORCE_OPTIONS, brute_force_accelerations, brute_force_pairs

from ringtheory import sph
from ringtheory.sph.forces import sph_accelerations
from ringtheory.sph.neighbours import build_pairs


def _small_scene(seed=3, n=24, **kw):
    """Two noisy rings, random velocities: every pair geometry occurs."""
    rng = np.random.default_rng(seed)
    sc = sph.double_ring(1.5, n=n, radius=0.9, noise=0.02, seed=seed, **kw)
    v = sc.velocities + 0.05 * rng.standard_normal(sc.velocities.shape)
    m = sc.masses * rng.uniform(0.5, 1.5, sc.n)
    return sc.with_(velocities=v, masses=m)


OPTIONS = FIXED_FORCE_OPTIONS


@pytest.mark.parametrize("opts", OPTIONS, ids=[str(o) for o in OPTIONS])
def test_vectorised_forces_match_double_loop(opts):
    sc = _small_scene(**opts)
    pairs = build_pairs(sc.positions, sc.support * sc.h, 0.5 * sc.h)
    acc, rho = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs, **sc.physics())
    acc_bf, rho_bf = brute_force_accelerations(sc.positions, sc.velocities, sc.masses,
                                               **sc.physics())
    # the two differ only in the order of summation: round-off, ~1e-15 relative
    np.testing.assert_allclose(rho, rho_bf, rtol=1e-12, atol=0)
    scale = np.abs(acc_bf).max()
    np.testing.assert_allclose(acc, acc_bf, rtol=0, atol=1e-12 * scale)
    # viscous/pressure part alone, on its own scale (gravity dominates acc)
    a_sph, _ = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs,
                                 **sc.physics(), gravity=False)
    a_sph_bf, _ = brute_force_accelerations(sc.positions, sc.velocities, sc.masses,
                                            **sc.physics(), gravity=False)
    assert np.abs(a_sph_bf).max() > 0
    np.testing.assert_allclose(a_sph, a_sph_bf, rtol=0, atol=1e-12 * np.abs(a_sph_bf).max())


def test_pair_list_is_complete_and_skin_reuse_is_safe():
    sc = _small_scene()
    cut = sc.support * sc.h
    pl = build_pairs(sc.positions, cut, 0.5 * sc.h)
    got = set(zip(pl.i.tolist(), pl.j.tolist()))
    want = set(map(tuple, brute_force_pairs(sc.positions, cut + 0.5 * sc.h).tolist()))
    assert got == want
    # advect by Kepler rotation for a time tau and jiggle: while the
    # documented criterion says valid, every pair within the cut is listed
    rng = np.random.default_rng(0)
    rho = np.hypot(*sc.positions.T)
    results = {}
    for tau in (0.0, 0.002, 0.005, 0.02, 0.5):
        th = rho ** -1.5 * tau
        c, s = np.cos(th), np.sin(th)
        x = np.stack((c * sc.positions[:, 0] - s * sc.positions[:, 1],
                      s * sc.positions[:, 0] + c * sc.positions[:, 1]), axis=1)
        x += rng.uniform(-1, 1, x.shape) * 0.1 * sc.h / math.sqrt(2)
        valid = pl.valid_for(x, tau)
        need = set(map(tuple, brute_force_pairs(x, cut).tolist()))
        if valid:
            assert need <= got, tau
        results[tau] = valid
    # small jiggles keep it valid; half a time unit of shear does not
    assert results[0.0] and results[0.002] and not results[0.5], results
    # a displacement larger than skin/2 invalidates it at once
    x = np.array(sc.positions)
    x[0] += 0.3 * sc.h
    assert not pl.valid_for(x, 0.0)


def test_viscous_force_conserves_momenta_to_round_off():
    sc = _small_scene()
    pairs = build_pairs(sc.positions, sc.support * sc.h, 0.5 * sc.h)
    a, _ = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs, **sc.physics(),
                             gravity=False)
    m = sc.masses
    scale = np.sum(m * np.hypot(*a.T))
    x = sc.positions
    # sum m a = 0 and sum m x cross a = 0: pairwise antisymmetric, central forces
    assert np.abs(m @ a).max() < 1e-14 * scale
    torque = np.sum(m * (x[:, 0] * a[:, 1] - x[:, 1] * a[:, 0]))
    assert abs(torque) < 1e-14 * scale


def test_ring_density_is_paper_epsilon():
    # rho_i h^2 / m = epsilon = (1/pi) sum_j exp(-r_ij^2/h^2) for an equal-mass ring
    sc = sph.ring(n=200, radius=0.9)
    rho = sph.summation_density(sc.positions, sc.masses,
                                build_pairs(sc.positions, sc.support * sc.h, 0.0), sc.h)
    eps = rho * sc.h ** 2 / sc.masses
    n, a = 200, 0.9
    d = 2 * a * np.sin(np.pi * np.arange(n) / n)        # chord lengths, j = i + 0..n-1
    direct = np.exp(-(d / sc.h) ** 2)[d < sc.support * sc.h].sum() / np.pi
    np.testing.assert_allclose(eps, direct, rtol=1e-13)
    np.testing.assert_allclose(eps, sc.params["epsilon"], rtol=1e-13)


def test_unperturbed_ring_has_zero_viscous_force():
    # v_ij . r_ij = 0 exactly for rigid circular motion: the force is round-off
    sc = sph.ring(n=200, radius=0.9)
    pairs = build_pairs(sc.positions, sc.support * sc.h, 0.5 * sc.h)
    a_visc, _ = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs,
                                  **sc.physics(), gravity=False)
    # one pair term has size ~ alpha c (m/rho) |v| |grad W|; compare with it
    pair_scale = sc.alpha * sc.c * sc.h ** 2 / sc.params["epsilon"] * (2 / sc.h) / (np.pi * sc.h ** 2)
    assert np.abs(a_visc).max() < 1e-13 * pair_scale
    # and a perturbed ring does feel it, at the pair scale
    sc2 = sph.ring(n=200, radius=0.9, noise=1e-3, seed=1)
    sc2 = sc2.with_(velocities=sc2.velocities * (1 + 1e-3 * np.cos(np.arange(200)))[:, None])
    a2, _ = sph_accelerations(sc2.positions, sc2.velocities, sc2.masses, pairs, **sc2.physics(),
                              gravity=False)
    assert np.abs(a2).max() > 1e-6 * pair_scale


@pytest.mark.parametrize("support", [2.0, 3.0, 4.0])
def test_truncation_cost_matches_quadrature(support):
    cost = sph.truncation_cost(support)
    # kernel mass outside R h, by 30-digit quadrature of 2 pi r W(r) with h = 1
    with mpmath.workdps(30):
        tail = mpmath.quad(lambda r: 2 * r * mpmath.exp(-r * r), [support, mpmath.inf])
        # viscosity moment int r^3 exp(-r^2) dr, tail over total
        m3 = lambda a, b: mpmath.quad(lambda r: r ** 3 * mpmath.exp(-r * r), [a, b])
        visc = m3(support, mpmath.inf) / m3(0, mpmath.inf)
    # closed forms in double precision: agreement to a few ulp
    np.testing.assert_allclose(cost["missing_mass"], float(tail), rtol=1e-13)
    np.testing.assert_allclose(cost["missing_viscosity"], float(visc), rtol=1e-13)


@pytest.mark.parametrize("support", [2.0, 3.0])
def test_truncated_viscous_force_loses_the_predicted_share_of_nu(support):
    """Continuum check: shear flow v_y = x^2 on a fine lattice gives a_y = 2 nu,
    nu = alpha h c / 8, times (1 - missing_viscosity) when the kernel is cut."""
    h, dxl = 1.0, 0.05
    g = np.arange(-7.0, 7.0 + dxl / 2, dxl)
    X, Y = np.meshgrid(g, g, indexing="ij")
    pos = np.stack((X.ravel(), Y.ravel()), axis=1)
    vel = np.stack((np.zeros(len(pos)), pos[:, 0] ** 2), axis=1)
    k0 = np.argmin(np.hypot(*pos.T))
    alpha, c = 1.0, 1.0
    out = {}
    for R in (support, 6.5):
        d = pos - pos[k0]
        r2 = np.sum(d * d, axis=1)
        sel = (r2 > 0) & (r2 < (R * h) ** 2)
        W = np.exp(-r2[sel] / h ** 2) / (np.pi * h ** 2)
        vr = np.sum((vel[k0] - vel[sel]) * d[sel], axis=1)
        # m_j / rho_j = lattice cell area (the continuum limit), eta = 0
        a = np.sum((dxl ** 2) * alpha * c * h * (vr / r2[sel])[:, None]
                   * (-2 * d[sel] / h ** 2) * W[:, None], axis=0)
        out[R] = a
    nu = alpha * h * c / 8
    # the untruncated lattice sum reproduces 2 nu to the lattice's accuracy
    # (spacing h/20; the integrand x^2 y^2/r^2 has a kink at r = 0, so the
    # lattice sum converges algebraically: 1.2e-6 measured)
    np.testing.assert_allclose(out[6.5][1], 2 * nu, rtol=1e-5)
    ratio = out[support][1] / out[6.5][1]
    np.testing.assert_allclose(1 - ratio, sph.truncation_cost(support)["missing_viscosity"],
                               rtol=2e-2)  # the lattice resolves the sharp cut to ~1 %


def test_paper_radius_of_influence_2h_is_not_the_gaussian_support():
    """Section 3 calls 2h "the radius of influence of the SPH kernel".  For the
    Gaussian, pairs beyond 2h still carry 1.8 % of the kernel's mass and 9.2 %
    of the continuum shear viscosity (5e^-4); the lattice check above confirms
    the viscosity share to 2 %.  Stated, with the integrator's 4h cut for contrast."""
    at2 = sph.truncation_cost(2.0)
    np.testing.assert_allclose(at2["missing_mass"], math.exp(-4), rtol=1e-15)
    np.testing.assert_allclose(at2["missing_viscosity"], 5 * math.exp(-4), rtol=1e-15)
    assert at2["missing_viscosity"] > 0.09
    assert sph.truncation_cost(sph.KERNEL_SUPPORT)["missing_viscosity"] < 2e-6


def test_reused_pair_lists_never_miss_a_pair_during_a_run():
    """Along a shearing annulus run (Pringle's v_r, differential rotation), the
    force from the reused skin list equals the force from a fresh list without
    skin at every step, to round-off: no interacting pair was ever missing."""
    from ringtheory.sph.integrator import _ensure_forces, step

    sc = sph.annulus(n_rings=5, n_particles=600)
    st = sph.initial_state(sc)
    _ensure_forces(st, 0.5)
    dt = sph.stability_limits(sc)["dt_default"]
    reused = 0
    for _ in range(60):
        before = st.pairs
        step(st, dt)
        st.time += dt
        reused += st.pairs is before
        fresh = build_pairs(st.positions, sc.support * sc.h, 0.0)
        a_fresh, _ = sph_accelerations(st.positions, st.velocities, sc.masses, fresh,
                                       **sc.physics(), gravity=False)
        a_list, _ = sph_accelerations(st.positions, st.velocities, sc.masses, st.pairs,
                                      **sc.physics(), gravity=False)
        np.testing.assert_allclose(a_list, a_fresh, rtol=0, atol=1e-12 * np.abs(a_fresh).max())
    assert reused > 10          # the lists were in fact reused


def test_pairs_are_sorted_and_unsorted_lists_are_accepted():
    """The force reads the pairs in (i, j) order; a list in any other order
    (an older snapshot, a hand-made list) is sorted on construction."""
    sc = _small_scene()
    pl = build_pairs(sc.positions, sc.support * sc.h, 0.5 * sc.h)
    key = pl.i * sc.n + pl.j
    assert np.all(np.diff(key) > 0)
    rng = np.random.default_rng(1)
    perm = rng.permutation(len(pl.i))
    shuffled = sph.PairList(i=pl.i[perm], j=pl.j[perm], reference=pl.reference,
                            cutoff=pl.cutoff, skin=pl.skin)
    assert np.array_equal(shuffled.i, pl.i) and np.array_equal(shuffled.j, pl.j)


def test_chunked_threaded_force_is_identical_to_serial(monkeypatch):
    """Many chunks, 1 or 3 threads: each chunk sums into its own output and the
    outputs are added in chunk order, so the result is the same bit for bit
    (this is what keeps a resumed run identical whatever the thread count),
    and it still matches the double loop."""
    from ringtheory.sph import neighbours

    sc = _small_scene(n=40, beta=1.0, pressure=True)
    monkeypatch.setattr(neighbours, "CHUNK_PAIRS", 37)
    pairs = build_pairs(sc.positions, sc.support * sc.h, 0.5 * sc.h)
    assert len(pairs.chunks()) > 5
    a1, r1 = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs, **sc.physics(),
                               threads=1)
    a3, r3 = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs, **sc.physics(),
                               threads=3)
    assert np.array_equal(a1, a3) and np.array_equal(r1, r3)
    a_bf, rho_bf = brute_force_accelerations(sc.positions, sc.velocities, sc.masses,
                                             **sc.physics())
    np.testing.assert_allclose(r1, rho_bf, rtol=1e-12, atol=0)
    np.testing.assert_allclose(a1, a_bf, rtol=0, atol=1e-12 * np.abs(a_bf).max())
    # the pair masses are kept per list, and recomputed when the masses change
    m2 = sc.masses * 1.5
    a2, _ = sph_accelerations(sc.positions, sc.velocities, m2, pairs, **sc.physics())
    a2_bf, _ = brute_force_accelerations(sc.positions, sc.velocities, m2, **sc.physics())
    np.testing.assert_allclose(a2, a2_bf, rtol=0, atol=1e-12 * np.abs(a2_bf).max())


def test_radial_drift_keeps_a_spreading_flow_listed():
    """The model flow includes a radial drift fitted at build time.  A flow
    expanding radially (v_r = g0 + g1 r, as Pringle's v_r of the annulus) keeps
    its list valid far longer than with Kepler rotation alone, and while the
    criterion says valid, every pair within the cut is listed."""
    from ringtheory.sph.neighbours import radial_drift

    sc = sph.annulus(n_rings=5, n_particles=600)
    # h a third of the default: the drift, not the shear over the support, then
    # limits the Kepler-only list (as at the paper's resolution)
    sc = sph.annulus(n_rings=5, n_particles=600, h=sc.h / 3)
    x0, v0 = sc.positions, sc.velocities
    g0, g1 = radial_drift(x0, v0)
    r0 = np.hypot(*x0.T)
    vr0 = (x0[:, 0] * v0[:, 0] + x0[:, 1] * v0[:, 1]) / r0
    # Pringle's v_r of the Gaussian annulus is linear in r to ~1e-5 of its range
    np.testing.assert_allclose(g0 + g1 * r0, vr0, atol=1e-3 * np.abs(vr0).max())
    cut, skin = sc.support * sc.h, 0.5 * sc.h
    with_drift = build_pairs(x0, cut, skin, velocities=v0)
    kepler_only = build_pairs(x0, cut, skin)
    got = set(zip(with_drift.i.tolist(), with_drift.j.tolist()))
    rng = np.random.default_rng(2)
    last = {"drift": 0.0, "kepler": 0.0}
    for tau in np.linspace(0.0, 0.2, 41):
        # exact model flow plus a small random jiggle
        x = with_drift.model_positions(tau) + rng.uniform(-1, 1, x0.shape) * 0.02 * sc.h
        for name, pl in (("drift", with_drift), ("kepler", kepler_only)):
            if pl.valid_for(x, tau):
                last[name] = tau
                if name == "drift":
                    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=2)
                    a, b = np.nonzero(np.triu(d2 < cut * cut, 1))
                    assert set(zip(a.tolist(), b.tolist())) <= got, tau
    # measured: valid to tau = 0.040 with the drift, 0.015 without
    assert last["drift"] > 2 * last["kepler"] > 0, last


def test_sheared_distance_bound_holds_for_kepler_rotated_pairs():
    """The rotation part of the pair-list validity bound, checked on 200,000 random pairs
    of an annulus (0.8 <= rho <= 0.9) at their worst: separations s from the list reach
    upward, every orientation, and shears up to a third of the list's limit."""
    from ringtheory.sph.neighbours import _sheared_distance_bound

    rng = np.random.default_rng(7)
    n = 200_000
    rho_min, rho_max, reach = 0.8, 0.9, 0.025
    ra = rng.uniform(rho_min, rho_max, n)
    phi = rng.uniform(0, 2 * np.pi, n)
    s = reach * rng.uniform(1.0, 3.0, n)
    psi = rng.uniform(0, 2 * np.pi, n)
    a = np.stack((ra * np.cos(phi), ra * np.sin(phi)), axis=1)
    b = a + s[:, None] * np.stack((np.cos(psi), np.sin(psi)), axis=1)
    rb = np.hypot(*b.T)
    inside = (rb >= rho_min) & (rb <= rho_max)
    a, b, s, ra, rb = a[inside], b[inside], s[inside], ra[inside], rb[inside]
    for tau in (0.01, 0.05, 0.15):
        shear = 1.5 * tau * rho_min ** -2.5 * rho_max

        def rotate(p, r):
            th = r ** -1.5 * tau
            c, sn = np.cos(th), np.sin(th)
            return np.stack((c * p[:, 0] - sn * p[:, 1], sn * p[:, 0] + c * p[:, 1]), axis=1)

        d = np.hypot(*(rotate(a, ra) - rotate(b, rb)).T)
        bound = np.array([_sheared_distance_bound(si, shear, rho_max - rho_min) for si in s])
        assert np.all(d >= bound * (1 - 1e-12)), tau
        if tau > 0.1:
            continue            # (shear 0.35: past any list's life; the bound still holds)
        # the bound is not loose where lists live (shear <= 0.14 on the paper's
        # annulus): some pair loses over 60 % of the distance it allows (measured 0.73
        # at tau = 0.05: the bound takes the shear rate at rho_min times rho_max, 1.12x
        # that of the pairs at rho_min, and pairs at 45 degrees to the radius lose
        # s * shear / 2 to first order, which is what it allows)
        assert np.max((s - d) / (s - bound)) > 0.6, tau


def test_pair_search_with_int64_keys_beyond_46340_particles():
    """Above n = 46340 (n^2 >= 2^31) the pair search sorts int64 keys instead of int32:
    both orders give every pair once, sorted by (i, j)."""
    from scipy.spatial import cKDTree

    from ringtheory.sph.neighbours import _sorted_pairs

    rng = np.random.default_rng(3)
    for n in (3000, 50_000):
        x = rng.uniform(0, 1, (n, 2))
        reach = 1.5 / n ** 0.5
        i, j = _sorted_pairs(x, reach)
        want = cKDTree(x).query_pairs(reach, output_type="ndarray")
        assert set(zip(i.tolist(), j.tolist())) == set(map(tuple, want.tolist()))
        assert len(i) == len(want) and np.all(i < j)
        key = i * n + j
        assert np.all(np.diff(key) > 0) and i.dtype == j.dtype == np.int64


def _whole_list_valid(pl, x, tau):
    """The pair-list criterion over the whole list (before the radial bands)."""
    from ringtheory.sph.neighbours import _sheared_distance_bound

    rho = np.hypot(*pl.reference.T)
    r0, r1 = rho.min(), rho.max()
    shear = 1.5 * abs(tau) * r0 ** -2.5 * r1
    if shear >= 1:
        return False
    g0, g1 = pl.drift
    kappa = min(1.0, 1 + tau * g1, 1 + tau * (g0 / r0 + g1), 1 + tau * (g0 / r1 + g1))
    miss = np.hypot(*(x - pl.model_positions(tau)).T).max()
    return kappa * _sheared_distance_bound(pl.cutoff + pl.skin, shear, r1 - r0) - 2 * miss > pl.cutoff


def test_radial_bands_keep_a_spread_list_and_never_miss_a_pair():
    """A spread Kepler disc with strays far inside and outside it (as the paper's
    annulus late in its run): the whole-list shear bound, L from the innermost
    radius times the outermost, rebuilds the list at once; the band-local bound
    keeps it several times longer, and while it says valid every pair within the
    cut is listed (brute force), for moving, jiggled particles."""
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(11)
    n_disc = 3000
    r = np.concatenate((rng.uniform(0.6, 1.0, n_disc), rng.uniform(0.25, 0.4, 20),
                        rng.uniform(1.6, 2.6, 20), [0.15]))
    phi = rng.uniform(0, 2 * np.pi, len(r))
    x0 = np.stack((r * np.cos(phi), r * np.sin(phi)), axis=1)
    v_r = 0.02 * (r - 0.8)              # a spreading drift, linear in r (the model's)
    v0 = np.stack((v_r * np.cos(phi) - r ** -0.5 * np.sin(phi),
                   v_r * np.sin(phi) + r ** -0.5 * np.cos(phi)), axis=1)
    cut, skin = 0.03, 0.006
    pl = build_pairs(x0, cut, skin, velocities=v0)
    listed = set(zip(pl.i.tolist(), pl.j.tolist()))
    last = {"bands": 0.0, "whole": 0.0}
    checked = 0
    for tau in np.linspace(0.0, 0.2, 81):
        # the model flow, plus a jiggle that grows with tau (epicycles), larger for strays
        amp = np.where(r < 0.5, 4.0, 1.0) * 0.02 * skin * (1 + 50 * tau)
        x = pl.model_positions(tau) + rng.uniform(-1, 1, x0.shape) * amp[:, None]
        if pl.valid_for(x, tau):
            last["bands"] = tau
            near = cKDTree(x).query_pairs(cut, output_type="ndarray")
            assert set(map(tuple, near.tolist())) <= listed, tau
            checked += 1
        if _whole_list_valid(pl, x, tau):
            last["whole"] = tau
            assert pl.valid_for(x, tau), tau      # the bands never rebuild sooner
    # measured: valid to tau = 0.0125 with the bands (about 5 steps of the paper's
    # annulus), only at tau = 0 over the whole list (L rho_max from 0.15^-2.5 times 2.6
    # is 83 times that of the disc alone)
    assert checked >= 5 and last["bands"] >= 0.01 > 4 * last["whole"], last
    # a displacement of 0.6 skin: a disc particle's band holds its neighbours, which may
    # have moved as far, so the list is refused at once (as over the whole list); the
    # innermost stray's band holds only it (its partners lie in other bands, which have
    # not moved), so its list stays valid, and still holds every pair within the cut
    tau = 0.01
    base = pl.model_positions(tau)
    assert pl.valid_for(base, tau)
    disc, stray = 0, int(np.argmin(r))
    order, starts, lo, hi, counts = pl._bands()
    assert counts[0] == 1 and order[0] == stray
    for k, want in ((disc, False), (stray, True)):
        x = base.copy()
        x[k] += 0.6 * skin
        assert pl.valid_for(x, tau) is want, k
        assert not _whole_list_valid(pl, x, tau)
        near = cKDTree(x).query_pairs(cut, output_type="ndarray")
        assert set(map(tuple, near.tolist())) <= listed


def test_pair_list_is_invalid_for_non_finite_positions():
    sc = _small_scene()
    pl = build_pairs(sc.positions, sc.support * sc.h, 0.5 * sc.h)
    for bad in (np.nan, np.inf):
        x = np.array(sc.positions)
        x[3, 0] = bad
        assert pl.valid_for(x, 0.0) is False
