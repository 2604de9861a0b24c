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


# ------------------------------------------------------------------ the scaling of a run
# G M enters the equations of motion only through the gravity -GM x/r^3, nu = alpha h c / 8
# only through the viscous force.  With t' = t/K and v' = K v, the gravity scales as K^2
# (G M -> K^2 G M) and the viscous acceleration, ~ nu v / h^2 for lengths unchanged, as K^2
# when nu -> K nu (c -> K c at fixed alpha, h; the pressure-free force is linear in c and
# in v).  So run B at (K^2 GM, K nu) with dt_B = dt_A / K is run A with its clock K times
# faster: x_B(t/K) = x_A(t), v_B(t/K) = K v_A(t).
K = 10.0


def _clock(dt, steps):
    """The time after ``steps`` steps of ``dt``, summed as the integrator sums it (so that a
    run to it takes exactly ``steps`` steps, none shortened)."""
    t = 0.0
    for _ in range(steps):
        t = t + dt
    return t


def _scaled_pair(make, steps, smoothing="fixed", k=K):
    """Run A = make(1, 1) and B = make(k^2, k) for ``steps`` steps of A's default dt
    (B's dt = dt_A / k); return (A, B)."""
    from ringtheory import sph

    a0 = make(1.0, 1.0, smoothing)
    b0 = make(k * k, k, smoothing)
    dt = sph.run(a0, 0.0, progress=False).dt           # A's default step (no step taken)
    a = sph.run(a0, _clock(dt, steps), dt=dt, progress=False)
    b = sph.run(b0, _clock(dt / k, steps), dt=dt / k, progress=False)
    assert a.step == b.step == steps
    return a, b


def _ring(gm, k, smoothing):
    from ringtheory import sph

    # nu = alpha h c / 8: c -> K c is nu -> K nu; the seeded eigenmode is that of
    # c sqrt(a/GM), the same for both
    return sph.ring(60, 0.9, c=k * 0.05, gm=gm, mode=5, amplitude=1e-4, noise=1e-5, seed=1,
                    smoothing=smoothing)


def _annulus(gm, k, smoothing):
    from ringtheory import sph

    return sph.annulus(5, 600, nu=k * 2.5e-4, gm=gm, smoothing=smoothing)


def _max_differences(a, b, k=K):
    dx = float(np.abs(b.positions - a.positions).max())
    dv = float(np.abs(b.velocities - k * a.velocities).max() / np.abs(k * a.velocities).max())
    return dx, dv


#: Measured (max |x_B - x_A| with positions ~0.9; max |v_B - K v_A| / max |K v_A|): ring,
#: 400 steps, 2.4e-13 and 2.6e-13; annulus, 300 steps, 1.1e-12 and 1.9e-12; adaptive
#: annulus, 200 steps, 9e-14 and 1.3e-13.  That is round-off: the two initial states already
#: differ in the last bits (K nu, K c, K v and dt/K are rounded, and the seeded mode's
#: c sqrt(a/GM) is sqrt(a/100) times 10 c, not sqrt(a) times c), and the annulus's shear (a
#: radius error drifts in azimuth at 1.5 Omega per unit time) and its breaking inner edge
#: grow such differences over one to two revolutions.  With K = 2 every factor is exact and
#: B is A bit for bit (test_with_k_2_the_scaled_run_is_bit_identical).  The tolerance is 50
#: times the largest measured; a wrong scaling misses by 0.7 and more
#: (test_a_wrong_scaling_does_not_match), 10^9 times the tolerance.
ROUND_OFF = 1e-10


@pytest.mark.parametrize("make, steps, smoothing", [
    (_ring, 400, "fixed"), (_annulus, 300, "fixed"), (_annulus, 200, "adaptive")],
    ids=["ring", "annulus", "annulus-adaptive"])
