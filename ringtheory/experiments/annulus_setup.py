"""The spreading annulus's set-up variants and the run of the inner-edge mechanism (sections 1, 4).

Equations.  The annulus, its exact solution and its L1 error are those of
:mod:`ringtheory.experiments.annulus`; the torque diagnostics compare the SPH torque per
unit mass of each ring with the continuum one (:func:`ringtheory.sph.diagnostics.ring_torques`),
the eccentricity diagnostics follow the innermost ring's osculating orbits
(:func:`ringtheory.sph.diagnostics.ring_eccentricity`).

What it measures: each set-up of :data:`VARIANTS` (:func:`variant_series`,
:func:`variant_runs`) and the mechanism run with both diagnostics (:func:`mechanism_run`).
No verdicts here: the rules are in :mod:`ringtheory.claims.annulus_setup`.

Run alone (tiny mode, a few seconds)::

    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.experiments.annulus_setup import mechanism_run, variant_runs
    config = LedgerConfig(tiny=True, out="setup_runs")
    records, scene = mechanism_run(config)
    variants = variant_runs(config)

or ``python -m ringtheory.experiments.annulus_setup --help``.  Design notes:
``docs/design/experiments_annulus_setup.rst``.
"""
from __future__ import annotations

import time as _time

import numpy as np

from ringtheory.criteria import APSIS_COS, BREAKUP_SCATTER, L1_LEVELS
from ringtheory.engine import checkpointed_series
from ringtheory.experiments.annulus import (
    MAIN_H,
    MAX_REVOLUTIONS,
    inner_edge_onset,
    lagrangian_profile,
    make_scene,
    revolution_r1,
    series_times,
    smoothed_exact_profile,
)
from ringtheory.paper_setup import ANNULUS
from ringtheory.thresholds import first_crossing

__all__ = [
    "L1_STOP",
    "MAX_REVOLUTIONS",
    "MECHANISM_STOP_SCATTER",
    "VARIANTS",
    "breakup_time",
    "mechanism_run",
    "setup_settings",
    "variant_runs",
    "variant_series",
]

#: a set-up variant's run ends once L1 passes this (four times the tolerance: the
#: question "does it agree until the break-up" is answered, and past it the rings are
#: no longer where the exact solution has them)
L1_STOP = 0.2
#: the mechanism run ends when ring 0's scatter passes this many dr (well after its
#: break-up at 0.1 dr: the growth of the eccentricity up to the break-up is what is read)
MECHANISM_STOP_SCATTER = 1.0
#: the set-up variants: (label, radial_velocity, switch, h in ring spacings)
VARIANTS = (
    ("v_r Pringle, h = 1.5 dr", "pringle", False, 1.5),
    ("v_r = 0, h = 1.5 dr", "zero", False, 1.5),
    ("v_r from the SPH torque, h = 1.5 dr", "torque", False, 1.5),
    ("Monaghan switch, h = 1.5 dr", "pringle", True, 1.5),
    ("h = 1 dr", "pringle", False, 1.0),
    ("h = 2 dr", "pringle", False, 2.0),
    ("h = 3 dr", "pringle", False, 3.0),
)


def setup_settings(config):
    """Ring numbers and sample times for the configuration's mode.

    ``variant_rings``: the resolutions of ``annulus_setup_variants`` (7 quick; 11 and 21
    in ``--full``); ``variant_times``: every 0.05 revolutions at r1 to one revolution,
    then every 0.25 to :data:`MAX_REVOLUTIONS`; ``mechanism_rings`` and
    ``mechanism_times`` (every 0.05 revolutions to 4) for the torque and mechanism run.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_setup import setup_settings
    >>> s = setup_settings(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> s["variant_rings"], [v[0] for v in s["variants"]], s["mechanism_rings"]
    ((3,), ['v_r Pringle, h = 1.5 dr', 'v_r = 0, h = 1.5 dr', 'h = 1 dr'], 3)
    """
    if config.tiny:
        return {"variant_rings": (3,), "variants": VARIANTS[:2] + VARIANTS[4:5],
                "variant_times": series_times(0.3, dense_until=0.2, dense_step=0.1, step=0.1),
                "mechanism_rings": 3,
                "mechanism_times": series_times(0.3, dense_until=0.3, dense_step=0.1)}
    rings = (11, 21) if config.full else (7,)
    return {"variant_rings": rings, "variants": VARIANTS,
            "variant_times": series_times(MAX_REVOLUTIONS),
            "mechanism_rings": 21 if config.full else 7,
            "mechanism_times": series_times(4.0, dense_until=4.0, dense_step=0.05)}


