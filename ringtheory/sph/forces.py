"""Forces of the SPH ring model: central gravity (G M = ``gm``), summation density, viscosity.

Everything is computed on per-pair arrays from a :class:`~.neighbours.PairList`
and summed back onto particles with ``np.add.reduceat`` (the i-side: the
pairs are sorted by i) and ``np.bincount`` (the j-side), never ``a[idx] += x``,
which applies a repeated index once.  No N x N array is formed.

How :func:`sph_accelerations` is organised for speed (each measured,
benchmarks/bench_sph.py):

Design notes: ``docs/design/sph_forces.rst``.
"""
from __future__ import annotations

import math

import numpy as np

from .. import _validation as V
from . import _checks as C
from ._threads import run_pieces as _map
from .kernel import (
    KERNEL_SUPPORT,
    _density_shift,
    _gaussian,
    _gradient_norm,
    _norm,
    _self_weight,
    _shifted_force_terms,
    check_kernel,
)
from .neighbours import _check_pair_list

__all__ = [
    "central_gravity",
    "summation_density",
    "sph_accelerations",
    "viscous_pair_coefficient",
]


def central_gravity(positions, softening=0.0, gm=1.0):
    """Acceleration of the central point mass at the origin, G M = ``gm``.

    Parameters
    ----------
    positions : (n, 2) array
    softening : float
        Plummer softening length s: ``a = -gm x / (|x|^2 + s^2)^{3/2}``.
    gm : float > 0
        G M of the central mass (default 1, the toolkit's code units).

    Returns
    -------
    (n, 2) array

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.sph import central_gravity
    >>> np.round(central_gravity(np.array([[3.0, 4.0]])), 6).tolist()    # -x / |x|^3
    [[-0.024, -0.032]]
    >>> np.round(central_gravity(np.array([[3.0, 4.0]]), gm=4.0), 6).tolist()
    [[-0.096, -0.128]]
    """
    positions = C.particle_positions(positions, "positions")
    softening = V.nonnegative_scalar(softening, "softening")
    gm = V.positive_scalar(gm, "gm")
    return _central_gravity(positions, softening, gm)


def _central_gravity(positions, softening, gm=1.0):
    """:func:`central_gravity` without the checks (the integrator's hot path)."""
    x = positions[:, 0]
    y = positions[:, 1]
    r2 = x * x + y * y + softening * softening
    f = -gm / (r2 * np.sqrt(r2))
    return np.stack((f * x, f * y), axis=1)


def _separations(positions, i, j):
    """Per-pair ``(dx, dy, r2)`` of ``r_ij = x_i - x_j`` for index arrays ``i``, ``j``."""
    xs = np.ascontiguousarray(positions[:, 0])
    ys = np.ascontiguousarray(positions[:, 1])
    dx = np.take(xs, i)
    dx -= np.take(xs, j)
    dy = np.take(ys, i)
    dy -= np.take(ys, j)
    r2 = dx * dx
    r2 += dy * dy
    return dx, dy, r2


def _pair_geometry(positions, pairs, cutoff, h):
    """Per-pair (i, j, dx, dy, r2, e) over the candidate list, with
    ``e = exp(-r2/h^2)`` inside the cut-off and exactly 0 outside.

    Pairs beyond the cut are kept with zero weight rather than compressed
    away: a boolean compress of five pair arrays costs more than the
    arithmetic on the ~30 % extra pairs that the skin brings.
    """
    i, j = pairs.i, pairs.j
    dx, dy, r2 = _separations(positions, i, j)
    return i, j, dx, dy, r2, _gaussian(r2, h, cutoff * cutoff)


