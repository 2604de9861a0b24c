"""Finite-difference check of the linear operator against the nonlinear SPH ring.

The nonlinear equations (3), (4) with the SPH viscous force
``F_i = -g sum_j [v_ij.r_ij/(r_ij^2+eta^2)] r_ij W_ij`` (g fixed, ring units
a = 1, GM = 1) are written out here directly, independent of
``ringtheory.linear`` and of the SPH engineer's code, and linearised about the
unperturbed ring by the complex-step derivative.  The Jacobian must agree with
``ring_linear_operator(model="full")`` and must differ measurably from
``model="paper"`` (the paper drops the first term of (A4)).
"""
import functools

import numpy as np
import pytest

from ringtheory.linear import mode_matrix, ring_linear_operator


def nonlinear_rhs(state, n, h, g, eta2):
    """d/dtau [q, sigma, dq, dsigma] of the nonlinear ring, eqs (3), (4) in polar form.

    ``state`` may be complex (complex-step differentiation): every operation
    below is analytic (no abs, no conj, no sqrt of r^2).
    """
    q, s, dq, ds = np.asarray(state).reshape(4, n)
    theta = 2 * np.pi * np.arange(n) / n
    r = 1 + q
    # the rotating reference line Omega t is irrelevant (rotation invariance)
    phi = theta + s
    phidot = 1 + ds
    er = np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    ephi = np.stack([-np.sin(phi), np.cos(phi)], axis=-1)
    x = r[:, None] * er
    v = dq[:, None] * er + (r * phidot)[:, None] * ephi
    dx = x[:, None, :] - x[None, :, :]                       # r_ij, (n, n, 2)
    dv = v[:, None, :] - v[None, :, :]
    sij = np.sum(dv * dx, axis=-1)
    r2 = np.sum(dx * dx, axis=-1)
    off = ~np.eye(n, dtype=bool)
    r2_safe = np.where(off, r2, 1.0)
    W = np.exp(-r2_safe / h**2) / (np.pi * h**2)
    coef = np.where(off, sij / (r2_safe + eta2) * W, 0.0)
    F = -g * np.sum(coef[..., None] * dx, axis=1)            # (n, 2)
    Fr = np.sum(F * er, axis=-1)
    Fphi = np.sum(F * ephi, axis=-1)
    qdd = r * phidot**2 - 1 / r**2 + Fr                      # (3), GM = a = 1
    sdd = (Fphi - 2 * dq * phidot) / r                       # (4)
    return np.concatenate([dq, ds, qdd, sdd])


@functools.cache
def complex_step_jacobian(n, h, g, eta2, step=1e-30):
    # complex step: J e_m = Im f(i step e_m) / step, no subtractive cancellation, truncation O(step^2)
    size = 4 * n
    J = np.empty((size, size))
    for m in range(size):
        x = np.zeros(size, dtype=complex)
        x[m] = 1j * step
        J[:, m] = nonlinear_rhs(x, n, h, g, eta2).imag / step
    J.setflags(write=False)       # cached: shared between tests
    return J


CASES = [
    # n, h (ring units), g, eta2
    (16, 0.45, 0.05, 0.0),
    (24, 0.30, 0.10, 0.01 * 0.30**2),
    (32, 0.25, 0.02, 0.01 * 0.25**2),
]


@pytest.mark.parametrize("n,h,g,eta2", CASES)
def test_unperturbed_ring_is_an_equilibrium(n, h, g, eta2):
    f0 = nonlinear_rhs(np.zeros(4 * n), n, h, g, eta2)
    assert np.max(np.abs(f0)) < 1e-13


@pytest.mark.parametrize("n,h,g,eta2", CASES)
def test_jacobian_matches_full_linear_operator(n, h, g, eta2):
    J = complex_step_jacobian(n, h, g, eta2)
    L = ring_linear_operator(n, h, g, eta2, model="full")
    scale = np.max(np.abs(J))
    err = np.max(np.abs(J - L))
    # complex step is exact to rounding; entries are sums of ~n terms of size <= scale,
    # so 1e-12 * scale leaves a margin of ~100 over accumulated rounding
    i, j = np.unravel_index(np.argmax(np.abs(J - L)), J.shape)
    assert err <= 1e-12 * scale, f"max |J - L| = {err:.3e} at {(i, j)}: J={J[i, j]!r}, L={L[i, j]!r}"


