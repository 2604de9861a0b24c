"""Snapshots of an SPH run: write and read a :class:`~.state.State` as .npz.

A snapshot stores everything the next step needs (the kept acceleration, the
pair list with its reference positions, the step number and dt; with adaptive
smoothing also eta_h, the solved h_i, their rate and the list's per-particle
cover) and the
scene, so that a run resumed from it repeats the uninterrupted run bit for
bit.  Writes go to a temporary file that is then renamed, so an interrupted
write never replaces a good snapshot.
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np

from .neighbours import PairList
from .scenes import Scene
from .smoothing import AdaptivePairList
from .state import State, initial_state

__all__ = ["save_snapshot", "load_snapshot", "SNAPSHOT_FORMAT"]

#: Format tag stored in every snapshot.
SNAPSHOT_FORMAT = "ringtheory.sph.snapshot/1"

_SCENE_FLOATS = ("h", "alpha", "c", "eta2", "beta", "softening", "support")
_SCENE_BOOLS = ("switch", "pressure")


def save_snapshot(state, path):
    """Write ``state`` (and everything needed to resume it) to an .npz file.

    Written to a temporary file and renamed, so an interrupted write never
    replaces a good snapshot.  Returns the path.
    """
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_suffix(".npz")
    sc = state.scene
    data = {
        "format": np.array(SNAPSHOT_FORMAT),
        "time": np.array(state.time),
        "step": np.array(state.step),
        "dt": np.array(np.nan if state.dt is None else state.dt),
        "positions": state.positions,
        "velocities": state.velocities,
        "masses": state.masses,
        "scene_name": np.array(sc.name),
        "scene_positions": sc.positions,
        "scene_velocities": sc.velocities,
        "scene_masses": sc.masses,
        "ring_index": sc.ring_index,
        "theta0": sc.theta0,
        "ring_radii": sc.ring_radii,
        "params_json": np.array(sc.params_json()),
    }
    for k in _SCENE_FLOATS:
        data["scene_" + k] = np.array(getattr(sc, k))
    for k in _SCENE_BOOLS:
        data["scene_" + k] = np.array(bool(getattr(sc, k)))
    if state.acceleration is not None:
        data["acceleration"] = state.acceleration
        data["density"] = state.density
    if sc.smoothing != "fixed":
        # adaptive smoothing: eta_h, the solved h_i and their rate (which starts
        # the next solve), and the list's per-particle cover
        data["scene_smoothing"] = np.array(sc.smoothing)
        data["scene_eta_h"] = np.array(sc.eta_h)
        if state.h_values is not None:
            data["h_values"] = state.h_values
            data["h_rate"] = state.h_rate
    if state.pairs is not None:
        pl = state.pairs
        data.update(pairs_i=pl.i, pairs_j=pl.j, pairs_reference=pl.reference,
                    pairs_cutoff=np.array(pl.cutoff), pairs_skin=np.array(pl.skin),
                    pairs_time=np.array(pl.time), pairs_builds=np.array(pl.builds),
                    pairs_drift=np.array(pl.drift))
        if isinstance(pl, AdaptivePairList):
            data.update(pairs_cover=pl.cover, pairs_skin_factor=np.array(pl.skin_factor))
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, **data)
    os.replace(tmp, path)
    return path


def load_snapshot(path):
    """Read a :class:`State` written by :func:`save_snapshot`."""
    path = Path(path)
    if not path.exists():
        raise ValueError(f"path {str(path)!r} does not exist")
    with np.load(path, allow_pickle=False) as f:
        if "format" not in f or str(f["format"]) != SNAPSHOT_FORMAT:
            raise ValueError(f"path {str(path)!r} is not a ringtheory.sph snapshot")
        kw = {k: float(f["scene_" + k]) for k in _SCENE_FLOATS}
        kw.update({k: bool(f["scene_" + k]) for k in _SCENE_BOOLS})
        if "scene_smoothing" in f:
            kw.update(smoothing=str(f["scene_smoothing"]), eta_h=float(f["scene_eta_h"]))
        scene = Scene(str(f["scene_name"]), f["scene_positions"], f["scene_velocities"],
                      f["scene_masses"], ring_index=f["ring_index"], theta0=f["theta0"],
                      ring_radii=f["ring_radii"], params=json.loads(str(f["params_json"])), **kw)
        dt = float(f["dt"])
        pairs = None
        if "pairs_i" in f:
            common = dict(i=f["pairs_i"], j=f["pairs_j"], reference=f["pairs_reference"],
                          cutoff=float(f["pairs_cutoff"]), skin=float(f["pairs_skin"]),
                          time=float(f["pairs_time"]), builds=int(f["pairs_builds"]),
                          drift=tuple(f["pairs_drift"]) if "pairs_drift" in f else (0.0, 0.0))
            if "pairs_cover" in f:
                pairs = AdaptivePairList(**common, cover=f["pairs_cover"],
                                         skin_factor=float(f["pairs_skin_factor"]))
            else:
                pairs = PairList(**common)
        return State(time=float(f["time"]), positions=f["positions"], velocities=f["velocities"],
                     masses=f["masses"], scene=scene, step=int(f["step"]),
                     dt=None if math.isnan(dt) else dt,
                     acceleration=f["acceleration"] if "acceleration" in f else None,
                     density=f["density"] if "density" in f else None, pairs=pairs,
                     h_values=f["h_values"] if "h_values" in f else None,
                     h_rate=f["h_rate"] if "h_rate" in f else None)


def _as_state(obj):
    """A fresh :class:`State` from a Scene (t = 0), a State (copied) or a snapshot path."""
    if isinstance(obj, State):
        return obj.copy()
    if isinstance(obj, Scene):
        return initial_state(obj)
    if isinstance(obj, (str, os.PathLike)):
        return load_snapshot(obj)
    raise ValueError(f"scene_or_state must be a Scene, a State or a snapshot path, got "
                     f"{type(obj).__name__}")
