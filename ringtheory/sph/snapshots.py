"""Snapshots of an SPH run: write and read a :class:`~.state.State` as .npz.

A snapshot stores everything the next step needs (the kept acceleration, the
pair list with its reference positions, the step number and dt; with adaptive
smoothing also eta_h, the solved h_i, their rate and the list's per-particle
cover) and the
scene (its G M, ``scene_gm``, and the pair list's, ``pairs_gm``, included; a snapshot
from before gm was a parameter has neither and loads as gm = 1), so that a run
resumed from it repeats the uninterrupted run bit for bit.  Writes go to a
temporary file that is then renamed, so an interrupted write never replaces a good
snapshot.
"""
from __future__ import annotations

import json
import math
import os
import zipfile
from pathlib import Path

import numpy as np

from .neighbours import PairList
from .scenes import Scene
from .smoothing import AdaptivePairList
from .state import State, _check_state, initial_state

__all__ = ["save_snapshot", "load_snapshot", "SNAPSHOT_FORMAT"]

#: Format tag stored in every snapshot.
SNAPSHOT_FORMAT = "ringtheory.sph.snapshot/1"

_SCENE_FLOATS = ("h", "alpha", "c", "eta2", "beta", "softening", "support")
_SCENE_BOOLS = ("switch", "pressure")


def save_snapshot(state, path):
    """Write ``state`` (and everything needed to resume it) to an .npz file.

    Written to a temporary file and renamed, so an interrupted write never
    replaces a good snapshot.  Returns the path.

    Examples
    --------
    >>> import os, tempfile
    >>> from ringtheory import sph
    >>> state = sph.run(sph.ring(20), 0.1, progress=False)
    >>> path = sph.save_snapshot(state, os.path.join(tempfile.mkdtemp(), "ring"))
    >>> path.name
    'ring.npz'
    """
    if not isinstance(state, State):
        raise ValueError(f"state must be a ringtheory.sph.State, got {type(state).__name__}")
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_suffix(".npz")
    if path.is_dir():
        raise ValueError(f"path {str(path)!r} is a directory")
    if not path.parent.is_dir():
        raise ValueError(f"path {str(path)!r}: the directory {str(path.parent)!r} does not exist")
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
        "scene_gm": np.array(sc.gm),
    }
    for k in _SCENE_FLOATS:
        data["scene_" + k] = np.array(getattr(sc, k))
    for k in _SCENE_BOOLS:
        data["scene_" + k] = np.array(bool(getattr(sc, k)))
    if sc.kernel != "cut":                     # (absent: the default cut kernel)
        data["scene_kernel"] = np.array(sc.kernel)
    if state.acceleration is not None:
        data["acceleration"] = state.acceleration
        data["density"] = state.density
    if sc.smoothing != "fixed":
        # adaptive smoothing: eta_h, the solved h_i and their rate (which starts
        # the next solve), and the list's per-particle cover
        data["scene_smoothing"] = np.array(sc.smoothing)
        data["scene_eta_h"] = np.array(sc.eta_h)
        if state.h_values is not None and state.h_rate is not None:
            data["h_values"] = state.h_values
            data["h_rate"] = state.h_rate
            if state.h_rate_slope is not None:
                data["h_rate_slope"] = state.h_rate_slope
            if state.h_correction is not None:
                data["h_correction"] = state.h_correction
    pl = state.pairs
    if sc.smoothing == "adaptive" and not isinstance(pl, AdaptivePairList):
        pl = None          # a fixed-h list is replaced on the next step: nothing to keep
    if pl is not None:
        data.update(pairs_i=pl.i, pairs_j=pl.j, pairs_reference=pl.reference,
                    pairs_cutoff=np.array(pl.cutoff), pairs_skin=np.array(pl.skin),
                    pairs_time=np.array(pl.time), pairs_builds=np.array(pl.builds),
                    pairs_drift=np.array(pl.drift), pairs_gm=np.array(pl.gm))
        if isinstance(pl, AdaptivePairList):
            data.update(pairs_cover=pl.cover, pairs_skin_factor=np.array(pl.skin_factor))
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, **data)
    os.replace(tmp, path)
    return path


