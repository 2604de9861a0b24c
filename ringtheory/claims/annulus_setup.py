"""The spreading annulus's set-up and the paper's inner-edge mechanism, as ledger claims.

Three claims about section 1 and section 4 of the paper, each reading the runs of the
experiment :mod:`ringtheory.experiments.annulus_setup` (checkpointed SPH runs of
``ringtheory.sph.annulus`` with the Fig. 1 parameters; nothing here runs one):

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

import numpy as np

from ringtheory.claims import Claim
from ringtheory.claims.annulus_analysis import (
    AGREEMENT,
    L1_TOLERANCE,
    agreement,
    thin_disc_sentence,
    thin_disc_validity,
)
from ringtheory.claims.rules import (
    AllOf,
    AnyRun,
    Mutation,
    Window,
    WithinUntil,
    cannot_fail_sentence,
    flag_fields,
)
from ringtheory.criteria import (
    APSIS_COS,
    GROWTH_SIGNIFICANCE,
    ISOLATION_GAP,
    TORQUE_RTOL,
)
from ringtheory.experiments.annulus import (
    BREAKUP_SCATTER,
    MAIN_H,
    ONSET_FACTOR,
    horizon_time,
    revolution_r1,
)
from ringtheory.experiments.annulus_setup import (
    L1_STOP,
    MAX_REVOLUTIONS,
    MECHANISM_STOP_SCATTER,
    breakup_time,
    mechanism_run,
    variant_runs,
)
from ringtheory.paper_setup import ANNULUS
from ringtheory.thresholds import first_crossing

__all__ = [
    "L1_TOLERANCE",
    "MECHANISM_RULE",
    "TORQUE_RTOL",
    "TORQUE_RULE",
    "VARIANTS_RULE",
    "agreement",
    "claim_annulus_setup_variants",
    "claim_annulus_torque",
    "claim_inner_edge_mechanism",
    "horizon_reached",
    "variants_falsification",
    "with_agreement",
    "mechanism_verdict",
    "nonaxisymmetric_eccentricity",
    "torque_verdict",
    "variants_verdict",
]

#: "until the break-up after ten revolutions": an inner-edge break-up ends the agreement
#: window only if it comes no earlier than ten revolutions over this factor (the rule is
#: :func:`~ringtheory.claims.annulus_analysis.agreement`, shared with fig1)
BREAKUP_FACTOR = ONSET_FACTOR

def _made_up_variant():
    """One made-up set-up variant as the paper describes the annulus: L1 0.01 at every
    revolution to 12, the inner-edge break-up at 10.5 revolutions at r1."""
    rev = revolution_r1()
    return {"t": [k * rev for k in range(13)], "l1": [0.01] * 13, "breakup_t": 10.5 * rev}


def _each_variant(name, one):
    return Mutation(name, lambda runs: ([one(x) for x in runs],))


def _breakup_times(f):
    return _each_variant(f"break-up x {f:g}", lambda x: dict(
        x, breakup_t=None if x["breakup_t"] is None else f * x["breakup_t"]))


#: ``annulus_setup_variants``'s rule: some variant meets the agreement rule of fig1;
#: mutations (of the variants' runs, :func:`with_agreement`): the profile 0.05 further off
#: the solution, the break-up at half the time, 30 % later or earlier
VARIANTS_RULE = AnyRun(
    "variant", AGREEMENT,
    why=("the claim asks whether any set-up does: each variant is one choice of what the "
         "paper leaves open (h, Monaghan's switch) or of the initial v_r (Pringle's as "
         "printed, zero, the SPH torque's), and the evidence names the variant that meets "
         "it, so a confirmation resting on a v_r other than the printed one is seen as such"),
    mutate=(_each_variant("L1 + 0.05 (the profile further off the solution)",
                          lambda x: dict(x, l1=[None if v is None else v + 0.05
                                                for v in x["l1"]])),
            _breakup_times(0.5), _breakup_times(1.3), _breakup_times(0.7)),
    made_up=([_made_up_variant()],))

#: ``annulus_torque``'s rule, on the horizon of fig1 (the inner-edge break-up, or ten
#: revolutions at r1 if earlier or if there is none), which the run must reach
TORQUE_RULE = WithinUntil(
    "the interior torque fraction", TORQUE_RTOL, target=1.0, percent=True,
    until=(f"its horizon (the inner-edge break-up, or {ANNULUS.breakup_revolutions:g} "
           "revolutions at r1 if earlier or if there is none; a run that ends before it "
           "cannot confirm)"),
    # the SPH torque (proportional to its viscosity) 20 % lower or 25 % higher: the SPH
    # force would then not carry the continuum torque; the arguments of torque_verdict
    mutate=tuple(Mutation(f"SPH torque x {f:g}",
                          lambda t, fraction, horizon_t, f=f: (t, [f * x for x in fraction],
                                                               horizon_t))
                 for f in (0.8, 1.25)),
    made_up=([0.0, 1.0, 2.0], [1.0, 1.0, 1.0], 2.0))

def with_agreement(runs):
    """The set-up variants' runs (:func:`ringtheory.experiments.annulus_setup.variant_runs`),
    each with the agreement rule's answer (:func:`agreement`) in place of its raw
    inner-edge break-up time ``breakup_t``.

    Examples
    --------
    >>> from ringtheory.claims.annulus_setup import _made_up_variant, with_agreement
    >>> [x["agreement"]["holds"] for x in with_agreement([_made_up_variant()])]
    [True]
    """
    out = []
    for x in runs:
        row = {}
        for k, v in x.items():
            if k == "breakup_t":
                row["agreement"] = agreement(x["t"], x["l1"], v)
            else:
                row[k] = v
        out.append(row)
    return out


def variants_falsification(runs):
    """:meth:`~ringtheory.claims.rules.Rule.falsification` of :data:`VARIANTS_RULE` on the
    raw variant runs (the mutations change their L1 and break-up times).

    Examples
    --------
    >>> from ringtheory.claims.annulus_setup import _made_up_variant, variants_falsification
    >>> variants_falsification([_made_up_variant()])["falsifiable"]
    True
    """
    return VARIANTS_RULE.falsification(runs, verdict=lambda xs: variants_verdict(
        with_agreement(xs)))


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
    return VARIANTS_RULE([x["agreement"]["holds"] for x in series])


def _variants(config):
    """The set-up variants' runs and :func:`with_agreement` of them."""
    raw = variant_runs(config)
    return raw, with_agreement(raw)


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
    raw, series = _variants(config)
    rev = revolution_r1()
    verdict = variants_verdict(series)
    falsified = variants_falsification(raw)
    thin = thin_disc_validity()
    names = [f"{x['n_rings']} rings, {x['label']}" for x in series]
    meets = [x["agreement"]["holds"] for x in series]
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
                  + f". {longest}. CPU of all variants: {cpu:.0f} s. "
                  + VARIANTS_RULE.evidence(names, meets) + " " + VARIANTS_RULE.sentence()
                  + " " + thin_disc_sentence(thin) + cannot_fail_sentence(falsified)
                  + "Mutations: " + falsified["mutation"] + "."),
        **flag_fields(falsified),
        data={"series": series, "tolerance_l1": L1_TOLERANCE, "stop_l1": L1_STOP,
              "thin_disc": thin, "falsification": falsified,
              "runs_meeting_rule": VARIANTS_RULE.passing(names, meets),
              "breakup_scatter_dr": BREAKUP_SCATTER, "breakup_factor": BREAKUP_FACTOR,
              "cpu_s": cpu},
    )


