"""KDK-predictor integrator: Kepler accuracy, equilibrium, conservation,
reversibility, stability refusal, snapshots and bit-identical resume."""
import math

import numpy as np
import pytest

from ringtheory import sph


def _kepler_scene(e=0.0, a=1.0):
    """One particle on a Kepler orbit (no neighbours: gravity only), at pericentre."""
    rp = a * (1 - e)
    vp = math.sqrt((1 + e) / rp)
    return sph.Scene("kepler", [[rp, 0.0]], [[0.0, vp]], [1.0], h=0.01, alpha=0.0, c=0.0,
                     eta2=0.0)


def _kepler_errors(e, steps_per_orbit, orbits=10):
    """Max energy error sampled through 10 orbits and the pericentre drift at the end."""
    sc = _kepler_scene(e)
    period = 2 * math.pi
    dt = period / steps_per_orbit
    E0 = sph.energy(sc)
    st = sph.initial_state(sc)
    dE = 0.0
    for k in range(1, 8 * orbits + 1):      # 8 samples per orbit, at all phases
        st = sph.run(st, k * period / 8, dt=dt, progress=False)
        dE = max(dE, abs(sph.energy(st) / E0 - 1))
    # back at pericentre after 10 whole orbits: radius error from the phase drift
    dr = abs(np.hypot(*st.positions[0]) / (1 - e) - 1)
    return dE, dr


@pytest.mark.parametrize("e", [0.0, 0.3])
def test_kepler_orbit_energy_and_radius_drift(e):
    # leapfrog is symplectic: the energy error is bounded (no secular drift)
    # and O(dt^2); the phase error grows linearly, so the radius after 10
    # orbits (back at pericentre) drifts by O(dt^2) per orbit.
    dE1, dr1 = _kepler_errors(e, 400)
    dE2, dr2 = _kepler_errors(e, 800)
    # bounds at 400 steps per orbit (measured: e=0 1.5e-8, 5e-11; e=0.3 1.3e-4, 6.5e-5)
    assert dE1 < 3e-4 and dr1 < 1e-3, (dE1, dr1)
    # order of convergence, halving dt: the energy error of an eccentric orbit
    # is second order (ratio 4); on a circle the leading term cancels and it
    # is fourth order (ratio 16, measured 16.0).  The pericentre radius after
    # 10 orbits depends on the squared phase error, O(dt^4) (ratio 16).
    ratio_E = dE1 / dE2
    if e > 0:
        assert 3.0 < ratio_E < 5.0, (dE1, dE2)
    else:
        assert 12.0 < ratio_E < 20.0, (dE1, dE2)
    assert 12.0 < dr1 / dr2 < 20.0 or dr1 < 1e-10, (dr1, dr2)


def test_circular_orbit_radius_is_constant():
    # KDK on a circle: |x| stays within O(dt^2) of 1 with no drift
    sc = _kepler_scene(0.0)
    st = sph.run(sc, 10 * 2 * math.pi, dt=2 * math.pi / 200, progress=False)
    assert abs(np.hypot(*st.positions[0]) - 1) < 1e-3


def test_unperturbed_ring_stays_an_exact_ring():
    sc = sph.ring(n=200, radius=0.9)
    period = 2 * math.pi * 0.9 ** 1.5
    st = sph.run(sc, period, progress=False)
    # every particle sees the same forces, so the ring remains a ring whose
    # radius and phase errors are the same for all particles: the width is
    # round-off (the unstable modes grow from 1e-16 by ~10^2 in one orbit)
    assert sph.ring_width(st, 0) < 1e-12
    ecc = sph.eccentricities(st)
    assert np.ptp(ecc) < 1e-11