def load_snapshot(path):
    """Read a :class:`State` written by :func:`save_snapshot`.

    Raises
    ------
    ValueError
        Naming the path and what is wrong: missing, a directory, not an .npz
        archive (empty, truncated, damaged), not a ringtheory snapshot, a
        missing or damaged entry, inconsistent shapes, pair indices out of
        range or unsorted, a stored dt that is not a finite positive number,
        or adaptive-smoothing entries (eta_h, h_i and their rate, the pair
        list's cover) that are incomplete, out of range or do not fit the
        scene's smoothing mode, or a G M (``scene_gm``, ``pairs_gm``) that is not a
        finite number > 0 or differs between the scene and its pair list.

    Examples
    --------
    >>> import os, tempfile
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> state = sph.run(sph.ring(20), 0.1, progress=False)
    >>> path = sph.save_snapshot(state, os.path.join(tempfile.mkdtemp(), "ring.npz"))
    >>> back = sph.load_snapshot(path)
    >>> back.time == state.time, bool(np.array_equal(back.positions, state.positions))
    (True, True)
    >>> later = sph.run(back, 0.2, progress=False)      # resume from the snapshot
    >>> later.time
    0.2
    """
    path = Path(path)
    where = f"snapshot {str(path)!r}"
    if not path.exists():
        raise ValueError(f"path {str(path)!r} does not exist")
    if path.is_dir():
        raise ValueError(f"{where} is a directory, not a snapshot file")
    try:
        f = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        raise ValueError(f"{where} cannot be read as an .npz archive (empty, truncated or not a "
                         f"snapshot): {_reason(exc)}") from None
    if not isinstance(f, np.lib.npyio.NpzFile):
        raise ValueError(f"{where} is a single .npy array, not a ringtheory.sph snapshot")
    with f:
        try:
            fmt = str(f["format"]) if "format" in f.files else None
        except Exception as exc:       # a damaged member: zipfile, zlib, numpy format errors
            raise ValueError(f"{where}: entry 'format' is damaged: {_reason(exc)}") from None
        if fmt != SNAPSHOT_FORMAT:
            raise ValueError(f"path {str(path)!r} is not a ringtheory.sph snapshot (format "
                             f"{fmt!r}, expected {SNAPSHOT_FORMAT!r})")
        missing = [k for k in _REQUIRED if k not in f.files]
        if missing:
            raise ValueError(f"{where} is missing entries {missing}")
        data = {}
        for k in f.files:
            try:
                data[k] = f[k]
            except Exception as exc:   # truncated or corrupted member
                raise ValueError(f"{where}: entry {k!r} is damaged: {_reason(exc)}") from None
    try:
        state = _state_from(data)
    except (ValueError, TypeError, KeyError, IndexError) as exc:
        raise ValueError(f"{where}: {_reason(exc)}") from None
    return state


_REQUIRED = ("time", "step", "dt", "positions", "velocities", "masses", "scene_name",
             "scene_positions", "scene_velocities", "scene_masses", "ring_index", "theta0",
             "ring_radii", "params_json") + tuple("scene_" + k for k in _SCENE_FLOATS + _SCENE_BOOLS)
_PAIR_KEYS = ("pairs_i", "pairs_j", "pairs_reference", "pairs_cutoff", "pairs_skin", "pairs_time",
              "pairs_builds")
#: optional entries, each group stored together or not at all: G M of the scene and
#: of its pair list (``scene_gm``, ``pairs_gm``; absent in snapshots from before gm
#: was a parameter: gm = 1), the model drift
#: of the pair list (absent in snapshots from before it: Kepler rotation alone),
#: and with adaptive smoothing the scene's mode and eta_h, the solved h_i with
#: their rate, and the list's per-particle cover
_ADAPTIVE_SCENE_KEYS = ("scene_smoothing", "scene_eta_h")
_H_KEYS = ("h_values", "h_rate")
_COVER_KEYS = ("pairs_cover", "pairs_skin_factor")


def _together(data, keys):
    """True if all of ``keys`` are stored, False if none; else a ValueError naming the missing."""
    have = [k in data for k in keys]
    if any(have) and not all(have):
        missing = [k for k, h in zip(keys, have) if not h]
        raise ValueError(f"entries {list(keys)} must be stored together: missing {missing}")
    return all(have)


def _reason(exc):
    return f"{type(exc).__name__}: {exc}" if not isinstance(exc, ValueError) else str(exc)


def _scalar(data, key, kind=float):
    """A stored 0-d entry as a Python float/int/bool/str, or ValueError naming it."""
    arr = data[key]
    if arr.shape != ():
        raise ValueError(f"entry {key!r} must be a scalar, got shape {arr.shape}")
    if kind is str:
        if arr.dtype.kind != "U":
            raise ValueError(f"entry {key!r} must be a string, got dtype {arr.dtype}")
        return str(arr)
    if kind is bool:
        if arr.dtype != bool:
            raise ValueError(f"entry {key!r} must be a boolean, got {arr!r}")
        return bool(arr)
    if arr.dtype.kind not in "iuf" or (kind is int and arr.dtype.kind == "f"):
        raise ValueError(f"entry {key!r} must be {'an integer' if kind is int else 'a number'}, "
                         f"got dtype {arr.dtype}")
    return kind(arr)