def summation_density(positions, masses, pairs, h, support=KERNEL_SUPPORT, kernel="cut"):
    """Summation density ``rho_i = sum_j m_j W_ij``, self term included.

    Parameters
    ----------
    positions : (n, 2) array
    masses : (n,) array
    pairs : PairList
        Built with ``cutoff >= support * h``.
    h : float
    support : float
        Kernel cut-off in units of h.
    kernel : {"cut", "shifted", "shifted_force"}
        W cut sharply at ``support h``, shifted to zero there, or shifted to zero with
        zero slope (:mod:`.kernel`).

    Returns
    -------
    (n,) array
        For an equal-mass ring, ``rho h^2 / m`` is the paper's epsilon.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> scene = sph.ring(20)
    >>> pairs = sph.build_pairs(scene.positions, scene.support * scene.h, 0.5 * scene.h)
    >>> rho = sph.summation_density(scene.positions, scene.masses, pairs, scene.h)
    >>> rho.shape, bool(np.ptp(rho) < 1e-12)        # every particle of a ring alike
    ((20,), True)
    >>> shifted = sph.summation_density(scene.positions, scene.masses, pairs, scene.h,
    ...                                 kernel="shifted")
    >>> bool(np.all(shifted < rho))                  # e^-16 / (pi h^2) less per particle
    True
    """
    positions = C.particle_positions(positions, "positions")
    n = len(positions)
    masses = V.check_shape(V.as_positive(masses, "masses"), "masses", (n,))
    h = C.smoothing_length(h, "h")
    support = V.positive_scalar(support, "support")
    kernel = check_kernel(kernel)
    _check_pair_list(pairs, n, min_cutoff=support * h)
    i, j, _, _, r2, e = _pair_geometry(positions, pairs, support * h, h)
    inside = r2 < (support * h) ** 2
    if kernel == "shifted":
        e = e - _density_shift(kernel, support) * inside
    elif kernel == "shifted_force":
        e = e + _shifted_force_terms(r2, inside, h, support)[0]
    return _density(masses, i, j, e, h, _self_weight(kernel, support))


def _scatter(idx, weights, n):
    """``out[k] = sum of weights where idx == k`` (float even when empty)."""
    return np.bincount(idx, weights=weights, minlength=n).astype(float, copy=False)


def _density(masses, i, j, e, h, self_weight=1.0):
    n = len(masses)
    norm = _norm(h)
    rho = np.array(masses, dtype=float)          # self term, W(0) = norm
    if self_weight != 1.0:
        rho *= self_weight                       # a shifted kernel's W(0)
    rho += _scatter(i, masses[j] * e, n)
    rho += _scatter(j, masses[i] * e, n)
    rho *= norm
    return rho


def viscous_pair_coefficient(vr, r2, rho_i, rho_j, *, h, alpha, c, eta2, beta=0.0,
                             switch=False, slope=False):
    """The viscous pair coefficient of section 2 (per pair), or its slope.

    .. code-block:: text

        mu_ij  = h (v_ij . r_ij) / (r_ij^2 + eta^2)
        Pi_ij  = (alpha c + beta |mu_ij|) mu_ij / rho_bar_ij,   rho_bar_ij = (rho_i + rho_j) / 2

    so that the viscous acceleration is ``a_i = sum_j m_j Pi_ij grad_i W_ij``.
    With ``switch`` (Monaghan 1992) mu_ij is replaced by ``min(mu_ij, 0)``.

    Parameters
    ----------
    vr : array
        ``v_ij . r_ij`` per pair.
    r2 : array
        ``|r_ij|^2`` per pair.
    rho_i, rho_j : arrays
        Densities of the pair's two particles.
    h, alpha, c, eta2, beta : float
    switch : bool
    slope : bool
        Return the slope ``d Pi_ij / d(v_ij . r_ij)`` instead, which is
        ``(alpha c + 2 beta |mu_ij|) h / ((r_ij^2 + eta^2) rho_bar_ij)``
        (for the viscous Jacobian, :mod:`.stability`).  The switch is not
        applied to the slope: counting receding pairs too can only raise the
        Jacobian's largest eigenvalue, so the step limit stays on the safe side.

    Returns
    -------
    array
        Pi_ij (or its slope) per pair.  No argument is modified.

    Examples
    --------
    >>> from ringtheory.sph.forces import viscous_pair_coefficient
    >>> kw = dict(h=0.1, alpha=1.0, c=0.1, eta2=1e-4)
    >>> pi = viscous_pair_coefficient(-0.1, 0.01, 1.0, 1.0, **kw)   # an approaching pair
    >>> round(float(pi), 6)
    -0.09901
    >>> float(viscous_pair_coefficient(0.1, 0.01, 1.0, 1.0, switch=True, **kw))  # receding
    0.0
    """
    if slope:
        mu = vr * h
        mu /= r2 + eta2
        coeff = alpha * c + 2.0 * beta * np.abs(mu) if beta != 0.0 else alpha * c
        return coeff * h / (r2 + eta2) * (2.0 / (rho_i + rho_j))
    rho_sum = np.add(rho_i, rho_j, dtype=float)
    shape = _viscous_shape(np.array(vr, dtype=float), r2, rho_sum, eta2, switch)
    if beta != 0.0:                               # |mu| = h |v.r| / (r^2 + eta^2)
        coeff = np.abs(shape) * (rho_i + rho_j)
        coeff *= beta * h
        coeff += alpha * c
        shape *= coeff
    else:
        shape *= alpha * c
    shape *= 2.0 * h
    return shape