def test_angular_momentum_conserved_with_viscosity():
    sc = sph.ring(n=100, radius=0.9, noise=1e-3, seed=4, alpha=0.5, c=0.1)
    L0 = sph.angular_momentum(sc)
    st = sph.run(sc, 3.0, progress=False)
    assert st.step > 50
    # the viscous force changed the ring (it is not trivially conserved) ...
    assert sph.ring_width(st, 0) != pytest.approx(sph.ring_width(sc, 0), rel=1e-3)
    # ... yet central gravity and central pair forces keep L_z to round-off:
    # ~ steps * eps relative
    assert abs(sph.angular_momentum(st) / L0 - 1) < 1e-13


def test_time_reversibility_without_viscosity():
    sc = sph.ring(n=50, radius=0.9, noise=1e-2, seed=2, alpha=0.0)
    st = sph.run(sc, 2.0, dt=0.01, progress=False)
    back = sph.State(st.time, st.positions.copy(), -st.velocities, st.masses, sc, dt=0.01)
    back = sph.run(back, 4.0, progress=False)
    # leapfrog is time-symmetric: only round-off separates the two (200 steps)
    np.testing.assert_allclose(back.positions, sc.positions, rtol=0, atol=1e-13)
    np.testing.assert_allclose(-back.velocities, sc.velocities, rtol=0, atol=1e-13)


def test_viscous_run_is_not_reversible():
    # control for the test above: with viscosity the reversal fails visibly
    sc = sph.ring(n=50, radius=0.9, noise=1e-2, seed=2, alpha=1.0, c=0.2)
    st = sph.run(sc, 2.0, dt=0.01, progress=False)
    back = sph.State(st.time, st.positions.copy(), -st.velocities, st.masses, sc, dt=0.01)
    back = sph.run(back, 4.0, progress=False)
    assert np.abs(back.positions - sc.positions).max() > 1e-6


def test_resume_from_snapshot_is_bit_identical(tmp_path):
    sc = sph.ring(n=80, radius=0.9, noise=1e-3, seed=7, alpha=0.5, c=0.1)
    full = sph.run(sc, 4.0, dt=0.02, progress=False, snapshot_every=50,
                   snapshot_path=tmp_path / "a")
    assert full.pairs.builds > 1           # the pair list was rebuilt on the way
    mid = sph.load_snapshot(tmp_path / "a" / "snapshot_00000100.npz")
    assert mid.step == 100
    resumed = sph.run(mid, 4.0, progress=False)
    assert resumed.step == full.step
    assert resumed.time == full.time
    assert np.array_equal(resumed.positions, full.positions)
    assert np.array_equal(resumed.velocities, full.velocities)
    # also straight from the path
    again = sph.run(tmp_path / "a" / "snapshot_00000150.npz", 4.0, progress=False)
    assert np.array_equal(again.positions, full.positions)
    # the final snapshot round-trips
    last = sph.load_snapshot(tmp_path / "a" / f"snapshot_{full.step:08d}.npz")
    assert np.array_equal(last.velocities, full.velocities)


def test_resume_without_internal_state_is_not_bit_identical(tmp_path):
    # control: dropping the kept acceleration a(x, v*) (recomputing it from v)
    # changes the continuation, which is why snapshots store it
    sc = sph.ring(n=80, radius=0.9, noise=1e-3, seed=7, alpha=0.5, c=0.1)
    full = sph.run(sc, 2.0, dt=0.02, progress=False, snapshot_every=50, snapshot_path=tmp_path)
    mid = sph.load_snapshot(tmp_path / "snapshot_00000050.npz")
    mid.acceleration = None
    resumed = sph.run(mid, 2.0, progress=False)
    assert not np.array_equal(resumed.velocities, full.velocities)


def test_unstable_dt_is_refused():
    sc = sph.ring(n=100, radius=0.9, alpha=5.0, c=1.0)
    lim = sph.stability_limits(sc)
    with pytest.raises(ValueError, match="unstable"):
        sph.run(sc, 1.0, dt=1.2 * lim["dt_viscous"], progress=False)
    with pytest.raises(ValueError, match="unstable"):
        sph.run(_kepler_scene(), 10.0, dt=1.05, progress=False)
    # just below the limit is accepted
    sph.run(sc, 0.9 * lim["dt_viscous"] * 3, dt=0.9 * lim["dt_viscous"], progress=False)