def _profile_l1(R, ring_masses, t):
    """L1 of the Lagrangian ring profile against the exact solution at the ring radii
    (the fig1 definition: sum |S_sph - S| / sum S)."""
    R = np.asarray(R, float)
    S = lagrangian_profile(R, ring_masses)
    exact = smoothed_exact_profile(R, t, ANNULUS.nu, 0.0)
    return float(np.sum(np.abs(S - exact)) / np.sum(np.abs(exact)))


def _ring_radii_and_scatter(state):
    x = np.asarray(state.positions)
    r = np.hypot(x[:, 0], x[:, 1])
    idx = np.asarray(state.scene.ring_index)
    cnt = np.bincount(idx)
    R = np.bincount(idx, weights=r) / cnt
    scatter = np.sqrt(np.bincount(idx, weights=(r - R[idx]) ** 2) / cnt)
    return R, scatter


def _cpu_clock():
    clock = {"last": _time.process_time()}

    def lap():
        now = _time.process_time()
        out, clock["last"] = now - clock["last"], now
        return out

    return lap


def _variant_key(n_rings, vr, switch, h_factor, times):
    return (f"annulus_setup_v2_n{n_rings}_vr{vr}_{'switch' if switch else 'allpairs'}_"
            f"h{h_factor:g}dr_stopL1{L1_STOP:g}_breakup{BREAKUP_SCATTER:g}_n{len(times)}_"
            f"tmax{times[-1]:.5g}")


