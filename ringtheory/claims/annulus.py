"""The spreading annulus of section 1 as ledger claims: Fig. 1, nu = alpha h c / 8, the inner edge.

The runs and their analysis are the experiment :mod:`ringtheory.experiments.annulus`
(nothing here runs one), the per-run agreement rule :mod:`ringtheory.claims.annulus_analysis`,
the figures :mod:`ringtheory.claims.annulus_plots`; this module states each claim, its
verdict rule (:func:`fig1_verdict`, :func:`nu_verdict`, :func:`inner_edge_verdict`) and
the evidence.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ringtheory.checks.rules import CONFIRMED, NOT_REPRODUCED
from ringtheory.claims import Claim
from ringtheory.claims.annulus_analysis import (
    AGREEMENT,
    L1_TOLERANCE,
    agreement,
    thin_disc_sentence,
    thin_disc_validity,
)
from ringtheory.claims.annulus_plots import (
    plot_breakup_snapshot,
    plot_fig1,
    plot_inner_edge,
    plot_l1_all,
    plot_resolution,
)
from ringtheory.claims.rules import (
    AnyRun,
    Mutation,
    RatioWithin,
    Rule,
    cannot_fail_sentence,
    flag_fields,
)
from ringtheory.criteria import INNER_EDGE_THRESHOLDS, NU_RTOL
from ringtheory.experiments.annulus import (
    BREAKUP_SCATTER,
    MAIN_H,
    ONSET_FACTOR,
    ONSET_THRESHOLDS,
    annulus_particles,
    annulus_series,
    annulus_settings,
    breakup_pattern,
    departure_scaling,
    fig_results,
    fit_effective_nu,
    inner_edge_onset,
    lagrangian_profile,
    onset_window,
    remedy1_cost,
    revolution_r1,
    ring_profile,
    series_data,
    smoothed_exact_profile,
)
from ringtheory.experiments.viscosity import nu_evidence
from ringtheory.paper_setup import ANNULUS

__all__ = [
    "BREAKUP_SCATTER",
    "FIG1_RULE",
    "INNER_EDGE_RULE",
    "InnerEdgeFirst",
    "NU_RULE",
    "NuMeasured",
    "annulus_particles",
    "annulus_settings",
    "breakup_pattern",
    "claim_fig1",
    "claim_inner_edge_onset",
    "claim_nu",
    "departure_scaling",
    "follows_to_inner_edge_breakup",
    "fig1_assessment",
    "fig1_verdict",
    "fit_effective_nu",
    "inner_edge_assessment",
    "inner_edge_onset",
    "inner_edge_verdict",
    "lagrangian_profile",
    "near_ten_revolutions",
    "nu_verdict",
    "onset_window",
    "remedy1_cost",
    "ring_profile",
    "smoothed_exact_profile",
]

#: "good agreement" (:data:`ringtheory.criteria.L1_TOLERANCE`)
FIG1_L1 = L1_TOLERANCE

#: why one run of the series stands for the paper's statement (``fig1``, ``inner_edge_onset``)
ANY_RUN_WHY = ("the runs differ only in what the paper does not state (h, and whether it is "
               "fixed or adaptive) and in the ring number where the mode reduces it; the "
               "paper's own run is one such choice, so a run that meets the statement is the "
               "paper's method in one reading of its unstated set-up (the evidence names it)")



def _scale_onsets(x, f):
    """Run ``x`` with every ring's threshold crossing (revolutions) and its inner-edge
    break-up times ``f``: the break-up ``f`` times as late."""
    onsets = {k: [None if v is None else f * v for v in vals]
              for k, vals in x.get("onsets", {}).items()}
    b = x.get("breakup_revolutions")
    return dict(x, onsets=onsets, breakup_revolutions=None if b is None else f * b)


def _series_mutation(name, one):
    """A :class:`Mutation` of a list of runs that changes each run (not a skipped one)."""
    return Mutation(name, lambda series: ([x if x.get("skipped") else one(x) for x in series],))


def _made_up_runs():
    """One made-up run of the annulus as the paper describes it: L1 0.01 at every
    revolution to 12, ring 0 breaking up first at 10.5 revolutions at r1."""
    rev = revolution_r1()
    return [{"n_rings": 21, "smoothing": "fixed", "h_over_dr": 1.5,
             "t": [k * rev for k in range(13)], "revolutions": [float(k) for k in range(13)],
             "l1": [0.01] * 13, "breakup_revolutions": 10.5, "breakup_rings": [0],
             "onsets": {"0.1": [10.5, 11.0, 12.0], "0.3": [11.0, 11.5, None]}}]


def _later(f):
    return _series_mutation(f"break-up x {f:g}", lambda x: _scale_onsets(x, f))


#: the mutations of the break-up time: half as late flips the rules, 30 % either way is
#: inside their factor-1.5 window
BREAKUP_MUTATIONS = (_later(0.5), _later(1.3), _later(0.7))

#: ``fig1``'s rule: some run follows the exact solution until its break-up after ten
#: revolutions (:data:`~ringtheory.claims.annulus_analysis.AGREEMENT` on each run,
#: :func:`fig1_assessment`); mutations: the profile 0.05 further off the solution (L1 +
#: 0.05 at every sample), the break-up at half the time or 30 % later or earlier
FIG1_RULE = AnyRun(
    "run", AGREEMENT, why=ANY_RUN_WHY,
    mutate=(_series_mutation("L1 + 0.05 (the profile further off the solution)",
                             lambda x: dict(x, l1=[None if v is None else v + 0.05
                                                   for v in x["l1"]])),) + BREAKUP_MUTATIONS,
    made_up=(_made_up_runs(),))


@dataclass(frozen=True)
class InnerEdgeFirst(Rule):
    """The ``inner_edge_onset`` rule on one run: at every threshold of ``thresholds`` (dr)
    the innermost ring crosses first and within a factor ``factor`` of ``revolutions``.

    Examples
    --------
    >>> from ringtheory.claims.annulus import InnerEdgeFirst
    >>> rule = InnerEdgeFirst((0.1, 0.3), revolutions=10.0, factor=1.5)
    >>> run = {"onsets": {"0.1": [9.0, 10.0], "0.3": [10.0, 11.0]}}
    >>> rule.holds(run), rule.holds({"onsets": {"0.1": [9.0, 8.0], "0.3": [10.0, 11.0]}})
    (True, False)
    >>> rule.statement()[:62]
    'at 0.1 and 0.3 dr the innermost ring crosses first and within '
    """

    thresholds: tuple
    revolutions: float
    factor: float

    @property
    def window(self):
        return (self.revolutions / self.factor, self.revolutions * self.factor)

    def describe(self):
        return f"confirmed if {self.statement()}, else not reproduced"

    def statement(self):
        """The test on one run, in words (what :class:`~ringtheory.claims.rules.AnyRun`
        quotes)."""
        low, high = self.window
        return ("at " + " and ".join(f"{t:g}" for t in self.thresholds)
                + f" dr the innermost ring crosses first and within a factor {self.factor:g} "
                f"of {self.revolutions:g} revolutions ({low:.1f}-{high:.0f} rev: the paper gives "
                "one figure and no threshold; two thresholds so that a single crossing does not "
                "decide; a run that ends without a break-up cannot meet it)")

    def holds(self, series):
        if series.get("skipped"):
            return False
        low, high = self.window
        for thr in self.thresholds:
            crossing = series["onsets"][f"{thr:g}"]
            r0 = crossing[0]
            others = [x for x in crossing[1:] if x is not None]
            if r0 is None or not all(r0 <= x * (1 + 1e-12) for x in others):
                return False
            if not low <= r0 <= high:
                return False
        return True

    def __call__(self, series):
        return self.holds(series)


def _ring1_first(x):
    """Run ``x`` with ring 1 crossing each threshold 10 % before ring 0 does: the break-up
    starts one ring in, not at the inner edge."""
    onsets = {}
    for k, vals in x["onsets"].items():
        vals = list(vals)
        if len(vals) > 1 and vals[0] is not None:
            vals[1] = 0.9 * vals[0]
        onsets[k] = vals
    return dict(x, onsets=onsets)


#: ``inner_edge_onset``'s rule: some run breaks up at the inner edge near ten revolutions;
#: mutations: ring 1 breaking up first, the break-up at half the time or 30 % later or
#: earlier
INNER_EDGE_RULE = AnyRun(
    "run", InnerEdgeFirst(INNER_EDGE_THRESHOLDS, ANNULUS.breakup_revolutions, ONSET_FACTOR),
    why=ANY_RUN_WHY,
    mutate=(_series_mutation("ring 1 breaks up 10 % before ring 0", _ring1_first),)
    + BREAKUP_MUTATIONS,
    made_up=(_made_up_runs(),))

@dataclass(frozen=True)
class NuMeasured(Rule):
    """``nu_alpha_h_c_over_8``'s rule: every measurement of nu agrees with alpha h c / 8.

    Reads ``{name: ratio}`` (measured nu over the printed ``alpha h c / 8``, one entry per
    name of ``measurements``): ``confirmed`` if every ratio is measured (finite, > 0) and
    within ``rtol`` of 1; ``not reproduced`` otherwise -- a ratio further off means the
    SPH force has another viscosity than the printed law (no correction is offered: the
    law is the claim), and a missing one means it was not tested.

    Examples
    --------
    >>> from ringtheory.claims.annulus import NuMeasured
    >>> rule = NuMeasured(0.05)
    >>> rule({"patch": 0.977, "decay": 0.977, "torque": 1.02})
    'confirmed'
    >>> rule({"patch": 0.78, "decay": 0.78, "torque": 0.82}), rule({"patch": 1.0})
    ('not reproduced', 'not reproduced')
    """

    rtol: float
    measurements: tuple = (
        ("patch", "the periodic patch's shear-wave force at t = 0 (the annulus's lattice and "
                  "h/dr, k -> 0)"),
        ("decay", "the shear wave's decay in time on that patch"),
        ("torque", "the SPH viscous torque on the annulus's interior rings at t = 0"))

    def describe(self):
        names = "; ".join(f"{n} ({w})" for n, w in self.measurements)
        return (f"{CONFIRMED} if nu / (alpha h c / 8) is measured (finite, > 0) and within "
                f"{self.rtol:g} of 1 by each of: {names}; {NOT_REPRODUCED} if any ratio is "
                f"further off (the SPH force would have another viscosity than the printed "
                f"law) or was not measured")

    def __call__(self, ratios):
        ratios = ratios or {}
        ok = all(RatioWithin.measured(ratios.get(n)) and abs(float(ratios[n]) - 1.0)
                 <= self.rtol for n, _ in self.measurements)
        return CONFIRMED if ok else NOT_REPRODUCED

    def mutations(self):
        """The SPH viscosity x 0.8 and x 1.25: every measured ratio scales with it (each
        measurement is linear in the force's coefficient alpha c h)."""
        def scaled(f):
            return Mutation(f"SPH nu x {f:g}", lambda r: (
                {k: (None if v is None else f * float(v)) for k, v in (r or {}).items()},))
        return (scaled(0.8), scaled(1.25))

    def reference(self):
        """Made-up ratios at the printed law."""
        return ({n: 1.0 for n, _ in self.measurements},)


#: ``nu_alpha_h_c_over_8``'s rule
NU_RULE = NuMeasured(NU_RTOL)


def fig1_assessment(series):
    """The ``fig1`` rule on one run of ``data["series"]``: :func:`agreement` of its
    ``t`` and ``l1`` with the inner-edge break-up (ring 0's, ``breakup_revolutions``) and
    its ``paused`` flag.  The run holds if it reached its horizon (that break-up, or ten
    revolutions at r1 if earlier), the horizon is no earlier than the onset window's
    lower end (a run that breaks up after 0.2 revolutions has not followed the solution
    "until the break-up after ten revolutions", however well it agreed until then), and
    L1 <= :data:`FIG1_L1` at every sampled time up to it.

    Examples
    --------
    Two made-up runs sampled every revolution: one as the paper prints it, one departing
    after 3 revolutions and breaking up early, not at the inner edge:

    >>> from ringtheory.experiments.annulus import revolution_r1
    >>> rev = revolution_r1()
    >>> good = {"n_rings": 21, "smoothing": "fixed", "h_over_dr": 1.5,
    ...         "t": [k * rev for k in range(13)], "l1": [0.01] * 13, "breakup_revolutions": 10.5,
    ...         "onsets": {"0.1": [10.5, 11.0, 12.0], "0.3": [11.0, 11.5, None]}}
    >>> bad = dict(good, h_over_dr=1.0, l1=[0.01] * 3 + [0.3] * 10, breakup_revolutions=3.0,
    ...            onsets={"0.1": [3.0, 2.0, 4.0], "0.3": [4.0, 3.0, None]})
    >>> from ringtheory.claims.annulus import fig1_assessment
    >>> fig1_assessment(good)["holds"], fig1_assessment(bad)["holds"]
    (True, False)
    """
    b = series["breakup_revolutions"]
    gm = series.get("gm", 1.0)
    return agreement(series["t"], series["l1"], None if b is None else b * revolution_r1(gm),
                     FIG1_L1, paused=bool(series.get("paused")), gm=gm)


def fig1_verdict(series):
    """``confirmed`` if some run of ``series`` (``data["series"]``) stays within L1 <=
    :data:`FIG1_L1` of the exact solution at every sampled time until its break-up (or ten
    revolutions at r1, if that comes first), reached that time, and that time is no earlier
    than :func:`onset_window`'s lower end; else ``not reproduced`` (:func:`fig1_assessment`).

    Runs the scene builder could not make (``skipped``) count as not holding.

    Returns
    -------
    (str, list of dict)
        The verdict and :func:`fig1_assessment` of every run (None for a skipped one).

    Examples
    --------
    Two made-up runs sampled every revolution: one as the paper prints it, one departing
    after 3 revolutions and breaking up early, not at the inner edge:

    >>> from ringtheory.experiments.annulus import revolution_r1
    >>> rev = revolution_r1()
    >>> good = {"n_rings": 21, "smoothing": "fixed", "h_over_dr": 1.5,
    ...         "t": [k * rev for k in range(13)], "l1": [0.01] * 13, "breakup_revolutions": 10.5,
    ...         "onsets": {"0.1": [10.5, 11.0, 12.0], "0.3": [11.0, 11.5, None]}}
    >>> bad = dict(good, h_over_dr=1.0, l1=[0.01] * 3 + [0.3] * 10, breakup_revolutions=3.0,
    ...            onsets={"0.1": [3.0, 2.0, 4.0], "0.3": [4.0, 3.0, None]})
    >>> from ringtheory.claims.annulus import fig1_verdict
    >>> verdict, assessments = fig1_verdict([good, bad])
    >>> verdict, [a["holds"] for a in assessments]
    ('confirmed', [True, False])
    >>> fig1_verdict([bad])[0]
    'not reproduced'
    """
    checks = [None if x.get("skipped") else fig1_assessment(x) for x in series]
    return FIG1_RULE([c is not None and c["holds"] for c in checks]), checks


def nu_verdict(ratios):
    """The verdict of the measured ``{name: nu / (alpha h c / 8)}``: :data:`NU_RULE`.

    Examples
    --------
    >>> from ringtheory.claims.annulus import nu_verdict
    >>> nu_verdict({"patch": 0.98, "decay": 0.98, "torque": 1.02})
    'confirmed'
    >>> nu_verdict({"patch": 0.98, "decay": 0.98, "torque": 1.3}), nu_verdict(None)
    ('not reproduced', 'not reproduced')
    """
    return NU_RULE(ratios)


def near_ten_revolutions(onset):
    """True if ``onset`` (revolutions at r1; None: no break-up) lies in :func:`onset_window`.

    Examples
    --------
    >>> from ringtheory.claims.annulus import near_ten_revolutions
    >>> near_ten_revolutions(9.0), near_ten_revolutions(3.0), near_ten_revolutions(None)
    (True, False, False)
    """
    low, high = onset_window()
    return onset is not None and low <= onset <= high


def inner_edge_assessment(series, threshold):
    """Whether one run breaks up at the inner edge near ten revolutions, at ``threshold`` dr.

    Reads ``series["onsets"][f"{threshold:g}"]`` (each ring's crossing in revolutions at
    r1, None if never).  Returns ``(inner_first, near_ten, onset)``: ring 0 crosses no
    later than any other ring; its crossing lies within a factor :data:`ONSET_FACTOR` of the
    paper's ten revolutions; ring 0's crossing.

    Examples
    --------
    Two made-up runs sampled every revolution: one as the paper prints it, one departing
    after 3 revolutions and breaking up early, not at the inner edge:

    >>> from ringtheory.experiments.annulus import revolution_r1
    >>> rev = revolution_r1()
    >>> good = {"n_rings": 21, "smoothing": "fixed", "h_over_dr": 1.5,
    ...         "t": [k * rev for k in range(13)], "l1": [0.01] * 13, "breakup_revolutions": 10.5,
    ...         "onsets": {"0.1": [10.5, 11.0, 12.0], "0.3": [11.0, 11.5, None]}}
    >>> bad = dict(good, h_over_dr=1.0, l1=[0.01] * 3 + [0.3] * 10, breakup_revolutions=3.0,
    ...            onsets={"0.1": [3.0, 2.0, 4.0], "0.3": [4.0, 3.0, None]})
    >>> from ringtheory.claims.annulus import inner_edge_assessment
    >>> inner_edge_assessment(good, 0.1), inner_edge_assessment(bad, 0.1)
    ((True, True, 10.5), (False, False, 3.0))
    """
    crossing = series["onsets"][f"{threshold:g}"]
    r0 = crossing[0]
    others = [x for x in crossing[1:] if x is not None]
    inner_first = r0 is not None and all(r0 <= x * (1 + 1e-12) for x in others)
    return inner_first, near_ten_revolutions(r0), r0


def inner_edge_undecided(series):
    """True when a run paused by the run budget (``series["paused"]``) could still meet the
    ``inner_edge_onset`` rule with the rest of its run.

    At a threshold, the rule is settled once ring 0 has crossed (a ring crossing after
    the pause crosses after it), or once another ring has crossed first, or once the
    pause lies beyond :func:`onset_window`; the run is undecided when no threshold is
    settled against it and some threshold is not settled at all.
    """
    if series.get("skipped") or not series.get("paused"):
        return False
    cut = series["revolutions"][-1] if series["revolutions"] else 0.0
    high = onset_window()[1]
    open_ = False
    for thr in INNER_EDGE_THRESHOLDS:
        inner_first, near, r0 = inner_edge_assessment(series, thr)
        if r0 is not None:
            if not (inner_first and near):
                return False
            continue
        others = series["onsets"][f"{thr:g}"][1:]
        if any(x is not None for x in others) or cut > high:
            return False
        open_ = True
    return open_


def inner_edge_holds(series):
    """The ``inner_edge_onset`` rule on one run: at every threshold of
    :data:`INNER_EDGE_THRESHOLDS` its innermost ring crosses first and within a factor
    :data:`ONSET_FACTOR` of the paper's ten revolutions (False for a skipped run)."""
    return INNER_EDGE_RULE.per_run.holds(series)


def inner_edge_verdict(series):
    """``confirmed`` if :func:`inner_edge_holds` for some run of ``series``
    (``data["series"]``); else ``not reproduced``.

    Examples
    --------
    Two made-up runs sampled every revolution: one as the paper prints it, one departing
    after 3 revolutions and breaking up early, not at the inner edge:

    >>> from ringtheory.experiments.annulus import revolution_r1
    >>> rev = revolution_r1()
    >>> good = {"n_rings": 21, "smoothing": "fixed", "h_over_dr": 1.5,
    ...         "t": [k * rev for k in range(13)], "l1": [0.01] * 13, "breakup_revolutions": 10.5,
    ...         "onsets": {"0.1": [10.5, 11.0, 12.0], "0.3": [11.0, 11.5, None]}}
    >>> bad = dict(good, h_over_dr=1.0, l1=[0.01] * 3 + [0.3] * 10, breakup_revolutions=3.0,
    ...            onsets={"0.1": [3.0, 2.0, 4.0], "0.3": [4.0, 3.0, None]})
    >>> from ringtheory.claims.annulus import inner_edge_verdict
    >>> inner_edge_verdict([good, bad]), inner_edge_verdict([bad])
    ('confirmed', 'not reproduced')
    """
    return INNER_EDGE_RULE([inner_edge_holds(x) for x in series])


def _name(x):
    h = "adaptive h" if x["smoothing"] == "adaptive" else f"h = {x['h_over_dr']:g} dr"
    return f"{x['n_rings']} rings, {h}"


def _fmt(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def _l1_samples(x, count=12):
    """About ``count`` (t, L1) samples spread over the run, for the text."""
    n = len(x["t"])
    idx = sorted(set(np.linspace(0, n - 1, min(count, n)).round().astype(int)))
    return ", ".join(f"{x['revolutions'][i]:.2f} rev {x['l1'][i]:.3f}" for i in idx)


_STOP_TEXT = {"broken": "stopped: every ring's scatter > dr",
              "departed": "stopped: L1 > 0.1, its departure",
              "decided": "stopped: every ring's scatter >= 0.3 dr, its rules settled",
              "inner": "stopped: ring 0's scatter >= 0.3 dr"}


def _cost(x):
    c = x["cost"]
    text = (f"{c['steps']} steps to {c['end_revolutions']:.2f} rev, {c['wall_s']:.0f} s wall, "
            f"{c['cpu_s']:.0f} s CPU, {c['particle_steps']:.3g} particle-steps, "
            f"{c['cpu_us_per_particle_step']:.2f} us CPU per particle-step")
    if c["stopped_early"]:
        # the run's own reason (its end file, experiments.annulus.stop_reason), else its rule's
        text += f" (stopped: {x['stop_reason']})" if x.get("stop_reason") else (
            f" ({_STOP_TEXT[x['stop_rule']]})")
    if c.get("ended"):
        text += f" ({c['ended']})"
    if x.get("paused"):
        text += " (PAUSED: its run budget was spent; a larger --run-budget resumes it)"
    return text


def paused_runs(config, series, undecided):
    """The runs the run budget paused, for a claim: ``(text, data)``.

    ``undecided`` names the paused runs whose rest could still change the claim's rule
    (:func:`fig1_assessment` ``undecided``, :func:`inner_edge_undecided`).  ``data`` holds
    ``run_budget_s``, ``incomplete_runs`` (every paused run) and ``undecided_runs``; a
    claim with incomplete runs is recomputed on the next ledger call.
    """
    paused = [x for x in series if not x.get("skipped") and x.get("paused")]
    data = {"run_budget_s": config.run_budget_s, "incomplete_runs": [_name(x) for x in paused],
            "undecided_runs": list(undecided)}
    if not paused:
        return "", data
    text = (f"Paused by the run budget ({config.run_budget_s:.4g} s of integration wall "
            "time per run) before their end: "
            + ", ".join(f"{_name(x)} at {x['revolutions'][-1]:.2f} rev" for x in paused)
            + ("; the rest of these could change the verdict: " + ", ".join(undecided)
               if undecided else "; each has settled this claim's rule already, so the rest "
               "of it cannot change the verdict") + ". ")
    return text, data


def follows_to_inner_edge_breakup(series):
    """The runs of ``series`` that follow the exact solution to their horizon (the ``fig1``
    rule) and break up at the inner edge near ten revolutions (the ``inner_edge_onset``
    rule): the paper's run as printed.  Returns their names.

    Examples
    --------
    Two made-up runs sampled every revolution: one as the paper prints it, one departing
    after 3 revolutions and breaking up early, not at the inner edge:

    >>> from ringtheory.experiments.annulus import revolution_r1
    >>> rev = revolution_r1()
    >>> good = {"n_rings": 21, "smoothing": "fixed", "h_over_dr": 1.5,
    ...         "t": [k * rev for k in range(13)], "l1": [0.01] * 13, "breakup_revolutions": 10.5,
    ...         "onsets": {"0.1": [10.5, 11.0, 12.0], "0.3": [11.0, 11.5, None]}}
    >>> bad = dict(good, h_over_dr=1.0, l1=[0.01] * 3 + [0.3] * 10, breakup_revolutions=3.0,
    ...            onsets={"0.1": [3.0, 2.0, 4.0], "0.3": [4.0, 3.0, None]})
    >>> from ringtheory.claims.annulus import follows_to_inner_edge_breakup
    >>> follows_to_inner_edge_breakup([good, bad])
    ['21 rings, h = 1.5 dr']
    """
    out = []
    for x in series:
        if x.get("skipped"):
            continue
        if fig1_assessment(x)["holds"] and inner_edge_holds(x):
            out.append(_name(x))
    return out


def _follows_text(series):
    got = follows_to_inner_edge_breakup(series)
    if got:
        return ("Runs that follow the exact solution to the break-up and break up at the "
                "inner edge near ten revolutions (both rules): " + ", ".join(got) + ". ")
    return ("No run follows the exact solution to its break-up and breaks up at the inner "
            "edge near ten revolutions (both rules). ")


def _seconds(x):
    # plain seconds (no exponent) up to ~30 years; beyond, in years; None: beyond floats
    if x is None:
        return "beyond 1e300 s"
    return f"{x:.0f} s" if x < 1e9 else f"{x / 3.156e7:.2g} years"


def _scaling_text(scaling, remedy):
    """Departure time against the number of rings, and what remedy 1 would cost."""
    pts = scaling["points"]
    if not pts:
        return "No fixed h = 1.5 dr run departed, so no departure-time scaling. "
    text = ("Departure time (L1 first >= 0.1) of the fixed h = 1.5 dr runs against the number "
            "of rings: " + ", ".join(f"{q['n_rings']} rings {q['revolutions']:.3f} rev "
                                     f"(sampled every {q['sample_interval_t']:.3g})" for q in pts))
    for q in scaling["not_departed"]:
        text += f"; {q['n_rings']} rings not departed by t = {q['end_t']:.3g}"
    if scaling["exponent"] is None:
        return text + ": one ring number only, so no scaling. "
    text += (f": t_dep ~ N^p with p = {scaling['exponent']:.3f} (at most "
             f"{scaling['exponent_upper']:.3f} within the sampling). ")
    runs = remedy["runs"]
    text += ("Measured cost of these runs: " + ", ".join(
        f"{r['n_rings']} rings {r['cpu_us_per_particle_step']:.2f} us CPU per particle-step, "
        f"{r['steps_per_time']:.0f} steps per unit time" for r in runs))
    text += (f"; steps from the integrator's rule at t = 0, {remedy['steps_model']}"
             ". Extrapolated CPU to ten revolutions at h = 1.5 dr (particles ~ N^2, the largest "
             "run's CPU per particle-step): " + ", ".join(
                 f"{k.split('_')[2]} rings {_seconds(v)}" for k, v in remedy["cost"].items()
                 if k.startswith("cpu_s_")) + ". ")
    if remedy["unbounded"]:
        text += ("Remedy 1 (more rings at h = 1.5 dr): the departure time does not grow with "
                 "the number of rings, even at the upper exponent, so no number of rings "
                 "reaches ten revolutions: its cost is unbounded. ")
    elif remedy["needed"]:
        parts = []
        for need in remedy["needed"]:
            if need["n_rings"] is None:
                parts.append(f"at p = {need['exponent']:.3f} no number of rings")
            else:
                parts.append(f"at p = {need['exponent']:.3f} about {need['n_rings']:.3g} rings, "
                             f"{_seconds(need['cpu_s'])} CPU")
        text += ("Remedy 1 (more rings at h = 1.5 dr) to depart only at ten revolutions: "
                 + "; ".join(parts) + " (extrapolated from the measured departure times and "
                 "costs, not run). ")
    return text


def _h_choice_text():
    return (f"Smoothing length: the main run uses h = {MAIN_H:g} dr, the scene's default "
            f"(ringtheory.sph.annulus), because at t = 0 the SPH viscous torque on the interior "
            f"rings is 0.99-1.07 of the continuum torque there, against 0.88-0.91 at h = dr "
            f"(spacing-limited); h = 1 and 2 dr are run beside it, and an adaptive h (the "
            f"section-4 remedy: ringtheory.sph.annulus(smoothing='adaptive'), h_i = eta_h "
            f"n_i^(-1/2) from the number density, calibrated so that the middle ring has "
            f"h_i = {MAIN_H:g} dr at t = 0) when the scene builder offers it. The paper states "
            f"no h. ")


def claim_fig1(config):
    """``fig1``: SPH spreading of the Gaussian annulus agrees with the exact solution.

    Examples
    --------
    The tiny claim runs the tiny mode's series and its resolution study (~7 s);
    :func:`fig1_verdict` shows the rule on made-up runs; the ledger finds the claim by
    its id:

    >>> from ringtheory.claims import get_claim_function
    >>> from ringtheory.claims.annulus import claim_fig1
    >>> get_claim_function("fig1") is claim_fig1
    True
    """
    s = annulus_settings(config)
    series = annulus_series(config)
    ran = [x for x in series if not x.get("skipped")]
    results = fig_results(config)
    rev = revolution_r1()
    verdict, checks = fig1_verdict(series)
    falsified = FIG1_RULE.falsification(series, verdict=lambda xs: fig1_verdict(xs)[0])
    thin = thin_disc_validity(series[0].get("gm", 1.0) if series else 1.0)
    meets = [c is not None and c["holds"] for c in checks]
    figs = [plot_fig1(config, ran), plot_l1_all(config, ran),
            plot_resolution(config, results, s), plot_breakup_snapshot(config, ran)]
    scaling = departure_scaling(series)
    remedy = remedy1_cost(series, scaling)
    lines = []
    for x, c in zip(series, checks):
        if c is None:
            lines.append(f"{_name(x)}: skipped ({x['skipped']})")
            continue
        fa = x["first_above"]
        lines.append(
            f"{_name(x)} ({x['n_particles']} particles; {_cost(x)}): L1 at "
            + _l1_samples(x) + f"; first L1 > 0.05 at t = {_fmt(fa['0.05']['t'])} "
            f"({_fmt(fa['0.05']['revolutions'])} rev), > 0.1 at t = {_fmt(fa['0.1']['t'])} "
            f"({_fmt(fa['0.1']['revolutions'])} rev); inner-edge break-up (ring 0's scatter > "
            f"{BREAKUP_SCATTER} dr) at {_fmt(x['breakup_revolutions'])} rev (first ring of any "
            f"at {_fmt(x.get('first_breakup_revolutions'))} rev); horizon "
            f"{c['horizon_t'] / rev:.2f} rev ({'reached' if c['reached'] else 'NOT reached'}"
            + ("" if c["late_enough"] else
               f"; before {onset_window()[0]:.1f} rev, too early to stand for the paper's "
               "ten") + "); "
            f"largest ring gap / h up to it {_fmt(x['max_gap_over_h'])}; L1 <= 0.05 "
            + ("at no sample (the first is above)" if c["held_until_t"] is None else
               f"held to the sample at {c['held_until_t'] / rev:.2f} rev"))
    held = [(c["held_until_t"], x) for x, c in zip(series, checks)
            if c is not None and c["held_until_t"] is not None]
    if held:
        t_best, best = max(held, key=lambda p: p[0])
        longest = (f"Longest agreement: {_name(best)}, L1 <= 0.05 at every sample to "
                   f"t = {t_best:.3g} ({t_best / rev:.2f} revolutions at r1). ")
    else:
        longest = ""
    paused_text, paused_data = paused_runs(
        config, series, [_name(x) for x, c in zip(series, checks) if c is not None
                         and c["undecided"]])
    ns = sorted(results)
    res_lines = []
    for n in ns:
        rows = results[n]["rows"]
        res_lines.append(f"{n} rings: L1 = " + ", ".join(f"{r['L1']:.4f}" for r in rows)
                         + " at t = " + ", ".join(f"{r['t']:g}" for r in rows))
    value = "; ".join(
        f"{_name(x)}: L1 > 0.05 from {_fmt(x['first_above']['0.05']['revolutions'])} rev "
        f"(> 0.1 from {_fmt(x['first_above']['0.1']['revolutions'])} rev), break-up "
        f"{_fmt(x['breakup_revolutions'])} rev" for x in ran)
    return Claim(
        id="fig1",
        claim="Fig. 1: the SPH annulus spreads as the Lynden-Bell & Pringle solution "
              "(good agreement with standard viscous theory) until the inner edge breaks up "
              "after ten revolutions at r1",
        paper_value="SPH points on the exact curves (r1=0.80, r0=0.85, r2=0.90, l=0.025, "
                    "nu=2.5e-4; 22,420 particles in 21 rings) until the inner-edge break-up "
                    "after ten revolutions at r1; times and errors not stated",
        toolkit_value=value or "no run could be made",
        verdict=verdict,
        evidence=(f"Mode {config.mode}. SPH profile = Lagrangian ring surface density M_k/(2 pi "
                  f"R_k dR_k); exact = spreading.surface_density at R_k; L1 = sum|S_sph - S| / "
                  f"sum S over the rings; one revolution at r1 = {rev:.3f}. "
                  + _h_choice_text() + "Runs: " + "; ".join(lines) + ". " + longest
                  + paused_text + _follows_text(series) + _scaling_text(scaling, remedy)
                  + "Resolution study at h = " + f"{MAIN_H:g} dr, t <= "
                  + f"{max(s['late_times']):g}: " + "; ".join(res_lines) + ". "
                  + FIG1_RULE.evidence([_name(x) for x in series], meets) + " "
                  + FIG1_RULE.sentence()[:-1] + "; data['series'] holds t, L1 and the "
                  "break-up of every run. " + thin_disc_sentence(thin)
                  + cannot_fail_sentence(falsified) + "Mutations: " + falsified["mutation"]
                  + "."),
        **flag_fields(falsified),
        data={"series": series_data(series), "assessment": checks,
              "thin_disc": thin, "falsification": falsified,
              "tolerance_l1": FIG1_L1,
              "runs_meeting_rule": FIG1_RULE.passing([_name(x) for x in series], meets),
              "follows_to_inner_edge_breakup": follows_to_inner_edge_breakup(series),
              "departure_scaling": scaling, "remedy1": remedy,
              "resolution": {str(n): {"n_particles": r["n_particles"], "h": r["h"],
                                      "rows": [{k: v for k, v in row.items()
                                                if k not in ("R", "rho")}
                                               for row in r["rows"]]}
                             for n, r in results.items()}, **paused_data},
        figures=tuple(figs),
    )


def claim_nu(config):
    """``nu_alpha_h_c_over_8``: the SPH viscous force acts as nu = alpha h c / 8.

    The evidence is :func:`ringtheory.experiments.viscosity.nu_evidence` (a periodic patch
    and the annulus at t = 0: ~3 s), the rule :data:`NU_RULE`.

    Examples
    --------
    >>> from ringtheory.claims import get_claim_function
    >>> from ringtheory.claims.annulus import claim_nu
    >>> get_claim_function("nu_alpha_h_c_over_8") is claim_nu
    True
    """
    from ringtheory import checks

    ev = nu_evidence(config)
    ratios = {"patch": ev["patch_ratio"], "decay": ev["decay_ratio"],
              "torque": ev["torque_ratio"]}
    verdict = nu_verdict(ratios)
    theory = [f"[{c.id}] {c.verdict}: {c.derived}"
              for c in checks.results(("nu_alpha_h_c_over_8",))]
    p, hx, d, tq = ev["patch"], ev["hexagonal"], ev["decay"], ev["torque"]
    res = ", ".join(f"{r['ratio']:.4f} at h = {r['h_over_dr']:g} dr" for r in ev["resolution"])
    scale = ("" if ev["alpha_scale"] == 1.0 else
             f" The SPH force was evaluated with alpha x {ev['alpha_scale']:g} (a mutation "
             f"test): the ratios are against the unscaled alpha h c / 8.")
    value = (f"nu / (alpha h c / 8) = {ratios['patch']:.3f} (periodic patch), "
             f"{ratios['decay']:.3f} (shear-wave decay), {ratios['torque']:.3f} (t = 0 torque, "
             f"{tq['n_rings']} rings); zeta / nu = {ev['zeta_over_nu']:.3f}")
    falsified = NU_RULE.falsification(ratios)
    return Claim(
        id="nu_alpha_h_c_over_8",
        claim="The kinematic viscosity of the SPH viscous force is nu = alpha h c / 8",
        paper_value="nu = alpha h c / 8",
        toolkit_value=value,
        verdict=verdict,
        evidence=(f"Mode {config.mode}. Continuum limit (ringtheory.viscous_stress): the pair "
                  f"force is nu lap v + zeta grad div v with nu = (alpha h c / 8) f, f = "
                  f"{ev['viscosity_factor']:.5f} at eta^2 = {ev['eta2_over_h2']:g} h^2 and the "
                  f"{ev['support']:g} h cut (f = 1 - e + e^2 e^e E1(e) uncut), and zeta = 2 nu "
                  f"(2D convention; 5 nu / 3 in the Navier-Stokes one). Periodic patch without "
                  f"gravity, the annulus's {p['lattice']} lattice (rows dr apart, every other "
                  f"one shifted by half a spacing) at h = {p['h_over_dr']:g} dr: the force of a "
                  f"shear wave v_x = A sin(k y) projected on it at kh = "
                  + ", ".join(f"{x:.3f}" for x in p["kh"])
                  + f", extrapolated to k -> 0, gives nu = {p['ratio']:.4f} alpha h c / 8 "
                  f"({p['ratio'] / ev['viscosity_factor']:.4f} of the continuum nu: the "
                  f"lattice's rank-4 anisotropy, which falls with h/dr: {res}; on the "
                  f"hexagonal lattice, isotropic to rank 4, {hx['ratio']:.4f}, i.e. "
                  f"{hx['ratio'] / ev['viscosity_factor']:.4f} of the continuum), and the "
                  f"compression wave zeta / nu = {p['zeta_over_nu']:.4f} "
                  f"({hx['zeta_over_nu']:.4f} hexagonal). Its decay in time (RK4, "
                  f"{d['steps']} steps, kh = {d['kh']:.3f}, divided by the continuum's own "
                  f"finite-k factor {d['continuum_k_factor']:.5f}): {ratios['decay']:.4f}. "
                  f"The annulus ({tq['n_rings']} rings, h = {MAIN_H:g} dr) at t = 0: interior "
                  f"SPH torque / continuum torque of the scene's nu = {tq['interior_slope']:.4f}, "
                  f"times nu_scene / (alpha h c / 8) = "
                  f"{tq['nu_scene'] / tq['alpha_h_c_over_8']:.5f}: {ratios['torque']:.4f}."
                  + scale + " The former rule, nu fitted to the radial drift at t <= 1, is "
                  "not used: over t < 1/Omega a torque moves a ring radially only at O(t^3), "
                  "and that fit moves opposite to the true nu when the SPH viscosity is "
                  "scaled. " + NU_RULE.sentence() + cannot_fail_sentence(falsified)
                  + "Mutations: " + falsified["mutation"] + "."
                  + " Continuum theory (ringtheory.linear): "
                  + ("; ".join(theory) if theory else "no viscosity check found")),
        data={"ratios": ratios, "rtol": NU_RTOL, "measurements": ev,
              "falsification": falsified},
        **flag_fields(falsified),
    )


def _modes_text(x):
    """Ring 0's dominant azimuthal mode before and at the break-up, from the data."""
    revs = x["revolutions"]
    if not x["modes"] or not x["modes"][0]:
        return ""
    picks = []
    onset = x["onsets"][f"{BREAKUP_SCATTER:g}"][0]
    for target in (0.5, 1.0, (onset or revs[-1]) * 0.8, onset, revs[-1]):
        if target is None:
            continue
        i = int(np.argmin([abs(r - target) for r in revs]))
        if i not in [p for p, _ in picks]:
            picks.append((i, target))
    out = []
    for i, _ in sorted(picks):
        amp = x["modes"][i][0]
        m = int(np.argmax(amp)) + 1
        second = sorted(range(len(amp)), key=lambda k: -amp[k])[1] + 1
        out.append(f"{revs[i]:.2f} rev: m = {m} ({amp[m - 1]:.2g} dr), next m = {second} "
                   f"({amp[second - 1]:.2g} dr)")
    return "ring-0 m-modes " + "; ".join(out)


def claim_inner_edge_onset(config):
    """``inner_edge_onset``: the inner edge starts to break up after ~10 revolutions at r1.

    Examples
    --------
    The tiny claim runs the tiny mode's series (~6 s); :func:`inner_edge_verdict` shows
    the rule on made-up runs; the ledger finds the claim by its id:

    >>> from ringtheory.claims import get_claim_function
    >>> from ringtheory.claims.annulus import claim_inner_edge_onset
    >>> get_claim_function("inner_edge_onset") is claim_inner_edge_onset
    True
    """
    series = annulus_series(config)
    ran = [x for x in series if not x.get("skipped")]
    rev = revolution_r1()
    figs = ((plot_inner_edge(config, ran[0]), plot_breakup_snapshot(config, ran)) if ran
            else ())

    def onset_txt(x, thr):
        r = x["onsets"][f"{thr:g}"][0]
        if r is not None and r <= x["revolutions"][0] * (1 + 1e-12):
            return f"<= {r:.2f}"  # crossed at the first sample: only bounded above
        return _fmt(r)

    lines = []
    for x in series:
        if x.get("skipped"):
            lines.append(f"{_name(x)}: skipped ({x['skipped']})")
            continue
        thr_txt = "; ".join(
            f"{thr:g} dr: ring 0 at {onset_txt(x, thr)} rev, by ring "
            + " ".join(_fmt(v) for v in x["onsets"][f"{thr:g}"])
            for thr in ONSET_THRESHOLDS)
        pattern = breakup_pattern(x["onsets"][f"{BREAKUP_SCATTER:g}"], x["breakup_rings"])
        lines.append(
            f"{_name(x)} ({x['n_particles']} particles; {_cost(x)}): onsets at {thr_txt}; first "
            f"to break at {BREAKUP_SCATTER} dr: ring(s) "
            + (", ".join(str(k) for k in x["breakup_rings"]) or "none")
            + f"; order: {pattern}; gap rings 0-1 at ring 0's onset "
            f"{_fmt(x['gap01_over_h_at_onset'])} h; " + _modes_text(x))
    verdict = inner_edge_verdict(series)
    falsified = INNER_EDGE_RULE.falsification(series, verdict=inner_edge_verdict)
    thin = thin_disc_validity(series[0].get("gm", 1.0) if series else 1.0)
    meets = [inner_edge_holds(x) for x in series]
    paused_text, paused_data = paused_runs(
        config, series, [_name(x) for x in series if inner_edge_undecided(x)])
    value = "; ".join(
        f"{_name(x)}: ring 0 at {onset_txt(x, BREAKUP_SCATTER)} rev, first ring(s) "
        + (", ".join(str(k) for k in x["breakup_rings"]) or "none") for x in ran)
    return Claim(
        id="inner_edge_onset",
        claim="After ten revolutions at r = r1 the inner edge of the annulus starts to break up "
              "(the innermost ring separates, loses shape; the effect marches outward)",
        paper_value="~10 revolutions at r1, inner edge first",
        toolkit_value=value or "no run could be made",
        verdict=verdict,
        evidence=(f"Mode {config.mode}, no noise beyond round-off (the paper mentions none), "
                  f"revolutions at r1 = 0.8 (period {rev:.3f}). Diagnostic: rms radial scatter "
                  f"of each ring about its mean radius in units of the initial ring spacing dr, "
                  f"crossed (log-linear interpolation, ringtheory.thresholds.first_crossing) at "
                  + ", ".join(f"{t:g}" for t in ONSET_THRESHOLDS)
                  + " dr; azimuthal m-mode amplitudes of the innermost rings' radial "
                  "displacements. " + _h_choice_text() + "Runs: " + "; ".join(lines)
                  + ". " + paused_text
                  + INNER_EDGE_RULE.evidence([_name(x) for x in series], meets) + " "
                  + INNER_EDGE_RULE.sentence() + " " + thin_disc_sentence(thin)
                  + cannot_fail_sentence(falsified) + "Mutations: " + falsified["mutation"]
                  + "."),
        **flag_fields(falsified),
        data={"series": series_data(series), "thresholds_dr": list(ONSET_THRESHOLDS),
              "thin_disc": thin, "falsification": falsified,
              "verdict_thresholds_dr": list(INNER_EDGE_THRESHOLDS),
              "runs_meeting_rule": INNER_EDGE_RULE.passing([_name(x) for x in series], meets),
              "onset_window_revolutions": list(onset_window()),
              "follows_to_inner_edge_breakup": follows_to_inner_edge_breakup(series),
              **paused_data},
        figures=figs,
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("fig1", claim_fig1), ("nu_alpha_h_c_over_8", claim_nu),
          ("inner_edge_onset", claim_inner_edge_onset))
