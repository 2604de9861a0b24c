"""Explicit step limits of the KDK-predictor scheme: viscous and orbital.

For the viscous damping part ``dv/dt = -lambda v`` the scheme's amplification
matrix on (v, dt a) is ``[[1 - z/2, (1 - z)/2], [-z, -z]]`` with
``z = lambda dt``: trace ``1 - 3z/2``, determinant ``-z/2``, and the Jury
conditions give stability exactly for ``0 <= z <= 1``.  So the step must obey
``dt <= 1 / lambda_max`` with lambda_max the largest eigenvalue of the
(mass-weighted symmetric, negative semi-definite) Jacobian of the viscous
acceleration with respect to the velocities; :func:`stability_limits` finds
it by Lanczos iteration on per-pair arrays.  That costs tens of force
evaluations, so :func:`run` first asks :func:`viscous_rate_bound`, a rigorous
upper bound from one pass over the pairs: with ``K = -M J = sum_p k_p g_p g_p^T``
(``g_p = (e_i - e_j) (x) r_ij``, ``k_p = m_i m_j |f'_ij|`` >= 0, f' the slope of
the pair force in ``v_ij . r_ij``) and ``(a - b)^2 <= 2 a^2 + 2 b^2``,

    w^T K w = sum_p k_p ((w_i - w_j) . r_ij)^2 <= 2 sum_i w_i^T T_i w_i,
    T_i = sum_{p ni i} k_p r_ij r_ij^T,

Design notes: ``docs/design/sph_stability.rst``.
"""
from __future__ import annotations

import math

import numpy as np

from .. import _validation as V
from ..model import _kepler_frequency, rotation_period
from ._threads import run_pieces as _map
from .forces import _pair_geometry, _pair_masses, _scatter, _tensor_bound, viscous_pair_coefficient
from .kernel import _gaussian, _gradient_norm, _shifted_force_terms
from .smoothing import _adaptive_jacobian_pairs
from .snapshots import _as_state
from .state import DEFAULT_SKIN, _check_state, _ensure_forces

__all__ = ["stability_limits", "viscous_rate_bound", "VISCOUS_MARGIN", "STEPS_PER_ORBIT",
           "DT_VISCOUS_FRACTION"]

#: Safety factor on the Lanczos estimate of lambda_max.
VISCOUS_MARGIN = 1.01
#: Default number of steps per orbit at the innermost particle.
STEPS_PER_ORBIT = 200
#: Default viscous step as a fraction of ``1 / viscous_rate_bound`` at the start.
#: Why 2/3: lambda_max grows as the annulus spreads -- its bound measured 68.3
#: at t = 0, 84.8 at t = 1, 99.3 at t = 2, 99.8 at t = 3 on the paper's annulus
#: -- so a step fixed at the start must stay below 1 / bound(t) through the run:
#: 1/1.46 = 0.68.  Accuracy says the same: on that annulus (bound = 1.33
#: lambda_max at t = 0) 2/3 is 0.50 / lambda_max, the step of earlier versions,
#: whose own time-step error in the particle radii (against dt/2, KDK second
#: order) is 4e-3 dr at t = 1 and 1.0e-2 dr at t = 2; at 0.75 / lambda_max it is
#: 7.5e-3 dr at t = 1 already and at 0.9 / lambda_max the run goes unstable
#: before t = 2.  The ring scenes are limited by the orbital step instead.
DT_VISCOUS_FRACTION = 2.0 / 3.0


def viscous_rate_bound(state, threads=None):
    """A rigorous upper bound on lambda_max of the viscous Jacobian (module docstring).

    One pass over the pair list of ``state`` (a Scene, State or snapshot
    path, checked; a copy of it gets its pairs and density first if it has
    none, as in :func:`stability_limits`), on ``threads`` as the force
    (:func:`~.forces.sph_accelerations`; the value is the same with any number).

    Returns
    -------
    float
        ``max_i 2 lambda_max(T_i) / m_i``, >= the largest eigenvalue
        magnitude of d a_visc / d v; 0 without viscosity or pairs.

    Examples
    --------
    >>> from ringtheory import sph
    >>> bound = sph.viscous_rate_bound(sph.initial_state(sph.ring(20)))
    >>> round(bound, 4)
    0.0209
    """
    state = _check_state(_as_state(state), "state")
    if threads is not None:
        threads = V.integer_scalar(threads, "threads", minimum=1)
    if state.pairs is None or state.density is None or state.acceleration is None:
        _ensure_forces(state, DEFAULT_SKIN, threads)
    if not np.all(np.isfinite(state.density)):
        raise ValueError("state has a non-finite density")
    return _viscous_rate_bound(state, threads)