def variant_series(config, n_rings, label, radial_velocity, switch, h_factor, times):
    """One set-up variant's run, to L1 > :data:`L1_STOP`, the break-up or the last time.

    Returns
    -------
    dict
        ``label``, ``n_rings``, ``radial_velocity``, ``switch``, ``h_over_dr``, ``t``,
        ``revolutions``, ``l1``, ``first_above`` (L1 levels -> first time in revolutions,
        None if not reached), ``breakup_revolutions`` (the inner-edge break-up: ring 0
        passes :data:`~ringtheory.criteria.BREAKUP_SCATTER` dr; None if not before the run ended),
        ``first_breakup_revolutions`` and ``first_breakup_ring`` (the first ring of any to
        pass it: at 21 rings and h = dr the outermost ring's steady m = 6 lattice response
        crosses at 0.22 revolutions),
        ``stopped`` (why the run ended), ``max_gap_over_h``, ``breakup_t`` (the
        inner-edge break-up in code units, None if none: what the claim's agreement rule
        reads, :func:`ringtheory.claims.annulus_analysis.agreement`), ``ring0_radius``
        (mean radius of the innermost ring at each sample), ``cost``.

    Examples
    --------
    The tiny mode's times for the variant v_r = 0 at 3 rings:

    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_setup import setup_settings, variant_series
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> times = setup_settings(config)["variant_times"]
    >>> x = variant_series(config, 3, "v_r = 0", "zero", False, 1.5, times)
    >>> x["label"], x["n_rings"], x["radial_velocity"], x["breakup_t"] is None
    ('v_r = 0', 3, 'zero', True)
    """
    scene = make_scene(n_rings, h_factor, radial_velocity=radial_velocity, switch=switch)
    dr, h = scene.params["dr"], scene.h
    masses = np.bincount(scene.ring_index, weights=scene.masses)
    lap = _cpu_clock()

    def diagnose(state):
        R, scatter = _ring_radii_and_scatter(state)
        return {"R": R.tolist(), "scatter": scatter.tolist(),
                "l1": _profile_l1(R, masses, state.time), "cpu": lap()}

    def answered(records):
        last = records[-1]
        return last["l1"] > L1_STOP or last["scatter"][0] > BREAKUP_SCATTER * dr

    records, _ = checkpointed_series(
        config, _variant_key(n_rings, radial_velocity, switch, h_factor, times), lambda: scene,
        times, diagnose, label=f"annulus set-up {n_rings} rings, {label}", stop=answered)
    rev = revolution_r1()
    t = [r["t"] for r in records]
    l1 = [r["l1"] for r in records]
    crossings = [inner_edge_onset(records, dr, BREAKUP_SCATTER, ring=k) for k in range(n_rings)]
    got = [(c, k) for k, c in enumerate(crossings) if c is not None]
    first_t, first_ring = min(got) if got else (None, None)
    breakup_t = crossings[0]
    last = records[-1]
    if last["l1"] > L1_STOP:
        stopped = f"L1 > {L1_STOP:g}"
    elif last["scatter"][0] > BREAKUP_SCATTER * dr:
        stopped = "inner-edge break-up"
    else:
        stopped = f"{t[-1] / rev:.2f} revolutions (the last sample)"
    gaps = [float(np.max(np.diff(r["R"])) / h) for r in records]
    first = {}
    for level in L1_LEVELS:
        x = first_crossing(t, l1, level)
        first[f"{level:g}"] = None if x is None else x / rev
    return {"label": label, "n_rings": int(n_rings), "n_particles": int(scene.n),
            "radial_velocity": radial_velocity, "switch": bool(switch),
            "h_over_dr": float(h_factor), "t": t, "revolutions": [x / rev for x in t],
            "l1": l1, "first_above": first,
            "breakup_revolutions": None if breakup_t is None else breakup_t / rev,
            "first_breakup_revolutions": None if first_t is None else first_t / rev,
            "first_breakup_ring": first_ring, "stopped": stopped, "max_gap_over_h": max(gaps),
            "gap_over_h": gaps, "breakup_t": breakup_t,
            "ring0_radius": [r["R"][0] for r in records],
            "cost": {"cpu_s": float(sum(r.get("cpu", 0.0) for r in records)),
                     "wall_s": float(last["wall"]), "steps": int(last["step"]),
                     "end_revolutions": t[-1] / rev}}


def variant_runs(config):
    """Every set-up variant's run of the mode (:func:`setup_settings`), computed once.

    Kept in ``config.cache``; each entry is a :func:`variant_series` summary.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_setup import variant_runs
    >>> runs = variant_runs(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> [(x["n_rings"], x["label"]) for x in runs]
    [(3, 'v_r Pringle, h = 1.5 dr'), (3, 'v_r = 0, h = 1.5 dr'), (3, 'h = 1 dr')]
    """
    s = setup_settings(config)
    key = ("annulus_setup_variants", str(config.out), config.mode)
    if key not in config.cache:
        config.cache[key] = [variant_series(config, n, *v, s["variant_times"])
                             for n in s["variant_rings"] for v in s["variants"]]
    return config.cache[key]


def _mechanism_record(state):
    from ringtheory.sph.diagnostics import ring_eccentricity, ring_torques

    tq = ring_torques(state)
    _, scatter = _ring_radii_and_scatter(state)
    ec = ring_eccentricity(state, 0)
    apo, peri = ec.cos_anomaly < -APSIS_COS, ec.cos_anomaly > APSIS_COS
    rec = {"R": tq.radius.tolist(), "scatter": scatter.tolist(),
           "torque_sph": tq.sph.tolist(), "torque_continuum": tq.continuum.tolist(),
           "torque_ratio": tq.ratio.tolist(), "torque_fraction": tq.interior_slope,
           "gap_over_h": tq.gap_over_h.tolist(),
           "e_rms": ec.rms, "e_coherent": ec.magnitude, "e_breathing": ec.breathing,
           "e_incoherent": ec.incoherent, "apastron_phase": ec.apastron_phase,
           "gap_at_apastron_phase_h": ec.gap_at_apastron_phase,
           "gap_at_periastron_phase_h": ec.gap_at_periastron_phase}
    for name, sel in (("apo", apo), ("peri", peri)):
        rec[f"n_{name}"] = int(sel.sum())
        rec[f"drag_sum_{name}"] = float(ec.drag[sel].sum())
        rec[f"dedt_sum_{name}"] = float(ec.dedt[sel].sum())
        rec[f"gap_sum_{name}"] = float(ec.gap[sel].sum())
    return rec


