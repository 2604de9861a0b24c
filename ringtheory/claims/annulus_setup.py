"""The spreading annulus's set-up and the paper's inner-edge mechanism, as ledger claims.

Three claims about section 1 and section 4 of the paper, each measured on
checkpointed SPH runs (:func:`ringtheory.claims._runs.checkpointed_series`) of
``ringtheory.sph.annulus`` with the Fig. 1 parameters:

``annulus_torque``
    The paper's statement that the SPH annulus follows standard viscous theory
    rests on the SPH force carrying the continuum viscous torque.  Per ring and
    per sample: the SPH torque per unit mass (ring mean of ``r a_phi`` from the
    SPH force alone) against ``(1/(Sigma r)) d/dr(nu Sigma r^3 dOmega/dr)`` with
    the exact Sigma at the ring's radius (:func:`ringtheory.sph.diagnostics.ring_torques`),
    and the gap between neighbouring rings over h.
``annulus_setup_variants``
    Whether any SPH set-up follows the exact solution (L1 <= 0.05) until the
    break-up or ten revolutions at r1: the initial v_r (Pringle's as printed,
    zero, or the one the SPH's own torque sustains), Monaghan's switch, and a
    fixed h of 1, 1.5, 2 and 3 ring spacings.
``inner_edge_mechanism``
    Section 4 (after Lyubarskij et al. 1994): the innermost ring's particles move
    on ellipses with apastron near the neighbouring ring, the viscous drag is
    largest there, and they are "forced into more eccentric orbits".

The run of ``annulus_torque`` and ``inner_edge_mechanism`` is the same (7 rings in
quick mode, h = 1.5 dr, Pringle's v_r), recorded once with both diagnostics.
"""
from __future__ import annotations

import math
import time as _time

import numpy as np

from ringtheory.checks.rules import criterion
from ringtheory.claims import Claim
from ringtheory.claims._runs import checkpointed_series
from ringtheory.claims.annulus_analysis import (
    BREAKUP_SCATTER,
    L1_TOLERANCE,
    MAIN_H,
    ONSET_FACTOR,
    agreement,
    annulus_particles,
    horizon_time,
    inner_edge_onset,
    lagrangian_profile,
    revolution_r1,
    series_times,
    smoothed_exact_profile,
)
from ringtheory.criteria import (
    APSIS_COS,
    GROWTH_SIGNIFICANCE,
    ISOLATION_GAP,
    L1_LEVELS,
    TORQUE_RTOL,
)
from ringtheory.paper_setup import ANNULUS
from ringtheory.thresholds import first_crossing

__all__ = [
    "L1_TOLERANCE",
    "L1_STOP",
    "TORQUE_RTOL",
    "VARIANTS",
    "agreement",
    "claim_annulus_setup_variants",
    "claim_annulus_torque",
    "claim_inner_edge_mechanism",
    "horizon_reached",
    "make_scene",
    "mechanism_run",
    "mechanism_verdict",
    "setup_settings",
    "torque_verdict",
    "variant_series",
    "variants_verdict",
]

#: a set-up variant's run ends once L1 passes this (four times the tolerance: the
#: question "does it agree until the break-up" is answered, and past it the rings are
#: no longer where the exact solution has them)
L1_STOP = 0.2
#: the mechanism run ends when ring 0's scatter passes this many dr (well after its
#: break-up at 0.1 dr: the growth of the eccentricity up to the break-up is what is read)
MECHANISM_STOP_SCATTER = 1.0
#: cap of every run here, in revolutions at r1 (the paper's ten and room beyond)
MAX_REVOLUTIONS = 12.0
#: "until the break-up after ten revolutions": an inner-edge break-up ends the agreement
#: window only if it comes no earlier than ten revolutions over this factor (the rule is
#: :func:`~ringtheory.claims.annulus_analysis.agreement`, shared with fig1)
BREAKUP_FACTOR = ONSET_FACTOR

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
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.annulus_setup import setup_settings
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