def _viscous_shape(vr, r2, rho_sum, eta2, switch):
    """``v_ij.r_ij / ((r_ij^2 + eta^2)(rho_i + rho_j))`` per pair, the part of Pi_ij that
    varies from pair to pair when ``beta = 0``: ``Pi_ij = 2 h alpha c`` times it.

    With ``switch`` the receding pairs (``v.r > 0``) get 0.  Works in place: the
    result is written into ``vr`` and ``rho_sum`` is overwritten (the force's hot
    path passes its own temporaries; :func:`viscous_pair_coefficient` copies).
    """
    if switch:
        np.minimum(vr, 0.0, out=vr)
    rho_sum *= r2 + eta2
    vr /= rho_sum
    return vr


def _pair_masses(pairs, masses, fill=True):
    """``m_i m_j`` per pair, kept on the list while the masses are unchanged.

    With ``fill=False`` a list without them gets ``(empty array, True)`` for the caller
    to fill (the force fills it chunk by chunk on its threads) and to keep with
    ``pairs._mm = (masses copy, mm)`` once it is complete; a list with them gives
    ``(mm, False)``.
    """
    cached = getattr(pairs, "_mm", None)
    if cached is not None and np.array_equal(cached[0], masses):
        return cached[1] if fill else (cached[1], False)
    if not fill:
        return np.empty(len(pairs.i)), True
    mm = np.take(masses, pairs.i)
    mm *= np.take(masses, pairs.j)
    pairs._mm = (np.array(masses, copy=True), mm)
    return mm


def _checked_physics(h, alpha, c, eta2, beta, switch, pressure, softening, support, gravity,
                     gm=1.0):
    """The SPH force's physical parameters, each checked (ValueError naming it), in order."""
    h = C.smoothing_length(h, "h")
    alpha, c = V.nonnegative_scalar(alpha, "alpha"), V.nonnegative_scalar(c, "c")
    eta2, beta = V.nonnegative_scalar(eta2, "eta2"), V.nonnegative_scalar(beta, "beta")
    switch, pressure = C.boolean(switch, "switch"), C.boolean(pressure, "pressure")
    gravity = C.boolean(gravity, "gravity")
    softening = V.nonnegative_scalar(softening, "softening")
    support = V.positive_scalar(support, "support")
    gm = V.positive_scalar(gm, "gm")
    if pressure and c == 0:
        raise ValueError("c must be > 0 when pressure=True")
    return h, alpha, c, eta2, beta, switch, pressure, softening, support, gravity, gm