def test_run_at_scaled_gm_and_nu_is_the_same_run_faster(make, steps, smoothing):
    a, b = _scaled_pair(make, steps, smoothing)
    assert b.time == pytest.approx(a.time / K, rel=1e-12)
    dx, dv = _max_differences(a, b)
    print(f"{make.__name__} {smoothing}: max |dx| = {dx:.2g}, max |dv|/|v| = {dv:.2g}")
    assert dx < ROUND_OFF and dv < ROUND_OFF, (dx, dv)
    # (about) a revolution or more of the innermost ring in each case (the default dt is
    # 1/200 of its period: 200 steps make one, to rounding)
    assert a.time >= 0.99 * rotation_period(float(a.scene.ring_radii[0]))


@pytest.mark.parametrize("make, smoothing", [
    (_ring, "fixed"), (_annulus, "fixed"), (_annulus, "adaptive")],
    ids=["ring", "annulus", "annulus-adaptive"])
def test_with_k_2_the_scaled_run_is_bit_identical(make, smoothing):
    """K = 2: every factor of the scaling (sqrt(4 GM), 2 c = 8 (2 nu) / (alpha h), dt / 2,
    2 v) is a power of two, exact in binary, so run B is run A bit for bit (measured: so it
    is, ring, annulus and adaptive annulus): the scaling holds in every operation of the
    code, not only to round-off."""
    a, b = _scaled_pair(make, 100, smoothing, k=2.0)
    assert np.array_equal(b.positions, a.positions)
    assert np.array_equal(b.velocities, 2.0 * a.velocities)
    assert np.array_equal(b.acceleration, 4.0 * a.acceleration)


def test_a_wrong_scaling_does_not_match():
    """B at K^2 G M but nu unchanged (too little viscosity for its faster clock), or nu
    scaled as K^2 (too much): each differs from A by far more than round-off, so the
    scaling test above can fail."""
    from ringtheory import sph

    a0 = _annulus(1.0, 1.0, "fixed")
    dt, steps = sph.run(a0, 0.0, progress=False).dt, 300
    a = sph.run(a0, _clock(dt, steps), dt=dt, progress=False)
    for k_nu in (1.0, K * K):
        b = sph.run(_annulus(K * K, k_nu, "fixed"), _clock(dt / K, steps), dt=dt / K,
                    progress=False)
        dx, dv = _max_differences(a, b)
        print(f"wrong scaling, nu x {k_nu:g}: max |dx| = {dx:.2g}, max |dv|/|v| = {dv:.2g}")
        assert dx > 1e6 * ROUND_OFF or dv > 1e6 * ROUND_OFF, (k_nu, dx, dv)


# ------------------------------------------------------------------ scenes, snapshots, CLI
def test_scene_records_and_passes_gm():
    from ringtheory import sph

    for sc in (sph.ring(20, gm=4.0), sph.double_ring(2.0, 20, gm=4.0), sph.annulus(3, 60, gm=4.0)):
        assert sc.gm == 4.0 and sc.params["gm"] == 4.0 and sc.physics()["gm"] == 4.0
        # Keplerian for its G M: |v| = sqrt(gm / r) (the annulus adds Pringle's small v_r)
        r = np.hypot(*sc.positions.T)
        vphi = (sc.positions[:, 0] * sc.velocities[:, 1]
                - sc.positions[:, 1] * sc.velocities[:, 0]) / r
        np.testing.assert_allclose(vphi, np.sqrt(4.0 / r), rtol=1e-14)
    assert sph.ring(20).gm == 1.0 and sph.ring(20).params["gm"] == 1.0


