"""Pair lists from ``scipy.spatial.cKDTree`` with a skin, reused while valid.

A :class:`PairList` holds every pair closer than ``C + S`` (cutoff C, skin S)
at the moment it was built (the *reference* positions p_i at time t_0).  It
stays valid while it is guaranteed to contain every pair now closer than C.

Orbiting particles move far in the lab frame but little relative to the
mean flow, so displacements are measured from the reference advected by a
model flow: Kepler rotation plus a radial drift that depends on radius only,

    T(p) = (1 + tau g(rho)/rho) R(theta(rho)) p,   theta(rho) = sqrt(GM) rho^{-3/2} tau,
    g(rho) = g0 + g1 rho,                             rho = |p|, tau = t - t_0,

Design notes: ``docs/design/sph_neighbours.rst``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .. import _validation as V
from ..model import _kepler_frequency
from . import _checks as C

__all__ = ["PairList", "build_pairs", "radial_drift", "CHUNK_PAIRS"]


#: Pairs per chunk of the force loop: each chunk's arrays (a few MB) stay in
#: cache, and chunks are the unit of work of the thread pool.  The chunk
#: boundaries depend only on the list, never on the number of threads, so the
#: sums (and a resumed run) are the same bit for bit with any thread count.
CHUNK_PAIRS = 65536


@dataclass(eq=False)
class PairList:
    """Candidate pairs (i < j) within ``cutoff + skin`` of the reference positions.

    Attributes
    ----------
    i, j : (npairs,) int64 arrays
        Sorted by (i, j).
    reference : (n, 2) array
        Positions at build time.
    cutoff, skin : float
    time : float
        Time t_0 of the reference positions.
    builds : int
        How many times a list has been built in this run (diagnostic).
    drift : (float, float)
        ``(g0, g1)`` of the model radial drift ``g(rho) = g0 + g1 rho`` (module
        docstring); ``(0, 0)`` is Kepler rotation alone.
    gm : float
        G M of the model's Kepler rotation (default 1): the scene's, or the list
        misses pairs of the faster (or slower) orbits.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> scene = sph.ring(20)
    >>> pairs = sph.build_pairs(scene.positions, scene.support * scene.h, 0.5 * scene.h)
    >>> len(pairs.i), bool(np.all(pairs.i < pairs.j)), pairs.gm
    (80, True, 1.0)
    >>> pairs.valid_for(scene.positions, 0.0)
    True
    """

    i: np.ndarray
    j: np.ndarray
    reference: np.ndarray
    cutoff: float
    skin: float
    time: float = 0.0
    builds: int = 1
    drift: tuple = (0.0, 0.0)
    gm: float = 1.0

    def __post_init__(self):
        i, j = np.asarray(self.i), np.asarray(self.j)
        if i.ndim != 1 or j.shape != i.shape or not (i.dtype.kind in "iu" and j.dtype.kind in "iu"):
            # (an int64 cast below would truncate float indices silently)
            raise ValueError(f"pairs.i and pairs.j must be 1-D integer arrays of equal length, "
                             f"got {i.dtype}{i.shape} and {j.dtype}{j.shape}")
        ref = np.asarray(self.reference)
        if ref.ndim != 2 or ref.shape[1] != 2 or ref.dtype.kind not in "iuf":
            raise ValueError(f"pairs.reference must be an (n, 2) array of numbers, got "
                             f"{ref.dtype}{ref.shape}")
        i = np.ascontiguousarray(i, dtype=np.int64)
        j = np.ascontiguousarray(j, dtype=np.int64)
        if len(i) > 1 and not np.all(i[1:] >= i[:-1]):
            # a list from elsewhere (or an older snapshot): the force needs (i, j) order
            order = np.lexsort((j, i))
            i, j = i[order], j[order]
        self.i, self.j = i, j
        self.drift = (float(self.drift[0]), float(self.drift[1]))
        self.gm = V.positive_scalar(self.gm, "pairs.gm")
        self._rho = np.hypot(self.reference[:, 0], self.reference[:, 1])
        self._chunks = None
        self._band_cache = None

    def model_positions(self, time):
        """``T(p_i)``: the reference advected by the model flow to ``time`` (n, 2)."""
        ref = self.reference
        tau = time - self.time
        theta = _kepler_frequency(self._rho, self.gm) * tau
        g0, g1 = self.drift
        scale = 1.0
        if g0 or g1:
            with np.errstate(divide="ignore", invalid="ignore"):
                scale = 1.0 + tau * (g0 / self._rho + g1)
        c, s = np.cos(theta) * scale, np.sin(theta) * scale
        return np.stack((c * ref[:, 0] - s * ref[:, 1], s * ref[:, 0] + c * ref[:, 1]), axis=1)

    def max_displacement(self, positions, time):
        """Largest ``|x_i - T(p_i)|`` from the model-advected reference."""
        return float(self._misses(positions, time).max()) if len(self._rho) else 0.0

    def _misses(self, positions, time):
        """``|x_i - T(p_i)|`` per particle: what the model flow misses."""
        d = positions - self.model_positions(time)
        return np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])

    def valid_for(self, positions, time):
        """True while every pair now closer than ``cutoff`` is in the list.

        The radial-band criterion of the module docstring: the model-flow
        bound per pair of radial bands, or the whole-list bound where the
        bands would be too many to visit cheaply.
        """
        if len(self._rho) < 2:
            return True
        order, starts, lo, hi, counts = self._bands()
        r0, r1 = float(lo[0]), float(hi[-1])             # the least and largest radius
        if r0 == 0.0:
            return False
        tau = time - self.time
        g0, g1 = self.drift
        stretch = 1.0 + tau * g1
        # the radial model map must keep every radius positive (g(rho)/rho is monotone)
        if min(stretch, 1.0 + tau * (g0 / r0 + g1), 1.0 + tau * (g0 / r1 + g1)) <= 0.0:
            return False
        miss = self._misses(positions, time)
        C = self.cutoff
        reach = C + self.skin
        D = np.maximum.reduceat(miss[order], starts)
        K = len(starts)
        worst = float(D.max())
        if not math.isfinite(worst):                 # (positions that overflowed)
            return False
        # compressed band offsets beyond ``last`` are radially apart (module docstring)
        last = min(K - 1, int(math.ceil(1.0 + (C + 2.0 * worst) / (reach * stretch))))
        if K * (last + 1) > 4 * len(miss) + 64:
            # (a scene spread over very many bands: the whole-list bound, one band)
            whole = np.array([worst])
            return self._margin(tau, stretch, C, reach, lo[:1], hi[-1:], whole, whole,
                                np.zeros(1), np.array([True])).min() > 0.0
        for o in range(last + 1):
            k = slice(0, K - o)
            l_ = slice(o, K)
            gap = lo[l_] - hi[k] if o else np.zeros(K)
            m = self._margin(tau, stretch, C, reach, lo[k], hi[l_], D[k], D[l_], gap,
                             counts[k] >= 2 if o == 0 else np.ones(K - o, bool))
            if not m.min() > 0.0:
                return False
        return True

    def _margin(self, tau, stretch, C, reach, lo_k, hi_l, D_k, D_l, gap, has_pairs):
        """Per band pair (k <= l), the least ``|x_a - x_b| - C`` the bound allows
        for a pair not in the list (+inf for none or radially apart)."""
        g0, g1 = self.drift
        miss = D_k + D_l
        # L rho_max, L = |d theta/d rho| at lo_k = 1.5 sqrt(GM) |tau| lo_k^-2.5
        shear = 1.5 * math.sqrt(self.gm) * abs(tau) * lo_k ** -2.5 * hi_l
        spread = np.minimum(hi_l - lo_k, (C + miss) / stretch)
        # (kappa at most 1: then the margin only grows for a smaller cut-off, so it
        # also holds for the per-particle covers of an adaptive list)
        kappa = np.minimum(np.minimum(np.minimum(stretch, 1.0), 1.0 + tau * (g0 / lo_k + g1)),
                           1.0 + tau * (g0 / hi_l + g1))
        margin = kappa * _sheared_distance_bound(reach, shear, spread) - miss - C
        margin[(shear >= 1.0) | (kappa <= 0.0)] = -np.inf
        margin[(gap * stretch > C + miss) | ~has_pairs] = np.inf
        return margin

    def _bands(self):
        """``(order, starts, lo, hi, counts)`` of the radial bands of width
        ``cutoff + skin`` (module docstring); computed once per list."""
        if self._band_cache is None:
            order = np.argsort(self._rho, kind="stable")
            r = self._rho[order]
            idx = np.floor((r - r[0]) / (self.cutoff + self.skin))
            starts = np.flatnonzero(np.concatenate(([True], idx[1:] != idx[:-1])))
            ends = np.append(starts[1:], len(r))
            self._band_cache = (order, starts, r[starts], r[ends - 1], ends - starts)
        return self._band_cache

    def chunks(self):
        """The force loop's chunks, ``(ia, ib, a, b, counts, owners, starts, j0, span, jl)``.

        Particles ``ia:ib`` own the pairs ``a:b`` (their i); ``counts`` are
        their pair numbers, ``owners`` the particles with
        at least one pair and ``starts`` their segment starts within the chunk
        (for ``np.add.reduceat``).  The chunk's j lie in ``j0:j0 + span`` and
        ``jl = j - j0`` (its scatter needs an output of ``span``, not n).
        Computed once per list.
        """
        if self._chunks is None:
            n = len(self.reference)
            counts = np.bincount(self.i, minlength=n)
            cum = np.zeros(n + 1, dtype=np.int64)
            np.cumsum(counts, out=cum[1:])
            npairs = len(self.i)
            nchunks = max(1, -(-npairs // CHUNK_PAIRS))
            cuts = np.searchsorted(cum, np.arange(1, nchunks) * (npairs / nchunks))
            bounds = np.unique(np.concatenate(([0], cuts, [n])))
            out = []
            for ia, ib in zip(bounds[:-1], bounds[1:]):
                a, b = int(cum[ia]), int(cum[ib])
                if a == b:
                    continue
                cnt = counts[ia:ib]
                nz = np.flatnonzero(cnt)
                j = self.j[a:b]
                j0 = int(j.min())
                span = int(j.max()) - j0 + 1
                out.append((int(ia), int(ib), a, b, cnt, nz + ia, cum[ia:ib][nz] - a,
                            j0, span, j - j0))
            self._chunks = out
        return self._chunks


def _sheared_distance_bound(s, shear, spread):
    """Least distance, after the Kepler rotation, of two points that were ``s`` apart.

    ``shear = L rho_max`` (module docstring) and ``spread`` is the range of
    reference radii.  Two bounds, the larger is used:

    * triangle inequality: the relative rotation moves one point by at most
      ``rho_max L |rho_a - rho_b| <= shear min(s, spread)``, so the distance is
      at least ``s - shear min(s, spread)`` (sharp for a thin ring);
    * the shear acts across the separation: with ``|q_a - q_b|^2 =
      (rho_a - rho_b)^2 + 2 rho_a rho_b (1 - cos(dphi + delta))``,
      ``|delta| <= L |rho_a - rho_b|``, ``1 - cos(u + delta) >= 1 - cos u -
      |sin u||delta| - delta^2/2`` and ``2 |a b| <= a^2 + b^2``, the squared
      distance is at least ``s^2 (1 - shear - shear^2)``: about half the loss of
      the first bound over a wide annulus (a shear flow moves the points of a
      pair along the pair at most by half of its relative displacement).

    Both are increasing in ``s``.  Elementwise over arrays (the radial bands).
    """
    return np.maximum(s - shear * np.minimum(s, spread),
                      s * np.sqrt(np.maximum(0.0, 1.0 - shear - shear * shear)))


def radial_drift(positions, velocities):
    """Least-squares ``(g0, g1)`` of the radial velocities, ``v_r ~ g0 + g1 rho``.

    A ring (no spread of radii) gets ``g1 = 0`` and its mean v_r.

    Examples
    --------
    >>> from ringtheory import sph
    >>> from ringtheory.sph.neighbours import radial_drift
    >>> scene = sph.ring(20)                # circular orbits: no radial velocity
    >>> g0, g1 = radial_drift(scene.positions, scene.velocities)
    >>> abs(g0) < 1e-12, g1
    (True, 0.0)
    """
    positions = C.particle_positions(positions, "positions")
    velocities = C.particle_positions(velocities, "velocities", len(positions))
    return _radial_drift(positions, velocities)


def _radial_drift(positions, velocities):
    """:func:`radial_drift` without the checks (called by every pair-list build)."""
    x = np.asarray(positions, dtype=float)
    v = np.asarray(velocities, dtype=float)
    rho = np.hypot(x[:, 0], x[:, 1])
    if len(rho) == 0 or not np.all(rho > 0):
        return 0.0, 0.0
    vr = (x[:, 0] * v[:, 0] + x[:, 1] * v[:, 1]) / rho
    mr, mv = float(rho.mean()), float(vr.mean())
    var = float(np.mean((rho - mr) ** 2))
    if var <= 1e-24 * mr * mr:
        return mv, 0.0
    with np.errstate(over="ignore", invalid="ignore"):
        g1 = float(np.mean((rho - mr) * (vr - mv))) / var
        g0 = mv - g1 * mr
    if not (math.isfinite(g0) and math.isfinite(g1)):
        # velocities near the float range (a particle at 1e307) overflow the fit: no drift
        # model then, the Kepler-only criterion (the misses are measured against it)
        return 0.0, 0.0
    return g0, g1


def build_pairs(positions, cutoff, skin, time=0.0, builds=1, velocities=None, gm=1.0):
    """Build a :class:`PairList` of all pairs closer than ``cutoff + skin``.

    Parameters
    ----------
    positions : (n, 2) array
    cutoff : float
        Interaction radius (``support * h``).
    skin : float
        Extra radius that lets the list be reused while particles move.
    time : float
        Time of ``positions`` (the validity test advects them by the model flow).
    builds : int
        Build counter carried along a run (diagnostic).
    velocities : (n, 2) array, optional
        Velocities at ``time``: their radial part fits the model drift
        (without them the model flow is Kepler rotation alone).
    gm : float > 0
        G M of the model's Kepler rotation (default 1; give the scene's).

    Returns
    -------
    PairList
        Pairs i < j sorted by (i, j).

    Examples
    --------
    >>> from ringtheory import sph
    >>> scene = sph.ring(20)
    >>> pairs = sph.build_pairs(scene.positions, scene.support * scene.h, 0.5 * scene.h)
    >>> len(pairs.i), round(pairs.cutoff / scene.h, 6), pairs.builds
    (80, 4.0, 1)
    """
    positions = C.particle_positions(positions, "positions")
    cutoff = V.positive_scalar(cutoff, "cutoff")
    skin = V.nonnegative_scalar(skin, "skin")
    if not np.isfinite(cutoff + skin):
        raise ValueError(f"cutoff + skin must be finite, got {cutoff} + {skin}")
    time = V.finite_scalar(time, "time")
    builds = V.integer_scalar(builds, "builds", minimum=1)
    if velocities is not None:
        velocities = C.particle_positions(velocities, "velocities", len(positions))
    gm = V.positive_scalar(gm, "gm")
    return _build_pairs(positions, cutoff, skin, time, builds, velocities, gm)


def _sorted_pairs(positions, reach):
    """Every pair (i < j) closer than ``reach``, as int64 arrays ``(i, j)`` sorted by (i, j).

    The tree is built unbalanced (sliding-midpoint splits): on the paper's
    annulus, build and search together measured 50 ms against 63 ms for the
    balanced tree.  ``query_pairs`` holds the GIL, so two threads searching two
    halves of the plane took as long as one search of the whole (measured);
    the search stays serial.  The pairs are ordered by sorting one integer key,
    much faster than a lexsort of (i, j): ``i n + j`` in int32 while ``n^2 <
    2^31`` (12 ms against 25 ms for an int64 key on the annulus's 10^6 pairs),
    else ``i << 32 | j`` in int64.
    """
    n = len(positions)
    pairs = cKDTree(positions, balanced_tree=False).query_pairs(reach, output_type="ndarray")
    key = _pair_keys(pairs[:, 0], pairs[:, 1], n)
    key.sort()
    return _key_pairs(key, n)


def _pair_keys(i, j, n):
    """One integer per pair, ordered as (i, j) (:func:`_sorted_pairs`)."""
    if n * n < 2 ** 31:
        key = i.astype(np.int32)
        key *= np.int32(n)
        key += j.astype(np.int32)
        return key
    key = i.astype(np.int64) << 32                   # (i < 2^31 here)
    key |= j
    return key


def _key_pairs(key, n):
    """The int64 ``(i, j)`` of :func:`_pair_keys`' keys."""
    if key.dtype == np.int32:
        i = key // np.int32(n)
        j = key - i * np.int32(n)
        return i.astype(np.int64), j.astype(np.int64)
    return key >> 32, key & 0xFFFFFFFF


def _build_pairs(positions, cutoff, skin, time=0.0, builds=1, velocities=None, gm=1.0):
    """:func:`build_pairs` without the checks (the integrator's hot path)."""
    positions = np.ascontiguousarray(positions, dtype=float)
    i, j = _sorted_pairs(positions, cutoff + skin)
    drift = (0.0, 0.0) if velocities is None else _radial_drift(positions, velocities)
    return PairList(i=i, j=j, reference=positions.copy(), cutoff=float(cutoff), skin=float(skin),
                    time=float(time), builds=builds, drift=drift, gm=gm)


def _check_pair_list(pairs, n, name="pairs", min_cutoff=None):
    """Raise ``ValueError`` unless ``pairs`` is a :class:`PairList` addressing n particles.

    With ``min_cutoff``, the list must have been built with at least that
    cut-off radius (a shorter list would silently miss interacting pairs).
    """
    if not isinstance(pairs, PairList):
        raise ValueError(f"{name} must be a ringtheory.sph.PairList (from build_pairs), got "
                         f"{type(pairs).__name__}")
    i, j = np.asarray(pairs.i), np.asarray(pairs.j)
    if i.ndim != 1 or j.shape != i.shape or not (np.issubdtype(i.dtype, np.integer)
                                                 and np.issubdtype(j.dtype, np.integer)):
        raise ValueError(f"{name}.i and {name}.j must be 1-D integer arrays of equal length, got "
                         f"{i.dtype}{i.shape} and {j.dtype}{j.shape}")
    if len(i) and (min(i.min(), j.min()) < 0 or max(i.max(), j.max()) >= n):
        raise ValueError(f"{name} holds particle indices outside 0..{n - 1} (range "
                         f"{min(i.min(), j.min())}..{max(i.max(), j.max())}): it was built for "
                         f"other positions")
    if len(i) > 1 and not np.all(i[1:] >= i[:-1]):
        raise ValueError(f"{name} must be sorted by i (as build_pairs makes it): the force sums "
                         f"each particle's pairs as one contiguous segment")
    if len(i) and not np.all(i < j):
        raise ValueError(f"{name} must hold each pair once as i < j")
    if np.shape(pairs.reference) != (n, 2):
        raise ValueError(f"{name}.reference must have shape ({n}, 2), got "
                         f"{np.shape(pairs.reference)}")
    if min_cutoff is not None and not pairs.cutoff + pairs.skin >= min_cutoff * (1 - 1e-12):
        raise ValueError(f"{name} was built with cutoff + skin = {pairs.cutoff + pairs.skin:.6g} "
                         f"< support * h = {min_cutoff:.6g}: it would miss interacting pairs")
    return pairs
