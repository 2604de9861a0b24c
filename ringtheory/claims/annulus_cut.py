"""Is the annulus's inner-edge break-up time a property of the model, or of its kernel cut?

The paper's Gaussian kernel has no stated cut; every SPH code cuts it
somewhere.  A truncated Gaussian jumps by ``e^{-R^2}`` of its peak at the cut
``R h``, so a pair crossing the cut gives the particles a kick of that
relative size.  If the inner-edge break-up grows from such kicks, its time
depends on R (a smaller seed needs more e-folds), until the seed falls below
round-off.  :func:`claim_breakup_kernel_cut` reads the innermost ring's break-up time
against the cut, measured on the fixed-h annulus of the ``inner_edge_onset`` claim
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
    SAMPLE_REVOLUTIONS,
    cut_runs,
    cut_settings,
)
from ringtheory.paper_setup import ANNULUS

__all__ = ["KernelCutRule", "claim_breakup_kernel_cut", "converged_onset", "kernel_cut_verdict"]


def converged_onset(runs, threshold, tolerance):
    """The break-up time the cut no longer changes, or None.

    ``runs`` (increasing cut) each carry ``onsets``; converged if the two largest
    cuts' ring-0 onsets at ``threshold`` both exist and differ by at most
    ``tolerance`` revolutions; the value is the largest cut's.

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
    a, b = (r["onsets"][f"{threshold:g}"] for r in runs[-2:])
    if a is None or b is None or abs(a - b) > tolerance:
        return None
    return b


@dataclass(frozen=True)
class KernelCutRule(Rule):
    """``breakup_kernel_cut``: at every threshold the break-up time is converged in the cut
    (:func:`converged_onset` within ``tolerance`` revolutions) and lies within a factor
    ``factor`` of ``revolutions`` (the ``inner_edge_onset`` window).

    Examples
    --------
    >>> from ringtheory.claims.annulus_cut import KernelCutRule
    >>> rule = KernelCutRule(tolerance=0.1)
    >>> runs = [{"onsets": {"0.1": 10.0, "0.3": 11.0}}, {"onsets": {"0.1": 10.05, "0.3": 11.0}}]
    >>> rule(runs), rule(runs[:1]), "within 0.1 revolution" in rule.describe()
    ('confirmed', 'not reproduced', True)
    """

    tolerance: float
    thresholds: tuple = INNER_EDGE_THRESHOLDS
    revolutions: float = ANNULUS.breakup_revolutions
    factor: float = ONSET_FACTOR

    def describe(self):
        return ("confirmed if, at " + " and ".join(f"{t:g}" for t in self.thresholds)
                + f" dr, the two largest cuts' onsets agree within {self.tolerance:g} "
                f"revolution (converged) and the converged onset lies within a factor "
                f"{self.factor:g} of {self.revolutions:g} revolutions (the inner_edge_onset "
                "rule), else not reproduced")

    def __call__(self, runs):
        low, high = self.revolutions / self.factor, self.revolutions * self.factor

        def near(onset):
            return onset is not None and low <= onset <= high

        return criterion(len(runs) >= 2 and all(
            near(converged_onset(runs, thr, self.tolerance)) for thr in self.thresholds))

    def mutations(self):
        """The largest cut's onsets moved by three tolerances (the break-up not converged
        in the cut), and every onset at half the time, or 30 % later or earlier (inside the
        factor-1.5 window)."""
        def scaled(f):
            return Mutation(f"break-up x {f:g} at every cut", lambda runs: (
                [dict(r, onsets={k: None if v is None else f * v
                                 for k, v in r["onsets"].items()}) for r in runs],))

        def moved(runs):
            if not runs:
                return (runs,)
            last = runs[-1]
            shift = 3 * self.tolerance
            return (list(runs[:-1]) + [dict(last, onsets={
                k: None if v is None else v + shift for k, v in last["onsets"].items()})],)

        return (Mutation("the largest cut's onsets moved by 3 tolerances", moved),
                scaled(0.5), scaled(1.3), scaled(0.7))

    def reference(self):
        """Two made-up cuts whose onsets agree, at ten and eleven revolutions."""
        return ([{"onsets": {f"{t:g}": 10.0 + i for i, t in enumerate(self.thresholds)}},
                 {"onsets": {f"{t:g}": 10.0 + i for i, t in enumerate(self.thresholds)}}],)


