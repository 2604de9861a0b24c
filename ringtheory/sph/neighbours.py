"""Pair lists from ``scipy.spatial.cKDTree`` with a skin, reused while valid.

A :class:`PairList` holds every pair closer than ``C + S`` (cutoff C, skin S)
at the moment it was built (the *reference* positions p_i at time t_0).  It
stays valid while it is guaranteed to contain every pair now closer than C.

Orbiting particles move far in the lab frame but little relative to the
Keplerian flow, so displacements are measured from the reference advected by
Kepler rotation, ``T(p) = R(theta(|p|)) p`` with ``theta(rho) = rho^{-3/2} tau``,
``tau = t - t_0`` (G M = 1): ``d_i = x_i - T(p_i)``.  For a pair with
reference separation ``s``, ``|theta_a - theta_b| <= L |rho_a - rho_b|`` with
``L = 1.5 tau rho_min^{-5/2}``, so

    |x_a - x_b| >= s - L rho_max min(s, Delta rho) - 2 max|d|,

(Delta rho the spread of reference radii), increasing in s.  Every pair that
was farther than C + S is therefore still farther than C while

    2 max|d| + L rho_max min(C + S, Delta rho) < S      and   L rho_max < 1.

A rigidly rotating Keplerian ring (Delta rho ~ 0) keeps its list for long; a
shearing annulus keeps it for ~S / (1.5 Omega_max (C + S)) in time.

The pair arrays (and the reference positions and time) are part of the
integrator's state, saved in snapshots: a sum over pairs depends on their
order in the last bits, so a resumed run must use the same list to be
bit-identical.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .. import _validation as V
from . import _checks as C

__all__ = ["PairList", "build_pairs"]


@dataclass
class PairList:
    """Candidate pairs (i < j) within ``cutoff + skin`` of the reference positions.

    Attributes
    ----------
    i, j : (npairs,) int64 arrays
    reference : (n, 2) array
        Positions at build time.
    cutoff, skin : float
    time : float
        Time t_0 of the reference positions.
    builds : int
        How many times a list has been built in this run (diagnostic).
    """

    i: np.ndarray
    j: np.ndarray
    reference: np.ndarray
    cutoff: float
    skin: float
    time: float = 0.0
    builds: int = 1

    def __post_init__(self):
        self._rho = np.hypot(self.reference[:, 0], self.reference[:, 1])

    def max_displacement(self, positions, time):
        """Largest ``|x_i - T(p_i)|`` from the Kepler-advected reference."""
        if len(self._rho) == 0:
            return 0.0
        ref = self.reference
        theta = self._rho ** -1.5 * (time - self.time)
        c, s = np.cos(theta), np.sin(theta)
        dx = positions[:, 0] - (c * ref[:, 0] - s * ref[:, 1])
        dy = positions[:, 1] - (s * ref[:, 0] + c * ref[:, 1])
        return float(np.sqrt(np.max(dx * dx + dy * dy)))

    def valid_for(self, positions, time):
        """True while every pair now closer than ``cutoff`` is in the list."""
        if len(self._rho) < 2:
            return True
        rho_min, rho_max = float(self._rho.min()), float(self._rho.max())
        if rho_min == 0.0:
            return False
        shear = 1.5 * abs(time - self.time) * rho_min ** -2.5 * rho_max
        if shear >= 1.0:
            return False
        slack = shear * min(self.cutoff + self.skin, rho_max - rho_min)
        return 2.0 * self.max_displacement(positions, time) + slack < self.skin


def build_pairs(positions, cutoff, skin, time=0.0, builds=1):
    """Build a :class:`PairList` of all pairs closer than ``cutoff + skin``.

    Parameters
    ----------
    positions : (n, 2) array
    cutoff : float
        Interaction radius (``KERNEL_SUPPORT * h``).
    skin : float
        Extra radius that lets the list be reused while particles move.
    time : float
        Time of ``positions`` (the validity test advects them by Kepler rotation).
    builds : int
        Number of builds so far in the run, counting this one (diagnostic).
    """
    positions = C.particle_positions(positions, "positions")
    cutoff = V.positive_scalar(cutoff, "cutoff")
    skin = V.nonnegative_scalar(skin, "skin")
    if not np.isfinite(cutoff + skin):
        raise ValueError(f"cutoff + skin must be finite, got {cutoff} + {skin}")
    time = V.finite_scalar(time, "time")
    builds = V.integer_scalar(builds, "builds", minimum=1)
    return _build_pairs(positions, cutoff, skin, time, builds)


def _build_pairs(positions, cutoff, skin, time=0.0, builds=1):
    """:func:`build_pairs` without the checks (the integrator's hot path)."""
    positions = np.ascontiguousarray(positions, dtype=float)
    tree = cKDTree(positions)
    pairs = tree.query_pairs(cutoff + skin, output_type="ndarray")
    # (the tree's order is deterministic for given positions; snapshots store
    # the list itself, so no sorting is needed for bit-identical resumes)
    pairs = pairs.astype(np.int64, copy=False)
    return PairList(i=np.ascontiguousarray(pairs[:, 0]), j=np.ascontiguousarray(pairs[:, 1]),
                    reference=positions.copy(), cutoff=float(cutoff), skin=float(skin),
                    time=float(time), builds=builds)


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
    if np.shape(pairs.reference) != (n, 2):
        raise ValueError(f"{name}.reference must have shape ({n}, 2), got "
                         f"{np.shape(pairs.reference)}")
    if min_cutoff is not None and not pairs.cutoff + pairs.skin >= min_cutoff * (1 - 1e-12):
        raise ValueError(f"{name} was built with cutoff + skin = {pairs.cutoff + pairs.skin:.6g} "
                         f"< support * h = {min_cutoff:.6g}: it would miss interacting pairs")
    return pairs