def _viscous_rate_bound(state, threads=None):
    """:func:`viscous_rate_bound` without the checks (the state has its pairs and density)."""
    sc = state.scene
    if not (sc.alpha or sc.beta) or state.pairs is None or len(state.pairs.i) == 0:
        return 0.0
    if sc.smoothing == "adaptive":
        return _adaptive_rate_bound(state, threads)
    x = np.ascontiguousarray(state.positions, dtype=float)
    v = np.ascontiguousarray(state.velocities, dtype=float)
    m = np.ascontiguousarray(state.masses, dtype=float)
    rho = state.density
    n, h = len(m), sc.h
    z, w = x.view(complex)[:, 0], v.view(complex)[:, 0]
    pl = state.pairs
    mm = _pair_masses(pl, m)
    cut2 = (sc.support * h) ** 2
    chunks = pl.chunks()

    def tensor(k):
        ia, ib, a, b, cnt, _, starts, _, span, jl = chunks[k]
        j, il = pl.j[a:b], pl.i[a:b]
        dz = np.take(z, il)
        dz -= np.take(z, j)
        dx, dy = dz.real, dz.imag
        r2 = dx * dx + dy * dy
        vr = 0.0
        if sc.beta:
            dv = np.take(w, il) - np.take(w, j)
            vr = dv.real * dx + dv.imag * dy
        slope = viscous_pair_coefficient(vr, r2, np.take(rho, il), np.take(rho, j),
                                         h=h, alpha=sc.alpha, c=sc.c, eta2=sc.eta2,
                                         beta=sc.beta, switch=sc.switch, slope=True)
        # k_p = m_i m_j |f'|, f' = slope (-2/h^2) W, W = e / (pi h^2)
        e = _gaussian(r2, h, cut2)
        if sc.kernel == "shifted_force":          # its gradient weight, in magnitude
            e = np.abs(e + _shifted_force_terms(r2, r2 < cut2, h, sc.support)[1])
        kp = np.abs(slope) * e * mm[a:b]
        kp *= -_gradient_norm(h)                    # 2 / (pi h^4)
        out = []
        for comp in (dx * dx, dy * dy, dx * dy):
            comp *= kp
            out.append((np.add.reduceat(comp, starts), np.bincount(jl, weights=comp, minlength=span)))
        return out

    txx, tyy, txy = np.zeros(n), np.zeros(n), np.zeros(n)
    # the chunks on the force's threads; their sums added in chunk order
    for ch, parts in zip(chunks, _map(tensor, range(len(chunks)), threads)):
        for t, (own, oth) in zip((txx, tyy, txy), parts):
            t[ch[5]] += own
            t[ch[7]:ch[7] + ch[8]] += oth
    return _tensor_bound(txx, tyy, txy, m)


def _adaptive_rate_bound(state, threads=None):
    """:func:`viscous_rate_bound` for per-particle h (the same bound, the
    adaptive pair slopes of :func:`.smoothing._adaptive_jacobian_pairs`)."""
    m = np.asarray(state.masses, dtype=float)
    n = len(m)
    i, j, dx, dy, fprime = _adaptive_jacobian_pairs(state, threads)
    k = np.abs(fprime) * np.take(m, i) * np.take(m, j)
    lam2 = np.zeros(n)
    t = []
    for comp in (dx * dx, dy * dy, dx * dy):
        comp = comp * k
        t.append((_scatter(i, comp, n) + _scatter(j, comp, n)) / m)
    txx, tyy, txy = t
    lam2 = 0.5 * (txx + tyy) + np.sqrt(0.25 * (txx - tyy) ** 2 + txy * txy)
    return float(2.0 * lam2.max())