def sph_accelerations(positions, velocities, masses, pairs, *, h, alpha, c, eta2,
                      beta=0.0, switch=False, pressure=False, softening=0.0,
                      support=KERNEL_SUPPORT, gravity=True, gm=1.0, threads=None,
                      kernel="cut"):
    """Total acceleration: central gravity + SPH viscosity (+ optional pressure).

    Parameters
    ----------
    positions, velocities : (n, 2) arrays
    masses : (n,) array
    pairs : PairList
        Candidate pairs, sorted by (i, j) as :func:`~.neighbours.build_pairs`
        makes them; those farther than ``support * h`` are dropped here.
    h, alpha, c, eta2 : float
        Smoothing length, viscosity coefficient, sound speed, eta^2 (absolute).
    beta : float
        Coefficient of the quadratic viscosity term.
    switch : bool
        Monaghan's (1992) switch: viscosity only on approaching pairs.
    pressure : bool
        Add the isothermal pressure force, P = c^2 rho.
    softening : float
        Softening of the central mass.
    support : float
        Kernel cut-off in units of h.
    gravity : bool
        Include the central mass (False gives the SPH part alone).
    gm : float > 0
        G M of the central mass (default 1; :meth:`~.scenes.Scene.physics` passes the
        scene's).
    threads : int, optional
        Threads for the pair chunks (default :data:`~._threads.DEFAULT_THREADS`); the
        result is the same bit for bit with any number.
    kernel : {"cut", "shifted", "shifted_force"}
        The kernel (:mod:`.kernel`): ``"shifted"`` lowers rho by ``e^{-R^2}/(pi h^2)`` per
        unit mass inside the cut and leaves the gradient; ``"shifted_force"`` also takes
        ``2 R e^{-R^2}/(pi h^3)`` off the gradient's magnitude, so the pair force goes to
        zero at the cut.

    Returns
    -------
    acc : (n, 2) array
    rho : (n,) array
        Summation density.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> scene = sph.ring(20)
    >>> pairs = sph.build_pairs(scene.positions, scene.support * scene.h, 0.5 * scene.h)
    >>> acc, rho = sph.sph_accelerations(
    ...     scene.positions, scene.velocities, scene.masses, pairs,
    ...     h=scene.h, alpha=scene.alpha, c=scene.c, eta2=scene.eta2)
    >>> acc.shape, rho.shape
    ((20, 2), (20,))
    >>> gravity = sph.central_gravity(scene.positions)
    >>> bool(np.abs(acc - gravity).max() < 0.1 * np.abs(gravity).max())   # gravity dominates
    True
    """
    positions = C.particle_positions(positions, "positions")
    n = len(positions)
    velocities = C.particle_positions(velocities, "velocities", n)
    masses = V.check_shape(V.as_positive(masses, "masses"), "masses", (n,))
    h, alpha, c, eta2, beta, switch, pressure, softening, support, gravity, gm = (
        _checked_physics(h, alpha, c, eta2, beta, switch, pressure, softening, support, gravity,
                         gm))
    if threads is not None:
        threads = V.integer_scalar(threads, "threads", minimum=1)
    kernel = check_kernel(kernel)
    _check_pair_list(pairs, n, min_cutoff=support * h)
    return _sph_accelerations(positions, velocities, masses, pairs, h=h, alpha=alpha, c=c,
                              eta2=eta2, beta=beta, switch=switch, pressure=pressure,
                              softening=softening, support=support, gravity=gravity, gm=gm,
                              threads=threads, kernel=kernel)


