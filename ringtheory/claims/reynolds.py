"""The annulus in its Reynolds number as ledger claims: the units question and the paper's own
question (genuine instability or artifact of the method?).

``fig1_reynolds``   the Fig. 1 statement as printed (agreement until an inner-edge
                    break-up after ten revolutions, marching outward) holds for some G M;
``breakup_origin``  the inner-edge break-up is the method's (discrete rings under SPH
                    viscosity, the paper's section-4 reading), not a genuine instability.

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
from ringtheory.criteria import INNER_EDGE_THRESHOLDS
from ringtheory.experiments.annulus import (
    BREAKUP_SCATTER,
    MAIN_H,
    breakup_pattern,
    onset_window,
    series_data,
)
from ringtheory.experiments.annulus_reynolds import (
    LINEAR_MARGIN,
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
from ringtheory.paper_setup import ANNULUS

__all__ = ["BreakupOrigin", "HoldsForSomeGM", "PrintedStatement", "claim_breakup_origin",
           "claim_fig1_reynolds"]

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
class BreakupOrigin(Rule):
    """``breakup_origin``: the break-up is the method's if it moves with a parameter of the
    method alone (the kernel cut, the ring lattice) by more than ``shift_tolerance``.

    Examples
    --------
    Ring 0 breaks up at 5 revolutions in the base run and at 7 with the 4h cut:

    >>> from ringtheory.claims.reynolds import BreakupOrigin
    >>> rule = BreakupOrigin(("cut 3h", "cut 4h"))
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
    method = tuple(f"cut {c:g}h" for c in (3.0, 4.0)) + ("unstaggered", "phase seed 1")
    rule = BreakupOrigin(method)
    expl = [{"configuration": configuration_name(x), "reynolds": x["reynolds"],
             **(explanations(x) or {"breakup_revolutions": None})} for x in runs]
    if factor is None:
        answer, moved, tol, conv = "undetermined", [], None, {}
    else:
        chosen = next(x for x in runs if x["n_rings"] == s["main_rings"]
                      and x["smoothing"] == "fixed" and x["h_over_dr"] == MAIN_H
                      and x["reynolds_factor"] == factor)
        conv = convergence_runs(config, factor, s["convergence_rings"], s["more_rings"],
                                full_statement=bool(chosen["reproduces"]))
        tol = shift_tolerance(conv["base"], conv["dt/2"])
        answer, moved = rule.answer(conv["base"], conv, tol, conv[f"{s['more_rings']} rings"])
    verdict = rule(answer)
    falsified = rule.falsification(answer)
    conv_expl = {k: explanations(v) for k, v in conv.items()}
    broke = [e for e in expl if e["breakup_revolutions"] is not None]
    support = {name: sum(name in e["supported"] for e in broke)
               for name in ("section-2 linear instability of the isolated ring",
                            "loss of coupling (gap > 2h)")}
    # does the break-up scale as the section-2 prediction does across Re (whatever its
    # factor)?  measured against predicted, log-log, per configuration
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
        lin, cp = e["linear"], e["coupling"]
        lines.append(
            f"{e['configuration']} Re {e['reynolds']:.3g}: breaks at "
            f"{e['breakup_revolutions']:.2f} rev; section 2: fastest k = "
            + ("-" if lin is None else
               f"{lin['fastest_k']}, g = {lin['g']:.3g}, e-folding {_fmt(lin['efolding_revolutions'], 3)} "
               f"rev, from {lin['seed_scatter_dr']:.2g} dr predicts {_fmt(lin['predicted_revolutions'])}"
               f"-{_fmt(lin['predicted_latest_revolutions'])} rev (measured/earliest "
               f"{_fmt(lin['ratio'])})")
            + f"; gap 0-1 > 2h at {_fmt(cp['gap_over_2h_revolutions'])} rev "
            + ("(before the break-up)" if cp["before_breakup"] else "(not before the break-up)")
            + (f"; ring 0 m = {e['lattice']['start']['m']} at the start, m = "
               f"{e['lattice']['breakup']['m']} at the break-up" if e["lattice"]["start"] else "")
            + "; supported: " + (", ".join(e["supported"]) or "neither"))
    conv_text = ("no convergence runs (no break-up in the main configuration)" if not conv else
                 f"at Re {conv['base']['reynolds']:.3g}, {s['convergence_rings']} rings: "
                 + ", ".join(f"{k} {_fmt(v['onsets']['0.1'][0])} rev" for k, v in conv.items())
                 + f"; tolerance {_fmt(tol and 100 * tol, 1)} %; moved with: "
                 + (", ".join(moved) or "none"))
    return Claim(
        id="breakup_origin",
        claim="The inner-edge break-up is an artifact of the numerical method (section 4: the SPH "
              "viscous prescription on discrete rings is unphysical; section 2: an isolated SPH "
              "ring is viscously unstable), not a genuine instability of the disk",
        paper_value="'One would like to know if this is a genuine instability or an artifact of "
                    "the numerical method' (section 1): a partial answer from the single-ring "
                    "analysis; 'unphysical' (section 4)",
        toolkit_value=answer + (f" (moves with {', '.join(moved)})" if moved else ""),
        verdict=verdict,
        evidence=(f"Mode {config.mode}. Explanations for every run that breaks up: "
                  + "; ".join(lines) + ". Of the " + str(len(broke)) + " runs that break up, "
                  + ", ".join(f"{v} support the {k}" for k, v in support.items())
                  + f" (the section-2 timing counts within {LINEAR_MARGIN[0]:g}x its earliest "
                  f"and {LINEAR_MARGIN[1]:g}x its latest time; coupling when the gap passed 2h "
                  "no later than the break-up). Measured against the section-2 earliest "
                  "time across Re: " + "; ".join(
                      f"{n}: ratio {v['ratio_range'][0]:.2f}-{v['ratio_range'][1]:.2f}"
                      + (f", measured ~ predicted^{v['fit']['exponent']:.2f}" if v["fit"]
                         else "") for n, v in sorted(tracking.items()) if v["ratio_range"])
                  + ". Convergence " + conv_text + ". Rule: "
                  + rule.describe() + "." + cannot_fail_sentence(falsified)),
        **flag_fields(falsified),
        data={"answer": answer, "moved_with": moved, "tolerance": tol, "support": support,
              "falsification": falsified,
              "linear_tracking": tracking,
              "convergence_reynolds_factor": factor, "rule": rule.describe(),
              "explanations": expl, "convergence_explanations": conv_expl,
              "convergence": {k: run_summary(v) for k, v in conv.items()}},
        figures=(plot_breakup_snapshot(config, [conv["base"]], name="breakup_origin_xy.png"),)
        if conv else (),
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("fig1_reynolds", claim_fig1_reynolds), ("breakup_origin", claim_breakup_origin))