def make_scene(n_rings, h_factor=MAIN_H, radial_velocity="pringle", switch=False):
    """The paper's annulus at ``n_rings`` rings (paper number density), h = ``h_factor`` dr.

    Examples
    --------
    >>> from ringtheory.claims.annulus_setup import make_scene
    >>> scene = make_scene(3)                         # Pringle's v_r, h = 1.5 dr
    >>> scene.n, round(scene.h, 4)
    (458, 0.05)
    >>> make_scene(3, radial_velocity="zero").n
    458
    """
    from ringtheory.sph import annulus

    dr = (ANNULUS.r2 - ANNULUS.r1) / n_rings
    return annulus(n_rings, annulus_particles(n_rings), r1=ANNULUS.r1, r2=ANNULUS.r2,
                   r0=ANNULUS.r0, l=ANNULUS.l, nu=ANNULUS.nu, h=h_factor * dr,
                   radial_velocity=radial_velocity, switch=switch)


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


# ---------------------------------------------------------------------------
# annulus_setup_variants
# ---------------------------------------------------------------------------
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
        passes :data:`BREAKUP_SCATTER` dr; None if not before the run ended),
        ``first_breakup_revolutions`` and ``first_breakup_ring`` (the first ring of any to
        pass it: at 21 rings and h = dr the outermost ring's steady m = 6 lattice response
        crosses at 0.22 revolutions),
        ``stopped`` (why the run ended), ``max_gap_over_h``, ``agreement``
        (:func:`agreement`), ``ring0_radius`` (mean radius of the innermost ring at each
        sample), ``cost``.

    Examples
    --------
    The tiny mode's times for the variant v_r = 0 at 3 rings:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.annulus_setup import setup_settings, variant_series
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> times = setup_settings(config)["variant_times"]
    >>> x = variant_series(config, 3, "v_r = 0", "zero", False, 1.5, times)
    >>> x["label"], x["n_rings"], x["radial_velocity"], "agreement" in x
    ('v_r = 0', 3, 'zero', True)
    """
    scene = make_scene(n_rings, h_factor, radial_velocity, switch)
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
            "gap_over_h": gaps, "agreement": agreement(t, l1, breakup_t),
            "ring0_radius": [r["R"][0] for r in records],
            "cost": {"cpu_s": float(sum(r.get("cpu", 0.0) for r in records)),
                     "wall_s": float(last["wall"]), "steps": int(last["step"]),
                     "end_revolutions": t[-1] / rev}}


def variants_verdict(series):
    """``confirmed`` if some variant follows the exact solution (L1 <= :data:`L1_TOLERANCE`
    at every sample) to its inner-edge break-up or ten revolutions at r1, reached that
    time, and that time is no earlier than ten revolutions / :data:`BREAKUP_FACTOR`
    (:func:`agreement`); else ``not reproduced``.

    Examples
    --------
    >>> from ringtheory.claims.annulus_setup import variants_verdict
    >>> variants_verdict([{"agreement": {"holds": False}}, {"agreement": {"holds": True}}])
    'confirmed'
    >>> variants_verdict([{"agreement": {"holds": False}}])
    'not reproduced'
    """
    return criterion(any(x["agreement"]["holds"] for x in series))


def _variants(config):
    s = setup_settings(config)
    key = ("annulus_setup_variants", str(config.out), config.mode)
    if key not in config.cache:
        config.cache[key] = [variant_series(config, n, *v, s["variant_times"])
                             for n in s["variant_rings"] for v in s["variants"]]
    return config.cache[key]


def _f(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def _first(x, level):
    """A variant's first L1 crossing in revolutions, as text ('<=' when the first sample is
    already above: the crossing is then only bounded)."""
    r = x["first_above"][f"{level:g}"]
    if r is not None and r <= x["revolutions"][0] * (1 + 1e-12):
        return f"<= {r:.2f}"
    return _f(r)


def claim_annulus_setup_variants(config):
    """``annulus_setup_variants``: does any SPH set-up follow the exact solution to the break-up?

    Examples
    --------
    The tiny mode's short run cannot confirm it:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.annulus_setup import claim_annulus_setup_variants
    >>> claim = claim_annulus_setup_variants(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.id, claim.verdict
    ('annulus_setup_variants', 'not reproduced')
    """
    series = _variants(config)
    rev = revolution_r1()
    verdict = variants_verdict(series)
    lines = []
    for x in series:
        a = x["agreement"]
        lines.append(
            f"{x['n_rings']} rings, {x['label']}: L1 > 0.05 from {_first(x, 0.05)} "
            f"rev, > 0.1 from {_first(x, 0.1)} rev; inner-edge break-up "
            + (f"at {x['breakup_revolutions']:.2f} rev" if x["breakup_revolutions"] is not None
               else f"not reached by {x['cost']['end_revolutions']:.2f} rev")
            + ("" if x["first_breakup_ring"] in (None, 0) else
               f" (ring {x['first_breakup_ring']} first passed {BREAKUP_SCATTER:g} dr, at "
               f"{x['first_breakup_revolutions']:.2f} rev)")
            + f"; L1 <= 0.05 held to {_f(None if a['held_until_t'] is None else a['held_until_t'] / rev)}"
            f" rev; largest gap {x['max_gap_over_h']:.2f} h; run stopped at "
            f"{x['cost']['end_revolutions']:.2f} rev ({x['stopped']}), {x['cost']['steps']} "
            f"steps, {x['cost']['cpu_s']:.1f} s CPU")
    held = [(x["agreement"]["held_until_t"] or 0.0, x) for x in series]
    t_best, best = max(held, key=lambda p: p[0])
    longest = (f"Longest agreement: {best['n_rings']} rings, {best['label']}: L1 <= 0.05 at "
               f"every sample to {t_best / rev:.2f} revolutions at r1 (t = {t_best:.3g})"
               if t_best > 0 else "No variant has L1 <= 0.05 even at its first sample")
    value = "; ".join(f"{x['n_rings']} rings, {x['label']}: L1 > 0.05 from "
                      f"{_first(x, 0.05)} rev" for x in series)
    cpu = sum(x["cost"]["cpu_s"] for x in series)
    return Claim(
        id="annulus_setup_variants",
        claim="Some SPH set-up of the annulus follows the Lynden-Bell & Pringle solution "
              "(good agreement) until the inner edge breaks up after ten revolutions at r1: "
              "the initial radial velocity, Monaghan's switch and h as set-up choices",
        paper_value="agreement until the break-up after ten revolutions at r1 (v_r as printed, "
                    "h not stated)",
        toolkit_value=value + ". " + longest,
        verdict=verdict,
        evidence=(f"Mode {config.mode}. Variants of ringtheory.sph.annulus at the paper's "
                  f"number density: radial_velocity = 'pringle' (Pringle's v_r as printed), "
                  f"'zero', 'torque' (each ring's v_r = 2 R^(1/2) <r a_phi> from the SPH's own "
                  f"torque at t = 0), switch=True (Monaghan 1992: viscosity on approaching "
                  f"pairs only), and a fixed h = 1, 1.5, 2, 3 dr. L1 as for fig1 (Lagrangian "
                  f"ring profile against spreading.surface_density at the ring radii), sampled "
                  f"every 0.05 revolutions at r1 to one revolution, then every 0.25; inner-edge "
                  f"break-up: ring 0's rms radial scatter passes {BREAKUP_SCATTER:g} dr. Each "
                  f"run stops when L1 > {L1_STOP:g}, at the inner-edge break-up or at "
                  f"{MAX_REVOLUTIONS:g} "
                  f"revolutions, so a break-up after L1 > {L1_STOP:g} is not measured here "
                  f"(fig1 and inner_edge_onset run longer). Runs: " + "; ".join(lines)
                  + f". {longest}. CPU of all variants: {cpu:.0f} s. Verdict rule: confirmed if "
                  f"some variant keeps L1 <= {L1_TOLERANCE:g} at every sample until its "
                  f"inner-edge break-up or ten revolutions at r1, whichever is first, reached "
                  f"that time, and that time is no earlier than "
                  f"{ANNULUS.breakup_revolutions / BREAKUP_FACTOR:.1f} revolutions (a break-up "
                  f"far before ten revolutions is not the paper's)."),
        data={"series": series, "tolerance_l1": L1_TOLERANCE, "stop_l1": L1_STOP,
              "breakup_scatter_dr": BREAKUP_SCATTER, "breakup_factor": BREAKUP_FACTOR,
              "cpu_s": cpu},
    )


# ---------------------------------------------------------------------------
# the torque and mechanism run
# ---------------------------------------------------------------------------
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
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.annulus_setup import mechanism_run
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


def _breakup_t(records, dr, ring=None):
    """First time a ring (any, or ``ring``) passes :data:`BREAKUP_SCATTER` dr."""
    rings = range(len(records[0]["scatter"])) if ring is None else [ring]
    got = [c for c in (inner_edge_onset(records, dr, BREAKUP_SCATTER, ring=k) for k in rings)
           if c is not None]
    return min(got) if got else None


def horizon_reached(t, horizon_t):
    """True if the samples ``t`` reach ``horizon_t`` (the test of
    :func:`~ringtheory.claims.annulus_analysis.agreement`'s ``reached``).

    Examples
    --------
    >>> from ringtheory.claims.annulus_setup import horizon_reached
    >>> horizon_reached([0.0, 1.0, 2.0], 2.0), horizon_reached([0.0, 1.0], 2.0)
    (True, False)
    """
    t = list(t)
    return bool(t) and t[-1] >= horizon_t * (1 - 1e-9)


def torque_verdict(t, fraction, horizon_t):
    """``confirmed`` if the run reached ``horizon_t`` (:func:`horizon_reached`; the claim's
    horizon is the inner-edge break-up, or ten revolutions at r1 if earlier or if there is
    none: :func:`~ringtheory.claims.annulus_analysis.horizon_time`) and the interior torque
    fraction is within :data:`TORQUE_RTOL` of 1 at every sample up to it; else ``not
    reproduced`` (a run that ends before its horizon cannot confirm: the rest of it is
    unread).  Returns ``(verdict, held_until_t, first_off_t)``.

    Examples
    --------
    >>> from ringtheory.claims.annulus_setup import torque_verdict
    >>> torque_verdict([0.0, 1.0, 2.0], [1.0, 1.01, 0.99], horizon_t=2.0)
    ('confirmed', 2.0, None)
    >>> torque_verdict([0.0, 1.0, 2.0], [1.0, 1.5, 0.99], horizon_t=2.0)    # off at t = 1
    ('not reproduced', 0.0, 1.0)
    >>> torque_verdict([0.0, 1.0], [1.0, 1.0], horizon_t=2.0)              # ended too early
    ('not reproduced', 1.0, None)
    """
    within = [(a, f) for a, f in zip(t, fraction) if a <= horizon_t * (1 + 1e-12)]
    off = [a for a, f in within if not abs(f - 1.0) <= TORQUE_RTOL]
    first = off[0] if off else None
    held = [a for a, _ in within if first is None or a < first]
    return (criterion(horizon_reached(t, horizon_t) and bool(within) and first is None),
            (held[-1] if held else None), first)


def claim_annulus_torque(config):
    """``annulus_torque``: the SPH force carries the continuum viscous torque through the run.

    Examples
    --------
    The tiny mode's short run cannot confirm it:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.annulus_setup import claim_annulus_torque
    >>> claim = claim_annulus_torque(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.id, claim.verdict
    ('annulus_torque', 'not reproduced')
    """
    records, scene = mechanism_run(config)
    rev = revolution_r1()
    dr, n = scene.params["dr"], len(scene.ring_radii)
    t = [r["t"] for r in records]
    frac = [r["torque_fraction"] for r in records]
    breakup = _breakup_t(records, dr, ring=0)             # the inner-edge break-up
    # the break-up, or ten revolutions at r1 if earlier (fig1's horizon); the run must get
    # there, or the rule cannot confirm
    horizon = horizon_time(None if breakup is None else breakup / rev)
    reached = horizon_reached(t, horizon)
    verdict, held, first = torque_verdict(t, frac, horizon)
    med_gap = [float(np.median(r["gap_over_h"])) for r in records]
    max_gap = [float(np.max(r["gap_over_h"])) for r in records]

    def at(tt):
        i = int(np.argmin([abs(a - tt) for a in t]))
        return i

    picks = sorted({at(x * rev) for x in (0.0, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0,
                                          min(horizon, t[-1]) / rev)})
    samples = "; ".join(f"{t[i] / rev:.2f} rev: {frac[i]:.3f} (median gap {med_gap[i]:.2f} h, "
                        f"largest {max_gap[i]:.2f} h)" for i in picks)
    # the coupling against the local gap, every interior ring-sample pooled
    pooled = [(0.5 * (r["gap_over_h"][k - 1] + r["gap_over_h"][k]), r["torque_ratio"][k])
              for r in records if r["t"] <= horizon * (1 + 1e-12) for k in range(1, n - 1)
              if abs(r["torque_continuum"][k]) > 0.2 * max(abs(c) for c in
                                                              r["torque_continuum"][1:-1])]
    bins = ((0.0, 0.8), (0.8, 1.2), (1.2, 1.7), (1.7, 2.3), (2.3, 3.0), (3.0, math.inf))
    curve = []
    for lo, hi in bins:
        vals = [q for g, q in pooled if lo <= g < hi]
        if vals:
            curve.append({"gap_over_h": [lo, None if hi == math.inf else hi],
                          "median_ratio": float(np.median(vals)), "samples": len(vals)})
    curve_txt = ", ".join(
        f"{c['median_ratio']:.2f} at gap {c['gap_over_h'][0]:g}-"
        + ("" if c["gap_over_h"][1] is None else f"{c['gap_over_h'][1]:g}")
        + f" h ({c['samples']} ring-samples)" for c in curve)
    held_txt = ("at no sample" if held is None else
                f"to {held / rev:.2f} rev (t = {held:.3g}; median ring gap then "
                f"{med_gap[t.index(held)]:.2f} h)")
    value = (f"interior torque fraction {frac[0]:.3f} at t = 0; within {TORQUE_RTOL:.0%} of "
             f"the continuum {held_txt}"
             + ("" if first is None else f"; {frac[t.index(first)]:.3f} at {first / rev:.2f} "
                                         f"rev (median gap {med_gap[t.index(first)]:.2f} h)"))
    cpu = float(sum(r.get("cpu", 0.0) for r in records))
    return Claim(
        id="annulus_torque",
        claim="The SPH viscous force reproduces the viscous torque of standard theory in the "
              "spreading annulus (implicit in 'good agreement with the standard viscous "
              "theory' until the inner-edge break-up)",
        paper_value="SPH follows standard viscous theory until the break-up",
        toolkit_value=value,
        verdict=verdict,
        evidence=(f"Mode {config.mode}: {n} rings ({scene.n} particles), h = {MAIN_H:g} dr, "
                  f"Pringle's v_r, sampled every 0.05 revolutions at r1 until ring 0's scatter "
                  f"passes {MECHANISM_STOP_SCATTER:g} dr (ended at {t[-1] / rev:.2f} rev; "
                  f"inner-edge break-up, ring 0's scatter > {BREAKUP_SCATTER:g} dr, at "
                  f"{_f(None if breakup is None else breakup / rev)} rev). Per ring: SPH "
                  f"torque per unit mass = ring mean of r a_phi from the SPH force alone "
                  f"(ringtheory.sph.diagnostics.ring_torques); continuum = (1/(Sigma r)) "
                  f"d/dr(nu Sigma r^3 dOmega/dr) at the ring's mean radius with the exact "
                  f"Sigma (ringtheory.spreading) at that time. Torque fraction = least-squares "
                  f"slope of the SPH ring torques on the continuum ones over the interior rings "
                  f"(the edge rings have neighbours on one side only). Samples: {samples}. "
                  f"Coupling against the local gap (median ratio of interior rings whose "
                  f"continuum torque is > 20 % of the largest, pooled over the samples to the "
                  f"break-up): {curve_txt}. Horizon: {horizon / rev:.2f} rev (the inner-edge "
                  f"break-up, or {ANNULUS.breakup_revolutions:g} revolutions at r1 if earlier "
                  f"or if there is none), "
                  + ("reached" if reached else f"NOT reached (the run ended at "
                                                f"{t[-1] / rev:.2f} rev)")
                  + f". Verdict rule: confirmed if the run reached its horizon and the "
                  f"fraction is within {TORQUE_RTOL:.0%} of 1 at every sample up to it; a run "
                  f"that ends before its horizon cannot confirm. CPU {cpu:.0f} s."),
        data={"n_rings": n, "h_over_dr": MAIN_H, "t": t, "revolutions": [x / rev for x in t],
              "torque_fraction": frac, "median_gap_over_h": med_gap, "max_gap_over_h": max_gap,
              "torque_ratio_by_ring": [r["torque_ratio"] for r in records],
              "gap_over_h_by_ring": [r["gap_over_h"] for r in records],
              "breakup_revolutions": None if breakup is None else breakup / rev,
              "horizon_t": horizon, "reached_horizon": reached, "held_until_t": held,
              "first_off_t": first,
              "tolerance": TORQUE_RTOL, "coupling_curve": curve, "cpu_s": cpu},
    )




def mechanism_verdict(t, e, onset_t, drag_apastron, drag_periastron, gap_apastron,
                      gap_periastron, start_t=0.0):
    """Section 4's mechanism, on ring 0's samples from ``start_t`` to its break-up
    ``onset_t`` (to the end if None).  The claim starts the window when ring 0 is first
    isolated (:data:`ISOLATION_GAP`): the paper places the mechanism on "the innermost
    ring ... somewhat separated from the remaining rings", and before that the
    osculating eccentricity is the initial v_r's (Pringle's v_r starts every particle at
    e = |v_r|/v_K, which is drift, not an epicycle).  The drag and gap arguments are the
    pooled values over the same window.

    ``apastron_near_neighbour``: ring 0's particles near apastron are nearer ring 1 than
    those near periastron (mean gaps).  ``drag_at_apastron``: the mean SPH drag on
    particles near apastron exceeds that near periastron (Lyubarskij et al.'s condition).
    ``grows``: the rms eccentricity of ring 0's particles rises over the window (positive
    least-squares slope of e against t, e at the last sample above e at the first, and the
    fitted rise over the window more than :data:`GROWTH_SIGNIFICANCE` times the rms
    scatter of the samples about the fit: "forced into more eccentric orbits").  Returns
    ``(verdict, tests)``: ``confirmed`` if all three hold, else ``not reproduced``.

    Examples
    --------
    Made-up samples: e rising steadily, more drag and a nearer neighbour at apastron:

    >>> from ringtheory.claims.annulus_setup import mechanism_verdict
    >>> t = [0.0, 1.0, 2.0, 3.0]
    >>> mechanism_verdict(t, [0.01, 0.02, 0.03, 0.04], None, 2.0, 1.0, 0.5, 0.8)[0]
    'confirmed'
    >>> verdict, tests = mechanism_verdict(t, [0.04, 0.03, 0.02, 0.01], None, 2.0, 1.0, 0.5, 0.8)
    >>> verdict, tests["grows"], tests["drag_at_apastron"]
    ('not reproduced', False, True)
    """
    w = [(a, b) for a, b in zip(t, e) if a >= start_t * (1 - 1e-12)
         and (onset_t is None or a <= onset_t * (1 + 1e-12))]
    tests = {"window_samples": len(w)}
    if len(w) >= 3:
        tt, ee = np.array(w).T
        slope, icpt = (float(v) for v in np.polyfit(tt, ee, 1))
        # the rise must stand out of the samples' scatter about the fit (a drift of a few
        # per cent under the breathing's wobble is not "forced into more eccentric orbits")
        scatter = float(np.sqrt(np.mean((ee - (slope * tt + icpt)) ** 2)))
        rise = slope * float(tt[-1] - tt[0])
        tests.update(slope=slope, e_first=float(ee[0]), e_last=float(ee[-1]), rise=rise,
                     scatter=scatter, grows=bool(slope > 0 and ee[-1] > ee[0]
                                                 and rise > GROWTH_SIGNIFICANCE * scatter))
    else:
        tests.update(slope=None, e_first=None, e_last=None, grows=False)
    ratio = (drag_apastron / drag_periastron
             if drag_apastron is not None and drag_periastron else None)
    tests.update(drag_ratio=ratio, drag_at_apastron=bool(ratio is not None and ratio > 1.0))
    tests["apastron_near_neighbour"] = bool(gap_apastron is not None and gap_periastron
                                            is not None and gap_apastron < gap_periastron)
    return criterion(tests["grows"] and tests["drag_at_apastron"]
                     and tests["apastron_near_neighbour"]), tests


def claim_inner_edge_mechanism(config):
    """``inner_edge_mechanism``: the innermost ring's eccentricity grows by drag at apastron.

    Examples
    --------
    The tiny mode's short run cannot confirm it:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.annulus_setup import claim_inner_edge_mechanism
    >>> claim = claim_inner_edge_mechanism(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.id, claim.verdict
    ('inner_edge_mechanism', 'not reproduced')
    """
    records, scene = mechanism_run(config)
    rev = revolution_r1()
    dr = scene.params["dr"]
    t = [r["t"] for r in records]
    onset = _breakup_t(records, dr, ring=0)
    gap01 = [r["gap_over_h"][0] for r in records]
    isolated = first_crossing(t, gap01, ISOLATION_GAP)
    start = isolated if isolated is not None and (onset is None or isolated < onset) else 0.0
    win = [r for r in records if r["t"] >= start * (1 - 1e-12)
           and (onset is None or r["t"] <= onset * (1 + 1e-12))]

    def pooled(name):
        n = sum(r[f"n_{name}"] for r in win)
        return [sum(r[f"{q}_sum_{name}"] for r in win) / n if n else None
                for q in ("drag", "dedt", "gap")] + [n]

    drag_a, dedt_a, gap_a, n_a = pooled("apo")
    drag_p, dedt_p, gap_p, n_p = pooled("peri")
    e = [r["e_rms"] for r in records]
    verdict, tests = mechanism_verdict(t, e, onset, drag_a, drag_p, gap_a, gap_p, start)
    upto = [x for a, x in zip(t, e) if onset is None or a <= onset * (1 + 1e-12)]
    whole = {"e_rms": [upto[0], upto[-1]],
             "slope": float(np.polyfit(t[:len(upto)], upto, 1)[0]) if len(upto) > 1 else None}

    def mean_of(key):
        vals = [r[key] for r in win if r[key] is not None]
        return float(np.mean(vals)) if vals else None

    picks = sorted({int(np.argmin([abs(a - x * rev) for a in t]))
                    for x in (0.0, 0.25, 0.5, 1.0, 1.5, (onset or t[-1]) / rev, t[-1] / rev)})
    trend = "; ".join(f"{t[i] / rev:.2f} rev: e_rms {records[i]['e_rms']:.4f}, m=1 "
                      f"{records[i]['e_coherent']:.2g}, breathing {records[i]['e_breathing']:.4f}, "
                      f"rest {records[i]['e_incoherent']:.2g}, gap(0,1) "
                      f"{records[i]['gap_over_h'][0]:.2f} h" for i in picks)
    late_trend = None
    if len(win) >= 2:
        late_trend = {key: [win[0][key], win[-1][key]] for key in ("e_rms", "e_incoherent")}
        late_trend["revolutions"] = [win[0]["t"] / rev, win[-1]["t"] / rev]
    late_txt = ("" if late_trend is None else
                f"In the rule's window ({late_trend['revolutions'][0]:.2f}-"
                f"{late_trend['revolutions'][1]:.2f} rev) e_rms goes {late_trend['e_rms'][0]:.4f}"
                f" -> {late_trend['e_rms'][1]:.4f} while the non-axisymmetric rest goes "
                f"{late_trend['e_incoherent'][0]:.2g} -> {late_trend['e_incoherent'][1]:.2g}; "
                f"from t = 0 e_rms goes {whole['e_rms'][0]:.4f} -> {whole['e_rms'][1]:.4f}. ")
    value = (f"ring 0 rms eccentricity {_f(tests['e_first'], 4)} -> {_f(tests['e_last'], 4)} "
             f"from its isolation at {_f(start / rev)} rev to its break-up at "
             f"{_f(None if onset is None else onset / rev)} rev (slope "
             f"{_f(tests['slope'], 4)} per unit time); drag near apastron / near periastron "
             f"{_f(tests['drag_ratio'], 2)}; gap to ring 1 near apastron / periastron "
             f"{_f(gap_a)} / {_f(gap_p)} h")
    cpu = float(sum(r.get("cpu", 0.0) for r in records))
    return Claim(
        id="inner_edge_mechanism",
        claim="Section 4 (after Lyubarskij et al. 1994): the innermost ring's particles move on "
              "elliptical orbits with apastron near the neighbouring ring, where the viscous "
              "drag is largest, and are forced into more eccentric orbits",
        paper_value="drag maximum at apastron; eccentricity forced to grow",
        toolkit_value=value,
        verdict=verdict,
        evidence=(f"Mode {config.mode}: the run of annulus_torque ({len(scene.ring_radii)} rings, "
                  f"h = {MAIN_H:g} dr, Pringle's v_r). Ring 0's osculating Kepler orbits "
                  f"(ringtheory.sph.diagnostics.ring_eccentricity): e_rms of the particles; "
                  f"their eccentricity vectors fitted as E + B e^(i phi): E the fixed ellipse "
                  f"(m = 1), B the breathing (m = 0: Pringle's uniform v_r starts every "
                  f"particle at e = |v_r|/v_K); the rest is non-axisymmetric. Samples: {trend}. "
                  f"Gap from ring 0's particles to ring 1's mean radius, particle-samples "
                  f"near apastron / periastron (cos f < -{APSIS_COS:g} / > {APSIS_COS:g}) to "
                  f"the break-up: {_f(gap_a)} h / {_f(gap_p)} h (at the m = 1 ellipse's "
                  f"apastron / "
                  f"periastron phase: {_f(mean_of('gap_at_apastron_phase_h'))} / "
                  f"{_f(mean_of('gap_at_periastron_phase_h'))} h). Ring 0 is more than 2h from "
                  f"ring 1 from {_f(None if isolated is None else isolated / rev)} rev. " + late_txt
                  + f"SPH drag "
                  f"|a_sph| near apastron (cos f < -{APSIS_COS:g}, {n_a} particle-samples) "
                  f"{_f(drag_a, 5)}, near periastron (cos f > {APSIS_COS:g}, {n_p}) "
                  f"{_f(drag_p, 5)}; de/dt from the SPH force there {_f(dedt_a, 5)} / "
                  f"{_f(dedt_p, 5)} (drag, gaps and de/dt pooled over the rule's window). "
                  f"Verdict rule: confirmed if, from ring 0's isolation (gap to ring 1 > "
                  f"{ISOLATION_GAP:g} h, the paper's 'somewhat separated'; t = 0 if it never is "
                  f"before the break-up) to its break-up (scatter > {BREAKUP_SCATTER:g} dr), "
                  f"the particles are nearer "
                  f"ring 1 near apastron than near periastron, the drag near apastron exceeds "
                  f"that near periastron, and e_rms rises (positive fitted slope, a higher "
                  f"last value, and a fitted rise of more than {GROWTH_SIGNIFICANCE:g} times "
                  f"the samples' rms scatter about the fit; here rise "
                  f"{_f(tests.get('rise'), 4)} against scatter {_f(tests.get('scatter'), 4)})."
                  f" CPU: shared with annulus_torque."),
        data={"t": t, "revolutions": [x / rev for x in t], "e_rms": e,
              "e_coherent": [r["e_coherent"] for r in records],
              "e_breathing": [r["e_breathing"] for r in records],
              "e_incoherent": [r["e_incoherent"] for r in records],
              "apastron_phase": [r["apastron_phase"] for r in records],
              "gap01_over_h": gap01,
              "gap_near_apastron_h": gap_a, "gap_near_periastron_h": gap_p,
              "gap_at_apastron_phase_h": [r["gap_at_apastron_phase_h"] for r in records],
              "gap_at_periastron_phase_h": [r["gap_at_periastron_phase_h"] for r in records],
              "onset_revolutions": None if onset is None else onset / rev,
              "isolated_revolutions": None if isolated is None else isolated / rev,
              "window": late_trend, "window_start_t": start, "from_t0": whole,
              "drag_apastron": drag_a, "drag_periastron": drag_p,
              "dedt_apastron": dedt_a, "dedt_periastron": dedt_p, "tests": tests,
              "cpu_s": cpu},
    )
