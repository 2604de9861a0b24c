"""The annulus in its Reynolds number as ledger claims: the units question and the paper's own
question (genuine instability or artifact of the method?).

``fig1_reynolds``   the Fig. 1 statement as printed (agreement until an inner-edge
                    break-up after ten revolutions, marching outward) holds for some G M;
``breakup_origin``  the inner-edge break-up is the method's (discrete rings under SPH
                    viscosity, the paper's section-4 reading), not a genuine instability:
                    decided on growth rates, SPH against section 2 and the continuum;
``lyubarskij_spiral`` the continuum has a spiral viscous instability for the SPH stress
                    (the paper's pointer to Lyubarskij et al. 1994), and for Navier-Stokes.

The runs and their numbers are :mod:`ringtheory.experiments.annulus_reynolds`.  Each rule is an
object that holds its constants and writes its own sentence (``describe()``), which the
ledger prints, so the text cannot drift from the test.  ``fig1`` and ``inner_edge_onset``
stay as they are, at G M = 1 (the toolkit's units).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ringtheory.checks.rules import criterion
from ringtheory.claims import Claim
from ringtheory.claims.annulus import FIG1_RULE, _made_up_runs, fig1_assessment, inner_edge_holds
from ringtheory.claims.annulus_analysis import L1_TOLERANCE
from ringtheory.claims.rules import Mutation, Rule, cannot_fail_sentence, flag_fields
from ringtheory.criteria import (
    CONTINUUM_RATE_RTOL,
    CONTINUUM_SLOWER_FACTOR,
    INNER_EDGE_THRESHOLDS,
    LATTICE_K_OVER_N,
    SECTION2_COUPLED_RTOL,
    SPIRAL_OVER_SPREADING,
)
from ringtheory.experiments.annulus import (
    BREAKUP_SCATTER,
    MAIN_H,
    breakup_pattern,
    onset_window,
    series_data,
)
from ringtheory.experiments.annulus_reynolds import (
    COUPLING_EXPLANATION,
    LINEAR_EXPLANATION,
    LINEAR_MARGIN,
    SHIFTED_VARIANT,
    by_configuration,
    configuration_name,
    convergence_reynolds,
    convergence_runs,
    explanations,
    power_law,
    reynolds_settings,
    run_summary,
    scan_laws,
    scan_series,
    shift_tolerance,
)
from ringtheory.experiments.edge_growth import continuum_spectrum, edge_growth
from ringtheory.paper_setup import ANNULUS

__all__ = ["ARTIFACT", "BreakupOrigin", "GENUINE", "HoldsForSomeGM", "OnsetShift",
           "PrintedStatement", "SpiralPresent", "UNDETERMINED", "claim_breakup_origin",
           "claim_fig1_reynolds", "claim_lyubarskij_spiral", "growth_measurement"]

#: the break-up order the paper prints: "This effect marched its way through the remaining disk"
OUTWARD = "marches outward from the inner edge"


@dataclass(frozen=True)
class PrintedStatement(Rule):
    """The Fig. 1 statement as printed, on one run: L1 <= ``tolerance`` at every sample until
    the inner-edge break-up (``fig1``'s rule, with its horizon guards), that break-up in the
    onset window with ring 0 first at 0.1 and 0.3 dr (``inner_edge_onset``'s rule), and the
    break-up marching outward.

    Examples
    --------
    >>> from ringtheory.claims.reynolds import PrintedStatement
    >>> print(PrintedStatement().describe())
    L1 <= 0.05 at every sample until the inner-edge break-up, which lies in 6.7-15
    revolutions at r1 with ring 0 first (at 0.1 and 0.3 dr), and the break-up marches
    outward from the inner edge
    """

    tolerance: float = L1_TOLERANCE
    window: tuple = onset_window()

    def describe(self):
        return (f"L1 <= {self.tolerance:g} at every sample until the inner-edge break-up, which "
                f"lies in {self.window[0]:.1f}-{self.window[1]:.0f} revolutions at r1 with ring 0 "
                f"first (at {' and '.join(f'{t:g}' for t in INNER_EDGE_THRESHOLDS)} dr), and the "
                f"break-up {OUTWARD}")

    def parts(self, x):
        """``{"agreement", "inner_edge", "outward"}`` -> bool for run ``x``."""
        if x.get("skipped"):
            return {"agreement": False, "inner_edge": False, "outward": False}
        pattern = breakup_pattern(x["onsets"][f"{BREAKUP_SCATTER:g}"], x["breakup_rings"])
        return {"agreement": bool(fig1_assessment(x)["holds"]),
                "inner_edge": bool(inner_edge_holds(x)), "outward": pattern == OUTWARD}

    def __call__(self, x):
        return all(self.parts(x).values())


@dataclass(frozen=True)
class HoldsForSomeGM(Rule):
    """``fig1_reynolds``: confirmed if the printed statement holds for some run of the main
    configuration of the scan and, at that Reynolds number, for every convergence variant.

    Examples
    --------
    >>> from ringtheory.claims.reynolds import HoldsForSomeGM, PrintedStatement
    >>> rule = HoldsForSomeGM(PrintedStatement(), "21 rings, h = 1.5 dr", ("dt/2", "cut 3h"))
    >>> rule(["a run that holds"], {"dt/2": True, "cut 3h": True})
    'confirmed'
    >>> rule(["a run that holds"], {"dt/2": True, "cut 3h": False})   # moved with the cut
    'not reproduced'
    """

    statement: PrintedStatement
    main: str
    variants: tuple

    def describe(self):
        return (f"confirmed if, for some Reynolds number of the scan, the {self.main} run meets "
                f"the printed statement ({self.statement.describe()}) and so does every "
                f"convergence run at that Reynolds number ({', '.join(self.variants)}); "
                f"otherwise not reproduced")

    def __call__(self, holding_main, variants_hold):
        return criterion(bool(holding_main) and bool(variants_hold) and all(variants_hold.values()))

    def of_runs(self, main_runs, factor, variants):
        """The verdict from the runs: the main configuration's scan ``main_runs``, the
        convergence factor ``factor`` and its variants' runs ``variants`` (name -> run),
        read only when the main run at ``factor`` meets the statement (as the claim does)."""
        holding = [x for x in main_runs if self.statement(x)]
        chosen = next((x for x in main_runs if x.get("reynolds_factor") == factor), None)
        hold = ({k: self.statement(v) for k, v in variants.items()}
                if chosen is not None and self.statement(chosen) else {})
        return self(holding, hold)

    def mutations(self):
        """``fig1``'s mutations (the profile 0.05 further off the solution, the break-up at
        half the time, 30 % later or earlier), applied to every run of the scan and of the
        convergence check."""
        def every(m):
            def apply(main_runs, factor, variants):
                names = list(variants)
                (main2,) = m(main_runs)
                (vals,) = m([variants[k] for k in names])
                return main2, factor, dict(zip(names, vals))
            return Mutation(f"{m.name} in every run", apply)

        return tuple(every(m) for m in FIG1_RULE.mutations())

    def reference(self):
        """One made-up run as the paper describes it (``fig1``'s), and a variant alike."""
        run = dict(_made_up_runs()[0], reynolds_factor=1)
        return ([run], 1, {name: dict(run) for name in self.variants or ("dt/2",)})


@dataclass(frozen=True)
class OnsetShift(Rule):
    """The onset-shift reading of ``breakup_origin`` (its rule before the growth rates; now
    evidence): the break-up is the method's if it moves with a parameter of the method
    alone (the kernel cut, the ring lattice) by more than ``shift_tolerance``.  It cannot
    answer "genuine" for an instability seeded by the method's own noise (a physical
    instability also moves with whatever changes its seed), hence not the verdict.

    Examples
    --------
    Ring 0 breaks up at 5 revolutions in the base run and at 7 with the 4h cut:

    >>> from ringtheory.claims.reynolds import OnsetShift
    >>> rule = OnsetShift(("cut 3h", "cut 4h"))
    >>> run = lambda b: {"onsets": {"0.1": [b]}}
    >>> answer, moved = rule.answer(run(5.0), {"cut 3h": run(5.1), "cut 4h": run(7.0)},
    ...                             0.1, run(5.0))
    >>> answer, moved, rule(answer)
    ('artifact of the method', ['cut 4h'], 'confirmed')
    """

    method_variants: tuple

    def describe(self):
        return ("the break-up is an artifact of the method if ring 0's break-up "
                f"({BREAKUP_SCATTER:g} dr) moves, relative to the base run, by more than the "
                "tolerance (twice the larger of its "
                "dt/2 shift and the sampling interval at the break-up) when only a parameter of "
                "the method changes (" + ", ".join(self.method_variants) + "; a variant that "
                "does not break up by the end of its run has moved); genuine if it moves with "
                "none of them and stays within the tolerance at more rings; undetermined "
                "without a base break-up. Verdict: confirmed if the answer is 'artifact of the "
                "method' (the paper's reading), else not reproduced")

    def answer(self, base, variants, tolerance, more):
        """``(answer, moved)`` from the break-up of the base run and of each variant."""
        key = f"{BREAKUP_SCATTER:g}"
        b = base["onsets"][key][0]
        if b is None or tolerance is None:
            return "undetermined", []
        moved = []
        for name in self.method_variants:
            v = variants[name]["onsets"][key][0]
            if v is None or abs(v - b) / b > tolerance:
                moved.append(name)
        if moved:
            return "artifact of the method", moved
        m = more["onsets"][key][0]
        if m is not None and abs(m - b) / b <= tolerance:
            return "genuine (converged in every parameter of the method)", moved
        return "undetermined", moved

    def __call__(self, answer):
        return criterion(answer == "artifact of the method")


#: the three answers of :class:`BreakupOrigin`
ARTIFACT = "artifact of the method"
GENUINE = "genuine instability"
UNDETERMINED = "undetermined"
#: the SPH operator's stress: bulk viscosity zeta = 2 nu in the 2D convention (the
#: pair viscosity's continuum limit, ringtheory.viscous_stress); the Navier-Stokes stress with no
#: bulk viscosity in the 3D convention is zeta = nu / 3 in the 2D one
SPH_ZETA_OVER_NU = 2.0
NAVIER_STOKES_ZETA_OVER_NU = 1.0 / 3.0
#: at least this many resolutions (ring numbers) at the one Reynolds number
MIN_RESOLUTIONS = 2


def _modes(continuum):
    """``[(m, rate)]`` of the non-axisymmetric modes of a continuum spectrum (objects with
    ``.m``, ``.rate`` or dicts with those keys); None for None."""
    if continuum is None:
        return None
    out = []
    for g in continuum:
        m, rate = (g["m"], g["rate"]) if isinstance(g, dict) else (g.m, g.rate)
        if int(m) >= 1 and rate is not None and math.isfinite(float(rate)):
            out.append((int(m), float(rate)))
    return out


def growth_measurement(growth):
    """The numbers :class:`BreakupOrigin` reads from one run's ``edge_growth`` (None: no
    exponential phase measured): ``rate`` (per code time), ``k``, ``k_over_n``,
    ``coupled_rate`` (section 2 at k with ring 0's measured epsilon).

    Examples
    --------
    >>> from ringtheory.claims.reynolds import growth_measurement
    >>> growth_measurement(None) is None
    True
    """
    if not growth or growth.get("rate") is None:
        return None
    return {"rate": growth["rate"], "k": growth["k"], "k_over_n": growth["k_over_n"],
            "coupled_rate": growth["section2"]["coupled"]["rate"]}


@dataclass(frozen=True)
class BreakupOrigin(Rule):
    """``breakup_origin``: genuine instability or artifact of the method, decided on growth
    rates at one Reynolds number across resolutions (issue 29, item 6).

    ``answer(measured, continuum)`` reads ``measured`` ``{resolution: {"rate", "k",
    "k_over_n", "coupled_rate"} or None}`` (:func:`growth_measurement` of each run's
    edge growth) and ``continuum``, the continuum's modes for the SPH operator's stress
    (objects or dicts with ``m``, ``rate``; None when not computed).  Every resolution
    must be measured, and there must be ``min_resolutions`` of them.

    Examples
    --------
    Made-up numbers: a lattice mode (k = 0.45 n) at section 2's coupled rate, and a
    continuum whose fastest spiral grows 20 times slower:

    >>> from ringtheory.claims.reynolds import BreakupOrigin
    >>> rule = BreakupOrigin()
    >>> sph = {n: {"rate": 10.0, "k": int(0.45 * 40 * n), "k_over_n": 0.45,
    ...            "coupled_rate": 11.0} for n in (11, 21)}
    >>> answer, per = rule.answer(sph, [{"m": 1, "rate": 0.5}, {"m": 2, "rate": 0.2}])
    >>> answer, rule(answer)
    ('artifact of the method', 'confirmed')
    >>> rule.answer(sph, None)[0]                       # no continuum: no answer
    'undetermined'
    >>> low = {n: {"rate": 10.0, "k": 2, "k_over_n": 0.004, "coupled_rate": 30.0}
    ...        for n in (11, 21)}
    >>> rule.answer(low, [{"m": 2, "rate": 9.0}])[0]     # the continuum's m and rate
    'genuine instability'
    """

    continuum_rtol: float = CONTINUUM_RATE_RTOL
    slower: float = CONTINUUM_SLOWER_FACTOR
    k_over_n: float = LATTICE_K_OVER_N
    section2_rtol: float = SECTION2_COUPLED_RTOL
    zeta_over_nu: float = SPH_ZETA_OVER_NU
    min_resolutions: int = MIN_RESOLUTIONS

    def describe(self):
        return (f"at the convergence Reynolds number, for every resolution measured (at least "
                f"{self.min_resolutions} ring numbers), from the growth rate of ring 0's "
                "perturbation fitted over its exponential phase: 'genuine instability' if the "
                f"continuum with the SPH operator's stress (zeta = {self.zeta_over_nu:g} nu) "
                "has a growing mode of the SPH mode's m whose rate is within "
                f"{self.continuum_rtol:.0%} of the SPH rate at every resolution; 'artifact of "
                "the method' if at every resolution that continuum is stable or its fastest "
                f"mode (m >= 1) grows at least {self.slower:g}x slower than the SPH mode, and "
                f"the SPH mode follows the particle lattice: k >= {self.k_over_n:g} n on its "
                f"ring (near n/2) and its rate within {self.section2_rtol:.0%} of section 2's "
                "(the cubic (15) at k with ring 0's measured epsilon); 'undetermined' "
                "otherwise (no continuum spectrum, a resolution without an exponential phase, "
                "or neither). Verdict: confirmed if the answer is 'artifact of the method' "
                "(the paper's section-4 reading), else not reproduced")

    def per_resolution(self, m, modes):
        """``{"genuine", "artifact", "continuum_fastest", "match"}`` for one measurement."""
        fastest = max(modes, key=lambda mr: mr[1]) if modes else None
        match = [(mm, r) for mm, r in modes
                 if mm == m["k"] and r > 0 and abs(r / m["rate"] - 1.0) <= self.continuum_rtol]
        quiet = fastest is None or fastest[1] <= 0 or fastest[1] * self.slower <= m["rate"]
        lattice = m["k_over_n"] >= self.k_over_n
        section2 = (m["coupled_rate"] is not None and m["coupled_rate"] > 0
                    and abs(m["rate"] / m["coupled_rate"] - 1.0) <= self.section2_rtol)
        return {"genuine": bool(match), "artifact": bool(quiet and lattice and section2),
                "continuum_quiet": bool(quiet), "lattice": bool(lattice),
                "section2": bool(section2),
                "continuum_fastest": None if fastest is None else list(fastest),
                "match": [list(x) for x in match]}

    def answer(self, measured, continuum):
        """``(answer, per_resolution)``."""
        modes = _modes(continuum)
        got = {k: v for k, v in measured.items() if v is not None and v["rate"] > 0}
        if modes is None or len(got) < len(measured) or len(got) < self.min_resolutions:
            return UNDETERMINED, {k: None for k in measured}
        per = {k: self.per_resolution(v, modes) for k, v in got.items()}
        if all(p["genuine"] for p in per.values()):
            return GENUINE, per
        if all(p["artifact"] for p in per.values()):
            return ARTIFACT, per
        return UNDETERMINED, per

    def __call__(self, answer):
        return criterion(answer == ARTIFACT)

    def of_evidence(self, measured, continuum):
        """The verdict from the evidence itself (what the mutations change)."""
        return self(self.answer(measured, continuum)[0])

    def mutations(self):
        """Where the paper's reading would be wrong: the continuum grows at the SPH mode's m
        and rate (a genuine instability); the SPH mode grows 1.5x faster than section 2
        predicts for it; the SPH mode is a long wave (k = 0.05 n), not the lattice's."""
        def genuine(measured, continuum):
            modes = [{"m": m, "rate": r} for m, r in _modes(continuum) or []]
            return measured, modes + [{"m": v["k"], "rate": v["rate"]}
                                      for v in measured.values() if v]

        def scaled(measured, continuum):
            return {k: v and dict(v, rate=1.5 * v["rate"]) for k, v in measured.items()}, continuum

        def long_wave(measured, continuum):
            return {k: v and dict(v, k_over_n=0.05) for k, v in measured.items()}, continuum

        return (Mutation("the continuum grows at the SPH mode's m and rate", genuine),
                Mutation("the SPH rate x 1.5 (off section 2's)", scaled),
                Mutation("the SPH mode a long wave (k = 0.05 n)", long_wave))

    def reference(self):
        """Made-up: a lattice mode (k = 0.45 n) at section 2's rate at two resolutions and
        a continuum whose fastest mode grows 20 times slower."""
        sph = {n: {"rate": 10.0, "k": int(0.45 * 40 * n), "k_over_n": 0.45,
                   "coupled_rate": 10.5} for n in (11, 21)}
        return sph, [{"m": 1, "rate": 0.5}]


@dataclass(frozen=True)
class SpiralPresent(Rule):
    """``lyubarskij_spiral``: a spiral (m >= 1) viscous instability is present in the
    continuum for a stress if, at some Reynolds number of the scan, a mode grows faster
    than ``over_spreading`` times its background's own rate of change 3 nu / l^2.

    Examples
    --------
    >>> from ringtheory.claims.reynolds import SpiralPresent
    >>> rule = SpiralPresent()
    >>> rule.present([{"m": 1, "rate": 2.0}], spreading_rate=1.2)
    True
    >>> rule.present([{"m": 1, "rate": 1.0}, {"m": 0, "rate": 5.0}], spreading_rate=1.2)
    False
    >>> rule(True), rule(False), rule(None)
    ('confirmed', 'not reproduced', 'not reproduced')
    """

    over_spreading: float = SPIRAL_OVER_SPREADING
    zeta_over_nu: float = SPH_ZETA_OVER_NU

    def describe(self):
        return (f"present for a stress if, at some Reynolds number of the scan, the continuum's "
                f"global modes (frozen initial Gaussian) have a non-axisymmetric mode (m >= 1) "
                f"growing faster than {self.over_spreading:g} x 3 nu / l^2, the rate at which "
                "its background spreads; confirmed if present for the SPH operator's stress "
                f"(zeta = {self.zeta_over_nu:g} nu: the paper's pointer needs it in the "
                "continuum the SPH discretises), not reproduced if absent or not computed; "
                "the Navier-Stokes answer is reported beside it")

    def present(self, continuum, spreading_rate):
        """True / False for one spectrum; None when it was not computed."""
        modes = _modes(continuum)
        if modes is None:
            return None
        return any(r > self.over_spreading * spreading_rate for _, r in modes)

    def __call__(self, present):
        return criterion(present is True)


def _fmt(x, digits=2):
    return "-" if x is None else f"{x:.{digits}f}"


def _g(x):
    return "-" if x is None else f"{x:.3g}"


def _reproduces(runs, statement):
    for x in runs:
        x["reproduces"] = statement(x)
    return runs


def _intervals(xs, statement):
    """Maximal runs of consecutive scan values (by Re) at which ``statement`` holds, each as
    ``{"reynolds": [lo, hi], "gm": [...], "nu_at_gm1": [...], "bracket": [below, above]}``."""
    out, cur = [], []
    for i, x in enumerate(xs + [None]):
        if x is not None and statement(x):
            cur.append(i)
            continue
        if cur:
            lo, hi = xs[cur[0]], xs[cur[-1]]
            out.append({"reynolds": [lo["reynolds"], hi["reynolds"]], "gm": [lo["gm"], hi["gm"]],
                        "nu_at_gm1": [math.sqrt(ANNULUS.r1) / hi["reynolds"],
                                      math.sqrt(ANNULUS.r1) / lo["reynolds"]],
                        "bracket": [xs[cur[0] - 1]["reynolds"] if cur[0] > 0 else None,
                                    xs[cur[-1] + 1]["reynolds"] if cur[-1] + 1 < len(xs)
                                    else None]})
            cur = []
    return out


def _scan_text(xs, statement):
    lines = []
    for x in xs:
        r = run_summary(x)
        p = statement.parts(x)
        lines.append(
            f"Re {r['reynolds']:.3g} (G M {r['gm']:.3g}): L1 > 0.05 at "
            f"{_fmt(r['l1_005_revolutions'])} rev (nu t {_g(r['l1_005_nu_t'])}), "
            f"ring 0 breaks at {_fmt(r['breakup_01_revolutions'])} rev (0.3 dr: "
            f"{_fmt(r['breakup_03_revolutions'])}), first ring(s) "
            + (",".join(str(k) for k in r["first_rings"]) or "none")
            + f", run to {r['end_revolutions']:.2f} rev, {r['cpu_s']:.0f} s CPU; "
            + "; ".join(f"{k} {'yes' if v else 'no'}" for k, v in p.items()))
    return lines


def _law_text(name, laws):
    parts = []
    for what, label in (("departure_revolutions", "departure (rev)"),
                        ("departure_nu_t", "departure (nu t)"),
                        ("breakup_revolutions", "break-up (rev)"),
                        ("breakup_nu_t", "break-up (nu t)")):
        fit = laws[what]["fit"]
        loc = laws[what]["local"]
        if fit is None:
            parts.append(f"{label}: too few points")
            continue
        parts.append(f"{label} ~ Re^{fit['exponent']:.2f} over Re {fit['range'][0]:.3g}-"
                     f"{fit['range'][1]:.3g} ({fit['points']} points; local exponents "
                     + ", ".join(f"{e['exponent']:.2f}" for e in loc) + ")")
    return f"{name}: " + "; ".join(parts)


def claim_fig1_reynolds(config):
    """``fig1_reynolds``: the paper's Fig. 1 statement holds for some G M (Reynolds number).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.reynolds import claim_fig1_reynolds
    >>> claim = claim_fig1_reynolds(LedgerConfig(tiny=True, out=tempfile.mkdtemp(),
    ...                                          progress=False))
    >>> claim.verdict, claim.data["rule"] in claim.evidence
    ('not reproduced', True)
    """
    from ringtheory.claims.annulus_plots import plot_fig1, plot_reynolds_scan

    s = reynolds_settings(config)
    statement = PrintedStatement()
    runs = _reproduces(scan_series(config), statement)
    groups = by_configuration(runs)
    main = f"{s['main_rings']} rings, h = {MAIN_H:g} dr"
    factor = convergence_reynolds(runs, s["main_rings"])
    holding_main = [x for x in groups.get(main, []) if x["reproduces"]]
    chosen = next((x for x in groups.get(main, []) if x["reynolds_factor"] == factor), None)
    conv = ({} if factor is None else
            convergence_runs(config, factor, s["convergence_rings"], s["more_rings"],
                             full_statement=bool(chosen is not None and chosen["reproduces"])))
    variants = tuple(k for k in conv if k != "base")
    rule = HoldsForSomeGM(statement, main, variants)
    variants_hold = ({k: statement(v) for k, v in conv.items() if k != "base"}
                     if chosen is not None and chosen["reproduces"] else {})
    verdict = rule(holding_main, variants_hold)
    falsified = rule.falsification(groups.get(main, []), factor,
                                   {k: v for k, v in conv.items() if k != "base"},
                                   verdict=rule.of_runs)
    intervals = {name: _intervals(xs, statement) for name, xs in groups.items()}
    # how much of the statement held where all of it did not: the Re interval of each part
    parts_held = {name: {part: _intervals(xs, lambda x, p=part: statement.parts(x)[p])
                         for part in ("agreement", "inner_edge", "outward")}
                  for name, xs in groups.items()}
    laws = scan_laws(runs)
    figs = [plot_reynolds_scan(config, runs)]
    if holding_main:
        figs.append(plot_fig1(config, [holding_main[len(holding_main) // 2]],
                              name="fig1_reynolds.png"))
    text = []
    for name, xs in groups.items():
        iv = intervals[name]
        text.append(f"{name}: " + " | ".join(_scan_text(xs, statement)) + ". Interval where "
                    "the statement holds: " + ("; ".join(
                        f"Re {i['reynolds'][0]:.3g}-{i['reynolds'][1]:.3g} (G M "
                        f"{i['gm'][0]:.3g}-{i['gm'][1]:.3g} at nu = 2.5e-4; nu "
                        f"{i['nu_at_gm1'][0]:.3g}-{i['nu_at_gm1'][1]:.3g} at G M = 1)" for i in iv)
                        or "none") + ". Each part alone holds for: " + "; ".join(
                            f"{part} " + (", ".join(f"Re {i['reynolds'][0]:.3g}-"
                                                    f"{i['reynolds'][1]:.3g}" for i in ivs)
                                          or "none")
                            for part, ivs in parts_held[name].items()))
    conv_text = "none (no run of the main configuration breaks up)" if not conv else (
        f"at Re {conv['base']['reynolds']:.3g} ({s['convergence_rings']} rings): " + "; ".join(
            f"{k}: L1 > 0.05 at {_fmt(v['first_above']['0.05']['revolutions'])} rev, ring 0 "
            f"breaks at {_fmt(v['onsets']['0.1'][0])} rev, statement "
            f"{'holds' if statement(v) else 'fails'}" for k, v in conv.items()))
    value_iv = intervals.get(main, [])
    value = (f"{main}: the statement holds for " + "; ".join(
        f"Re {i['reynolds'][0]:.3g}-{i['reynolds'][1]:.3g} (G M {i['gm'][0]:.3g}-{i['gm'][1]:.3g}"
        f" at the printed nu)" for i in value_iv) if value_iv else
        f"{main}: the statement holds at no Reynolds number of the scan (Re "
        f"{min(x['reynolds'] for x in runs):.3g}-{max(x['reynolds'] for x in runs):.3g})")
    return Claim(
        id="fig1_reynolds",
        claim="For some G M (the paper never gives it; equivalently some Reynolds number "
              "r1^2 Omega(r1)/nu) the SPH annulus follows the exact solution until its inner "
              "edge breaks up after ten revolutions at r1, the break-up marching outward",
        paper_value="nu = 2.5e-4, r1..r2 = 0.80..0.90; G M and the time unit not stated; "
                    "agreement until the inner-edge break-up after ten revolutions",
        toolkit_value=value,
        verdict=verdict,
        evidence=(f"Mode {config.mode}. Re = sqrt(G M r1)/nu scanned at the printed nu as G M = "
                  f"K^2 (Re = K x {runs[0]['reynolds'] / runs[0]['reynolds_factor']:.4g}); each "
                  f"run to {s['revolutions']:g} revolutions at r1 or until every ring's scatter "
                  "exceeds dr. Runs: " + " || ".join(text) + ". Laws: "
                  + " || ".join(_law_text(n, v) for n, v in laws["configurations"].items())
                  + ". Convergence " + conv_text + ". Verdict rule: " + rule.describe() + "."
                  + cannot_fail_sentence(falsified) + " Mutations: " + falsified["mutation"]
                  + "."),
        **flag_fields(falsified),
        data={"series": series_data(runs), "rule": rule.describe(),
              "falsification": falsified,
              "reproduces": {configuration_name(x) + f" Re {x['reynolds']:.4g}": x["reproduces"]
                             for x in runs},
              "parts": {configuration_name(x) + f" Re {x['reynolds']:.4g}": statement.parts(x)
                        for x in runs},
              "table": [run_summary(x) for x in runs], "laws": laws, "intervals": intervals,
              "part_intervals": parts_held,
              "convergence_reynolds_factor": factor,
              "convergence": {k: run_summary(v) | {"holds": statement(v)}
                              for k, v in conv.items()},
              "variants_hold": variants_hold},
        figures=tuple(figs),
    )


def _continuum(config, run, zeta_over_nu):
    """The continuum spectrum for ``run``'s nu and G M at ``zeta_over_nu``, once per
    ledger (``config.cache``); None without the solver."""
    key = ("continuum_spectrum", float(run["gm"]), float(run["nu"]), float(zeta_over_nu))
    if key not in config.cache:
        config.cache[key] = continuum_spectrum(run, zeta_over_nu)
    return config.cache[key]


def _spectrum_data(continuum):
    return None if continuum is None else [
        {"m": int(g.m), "rate": float(g.rate),
         "rate_per_rev_r1": float(getattr(g, "rate_per_rev_r1", float("nan"))),
         "r_peak": float(getattr(g, "r_peak", float("nan")))} for g in continuum]


def _resolutions(runs, conv, factor, more_rings):
    """The fixed-h runs at the main h and the convergence Reynolds factor, one per ring
    number: the scan's, and the convergence check's run at ``more_rings`` rings."""
    out = {}
    for x in runs:
        if (not x.get("skipped") and x["smoothing"] == "fixed" and x["h_over_dr"] == MAIN_H
                and x["reynolds_factor"] == factor):
            out.setdefault(x["n_rings"], x)
    more = conv.get(f"{more_rings} rings")
    if more is not None and not more.get("skipped"):
        out.setdefault(more["n_rings"], more)
    return dict(sorted(out.items()))


def _growth_text(n, g):
    if g is None:
        return f"{n} rings: no lattice spectrum in the records"
    f = g["fit"]
    head = (f"{n} rings: ring 0's mode k = {g['k']} of n0 = {g['n0']} (k/n {g['k_over_n']:.3f}, "
            f"wavelength {g['wavelength_spacings']:.2f} particle spacings)")
    if f is None:
        return head + ", no exponential phase"
    s2 = g["section2"]
    lw = "; ".join(f"ring {w['ring']} m = {w['m']} " + (
        f"{w['fit']['rate'] / g['rate']:.2f}x the lattice rate" if w["fit"] else "not growing")
        for w in g["long_waves"])
    return (head + f", rate {g['rate']:.4g}/time ({g['efolding_revolutions']:.3f} rev per "
            f"e-fold at r1, fit over {f['window'][0] / g['period_r1']:.2f}-"
            f"{f['window'][1] / g['period_r1']:.2f} rev, {f['efolds']:.1f} e-folds, {f['samples']} "
            f"samples, residual {f['residual_rms']:.3f}, stderr {f['rate_stderr']:.2g}); seed "
            f"{g['seed_dr']:.2g} dr at the phase start ({g['seed_t0_dr']:.2g} dr extrapolated "
            f"to t = 0), steady lattice response k = {g['steady']['k'] if g['steady'] else '-'} "
            f"at {g['steady']['amplitude_dr'] if g['steady'] else float('nan'):.2g} dr; epsilon "
            f"{g['epsilon']:.3f} (isolated ring {g['epsilon_isolated']:.3f}); section 2 at k: "
            f"{s2['coupled']['rate']:.4g} coupled ({s2['coupled_over_measured']:.2f}x measured), "
            f"{s2['isolated']['rate']:.4g} isolated; long waves: {lw}; first envelope to "
            f"{'saturate' if g['place'] is not None else '-'}: ring {g['place']}, first to "
            f"break: ring(s) {','.join(str(r) for r in g['first_breakup_rings']) or '-'}")


def claim_breakup_origin(config):
    """``breakup_origin``: the inner-edge break-up is an artifact of the method.

    Examples
    --------
    The tiny framework runs (3 rings, 0.3 revolutions) do not break up, so there is no
    answer:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.reynolds import claim_breakup_origin
    >>> claim = claim_breakup_origin(LedgerConfig(tiny=True, out=tempfile.mkdtemp(),
    ...                                           progress=False))
    >>> claim.data["answer"], claim.verdict
    ('undetermined', 'not reproduced')
    """
    from ringtheory.claims.annulus_plots import plot_breakup_snapshot

    s = reynolds_settings(config)
    statement = PrintedStatement()
    runs = _reproduces(scan_series(config), statement)
    factor = convergence_reynolds(runs, s["main_rings"])
    method = tuple(f"cut {c:g}h" for c in (3.0, 4.0)) + ("unstaggered", "phase seed 1",
                                                         SHIFTED_VARIANT)
    shift_rule = OnsetShift(method)
    rule = BreakupOrigin()
    expl = [{"configuration": configuration_name(x), "reynolds": x["reynolds"],
             **(explanations(x) or {"breakup_revolutions": None})} for x in runs]
    growth, measured, continuum = {}, {}, None
    if factor is None:
        shift, moved, tol, conv = UNDETERMINED, [], None, {}
    else:
        chosen = next(x for x in runs if x["n_rings"] == s["main_rings"]
                      and x["smoothing"] == "fixed" and x["h_over_dr"] == MAIN_H
                      and x["reynolds_factor"] == factor)
        conv = convergence_runs(config, factor, s["convergence_rings"], s["more_rings"],
                                full_statement=bool(chosen["reproduces"]))
        tol = shift_tolerance(conv["base"], conv["dt/2"])
        shift, moved = shift_rule.answer(conv["base"], conv, tol,
                                         conv[f"{s['more_rings']} rings"])
        for n, x in _resolutions(runs, conv, factor, s["more_rings"]).items():
            growth[n] = edge_growth(x)
            measured[n] = growth_measurement(growth[n])
        continuum = _continuum(config, conv["base"], rule.zeta_over_nu)
    answer, per = rule.answer(measured, continuum) if measured else (UNDETERMINED, {})
    verdict = rule(answer)
    falsified = rule.falsification(measured, continuum, verdict=rule.of_evidence)
    # a continuum mode's rate does not depend on the resolution; the lattice mode's does
    got = [(n, m["rate"]) for n, m in measured.items() if m]
    by_rings = power_law([n for n, _ in got], [r for _, r in got])
    conv_expl = {k: explanations(v) for k, v in conv.items()}
    broke = [e for e in expl if e["breakup_revolutions"] is not None]
    support = {name: sum(name in e["supported"] for e in broke)
               for name in (LINEAR_EXPLANATION, COUPLING_EXPLANATION)}
    previous = sum(bool(e.get("previous_linear") and e["previous_linear"]["consistent"])
                   for e in broke)
    # does the break-up scale as the section-2 prediction does across Re?
    tracking = {}
    for name in {e["configuration"] for e in broke}:
        pts = [(e["linear"]["predicted_revolutions"], e["breakup_revolutions"]) for e in broke
               if e["configuration"] == name and e["linear"]
               and e["linear"]["predicted_revolutions"]]
        fit = power_law([a for a, _ in pts], [b for _, b in pts])
        ratios = [b / a for a, b in pts]
        tracking[name] = {"fit": fit, "ratio_range": [min(ratios), max(ratios)] if ratios
                          else None}
    lines = []
    for e in expl:
        if e["breakup_revolutions"] is None:
            lines.append(f"{e['configuration']} Re {e['reynolds']:.3g}: no break-up")
            continue
        lin, cp, old = e["linear"], e["coupling"], e.get("previous_linear")
        lines.append(
            f"{e['configuration']} Re {e['reynolds']:.3g}: breaks at "
            f"{e['breakup_revolutions']:.2f} rev; section 2 with the neighbours: "
            + ("no lattice spectrum recorded" if lin is None else
               f"k = {lin['k']} (k/n {lin['k_over_n']:.2f}), epsilon {lin['epsilon']:.3f}, "
               + ("no exponential phase" if lin["seed_dr"] is None else
                  f"e-folding {_fmt(lin['efolding_revolutions'], 3)} rev over the phase "
                  f"(measured {_fmt(lin['measured_efolding_revolutions'], 3)})")
               + f"; from the mode's {lin['first_amplitude_dr']:.2g} dr at the first sample "
               f"(steady response {_g(lin['steady_dr'])} dr) at every sample's measured "
               f"epsilon predicts {_fmt(lin['predicted_revolutions'])} rev (measured/predicted "
               f"{_fmt(lin['ratio'])}"
               + ("" if lin["seed_dr"] is None else
                  f"; from the phase start {lin['seed_dr']:.2g} dr at "
                  f"{lin['seed_revolutions']:.2f} rev: {_fmt(lin['phase_predicted_revolutions'])}")
               + ")")
            + ("" if old is None else
               f"; before (isolated ring from the total scatter {old['seed_scatter_dr']:.2g} dr): "
               f"{_fmt(old['predicted_revolutions'])}-{_fmt(old['predicted_latest_revolutions'])}"
               f" rev, {'consistent' if old['consistent'] else 'inconsistent'}")
            + f"; gap 0-1 > 2h at {_fmt(cp['gap_over_2h_revolutions'])} rev "
            + ("(before the break-up)" if cp["before_breakup"] else "(not before the break-up)")
            + "; supported: " + (", ".join(e["supported"]) or "neither"))
    conv_text = ("no convergence runs (no break-up in the main configuration)" if not conv else
                 f"at Re {conv['base']['reynolds']:.3g}, {s['convergence_rings']} rings: "
                 + ", ".join(f"{k} {_fmt(v['onsets']['0.1'][0])} rev" for k, v in conv.items())
                 + f"; tolerance {_fmt(tol and 100 * tol, 1)} %; moved with: "
                 + (", ".join(moved) or "none") + f" (reading: {shift})")
    modes = _modes(continuum)
    cont_text = ("not computed (ringtheory.global_modes is not available), so the rule cannot "
                 "answer" if modes is None else
                 f"zeta = {rule.zeta_over_nu:g} nu at G M {conv['base']['gm']:.4g}: "
                 + ", ".join(f"m = {m} {r:.3g}/time" for m, r in modes))
    per_text = "; ".join(
        f"{n} rings: " + ("-" if p is None else
                          f"continuum quiet {p['continuum_quiet']}, lattice {p['lattice']}, "
                          f"section 2 {p['section2']}, continuum match {p['match'] or 'none'}")
        for n, p in per.items())
    return Claim(
        id="breakup_origin",
        claim="The inner-edge break-up is an artifact of the numerical method (section 4: the SPH "
              "viscous prescription on discrete rings is unphysical; section 2: an isolated SPH "
              "ring is viscously unstable), not a genuine instability of the disk",
        paper_value="'One would like to know if this is a genuine instability or an artifact of "
                    "the numerical method' (section 1): a partial answer from the single-ring "
                    "analysis; 'unphysical' (section 4)",
        toolkit_value=answer + (" (SPH mode k/n " + ", ".join(
            f"{n} rings {m['k_over_n']:.2f}" for n, m in measured.items() if m) + ")"
            if any(measured.values()) else ""),
        verdict=verdict,
        evidence=(f"Mode {config.mode}. Growth of ring 0's perturbation at the convergence "
                  f"Reynolds number (from each run's lattice spectrum of ring 0): "
                  + ("; ".join(_growth_text(n, g) for n, g in growth.items()) or "none")
                  + (f". The SPH rate against the ring number at this Re: ~ n_rings^"
                     f"{by_rings['exponent']:.2f} over {by_rings['points']} resolutions (a "
                     "continuum mode's rate would not move with the resolution)"
                     if by_rings else "")
                  + ". Continuum: " + cont_text + ". Per resolution: " + (per_text or "-")
                  + ". Explanations for every run that breaks up: "
                  + "; ".join(lines) + ". Of the " + str(len(broke)) + " runs that break up, "
                  + ", ".join(f"{v} support the {k}" for k, v in support.items())
                  + f" (the section-2 timing counts within {LINEAR_MARGIN[0]:g}x-"
                  f"{LINEAR_MARGIN[1]:g}x of its time; coupling when the gap passed 2h "
                  f"no later than the break-up); before the growth was measured, {previous} "
                  "supported the isolated ring's instability seeded with ring 0's total "
                  "scatter: that scatter is mostly the steady lattice response (k = 6), "
                  "orders of magnitude above the growing mode's own amplitude, and the "
                  "isolated ring's rate is faster than the coupled ring's, so that reading "
                  "predicted break-ups far too early. "
                  "Measured against the section-2 time across Re: " + ("; ".join(
                      f"{n}: ratio {v['ratio_range'][0]:.2f}-{v['ratio_range'][1]:.2f}"
                      + (f", measured ~ predicted^{v['fit']['exponent']:.2f}" if v["fit"]
                         else "") for n, v in sorted(tracking.items()) if v["ratio_range"])
                      or "-")
                  + ". Onset shift with the method's parameters (evidence, not the rule: it "
                  "cannot answer 'genuine' for an instability seeded by the method's noise): "
                  + conv_text + ". " + rule.sentence() + cannot_fail_sentence(falsified)
                  + " Mutations: " + falsified["mutation"] + "."),
        **flag_fields(falsified),
        data={"answer": answer, "per_resolution": per, "measured": measured,
              "falsification": falsified,
              "rate_against_rings": by_rings,
              "growth": growth, "continuum": _spectrum_data(continuum),
              "onset_shift": {"answer": shift, "moved_with": moved, "tolerance": tol,
                              "rule": shift_rule.describe()},
              "support": support, "support_before": previous,
              "linear_tracking": tracking,
              "convergence_reynolds_factor": factor, "rule": rule.describe(),
              "explanations": expl, "convergence_explanations": conv_expl,
              "convergence": {k: run_summary(v) for k, v in conv.items()}},
        figures=(plot_breakup_snapshot(config, [conv["base"]], name="breakup_origin_xy.png"),
                 *_growth_figure(config, conv["base"], measured, continuum))
        if conv else (),
    )


#: the continuum stresses the growth figure compares (2D convention): the SPH operator's,
#: Navier-Stokes with no bulk viscosity in the 3D convention, and no bulk in the 2D one
FIGURE_STRESSES = (("zeta = 2 nu (SPH operator)", SPH_ZETA_OVER_NU),
                   ("zeta = nu/3 (Navier-Stokes)", NAVIER_STOKES_ZETA_OVER_NU),
                   ("zeta = 0", 0.0))


def _growth_figure(config, run, measured, continuum):
    """``breakup_origin_growth.png``: the continuum's growth rate against m for each stress
    of :data:`FIGURE_STRESSES` at the convergence Reynolds number, with the SPH modes
    measured at each resolution (k, rate) on it; nothing without the solver."""
    if continuum is None:
        return ()
    from ringtheory.global_modes import plot_growth_spectrum
    from ringtheory.model import rotation_period

    spectra = {label: _continuum(config, run, z) for label, z in FIGURE_STRESSES}
    if any(v is None for v in spectra.values()):
        return ()
    period = rotation_period(ANNULUS.r1, gm=float(run["gm"]))
    points = [(m["k"], m["rate"] * period) for m in measured.values() if m]
    path = plot_growth_spectrum(
        spectra, sph_points=points, path=config.out / "breakup_origin_growth.png",
        title=f"Continuum global modes (frozen Gaussian) and the SPH inner-edge modes, "
              f"Re {run['reynolds']:.3g}")
    return (path.name,)


def claim_lyubarskij_spiral(config):
    """``lyubarskij_spiral``: the paper's pointer to Lyubarskij et al. (1994), tested in the
    continuum: a spiral (m >= 1) viscous instability of the annulus for the SPH operator's
    stress (zeta = 2 nu), and for the Navier-Stokes one (zeta = nu / 3).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.reynolds import claim_lyubarskij_spiral
    >>> claim = claim_lyubarskij_spiral(LedgerConfig(tiny=True, out=tempfile.mkdtemp(),
    ...                                              progress=False))
    >>> claim.id, claim.data["rule"] in claim.evidence
    ('lyubarskij_spiral', True)
    """
    rule = SpiralPresent()
    runs = [x for x in scan_series(config) if not x.get("skipped")]
    by_gm = {}
    for x in runs:
        by_gm.setdefault(float(x["gm"]), x)
    stresses = {"SPH (zeta = 2 nu)": SPH_ZETA_OVER_NU,
                "Navier-Stokes (zeta = nu/3)": NAVIER_STOKES_ZETA_OVER_NU}
    table, present = {}, {}
    for name, zeta in stresses.items():
        rows = []
        for gm, x in sorted(by_gm.items()):
            cont = _continuum(config, x, zeta)
            spreading = 3.0 * x["nu"] / ANNULUS.l ** 2
            modes = _modes(cont)
            fastest = max(modes, key=lambda mr: mr[1]) if modes else None
            rows.append({"reynolds": x["reynolds"], "gm": gm, "spreading_rate": spreading,
                         "present": rule.present(cont, spreading),
                         "fastest": None if fastest is None else list(fastest),
                         "spectrum": _spectrum_data(cont)})
        table[name] = rows
        got = [r["present"] for r in rows]
        present[name] = None if any(g is None for g in got) or not got else any(got)
    sph = present["SPH (zeta = 2 nu)"]
    verdict = rule(sph)
    falsified = rule.falsification(sph)

    def said(v):
        return "not computed" if v is None else ("present" if v else "absent")

    text = "; ".join(
        f"{name}: " + ", ".join(
            f"Re {r['reynolds']:.3g}: " + ("-" if r["fastest"] is None else
                                           f"fastest m = {r['fastest'][0]} at "
                                           f"{r['fastest'][1]:.3g}/time vs spreading "
                                           f"{r['spreading_rate']:.3g}/time")
            for r in rows) for name, rows in table.items())
    return Claim(
        id="lyubarskij_spiral",
        claim="The annulus's inner-edge instability 'may have the same origin as the instability "
              "of initially axisymmetric viscous disks discussed by Lyubarskij et al. (1994)': a "
              "spiral (non-axisymmetric, m >= 1) viscous instability exists in the continuum "
              "that the SPH viscosity discretises",
        paper_value="'This instability may have the same origin as the instability of initially "
                    "axisymmetric viscous disks discussed by Lyubarskij et al. (1994)' (abstract, "
                    "section 4)",
        toolkit_value="; ".join(f"{name}: {said(v)}" for name, v in present.items()),
        verdict=verdict,
        evidence=(f"Mode {config.mode}. Continuum global modes (frozen initial Gaussian, m = "
                  "1-16, constant nu) at every G M of the Reynolds scan: " + text
                  + ". Whether the SPH break-up is that mode (its m and rate) is "
                  "breakup_origin's question. " + rule.sentence()
                  + cannot_fail_sentence(falsified)),
        **flag_fields(falsified),
        data={"present": present, "table": table, "rule": rule.describe(),
              "falsification": falsified},
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("fig1_reynolds", claim_fig1_reynolds), ("breakup_origin", claim_breakup_origin),
          ("lyubarskij_spiral", claim_lyubarskij_spiral))
