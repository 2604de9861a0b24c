"""The annulus's initial radial velocity as a set-up choice, and the torque and
eccentricity diagnostics of its rings (ringtheory.sph.diagnostics)."""
import math

import numpy as np
import pytest

from ringtheory import sph, spreading
from ringtheory.sph.diagnostics import (
    continuum_torque,
    ring_eccentricity,
    ring_torques,
    sph_force,
    sph_ring_torques,
)

NU, R0, L, R1, R2 = 2.5e-4, 0.85, 0.025, 0.8, 0.9


def _radial(sc):
    x, v = sc.positions, sc.velocities
    return np.sum(x * v, axis=1) / np.hypot(*x.T)


def _azimuthal(sc):
    x, v = sc.positions, sc.velocities
    return (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0]) / np.hypot(*x.T)


@pytest.mark.parametrize("bad", ["no", "Pringle", "", None, 1, 0.0, ["zero"]])
def test_radial_velocity_option_refuses_anything_else(bad):
    with pytest.raises(ValueError, match="radial_velocity must be one of"):
        sph.annulus(3, 60, radial_velocity=bad)


def test_radial_velocity_default_is_pringle_and_booleans_keep_their_meaning():
    default = sph.annulus(5, 300)
    pringle = sph.annulus(5, 300, radial_velocity="pringle")
    assert np.array_equal(default.velocities, pringle.velocities)
    assert np.array_equal(sph.annulus(5, 300, radial_velocity=True).velocities,
                          pringle.velocities)
    assert np.array_equal(sph.annulus(5, 300, radial_velocity=False).velocities,
                          sph.annulus(5, 300, radial_velocity="zero").velocities)
    assert default.params["radial_velocity"] == "pringle"
    want = spreading.initial_radial_velocity(default.ring_radii, nu=NU, r0=R0, l=L)
    np.testing.assert_allclose(default.params["v_r"], want, rtol=1e-15)


def test_zero_radial_velocity_gives_circular_keplerian_orbits():
    sc = sph.annulus(5, 300, radial_velocity="zero")
    # v_r = x.v/r of tangential velocities: round-off of cos/sin products only
    np.testing.assert_allclose(_radial(sc), 0.0, atol=1e-15)
    np.testing.assert_allclose(_azimuthal(sc), np.hypot(*sc.positions.T) ** -0.5, rtol=1e-14)
    assert sc.params["v_r"] == [0.0] * 5


@pytest.mark.parametrize("n_rings, h_over_dr", [(7, 1.5), (5, 1.0)])
def test_torque_radial_velocity_satisfies_its_defining_relation(n_rings, h_over_dr):
    """v_r,k = T_k / (dj/dr) = 2 R_k^(1/2) T_k with T_k the ring-mean SPH torque per unit
    mass of the Keplerian (v_r = 0) scene; v_phi stays Keplerian."""
    n = int(round(22420 * (n_rings / 21) ** 2))
    kw = dict(h=h_over_dr * 0.1 / n_rings)
    zero = sph.annulus(n_rings, n, radial_velocity="zero", **kw)
    torque = sph.annulus(n_rings, n, radial_velocity="torque", **kw)
    assert torque.params["radial_velocity"] == "torque"
    assert np.array_equal(torque.positions, zero.positions)
    T = sph_ring_torques(zero)
    want = 2.0 * np.sqrt(zero.ring_radii) * T
    vr = _radial(torque)
    for k in range(n_rings):
        # one value per ring, to round-off of the velocity composition
        np.testing.assert_allclose(vr[torque.ring_index == k], want[k], rtol=1e-12)
    np.testing.assert_allclose(torque.params["v_r"], want, rtol=1e-15)
    np.testing.assert_allclose(_azimuthal(torque), _azimuthal(zero), rtol=1e-13)
    # consistent: with its own v_r in place the SPH torque is unchanged (measured <= 2e-7)
    np.testing.assert_allclose(sph_ring_torques(torque), T, rtol=1e-6)
    # the SPH's own torque sustains a slower inner edge than Pringle's v_r (measured at
    # 7 rings, h = 1.5 dr: ring 0 -0.052 against Pringle's -0.103)
    if n_rings == 7:
        pringle = sph.annulus(n_rings, n, **kw).params["v_r"]
        assert 0.4 < want[0] / pringle[0] < 0.6


