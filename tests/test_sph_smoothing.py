"""Adaptive smoothing lengths: the h solve, the per-particle-h forces, runs and resumes."""
import math

import numpy as np
import pytest
from sph_reference import (
    FORCE_OPTIONS,
    brute_force_accelerations,
    brute_force_adaptive_accelerations,
    brute_force_number_density,
    brute_force_pairs,
)

from ringtheory import sph
from ringtheory.sph.forces import sph_accelerations
from ringtheory.sph.neighbours import build_pairs
from ringtheory.sph.smoothing import (
    H_CAP,
    H_TOLERANCE,
    adaptive_accelerations,
    build_adaptive_pairs,
    number_density,
    solve_smoothing_lengths,
)


def _noisy_scene(seed=3, n=24, smoothing="adaptive", **kw):
    """Two noisy rings, random velocities and masses: every pair geometry occurs."""
    rng = np.random.default_rng(seed)
    sc = sph.double_ring(1.5, n=n, radius=0.9, noise=0.02, seed=seed, smoothing=smoothing, **kw)
    v = sc.velocities + 0.05 * rng.standard_normal(sc.velocities.shape)
    m = sc.masses * rng.uniform(0.5, 1.5, sc.n)
    return sc.with_(velocities=v, masses=m)


def _small_annulus(smoothing="adaptive", **kw):
    return sph.annulus(5, 600, smoothing=smoothing, **kw)


OPTIONS = FORCE_OPTIONS


@pytest.mark.parametrize("opts", OPTIONS, ids=[str(o) for o in OPTIONS])
def test_adaptive_forces_match_double_loop(opts):
    sc = _noisy_scene(**opts)
    rng = np.random.default_rng(5)
    hs = sc.h * rng.uniform(0.6, 1.8, sc.n)        # h_i far from equal
    pl = build_adaptive_pairs(sc.positions, hs, sc.support, 0.5)
    phys = sc.physics()
    acc, rho = adaptive_accelerations(sc.positions, sc.velocities, sc.masses, pl, hs, **phys)
    acc_bf, rho_bf = brute_force_adaptive_accelerations(sc.positions, sc.velocities, sc.masses,
                                                        hs, **phys)
    # the two differ only in the order of summation: round-off, ~1e-15 relative
    np.testing.assert_allclose(rho, rho_bf, rtol=1e-12, atol=0)
    np.testing.assert_allclose(acc, acc_bf, rtol=0, atol=1e-12 * np.abs(acc_bf).max())
    a_sph, _ = adaptive_accelerations(sc.positions, sc.velocities, sc.masses, pl, hs, **phys,
                                      gravity=False)
    a_bf, _ = brute_force_adaptive_accelerations(sc.positions, sc.velocities, sc.masses, hs,
                                                 **phys, gravity=False)
    assert np.abs(a_bf).max() > 0
    np.testing.assert_allclose(a_sph, a_bf, rtol=0, atol=1e-12 * np.abs(a_bf).max())


@pytest.mark.parametrize("opts", OPTIONS, ids=[str(o) for o in OPTIONS])
def test_equal_smoothing_lengths_give_the_fixed_h_force(opts):
    """With every h_i = h the adaptive force is the fixed-h force (round-off)."""
    sc = _noisy_scene(smoothing="fixed", **opts)
    pl = build_adaptive_pairs(sc.positions, np.full(sc.n, sc.h), sc.support, 0.5)
    a_ad, rho_ad = adaptive_accelerations(sc.positions, sc.velocities, sc.masses, pl,
                                          np.full(sc.n, sc.h), **sc.physics(), gravity=False)
    a_fx, rho_fx = brute_force_accelerations(sc.positions, sc.velocities, sc.masses,
                                             **sc.physics(), gravity=False)
    np.testing.assert_allclose(rho_ad, rho_fx, rtol=1e-12, atol=0)
    np.testing.assert_allclose(a_ad, a_fx, rtol=0, atol=1e-12 * np.abs(a_fx).max())


