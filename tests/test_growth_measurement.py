"""measure_growth_rate: mode projection, fit, filter, and the measured rates themselves.

References: synthetic modes built here from known amplitudes; the exact roots
of (15) (``ringtheory.spectrum.growth_rates``, eigenvalues of the 4x4 mode
matrix), which the SPH run knows nothing about.
"""
import math

import numpy as np
import pytest

from ringtheory.growth_measurement import (
    fit_exponential_rate,
    keep_modes,
    measure_growth,
    measure_growth_rate,
    mode_amplitude,
    ring_perturbations,
)

N, A_RING = 200, 0.9
SPACING = 2 * math.pi * A_RING / N


def _ring(q, sigma, t=0.0, radius=A_RING):
    n = len(q)
    theta = 2 * np.pi * np.arange(n) / n
    r = radius * (1 + q)
    phi = theta + radius**-1.5 * t + sigma
    return np.stack((r * np.cos(phi), r * np.sin(phi)), axis=1)


@pytest.mark.parametrize("k", [1, 7, 50, 100])
def test_mode_amplitude_recovers_a_synthetic_mode(k):
    theta = 2 * np.pi * np.arange(N) / N
    A, B, amp = 0.3 - 0.2j, 1.0, 1e-7
    q = amp * np.real(A * np.exp(1j * k * theta))
    s = amp * np.real(B * np.exp(1j * k * theta))
    # add another mode that must not leak in
    q += 1e-7 * np.cos(13 * theta + 0.4)
    t = 3.7
    pos = _ring(q, s, t)
    got = mode_amplitude(pos, t, A_RING, k, A, B)
    if 2 * k != N:  # a real mode is half e^{ik Theta} and half its conjugate
        want = amp / 2
    else:  # k = n/2: e^{ik Theta_i} = (-1)^i is real, the projection returns the real parts
        want = amp * (np.conj(A) * np.real(A) + np.conj(B) * np.real(B)) / (abs(A)**2 + abs(B)**2)
    # positions are built from q, sigma in float64: the round-off of r and atan2 is a few
    # 1e-16 per particle, so 1e-15 absolute (1e-8 of the amplitude) is the floor
    assert abs(got - want) < 1e-15, (k, got, want)


def test_ring_perturbations_roundtrip():
    rng = np.random.default_rng(3)
    q, s = 1e-5 * rng.standard_normal(N), 1e-5 * rng.standard_normal(N)
    q2, s2 = ring_perturbations(_ring(q, s, 2.0), 2.0, A_RING)
    # absolute tolerance only (rtol=0): the perturbations are 1e-5 and the round-off of
    # r = a(1+q) and atan2 at the ring is ~1e-16 absolute, so 1e-14 is a factor ~50 above it
    np.testing.assert_allclose(q2, q, rtol=0, atol=1e-14)
    np.testing.assert_allclose(s2, s, rtol=0, atol=1e-14)


def test_fit_exponential_rate_exact_and_with_noise():
    t = np.linspace(0, 10, 50)
    rate, err = fit_exponential_rate(t, 2e-7 * np.exp(0.37 * t) * np.exp(1j * 0.2 * t))
    assert abs(rate - 0.37) < 1e-12 and err < 1e-10
    rng = np.random.default_rng(0)
    y = np.exp(0.37 * t) * (1 + 1e-3 * rng.standard_normal(t.size))
    rate, err = fit_exponential_rate(t, y)
    # the fit's error bar must cover the truth (5 sigma)
    assert abs(rate - 0.37) < 5 * err


def test_keep_modes_keeps_k_and_removes_the_rest():
    theta = 2 * np.pi * np.arange(N) / N
    k = 5
    q = 1e-7 * np.cos(k * theta) + 1e-9 * np.cos(100 * theta) + 2e-8
    s = 1e-7 * np.sin(k * theta) + 1e-9 * np.sin(37 * theta)
    pos = _ring(q, s, 1.0)
    omega = A_RING**-1.5
    r = A_RING * (1 + q)
    phi = theta + omega * 1.0 + s
    vel = np.stack((-r * omega * np.sin(phi), r * omega * np.cos(phi)), axis=1)
    p2, v2 = keep_modes(pos, vel, 1.0, A_RING, k)
    q2, s2 = ring_perturbations(p2, 1.0, A_RING)
    # absolute only (rtol=0): the filtered 1e-9 modes must be gone to round-off. The
    # float64 round-off of positions at radius 0.9 is ~1e-16 per coordinate; the filter
    # (a sum over 200 particles and back) grows it to ~1.6e-15 (measured), so 5e-15,
    # still 2e-7 of the removed modes
    np.testing.assert_allclose(q2, 1e-7 * np.cos(k * theta) + 2e-8, rtol=0, atol=5e-15)
    np.testing.assert_allclose(s2, 1e-7 * np.sin(k * theta), rtol=0, atol=5e-15)


