"""Where the explicit scheme goes unstable, against the linearised viscous ring
operator of ringtheory.linear."""
import numpy as np
import pytest

from ringtheory import linear, spectrum, sph
from ringtheory.sph.scenes import _place

N, A, ALPHA, C = 60, 0.9, 5.0, 1.0        # a strongly viscous ring: stiff, fast to test


def _stiffest():
    sc = sph.ring(n=N, radius=A, alpha=ALPHA, c=C)
    ru = spectrum.ring_units(N, A, sc.h, ALPHA, C, sc.eta2)
    L = linear.ring_linear_operator(N, ru["h"], ru["g"], ru["eta2"], model="full")
    w, vecs = np.linalg.eig(L)
    top = np.argmin(w.real)
    # ring units (1/tau) -> code units: times Omega = a^{-3/2}
    return sc, -w[top].real * A ** -1.5, vecs[:, top].real


def test_lanczos_viscous_rate_matches_linear_operator():
    sc, lam_L, _ = _stiffest()
    lam = sph.stability_limits(sc)["viscous_rate"]
    # the linear operator includes the orbital (Coriolis, tidal) terms that the
    # Cartesian velocity Jacobian does not: they shift the stiff eigenvalue by
    # O(Omega^2 / lambda) ~ 2e-4 relative (measured 7e-4)
    np.testing.assert_allclose(lam, lam_L, rtol=2e-3)


def _growth_per_step(sc, mode, dt, steps=(10, 30)):
    """Per-step factor of the seeded perturbation, against the unseeded run."""
    q, s, dq, ds = np.split(mode / np.abs(mode).max() * 1e-10, 4)
    pos, vel = _place(A, sc.theta0, q, s, dq, ds)
    seeded = sc.with_(positions=pos, velocities=vel)
    d = []
    for start in (seeded, sc):
        a = sph.run(start, steps[0] * dt, dt=dt, allow_unstable=True, progress=False)
        b = sph.run(a, steps[1] * dt, allow_unstable=True, progress=False)
        d.append((a.velocities, b.velocities))
    d0 = np.abs(d[0][0] - d[1][0]).max()
    d1 = np.abs(d[0][1] - d[1][1]).max()
    return (d1 / d0) ** (1.0 / (steps[1] - steps[0]))


def test_measured_instability_threshold_matches_linear_operator():
    """Seed the linear operator's stiffest eigenvector, measure its per-step growth
    just above the predicted limit and extrapolate to where it is 1."""
    sc, lam_L, mode = _stiffest()
    zs = np.array([1.1, 1.2])
    g = np.array([_growth_per_step(sc, mode, z / lam_L) for z in zs])
    assert np.all(g > 1.05), g
    # linear extrapolation of |g|(dt) to |g| = 1; the curvature of the exact
    # |g(z)| makes this land 0.2 % below z = 1 (1.1347, 1.2718 -> z = 0.998)
    dts = zs / lam_L
    dt_star = dts[0] - (g[0] - 1.0) * (dts[1] - dts[0]) / (g[1] - g[0])
    np.testing.assert_allclose(dt_star, 1.0 / lam_L, rtol=2e-2)
    # the refusal threshold of run() sits just below it
    assert sph.stability_limits(sc)["dt_viscous"] < dt_star