def test_torque_radial_velocity_is_kept_by_a_snapshot(tmp_path):
    sc = sph.annulus(3, 60, radial_velocity="torque")
    st = sph.run(sc, 0.01, progress=False)
    path = tmp_path / "s.npz"
    sph.save_snapshot(st, path)
    back = sph.load_snapshot(path)
    assert back.scene.params["radial_velocity"] == "torque"
    assert back.scene.params["v_r"] == sc.params["v_r"]


def test_continuum_torque_is_pringles_velocity_at_t0():
    """With the continuum torque, v_r = 2 r^(1/2) T is Pringle's v_r (an independent closed
    form): T = r Omega v_r / 2; the central difference reaches ~1e-8."""
    r = np.linspace(0.805, 0.895, 13)
    vr = spreading.initial_radial_velocity(r, nu=NU, r0=R0, l=L)
    T = continuum_torque(r, 0.0, nu=NU, r0=R0, l=L, r1=R1, r2=R2)
    np.testing.assert_allclose(T, 0.5 * r * r ** -1.5 * vr, rtol=1e-6)


def test_continuum_torques_sum_to_zero():
    """Internal torques move angular momentum without creating it:
    int Sigma T 2 pi r dr = 2 pi [nu Sigma r^3 dOmega/dr] = 0 when Sigma vanishes at both
    ends (t = 1: the annulus spans ~0.7-1.0)."""
    r = np.linspace(0.6, 1.1, 4001)
    S = spreading.surface_density(r, 1.0, nu=NU, r0=R0, l=L, r1=R1, r2=R2)
    keep = S > 1e-250
    T = continuum_torque(r[keep], 1.0, nu=NU, r0=R0, l=L, r1=R1, r2=R2)
    w = S[keep] * r[keep]
    total = np.trapezoid(w * T, r[keep])
    scale = np.trapezoid(w * np.abs(T), r[keep])
    # trapezoid error on 4001 nodes over a profile of width ~0.05: measured ~1e-9
    assert abs(total) < 1e-6 * scale


def test_sph_ring_torque_against_a_hand_computation():
    """Two rings of two particles: the paper's pair force written out by hand."""
    pos = np.array([[0.80, 0.0], [-0.80, 0.0], [0.81, 0.004], [-0.81, -0.004]])
    vel = np.array([[0.0, 0.80 ** -0.5], [0.0, -0.80 ** -0.5],
                    [-0.004 / 0.81 * 0.81 ** -0.5, 0.81 * 0.81 ** -1.5],
                    [0.004 / 0.81 * 0.81 ** -0.5, -0.81 * 0.81 ** -1.5]])
    m = np.array([1.0, 1.0, 2.0, 2.0])
    h, alpha, c, eta2 = 0.01, 1.0, 0.3, 1e-6
    sc = sph.Scene("test", pos, vel, m, h=h, alpha=alpha, c=c, eta2=eta2, support=3.0,
                   ring_index=[0, 0, 1, 1])
    n = len(m)
    W = lambda r2: math.exp(-r2 / h ** 2) / (math.pi * h ** 2)  # noqa: E731
    rho = np.zeros(n)
    for i in range(n):
        for j in range(n):
            r2 = float(np.sum((pos[i] - pos[j]) ** 2))
            if r2 < (3 * h) ** 2:
                rho[i] += m[j] * W(r2)
    acc = np.zeros((n, 2))
    for i in range(n):
        for j in range(n):
            d = pos[i] - pos[j]
            r2 = float(d @ d)
            if i == j or r2 >= (3 * h) ** 2:
                continue
            mu = h * float((vel[i] - vel[j]) @ d) / (r2 + eta2)
            gradW = -2.0 * d / h ** 2 * W(r2)
            acc[i] += m[j] / (0.5 * (rho[i] + rho[j])) * alpha * c * mu * gradW
    np.testing.assert_allclose(sph_force(sc), acc, rtol=1e-12, atol=1e-14 * np.abs(acc).max())
    tq = pos[:, 0] * acc[:, 1] - pos[:, 1] * acc[:, 0]
    np.testing.assert_allclose(sph_ring_torques(sc), [tq[:2].mean(), tq[2:].mean()],
                               rtol=1e-12, atol=1e-14 * np.abs(tq).max())
    assert np.abs(tq).max() > 0          # the pair across the rings does interact