def mechanism_run(config):
    """The run shared by ``annulus_torque`` and ``inner_edge_mechanism``, computed once.

    The mode's ring number at h = :data:`MAIN_H` dr with Pringle's v_r, sampled every
    0.05 revolutions at r1 to 4, ending once ring 0's scatter passes
    :data:`MECHANISM_STOP_SCATTER` dr.  Returns ``(records, scene)``.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_setup import mechanism_run
    >>> records, scene = mechanism_run(LedgerConfig(tiny=True, out=tempfile.mkdtemp(),
    ...                                             progress=False))
    >>> scene.n, "torque_fraction" in records[-1], "e_rms" in records[-1]
    (458, True, True)
    """
    s = setup_settings(config)
    n = s["mechanism_rings"]
    times = s["mechanism_times"]
    key = ("annulus_setup_mechanism", str(config.out), config.mode)
    if key in config.cache:
        return config.cache[key]
    scene = make_scene(n)
    dr = scene.params["dr"]
    lap = _cpu_clock()

    def diagnose(state):
        rec = _mechanism_record(state)
        rec["cpu"] = lap()
        return rec

    records, _ = checkpointed_series(
        config, f"annulus_mechanism_v2_n{n}_h{MAIN_H:g}dr_pringle_stop{MECHANISM_STOP_SCATTER:g}dr"
                f"_n{len(times)}_tmax{times[-1]:.5g}",
        lambda: scene, times, diagnose, label=f"annulus torque/mechanism {n} rings",
        stop=lambda recs: recs[-1]["scatter"][0] > MECHANISM_STOP_SCATTER * dr)
    t0 = {"t": 0.0, "step": 0, "wall": 0.0, "cpu": 0.0, **_mechanism_record_scene(scene)}
    config.cache[key] = ([t0] + list(records), scene)
    return config.cache[key]


def _mechanism_record_scene(scene):
    from ringtheory.sph import initial_state

    return _mechanism_record(initial_state(scene))


def breakup_time(records, dr, ring=None):
    """First time a ring (any, or ``ring``) passes :data:`~ringtheory.criteria.BREAKUP_SCATTER` dr.

    Examples
    --------
    >>> from ringtheory.experiments.annulus_setup import breakup_time
    >>> records = [{"t": 0.0, "scatter": [0.001, 0.002]}, {"t": 1.0, "scatter": [0.1, 0.002]}]
    >>> round(breakup_time(records, dr=0.1), 6), breakup_time(records, dr=0.1, ring=1)
    (0.5, None)
    """
    rings = range(len(records[0]["scatter"])) if ring is None else [ring]
    got = [c for c in (inner_edge_onset(records, dr, BREAKUP_SCATTER, ring=k) for k in rings)
           if c is not None]
    return min(got) if got else None


def _alone(config):
    records, scene = mechanism_run(config)
    return {"variants": variant_runs(config),
            "mechanism": {"n_rings": len(scene.ring_radii), "n_particles": int(scene.n),
                          "records": records}}


def main(argv=None):
    """Run the set-up variants and the mechanism run alone (``python -m ringtheory.experiments.annulus_setup
    --help``); returns the exit code."""
    from ringtheory.experiments._cli import run_alone

    return run_alone(argv, name="annulus_setup", doc=__doc__, compute=_alone)


if __name__ == "__main__":
    raise SystemExit(main())