def test_torque_radial_velocity_and_continuum_torque_scale_with_gm():
    """The SPH torque and the continuum torque both scale as sqrt(GM) (the shear r dOmega/dr
    does); v_r = T / (dj/dr), j = sqrt(GM r), then does not change with G M."""
    from ringtheory import sph
    from ringtheory.sph.diagnostics import continuum_torque, sph_ring_torques

    a = sph.annulus(5, 300, radial_velocity="torque")
    b = sph.annulus(5, 300, radial_velocity="torque", gm=4.0)
    np.testing.assert_allclose(b.params["v_r"], a.params["v_r"], rtol=1e-12)
    np.testing.assert_allclose(sph_ring_torques(b.with_(velocities=b.velocities)),
                               2.0 * sph_ring_torques(a), rtol=1e-6)
    kw = dict(nu=2.5e-4, r0=0.85, l=0.025, r1=0.8, r2=0.9)
    r = np.array([0.83, 0.85, 0.87])
    np.testing.assert_allclose(continuum_torque(r, 0.5, gm=4.0, **kw),
                               2.0 * continuum_torque(r, 0.5, **kw), rtol=1e-15)


def test_snapshot_round_trip_keeps_gm_and_an_old_snapshot_loads_as_gm_1(tmp_path):
    from ringtheory import sph

    sc = sph.annulus(3, 150, gm=4.0, nu=5e-4)
    dt = sph.run(sc, 0.0, progress=False).dt
    t_end = _clock(dt, 40)
    whole = sph.run(sc, t_end, dt=dt, progress=False, snapshot_every=20,
                    snapshot_path=tmp_path / "s")
    back = sph.load_snapshot(tmp_path / "s" / "snapshot_00000020.npz")
    assert back.scene.gm == 4.0 and back.pairs.gm == 4.0 and back.scene.params["gm"] == 4.0
    resumed = sph.run(back, t_end, progress=False)
    assert resumed.step == whole.step == 40
    assert np.array_equal(resumed.positions, whole.positions)     # bit for bit
    # a snapshot from before gm was stored: no scene_gm, no pairs_gm -> G M = 1
    ring = sph.run(sph.ring(20), 0.5, progress=False)
    new = sph.save_snapshot(ring, tmp_path / "ring.npz")
    with np.load(new) as f:
        data = {k: f[k] for k in f.files if k not in ("scene_gm", "pairs_gm")}
    np.savez(tmp_path / "old.npz", **data)
    old = sph.load_snapshot(tmp_path / "old.npz")
    assert old.scene.gm == 1.0 and old.pairs.gm == 1.0
    assert np.array_equal(sph.run(old, 1.0, progress=False).positions,
                          sph.run(ring, 1.0, progress=False).positions)


def test_eccentricity_and_energy_read_the_scenes_gm():
    from ringtheory import sph

    sc = sph.ring(50, 0.9, gm=4.0)                 # circular Keplerian orbits at G M = 4
    e = sph.eccentricities(sc)
    assert e.max() < 1e-14                          # round-off of v^2 = gm / r
    from ringtheory.sph.diagnostics import ring_eccentricity

    assert ring_eccentricity(sc).rms < 1e-14
    # the G M = 1 formula on the same orbits: e = |(v^2 - 1/r) x| = (gm - 1) / 1 = 3
    x, v = sc.positions, sc.velocities
    r = np.hypot(*x.T)
    wrong = np.hypot(*(((v * v).sum(1) - 1 / r)[:, None] * x
                       - (x * v).sum(1)[:, None] * v).T)
    np.testing.assert_allclose(wrong, 3.0, rtol=1e-14)
    # E = sum m (v^2/2 - gm/r) = -gm M / (2 a) for circular orbits
    assert sph.energy(sc) == pytest.approx(-4.0 * sph.total_mass(sc) / (2 * 0.9), rel=1e-14)
    # sigma = phi - Omega t - Theta with Omega = sqrt(gm) a^-1.5: the ring at (G M, c) =
    # (4, 2 c) after n steps of dt is the ring at (1, c) after n steps of 2 dt (the scaling
    # above with K = 2; the leapfrog's own phase error, ~1e-3 here, is the same); a sigma
    # with the G M = 1 Omega would be off by (2 - 1) a^-1.5 t = 2.3 rad
    four = sph.run(sph.ring(50, 0.9, c=0.1, gm=4.0), 2.0, dt=0.01, progress=False)
    one = sph.run(sph.ring(50, 0.9, c=0.05), 4.0, dt=0.02, progress=False)
    _, q4, s4 = sph.ring_displacements(four)
    _, q1, s1 = sph.ring_displacements(one)
    np.testing.assert_allclose(s4, s1, rtol=0, atol=1e-12)
    np.testing.assert_allclose(q4, q1, rtol=0, atol=1e-12)