def horizon_reached(t, horizon_t):
    """True if the samples ``t`` reach ``horizon_t`` (the test of
    :func:`~ringtheory.claims.annulus_analysis.agreement`'s ``reached``).

    Examples
    --------
    >>> from ringtheory.claims.annulus_setup import horizon_reached
    >>> horizon_reached([0.0, 1.0, 2.0], 2.0), horizon_reached([0.0, 1.0], 2.0)
    (True, False)
    """
    return Window(horizon_t).reached(t)


def torque_verdict(t, fraction, horizon_t):
    """``confirmed`` if the run reached ``horizon_t`` (:func:`horizon_reached`; the claim's
    horizon is the inner-edge break-up, or ten revolutions at r1 if earlier or if there is
    none: :func:`~ringtheory.experiments.annulus.horizon_time`) and the interior torque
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
    a = TORQUE_RULE.assess(t, fraction, Window(horizon_t))
    return TORQUE_RULE(a), a["held_until_t"], a["first_off_t"]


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
    breakup = breakup_time(records, dr, ring=0)             # the inner-edge break-up
    # the break-up, or ten revolutions at r1 if earlier (fig1's horizon); the run must get
    # there, or the rule cannot confirm
    horizon = horizon_time(None if breakup is None else breakup / rev)
    reached = horizon_reached(t, horizon)
    verdict, held, first = torque_verdict(t, frac, horizon)
    falsified = TORQUE_RULE.falsification(t, frac, horizon,
                                          verdict=lambda *a: torque_verdict(*a)[0])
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
                  + ". " + TORQUE_RULE.sentence() + cannot_fail_sentence(falsified)
                  + " Mutations: " + falsified["mutation"] + f". CPU {cpu:.0f} s."),
        **flag_fields(falsified),
        data={"n_rings": n, "h_over_dr": MAIN_H, "t": t, "revolutions": [x / rev for x in t],
              "falsification": falsified,
              "torque_fraction": frac, "median_gap_over_h": med_gap, "max_gap_over_h": max_gap,
              "torque_ratio_by_ring": [r["torque_ratio"] for r in records],
              "gap_over_h_by_ring": [r["gap_over_h"] for r in records],
              "breakup_revolutions": None if breakup is None else breakup / rev,
              "horizon_t": horizon, "reached_horizon": reached, "held_until_t": held,
              "first_off_t": first,
              "tolerance": TORQUE_RTOL, "coupling_curve": curve, "cpu_s": cpu},
    )




#: ``inner_edge_mechanism``'s rule: the three tests of :func:`mechanism_verdict`, on ring 0's
#: samples from its isolation to its break-up
MECHANISM_RULE = AllOf(
    (("apastron_near_neighbour", "the particles are nearer ring 1 near apastron than near "
      "periastron"),
     ("drag_at_apastron", "the drag near apastron exceeds that near periastron"),
     ("grows", "the non-axisymmetric eccentricity e_na (the rms of the particles' "
      "eccentricity vectors less the m = 0 breathing that Pringle's v_r sets up) rises "
      "(positive fitted slope, a higher last value, and a fitted rise of "
      f"more than {GROWTH_SIGNIFICANCE:g} times the samples' rms scatter about the fit)")),
    preamble=(f"from ring 0's isolation (gap to ring 1 > {ISOLATION_GAP:g} h, the paper's "
              "'somewhat separated'; t = 0 if it never is before the break-up) to its "
              f"break-up (scatter > {BREAKUP_SCATTER:g} dr),"),
    # the arguments of mechanism_verdict: t, e, onset_t, drag_apastron, drag_periastron,
    # gap_apastron, gap_periastron, start_t
    mutate=(Mutation("the same drag at apastron as at periastron",
                     lambda t, e, o, da, dp, ga, gp, s: (t, e, o, dp, dp, ga, gp, s)),
            Mutation("e_na constant (the non-axisymmetric eccentricity not forced to grow)",
                     lambda t, e, o, da, dp, ga, gp, s: (t, [e[0]] * len(e) if e else e, o, da,
                                                         dp, ga, gp, s)),
            Mutation("apastron and periastron gaps exchanged",
                     lambda t, e, o, da, dp, ga, gp, s: (t, e, o, da, dp, gp, ga, s))),
    made_up=([0.0, 1.0, 2.0, 3.0], [0.01, 0.02, 0.03, 0.04], None, 2.0, 1.0, 0.5, 0.8, 0.0))


def mechanism_verdict(t, e, onset_t, drag_apastron, drag_periastron, gap_apastron,
                      gap_periastron, start_t=0.0):
    """Section 4's mechanism, on ring 0's samples from ``start_t`` to its break-up
    ``onset_t`` (to the end if None).  The claim starts the window when ring 0 is first
    isolated (:data:`ISOLATION_GAP`): the paper places the mechanism on "the innermost
    ring ... somewhat separated from the remaining rings", and before that the
    osculating eccentricity is the initial v_r's (Pringle's v_r starts every particle at
    e = |v_r|/v_K, which is drift, not an epicycle).  The drag and gap arguments are the
    pooled values over the same window.  ``e`` is the eccentricity the rule reads: the
    claim passes the non-axisymmetric part (:func:`nonaxisymmetric_eccentricity`).

    ``apastron_near_neighbour``: ring 0's particles near apastron are nearer ring 1 than
    those near periastron (mean gaps).  ``drag_at_apastron``: the mean SPH drag on
    particles near apastron exceeds that near periastron (Lyubarskij et al.'s condition).
    ``grows``: the eccentricity ``e`` of ring 0's particles rises over the window (positive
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
    return MECHANISM_RULE(tests), tests


def nonaxisymmetric_eccentricity(record):
    """The m >= 1 part of ring 0's eccentricity: ``sqrt(e_coherent^2 + e_incoherent^2)``.

    The particles' eccentricity vectors are fitted as ``E + B e^{i phi}``
    (:func:`ringtheory.sph.diagnostics.ring_eccentricity`); without the breathing
    ``B e^{i phi}`` (m = 0, every particle at one epicyclic phase, as Pringle's uniform v_r
    starts them) what remains is ``E`` plus the residual, orthogonal to the constant ``E``
    in the least-squares fit, so its rms is exactly this.

    Examples
    --------
    >>> from ringtheory.claims.annulus_setup import nonaxisymmetric_eccentricity
    >>> nonaxisymmetric_eccentricity({"e_coherent": 3e-4, "e_incoherent": 4e-4,
    ...                               "e_breathing": 0.05})
    0.0005
    """
    return float(math.hypot(record["e_coherent"], record["e_incoherent"]))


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
    onset = breakup_time(records, dr, ring=0)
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
    e_all = [r["e_rms"] for r in records]
    e = [nonaxisymmetric_eccentricity(r) for r in records]       # what the rule reads
    verdict, tests = mechanism_verdict(t, e, onset, drag_a, drag_p, gap_a, gap_p, start)
    falsified = MECHANISM_RULE.falsification(t, e, onset, drag_a, drag_p, gap_a, gap_p, start,
                                             verdict=lambda *a: mechanism_verdict(*a)[0])
    old_tests = mechanism_verdict(t, e_all, onset, drag_a, drag_p, gap_a, gap_p, start)[1]
    upto = [x for a, x in zip(t, e_all) if onset is None or a <= onset * (1 + 1e-12)]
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
        late_trend = {key: [win[0][key], win[-1][key]]
                      for key in ("e_rms", "e_incoherent", "e_coherent")}
        late_trend["e_na"] = [nonaxisymmetric_eccentricity(win[0]),
                              nonaxisymmetric_eccentricity(win[-1])]
        late_trend["revolutions"] = [win[0]["t"] / rev, win[-1]["t"] / rev]
    late_txt = ("" if late_trend is None else
                f"In the rule's window ({late_trend['revolutions'][0]:.2f}-"
                f"{late_trend['revolutions'][1]:.2f} rev) the non-axisymmetric e_na (what the "
                f"rule reads) goes {late_trend['e_na'][0]:.3g} -> {late_trend['e_na'][1]:.3g} "
                f"({late_trend['e_na'][1] / late_trend['e_na'][0]:.3g} x), the residual "
                f"beyond m = 1 {late_trend['e_incoherent'][0]:.2g} -> "
                f"{late_trend['e_incoherent'][1]:.2g} and the m = 1 ellipse "
                f"{late_trend['e_coherent'][0]:.2g} -> {late_trend['e_coherent'][1]:.2g} (so "
                f"the rise is in the m >= 2 modes that break the ring up), while e_rms, "
                f"dominated by the m = 0 "
                f"breathing, goes {late_trend['e_rms'][0]:.4f} -> {late_trend['e_rms'][1]:.4f} "
                f"(read instead of e_na it would give grows = {old_tests['grows']}); from "
                f"t = 0 e_rms goes {whole['e_rms'][0]:.4f} -> {whole['e_rms'][1]:.4f}. ")
    def _g(x):
        return "-" if x is None else f"{x:.3g}"

    value = (f"ring 0 non-axisymmetric eccentricity {_g(tests['e_first'])} -> "
             f"{_g(tests['e_last'])} "
             f"from its isolation at {_f(start / rev)} rev to its break-up at "
             f"{_f(None if onset is None else onset / rev)} rev (slope "
             f"{_g(tests['slope'])} per unit time); drag near apastron / near periastron "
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
                  + MECHANISM_RULE.sentence()[:-1] + f" (here rise {_g(tests.get('rise'))} "
                  f"against scatter {_g(tests.get('scatter'))})."
                  + cannot_fail_sentence(falsified) + " Mutations: " + falsified["mutation"]
                  + ". CPU: shared with annulus_torque."),
        **flag_fields(falsified),
        data={"t": t, "revolutions": [x / rev for x in t], "e_rms": e_all,
              "e_nonaxisymmetric": e, "tests_on_e_rms": old_tests,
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
              "cpu_s": cpu, "falsification": falsified},
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("annulus_torque", claim_annulus_torque),
          ("annulus_setup_variants", claim_annulus_setup_variants),
          ("inner_edge_mechanism", claim_inner_edge_mechanism))