@pytest.mark.parametrize("omega_dt, bound", [(0.5, True), (1.0, True), (1.1, False),
                                              (1.2, False)])
def test_orbital_step_limit_measured(omega_dt, bound):
    """The orbital refusal (Omega dt < 1) against the measurement: a circular
    Kepler orbit under KDK stays bound over 1000 steps up to Omega dt = 1.0 and
    reaches positive energy from 1.1 (not the harmonic limit 2)."""
    sc = _kepler_scene(0.0)
    energies = []
    st = sph.initial_state(sc)
    for k in range(1, 101):
        st = sph.run(st, 10 * k * omega_dt, dt=omega_dt, allow_unstable=True, progress=False)
        energies.append(sph.energy(st))
    assert (max(energies) < 0) == bound, max(energies)
    lim = sph.stability_limits(sc)
    assert (omega_dt < lim["dt_orbital"]) == (omega_dt < 1.0)


def test_non_finite_state_stops_and_keeps_last_good_snapshot(tmp_path, monkeypatch):
    # a blow-up is simulated by a force that turns NaN after 44 step evaluations
    # (real unstable runs fling the particles apart before they overflow);
    # what is tested is the run's handling: stop, report, keep the last good state
    import ringtheory.sph.integrator as integ

    real = integ._sph_accelerations
    calls = {"n": 0}

    def failing(*args, **kw):
        calls["n"] += 1
        acc, rho = real(*args, **kw)
        if calls["n"] > 44:       # counts the steps' calls (the run's first force is in .state)
            acc = acc * np.nan
        return acc, rho

    monkeypatch.setattr(integ, "_sph_accelerations", failing)
    sc = sph.ring(n=40, radius=0.9, noise=1e-3, seed=1)
    with pytest.raises(sph.NonFiniteStateError, match="non-finite") as info:
        sph.run(sc, 10.0, dt=0.05, progress=False, snapshot_every=20, snapshot_path=tmp_path)
    good = info.value.state
    assert np.all(np.isfinite(good.positions)) and np.all(np.isfinite(good.velocities))
    assert good.step == 44     # the step before the first NaN force
    saved = sph.load_snapshot(info.value.path)
    assert np.array_equal(saved.positions, good.positions)
    # the periodic snapshots before the failure are kept and finite
    snaps = sorted(tmp_path.glob("snapshot_*.npz"))
    assert [p.name for p in snaps] == ["snapshot_00000020.npz", "snapshot_00000040.npz"]
    assert np.all(np.isfinite(sph.load_snapshot(snaps[-1]).positions))
    # and the saved last good state resumes (with the real force) to the same
    # state as an uninterrupted run
    monkeypatch.setattr(integ, "_sph_accelerations", real)
    direct = sph.run(sc, 3.0, dt=0.05, progress=False)
    resumed = sph.run(saved, 3.0, progress=False)
    assert np.array_equal(direct.positions, resumed.positions)


def _velocity_deviation(state):
    """max |v - v_circular(x)|: the perturbation, whatever its direction."""
    x, v = state.positions, state.velocities
    r = np.hypot(*x.T)
    vc = np.stack((-x[:, 1], x[:, 0]), axis=1) * r[:, None] ** -1.5
    return np.abs(v - vc).max()


def _dense_velocity_jacobian(sc):
    """d a_visc / d v by unit vectors (the force is linear in v for beta = 0)."""
    from ringtheory.sph.forces import sph_accelerations
    from ringtheory.sph.neighbours import build_pairs

    pl = build_pairs(sc.positions, sc.support * sc.h, 0.0)
    n = sc.n
    J = np.zeros((2 * n, 2 * n))
    for k in range(2 * n):
        e = np.zeros(2 * n)
        e[k] = 1.0
        a, _ = sph_accelerations(sc.positions, e.reshape(n, 2), sc.masses, pl, **sc.physics(),
                                 gravity=False)
        J[:, k] = a.ravel()
    return J


