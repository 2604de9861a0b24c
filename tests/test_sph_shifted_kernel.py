"""The summation density's kernel shifted to zero at the cut (``kernel="shifted"``).

The forces of both kernels against the double loops are in tests/test_sph_forces.py and
tests/test_sph_smoothing.py (``FORCE_OPTIONS``); here what the shift changes and what it
leaves, the h solve's density, a run and its snapshot, and bad input.
"""
import math

import numpy as np
import pytest
from sph_reference import brute_force_accelerations, brute_force_adaptive_accelerations

from ringtheory import sph
from ringtheory.sph.forces import sph_accelerations, summation_density
from ringtheory.sph.neighbours import build_pairs
from ringtheory.sph.smoothing import _solve_smoothing_lengths, build_adaptive_pairs


def _scene(**kw):
    rng = np.random.default_rng(4)
    sc = sph.double_ring(1.5, n=24, radius=0.9, noise=0.02, seed=4, **kw)
    return sc.with_(velocities=sc.velocities + 0.05 * rng.standard_normal(sc.velocities.shape),
                    masses=sc.masses * rng.uniform(0.5, 1.5, sc.n))


@pytest.mark.parametrize("support", [2.0, 3.5])
def test_shift_lowers_rho_by_the_mass_inside_the_cut(support):
    # rho_s = rho - e^{-R^2}/(pi h^2) (m_i + sum_{r_ij < R h} m_j): a constant per neighbour
    sc = _scene(support=support)
    pairs = build_pairs(sc.positions, support * sc.h, 0.0)
    rho = summation_density(sc.positions, sc.masses, pairs, sc.h, support)
    rho_s = summation_density(sc.positions, sc.masses, pairs, sc.h, support, kernel="shifted")
    d = sc.positions[:, None, :] - sc.positions[None, :, :]
    inside = np.einsum("abk,abk->ab", d, d) < (support * sc.h) ** 2      # self included
    drop = math.exp(-support ** 2) / (math.pi * sc.h ** 2) * (inside @ sc.masses)
    np.testing.assert_allclose(rho - rho_s, drop, rtol=1e-9)   # a difference of two sums
    assert np.all(drop > 0)


def test_shift_changes_the_force_only_through_rho():
    # the gradient is the Gaussian's inside the cut: the shifted force is the cut force with
    # the shifted rho in rho_bar_ij (the double loop given the cut kernel and rescaled
    # masses would not do; so compare the SPH part with the pair sum written out here)
    sc = _scene(support=2.0, beta=0.0)
    pairs = build_pairs(sc.positions, sc.support * sc.h, 0.0)
    a_cut, rho_cut = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs,
                                       **{**sc.physics(), "kernel": "cut"}, gravity=False)
    a_sh, rho_sh = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs,
                                     **{**sc.physics(), "kernel": "shifted"}, gravity=False)
    assert np.abs(a_sh - a_cut).max() > 1e-3 * np.abs(a_cut).max()    # e^-4: it matters
    x, v, m, h = sc.positions, sc.velocities, sc.masses, sc.h
    for rho, acc in ((rho_cut, a_cut), (rho_sh, a_sh)):
        want = np.zeros_like(acc)
        for a in range(sc.n):
            for b in range(sc.n):
                d = x[a] - x[b]
                d2 = float(d @ d)
                if a == b or d2 >= (sc.support * h) ** 2:
                    continue
                grad = -2.0 * d / h ** 2 * math.exp(-d2 / h ** 2) / (math.pi * h ** 2)
                mu = h * float((v[a] - v[b]) @ d) / (d2 + sc.eta2)
                want[a] += m[b] * sc.alpha * sc.c * mu / (0.5 * (rho[a] + rho[b])) * grad
        np.testing.assert_allclose(acc, want, rtol=0, atol=1e-12 * np.abs(want).max())


@pytest.mark.parametrize("density_from", [1, 2, 99])
def test_h_solve_density_of_the_shifted_kernel(density_from):
    # the density the solve sums from its evaluations (or from the kept exponentials,
    # density_from=99) is the double loop's shifted density at the solved h
    sc = _scene(smoothing="adaptive", kernel="shifted", support=2.5)
    cap = np.full(sc.n, 8 * sc.h)
    pl = build_adaptive_pairs(sc.positions, cap, sc.support, 0.0, margin=0.0)
    sol = _solve_smoothing_lengths(sc.positions, pl, np.full(sc.n, 1.2 * sc.h), sc.eta_h,
                                   support=sc.support, cap=cap, masses=sc.masses,
                                   density_from=density_from,
                                   density_shift=math.exp(-sc.support ** 2))
    _, rho_bf = brute_force_adaptive_accelerations(sc.positions, sc.velocities, sc.masses, sol.h,
                                                   **sc.physics())
    _, rho_cut = brute_force_adaptive_accelerations(sc.positions, sc.velocities, sc.masses,
                                                    sol.h, **{**sc.physics(), "kernel": "cut"})
    np.testing.assert_allclose(sol.rho, rho_bf, rtol=1e-12, atol=0)
    assert np.all(rho_cut - rho_bf > 1e-3 * rho_bf)                 # e^-6.25: it matters


