"""Growth-rate spectrum of the viscous ring: exact roots of (15) and of the full mode matrix.

Independent routes used as references: the real-space operator
``ringtheory.linear.ring_linear_operator`` (4n x 4n, no Fourier modes), the SPH
viscous force in code units (unit conversion), the printed cubic (15)
substituted back, and the mode matrix of ``ringtheory.linear``.
"""
import math

import numpy as np
import pytest
import scipy.linalg

from ringtheory import lattice as L
from ringtheory import spectrum as S
from ringtheory.dispersion import dispersion_roots

N, RADIUS, ALPHA, C = 200, 0.9, 0.07, 0.05
DTH = 2 * np.pi / N


# ------------------------------------------------------------------ units
@pytest.mark.parametrize("radius", [0.5, 0.9, 2.0])
@pytest.mark.parametrize("k", [1, 7, 20])
def test_ring_g_from_sph_force_in_code_units(radius, k):
    # the 2D SPH viscous force on a ring of radius a in code units (G M = 1), with
    # tangential velocity a Omega (1 + s_j), s_j = cos(k Theta_j) = d sigma_j / d tau,
    # must give (a^2/GM) F_phi = -g Phi(k) with g = ring_g and Phi in ring units:
    # this checks the scaling g = 2 alpha (c sqrt a)(h/a)/eps; same sums, so round-off only
    n, alpha, c = 24, 0.07, 0.05
    h = 1.2 * (2 * np.pi / n) * radius
    eps = L.ring_epsilon(n, h / radius)
    omega = radius ** -1.5
    theta = 2 * np.pi * np.arange(n) / n
    pos = radius * np.stack([np.cos(theta), np.sin(theta)], 1)
    tang = np.stack([-np.sin(theta), np.cos(theta)], 1)
    vel = radius * omega * (1 + np.cos(k * theta))[:, None] * tang
    F = np.zeros(2)
    for j in range(1, n):
        rij = pos[0] - pos[j]
        r2 = rij @ rij
        W = math.exp(-r2 / h**2) / (math.pi * h**2)
        F += (h**2 / eps) * alpha * c * h * ((vel[0] - vel[j]) @ rij) / r2 * (-2 * rij / h**2) * W
    phi, _ = L.lattice_sums(k, n, h / radius)
    g = S.ring_g(n, radius, h, alpha, c)
    assert math.isclose(radius**2 * F[1], -g * phi, rel_tol=1e-11), (radius**2 * F[1], -g * phi)