def test_power_iteration_finds_the_stiffest_viscous_rate():
    sc = sph.ring(n=60, radius=0.9, alpha=5.0, c=1.0)
    lam_dense = -np.linalg.eigvals(_dense_velocity_jacobian(sc)).real.min()
    lim = sph.stability_limits(sc)
    # Lanczos, stopped at a relative change 1e-5 of the extreme Ritz value
    np.testing.assert_allclose(lim["viscous_rate"], lam_dense, rtol=1e-4)
    # and the step limit with its 1 % margin lies below the true 1/lambda
    assert lim["dt_viscous"] < 1.0 / lam_dense


@pytest.mark.parametrize("z", [0.9, 1.2, 1.5])
def test_stability_limit_measured_against_amplification_matrix(z):
    """Seed the stiffest viscous mode; its per-step growth is the amplification
    matrix's root |g(z)| at z = lambda_max dt: < 1 (decay) below z = 1, > 1 above."""
    sc = sph.ring(n=60, radius=0.9, alpha=5.0, c=1.0)
    J = _dense_velocity_jacobian(sc)
    w, vecs = np.linalg.eig(J)
    top = np.argmin(w.real)
    lam = -w.real[top]
    mode = vecs[:, top].real.reshape(sc.n, 2)
    seeded = sc.with_(velocities=sc.velocities + 1e-10 * mode / np.abs(mode).max())
    dt = z / lam
    growth = np.array([[1 - z / 2, (1 - z) / 2], [-z, -z]])
    predicted = np.abs(np.linalg.eigvals(growth)).max()
    # the perturbation is measured against the unseeded run with the same dt
    # (the discrete circular orbit itself differs from v_circ by O(dt^2))
    runs = {}
    for name, start in (("seeded", seeded), ("plain", sc)):
        s10 = sph.run(start, 10 * dt, dt=dt, allow_unstable=True, progress=False)
        s30 = sph.run(s10, 30 * dt, allow_unstable=True, progress=False)
        runs[name] = (s10.velocities, s30.velocities)
    d10 = np.abs(runs["seeded"][0] - runs["plain"][0]).max()
    d30 = np.abs(runs["seeded"][1] - runs["plain"][1]).max()
    measured = (d30 / d10) ** (1 / 20)
    if z > 1:
        # the seeded mode dominates (no other perturbation); the ring turns by
        # 0.2 rad meanwhile, mixing in slower modes: 3 % on the per-step factor
        np.testing.assert_allclose(measured, predicted, rtol=3e-2)
        assert measured > 1.05
    else:
        # below the limit the seeded mode decays (|g| = 0.87) and what is left
        # is the seed's share of the slow, physical modes: no growth per step
        assert measured < 1.02


def test_unstable_dt_grows_the_stiffest_mode():
    # from noise: above the limit the run departs from the stable one
    sc = sph.ring(n=100, radius=0.9, alpha=5.0, c=1.0, noise=1e-9, seed=1)
    lim = sph.stability_limits(sc)
    bad = sph.run(sc, 100 * 1.5 * lim["dt_viscous"], dt=1.5 * lim["dt_viscous"],
                  allow_unstable=True, progress=False)
    ok = sph.run(sc, 100 * 0.9 * lim["dt_viscous"], dt=0.9 * lim["dt_viscous"], progress=False)
    assert _velocity_deviation(bad) > 1e3 * _velocity_deviation(ok)


@pytest.mark.parametrize("bad", [dict(t_end=float("nan")), dict(t_end=-1.0), dict(dt=0.0),
                                 dict(dt=float("inf")), dict(snapshot_every=0, snapshot_path="x"),
                                 dict(snapshot_every=2.5, snapshot_path="x"),
                                 dict(snapshot_every=3)])