@pytest.mark.parametrize("n,h,g,eta2", CASES)
def test_paper_operator_misses_the_qdot_force(n, h, g, eta2):
    """Discrepancy with the paper: the dropped (A4) term is a real, measurable force on qdot."""
    J = complex_step_jacobian(n, h, g, eta2)
    Lp = ring_linear_operator(n, h, g, eta2, model="paper")
    scale = np.max(np.abs(J))
    err = np.abs(J - Lp)
    # the disagreement sits in the force rows (2n:4n) and the qdot columns (2n:3n) only
    qdot_block = err[2 * n:, 2 * n:3 * n]
    rest = err.copy()
    rest[2 * n:, 2 * n:3 * n] = 0.0
    assert np.max(rest) <= 1e-12 * scale
    # at least 1e6 times the FD accuracy: it is the full g * Phi_q-size coupling
    assert np.max(qdot_block) > 1e6 * 1e-12 * scale
    # and it is exactly the symbolic extra term: radial -g/2 (qdot_i + qdot_j)(1 - cos zeta) w
    zz = 2 * np.pi * np.arange(1, n) / n
    r2 = 2 * (1 - np.cos(zz))
    w = np.exp(-r2 / h**2) / (np.pi * h**2) * r2 / (r2 + eta2)
    diag_expected = -g / 2 * np.sum((1 - np.cos(zz)) * w)          # coefficient of qdot_i in F_r,i
    got = J[2 * n, 2 * n] - Lp[2 * n, 2 * n]
    assert got == pytest.approx(diag_expected, rel=1e-10)


def test_k0_expansion_is_damped_only_in_full_model():
    """Paper: 'if k = 0 ... F_r = 0'.  The nonlinear ring disagrees: uniform expansion is damped."""
    n, h, g, eta2 = 24, 0.3, 0.1, 0.0
    J = complex_step_jacobian(n, h, g, eta2)
    x = np.zeros(4 * n)
    x[2 * n:3 * n] = 1.0                      # qdot_i = 1 for all i (k = 0 radial motion)
    Fr = (J @ x)[2 * n:3 * n]                 # q rows: qddot = 3q + 2 sigmadot + F_r, here only F_r
    assert np.all(Fr < -1e-3 * g)
    Mp = mode_matrix(0, n, h, g, eta2, model="paper")
    Mf = mode_matrix(0, n, h, g, eta2, model="full")
    assert Mp[2, 2] == 0
    assert Mf[2, 2].real == pytest.approx(Fr[0], rel=1e-10)


@pytest.mark.parametrize("n,h,g,eta2", CASES[:2])
def test_spectrum_of_jacobian_is_union_of_mode_matrices(n, h, g, eta2):
    J = complex_step_jacobian(n, h, g, eta2)
    ev = np.linalg.eigvals(J)
    em = np.linalg.eigvals(mode_matrix(np.arange(n), n, h, g, eta2, model="full")).ravel()
    # eigenvalues of a non-normal matrix carry error ~ cond * 1e-16; the zero eigenvalues are
    # (near-)defective (double root omega = 0), hence the square-root-of-eps tolerance
    dist = np.array([np.min(np.abs(em - e)) for e in ev])
    assert np.max(dist) < 1e-6


def test_central_difference_agrees_with_complex_step():
    # independent check of the complex-step machinery: central differences, step 1e-5 balancing
    # truncation O(step^2 * f''') ~ 1e-10 against rounding O(1e-16/step) ~ 1e-11
    n, h, g, eta2 = 16, 0.45, 0.05, 0.0
    Jc = complex_step_jacobian(n, h, g, eta2)
    step = 1e-5
    Jd = np.empty_like(Jc)
    for m in range(4 * n):
        e = np.zeros(4 * n)
        e[m] = step
        Jd[:, m] = (nonlinear_rhs(e, n, h, g, eta2) - nonlinear_rhs(-e, n, h, g, eta2)) / (2 * step)
    assert np.max(np.abs(Jd - Jc)) < 1e-8 * np.max(np.abs(Jc))