def test_scaling_between_radii():
    # same ring-unit problem at a = 0.9 and a = 3.6: identical omega, growth ~ a^{-3/2}
    a1, a2 = 0.9, 3.6
    h1 = 0.8 * DTH * a1
    s1 = S.growth_rates(60, a1, h1, ALPHA, C, model="full")
    s2 = S.growth_rates(60, a2, h1 * a2 / a1, ALPHA, C * math.sqrt(a1 / a2), model="full")
    np.testing.assert_allclose(s2.omega, s1.omega, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(s2.growth_rate * a2**1.5, s1.growth_rate * a1**1.5, rtol=1e-10, atol=1e-14)
    assert math.isclose(s2.efolding_periods, s1.efolding_periods, rel_tol=1e-10)


# ------------------------------------------------------------------ full model
def _eigs_real_space(n, radius, h, alpha, c, eta2, model):
    from ringtheory.linear import ring_linear_operator

    ru = S.ring_units(n, radius, h, alpha, c, eta2)
    Lop = ring_linear_operator(n, ru["h"], ru["g"], eta2=ru["eta2"], model=model)
    return np.linalg.eigvals(Lop), ru


def _match_multiset(a, b, tol):
    a, b = list(a), list(b)
    worst = 0.0
    for x in a:
        d = np.abs(np.array(b) - x)
        i = int(np.argmin(d))
        worst = max(worst, d[i])
        b.pop(i)
    return worst < tol, worst


@pytest.mark.parametrize("n,hr", [(16, 0.8), (15, 1.5), (24, 0.5)])
def test_full_spectrum_equals_real_space_operator(n, hr):
    # eigenvalues of the 4n x 4n real-space operator = {0 per k} U {i omega(k)} for
    # k = 0..n//2 and their mirror -conj(omega) for the modes k > n/2 (real field)
    h = hr * 2 * np.pi / n * RADIUS
    s = S.growth_rates(n, RADIUS, h, ALPHA, C, model="full")
    lam_ref, ru = _eigs_real_space(n, RADIUS, h, ALPHA, C, None, "full")
    lam = [0.0] * n
    for k in range(n):
        if k <= n // 2:
            lam += list(1j * s.omega[k])
        else:
            lam += list(1j * (-np.conj(s.omega[n - k])))
    # dense eigensolver on a 4n matrix: ~1e-12 absolute (the k = 0 epicycle pair is
    # an exact double at omega = +-1 in the real-space matrix; a mild split there)
    ok, worst = _match_multiset(lam, lam_ref, 1e-7)
    assert ok, worst
    assert math.isclose(np.max(lam_ref.real) * ru["Omega"], np.max(s.growth_rate), rel_tol=1e-7)


def test_root_order_continuation():
    # at small g the three roots sit next to 0, 1, -1 in that order (continuation from g = 0)
    s = S.growth_rates(N, RADIUS, 0.79 * DTH * RADIUS, 1e-3, C, model="full")
    np.testing.assert_allclose(s.omega, np.broadcast_to([0, 1, -1], s.omega.shape), atol=0.05)
    # shapes, fastest k, units
    assert s.k.shape == (N // 2 + 1,) and s.omega.shape == (N // 2 + 1, 3)
    assert s.growth_rate.shape == (N // 2 + 1,)
    assert s.fastest_k == 1 + int(np.argmax(s.growth_rate[1:]))
    assert math.isclose(s.efolding_periods, 1 / (s.growth_rate[s.fastest_k] * 2 * np.pi * RADIUS**1.5))
    with pytest.raises(ValueError):
        s.omega[0, 0] = 1.0          # frozen arrays


# ------------------------------------------------------------------ paper model
@pytest.mark.parametrize("hr", [0.5, 0.79, 2.0])
def test_paper_roots_satisfy_printed_cubic(hr):
    s = S.growth_rates(N, RADIUS, hr * DTH * RADIUS, ALPHA, C, eta2=0.0, model="paper")
    g, Phi, Psi = s.g, s.Phi[:, None], s.Psi[:, None]
    w = s.omega
    res = w**3 - 1j * g * Phi * w**2 + (2j * g * Psi - 1) * w - 3j * g * Phi      # (15), printed
    assert np.max(np.abs(res)) < 1e-12
    # exact lattice sums and epsilon were used
    phi, psi = L.lattice_sums(s.k, N, hr * DTH)
    np.testing.assert_allclose(s.Phi, phi, rtol=1e-14)
    assert math.isclose(s.epsilon, L.ring_epsilon(N, hr * DTH))


@pytest.mark.parametrize("n,hr,eta2_over_h2", [(200, 0.79, 0.0), (200, 1.5, 0.01), (31, 0.6, 0.0)])
def test_paper_roots_equal_paper_mode_matrix(n, hr, eta2_over_h2):
    # two independent routes: roots of (15) with this module's lattice sums versus
    # eigenvalues of linear.mode_matrix(model="paper") (its own pair-force sums).
    # The 4x4 matrix has one extra eigenvalue, exactly 0 (static azimuthal pattern)
    from ringtheory.linear import mode_matrix

    h = hr * 2 * np.pi / n * RADIUS
    eta2 = eta2_over_h2 * h**2
    s = S.growth_rates(n, RADIUS, h, ALPHA, C, eta2=eta2, model="paper")
    ru = S.ring_units(n, RADIUS, h, ALPHA, C, eta2)
    M = mode_matrix(s.k, n, ru["h"], ru["g"], eta2=ru["eta2"], model="paper")
    lam = np.linalg.eigvals(M)                                          # (K, 4)
    for kk in range(1, s.k.size):
        ref = list(lam[kk])
        # the zero root: smallest |lambda|, and it is zero to round-off
        i0 = int(np.argmin(np.abs(ref)))
        assert abs(ref[i0]) < 1e-12
        ref.pop(i0)
        ok, worst = _match_multiset(1j * s.omega[kk], ref, 1e-10)
        assert ok, (kk, worst)


def test_paper_and_full_agree_where_the_dropped_term_vanishes():
    # k = n/2 alternates q between neighbours, so (qdot_i + qdot_j)(1 - cos z) nearly
    # cancels in the sums; the two models then agree closely; at k = 1 they differ
    h = 0.79 * DTH * RADIUS
    sp_ = S.growth_rates(N, RADIUS, h, ALPHA, C, model="paper")
    sf = S.growth_rates(N, RADIUS, h, ALPHA, C, model="full")
    assert abs(sp_.growth_rate[N // 2] / sf.growth_rate[N // 2] - 1) < 1e-4
    assert sp_.fastest_k == sf.fastest_k == N // 2


def test_first_order_growth_small_g():
    # (18): 3 g Phi; exact/first-order -> 1 as g -> 0 (error O(g))
    h = 0.79 * DTH * RADIUS
    for alpha, tol in ((1e-3, 1e-2), (1e-4, 1e-3)):
        s = S.growth_rates(N, RADIUS, h, alpha, C, eta2=0.0, model="paper")
        fo = S.first_order_growth(s)
        gam = -s.omega[1:, 0].imag * RADIUS ** -1.5
        assert np.max(np.abs(gam / fo[1:] - 1)) < tol


# ------------------------------------------------------------------ eigenmode
@pytest.mark.parametrize("model", ["full", "paper"])
@pytest.mark.parametrize("k", [1, 13, 100])
def test_eigenmode_is_eigenvector_of_real_space_operator(model, k):
    # seed the complex mode on the ring: L z = lambda z with the real-space operator
    from ringtheory.linear import ring_linear_operator

    n, h = N, 0.79 * DTH * RADIUS
    em = S.eigenmode(n, RADIUS, h, ALPHA, C, k, model=model)
    ru = S.ring_units(n, RADIUS, h, ALPHA, C, None)
    Lop = ring_linear_operator(n, ru["h"], ru["g"], eta2=ru["eta2"], model=model)
    theta = 2 * np.pi * np.arange(n) / n
    ph = np.exp(1j * k * theta)
    lam = 1j * em.omega
    z = np.concatenate([em.A * ph, em.B * ph, lam * em.A * ph, lam * em.B * ph])
    assert np.max(np.abs(Lop @ z - lam * z)) < 1e-10 * np.max(np.abs(z))
    assert math.isclose(max(abs(em.A), abs(em.B)), 1.0, rel_tol=1e-14)
    assert math.isclose(em.growth_rate, -em.omega.imag * RADIUS ** -1.5, rel_tol=1e-14)
    # the fastest of the three modes for that k
    s = S.growth_rates(n, RADIUS, h, ALPHA, C, model="full") if model == "full" else None
    if s is not None:
        assert math.isclose(em.growth_rate, s.growth_rate[k], rel_tol=1e-9)
    q, sig, dq, dsig = em.perturbation(theta, 1e-6)
    np.testing.assert_allclose(q, 1e-6 * np.real(em.A * ph), rtol=1e-14)


def test_eigenmode_paper_satisfies_13_14():
    n, h, k = N, 0.79 * DTH * RADIUS, 37
    em = S.eigenmode(n, RADIUS, h, ALPHA, C, k, eta2=0.0, model="paper")
    s = S.growth_rates(n, RADIUS, h, ALPHA, C, eta2=0.0, model="paper")
    g, Phi, Psi, w, A, B = s.g, s.Phi[k], s.Psi[k], em.omega, em.A, em.B
    assert abs((-w**2 - 3) * A - 2j * w * B - g * B * w * Psi) < 1e-12      # (13)
    assert abs(-w**2 * B + 2j * w * A + g * B * 1j * w * Phi) < 1e-12       # (14)
    assert np.min(np.abs(s.omega[k] - w)) < 1e-10


# ------------------------------------------------------------------ onset prediction
def _expected_width_real_space(n, radius, h, alpha, c, amp, az, t, model):
    # exact expectation with the 4n x 4n propagator: x(t) = P x0, x0 = (q0, s0, 0, 0) iid;
    # E sum_i (q_i - mean q)^2 / n = tr(C Pqq Pqq^T C) amp^2 / n + tr(C Pqs Pqs^T C) az^2 / n
    from ringtheory.linear import ring_linear_operator

    ru = S.ring_units(n, radius, h, alpha, c, None)
    Lop = ring_linear_operator(n, ru["h"], ru["g"], eta2=ru["eta2"], model=model)
    Cm = np.eye(n) - 1.0 / n
    out = []
    for tt in np.atleast_1d(t):
        P = scipy.linalg.expm(Lop * tt * ru["Omega"])
        Pqq, Pqs = Cm @ P[:n, :n], Cm @ P[:n, n:2 * n]
        ms = (amp**2 * np.sum(Pqq**2) + az**2 * np.sum(Pqs**2)) / n
        out.append(radius * math.sqrt(ms))
    return np.array(out)


@pytest.mark.parametrize("model", ["full", "paper"])
def test_predict_onset_against_real_space_expectation(model):
    n, h = 32, 0.8 * (2 * np.pi / 32) * RADIUS
    s = S.growth_rates(n, RADIUS, h, ALPHA, C, model=model)
    amp, az = 1e-4, 3e-4
    pred = S.predict_onset(s, amp, 0.05 * RADIUS, azimuthal_amplitude=az)
    t = np.array([0.0, 0.3, 1.0, 3.0]) * pred.time
    ref = _expected_width_real_space(n, RADIUS, h, ALPHA, C, amp, az, t, model)
    # expm of a 128-matrix vs eigen-decomposition: ~1e-9 relative
    np.testing.assert_allclose(pred.width_at(t), ref, rtol=1e-7)
    assert math.isclose(pred.initial_width, RADIUS * amp * math.sqrt((n - 1) / n), rel_tol=1e-12)
    assert math.isclose(float(pred.width_at(pred.time)), pred.width, rel_tol=1e-9)
    assert math.isclose(pred.periods, pred.time / (2 * np.pi * RADIUS**1.5))


def test_predict_onset_monte_carlo():
    # independent of the expectation algebra: seed random rings, propagate with the real-space
    # operator, average the squared width over 400 seeds (statistical error ~ 1/sqrt(400 * modes))
    from ringtheory.linear import ring_linear_operator

    n, h = 24, 0.8 * (2 * np.pi / 24) * RADIUS
    s = S.growth_rates(n, RADIUS, h, ALPHA, C, model="full")
    pred = S.predict_onset(s, 1e-4, 1e-2)
    ru = S.ring_units(n, RADIUS, h, ALPHA, C, None)
    Lop = ring_linear_operator(n, ru["h"], ru["g"], eta2=ru["eta2"], model="full")
    P = scipy.linalg.expm(Lop * pred.time * ru["Omega"])
    rng = np.random.default_rng(20261213)
    x0 = np.zeros((4 * n, 400))
    x0[:2 * n] = 1e-4 * rng.standard_normal((2 * n, 400))
    q = (P @ x0)[:n]
    ms = np.mean(np.var(q, axis=0))
    w_mc = RADIUS * math.sqrt(ms)
    # the fastest pair of modes (k, n-k) dominates: ~2 x 400 chi^2 degrees of freedom,
    # relative std of the mean square ~ 1/sqrt(400) = 5 %, of the width 2.5 %; 4 sigma
    assert abs(w_mc / pred.width - 1) < 0.10, (w_mc, pred.width)


def test_predict_onset_late_slope_and_dict_input():
    h = 0.79 * DTH * RADIUS
    s = S.growth_rates(N, RADIUS, h, ALPHA, C, model="full")
    pred = S.predict_onset({"n": N, "radius": RADIUS, "h": h, "alpha": ALPHA, "c": C, "model": "full"},
                           1e-6, 1e-3)
    assert pred.time > 0 and np.isfinite(pred.time)
    gmax = np.max(s.growth_rate)

    def slope(t1):
        t2 = t1 + 5 * s.efolding_time
        return math.log(float(pred.width_at(t2)) / float(pred.width_at(t1))) / (t2 - t1)

    # the width grows at the largest growth rate once the fastest modes dominate; the
    # band of nearly equal rates near k = n/2 (gamma ~ gmax - b (k - n/2)^2) makes the
    # sum grow as e^{gmax t}/t^{1/4}: the slope approaches gmax from below as 1/(4t)
    early, late = slope(pred.time), slope(pred.time + 50 * s.efolding_time)
    assert early < late < gmax * (1 + 1e-9)
    assert abs(late / gmax - 1) < 0.01, late / gmax
    # already wide: onset at t = 0; bigger seed: earlier onset
    assert S.predict_onset(s, 1e-2, 1e-3).time == 0.0
    assert S.predict_onset(s, 1e-5, 1e-3).time < pred.time


# ------------------------------------------------------------------ the paper's ring
def test_h_range_prediction_rows():
    rows = S.h_range_prediction(h_over_dtheta=(0.5, 1.0), models=("full",))
    assert len(rows) == 3
    r49 = [r for r in rows if abs(r["epsilon"] - 4 / 9) < 1e-9]
    assert len(r49) == 1
    for r in rows:
        s = S.growth_rates(N, RADIUS, r["h"], ALPHA, C, model="full")
        assert r["fastest_k_full"] == s.fastest_k
        assert math.isclose(r["efolding_periods_full"], s.efolding_periods)


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize("args,kw,name", [
    ((2, 0.9, 0.02, 0.07, 0.05), {}, "n"),
    ((20.5, 0.9, 0.02, 0.07, 0.05), {}, "n"),
    ((20, 0.0, 0.02, 0.07, 0.05), {}, "radius"),
    ((20, 0.9, np.nan, 0.07, 0.05), {}, "h"),
    ((20, 0.9, 0.02, -0.07, 0.05), {}, "alpha"),
    ((20, 0.9, 0.02, 0.07, np.inf), {}, "c"),
    ((20, 0.9, 0.02, 0.07, 0.05), {"eta2": -1.0}, "eta2"),
    ((20, 0.9, 0.02, 0.07, 0.05), {"model": "exact"}, "model"),
    ((20, 0.9, [0.02, 0.03], 0.07, 0.05), {}, "h"),
])
def test_bad_input_growth_rates(args, kw, name):
    with pytest.raises(ValueError, match=name):
        S.growth_rates(*args, **{"model": "full", **kw})


@pytest.mark.parametrize("k", [0, 20, 1.5, True])
def test_bad_input_eigenmode(k):
    with pytest.raises(ValueError, match="k"):
        S.eigenmode(20, 0.9, 0.02, 0.07, 0.05, k)


def test_bad_input_onset():
    s = S.growth_rates(20, 0.9, 0.03, 0.07, 0.05, model="full")
    for kw, name in (({"amplitude": 0.0, "width": 0.1}, "amplitude"),
                     ({"amplitude": 1e-3, "width": np.nan}, "width"),
                     ({"amplitude": 1e-3, "width": 0.1, "azimuthal_amplitude": -1}, "azimuthal_amplitude"),
                     ({"amplitude": 1e-3, "width": 0.1, "t_max": 0.0}, "t_max")):
        with pytest.raises(ValueError, match=name):
            S.predict_onset(s, **kw)
    with pytest.raises(ValueError, match="spectrum"):
        S.predict_onset([1, 2], 1e-3, 0.1)
    with pytest.raises(ValueError, match="n"):
        S.ring_g(2, 0.9, 0.02, 0.07, 0.05)


@pytest.mark.parametrize("model", ["paper", "full"])
@pytest.mark.parametrize("hr", [0.5, 0.79, 3.0])
def test_exact_branches_one_grows_two_decay(model, hr):
    # (16)-(18) read exactly: for every k >= 1 the omega ~ gamma root grows and the
    # omega ~ +-1 roots are damped (this test fails if any k breaks that)
    s = S.growth_rates(N, RADIUS, hr * DTH * RADIUS, ALPHA, C, model=model)
    rates = s.mode_growth_rates[1:]
    assert np.all(rates[:, 0] > 0)
    assert np.all(rates[:, 1:] < 0)
    np.testing.assert_array_equal(s.growth_rate[1:], rates[:, 0])


@pytest.mark.parametrize("alpha,c", [(0.07, 0.05), (1.0, 1.0), (5.0, 3.0)])
def test_continuation_order_equals_dispersion_roots_order(alpha, c):
    # the full model's roots are ordered by continuation from g = 0; applied to the
    # paper's mode matrix it must reproduce dispersion_roots' order [gamma, 1+gamma, -1+gamma]
    # element by element, also at large g where the roots move far from (0, 1, -1)
    n, h = 60, 0.9 * (2 * np.pi / 60) * RADIUS
    ru = S.ring_units(n, RADIUS, h, alpha, c, 0.0)
    k = np.arange(n // 2 + 1)
    phi, psi = L.lattice_sums(k, n, ru["h"])
    ref = dispersion_roots(ru["g"], phi, psi)
    got = S._matrix_roots(k, n, ru["h"], ru["g"], 0.0, "paper")
    # past a collision of the omega ~ +-1 branches (at k = n/2, Psi = 0, they meet on the
    # imaginary axis and stay there) which one is called "+1" is a convention: compare sets
    collided = np.all(np.abs(ref[:, 1:].real) < 1e-9, axis=1)
    np.testing.assert_allclose(got[~collided], ref[~collided], atol=1e-9)
    np.testing.assert_allclose(np.sort_complex(got[collided]), np.sort_complex(ref[collided]), atol=1e-9)
    if alpha < 0.1:
        assert not collided.any()     # the paper's parameters are far from any collision