def test_adaptive_pair_list_is_complete():
    sc = _noisy_scene()
    rng = np.random.default_rng(1)
    hs = sc.h * rng.uniform(0.5, 3.0, sc.n)
    pl = build_adaptive_pairs(sc.positions, hs, sc.support, 0.5)
    got = set(zip(pl.i.tolist(), pl.j.tolist()))
    reach = pl.cover + pl.skin
    allp = brute_force_pairs(sc.positions, float(reach.max()))
    d = sc.positions[allp[:, 0]] - sc.positions[allp[:, 1]]
    r = np.hypot(*d.T)
    want = {tuple(p) for p, rr in zip(allp.tolist(), r)
            if rr < max(reach[p[0]], reach[p[1]])}
    assert got == want
    assert pl.covers(hs, sc.support)
    assert not pl.covers(1.2 * hs, sc.support)


@pytest.mark.parametrize("n", [3000, 47_000])
def test_adaptive_pair_list_is_exact_with_int32_and_int64_keys(n):
    """Every pair some particle needs (r < max(reach_i, reach_j)) once, sorted by
    (i, j), on both sides of n = 46340 (the search's int32 and int64 keys), with
    a tenth of the particles at up to four times the typical h (the search's
    second pass for large reach)."""
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(5)
    x = rng.uniform(0, 1, (n, 2))
    h = np.full(n, 0.3 / n ** 0.5)            # (~8 neighbours: a quick test at 47,000)
    h[rng.choice(n, n // 10, replace=False)] *= rng.uniform(1, 4, n // 10)
    pl = build_adaptive_pairs(x, h, 3.5, 0.5)
    reach = pl.cover + pl.skin
    d = cKDTree(x).sparse_distance_matrix(cKDTree(x), float(reach.max()), output_type="ndarray")
    a, b = d["i"], d["j"]
    sel = (a < b) & (d["v"] < np.maximum(reach[a], reach[b]))
    want = a[sel].astype(np.int64) * n + b[sel]
    got = pl.i * n + pl.j
    assert pl.i.dtype == pl.j.dtype == np.int64
    assert np.all(np.diff(got) > 0)                       # sorted, each pair once
    np.testing.assert_array_equal(got, np.sort(want))


def test_a_few_large_h_do_not_widen_every_particles_skin():
    """The skin is room for displacement, in units of the typical (median) h: three
    particles at H_CAP h change only their own pairs (with ``skin * max h`` the
    skin would be 4 h for every particle, as on the paper's annulus at t = 20)."""
    sc = _noisy_scene()
    hs = np.full(sc.n, sc.h)
    big = np.array([0, sc.n // 2, sc.n - 1])
    hs[big] = H_CAP * sc.h
    pl = build_adaptive_pairs(sc.positions, hs, sc.support, 0.5)
    ref = build_adaptive_pairs(sc.positions, np.full(sc.n, sc.h), sc.support, 0.5)
    assert pl.skin == ref.skin == pytest.approx(0.5 * sc.h, rel=1e-15)

    def others(p):
        keep = ~(np.isin(p.i, big) | np.isin(p.j, big))
        return set(zip(p.i[keep].tolist(), p.j[keep].tolist()))

    assert others(pl) == others(ref)
    assert len(pl.i) > len(ref.i)            # the large-h particles' own pairs are there


def _sheared(x, tau, noise, seed=2):
    """``x`` rotated by the Kepler flow over ``tau`` (G M = 1), plus a radial drift and
    random displacements of size ``noise``: what a list's model flow partly misses."""
    rng = np.random.default_rng(seed)
    rho = np.hypot(*x.T)
    th = np.arctan2(x[:, 1], x[:, 0]) + rho ** -1.5 * tau
    rho = rho + tau * (0.02 - 0.05 * (rho - rho.mean()))
    y = np.stack((rho * np.cos(th), rho * np.sin(th)), axis=1)
    return y + noise * rng.standard_normal(x.shape)


@pytest.mark.parametrize("tau, noise", [(0.0, 0.0), (0.01, 0.1), (0.01, 0.2), (0.1, 0.05),
                                        (0.1, 0.2), (0.3, 0.05)])
def test_allowed_radii_hold_every_pair_the_list_needs(tau, noise):
    """The per-particle validity of an adaptive list: every pair now closer than
    ``max(A_a, A_b)`` is in the list (brute force over all pairs), with h_i spread
    over a factor 3; A is the cover for a list at its own positions, and where the
    whole-list test fails (every case here but the first) it is the per-particle
    bound, below the cover and above zero."""
    sc = _noisy_scene(n=40)
    rng = np.random.default_rng(7)
    hs = sc.h * rng.uniform(0.6, 1.8, sc.n)
    pl = build_adaptive_pairs(sc.positions, hs, sc.support, 0.5, velocities=sc.velocities)
    x = _sheared(sc.positions, tau, noise * sc.h)
    A = pl.allowed_radii(x, tau)
    assert A.shape == (sc.n,) and np.all(A >= 0) and np.all(A <= pl.cover)
    if tau == 0.0:
        np.testing.assert_array_equal(A, pl.cover)
        return
    assert not pl.valid_for(x, tau) and 0 < A.min() and np.any(A < pl.cover)
    have = set(zip(pl.i.tolist(), pl.j.tolist()))
    allp = brute_force_pairs(x, float(A.max()))
    r = np.hypot(*(x[allp[:, 0]] - x[allp[:, 1]]).T)
    need = [tuple(p) for p, rr in zip(allp.tolist(), r) if rr < max(A[p[0]], A[p[1]])]
    missing = [p for p in need if p not in have]
    assert not missing, f"{len(missing)} pairs within the allowed radii are not in the list"
    assert len(need) > 0.5 * len(have) * (A.max() / (pl.cover.max() + pl.skin)) ** 2
    assert np.all(A[A > 0] < pl.cover[A > 0] + pl.skin)


def test_allowed_radii_shrink_below_the_need_once_the_list_is_stale():
    """Displacements beyond the skin leave a list that no longer covers the scene's
    support h: the step rebuilds it (the bound is not vacuous)."""
    sc = _noisy_scene(n=40)
    hs = np.full(sc.n, sc.h)
    pl = build_adaptive_pairs(sc.positions, hs, sc.support, 0.5, velocities=sc.velocities)
    x = _sheared(sc.positions, 0.0, 0.5 * sc.h)             # random kicks of a skin's size
    assert np.any(pl.allowed_radii(x, 0.0) < sc.support * sc.h)


@pytest.mark.parametrize("density_from", [1, 2, 50])
def test_h_solve_density_is_the_summation_density_at_the_solved_h(density_from):
    """The density that the solve sums from its own evaluations (or, when it ends
    sooner, from the kept exponentials) is the brute-force density at the solved h."""
    from ringtheory.sph.smoothing import _solve_smoothing_lengths

    sc = _noisy_scene()
    cap = np.full(sc.n, 8 * sc.h)
    pl = build_adaptive_pairs(sc.positions, cap, sc.support, 0.0, margin=0.0)
    sol = _solve_smoothing_lengths(sc.positions, pl, np.full(sc.n, 1.2 * sc.h), sc.eta_h,
                                   support=sc.support, cap=cap, masses=sc.masses,
                                   density_from=density_from)
    assert sol.iterations > 1
    _, rho_bf = brute_force_adaptive_accelerations(sc.positions, sc.velocities, sc.masses, sol.h,
                                                   **sc.physics())
    # the same sum in another order: round-off
    np.testing.assert_allclose(sol.rho, rho_bf, rtol=1e-12, atol=0)


@pytest.mark.parametrize("far", [False, True])
def test_series_re_evaluation_is_the_np_exp_evaluation(far):
    """An h-solve evaluation from kept exponentials (the series of the lowest degree
    that is exact to 2e-18 for its largest |t|; with ``far``, three particles moved by
    20 % and np.exp for their pairs only) gives what np.exp gives at the same h."""
    from ringtheory.sph.forces import _separations
    from ringtheory.sph.smoothing import TAYLOR_REACH, _g_terms

    sc = _noisy_scene()
    rng = np.random.default_rng(7)
    h0 = sc.h * rng.uniform(0.8, 1.2, sc.n)
    pl = build_adaptive_pairs(sc.positions, 1.5 * h0, sc.support, 0.5)
    _, _, r2 = _separations(sc.positions, pl.i, pl.j)
    keep = []
    _g_terms(r2, pl, h0, sc.support, sc.n, keep=keep)
    h = h0 * (1.0 + 1e-4 * rng.uniform(-1.0, 1.0, sc.n))        # |t| <= 3.1e-3: degree 5
    if far:
        h[[0, 5, sc.n - 1]] *= [1.2, 0.8, 1.2]                   # |t| ~ 5 on their pairs
        assert np.max(np.abs(h0 ** 2 / h ** 2 - 1)) * sc.support ** 2 > TAYLOR_REACH
    ser = _g_terms(r2, pl, h, sc.support, sc.n, masses=sc.masses, start=keep[0], far=far)
    ref = _g_terms(r2, pl, h, sc.support, sc.n, masses=sc.masses)
    # the series errs by < 2e-18 per term; what is left is the round-off of u = u_old (1 + eps)
    # and of E_old exp(-t) against exp(-u): a few ulps per pair term
    for a, b in zip(ser, ref):
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-15 * np.abs(b).max())


def test_uniform_ring_gets_back_the_scene_h():
    sc = sph.ring(200, 0.9, smoothing="adaptive")
    # eta_h^2 is the ring's n h^2, the same for every particle: the paper's
    # epsilon less the number kernel's shift e^{-R^2}/pi per particle inside the cut
    d = 2 * 0.9 * np.sin(np.pi * np.arange(1, 200) / 200)
    inside = 1 + np.count_nonzero(d < sc.support * sc.h)
    want = sc.params["epsilon"] - inside * math.exp(-sc.support ** 2) / math.pi
    assert sc.eta_h ** 2 == pytest.approx(want, rel=1e-14)
    st = sph.run(sc, 0.0, progress=False)
    np.testing.assert_allclose(st.smoothing_lengths, sc.h, rtol=1e-14)
    # the run equals the fixed-h run: on the rotating exact ring all h_i stay
    # equal; they follow the spacing as leapfrog's circle breathes (measured
    # 4e-8 relative over one orbit at 200 steps), and a rigidly rotating ring
    # feels no viscous force whatever h is
    t = 2 * math.pi * 0.9 ** 1.5
    ad = sph.run(sc, t, dt=t / 200, progress=False)
    fx = sph.run(sc.with_(smoothing="fixed"), t, dt=t / 200, progress=False)
    hs = ad.smoothing_lengths
    # equal to the solve's tolerance (each stops within it; measured 3e-12)
    assert np.ptp(hs) <= H_TOLERANCE * sc.h
    np.testing.assert_allclose(hs, sc.h, rtol=1e-6)
    # identical up to the order of summation over pairs, over 200 steps
    np.testing.assert_allclose(ad.positions, fx.positions, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ad.velocities, fx.velocities, rtol=0, atol=1e-12)


def test_uniform_annulus_gets_back_the_scene_h():
    """The middle of a uniform annulus keeps h_i = h; forced to all h_i = h the
    adaptive force is the fixed-h force of the annulus."""
    sc = sph.annulus(11, 6152, smoothing="adaptive")
    st = sph.initial_state(sc)
    from ringtheory.sph.state import _ensure_forces

    _ensure_forces(st, 0.5)
    hs = st.smoothing_lengths / sc.h
    mid = sc.ring_index == 5
    # the middle ring's particles differ only by the staggered neighbour rings'
    # phases, which with a 3h cut move h_i by up to 1.0e-5
    # (measured; 1.4e-8 with a 4h cut, where the cut kernel is smaller; the annulus's
    # default 3.5h lies between)
    np.testing.assert_allclose(hs[mid], 1.0, atol=2e-5)
    inner = np.isin(sc.ring_index, [3, 4, 6, 7])
    np.testing.assert_allclose(hs[inner], 1.0, atol=2e-3)
    # the edge rings miss their outer neighbours: larger h (measured 1.23-1.24)
    assert 1.15 < hs[sc.ring_index == 0].min() and hs.max() < 1.3
    fixed = sc.with_(smoothing="fixed")
    pl = build_pairs(fixed.positions, fixed.support * fixed.h, 0.0)
    a_fx, rho_fx = sph_accelerations(fixed.positions, fixed.velocities, fixed.masses, pl,
                                     **fixed.physics())
    apl = build_adaptive_pairs(sc.positions, np.full(sc.n, sc.h), sc.support, 0.0)
    a_ad, rho_ad = adaptive_accelerations(sc.positions, sc.velocities, sc.masses, apl,
                                          np.full(sc.n, sc.h), **sc.physics())
    np.testing.assert_allclose(rho_ad, rho_fx, rtol=1e-12)
    np.testing.assert_allclose(a_ad, a_fx, rtol=0, atol=1e-12 * np.abs(a_fx).max())


@pytest.mark.parametrize("start", [0.3, 1.0, 3.0])
def test_h_solve_converges(start):
    sc = _noisy_scene()
    cap = 8 * sc.h
    pl = build_adaptive_pairs(sc.positions, np.full(sc.n, cap), sc.support, 0.0, margin=0.0)
    sol = solve_smoothing_lengths(sc.positions, pl, np.full(sc.n, start * sc.h), sc.eta_h,
                                  support=sc.support, cap=cap)
    assert not sol.capped.any()
    n_bf = brute_force_number_density(sc.positions, sol.h, sc.support)
    # the solve's own tolerance; the double loop adds only round-off
    np.testing.assert_allclose(n_bf * sol.h ** 2, sc.eta_h ** 2, rtol=H_TOLERANCE * 1.01)
    assert sol.residual <= H_TOLERANCE
    np.testing.assert_allclose(number_density(sc.positions, pl, sol.h, sc.support), n_bf,
                               rtol=1e-12)
    # Newton from a factor 3 off: a handful of evaluations, not bisection's ~50
    assert sol.iterations <= 12


def test_h_solve_caps_an_isolated_particle():
    sc = _noisy_scene()
    x = np.vstack([sc.positions, [[5.0, 0.0]]])          # far from everything
    cap = np.full(len(x), 8 * sc.h)
    pl = build_adaptive_pairs(x, cap, sc.support, 0.0, margin=0.0)
    sol = solve_smoothing_lengths(x, pl, np.full(len(x), sc.h), sc.eta_h, support=sc.support,
                                  cap=cap)
    assert sol.capped[-1] and not sol.capped[:-1].any()
    assert sol.h[-1] == cap[-1]


def test_angular_momentum_conserved_to_round_off():
    sc = _small_annulus()
    st = sph.run(sc, 1.0, progress=False)
    assert st.pairs.builds > 1                   # lists rebuilt for growing h on the way
    assert st.smoothing_lengths.max() > 1.3 * sc.h
    L0, L1 = sph.angular_momentum(sc), sph.angular_momentum(st)
    # ~45 steps of sums over ~10^4 pairs: round-off ~1e-15 per step
    assert abs(L1 / L0 - 1) < 1e-13
    np.testing.assert_allclose(sph.linear_momentum(st), sph.linear_momentum(sc),
                               atol=1e-13 * abs(L0))


def test_resume_from_snapshot_is_bit_identical(tmp_path):
    sc = _small_annulus()
    full = sph.run(sc, 1.0, progress=False, snapshot_every=15, snapshot_path=tmp_path / "a")
    mid = sph.load_snapshot(tmp_path / "a" / "snapshot_00000015.npz")
    assert mid.scene.smoothing == "adaptive" and mid.scene.eta_h == sc.eta_h
    assert mid.pairs.builds < full.pairs.builds  # lists rebuilt after the resume point
    resumed = sph.run(mid, 1.0, progress=False)
    assert resumed.step == full.step and resumed.time == full.time
    assert np.array_equal(resumed.positions, full.positions)
    assert np.array_equal(resumed.velocities, full.velocities)
    assert np.array_equal(resumed.smoothing_lengths, full.smoothing_lengths)
    # control: without the rate's change (a first-order start) the continuation differs
    # (in the last bits: both solves meet the tolerance), so the snapshot must keep it
    first = sph.load_snapshot(tmp_path / "a" / "snapshot_00000015.npz")
    assert first.h_rate_slope is not None
    first.h_rate_slope = None
    assert not np.array_equal(sph.run(first, 1.0, progress=False).velocities, full.velocities)
    # control: so does the continuation without the last solve's untaken Newton step
    plain = sph.load_snapshot(tmp_path / "a" / "snapshot_00000015.npz")
    assert plain.h_correction is not None
    plain.h_correction = None
    assert not np.array_equal(sph.run(plain, 1.0, progress=False).velocities, full.velocities)
    # control: without the stored h and its rate the continuation differs
    mid.h_values = None
    mid.h_rate = None
    mid.acceleration = None
    other = sph.run(mid, 1.0, progress=False)
    assert not np.array_equal(other.velocities, full.velocities)


def test_adaptive_viscous_rate_matches_dense_jacobian():
    sc = _noisy_scene(n=16)
    st = sph.run(sc, 0.0, progress=False)
    lim = sph.stability_limits(st)
    hs = st.smoothing_lengths
    n = st.n
    # the viscous acceleration is linear in v (beta = 0, no switch): columns of J
    J = np.empty((2 * n, 2 * n))
    for k in range(2 * n):
        w = np.zeros((n, 2))
        w.flat[k] = 1.0
        a, _ = adaptive_accelerations(st.positions, w, st.masses, st.pairs, hs, **sc.physics(),
                                      gravity=False)
        J[:, k] = a.ravel()
    sq = np.repeat(np.sqrt(st.masses), 2)
    S = sq[:, None] * J / sq[None, :]
    lam = np.abs(np.linalg.eigvalsh((S + S.T) / 2)).max()
    # Lanczos stops at a 1e-5 change of the Ritz value
    assert lim["viscous_rate"] == pytest.approx(lam, rel=1e-4)


def test_fixed_mode_smoothing_lengths_and_default():
    sc = sph.ring(50)
    assert sc.smoothing == "fixed" and sc.eta_h is None
    st = sph.run(sc, 0.1, progress=False)
    assert st.smoothing_lengths.shape == (50,)
    assert np.all(st.smoothing_lengths == sc.h)


@pytest.mark.parametrize("bad", ["variable", "", None, 1, "FIXED"])
def test_bad_smoothing_is_refused(bad):
    for build in (lambda: sph.ring(20, smoothing=bad), lambda: sph.double_ring(2, 20, smoothing=bad),
                  lambda: sph.annulus(3, 300, smoothing=bad),
                  lambda: sph.Scene("x", [[1.0, 0.0]], [[0.0, 1.0]], [1.0], h=0.1, alpha=0,
                                    c=0, eta2=0, smoothing=bad),
                  lambda: sph.ring(20).with_(smoothing=bad)):
        with pytest.raises(ValueError, match="smoothing"):
            build()


@pytest.mark.parametrize("bad", [0.5, -1.0, float("nan"), 0.0])
def test_bad_eta_h_is_refused(bad):
    with pytest.raises(ValueError, match="eta_h"):
        sph.ring(20).with_(smoothing="adaptive", eta_h=bad)


def test_adaptive_scene_without_neighbours_is_refused():
    with pytest.raises(ValueError, match="eta_h"):
        sph.ring(20, h=1e-4, smoothing="adaptive")


def test_shrinking_h_rechecks_the_viscous_limit(tmp_path, monkeypatch):
    from ringtheory.sph import integrator

    sc = sph.annulus(3, 150, smoothing="adaptive")
    st = sph.run(sc, 0.0, progress=False)
    lim = sph.stability_limits(st)
    # a dt beyond the limit is caught, and the state is kept as a snapshot
    with pytest.raises(ValueError, match="became unstable"):
        integrator._recheck_viscous_limit(st, 1.2 * lim["dt_viscous"], False, tmp_path, "test")
    assert list(tmp_path.glob("snapshot_*.npz"))
    assert integrator._recheck_viscous_limit(st, 0.5 * lim["dt_viscous"], False, None,
                                             "test") is None
    # in a run: force a re-check after every step; the default dt stays stable
    calls = []
    real = integrator._recheck_viscous_limit
    monkeypatch.setattr(integrator, "RECHECK_FRACTION", 1e9)
    monkeypatch.setattr(integrator, "_recheck_viscous_limit",
                        lambda *a: calls.append(1) or real(*a))
    out = sph.run(sc, 0.05, progress=False)
    assert len(calls) == out.step > 0


def test_untaken_newton_step_lets_one_evaluation_meet_the_tolerance(monkeypatch):
    """A particle that meets the tolerance keeps its residual; without the last solve's
    untaken Newton step (``State.h_correction``) the next start inherits it, so the start's
    residual sits at the tolerance and every step takes two evaluations of n_i.  With it,
    at a tolerance of 1e-5 on 7 rings (the paper's density), the steps after the first
    ~42 (while h grows ~0.7 % a step, the rate's own error is above 1e-5) take one
    (measured: two in steps 1-42, one in each of steps 43-120; two in every step without
    it; 1.13 per step over the first 150 steps on 21 rings)."""
    from ringtheory.sph import smoothing
    from ringtheory.sph.integrator import step

    monkeypatch.setattr(smoothing, "H_TOLERANCE", 1e-5)
    sc = sph.annulus(7, 2491, h=1.5 * 0.1 / 7, smoothing="adaptive")
    mean = {}
    for corrected in (True, False):
        st = sph.run(sc, 0.0, progress=False)
        its = []
        for _ in range(70):
            if not corrected:
                st.h_correction = None
            step(st, st.dt)
            st.time += st.dt
            its.append(st.h_iterations)
        mean[corrected] = float(np.mean(its[50:]))
    # without it: two in every step (the start's residual is at the tolerance); with it one
    # in each of the last 20 measured, so 1.5 leaves room for a step of the machine's own
    assert mean[False] == 2.0 and mean[True] <= 1.5, mean


def test_second_order_start_saves_an_evaluation_of_the_h_solve(monkeypatch):
    """The solve starts from h advanced by its rate and the rate's change over the last
    step: one Newton step then meets a tolerance of 1e-8, so a step costs 2 evaluations
    of n_i instead of 3 (measured 3.0 -> 2.0 on this annulus, 3.0 -> 2.04 on 7 rings).
    At 1e-8, the tolerance this was measured at (the default is now looser)."""
    from ringtheory.sph import smoothing
    from ringtheory.sph.integrator import step

    monkeypatch.setattr(smoothing, "H_TOLERANCE", 1e-8)
    sc = sph.annulus(3, 200, smoothing="adaptive")
    mean = {}
    for order in (1, 2):
        st = sph.run(sc, 0.0, progress=False)
        its = []
        for _ in range(40):
            if order == 1:
                st.h_rate_slope = None        # the first-order start
            step(st, st.dt)
            st.time += st.dt
            its.append(st.h_iterations)
        mean[order] = float(np.mean(its[5:]))
    assert mean[1] >= 2.8 and mean[2] <= 2.2, mean