@pytest.mark.parametrize("smoothing", ["fixed", "adaptive"])
def test_run_and_snapshot_keep_the_shifted_kernel(smoothing, tmp_path):
    sc = sph.ring(40, 0.9, noise=1e-4, seed=2, smoothing=smoothing, kernel="shifted",
                  support=2.5)
    state = sph.run(sc, 0.5, progress=False)
    path = sph.save_snapshot(state, tmp_path / "s")
    back = sph.load_snapshot(path)
    assert back.scene.kernel == "shifted"
    more = sph.run(state, 1.0, progress=False)
    again = sph.run(back, 1.0, progress=False)
    assert np.array_equal(more.positions, again.positions)
    # the state's density is the shifted one (fixed h: the double loop's)
    if smoothing == "fixed":
        _, rho = brute_force_accelerations(more.positions, more.velocities, more.masses,
                                           **sc.physics())
        np.testing.assert_allclose(more.density, rho, rtol=1e-12, atol=0)
    cut = sph.run(sc.with_(kernel="cut"), 1.0, progress=False)
    assert not np.array_equal(cut.positions, more.positions)


def test_default_is_the_cut_kernel_bit_for_bit():
    sc = _scene()
    assert sc.kernel == "cut" and sc.physics()["kernel"] == "cut"
    pairs = build_pairs(sc.positions, sc.support * sc.h, 0.5 * sc.h)
    phys = {k: v for k, v in sc.physics().items() if k != "kernel"}
    a0, r0 = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs, **phys)
    a1, r1 = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs, **sc.physics())
    assert np.array_equal(a0, a1) and np.array_equal(r0, r1)


def test_bad_kernel_is_refused_by_name():
    sc = _scene()
    pairs = build_pairs(sc.positions, sc.support * sc.h, 0.0)
    for call in (lambda: sph.ring(20, kernel="smooth"),
                 lambda: sc.with_(kernel=None),
                 lambda: summation_density(sc.positions, sc.masses, pairs, sc.h, kernel="x"),
                 lambda: sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs,
                                           **{**sc.physics(), "kernel": 3})):
        with pytest.raises(ValueError, match="kernel must be one of"):
            call()


# --- the shifted-force kernel (fixed h): the pair force also vanishes at the cut -----------

def _pair(sep, kernel, support=3.0):
    """Two particles ``sep`` h apart, approaching: the SPH acceleration of the first, and
    its density (the same for both)."""
    h = 0.1
    x = np.array([[1.0, 0.0], [1.0 + sep * h, 0.0]])
    v = np.array([[0.01, 0.0], [-0.01, 0.0]])
    sc = sph.Scene("pair", x, v, np.ones(2), h=h, alpha=1.0, c=0.1, eta2=1e-4 * h * h,
                   support=support, kernel=kernel)
    pairs = build_pairs(sc.positions, support * h, 0.0)
    acc, rho = sph_accelerations(sc.positions, sc.velocities, sc.masses, pairs,
                                 **sc.physics(), gravity=False)
    return acc[0, 0], rho[0]


def test_shifted_force_vanishes_continuously_at_the_cut():
    inside, _ = _pair(3.0 - 1e-6, "shifted_force")
    cut_inside, _ = _pair(3.0 - 1e-6, "cut")
    # the cut kernel's force jumps at 3h by 2 R e^-R^2 of its gradient scale; the
    # shifted-force one goes to zero linearly: 1e-6 h inside it is ~1e-6 of the jump
    assert abs(cut_inside) > 0 and abs(inside) < 1e-5 * abs(cut_inside)
    assert _pair(3.0 + 1e-6, "shifted_force")[0] == 0.0
    # at 2h: the gradient loses R h e^-R^2 / r of e^(-r^2/h^2), i.e. 3 e^-9 e^4 / 2 of
    # itself, and Pi_ij ~ 1/rho_bar changes with the density
    sf, rho_sf = _pair(2.0, "shifted_force")
    cut, rho_cut = _pair(2.0, "cut")
    want = (1 - 3.0 * math.exp(-9.0) * math.exp(4.0) / 2.0) * rho_cut / rho_sf
    assert sf / cut == pytest.approx(want, rel=1e-9)
    # the shifted-force density: W(0) = (1 - e^-9 (1 + 18)) / (pi h^2) and the neighbour's
    # (e^-4 - e^-9 + 6 e^-9 (2 - 3)) / (pi h^2)
    w = (1 - 19 * math.exp(-9.0) + math.exp(-4.0) - 7 * math.exp(-9.0)) / (math.pi * 0.01)
    assert rho_sf == pytest.approx(w, rel=1e-12)


def test_shifted_force_runs_and_the_adaptive_path_refuses_it():
    sc = sph.ring(40, 0.9, noise=1e-4, seed=2, kernel="shifted_force", support=2.5)
    state = sph.run(sc, 0.5, progress=False)
    assert np.all(np.isfinite(state.positions))
    assert not np.array_equal(state.positions,
                              sph.run(sc.with_(kernel="shifted"), 0.5, progress=False).positions)
    from ringtheory.sph.stability import stability_limits

    assert stability_limits(state)["dt_viscous"] > 0
    with pytest.raises(ValueError, match="fixed"):
        sph.ring(40, 0.9, kernel="shifted_force", smoothing="adaptive")
    from ringtheory.sph.smoothing import adaptive_accelerations

    hs = np.full(sc.n, sc.h)
    pl = build_adaptive_pairs(sc.positions, hs, sc.support, 0.5)
    with pytest.raises(ValueError, match="fixed"):
        adaptive_accelerations(sc.positions, sc.velocities, sc.masses, pl, hs,
                               **sc.physics())
