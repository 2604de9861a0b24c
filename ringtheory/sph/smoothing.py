"""Adaptive smoothing lengths: h_i from the local number density (section 4's remedy).

Section 4 of the paper suggests "a variable smoothing length, so that when the
distance between rings is greater than 2h, the smoothing length increases so
that neighbouring rings can still communicate".  This module is that option
(``Scene(smoothing="adaptive")``); the fixed-h path (:mod:`.forces`) is
untouched and stays the default.

Smoothing length.  Each particle's h_i follows its number density,

Design notes: ``docs/design/sph_smoothing.rst``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .. import _validation as V
from . import _checks as C
from ._threads import run_pieces
from .forces import _central_gravity, _checked_physics, _pair_masses, _separations
from .kernel import KERNEL_SUPPORT, _density_shift, _lone_particle_term, check_kernel
from .neighbours import (
    PairList,
    _build_pairs,
    _check_pair_list,
    _key_pairs,
    _pair_keys,
    _radial_drift,
    _sheared_distance_bound,
)

__all__ = [
    "AdaptivePairList",
    "COVER_MARGIN",
    "H_CAP",
    "H_TOLERANCE",
    "SMOOTHING_MODES",
    "SmoothingSolution",
    "adaptive_accelerations",
    "build_adaptive_pairs",
    "calibrate_eta_h",
    "check_smoothing",
    "number_density",
    "solve_smoothing_lengths",
]
# The public functions check their inputs (ValueError naming the argument);
# the integrator's hot path calls the unchecked cores (_solve_smoothing_lengths,
# _build_adaptive_pairs, _adaptive_evaluate, ...), whose inputs come from a
# validated Scene and the run's own pair lists.

#: The smoothing modes of a Scene.
SMOOTHING_MODES = ("fixed", "adaptive")
#: Relative tolerance on ``n_i h_i^2 = eta_h^2``.  The force changes by about as much,
#: far below what the physics resolves (torques are compared at the percent level); 1e-5
#: is the loosest tolerance whose L1 error stays at its tight value, chosen with
#: ``benchmarks/bench_adaptive.py --chart-cost`` (figures: docs/design/performance.rst).
H_TOLERANCE = 1e-5
#: Largest h_i in units of the scene's h (a particle that would need more is
#: effectively isolated; it keeps H_CAP h and its n_i h_i^2 stays < eta_h^2).
H_CAP = 8.0
#: Headroom of a pair list over the smoothing lengths it was built for.  Every candidate
#: pair costs the h solve and the force alike, so it is small; 0.03 was the cheapest of the
#: margins tried on the 11-ring annulus with ``benchmarks/bench_adaptive.py`` (figures:
#: docs/design/performance.rst).
COVER_MARGIN = 0.03
#: Most iterations of the h solve.
MAX_ITERATIONS = 100
#: An h-solve evaluation after the first re-uses the last np.exp evaluation's
#: exponentials (the series of :func:`_g_terms`) while at most this fraction of the
#: particles has moved too far for the series (their pairs then get np.exp).
FAR_FRACTION = 0.05


def check_smoothing(value):
    """``value`` if it is one of :data:`SMOOTHING_MODES`, else a ValueError naming ``smoothing``.

    Examples
    --------
    >>> from ringtheory.sph.smoothing import check_smoothing
    >>> check_smoothing("adaptive")
    'adaptive'
    >>> check_smoothing("variable")
    Traceback (most recent call last):
        ...
    ValueError: ...smoothing...
    """
    if not isinstance(value, str) or value not in SMOOTHING_MODES:
        raise ValueError(f"smoothing must be one of {SMOOTHING_MODES}, got {value!r}")
    return value


def _smoothing_lengths(h, n, name):
    """A positive finite scalar or (n,) array of smoothing lengths, as an (n,) array."""
    arr = V.as_positive(h, name)
    if arr.ndim == 0:
        C.smoothing_length(float(arr), name)
        return np.full(n, float(arr))
    arr = V.check_shape(arr, name, (n,))
    lo, hi = C._H_RANGE
    if n and not (lo <= arr.min() and arr.max() <= hi):
        raise ValueError(f"{name} must lie in {lo:g} <= {name} <= {hi:g}, where h^4 and 1/h^4 "
                         f"are finite non-zero floats, got range {arr.min()!r}..{arr.max()!r}")
    return arr


def _check_cover(pairs, radii, name="pairs"):
    """Refuse a list that cannot hold every pair within ``radii[i]`` of particle i."""
    radii = np.asarray(radii, dtype=float)
    if not len(radii):
        return
    if isinstance(pairs, AdaptivePairList):
        cover = np.asarray(pairs.cover, dtype=float)
        if cover.shape != radii.shape:
            raise ValueError(f"{name}.cover must have shape {radii.shape}, got {cover.shape}")
        short = radii > (cover + pairs.skin) * (1 + 1e-12)
        if short.any():
            k = int(np.flatnonzero(short)[0])
            raise ValueError(f"{name} covers particle {k} to {cover[k] + pairs.skin:.6g} < "
                             f"support * h = {radii[k]:.6g}: it would miss interacting pairs")
    elif not float(radii.max()) <= (pairs.cutoff + pairs.skin) * (1 + 1e-12):
        raise ValueError(f"{name} was built with cutoff + skin = {pairs.cutoff + pairs.skin:.6g} "
                         f"< support * max h = {float(radii.max()):.6g}: it would miss "
                         f"interacting pairs")


_geometry = _separations     # per-pair (dx, dy, r2), written once in forces


def _pair_sums(pairs, n, count, fn, threads=None):
    """Per-particle sums of per-pair weights, over the list's chunks on ``threads``.

    ``fn(a, b)`` returns ``count`` pairs ``(w_i, w_j)`` of weight arrays over the
    pairs ``a:b`` (or None for a side that adds nothing): ``out_q[k]`` is the
    sum of ``w_i`` over the pairs whose i is k plus the sum of ``w_j`` over those
    whose j is k.  The i-side is a ``reduceat`` over the chunk's contiguous
    segments, the j-side a ``bincount`` over the chunk's j span; the chunks'
    sums are added in chunk order, so the result is the same with any thread
    count (as in :func:`.forces.sph_accelerations`).  ``w_j`` may be
    :data:`_MINUS`: the j-side weight is then ``-w_i``, summed from ``w_i`` and
    subtracted (no negated copy per pair).
    """
    chunks = pairs.chunks()

    def work(k):
        _, _, a, b, _, _, starts, _, span, jl = chunks[k]
        return [(None if wi is None else np.add.reduceat(wi, starts),
                 None if wj is None else np.bincount(jl, weights=wi if wj is _MINUS else wj,
                                                     minlength=span), wj is _MINUS)
                for wi, wj in fn(a, b)]

    outs = [np.zeros(n) for _ in range(count)]
    for ch, parts in zip(chunks, run_pieces(work, range(len(chunks)), threads)):
        own, sl = ch[5], slice(ch[7], ch[7] + ch[8])
        for out, (si, sj, minus) in zip(outs, parts):
            if si is not None:
                out[own] += si
            if sj is not None:
                if minus:
                    out[sl] -= sj
                else:
                    out[sl] += sj
    return outs


_MINUS = object()     # a j-side weight of :func:`_pair_sums` that is minus the i-side's


#: Largest ``|t|`` of :func:`_g_terms`'s Taylor re-evaluation ``exp(-u - t) =
#: exp(-u) exp(-t)``: its degree-6 series then errs by ``t^7/7! < 2e-18``, below round-off.
TAYLOR_REACH = 0.01
#: Bound on the series' relative error ``|t|^(d+1)/(d+1)!`` (the degree d is the
#: lowest that meets it for the evaluation's largest ``|t|``; 6 at TAYLOR_REACH).
_SERIES_ERROR = 2e-18


def _series_degree(t_max):
    """The lowest degree d <= 6 of the series of exp(-t) with ``t_max^(d+1)/(d+1)!``
    below :data:`_SERIES_ERROR` (6 when none is)."""
    for d in range(1, 6):
        if t_max ** (d + 1) / math.factorial(d + 1) <= _SERIES_ERROR:
            return d
    return 6


def _exp_small(t, degree=6):
    """``exp(-t)`` for ``|t| <= TAYLOR_REACH`` by its degree-``degree`` series (Horner;
    ``t`` is overwritten)."""
    x = np.negative(t, out=t)
    if degree == 1:
        x += 1.0
        return x
    p = x * (1.0 / math.factorial(degree))
    for k in range(degree - 1, 0, -1):
        p += 1.0 / math.factorial(k)
        p *= x
    p += 1.0
    return p


def _g_terms(r2, pairs, h, support, n, threads=None, masses=None, keep=None, start=None,
             far=False, density_shift=0.0):
    """``g_k = n_k h_k^2`` and ``dg_k/dln h_k`` per particle (the number-density
    kernel, shifted to be continuous at the cut), and the per-pair
    ``e^(i) = exp(-r^2/h_i^2)``, ``e^(j) = exp(-r^2/h_j^2)`` (0 beyond each cut;
    the force kernel, unshifted).

    With ``masses`` it also returns the summation density
    ``rho_k = sum_j m_j W(r_kj, h_k)`` (self term included) from the same
    exponentials, ``(g, dg, e_i, e_j, rho)``: the density of the h solve's last
    evaluation, without a pass of its own.  ``density_shift`` (``e^{-R^2}`` for the
    shifted kernel, :mod:`.kernel`; it is the number density's shift) makes that
    density's kernel the shifted one.  The per-particle factors (``1/h_k^2``
    of u, of rho) are applied to the particles' sums, not to every pair.

    ``keep`` (a list) receives ``(h, u_i, u_j, E_i, E_j)``: the per-pair ``u = r^2/h^2``
    and ``E = exp(-u)`` before the cut.  ``start`` (such a tuple, of an evaluation at
    other h) re-evaluates without an exponential per pair: with
    ``eps_k = h_old,k^2 / h_k^2 - 1`` and ``t = u_old eps``, ``u = u_old + t`` and
    ``E = E_old exp(-t)``, the last by its series, of the lowest degree whose error
    ``|t|^(d+1)/(d+1)!`` is below 2e-18 for the largest ``|t|`` inside the cut (degree 4
    for most second evaluations of the h solve, ``|t|`` 1e-4 to 4e-4, 5 or 6 for the
    rest: measured over the first 60 steps of the 11-ring annulus).  With ``far`` some
    particles' ``eps`` is too large for the series: the pair sides with
    ``|t| > TAYLOR_REACH`` get ``np.exp``, the others the series of degree 6 (so one
    particle whose h moves far no longer costs every pair an exponential).  Without
    ``far`` the caller has checked that every pair inside the cut has
    ``|t| <= TAYLOR_REACH`` (pairs outside are cut whatever their E).  np.exp costs
    ~6 ns per element here (NumPy 2.4 without AVX-512), a multiply ~0.4 ns.

    The shifted weight ``(e^{-u} - e^{-R^2})`` inside the cut is ``max(e - e^{-R^2}, 0)``
    of the cut kernel e (e is at least ``e^{-R^2}`` inside the cut and 0 beyond it).
    """
    R2 = support * support
    shift = math.exp(-R2)
    i, j = pairs.i, pairs.j
    inv2 = 1.0 / (h * h)
    ei = np.empty_like(r2)
    ej = np.empty_like(r2)
    dens = masses is not None
    if keep is not None:
        raw = (np.empty_like(r2), np.empty_like(r2), np.empty_like(r2), np.empty_like(r2))
        keep.append((h,) + raw)
    degree = 6
    if start is not None:
        h_old = start[0]
        eps = (h_old * h_old) * inv2
        eps -= 1.0
        if not far:
            # inside the cut |t| = u_old |eps| < R2 |eps| / (1 + eps), and the caller's
            # |eps| <= TAYLOR_REACH / R2 makes 1 / (1 + eps) < 1.01
            degree = _series_degree(float(np.max(np.abs(eps), initial=0.0)) * R2 * 1.01)

    def side(k, e, rr, a, b, s):
        kept = start is None and keep is not None       # u and E go to the kept arrays
        if start is None:
            if kept:
                u, E = raw[s][a:b], raw[2 + s][a:b]
                np.multiply(np.take(inv2, k), rr, out=u)   # u = r^2 / h_k^2
            else:
                u = np.take(inv2, k)
                u *= rr
                E = np.empty_like(u)
            np.negative(u, out=E)
            np.exp(E, out=E)
        else:
            u0 = start[1 + s][a:b]
            t = np.take(eps, k)
            t *= u0
            u = u0 + t
            out = np.flatnonzero(np.abs(t) > TAYLOR_REACH) if far else ()
            with np.errstate(over="ignore", invalid="ignore"):
                E = np.multiply(start[3 + s][a:b], _exp_small(t, degree))
            if len(out):
                E[out] = np.exp(-u[out])             # beyond the series' reach: np.exp
        inside = u < R2
        np.multiply(E, inside, out=e)              # the force kernel: 0 beyond the cut
        w = np.multiply(u, e, out=None if kept else u)   # u e^{-u}: the slope in ln h is 2 u e^{-u}
        sh = np.subtract(e, shift, out=None if kept else E)
        np.maximum(sh, 0.0, out=sh)                # e^{-u} - e^{-R^2} inside the cut
        return sh, w

    def chunk(a, b):
        ic, jc, rr = i[a:b], j[a:b], r2[a:b]
        si, ui = side(ic, ei[a:b], rr, a, b, 0)
        sj, uj = side(jc, ej[a:b], rr, a, b, 1)
        out = [(si, sj), (ui, uj)]
        if dens and density_shift:                 # the shifted weights of the number density
            out.append((np.take(masses, jc) * si, np.take(masses, ic) * sj))
        elif dens:
            out.append((np.take(masses, jc) * ei[a:b], np.take(masses, ic) * ej[a:b]))
        return out

    sums = _pair_sums(pairs, n, 3 if dens else 2, chunk, threads)
    g, dg = sums[0], sums[1]
    g += 1.0 - shift                                 # self term 1 - e^{-R^2}
    g /= math.pi
    dg *= 2.0 / math.pi
    if not dens:
        return g, dg, ei, ej
    rho = sums[2]
    rho += masses * (1.0 - density_shift) if density_shift else masses   # self term, W(0)
    rho *= inv2
    rho /= math.pi
    return g, dg, ei, ej, rho


def number_density(positions, pairs, smoothing_lengths, support=KERNEL_SUPPORT):
    """Number density ``n_i = sum_j [W(r_ij, h_i) - W(R h_i, h_i)]`` over
    ``r_ij < R h_i`` (R = support, self term included): the kernel shifted by
    its value at the cut, so that n_i is continuous in h_i (module docstring).

    Parameters
    ----------
    positions : (n, 2) array
    pairs : PairList
        Must hold every pair closer than ``support * h_i`` of either particle.
    smoothing_lengths : (n,) array or float
    support : float
        Kernel cut-off in units of h.

    Returns
    -------
    (n,) array

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> from ringtheory.sph.smoothing import build_adaptive_pairs
    >>> scene = sph.ring(20, smoothing="adaptive")
    >>> h = np.full(20, scene.h)
    >>> pairs = build_adaptive_pairs(scene.positions, h, scene.support, 0.5)
    >>> n = sph.number_density(scene.positions, pairs, h, scene.support)
    >>> bool(np.allclose(n * scene.h**2, scene.eta_h**2))   # eta_h calibrated on this ring
    True
    """
    x = C.particle_positions(positions, "positions")
    n = len(x)
    h = _smoothing_lengths(smoothing_lengths, n, "smoothing_lengths")
    support = V.positive_scalar(support, "support")
    _check_pair_list(pairs, n)
    _check_cover(pairs, support * h)
    return _number_density(x, pairs, h, support)


def _number_density(x, pairs, h, support):
    """:func:`number_density` without the checks (h an (n,) array or a scalar)."""
    n = len(x)
    h = np.broadcast_to(np.asarray(h, float), (n,))
    _, _, r2 = _geometry(x, pairs.i, pairs.j)
    g, _, _, _ = _g_terms(r2, pairs, h, support, n)
    return g / (h * h)


def calibrate_eta_h(positions, h, support=KERNEL_SUPPORT, reference=None):
    """eta_h such that particles like the ``reference`` ones get ``h_i = h``.

    ``eta_h^2`` is the mean of ``n_i h^2`` over the reference particles
    (default all), with every h_i = h.

    Returns
    -------
    float
        eta_h; a ValueError if ``eta_h^2`` is not above a lone particle's
        ``(1 - e^{-R^2})/pi`` (no neighbours: no finite root).

    Examples
    --------
    >>> from ringtheory import sph
    >>> from ringtheory.sph.smoothing import calibrate_eta_h
    >>> scene = sph.ring(20, smoothing="adaptive")
    >>> eta_h = calibrate_eta_h(scene.positions, scene.h)
    >>> round(eta_h, 6) == round(scene.eta_h, 6)
    True
    """
    x = C.particle_positions(positions, "positions")
    h = C.smoothing_length(h, "h")
    support = V.positive_scalar(support, "support")
    if reference is not None:
        ref = np.asarray(reference)
        if ref.shape != (len(x),) or ref.dtype != bool or not ref.any():
            raise ValueError(f"reference must be a boolean mask of shape ({len(x)},) selecting "
                             f"at least one particle, got {ref.dtype}{ref.shape}")
    pl = _build_pairs(x, support * h, 0.0)
    g = _number_density(x, pl, h, support) * h * h
    sel = g if reference is None else g[ref]
    eta2 = float(np.mean(sel))
    if not eta2 > (1.0 + 1e-9) * _lone_particle_term(support):
        raise ValueError(f"eta_h: particles have no neighbours within {support} h "
                         f"(n h^2 = {eta2:.6g}, a lone particle's value), so no smoothing length can "
                         "be solved")
    return math.sqrt(eta2)


@dataclass
class SmoothingSolution:
    """Result of :func:`solve_smoothing_lengths`.

    Attributes
    ----------
    h : (n,) array
    iterations : int
        Evaluations of n_i (the last one at the returned h).
    capped : (n,) bool array
        Particles whose root lies beyond their cap (they hold the cap).
    residual : float
        ``max |n_i h_i^2 - eta_h^2| / eta_h^2`` over the particles not capped.
    g, dg : (n,) arrays
        ``n_i h_i^2`` and ``d(n_i h_i^2)/d ln h_i`` at the returned h.
    terms : tuple
        Per-pair ``(dx, dy, r2, e_i, e_j)`` at the returned h (for the forces).
    rho : (n,) array or None
        The summation density at the returned h, when the solve was given the
        masses (the integrator's path: the density comes from the last evaluation).

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> from ringtheory.sph.smoothing import build_adaptive_pairs
    >>> scene = sph.ring(20, smoothing="adaptive")
    >>> cap = 1.5 * scene.h
    >>> pairs = build_adaptive_pairs(scene.positions, np.full(20, cap), scene.support, 0.5)
    >>> sol = sph.solve_smoothing_lengths(scene.positions, pairs, np.full(20, scene.h),
    ...                                   scene.eta_h, support=scene.support, cap=cap)
    >>> type(sol).__name__, sol.h.shape, bool(sol.capped.any())
    ('SmoothingSolution', (20,), False)
    """

    h: np.ndarray
    iterations: int
    capped: np.ndarray
    residual: float
    g: np.ndarray
    dg: np.ndarray
    terms: tuple
    rho: np.ndarray = None


def solve_smoothing_lengths(positions, pairs, guess, eta_h, *, support=KERNEL_SUPPORT, cap,
                            tol=H_TOLERANCE, max_iterations=MAX_ITERATIONS):
    """Solve ``n_i(h_i) h_i^2 = eta_h^2`` for every particle (Newton + bisection).

    Parameters
    ----------
    positions : (n, 2) array
    pairs : PairList
        Must hold every pair within ``support * cap_i`` of particle i.
    guess : (n,) array
        Starting h (e.g. the previous step's, advanced by its rate).
    eta_h : float
    support : float
    cap : float or (n,) array
        Largest allowed h_i.
    tol : float
        Relative tolerance on ``n_i h_i^2``.

    Returns
    -------
    SmoothingSolution

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> from ringtheory.sph.smoothing import build_adaptive_pairs
    >>> scene = sph.ring(20, smoothing="adaptive")
    >>> cap = 1.5 * scene.h                        # the pairs must cover support * cap
    >>> pairs = build_adaptive_pairs(scene.positions, np.full(20, cap), scene.support, 0.5)
    >>> guess = np.full(20, 1.2 * scene.h)
    >>> sol = sph.solve_smoothing_lengths(scene.positions, pairs, guess, scene.eta_h,
    ...                                   support=scene.support, cap=cap)
    >>> bool(np.allclose(sol.h, scene.h)), sol.iterations > 0
    (True, True)
    """
    x = C.particle_positions(positions, "positions")
    n = len(x)
    guess = _smoothing_lengths(guess, n, "guess")
    eta_h = V.positive_scalar(eta_h, "eta_h")
    support = V.positive_scalar(support, "support")
    cap = _smoothing_lengths(cap, n, "cap")
    tol = V.positive_scalar(tol, "tol")
    max_iterations = V.integer_scalar(max_iterations, "max_iterations", minimum=1)
    lone = _lone_particle_term(support)
    if not eta_h * eta_h > lone:
        raise ValueError(f"eta_h must be > {math.sqrt(lone):.6g}: a particle alone has "
                         f"n_i h_i^2 = (1 - e^(-support^2))/pi, got {eta_h}")
    _check_pair_list(pairs, n)
    _check_cover(pairs, support * cap)
    return _solve_smoothing_lengths(x, pairs, guess, eta_h, support=support, cap=cap, tol=tol,
                                    max_iterations=max_iterations)


def _solve_smoothing_lengths(positions, pairs, guess, eta_h, *, support, cap,
                             tol=H_TOLERANCE, max_iterations=MAX_ITERATIONS, threads=None,
                             masses=None, density_from=2, density_shift=0.0):
    """:func:`solve_smoothing_lengths` without the checks (the integrator's hot path;
    ``threads`` as for the force, the result the same bit for bit with any number).

    With ``masses`` the solution carries the summation density at the returned h:
    evaluations from the ``density_from``-th on sum it from their own exponentials
    (an evaluation costs little more with it), and a solve that ends sooner gets
    it from one pass over the kept exponentials (:func:`_adaptive_density`).  The
    default 2 is for a solve expected to take two evaluations; the integrator passes
    1 when the last solve took one (most steps of the paper's annulus at
    :data:`H_TOLERANCE`, see :func:`_residual_step`).  ``density_shift``: that
    density's kernel shifted by ``e^{-R^2}`` (``kernel="shifted"``, :mod:`.kernel`).
    """
    x = np.asarray(positions, float)
    n = len(x)
    i, j = pairs.i, pairs.j
    dx, dy, r2 = _geometry(x, i, j)
    cap = np.broadcast_to(np.asarray(cap, float), (n,))
    target = eta_h * eta_h
    h = np.minimum(np.array(guess, dtype=float), cap)
    lo = np.zeros(n)                    # g(lo) < target (or lo = 0)
    hi = np.full(n, np.inf)             # g(hi) > target
    R2 = support * support
    kept = None                         # the last evaluation by np.exp: (h, u_i, u_j, E_i, E_j)
    for it in range(1, max_iterations + 1):
        dens = masses is not None and it >= density_from
        start, far = None, False
        if kept is not None:
            with np.errstate(divide="ignore", invalid="ignore"):
                eps = np.abs(kept[0] / h - 1.0)
            # |h_old^2/h^2 - 1| <= 2 eps + eps^2: every pair inside the cut has |t| <= reach
            eps = 2.0 * eps + eps * eps
            wide = ~(eps * R2 * (1.0 + eps) <= TAYLOR_REACH)
            # a few particles beyond the series' reach: np.exp for their pairs only
            if not wide.any() or np.count_nonzero(wide) <= FAR_FRACTION * n:
                start, far = kept, bool(wide.any())
        keep = [] if start is None else None
        ev = _g_terms(r2, pairs, h, support, n, threads, masses if dens else None, keep, start,
                      far, density_shift)
        if keep:
            kept = keep[0]
        g, dg, ei, ej = ev[:4]
        f = g - target
        done = np.abs(f) <= tol * target
        done |= hi - lo <= 4e-16 * h                     # bracket at round-off (g jumps)
        capped = (f < 0) & (h >= cap)
        settled = done | capped
        if settled.all():
            ok = ~capped
            res = float(np.max(np.abs(f[ok]))) / target if ok.any() else 0.0
            terms = (dx, dy, r2, ei, ej)
            rho = None
            if masses is not None:
                rho = ev[4] if dens else _adaptive_density(masses, h, pairs, terms, threads,
                                                           density_shift)
            return SmoothingSolution(h=h, iterations=it, capped=capped, residual=res, g=g,
                                     dg=dg, terms=terms, rho=rho)
        lo = np.where(f < 0, h, lo)
        hi = np.where(f > 0, h, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(dg > 0, -f / dg, np.sign(-f))
        trial = h * np.exp(np.clip(step, -1.0, 1.0))
        outside = ~((trial > lo) & (trial < hi))
        with np.errstate(invalid="ignore"):
            mid = np.where(np.isinf(hi), 2.0 * h, np.where(lo > 0, np.sqrt(lo * hi), 0.5 * hi))
        trial = np.minimum(np.where(outside, mid, trial), cap)
        h = np.where(settled, h, trial)
    raise RuntimeError(f"smoothing lengths did not converge in {max_iterations} iterations")


def _kernel_gradient_factor(ei, ej, hi, hj):
    """``G_ij`` with ``mean grad_i W_ij = G_ij r_ij`` (kernel average of the two h):
    ``(1/2)(-2/h_i^2 W(h_i) - 2/h_j^2 W(h_j))`` with ``W(h) = e / (pi h^2)``."""
    G = ei / (hi * hi * hi * hi)
    G += ej / (hj * hj * hj * hj)
    G *= -1.0 / math.pi
    return G


def _pair_kernel_gradient(terms, h, i, j):
    """:func:`_kernel_gradient_factor` over the whole list."""
    _, _, _, ei, ej = terms
    return _kernel_gradient_factor(ei, ej, np.take(h, i), np.take(h, j))


def _adaptive_density(masses, h, pairs, terms, threads=None, shift=0.0):
    """``rho_i = sum_j m_j W(r_ij, h_i)`` (self term included) from the kept
    exponentials ``terms[3:5]`` (the h solve's last evaluation); ``shift``
    (``e^{-R^2}``): the shifted kernel's ``(e - e^{-R^2})_+`` (e is 0 beyond the cut)."""
    n = len(masses)
    i, j = pairs.i, pairs.j
    _, _, _, ei, ej = terms

    def chunk(a, b):
        if shift:
            return [(np.take(masses, j[a:b]) * np.maximum(ei[a:b] - shift, 0.0),
                     np.take(masses, i[a:b]) * np.maximum(ej[a:b] - shift, 0.0))]
        return [(np.take(masses, j[a:b]) * ei[a:b], np.take(masses, i[a:b]) * ej[a:b])]

    (rho,) = _pair_sums(pairs, n, 1, chunk, threads)
    rho += masses * (1.0 - shift) if shift else masses     # self term
    rho /= h * h
    rho /= math.pi
    return rho


def _viscous_pair_factor(vr, r2, rho_i, rho_j, hij, *, h, alpha, c, eta2, beta, switch,
                         slope=False):
    """``Pi_ij`` (or its slope in ``v_ij . r_ij``) with ``alpha c_ij h_ij = alpha c h``."""
    q = 1.0 / (r2 + eta2)
    mu = hij * vr * q
    if slope:
        coeff = alpha * c * h + (2.0 * beta * np.abs(mu) * hij if beta != 0.0 else 0.0)
        return coeff * q * (2.0 / (rho_i + rho_j))
    if switch:
        mu = np.minimum(mu, 0.0)
    coeff = alpha * c * h / hij
    if beta != 0.0:
        coeff = coeff + beta * np.abs(mu)
    return coeff * mu * (2.0 / (rho_i + rho_j))


def _adaptive_forces(positions, velocities, masses, pairs, h, terms, *, h0, alpha, c, eta2,
                     beta=0.0, switch=False, pressure=False, softening=0.0,
                     support=KERNEL_SUPPORT, gravity=True, gm=1.0, dg=None, threads=None,
                     rho=None, kernel="cut"):
    """Accelerations, densities and (if ``dg`` is given) ``d ln h_i / dt``.

    ``rho`` (optional) is the summation density at these h (the h solve's last
    evaluation gives it); without it a density pass runs first.  As in the fixed-h
    force (:func:`.forces._sph_accelerations`) the pair terms carry ``m_i m_j``
    (one weight array serves both sides; the sums are divided by ``m_i`` once)
    and, with ``beta = 0`` and no pressure, the pair coefficient
    ``alpha c h (v.r) / (r^2 + eta^2) * 2 / (rho_i + rho_j)`` (``h_ij`` cancels
    from ``alpha c_ij h_ij = alpha c h``) has its constant applied to the sums.
    """
    n = len(masses)
    i, j = pairs.i, pairs.j
    dx, dy, r2, ei, ej = terms
    if rho is None:
        rho = _adaptive_density(masses, h, pairs, terms, threads, _density_shift(kernel, support))
    m = np.ascontiguousarray(masses, dtype=float)
    w = np.ascontiguousarray(velocities, dtype=float).view(complex)[:, 0]
    inv2 = 1.0 / (h * h)
    inv4 = inv2 * inv2
    viscous = alpha != 0.0 or beta != 0.0
    fused = viscous and beta == 0.0 and not pressure
    rate_wanted = dg is not None
    mm, fill_mm = _pair_masses(pairs, m, fill=False)

    def chunk(a, b):
        ic, jc = i[a:b], j[a:b]
        if fill_mm:                                   # a new list: its m_i m_j, once
            np.multiply(np.take(m, ic), np.take(m, jc), out=mm[a:b])
        dv = np.take(w, ic)
        dv -= np.take(w, jc)
        vr = dv.real * dx[a:b]
        vr += dv.imag * dy[a:b]                       # v_ij . r_ij
        if fused:
            rs = np.take(rho, ic)
            rs += np.take(rho, jc)
            rs *= r2[a:b] + eta2
            f = np.minimum(vr, 0.0) if switch else vr.copy()
            f /= rs
        else:
            rho_i, rho_j = np.take(rho, ic), np.take(rho, jc)
            if viscous:
                hij = 0.5 * (np.take(h, ic) + np.take(h, jc))
                f = _viscous_pair_factor(vr, r2[a:b], rho_i, rho_j, hij, h=h0, alpha=alpha,
                                         c=c, eta2=eta2, beta=beta, switch=switch)
            else:
                f = np.zeros(b - a)
            if pressure:
                f = f - (c * c) * (1.0 / rho_i + 1.0 / rho_j)
        # the kernel average's gradient factor, up to -1/pi: e_i/h_i^4 + e_j/h_j^4
        G = np.take(inv4, ic)
        G *= ei[a:b]
        G += np.take(inv4, jc) * ej[a:b]
        f *= G
        f *= mm[a:b]                                  # m_i m_j f_ij G_ij
        gx = f * dx[a:b]
        gy = np.multiply(f, dy[a:b], out=f)
        out = [(gx, _MINUS), (gy, _MINUS)]            # the pair force is antisymmetric
        if rate_wanted:
            # dg_i/dt = (1/pi) sum_j e^(i) (-2 r_ij . v_ij / h_i^2), at fixed h (the 1/h_i^2
            # is applied to the sums)
            out.append((ei[a:b] * vr, ej[a:b] * vr))
        return out

    sums = _pair_sums(pairs, n, 3 if rate_wanted else 2, chunk, threads)
    if fill_mm:
        pairs._mm = (np.array(m, copy=True), mm)
    acc = np.stack((sums[0], sums[1]), axis=1)
    acc *= (-1.0 / math.pi) * (2.0 * alpha * c * h0 if fused else 1.0)
    acc /= m[:, None]
    if gravity:
        acc += _central_gravity(positions, softening, gm)
    rate = None
    if rate_wanted:
        dgdt = sums[2]
        dgdt *= inv2
        dgdt *= -2.0 / math.pi
        with np.errstate(divide="ignore", invalid="ignore"):
            rate = np.where(dg > 0, -dgdt / dg, 0.0)
    return acc, rho, rate


def _adaptive_kernel(kernel):
    """``kernel`` checked, and one the adaptive path has (not ``"shifted_force"``)."""
    if check_kernel(kernel) == "shifted_force":
        raise ValueError("kernel 'shifted_force' is implemented for fixed smoothing only")
    return kernel


def adaptive_accelerations(positions, velocities, masses, pairs, smoothing_lengths, *, h,
                           alpha, c, eta2, beta=0.0, switch=False, pressure=False,
                           softening=0.0, support=KERNEL_SUPPORT, gravity=True, gm=1.0,
                           kernel="cut"):
    """Accelerations with per-particle smoothing lengths (given, not solved here).

    Parameters
    ----------
    positions, velocities : (n, 2) arrays
    masses : (n,) array
    pairs : PairList
        Must hold every pair within ``support * max(h_i, h_j)``.
    smoothing_lengths : (n,) array
        h_i of each particle.
    h : float
        The scene's h: the pair coefficient is held at ``alpha c_ij h_ij = alpha c h``.
    alpha, c, eta2, beta, switch, pressure, softening, support, gravity, gm, kernel
        As for :func:`.forces.sph_accelerations` (gm: G M of the central mass, default 1).

    Returns
    -------
    acc : (n, 2) array
    rho : (n,) array
        ``rho_i = sum_j m_j W(r_ij, h_i)``.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> from ringtheory.sph.smoothing import build_adaptive_pairs
    >>> scene = sph.ring(20, smoothing="adaptive")
    >>> h = np.full(20, scene.h)
    >>> pairs = build_adaptive_pairs(scene.positions, h, scene.support, 0.5)
    >>> acc, rho = sph.adaptive_accelerations(
    ...     scene.positions, scene.velocities, scene.masses, pairs, h,
    ...     h=scene.h, alpha=scene.alpha, c=scene.c, eta2=scene.eta2, support=scene.support)
    >>> fixed = sph.build_pairs(scene.positions, scene.support * scene.h, 0.5 * scene.h)
    >>> acc_fixed, _ = sph.sph_accelerations(
    ...     scene.positions, scene.velocities, scene.masses, fixed,
    ...     h=scene.h, alpha=scene.alpha, c=scene.c, eta2=scene.eta2)
    >>> bool(np.allclose(acc, acc_fixed))          # all h_i = h: the fixed-h force
    True
    """
    x = C.particle_positions(positions, "positions")
    n = len(x)
    velocities = C.particle_positions(velocities, "velocities", n)
    masses = V.check_shape(V.as_positive(masses, "masses"), "masses", (n,))
    hs = V.check_shape(_smoothing_lengths(smoothing_lengths, n, "smoothing_lengths"),
                       "smoothing_lengths", (n,))
    h, alpha, c, eta2, beta, switch, pressure, softening, support, gravity, gm = (
        _checked_physics(h, alpha, c, eta2, beta, switch, pressure, softening, support, gravity,
                         gm))
    _check_pair_list(pairs, n)
    _check_cover(pairs, support * hs)
    i, j = pairs.i, pairs.j
    dx, dy, r2 = _geometry(x, i, j)
    _, _, ei, ej = _g_terms(r2, pairs, hs, support, n)
    acc, rho, _ = _adaptive_forces(x, velocities, masses, pairs, hs, (dx, dy, r2, ei, ej), h0=h,
                                   alpha=alpha, c=c, eta2=eta2, beta=beta, switch=switch,
                                   pressure=pressure, softening=softening, support=support,
                                   gravity=gravity, gm=gm, kernel=_adaptive_kernel(kernel))
    return acc, rho


def _adaptive_jacobian_pairs(state, threads=None):
    """Per-pair ``(i, j, dx, dy, fprime)`` of ``d a_visc / d v`` for an adaptive state:
    ``a_i = sum_j m_j fprime_ij (w_ij . r_ij) r_ij`` (see :mod:`.stability`)."""
    sc = state.scene
    x, v, m, rho, h = (state.positions, state.velocities, state.masses, state.density,
                       state.smoothing_lengths)
    i, j = state.pairs.i, state.pairs.j
    dx, dy, r2 = _geometry(x, i, j)
    _, _, ei, ej = _g_terms(r2, state.pairs, h, sc.support, len(m), threads)
    terms = (dx, dy, r2, ei, ej)
    hij = 0.5 * (np.take(h, i) + np.take(h, j))
    vr = 0.0
    if sc.beta:
        vr = (v[i, 0] - v[j, 0]) * dx + (v[i, 1] - v[j, 1]) * dy
    slope = _viscous_pair_factor(vr, r2, rho[i], rho[j], hij, h=sc.h, alpha=sc.alpha, c=sc.c,
                                 eta2=sc.eta2, beta=sc.beta, switch=sc.switch, slope=True)
    return i, j, dx, dy, slope * _pair_kernel_gradient(terms, h, i, j)


# ----------------------------------------------------------------------------
# pair lists for per-particle h
# ----------------------------------------------------------------------------
@dataclass(eq=False)
class AdaptivePairList(PairList):
    """A :class:`.neighbours.PairList` for per-particle h.

    Holds every pair closer than ``max(cover_i, cover_j) + skin`` at the
    reference positions; ``cutoff`` is ``max(cover)``.  Valid while the
    displacement test holds and ``support h_i <= cover_i`` for every i.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> from ringtheory.sph.neighbours import PairList
    >>> from ringtheory.sph.smoothing import build_adaptive_pairs
    >>> scene = sph.ring(20)
    >>> pairs = build_adaptive_pairs(scene.positions, np.full(20, scene.h), scene.support, 0.5)
    >>> isinstance(pairs, PairList), pairs.cover.shape
    (True, (20,))
    """

    cover: np.ndarray = None
    skin_factor: float = 0.0

    def covers(self, smoothing_lengths, support):
        """True if every ``support * h_i <= cover_i``."""
        return bool(np.all(support * np.asarray(smoothing_lengths) <= self.cover))

    def allowed_radii(self, positions, time):
        """Per particle, a radius ``A_i <= cover_i`` such that the list now holds every
        pair closer than ``max(A_a, A_b)``: the list is valid for smoothing lengths
        with ``support h_i <= A_i``.

        Where the band test of :class:`.neighbours.PairList` holds for ``C = max
        cover``, ``A = cover``.  Otherwise, per particle: a pair (a, b) not in the
        list had ``s >= max(cover_a, cover_b) + S`` at the reference, so now (the
        model-flow bound of :mod:`.neighbours`, ``B`` increasing in s)
        ``|x_a - x_b| >= kappa B(cover_a + S) - d_a - d_b``, and

        .. math::

            A_i = \\kappa\\, B(\\mathrm{cover}_i + S) - d_i - \\max_k d_k

        bounds it from below for both particles.  Each particle keeps its own
        cover, and its own rotation and drift bounds over the radii of its
        possible partners (``|rho_a - rho_b| <= (max cover + 2 max d) / stretch``,
        nearer than the whole list's ``rho_min``, ``rho_max``), so the few
        particles with a large h (and cover) no longer set the shear loss of all
        (on the 11-ring annulus at t ~ 1 the largest cover is 8 h against a
        median of 6 h: the whole-list test failed every second step); the solve
        caps h_i at ``A_i / support`` and asks for a new list when a root lies
        beyond.  Zeros where the bound fails (shear >= 1, kappa <= 0, non-finite
        positions).
        """
        x = np.asarray(positions, dtype=float)
        cover = np.asarray(self.cover, dtype=float)
        n = len(self._rho)
        if n < 2 or self.valid_for(x, time):
            return cover.copy()
        zero = np.zeros(n)
        rho = self._rho
        r0, r1 = float(rho.min()), float(rho.max())
        if r0 == 0.0:
            return zero
        tau = time - self.time
        g0, g1 = self.drift
        stretch = 1.0 + tau * g1
        miss = self._misses(x, time)
        worst = float(miss.max())
        if stretch <= 0.0 or not math.isfinite(worst):
            return zero
        # a partner b of particle a that is not radially apart has |rho_a - rho_b| <= w
        # (|x_b| - |x_a| >= (rho_b - rho_a) stretch - d_a - d_b, module docstring of
        # .neighbours): the rotation and drift bounds are taken over [rho_a - w, rho_a + w]
        w = (float(cover.max()) + 2.0 * worst) / stretch
        lo = np.maximum(rho - w, r0)
        hi = np.minimum(rho + w, r1)
        kappa = np.minimum(np.minimum(1.0, stretch),
                           np.minimum(1.0 + tau * (g0 / lo + g1), 1.0 + tau * (g0 / hi + g1)))
        shear = (1.5 * math.sqrt(self.gm) * abs(tau)) * lo ** -2.5 * hi
        allowed = kappa * _sheared_distance_bound(cover + self.skin, shear, hi - lo)
        allowed -= miss
        allowed -= worst
        allowed[(shear >= 1.0) | (kappa <= 0.0)] = 0.0
        return np.clip(allowed, 0.0, cover)


def build_adaptive_pairs(positions, smoothing_lengths, support, skin, time=0.0, builds=1,
                         margin=COVER_MARGIN, velocities=None, gm=1.0):
    """An :class:`AdaptivePairList` for these smoothing lengths.

    ``cover_i = (1 + margin) support h_i`` and skin ``S = skin * median(h)``
    (skin in units of the typical h, as for the fixed-h list: the skin is room
    for displacements, which do not grow with a particle's h, and a few
    isolated particles at ``H_CAP h`` made ``skin * max h`` four h wide on the
    paper's annulus at t = 20, with 2.2 M pairs where 1.0 M are needed).  The
    candidates come from one ``query_pairs`` at the 90th percentile of ``cover + S`` and, for the
    particles with a larger cover, a ``sparse_distance_matrix`` against the
    whole set, so that a few particles with a large h do not make every
    particle carry their pair radius.  Pairs are sorted by (i, j), and
    ``velocities`` (optional) fit the validity model's radial drift and ``gm`` (G M,
    default 1) sets its Kepler rotation, as for :func:`.neighbours.build_pairs`.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> from ringtheory.sph.smoothing import build_adaptive_pairs
    >>> scene = sph.ring(20)
    >>> h = np.full(20, scene.h)
    >>> pairs = build_adaptive_pairs(scene.positions, h, scene.support, 0.5)
    >>> type(pairs).__name__, bool(np.all(pairs.i < pairs.j))
    ('AdaptivePairList', True)
    >>> bool(np.allclose(pairs.cover, 1.03 * scene.support * scene.h))   # margin 0.03
    True
    """
    x = C.particle_positions(positions, "positions")
    n = len(x)
    h = _smoothing_lengths(smoothing_lengths, n, "smoothing_lengths")
    support = V.positive_scalar(support, "support")
    skin = V.nonnegative_scalar(skin, "skin")
    time = V.finite_scalar(time, "time")
    builds = V.integer_scalar(builds, "builds", minimum=1)
    margin = V.nonnegative_scalar(margin, "margin")
    if velocities is not None:
        velocities = C.particle_positions(velocities, "velocities", n)
    gm = V.positive_scalar(gm, "gm")
    reach = (1.0 + margin) * support * float(h.max()) * (1.0 + skin)
    if not math.isfinite(reach):
        raise ValueError(f"(1 + margin) support max(h) (1 + skin) must be finite, got {reach}")
    return _build_adaptive_pairs(x, h, support, skin, time, builds, margin, velocities, gm)


def _build_adaptive_pairs(positions, smoothing_lengths, support, skin, time=0.0, builds=1,
                          margin=COVER_MARGIN, velocities=None, gm=1.0):
    """:func:`build_adaptive_pairs` without the checks (the integrator's hot path)."""
    x = np.ascontiguousarray(positions, dtype=float)
    h = np.asarray(smoothing_lengths, float)
    n = len(x)
    cover = (1.0 + margin) * support * h
    S = float(skin) * float(np.median(h)) if n else 0.0
    reach = cover + S
    if n < 2:
        i = j = np.zeros(0, np.int64)
    else:
        tree = cKDTree(x, balanced_tree=False)     # (unbalanced: faster, as in _sorted_pairs)
        base = float(np.quantile(reach, 0.9))
        p = tree.query_pairs(base, output_type="ndarray")
        a, b = p[:, 0], p[:, 1]
        # keep only the pairs some particle needs: r < max(reach_a, reach_b)
        _, _, r2 = _geometry(x, a, b)
        lim = np.maximum(np.take(reach, a), np.take(reach, b))
        keep = r2 < lim * lim
        keys = [_pair_keys(a[keep], b[keep], n)]
        big = np.flatnonzero(reach > base)
        if len(big):
            sub = cKDTree(x[big])
            d = sub.sparse_distance_matrix(tree, float(reach[big].max()), output_type="ndarray")
            a = big[d["i"]]
            b = d["j"].astype(np.int64)
            # pairs up to ``base`` are in p already (query_pairs takes r <= base)
            sel = (d["v"] > base) & (d["v"] < reach[a]) & (a != b)
            a, b = a[sel], b[sel]
            keys.append(_pair_keys(np.minimum(a, b), np.maximum(a, b), n))
        key = np.concatenate(keys)
        key.sort()                                    # (i, j) order
        if len(keys) > 1 and len(key):                # a pair of two large particles is found twice
            key = key[np.concatenate(([True], key[1:] != key[:-1]))]
        i, j = _key_pairs(key, n)                     # (fresh contiguous arrays)
    drift = (0.0, 0.0) if velocities is None else _radial_drift(x, velocities)
    return AdaptivePairList(i=i, j=j, reference=x.copy(), cutoff=float(cover.max()) if n else 0.0,
                            skin=S, time=float(time), builds=int(builds), drift=drift, gm=gm,
                            cover=cover, skin_factor=float(skin))


# ----------------------------------------------------------------------------
# the integrator's adaptive evaluation
# ----------------------------------------------------------------------------
def _cap(scene, pairs, allowed=None):
    """The h solve's cap: ``cover / support`` (or ``allowed / support``, the list's
    per-particle validity, :meth:`AdaptivePairList.allowed_radii`) and at most H_CAP h."""
    reach = pairs.cover if allowed is None else allowed
    return np.minimum(reach / scene.support, H_CAP * scene.h)


def _adaptive_evaluate(x, v, masses, scene, pairs, guess, time, threads=None, density_from=2,
                       allowed=None):
    """Solve h at positions ``x`` (rebuilding the list while some root lies beyond
    what it covers) and evaluate the forces with velocities ``v``.

    Returns
    -------
    pairs, h, acc, rho, rate, iterations, correction
        ``iterations`` counts every evaluation of n_i, across rebuilds;
        ``correction`` is :func:`_residual_step` of the accepted solution.

    ``density_from``: the h solve sums the density from its evaluations from this
    one on (:func:`_solve_smoothing_lengths`).  ``allowed``: the list's per-particle
    valid radii at ``x`` (default its cover, for a list built at ``x``).
    """
    skin = pairs.skin_factor
    total = 0
    h_guess = np.minimum(guess, H_CAP * scene.h)
    while True:
        cap = _cap(scene, pairs, allowed)
        sol = _solve_smoothing_lengths(x, pairs, h_guess, scene.eta_h, support=scene.support,
                                       cap=cap, tol=H_TOLERANCE, threads=threads,
                                       masses=masses, density_from=density_from,
                                       density_shift=_density_shift(scene.kernel, scene.support))
        total += sol.iterations
        grow = sol.capped & (sol.h < H_CAP * scene.h)
        if not grow.any():
            break
        # a root beyond the cover: room to grow; beyond the list's validity only: a new list
        beyond = grow & (sol.h * scene.support >= pairs.cover * (1 - 1e-12))
        h_guess = np.where(beyond, np.minimum(1.5 * sol.h, H_CAP * scene.h), sol.h)
        pairs = _build_adaptive_pairs(x, h_guess, scene.support, skin, time,
                                      builds=pairs.builds + 1, velocities=v, gm=scene.gm)
        allowed = None
    phys = scene.physics()
    h0 = phys.pop("h")
    acc, rho, rate = _adaptive_forces(x, v, masses, pairs, sol.h, sol.terms, h0=h0, dg=sol.dg,
                                      threads=threads, rho=sol.rho, **phys)
    return pairs, sol.h, acc, rho, rate, total, _residual_step(sol, scene.eta_h)


#: Largest ``|ln h|`` step of :func:`_residual_step` (a residual at the tolerance moves
#: ln h by ~``H_TOLERANCE / 2``; larger ones come from a bracket at round-off, where g jumps).
RESIDUAL_STEP_CAP = 1e-3


def _residual_step(sol, eta_h):
    """The Newton step in ln h that the accepted solution leaves untaken:
    ``-(g_i - eta_h^2) / (dg_i/d ln h_i)`` at the returned h (0 for capped particles and
    where the slope is not positive), clipped to :data:`RESIDUAL_STEP_CAP`.

    A particle that met the tolerance keeps its h and its residual (up to the tolerance);
    the next step's start advances that h by its rate, so without this step the residual
    is carried into the start and the start's residual sits at the tolerance (every step
    then takes two evaluations; docs/design/performance.rst).  Added to the next start, it leaves the start's
    error that of the rate alone."""
    f = sol.g - eta_h * eta_h
    ok = (sol.dg > 0) & ~sol.capped
    with np.errstate(divide="ignore", invalid="ignore"):
        step = np.where(ok, -f / np.where(ok, sol.dg, 1.0), 0.0)
    return np.clip(step, -RESIDUAL_STEP_CAP, RESIDUAL_STEP_CAP)


def _ensure_adaptive(state, skin, threads=None):
    """Solve h, build the list and a(x, v) if an adaptive state has none yet (in place)."""
    sc = state.scene
    guess = state.h_values if state.h_values is not None else np.full(state.n, sc.h)
    if state.pairs is None or not isinstance(state.pairs, AdaptivePairList):
        state.pairs = _build_adaptive_pairs(state.positions, guess, sc.support, skin, state.time,
                                            velocities=state.velocities, gm=sc.gm)
    if state.acceleration is None or state.h_values is None or state.h_rate is None:
        pl, h, acc, rho, rate, it, corr = _adaptive_evaluate(state.positions, state.velocities,
                                                             state.masses, sc, state.pairs, guess,
                                                             state.time, threads)
        state.pairs, state.h_values, state.acceleration, state.density = pl, h, acc, rho
        state.h_rate, state.h_iterations, state.h_correction = rate, it, corr
        state.h_rate_slope = None           # (a fresh rate: no last step to difference)


def _adaptive_step_forces(state, x, v_pred, t_new, dt, threads=None):
    """The force evaluation of one adaptive step at the new positions ``x``.

    The previous h, advanced over dt by its rate and the rate's change over the
    last step (second order: on the 7-ring annulus the start's largest residual
    in ``n_i h_i^2`` falls from ~1e-4 to ~5e-6, so one Newton step meets a tolerance
    of 1e-8 in 98 % of steps against 51 %, 2.0 evaluations per step against 2.5),
    and by the Newton step the last solve left untaken (``State.h_correction``,
    :func:`_residual_step`: the start then meets :data:`H_TOLERANCE` without a
    Newton step in most steps), starts the solve; the list is rebuilt when its per-particle
    validity (:meth:`AdaptivePairList.allowed_radii`) no longer allows the larger
    of the last and the started h, and the solve caps h_i at what it allows."""
    sc = state.scene
    pl = state.pairs
    advance = dt * state.h_rate
    if state.h_rate_slope is not None:
        advance = advance + (0.5 * dt * dt) * state.h_rate_slope
    if state.h_correction is not None:
        advance = advance + state.h_correction
    guess = state.h_values * np.exp(np.clip(advance, -0.5, 0.5))
    allowed = pl.allowed_radii(x, t_new)
    if not np.all(sc.support * np.maximum(state.h_values, guess) <= allowed):
        pl = _build_adaptive_pairs(x, np.maximum(state.h_values, guess), sc.support,
                                   pl.skin_factor, t_new, builds=pl.builds + 1, velocities=v_pred,
                                   gm=sc.gm)
        allowed = None
    pl, h, acc, rho, rate, it, corr = _adaptive_evaluate(x, v_pred, state.masses, sc, pl, guess,
                                                         t_new, threads,
                                                         1 if state.h_iterations == 1 else 2,
                                                         allowed)
    state.h_rate_slope = (rate - state.h_rate) / dt
    state.h_values, state.h_rate, state.h_iterations = h, rate, it
    state.h_correction = corr
    return pl, acc, rho