def test_run_rejects_bad_input(bad, tmp_path):
    kw = dict(t_end=1.0)
    kw.update(bad)
    if "snapshot_path" in kw:
        kw["snapshot_path"] = tmp_path / kw["snapshot_path"]
    name = [k for k in bad if k != "snapshot_path"][0]
    with pytest.raises(ValueError, match=name):
        sph.run(sph.ring(n=20), progress=False, **kw)
    with pytest.raises(ValueError, match="scene_or_state"):
        sph.run(42, 1.0)


def test_scheme_is_second_order_with_the_velocity_dependent_force():
    # a strongly viscous noisy ring, three steps against a 1/1600 reference:
    # the error falls by 4 per halving (measured 4.01, 4.05); a first-order
    # treatment of the velocity dependence would give 2
    sc = sph.ring(n=50, alpha=2.0, c=0.5, noise=1e-3, seed=3)
    ref = sph.run(sc, 1.0, dt=1 / 1600, progress=False)
    errs = [np.abs(sph.run(sc, 1.0, dt=dt, progress=False).velocities - ref.velocities).max()
            for dt in (1 / 50, 1 / 100, 1 / 200)]
    for a, b in zip(errs, errs[1:]):
        assert 3.6 < a / b < 4.4, errs


def test_resume_is_bit_identical_across_thread_counts(tmp_path, monkeypatch):
    """A run on 2 threads resumed on 1 repeats the 1-thread run bit for bit:
    the pair chunks have fixed boundaries and their sums are added in order."""
    from ringtheory.sph import neighbours

    monkeypatch.setattr(neighbours, "CHUNK_PAIRS", 500)   # several chunks at this size
    sc = sph.annulus(n_rings=3, n_particles=200)
    one = sph.run(sc, 0.3, progress=False, threads=1)
    two = sph.run(sc, 0.3, progress=False, threads=2, snapshot_every=10, snapshot_path=tmp_path)
    assert len(two.pairs.chunks()) > 1 and two.pairs.builds > 1
    assert np.array_equal(two.positions, one.positions)
    resumed = sph.run(tmp_path / "snapshot_00000010.npz", 0.3, progress=False, threads=1)
    assert np.array_equal(resumed.positions, one.positions)
    assert np.array_equal(resumed.velocities, one.velocities)