def _viscous_jacobian(state):
    """A function applying (d a_visc / d v) to a velocity field w (n, 2), per pair.

    ``a_i = sum_j m_j Pi'_ij (-2/h^2) W_ij (w_ij . r_ij) r_ij`` with Pi' the
    slope of the viscous pair coefficient with respect to ``v_ij . r_ij``
    (:func:`.forces.viscous_pair_coefficient`).
    """
    sc = state.scene
    x, v, m, rho = state.positions, state.velocities, state.masses, state.density
    if sc.smoothing == "adaptive":
        # per-particle h: the kernel-averaged gradient (.smoothing)
        i, j, dx, dy, fprime = _adaptive_jacobian_pairs(state)
    else:
        i, j, dx, dy, r2, e = _pair_geometry(x, state.pairs, sc.support * sc.h, sc.h)
        h = sc.h
        vr = 0.0
        if sc.beta:
            vr = (v[i, 0] - v[j, 0]) * dx + (v[i, 1] - v[j, 1]) * dy
        slope = viscous_pair_coefficient(vr, r2, rho[i], rho[j], h=h, alpha=sc.alpha, c=sc.c,
                                         eta2=sc.eta2, beta=sc.beta, switch=sc.switch,
                                         slope=True)
        # grad_i W_ij = (-2/h^2) W_ij r_ij, W_ij = e_ij / (pi h^2)
        if sc.kernel == "shifted_force":          # its gradient weight
            e = e + _shifted_force_terms(r2, r2 < (sc.support * h) ** 2, h, sc.support)[1]
        fprime = slope * e * _gradient_norm(h)
    n = len(m)
    # Only the pairs inside the cut act; the skin's pairs (20-24 % of the list on the
    # paper's annulus at t = 0, 10 and 30) add exact zeros, so dropping them once leaves
    # every sum of every application the same bit for bit and saves their share of
    # the ~20-100 applications.
    keep = np.flatnonzero(fprime)
    i, j, dx, dy, fprime = (np.take(a, keep) for a in (i, j, dx, dy, fprime))
    fx_i, fy_i = np.take(m, j) * fprime * dx, np.take(m, j) * fprime * dy
    fx_j, fy_j = np.take(m, i) * fprime * dx, np.take(m, i) * fprime * dy

    def apply(w):
        wx = np.ascontiguousarray(w[:, 0])
        wy = np.ascontiguousarray(w[:, 1])
        wr = (np.take(wx, i) - np.take(wx, j)) * dx
        wr += (np.take(wy, i) - np.take(wy, j)) * dy
        out = np.empty((n, 2))
        out[:, 0] = _scatter(i, fx_i * wr, n) - _scatter(j, fx_j * wr, n)
        out[:, 1] = _scatter(i, fy_i * wr, n) - _scatter(j, fy_j * wr, n)
        return out

    return apply


def _lanczos_largest(apply, shape, iterations, seed, rtol=1e-5):
    """Largest |eigenvalue| of a symmetric operator by Lanczos with full
    reorthogonalisation (selective second pass), stopped when the extreme Ritz
    value changes by < rtol.

    The extreme Ritz value approaches the eigenvalue from below; with the
    stop at 1e-5 it is within ~1e-5 of it (tests compare with dense eigenvalues)."""
    rng = np.random.default_rng(seed)
    size = int(np.prod(shape))
    Q = np.empty((iterations + 1, size))
    q = rng.standard_normal(size)
    Q[0] = q / np.linalg.norm(q)
    alphas, betas = [], []
    prev = None
    lam = 0.0
    for k in range(iterations):
        w = np.asarray(apply(Q[k].reshape(shape)), dtype=float).ravel()
        alphas.append(float(Q[k] @ w))
        # the three-term recurrence, then classical Gram-Schmidt against every
        # vector, repeated only if it removed much (the DGKS test, 1/sqrt 2): each
        # pass reads all of Q, which cost as much as the operator's applications
        # on the paper's annulus when it was always done twice
        w -= alphas[-1] * Q[k]
        if k:
            w -= betas[-1] * Q[k - 1]
        before = float(np.linalg.norm(w))
        w -= (Q[:k + 1] @ w) @ Q[:k + 1]
        if np.linalg.norm(w) < 0.7071 * before:
            w -= (Q[:k + 1] @ w) @ Q[:k + 1]
        beta = float(np.linalg.norm(w))
        T = np.diag(alphas) + np.diag(betas, 1) + np.diag(betas, -1)
        lam = float(np.abs(np.linalg.eigvalsh(T)).max())
        if beta <= 1e-14 * lam or (prev is not None and abs(lam - prev) <= rtol * lam and k >= 10):
            break
        prev = lam
        betas.append(beta)
        Q[k + 1] = w / beta
    return lam