def kernel_cut_verdict(runs, tolerance):
    """``confirmed`` if at every threshold the break-up time is converged in the cut and
    lies within a factor :data:`ONSET_FACTOR` of the paper's ten revolutions.

    Examples
    --------
    >>> from ringtheory.claims.annulus_cut import kernel_cut_verdict
    >>> runs = [{"onsets": {"0.1": 9.0, "0.3": 10.0}}, {"onsets": {"0.1": 10.0, "0.3": 11.0}},
    ...         {"onsets": {"0.1": 10.1, "0.3": 11.05}}]
    >>> kernel_cut_verdict(runs, tolerance=0.2), kernel_cut_verdict(runs[:2], tolerance=0.2)
    ('confirmed', 'not reproduced')
    """
    return KernelCutRule(tolerance)(runs)


def _seed_slope(runs, threshold):
    """Least-squares d(onset)/d(R^2) over the cuts whose seed e^{-R^2} is above 1e-14."""
    pts = [(r["cut"] ** 2, r["onsets"][f"{threshold:g}"]) for r in runs
           if r["onsets"][f"{threshold:g}"] is not None and math.exp(-r["cut"] ** 2) > 1e-14]
    if len(pts) < 2:
        return None
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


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
    verdict = kernel_cut_verdict(runs, tol)
    falsified = KernelCutRule(tol).falsification(runs)
    conv = {f"{thr:g}": converged_onset(runs, thr, tol) for thr in INNER_EDGE_THRESHOLDS}
    slope = _seed_slope(runs, min(INNER_EDGE_THRESHOLDS))

    def fmt(v):
        return "never" if v is None else f"{v:.2f}"

    rows = "; ".join(
        f"{r['cut']:g}h (seed e^-R^2 = {r['seed']:.1e}): ring 0 at "
        + ", ".join(f"{thr} dr {fmt(v)} rev" for thr, v in r["onsets"].items())
        + f" ({r['steps']} steps to {r['end_revolutions']:.2f} rev, {r['wall_s']:.0f} s)"
        for r in runs)
    conv_txt = ", ".join(f"{thr} dr: " + ("not converged" if v is None else f"{v:.2f} rev")
                         for thr, v in conv.items())
    return Claim(
        id="breakup_kernel_cut",
        claim="The inner-edge break-up after about ten revolutions at r1 is a property of the "
              "SPH model of the annulus, not of where its Gaussian kernel is cut",
        paper_value="~10 revolutions at r1 (the paper states no kernel cut)",
        toolkit_value=f"converged break-up time: {conv_txt}",
        verdict=verdict,
        evidence=(f"Mode {config.mode}: {nr} rings, fixed h = {MAIN_H:g} dr, the scene's other "
                  f"defaults, the kernel cut R h for R = "
                  + ", ".join(f"{c:g}" for c in s["cuts"])
                  + f"; ring 0's rms radial scatter sampled every {SAMPLE_REVOLUTIONS:g} "
                  f"revolution, each run ended once it reaches {top:g} dr or at "
                  f"{s['max_rev']:g} revolutions. {rows}. "
                  + ("" if slope is None else
                     f"Over the cuts whose jump e^-R^2 is above round-off the onset grows by "
                     f"{slope:.3f} rev per unit R^2, i.e. with ln(1/seed): the break-up grows "
                     "from the kicks of pairs crossing the cut, and its time is set by their "
                     "size until round-off takes over. ")
                  + KernelCutRule(tol).sentence() + cannot_fail_sentence(falsified)
                  + " Mutations: " + falsified["mutation"] + "."),
        **flag_fields(falsified),
        data={"n_rings": nr, "h_over_dr": MAIN_H, "runs": runs, "converged": conv,
              "falsification": falsified,
              "tolerance_revolutions": tol, "onset_slope_per_R2": slope,
              "thresholds_dr": list(INNER_EDGE_THRESHOLDS),
              "onset_window_revolutions": list(onset_window())},
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("breakup_kernel_cut", claim_breakup_kernel_cut),)