def test_default_start_up_needs_no_lanczos(monkeypatch):
    """run()'s default dt comes from the one-pass bound; the Lanczos estimate is
    asked only for a requested dt the bound does not prove stable, which is then
    accepted below the Lanczos limit and refused above it."""
    from ringtheory.sph import stability

    sc = sph.ring(n=100, radius=0.9, alpha=5.0, c=1.0)    # viscous-limited
    lim = sph.stability_limits(sc)
    assert lim["viscous_rate_bound"] >= lim["viscous_rate"]
    calls = []
    real = stability._lanczos_largest
    monkeypatch.setattr(stability, "_lanczos_largest",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    st = sph.run(sc, 0.0, progress=False)
    assert calls == [] and st.dt == lim["dt_default"]
    assert st.dt <= stability.DT_VISCOUS_FRACTION / lim["viscous_rate"]
    sph.run(sc, 0.0, dt=0.99 / lim["viscous_rate_bound"], progress=False)
    assert calls == []
    dt_between = 0.5 * (1.0 / lim["viscous_rate_bound"] + lim["dt_viscous"])
    sph.run(sc, 0.0, dt=dt_between, progress=False)
    assert calls == [1]
    with pytest.raises(ValueError, match="unstable"):
        sph.run(sc, 0.0, dt=1.05 * lim["dt_viscous"], progress=False)


def test_fixed_h_run_rechecks_the_viscous_bound(tmp_path, monkeypatch):
    """Every RECHECK_STEPS steps a fixed-h run recomputes the one-pass bound; a dt the
    bound no longer proves stable goes to the Lanczos estimate, which stops a dt beyond
    the limit (with a snapshot) and lets a stable one go on."""
    from ringtheory.sph import integrator

    sc = sph.annulus(3, 150)
    st0 = sph.run(sc, 0.0, progress=False)
    bounds, checks = [], []
    real_bound, real_check = integrator._viscous_rate_bound, integrator._recheck_viscous_limit
    monkeypatch.setattr(integrator, "RECHECK_STEPS", 2)
    monkeypatch.setattr(integrator, "_viscous_rate_bound",
                        lambda *a: bounds.append(1) or real_bound(*a))
    out = sph.run(st0, 10 * st0.dt, progress=False)
    assert len(bounds) == 5 and not checks            # the default dt: the bound suffices
    # a bound that has grown past 1/dt (simulated): the Lanczos check runs and passes dt
    monkeypatch.setattr(integrator, "_viscous_rate_bound", lambda *a: 2.0 / st0.dt)
    monkeypatch.setattr(integrator, "_recheck_viscous_limit",
                        lambda *a: checks.append(1) or real_check(*a))
    out = sph.run(out, out.time + 4 * out.dt, progress=False)
    assert len(checks) == 2
    # and a limit that has shrunk below dt (simulated): the run stops, keeping a snapshot
    monkeypatch.setattr(integrator, "_viscous_limit",
                        lambda s, *a: (2.0 / st0.dt, 0.5 * st0.dt))
    with pytest.raises(ValueError, match="became unstable.*bound on the viscous rate grew"):
        sph.run(out, out.time + 4 * out.dt, progress=False, snapshot_path=tmp_path)
    assert list(tmp_path.glob("snapshot_*.npz"))


def test_a_particle_falling_inwards_stops_the_run_with_its_state(tmp_path, monkeypatch):
    """The orbital limit is checked during the run too: a particle given almost no
    angular momentum falls towards the centre, and once Omega dt >= 1 at its radius the
    run stops with an UnstableStepError (a ValueError) carrying a finite state and its
    snapshot, instead of integrating a Kepler orbit with a few steps per period."""
    from ringtheory.sph import integrator

    sc = sph.ring(20)
    v = np.array(sc.velocities)
    v[0] *= 0.05                                  # nearly radial plunge from r = 1
    sc = sc.with_(velocities=v)
    monkeypatch.setattr(integrator, "RECHECK_STEPS", 1)
    with pytest.raises(sph.UnstableStepError, match="moved in to r =") as err:
        sph.run(sc, 3.0, progress=False, snapshot_path=tmp_path)
    st = err.value.state
    r = np.hypot(*st.positions.T)
    assert np.all(np.isfinite(st.positions)) and st.dt * r.min() ** -1.5 >= 1.0
    assert err.value.path is not None and err.value.path.exists()
    assert isinstance(err.value, ValueError) and err.value.time == st.time
    # allow_unstable skips the check (for measuring limits)
    out = sph.run(sc, 0.5, progress=False, allow_unstable=True)
    assert out.time == 0.5


def test_adaptive_run_uses_the_threads_it_is_given(monkeypatch):
    """run(threads=) reaches the adaptive path (h solve, density and force sums), and
    the adaptive run is the same bit for bit on 1 and 2 threads."""
    from ringtheory.sph import neighbours, smoothing

    monkeypatch.setattr(neighbours, "CHUNK_PAIRS", 500)   # several chunks at this size
    seen = []
    real = smoothing.run_pieces

    def spy(fn, items, threads=None):
        seen.append(threads)
        return real(fn, items, threads)

    sc = sph.annulus(n_rings=3, n_particles=200, smoothing="adaptive")
    monkeypatch.setattr(smoothing, "run_pieces", spy)     # (after the scene's own h solve)
    one = sph.run(sc, 0.1, progress=False, threads=1)
    assert seen and set(seen) == {1}, set(seen)
    seen.clear()
    two = sph.run(sc, 0.1, progress=False, threads=2)
    assert set(seen) == {2}, set(seen)
    assert len(two.pairs.chunks()) > 1
    assert np.array_equal(two.positions, one.positions)
    assert np.array_equal(two.h_values, one.h_values)