@pytest.mark.parametrize("n_rings", [7, 21])
def test_sph_torque_matches_the_continuum_at_t0(n_rings):
    """h = 1.5 dr: the interior rings carry the continuum torque (mass-weighted slope,
    measured 1.000 at 7 rings, 1.007 at 21, 1.033 at 11; the few-ring discretisation
    of the Gaussian moves it by ~2 %); h = dr carries only 0.88-0.90 (spacing-limited)."""
    n = int(round(22420 * (n_rings / 21) ** 2))
    good = ring_torques(sph.annulus(n_rings, n, radial_velocity="zero"))
    assert abs(good.interior_slope - 1.0) < 0.03, good.interior_slope
    coarse = ring_torques(sph.annulus(n_rings, n, radial_velocity="zero", h=0.1 / n_rings))
    assert 0.85 < coarse.interior_slope < 0.91, coarse.interior_slope
    # mean radii to round-off (~1e-16 of r ~ 0.8), differenced over gaps ~200x smaller
    np.testing.assert_allclose(good.gap_over_h, 1 / 1.5, rtol=1e-10)
    assert good.time == 0.0


def _stretched(n_rings, h_over_dr, s):
    """The t = 0 Keplerian annulus stretched about r0 by s (masses kept): the continuum
    equivalent is the Gaussian of width s l on the stretched window."""
    n = int(round(22420 * (n_rings / 21) ** 2))
    sc = sph.annulus(n_rings, n, radial_velocity="zero", h=h_over_dr * 0.1 / n_rings)
    x = sc.positions
    r = np.hypot(*x.T)
    rn = R0 + s * (r - R0)
    xn = x * (rn / r)[:, None]
    vn = np.stack((-xn[:, 1], xn[:, 0]), axis=1) * (rn ** -1.5)[:, None]
    params = dict(sc.params, l=s * L, r1=R0 + s * (R1 - R0), r2=R0 + s * (R2 - R0))
    return sc.with_(positions=xn, velocities=vn, ring_radii=R0 + s * (sc.ring_radii - R0),
                    params=params)


def test_torque_fraction_falls_with_the_ring_gap():
    """The SPH viscous coupling of neighbouring rings is a function of gap/h: measured (21
    rings, h = 1.5 dr, stretched) 0.997, 0.874, 0.45, 0.105, 0.005 at gap/h = 0.67, 1, 1.5,
    2, 2.67; bands ~+-0.03 around them, and strictly falling."""
    bands = {1.0: (0.96, 1.03), 1.5: (0.84, 0.91), 2.25: (0.40, 0.50), 3.0: (0.08, 0.13),
             4.0: (0.0, 0.02)}
    got = []
    for s, (lo, hi) in bands.items():
        rt = ring_torques(_stretched(21, 1.5, s))
        np.testing.assert_allclose(rt.gap_over_h, s / 1.5, rtol=1e-9)
        assert lo < rt.interior_slope < hi, (s, rt.interior_slope)
        got.append(rt.interior_slope)
    assert all(a > b for a, b in zip(got, got[1:])), got


def test_ring_eccentricity_of_a_breathing_ring():
    """Pringle's uniform v_r on a circular ring: every particle has e = |v_r|/v_K at true
    anomaly +-90 degrees (the m = 0 "breathing" part); no m = 1 ellipse, nothing else."""
    sc = sph.annulus(5, 300)
    ec = ring_eccentricity(sc, 0)
    vr0, R = sc.params["v_r"][0], sc.ring_radii[0]
    np.testing.assert_allclose(ec.rms, abs(vr0) * math.sqrt(R), rtol=1e-12)
    np.testing.assert_allclose(ec.breathing, abs(vr0) * math.sqrt(R), rtol=1e-12)
    assert ec.magnitude < 1e-15 and ec.incoherent < 1e-15
    np.testing.assert_allclose(ec.cos_anomaly, 0.0, atol=1e-12)
    # ring 1 is dr = h/1.5 outside every particle of ring 0
    np.testing.assert_allclose(ec.gap, 1 / 1.5, rtol=1e-10)
    assert ring_eccentricity(sc, 4).gap is None


