"""Pair lists from ``scipy.spatial.cKDTree`` with a skin, reused while valid.

A :class:`PairList` holds every pair closer than ``cutoff + skin`` at the
moment it was built (the *reference* positions).  It stays valid while it is
guaranteed to contain every pair that is now closer than ``cutoff``.  Orbiting
particles move far in the lab frame but little relative to each other, so the
test is made after removing a rigid rotation: with ``theta`` the mean angle
turned since the build and ``d_i = x_i - R(theta) x_ref_i``, a rotation keeps
every distance, so ``|r_ij| >= |r_ij,ref| - |d_i| - |d_j|`` and the list is
valid while ``2 max|d_i| < skin``.

The pair arrays (and the reference positions) are part of the integrator's
state, saved in snapshots: a sum over pairs depends on their order in the
last bits, so a resumed run must use the same list to be bit-identical.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["PairList", "build_pairs", "brute_force_pairs"]


@dataclass
class PairList:
    """Candidate pairs (i < j) within ``cutoff + skin`` of the reference positions.

    Attributes
    ----------
    i, j : (npairs,) int64 arrays
    reference : (n, 2) array
        Positions at build time.
    cutoff, skin : float
    builds : int
        How many times a list has been built in this run (diagnostic).
    """

    i: np.ndarray
    j: np.ndarray
    reference: np.ndarray
    cutoff: float
    skin: float
    builds: int = 1

    def max_displacement(self, positions):
        """Largest ``|x_i - R(theta) x_ref_i|`` after removing the mean rotation."""
        ref = self.reference
        # the rotation that best maps the reference onto the current positions
        # (angle of sum_i conj(z_ref_i) z_i): removing it keeps all distances
        cross = ref[:, 0] * positions[:, 1] - ref[:, 1] * positions[:, 0]
        dot = ref[:, 0] * positions[:, 0] + ref[:, 1] * positions[:, 1]
        theta = np.arctan2(cross.sum(), dot.sum())
        c, s = np.cos(theta), np.sin(theta)
        dx = positions[:, 0] - (c * ref[:, 0] - s * ref[:, 1])
        dy = positions[:, 1] - (s * ref[:, 0] + c * ref[:, 1])
        return float(np.sqrt(np.max(dx * dx + dy * dy))) if len(ref) else 0.0

    def valid_for(self, positions):
        """True while every pair now closer than ``cutoff`` is in the list."""
        return 2.0 * self.max_displacement(positions) < self.skin


def build_pairs(positions, cutoff, skin, builds=1):
    """Build a :class:`PairList` of all pairs closer than ``cutoff + skin``.

    Parameters
    ----------
    positions : (n, 2) array
    cutoff : float
        Interaction radius (``KERNEL_SUPPORT * h``).
    skin : float
        Extra radius that lets the list be reused while particles move.
    """
    positions = np.ascontiguousarray(positions, dtype=float)
    tree = cKDTree(positions)
    pairs = tree.query_pairs(cutoff + skin, output_type="ndarray")
    pairs = pairs.astype(np.int64, copy=False)
    # a fixed order (sorted by i, then j) makes the list independent of how
    # the tree happened to be walked
    order = np.lexsort((pairs[:, 1], pairs[:, 0])) if len(pairs) else np.zeros(0, int)
    pairs = pairs[order]
    return PairList(i=np.ascontiguousarray(pairs[:, 0]), j=np.ascontiguousarray(pairs[:, 1]),
                    reference=positions.copy(), cutoff=float(cutoff), skin=float(skin),
                    builds=builds)


def brute_force_pairs(positions, cutoff):
    """All pairs (i < j) with ``|r_ij| < cutoff`` by a double loop (tests only)."""
    positions = np.asarray(positions, dtype=float)
    n = len(positions)
    out = []
    for a in range(n):
        for b in range(a + 1, n):
            d = positions[a] - positions[b]
            if d @ d < cutoff * cutoff:
                out.append((a, b))
    return np.array(out, dtype=np.int64).reshape(-1, 2)
