"""Is the annulus's inner-edge break-up time a property of the model, or of its kernel cut?

The paper's Gaussian kernel has no stated cut; every SPH code cuts it
somewhere.  A truncated Gaussian jumps by ``e^{-R^2}`` of its peak at the cut
``R h``, so a pair crossing the cut gives the particles a kick of that
relative size.  If the inner-edge break-up grows from such kicks, its time
depends on R (a smaller seed needs more e-folds), until the seed falls below
round-off.  :func:`claim_breakup_kernel_cut` reads the innermost ring's break-up time
against the cut, measured with the fixed-h annulus of the ``inner_edge_onset`` claim
(h = :data:`~ringtheory.experiments.annulus.MAIN_H` dr) by the experiment
:mod:`ringtheory.experiments.annulus_cut`, and applies
that claim's rule (inner edge within a factor
:data:`~ringtheory.claims.annulus.ONSET_FACTOR` of ten revolutions, at both
:data:`~ringtheory.claims.annulus.INNER_EDGE_THRESHOLDS`) to the break-up time
the cut no longer changes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringtheory.checks.rules import criterion
from ringtheory.claims import Claim
from ringtheory.claims.annulus import (
    INNER_EDGE_THRESHOLDS,
    ONSET_FACTOR,
    onset_window,
)
from ringtheory.claims.rules import Mutation, Rule, cannot_fail_sentence, flag_fields
from ringtheory.experiments.annulus import MAIN_H
from ringtheory.experiments.annulus_cut import (
    LINEAR_AMPLITUDE,
    SAMPLE_REVOLUTIONS,
    cut_runs,
    cut_settings,
)
from ringtheory.paper_setup import ANNULUS

__all__ = ["KernelCutRule", "ROUNDOFF_JUMP", "RATE_RTOL", "SEED_EXPONENT", "claim_breakup_kernel_cut",
           "converged_onset", "cut_readings", "kernel_cut_verdict"]

#: a cut's jump e^{-R^2} below this cannot be told from round-off: ring 0's growing mode
#: starts at ~1.5e-15 dr at 6 and 7h (and ~8e-3 e^{-R^2} dr above it), i.e. at the jump of
#: a ~5.5h cut; 1e-14 keeps 3-5h and leaves out 6h (2.3e-16)
ROUNDOFF_JUMP = 1e-14
#: the growing mode's rate is "converged in the cut" when every cut's fitted rate is within
#: this fraction of the largest cut's: the mode picked at the break-up differs from cut to
#: cut (m = 120-168 at 7 rings, all in the fast band), and single modes' least-squares
#: rates over the common window scatter by up to 12 % (7.25-8.12 per revolution)
RATE_RTOL = 0.15
#: the seed "follows the cut" when, over the cuts above round-off, ln(seed) falls with R^2
#: at least half as fast as the jump e^{-R^2} itself (seed ~ e^{-p R^2}, p >= 0.5); a seed
#: that is the model's own (not the cut's) has p ~ 0
SEED_EXPONENT = 0.5


def _cut_kernel_runs(runs):
    """The runs of the sharply cut kernel (the convergence series), increasing cut."""
    return [r for r in runs if r.get("kernel", "cut") == "cut"]


def converged_onset(runs, threshold, tolerance):
    """The break-up time the cut no longer changes, or None.

    ``runs`` (increasing cut) each carry ``onsets``; converged if the two largest
    cuts' ring-0 onsets at ``threshold`` both exist and differ by at most
    ``tolerance`` revolutions; the value is the largest cut's.  Runs of the shifted
    kernel (``kernel="shifted"``) are not part of the series.

    Examples
    --------
    Made-up ring-0 onsets (revolutions) at three increasing cuts:

    >>> from ringtheory.claims.annulus_cut import converged_onset
    >>> runs = [{"onsets": {"0.1": 9.0}}, {"onsets": {"0.1": 10.0}}, {"onsets": {"0.1": 10.1}}]
    >>> converged_onset(runs, 0.1, tolerance=0.2)
    10.1
    >>> converged_onset(runs[:2], 0.1, tolerance=0.2) is None        # still moving by 1
    True
    """
    a, b = (r["onsets"][f"{threshold:g}"] for r in _cut_kernel_runs(runs)[-2:])
    if a is None or b is None or abs(a - b) > tolerance:
        return None
    return b


def cut_readings(runs):
    """The growing mode's rate and seed read across the cuts (the cut kernel's runs).

    ``rates``: each cut's fitted rate (e-folds per revolution, :func:`~ringtheory.
    experiments.annulus_cut.growing_mode`), ``rate_spread``: the largest
    ``|rate / rate_of_largest_cut - 1|``; ``seed_exponent`` p: minus the least-squares
    slope of ``ln(seed)`` against R^2 over the cuts whose jump e^{-R^2} is above
    :data:`ROUNDOFF_JUMP` (None with fewer than two), so that ``seed ~ e^{-p R^2}``;
    ``roundoff_seeds``: the seeds (dr) of the cuts below it.

    Examples
    --------
    >>> import math
    >>> from ringtheory.claims.annulus_cut import cut_readings
    >>> runs = [{"cut": c, "growth": {"rate_per_rev": 7.3, "seed_dr": 8e-3 * math.exp(-c * c)}}
    ...         for c in (3.0, 4.0, 5.0)]
    >>> x = cut_readings(runs)
    >>> round(x["seed_exponent"], 6), x["rate_spread"]
    (1.0, 0.0)
    """
    cut = [r for r in _cut_kernel_runs(runs) if r.get("growth")]
    rates = [r["growth"]["rate_per_rev"] for r in cut]
    spread = (max(abs(x / rates[-1] - 1) for x in rates)
              if rates and rates[-1] > 0 else None)
    above = [(r["cut"] ** 2, math.log(r["growth"]["seed_dr"])) for r in cut
             if math.exp(-r["cut"] ** 2) > ROUNDOFF_JUMP and r["growth"]["seed_dr"] > 0]
    p = None
    if len(above) >= 2:
        x, y = np.array(above).T
        p = -float(np.polyfit(x, y, 1)[0])
    return {"cuts": [r["cut"] for r in cut], "rates": rates, "rate_spread": spread,
            "seed_exponent": p,
            "seeds": [r["growth"]["seed_dr"] for r in cut],
            "roundoff_seeds": [r["growth"]["seed_dr"] for r in cut
                               if math.exp(-r["cut"] ** 2) <= ROUNDOFF_JUMP]}


@dataclass(frozen=True)
class KernelCutRule(Rule):
    """``breakup_kernel_cut``: the break-up is the model's if its growth rate is converged in
    the cut, its seed is not the cut's jump, and the converged onset lies within a factor
    ``factor`` of ``revolutions`` at every threshold.

    The rate and the seed are read separately (:func:`cut_readings`): an onset that stops
    moving with the cut only because the seed reached round-off is set by the precision,
    not by the physics.

    Examples
    --------
    >>> import math
    >>> from ringtheory.claims.annulus_cut import KernelCutRule
    >>> rule = KernelCutRule(tolerance=0.1)
    >>> def runs(seed, rates=(7.3, 7.3)):
    ...     return [{"cut": c, "onsets": {"0.1": 10.0, "0.3": 11.0},
    ...              "growth": {"rate_per_rev": k, "seed_dr": seed(c)}}
    ...             for c, k in zip((3.0, 4.0), rates)]
    >>> own = runs(lambda c: 1e-9)                          # the same seed at every cut
    >>> cut = runs(lambda c: 8e-3 * math.exp(-c * c))       # the cut's jump
    >>> rule(own), rule(cut), rule(runs(lambda c: 1e-9, (7.3, 9.0)))
    ('confirmed', 'not reproduced', 'not reproduced')
    """

    tolerance: float
    thresholds: tuple = INNER_EDGE_THRESHOLDS
    revolutions: float = ANNULUS.breakup_revolutions
    factor: float = ONSET_FACTOR
    rate_rtol: float = RATE_RTOL
    seed_exponent: float = SEED_EXPONENT

    def describe(self):
        return ("confirmed if ring 0's growing mode grows at a rate converged in the cut "
                f"(every cut's fitted rate within {self.rate_rtol * 100:g} % of the largest "
                f"cut's), its seed is not the cut's jump (seed ~ e^(-p R^2) over the cuts "
                f"whose jump is above {ROUNDOFF_JUMP:g}, with p below {self.seed_exponent:g}), "
                "and at " + " and ".join(f"{t:g}" for t in self.thresholds)
                + f" dr the two largest cuts' onsets agree within {self.tolerance:g} "
                f"revolution (converged) and lie within a factor {self.factor:g} of "
                f"{self.revolutions:g} revolutions (the inner_edge_onset rule), else not "
                "reproduced")

    def tests(self, runs):
        """The three readings behind the verdict, by name."""
        x = cut_readings(runs)
        low, high = self.revolutions / self.factor, self.revolutions * self.factor

        def near(onset):
            return onset is not None and low <= onset <= high

        return {"rate_converged": x["rate_spread"] is not None
                and x["rate_spread"] <= self.rate_rtol,
                "seed_follows_cut": x["seed_exponent"] is not None
                and x["seed_exponent"] >= self.seed_exponent,
                "onset_converged_near": len(_cut_kernel_runs(runs)) >= 2 and all(
                    near(converged_onset(runs, thr, self.tolerance))
                    for thr in self.thresholds)}

    def __call__(self, runs):
        t = self.tests(runs)
        return criterion(t["rate_converged"] and not t["seed_follows_cut"]
                         and t["onset_converged_near"])

    def mutations(self):
        """One per test of :meth:`tests`, each where the paper would be wrong: the rate not
        converged (the cuts below the largest growing 30 % slower), the seed the cut's jump
        (every seed times e^(-R^2), so ln(seed) falls with R^2 one unit faster), the onset
        not converged (the largest cut's onsets moved by three tolerances) or not near ten
        revolutions (every onset halved); and every onset 30 % later or earlier (inside the
        factor-1.5 window, so these must not flip it)."""
        def scaled(f):
            return Mutation(f"break-up x {f:g} at every cut", lambda runs: (
                [dict(r, onsets={k: None if v is None else f * v
                                 for k, v in r["onsets"].items()}) for r in runs],))

        def moved(runs):
            cut = _cut_kernel_runs(runs)
            if not cut:
                return (runs,)
            last, shift = cut[-1], 3 * self.tolerance
            return ([dict(r, onsets={k: None if v is None else v + shift
                                     for k, v in r["onsets"].items()}) if r is last else r
                     for r in runs],)

        def growth(r, **change):
            g = r.get("growth")
            return dict(r, growth=dict(g, **{k: f(g) for k, f in change.items()})) if g else r

        def slower(runs):
            last = (_cut_kernel_runs(runs) or [None])[-1]
            return ([r if r is last else growth(r, rate_per_rev=lambda g: 0.7 * g["rate_per_rev"])
                     for r in runs],)

        def jump_seeded(runs):
            return ([growth(r, seed_dr=lambda g, c=r["cut"]: g["seed_dr"] * math.exp(-c * c))
                     for r in runs],)

        return (Mutation("the smaller cuts' growth rates x 0.7 (rate not converged)", slower),
                Mutation("every seed x e^(-R^2) (the seed follows the cut's jump)", jump_seeded),
                Mutation("the largest cut's onsets moved by 3 tolerances", moved),
                scaled(0.5), scaled(1.3), scaled(0.7))

    def reference(self):
        """Two made-up cuts (3h and 4h, jumps above round-off) of the model's own growing
        mode: one rate, one seed, and onsets agreeing at ten and eleven revolutions."""
        return ([{"cut": c, "kernel": "cut",
                  "onsets": {f"{t:g}": 10.0 + i for i, t in enumerate(self.thresholds)},
                  "growth": {"rate_per_rev": 7.3, "seed_dr": 1e-9}} for c in (3.0, 4.0)],)


def kernel_cut_verdict(runs, tolerance):
    """:class:`KernelCutRule` with the onset ``tolerance`` (revolutions) on ``runs``.

    Examples
    --------
    >>> from ringtheory.claims.annulus_cut import kernel_cut_verdict
    >>> g = {"rate_per_rev": 7.3, "seed_dr": 1e-9}
    >>> runs = [{"cut": 3.0 + k, "onsets": {"0.1": o, "0.3": o + 1}, "growth": g}
    ...         for k, o in enumerate((9.0, 10.0, 10.1))]
    >>> kernel_cut_verdict(runs, tolerance=0.2), kernel_cut_verdict(runs[:2], tolerance=0.2)
    ('confirmed', 'not reproduced')
    """
    return KernelCutRule(tolerance)(runs)


def _seed_slope(runs, threshold):
    """Least-squares d(onset)/d(R^2) over the cuts whose seed e^{-R^2} is above 1e-14."""
    pts = [(r["cut"] ** 2, r["onsets"][f"{threshold:g}"]) for r in _cut_kernel_runs(runs)
           if r["onsets"][f"{threshold:g}"] is not None
           and math.exp(-r["cut"] ** 2) > ROUNDOFF_JUMP]
    if len(pts) < 2:
        return None
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def _kernel_reading(run, cut_run, tolerance):
    """What a run of another kernel says beside the cut kernel's at the same cut."""
    low = f"{min(INNER_EDGE_THRESHOLDS):g}"
    a, b = run["onsets"][low], cut_run["onsets"][low]
    g, gc = run.get("growth"), cut_run.get("growth")
    what = {"shifted": "the density's jump (kernel 'shifted' removes it, keeps the gradient)",
            "shifted_force": "the pair force's jump (kernel 'shifted_force' removes it and the "
                             "density's)"}[run["kernel"]]
    if a is None or b is None or not (g and gc):
        return f"At {run['cut']:g}h, {what}: not decided (no break-up or no fit)."
    if abs(a - b) <= tolerance:
        return f"At {run['cut']:g}h, {what} is not the seed: the break-up does not move."
    return (f"At {run['cut']:g}h, {what} is a seed: without it the growing mode starts "
            f"{gc['seed_dr'] / g['seed_dr']:.2g} x lower and ring 0 breaks up "
            f"{a - b:+.2f} rev later.")


def claim_breakup_kernel_cut(config):
    """``breakup_kernel_cut``: the inner-edge break-up time against the kernel cut.

    Examples
    --------
    The tiny mode's runs are too short to break up:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.annulus_cut import claim_breakup_kernel_cut
    >>> claim = claim_breakup_kernel_cut(LedgerConfig(tiny=True, out=tempfile.mkdtemp(),
    ...                                               progress=False))
    >>> claim.id, claim.verdict
    ('breakup_kernel_cut', 'not reproduced')
    """
    s = cut_settings(config)
    nr = s["n_rings"]
    top = max(INNER_EDGE_THRESHOLDS)
    runs = cut_runs(config)
    tol = 2 * SAMPLE_REVOLUTIONS
    rule = KernelCutRule(tol)
    verdict = rule(runs)
    falsified = rule.falsification(runs)
    tests = rule.tests(runs)
    readings = cut_readings(runs)
    conv = {f"{thr:g}": converged_onset(runs, thr, tol) for thr in INNER_EDGE_THRESHOLDS}
    slope = _seed_slope(runs, min(INNER_EDGE_THRESHOLDS))

    def fmt(v):
        return "never" if v is None else f"{v:.2f}"

    def grown(r):
        g = r.get("growth")
        if not g:
            return "growing mode: too few samples"
        return (f"growing mode m = {g['m']}: {g['rate_per_rev']:.2f} e-folds per rev over "
                f"{g['window_rev'][0]:.2f}-{g['window_rev'][1]:.2f} rev, seed (fit at t = 0) "
                f"{g['seed_dr']:.1e} dr, first sample {g['first_dr']:.1e} dr")

    rows = "; ".join(
        f"{r['kernel']} kernel at {r['cut']:g}h (jump e^-R^2 = {r['seed']:.1e}): ring 0 at "
        + ", ".join(f"{thr} dr {fmt(v)} rev" for thr, v in r["onsets"].items())
        + f", {grown(r)} ({r['steps']} steps to {r['end_revolutions']:.2f} rev, "
        f"{r['wall_s']:.0f} s)"
        for r in runs)
    conv_txt = ", ".join(f"{thr} dr: " + ("not converged" if v is None else f"{v:.2f} rev")
                         for thr, v in conv.items())
    low = min(INNER_EDGE_THRESHOLDS)
    by_cut = {r["cut"]: r for r in runs if r["kernel"] == "cut"}

    def beside(r):
        c = by_cut.get(r["cut"])
        g, gc = r.get("growth"), (c or {}).get("growth")
        seeds = ("" if not (g and gc) else
                 f", seed {g['seed_dr']:.1e} against {gc['seed_dr']:.1e} dr "
                 f"({gc['seed_dr'] / g['seed_dr']:.2g} x smaller)")
        return (f"{r['kernel']} at {r['cut']:g}h: onset {fmt(r['onsets'][f'{low:g}'])} rev "
                f"against {fmt(c['onsets'][f'{low:g}'])} cut" + seeds) if c else ""

    shifted_txt = "; ".join(x for x in (beside(r) for r in runs if r["kernel"] != "cut") if x)
    p = readings["seed_exponent"]
    spread = readings["rate_spread"]
    reading = ("Read separately: the growing mode's rate "
               + ("is not measured" if spread is None else
                  f"spreads by {spread:.1%} over the cuts ("
                  + ", ".join(f"{k:.2f}" for k in readings["rates"]) + " per rev: "
                  + ("converged" if tests["rate_converged"] else "not converged") + ")")
               + "; its seed " + ("cannot be fitted" if p is None else
                                   f"scales as e^(-{p:.2f} R^2) over the cuts above round-off "
                                   + ("(it is the cut's jump)" if tests["seed_follows_cut"]
                                      else "(not the cut's jump)"))
               + (", and at the cuts below round-off it is "
                  + ", ".join(f"{x:.1e}" for x in readings["roundoff_seeds"])
                  + " dr: the onset stops moving with the cut because the seed is "
                  "float64 round-off, not because the break-up is the model's"
                  if readings["roundoff_seeds"] else "") + ". ")
    return Claim(
        id="breakup_kernel_cut",
        claim="The inner-edge break-up after about ten revolutions at r1 is a property of the "
              "SPH model of the annulus, not of where its Gaussian kernel is cut",
        paper_value="~10 revolutions at r1 (the paper states no kernel cut)",
        toolkit_value=(f"converged break-up time: {conv_txt}; growing-mode rate spread "
                       + ("-" if spread is None else f"{spread:.1%}") + ", seed ~ e^(-p R^2) "
                       "with p = " + ("-" if p is None else f"{p:.2f}")),
        verdict=verdict,
        evidence=(f"Mode {config.mode}: {nr} rings, fixed h = {MAIN_H:g} dr, the scene's other "
                  f"defaults, the kernel cut R h for R = "
                  + ", ".join(f"{c:g}" for c in s["cuts"])
                  + "".join(f", kernel '{k}' at R = " + ", ".join(f"{c:g}" for c in cuts)
                            for k, cuts in s["shifted_cuts"].items())
                  + f"; ring 0's rms radial scatter and its azimuthal modes sampled every "
                  f"{SAMPLE_REVOLUTIONS:g} revolution, each run ended once it reaches {top:g} "
                  f"dr or at {s['max_rev']:g} revolutions; the growing mode is ring 0's "
                  f"largest at its break-up, fitted (ln amplitude against t) over the runs' "
                  f"common linear stretch (to the first time any run's growing mode reaches "
                  f"{LINEAR_AMPLITUDE:g} dr). {rows}. "
                  + ("" if slope is None else
                     f"Over the cuts whose jump e^-R^2 is above {ROUNDOFF_JUMP:g} the onset grows "
                     f"by {slope:.3f} rev per unit R^2. ")
                  + reading
                  + ("" if not shifted_txt else
                     f"The other kernels at the same cut ({shifted_txt}). "
                     + " ".join(_kernel_reading(r, by_cut.get(r["cut"]), tol) for r in runs
                                if r["kernel"] != "cut" and by_cut.get(r["cut"])) + " ")
                  + rule.sentence() + cannot_fail_sentence(falsified)
                  + " Mutations: " + falsified["mutation"] + "."),
        **flag_fields(falsified),
        data={"n_rings": nr, "h_over_dr": MAIN_H, "runs": runs, "converged": conv,
              "falsification": falsified,
              "tolerance_revolutions": tol, "onset_slope_per_R2": slope,
              "readings": readings, "tests": tests,
              "thresholds_dr": list(INNER_EDGE_THRESHOLDS),
              "onset_window_revolutions": list(onset_window())},
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("breakup_kernel_cut", claim_breakup_kernel_cut),)