def test_ring_eccentricity_of_an_elliptical_ring():
    """Particles on one Kepler ellipse (e = 0.05, periastron at 30 degrees) at spread mean
    anomalies: the mean vector is the orbit's, apastron at 210 degrees, and the gap to a
    circular ring outside it is smallest at that phase."""
    e, a, w = 0.05, 0.8, math.radians(30)
    E = np.linspace(0, 2 * math.pi, 64, endpoint=False)          # eccentric anomalies
    xo = np.stack((a * (np.cos(E) - e), a * math.sqrt(1 - e * e) * np.sin(E)), axis=1)
    n_ = a ** -1.5
    vo = np.stack((-a * n_ * np.sin(E), a * n_ * math.sqrt(1 - e * e) * np.cos(E)), axis=1)
    vo /= (1 - e * np.cos(E))[:, None]
    rot = np.array([[math.cos(w), -math.sin(w)], [math.sin(w), math.cos(w)]])
    x0, v0 = xo @ rot.T, vo @ rot.T
    th = np.linspace(0, 2 * math.pi, 80, endpoint=False)
    x1 = 0.9 * np.stack((np.cos(th), np.sin(th)), axis=1)
    v1 = 0.9 ** -0.5 * np.stack((-np.sin(th), np.cos(th)), axis=1)
    sc = sph.Scene("test", np.concatenate([x0, x1]), np.concatenate([v0, v1]),
                   np.ones(144), h=0.01, alpha=0.0, c=0.0, eta2=1e-6,
                   ring_index=np.repeat([0, 1], [64, 80]))
    ec = ring_eccentricity(sc, 0)
    np.testing.assert_allclose(ec.vector, [e * math.cos(w), e * math.sin(w)], atol=1e-13)
    np.testing.assert_allclose(ec.apastron_phase, math.radians(210) - 2 * math.pi, atol=1e-12)
    np.testing.assert_allclose(ec.rms, e, rtol=1e-12)
    assert ec.incoherent < 1e-12
    r = np.hypot(*x0.T)
    np.testing.assert_allclose(ec.gap, (0.9 - r) / 0.01, rtol=1e-10)
    far = ec.cos_anomaly < -0.5                                   # near apastron
    assert ec.gap[far].mean() < ec.gap[ec.cos_anomaly > 0.5].mean()
    assert ec.gap_at_apastron_phase < ec.gap_at_periastron_phase
    np.testing.assert_allclose(ec.dedt, 0.0, atol=0)              # no SPH force at all


def test_sph_force_with_adaptive_smoothing_is_the_integrators_minus_gravity():
    """Adaptive h: the diagnostic's SPH force is the integrator's own evaluation at (x, v)
    without the central mass (same h solve, same pairs rule)."""
    from ringtheory.sph.forces import central_gravity
    from ringtheory.sph.state import _ensure_forces

    sc = sph.annulus(5, 600, smoothing="adaptive")
    st = sph.initial_state(sc)
    _ensure_forces(st, 0.5)
    want = st.acceleration - central_gravity(sc.positions, sc.softening)
    # the same evaluation up to the order of the h solve's iterations (round-off)
    np.testing.assert_allclose(sph_force(sc), want, rtol=1e-9, atol=1e-12 * np.abs(want).max())
    # and the torque option works with it: v_r = 2 R^(1/2) T
    tq = sph.annulus(5, 600, smoothing="adaptive", radial_velocity="torque")
    zero = sph.annulus(5, 600, smoothing="adaptive", radial_velocity="zero")
    np.testing.assert_allclose(tq.params["v_r"], 2 * np.sqrt(zero.ring_radii)
                               * sph_ring_torques(zero), rtol=1e-12)