@pytest.mark.parametrize("name", ["ring", "double_ring", "annulus", "beta", "shifted_force"])
def test_viscous_rate_bound_is_an_upper_bound(name):
    """The one-pass bound of run()'s start-up never lies below lambda_max (dense
    eigenvalues of the velocity Jacobian), and is close to it where the
    derivation says (a ring's stiffest mode alternates along the ring)."""
    from ringtheory.sph.stability import viscous_rate_bound
    from ringtheory.sph.state import _ensure_forces

    scenes = {"ring": sph.ring(n=40, radius=0.9, alpha=5.0, c=1.0),
              "double_ring": sph.double_ring(1.5, n=30, alpha=2.0, c=0.5),
              "annulus": sph.annulus(n_rings=3, n_particles=120),
              "beta": sph.ring(n=40, radius=0.9, alpha=1.0, c=0.5, beta=2.0, noise=1e-2, seed=4),
              "shifted_force": sph.double_ring(1.5, n=30, alpha=2.0, c=0.5, support=2.5,
                                               kernel="shifted_force")}
    sc = scenes[name]
    st = sph.initial_state(sc)
    _ensure_forces(st, 0.5)
    bound = viscous_rate_bound(st)
    # dense Jacobian by central differences in v (exact for beta = 0; for beta > 0
    # the slope with 2 beta |mu| is the derivative where mu != 0)
    n = sc.n
    eps = 1e-7
    J = np.zeros((2 * n, 2 * n))
    for k in range(2 * n):
        dv = np.zeros(2 * n)
        dv[k] = eps
        ap, _ = sph.sph_accelerations(st.positions, st.velocities + dv.reshape(n, 2), sc.masses,
                                      st.pairs, **sc.physics(), gravity=False)
        am, _ = sph.sph_accelerations(st.positions, st.velocities - dv.reshape(n, 2), sc.masses,
                                      st.pairs, **sc.physics(), gravity=False)
        J[:, k] = ((ap - am) / (2 * eps)).ravel()
    lam = np.abs(np.linalg.eigvals(J)).max()
    # the bound is rigorous; the finite differences are good to ~1e-6 relative
    assert bound >= lam * (1 - 1e-5), (bound, lam)
    if name == "ring":
        assert bound < 1.1 * lam
    assert bound < 2.5 * lam


@pytest.mark.parametrize("make", [lambda: sph.annulus(3, 150), lambda: sph.ring(50),
                                  lambda: sph.annulus(3, 150, switch=True)])
def test_start_up_takes_the_rate_bound_from_the_first_force_pass(make, monkeypatch):
    """run() sets its default dt from the bound computed in the same pass as the first
    force; it equals the separate one-pass bound to round-off, and no second pass is made."""
    from ringtheory.sph import stability

    st = sph.run(make(), 0.0, progress=False)
    fused = st._rate_bound[1]
    assert fused == pytest.approx(stability._viscous_rate_bound(st), rel=1e-12)
    calls = []
    real = stability._viscous_rate_bound
    monkeypatch.setattr(stability, "_viscous_rate_bound", lambda *a: calls.append(1) or real(*a))
    again = sph.run(make(), 0.0, progress=False)
    assert not calls and again.dt == st.dt


@pytest.mark.parametrize("smoothing, kernel", [("fixed", "cut"), ("adaptive", "cut"),
                                               ("fixed", "shifted_force")])
def test_viscous_jacobian_is_the_velocity_derivative_of_the_force(smoothing, kernel):
    """The Lanczos operator is d a / d v: with beta = 0 and no switch the viscous force
    is linear in v, so ``a(x, v + w) - a(x, v)`` is ``J w`` to round-off, on an annulus
    whose list also holds the skin's pairs beyond the cut (which the operator drops)."""
    from ringtheory.sph.smoothing import adaptive_accelerations
    from ringtheory.sph.stability import _viscous_jacobian

    sc = sph.annulus(n_rings=5, n_particles=400, smoothing=smoothing, kernel=kernel)
    st = sph.run(sc, 0.0, progress=False)
    apply = _viscous_jacobian(st)
    w = np.random.default_rng(2).standard_normal((st.n, 2)) * 1e-2
    phys = sc.physics()
    if smoothing == "fixed":
        def acc(v):
            return sph.sph_accelerations(st.positions, v, st.masses, st.pairs, **phys,
                                         gravity=False)[0]
    else:
        def acc(v):
            return adaptive_accelerations(st.positions, v, st.masses, st.pairs,
                                          st.smoothing_lengths, **phys, gravity=False)[0]
    r = st.positions[st.pairs.i] - st.positions[st.pairs.j]
    assert np.any(np.hypot(*r.T) > sc.support * sc.h)       # the skin's pairs are there
    want = acc(st.velocities + w) - acc(st.velocities)
    # (the difference loses the digits of a(v) itself: ~1e-16 of |a(v)| / |J w|)
    scale = np.abs(acc(st.velocities)).max() + np.abs(want).max()
    np.testing.assert_allclose(apply(w), want, rtol=0, atol=1e-12 * scale)