def test_cli_simulate_with_gm(tmp_path, capsys):
    from ringtheory import sph
    from ringtheory.sph.cli import main

    out = tmp_path / "run"
    assert main(["annulus", "--n-rings", "3", "--n-particles", "60", "--gm", "4",
                 "--orbits", "0.05", "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "gm = 4" in text and "0.050 orbits" in text
    last = sorted((out / "snapshots").glob("*.npz"))[-1]
    st = sph.load_snapshot(last)
    assert st.scene.gm == 4.0
    # --orbits counts periods at r1 for G M = 4
    assert st.time == pytest.approx(0.05 * rotation_period(0.8, 4.0), rel=1e-12)


def test_sweep_takes_gm_and_its_orbital_observables_read_it(tmp_path):
    import json

    from ringtheory import sweep

    spec = {"scene": "ring", "fixed": {"n": 20}, "axes": {"gm": [1.0, 4.0]}, "t_end": 0.5,
            "observables": ["eccentricity_rms", "energy_drift"], "save_snapshots": False}
    (tmp_path / "spec.json").write_text(json.dumps(spec))
    loaded = sweep.load_spec(tmp_path / "spec.json")
    tasks, points = sweep.sweep_tasks(loaded, tmp_path)
    assert [p["gm"] for p in points] == [1.0, 4.0]
    for task in tasks:
        done = sweep.execute(task)
        assert done["ok"], done["error"]
        # a uniform circular ring stays circular but for the leapfrog's error at 200 steps
        # per orbit (measured 2.7e-4 at G M = 4); with G M ignored e would be 3
        assert done["value"]["observables"]["eccentricity_rms"] < 1e-3, task.kwargs


# ------------------------------------------------------------------ the pair list at gm = 100
def _annulus_at(gm):
    from ringtheory import sph

    return sph.annulus(5, 600, gm=gm, nu=math.sqrt(gm) * 2.5e-4)


def test_pair_list_stays_sound_at_gm_100():
    """A run at G M = 100: after every step the list the integrator keeps (reused while its
    validity test says so) holds every pair within the cut of a brute-force search, and it
    is reused as often as at G M = 1 (its model rotates at the orbits' Omega).  dt is a
    quarter of the default: at the default this annulus's shear (Omega dt = 0.03 at r1)
    uses the skin up in one step and every step rebuilds the list (measured, at G M = 1
    as at 100, before G M was a parameter too); at dt/4 every other step reuses it."""
    from scipy.spatial import cKDTree

    from ringtheory import sph
    from ringtheory.sph.integrator import step
    from ringtheory.sph.state import _ensure_forces

    builds = {}
    for gm in (1.0, 100.0):
        sc = _annulus_at(gm)
        st = sph.run(sc, 0.0, progress=False)
        _ensure_forces(st, 0.5)
        dt = st.dt / 4
        cut = sc.support * sc.h
        reused = 0
        for _ in range(150):
            before = st.pairs
            step(st, dt)
            reused += st.pairs is before
            listed = set(zip(st.pairs.i.tolist(), st.pairs.j.tolist()))
            near = cKDTree(st.positions).query_pairs(cut, output_type="ndarray")
            assert set(map(tuple, near.tolist())) <= listed, (gm, st.step)
        assert st.pairs.gm == gm
        builds[gm] = st.pairs.builds
        assert reused >= 60, (gm, reused)            # measured 76 of 150 at both G M
    assert abs(builds[100.0] - builds[1.0]) <= 3, builds


def test_pair_list_soundness_check_can_fail():
    """The check of the test above catches an unsound list: one whose shear bound ignores
    G M (L = 1.5 tau rho^-2.5, ten times too small at G M = 100) while its model rotates at
    the right Omega declares itself valid with pairs missing; the true list at the same
    times refuses itself instead."""
    from scipy.spatial import cKDTree

    from ringtheory.sph.neighbours import PairList, build_pairs

    class ShearIgnoresGm(PairList):
        def _margin(self, tau, *args):
            # with no drift (no velocities at build) tau enters the margin only through
            # the shear 1.5 sqrt(gm) |tau| rho^-2.5: tau / sqrt(gm) drops the sqrt(gm)
            return super()._margin(tau / math.sqrt(self.gm), *args)

    sc = _annulus_at(100.0)
    cut, skin = sc.support * sc.h, 0.5 * sc.h
    good = build_pairs(sc.positions, cut, skin, gm=100.0)
    bad = ShearIgnoresGm(i=good.i, j=good.j, reference=good.reference, cutoff=cut, skin=skin,
                         gm=100.0)
    listed = set(zip(good.i.tolist(), good.j.tolist()))
    missed_while_valid = 0
    for tau in np.linspace(0.0, 0.02, 41):
        x = good.model_positions(tau)                    # exact Kepler rotation at G M = 100
        near = set(map(tuple, cKDTree(x).query_pairs(cut, output_type="ndarray").tolist()))
        if good.valid_for(x, tau):
            assert near <= listed, tau
        if bad.valid_for(x, tau) and not near <= listed:
            missed_while_valid += 1
    assert missed_while_valid > 0


def test_growth_measurement_reads_gm():
    """The mode projection and the mode filter of growth_measurement at G M = 4: a ring
    seeded with mode k alone is left unchanged by keep_modes, its projected amplitude is the
    seed's (half of it), and the ring variables advance the azimuth at the Omega of G M."""
    from ringtheory import growth_measurement as G
    from ringtheory import sph
    from ringtheory.spectrum import eigenmode

    n, a, k, amp = 24, 0.9, 3, 1e-4
    sc = sph.ring(n, a, c=0.1, gm=4.0, mode=k, amplitude=amp)
    em = eigenmode(n, a, sc.h, sc.alpha, 0.1, k, eta2=sc.eta2, gm=4.0)
    c = G.mode_amplitude(sc.positions, 0.0, a, k, em.A, em.B, gm=4.0)
    # Q_k = mean(q e^{-ik Theta}) holds the e^{+ik} half of the real mode: amp / 2
    assert abs(c) == pytest.approx(amp / 2, rel=1e-9)
    x, v = G.keep_modes(sc.positions, sc.velocities, 0.0, a, k, gm=4.0)
    np.testing.assert_allclose(x, sc.positions, rtol=0, atol=1e-15)
    np.testing.assert_allclose(v, sc.velocities, rtol=0, atol=1e-14)
    # the ring variables at time t use Omega = sqrt(4) a^-1.5: the unperturbed ring rotated
    # by that Omega t has q = sigma = 0; the G M = 1 Omega would leave sigma = a^-1.5 t
    t = 0.3
    x0 = sph.ring(n, a, gm=4.0).positions
    th = kepler_frequency(a, 4.0) * t
    xt = x0 @ np.array([[math.cos(th), math.sin(th)], [-math.sin(th), math.cos(th)]])
    q, sigma = G.ring_perturbations(xt, t, a, gm=4.0)
    assert np.abs(q).max() < 1e-15 and np.abs(sigma).max() < 1e-14
    _, sigma1 = G.ring_perturbations(xt, t, a)
    np.testing.assert_allclose(sigma1, kepler_frequency(a) * t, rtol=1e-12)
    with pytest.raises(ValueError, match="gm"):
        G.ring_perturbations(sc.positions, 0.0, a, gm=0.0)