def stability_limits(scene_or_state, *, iterations=100, seed=0, skin=DEFAULT_SKIN):
    """Explicit step limits of the KDK-predictor scheme for this state.

    Parameters
    ----------
    scene_or_state : Scene, State or snapshot path
    iterations : int
        Most Lanczos iterations for the viscous Jacobian's largest eigenvalue
        (it stops when the extreme Ritz value changes by < 1e-5).
    seed : int
        Seed of the Lanczos start vector.
    skin : float
        Pair-list skin in units of h (used if the state has no list yet).

    Returns
    -------
    dict
        ``viscous_rate``: lambda_max, largest eigenvalue magnitude of
        d a_visc / d v (per code time, Lanczos on per-pair arrays, relative accuracy ~1e-5);
        ``dt_viscous`` = 1/(1.01 lambda_max) (the scheme is unstable above
        1/lambda_max; 1 % margin);
        ``omega_max``: max sqrt(gm) r^{-3/2} (gm the scene's G M);
        ``dt_orbital`` = 1/omega_max (measured
        escape of Kepler orbits above ~1.05/omega_max);
        ``dt_max`` the smaller of the two; ``dt_default`` the default step;
        ``viscous_rate_bound``: the rigorous upper bound of
        :func:`viscous_rate_bound` (>= viscous_rate).

    Examples
    --------
    >>> from ringtheory import sph
    >>> limits = sph.stability_limits(sph.ring(20))
    >>> sorted(limits)             # doctest: +NORMALIZE_WHITESPACE
    ['dt_default', 'dt_max', 'dt_orbital', 'dt_viscous', 'omega_max', 'viscous_rate',
     'viscous_rate_bound']
    >>> bool(limits["dt_default"] < limits["dt_max"])
    True
    >>> bool(limits["viscous_rate"] <= limits["viscous_rate_bound"])
    True
    """
    state = _check_state(_as_state(scene_or_state))
    iterations = V.integer_scalar(iterations, "iterations", minimum=1)
    seed = V.integer_scalar(seed, "seed", minimum=0)
    skin = V.positive_scalar(skin, "skin")
    _ensure_forces(state, skin)
    if not np.all(np.isfinite(state.acceleration)):
        raise ValueError("scene_or_state has a non-finite acceleration (a particle at the "
                         "unsoftened centre, or two at one point with eta2 = 0?)")
    lam, dt_visc = _viscous_limit(state, iterations, seed)
    r = np.hypot(state.positions[:, 0], state.positions[:, 1])
    r_min = float(r.min())
    gm = state.scene.gm
    omega_max = _kepler_frequency(r_min, gm)
    dt_orb = 1.0 / omega_max
    bound = _viscous_rate_bound(state)
    return {"viscous_rate": lam, "dt_viscous": dt_visc, "omega_max": omega_max,
            "dt_orbital": dt_orb, "dt_max": min(dt_orb, dt_visc),
            "dt_default": _default_dt(r_min, bound, gm), "viscous_rate_bound": bound}


def _viscous_limit(state, iterations=100, seed=0):
    """``(lambda_max, dt_viscous)`` of a state with its pairs and density (unchecked:
    :func:`stability_limits`, and the integrator's re-check, which needs no more)."""
    lam = 0.0
    if (state.scene.alpha or state.scene.beta) and len(state.pairs.i):
        # J = M^{-1} S with S symmetric: M^{1/2} J M^{-1/2} is symmetric
        # (negative semi-definite); Lanczos finds its largest |eigenvalue|
        sqm = np.sqrt(state.masses)[:, None]
        jac = _viscous_jacobian(state)
        lam = _lanczos_largest(lambda u: sqm * jac(u / sqm), (state.n, 2), iterations, seed)
    # Lanczos to ~1e-5 (checked against dense eigenvalues in the tests);
    # the 1 % margin keeps the refusal on the safe side
    return lam, (math.inf if lam == 0 else 1.0 / (VISCOUS_MARGIN * lam))


def _default_dt(r_min, bound, gm=1.0):
    dt_orbit = rotation_period(r_min, gm) / STEPS_PER_ORBIT
    return dt_orbit if bound == 0 else min(dt_orbit, DT_VISCOUS_FRACTION / bound)


def quick_limits(state, threads=None):
    """``(dt_default, dt_safe, omega_max)`` from the bound alone (no Lanczos).

    Any ``dt <= dt_safe`` (and ``< 1/omega_max``) is stable for certain.
    ``state`` must have its pairs and density.
    """
    r = np.hypot(state.positions[:, 0], state.positions[:, 1])
    r_min = float(r.min())
    # the bound of this very state, if its force pass computed it (the start-up's)
    kept = getattr(state, "_rate_bound", None)
    if kept is not None and kept[0] == (state.step, state.time):
        bound = kept[1]
    else:
        bound = _viscous_rate_bound(state, threads)
    gm = state.scene.gm
    return (_default_dt(r_min, bound, gm), (math.inf if bound == 0 else 1.0 / bound),
            _kepler_frequency(r_min, gm))