def _state_from(data):
    """The State from the entries of a snapshot (all checked)."""
    kw = {k: _scalar(data, "scene_" + k) for k in _SCENE_FLOATS}
    kw.update({k: _scalar(data, "scene_" + k, bool) for k in _SCENE_BOOLS})
    # (a snapshot from before gm was a parameter: G M = 1, the code units it was run in)
    kw["gm"] = _scalar(data, "scene_gm") if "scene_gm" in data else 1.0
    # (absent: the cut kernel, the only one before the shifted kernel was an option)
    kw["kernel"] = _scalar(data, "scene_kernel", str) if "scene_kernel" in data else "cut"
    if _together(data, _ADAPTIVE_SCENE_KEYS):
        kw.update(smoothing=_scalar(data, "scene_smoothing", str),
                  eta_h=_scalar(data, "scene_eta_h"))
    try:
        params = json.loads(_scalar(data, "params_json", str))
    except json.JSONDecodeError as exc:
        raise ValueError(f"entry 'params_json' is not valid JSON: {exc}") from None
    try:
        scene = Scene(_scalar(data, "scene_name", str), data["scene_positions"],
                      data["scene_velocities"], data["scene_masses"], ring_index=data["ring_index"],
                      theta0=data["theta0"], ring_radii=data["ring_radii"], params=params, **kw)
    except ValueError as exc:
        raise ValueError(f"its scene is invalid: {exc}") from None
    step = _scalar(data, "step", int)
    dt = _scalar(data, "dt")
    if math.isnan(dt):
        # NaN stores "no dt chosen yet", which only a state before its first step has
        if step != 0:
            raise ValueError(f"entry 'dt' is NaN (no step chosen) but the state has taken "
                             f"{step} steps")
        dt = None
    elif not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"entry 'dt' must be a finite number > 0, got {dt!r}")
    pairs = None
    if any(k in data for k in _PAIR_KEYS):
        missing = [k for k in _PAIR_KEYS if k not in data]
        if missing:
            raise ValueError(f"the pair list is incomplete: missing entries {missing}")
        ref = data["pairs_reference"]
        if ref.ndim != 2 or ref.shape[1:] != (2,):
            raise ValueError(f"entry 'pairs_reference' must have shape (n, 2), got {ref.shape}")
        drift = (0.0, 0.0)
        if "pairs_drift" in data:
            d = data["pairs_drift"]
            if d.shape != (2,) or d.dtype.kind not in "iuf" or not np.all(np.isfinite(d)):
                raise ValueError(f"entry 'pairs_drift' must be two finite numbers (g0, g1), got "
                                 f"{d.dtype}{d.shape}")
            drift = (float(d[0]), float(d[1]))
        pairs_gm = _scalar(data, "pairs_gm") if "pairs_gm" in data else 1.0
        if not (math.isfinite(pairs_gm) and pairs_gm > 0):
            raise ValueError(f"entry 'pairs_gm' must be a finite number > 0, got {pairs_gm!r}")
        common = dict(i=data["pairs_i"], j=data["pairs_j"], reference=ref,
                      cutoff=_scalar(data, "pairs_cutoff"), skin=_scalar(data, "pairs_skin"),
                      time=_scalar(data, "pairs_time"), builds=_scalar(data, "pairs_builds", int),
                      drift=drift, gm=pairs_gm)
        if _together(data, _COVER_KEYS):
            if scene.smoothing != "adaptive":
                raise ValueError(f"entry 'pairs_cover' belongs to an adaptive pair list, but the "
                                 f"scene's smoothing is {scene.smoothing!r}")
            cover = data["pairs_cover"]
            if cover.dtype.kind not in "iuf":
                raise ValueError(f"entry 'pairs_cover' must hold numbers, got dtype {cover.dtype}")
            pairs = AdaptivePairList(**common, cover=cover,
                                     skin_factor=_scalar(data, "pairs_skin_factor"))
        elif scene.smoothing == "adaptive":
            raise ValueError(f"the scene's smoothing is 'adaptive' but the pair list has no "
                             f"per-particle cover: missing entries {list(_COVER_KEYS)}")
        else:
            pairs = PairList(**common)
    elif "pairs_gm" in data:
        raise ValueError("entry 'pairs_gm' belongs to a pair list, but the snapshot has none "
                         f"(missing entries {list(_PAIR_KEYS)})")
    if ("acceleration" in data) != ("density" in data):
        raise ValueError("entries 'acceleration' and 'density' must be stored together")
    h_values = h_rate = h_rate_slope = h_correction = None
    if _together(data, _H_KEYS):
        if scene.smoothing != "adaptive":
            raise ValueError(f"entries 'h_values' and 'h_rate' belong to adaptive smoothing, but "
                             f"the scene's smoothing is {scene.smoothing!r}")
        h_values, h_rate = data["h_values"], data["h_rate"]
        # (optional: absent in snapshots from before it, whose next solve starts first order)
        h_rate_slope = data.get("h_rate_slope")
        h_correction = data.get("h_correction")
    else:
        for key in ("h_rate_slope", "h_correction"):
            if key in data:
                raise ValueError(f"entry {key!r} needs 'h_values' and 'h_rate'")
    state = State(time=_scalar(data, "time"), positions=data["positions"],
                  velocities=data["velocities"], masses=data["masses"], scene=scene, step=step,
                  dt=dt, acceleration=data.get("acceleration"), density=data.get("density"),
                  pairs=pairs, h_values=h_values, h_rate=h_rate, h_rate_slope=h_rate_slope,
                  h_correction=h_correction)
    _check_state(state, "its state")
    if state.acceleration is not None and not np.all(np.isfinite(state.acceleration)):
        raise ValueError("its state: acceleration must be finite")
    return state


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