def _sph_accelerations(positions, velocities, masses, pairs, *, h, alpha, c, eta2, beta=0.0,
                       switch=False, pressure=False, softening=0.0, support=KERNEL_SUPPORT,
                       gravity=True, gm=1.0, threads=None, rate_bound=False, kernel="cut"):
    """:func:`sph_accelerations` without the checks (the integrator's hot path: its
    inputs come from a validated Scene and its own pair lists).

    ``rate_bound=True`` also returns :func:`.stability.viscous_rate_bound` of these
    positions, from the same pass (``(acc, rho, bound)``; ``bound`` None unless
    ``beta = 0`` and no pressure, where the pass has the pair slopes at hand)."""
    x = np.ascontiguousarray(positions, dtype=float)
    v = np.ascontiguousarray(velocities, dtype=float)
    m = np.ascontiguousarray(masses, dtype=float)
    n = len(m)
    z = x.view(complex)[:, 0]
    w = v.view(complex)[:, 0]
    chunks = pairs.chunks()
    mm, fill_mm = _pair_masses(pairs, m, fill=False)
    cut2 = (support * h) ** 2
    shift = _density_shift(kernel, support) if kernel == "shifted" else 0.0
    sforce = kernel == "shifted_force"
    jall = pairs.j
    iall = pairs.i
    kept = [None] * len(chunks)

    def density(k):
        ia, ib, a, b, cnt, _, starts, _, span, jl = chunks[k]
        il = iall[a:b]
        dz = np.take(z, il)
        dz -= np.take(z, jall[a:b])
        dx, dy = dz.real, dz.imag
        r2 = dx * dx
        r2 += dy * dy
        we = _gaussian(r2, h, cut2)
        if fill_mm:                                # a new list: its m_i m_j, once
            np.multiply(np.take(m, il), np.take(m, jall[a:b]), out=mm[a:b])
        we *= mm[a:b]                              # m_i m_j exp(-r^2/h^2)
        wd = we
        if shift:                                  # the density's shifted kernel
            wd = mm[a:b] * (r2 < cut2)
            wd *= -shift
            wd += we
        elif sforce:                               # shifted force: density and gradient
            add_d, add_g = _shifted_force_terms(r2, r2 < cut2, h, support)
            wd = add_d * mm[a:b]
            wd += we
            add_g *= mm[a:b]
            we = we + add_g
        kept[k] = (dz, r2, we)
        return (np.add.reduceat(wd, starts), np.bincount(jl, weights=wd, minlength=span))

    parts = _map(density, range(len(chunks)), threads)
    if fill_mm:                                    # complete now: keep it on the list
        pairs._mm = (np.array(m, copy=True), mm)
    rho = m * m                                    # self terms, W(0) = 1/(pi h^2)
    if kernel != "cut":
        rho *= _self_weight(kernel, support)       # a shifted kernel's W(0)
    for ch, (own, oth) in zip(chunks, parts):     # in chunk order: same bits always
        rho[ch[5]] += own
        rho[ch[7]:ch[7] + ch[8]] += oth
    rho /= m
    rho *= _norm(h)
    viscous = alpha != 0.0 or beta != 0.0
    fused = viscous and beta == 0.0 and not pressure   # Pi_ij = 2 h alpha c x shape

    def force(k):
        ia, ib, a, b, cnt, _, starts, _, span, jl = chunks[k]
        j = jall[a:b]
        il = iall[a:b]
        dz, r2, we = kept[k]
        if viscous:
            dv = np.take(w, il)
            dv -= np.take(w, j)
            vr = dv.real * dz.real
            vr += dv.imag * dz.imag               # v_ij . r_ij
        if fused:                                 # the common case: one scale for all pairs
            rho_sum = np.take(rho, il)
            rho_sum += np.take(rho, j)
            f = _viscous_shape(vr, r2, rho_sum, eta2, switch)
        else:
            rho_i, rho_j = np.take(rho, il), np.take(rho, j)
            if viscous:
                f = viscous_pair_coefficient(vr, r2, rho_i, rho_j, h=h, alpha=alpha, c=c,
                                             eta2=eta2, beta=beta, switch=switch)
            else:
                f = np.zeros_like(r2)
            if pressure:
                f -= (c * c) * (1.0 / rho_i + 1.0 / rho_j)
        out = []
        if tensors:
            # the pair slope m_i m_j |dPi/d(v.r)| (2/h^2) W of the rate bound
            # (:mod:`.stability`), up to the constant applied below: we / rho_sum
            kp = (np.abs(we) if sforce else we) / rho_sum
            for comp in (dz.real * dz.real, dz.imag * dz.imag, dz.real * dz.imag):
                comp *= kp
                out.append((np.add.reduceat(comp, starts),
                            np.bincount(jl, weights=comp, minlength=span)))
        f *= we
        gx = dz.real * f                           # m_i m_j f_ij e_ij r_ij
        gy = dz.imag * f
        kept[k] = None
        return (np.add.reduceat(gx, starts), np.add.reduceat(gy, starts),
                np.bincount(jl, weights=gx, minlength=span),
                np.bincount(jl, weights=gy, minlength=span), out)

    acc = np.zeros((n, 2))
    tensors = rate_bound and fused
    tt = [np.zeros(n) for _ in range(3)] if tensors else []
    if viscous or pressure:
        ax, ay = acc[:, 0], acc[:, 1]
        for ch, (ox, oy, jx, jy, tp) in zip(chunks, _map(force, range(len(chunks)), threads)):
            own, sl = ch[5], slice(ch[7], ch[7] + ch[8])
            ax[own] += ox
            ay[own] += oy
            ax[sl] -= jx
            ay[sl] -= jy
            for t, (t_own, t_oth) in zip(tt, tp):
                t[own] += t_own
                t[sl] += t_oth
        # grad_i W_ij = (-2/h^2) W_ij r_ij, W = e / (pi h^2); a_i = sum / m_i
        acc *= _gradient_norm(h) * (2.0 * h * alpha * c if fused else 1.0)
        acc /= m[:, None]
    if gravity:
        acc += _central_gravity(x, softening, gm)
    if not rate_bound:
        return acc, rho
    if not tensors:
        return acc, rho, None
    scale = 2.0 * h * alpha * c * 2.0 / (math.pi * h ** 4)
    return acc, rho, _tensor_bound(*(t * scale for t in tt), m)


def _tensor_bound(txx, tyy, txy, m):
    """``max_i 2 lambda_max(T_i) / m_i`` of the per-particle 2 x 2 tensors
    ``T_i = sum_p k_p r_ij r_ij^T`` (the rate bound of :mod:`.stability`)."""
    txx, tyy, txy = txx / m, tyy / m, txy / m
    lam2 = 0.5 * (txx + tyy) + np.sqrt(0.25 * (txx - tyy) ** 2 + txy * txy)
    return float(2.0 * lam2.max())