@pytest.mark.parametrize("bad, match", [
    (dict(n=2), "n must be >= 3"), (dict(k=0), "k must"), (dict(k=101), "k must"),
    (dict(h=-1.0), "h must"), (dict(alpha=float("nan")), "alpha must"),
    (dict(amplitude=0.0), "amplitude must"), (dict(k=2.5), "k must"),
])
def test_measure_growth_rate_rejects_bad_input(bad, match):
    args = dict(n=N, radius=A_RING, h=SPACING, alpha=0.07, c=0.05, k=10)
    args.update(bad)
    with pytest.raises(ValueError, match=match):
        measure_growth_rate(args.pop("n"), args.pop("radius"), args.pop("h"), args.pop("alpha"),
                            args.pop("c"), args.pop("k"), **args)


def test_mode_amplitude_rejects_bad_input():
    with pytest.raises(ValueError, match="positions must"):
        mode_amplitude(np.zeros((5, 3)), 0.0, 1.0, 1)
    with pytest.raises(ValueError, match="k must"):
        mode_amplitude(_ring(np.zeros(8), np.zeros(8)), 0.0, A_RING, 5)
    with pytest.raises(ValueError, match="t must"):
        mode_amplitude(_ring(np.zeros(8), np.zeros(8)), float("inf"), A_RING, 1)


@pytest.mark.parametrize("h_factor, k", [(1.0, 100), (1.5, 50)])
def test_measured_rate_matches_dispersion_relation_fast_modes(h_factor, k):
    from ringtheory.spectrum import growth_rates

    h = h_factor * SPACING
    m = measure_growth(N, A_RING, h, 0.07, 0.05, k)
    paper = growth_rates(N, A_RING, h, 0.07, 0.05, model="paper").growth_rate[k]
    # 1 %: the ledger's tolerance (claims.ring.GROWTH_RTOL); the measurement reaches ~1e-5
    # here (short run, few steps)
    rel = m.rate / paper - 1
    assert abs(rel) < 0.01, f"h={h_factor} k={k}: measured {m.rate}, (15) {paper}, rel {rel:.2e}"
    assert m.filters == 0  # a run this short needs no filtering


@pytest.mark.slow
@pytest.mark.parametrize("h_factor", [1.0, 1.5])
@pytest.mark.parametrize("k", [5, 10, 20, 50, 100])
def test_measured_rate_matches_dispersion_relation_all_modes(h_factor, k):
    from ringtheory.spectrum import first_order_growth, growth_rates

    h = h_factor * SPACING
    rate = measure_growth_rate(N, A_RING, h, 0.07, 0.05, k)
    paper = growth_rates(N, A_RING, h, 0.07, 0.05, model="paper")
    full = growth_rates(N, A_RING, h, 0.07, 0.05, model="full").growth_rate[k]
    rel_paper, rel_full = rate / paper.growth_rate[k] - 1, rate / full - 1
    first = first_order_growth(paper)[k]
    assert abs(rel_paper) < 0.01 and abs(rel_full) < 0.01, (
        f"h={h_factor} k={k}: measured {rate}, paper {paper.growth_rate[k]} ({rel_paper:.2e}), "
        f"full {full} ({rel_full:.2e}), 3gPhi {first} ({first / full - 1:+.1%})")


@pytest.mark.slow
def test_time_step_convergence_of_a_slow_mode():
    # k = 5 at the default dt (200 steps/orbit) and at half of it: the error must shrink
    # by about 4 (second-order integrator) -- evidence that the 0.2 % offset is the dt error
    from ringtheory.spectrum import growth_rates

    exact = growth_rates(N, A_RING, SPACING, 0.07, 0.05, model="full").growth_rate[5]
    m1 = measure_growth(N, A_RING, SPACING, 0.07, 0.05, 5, efolds=1.5)
    m2 = measure_growth(N, A_RING, SPACING, 0.07, 0.05, 5, efolds=1.5, dt=m1.dt / 2)
    e1, e2 = abs(m1.rate / exact - 1), abs(m2.rate / exact - 1)
    assert e2 < e1 / 2.5, (e1, e2)
