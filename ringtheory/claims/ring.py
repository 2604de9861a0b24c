"""The single ring of sections 2-3 as ledger claims: measured growth rates, noisy break-up, Fig. 2.

The runs, the measurements and the predictions beside them are the experiment
:mod:`ringtheory.experiments.ring`; here are the rules, the evidence and the figures.

* ``ring_growth_sph``: the SPH ring seeded with linear eigenmodes
  (:func:`ringtheory.growth_measurement.measure_growth`) grows at the rate of
  the dispersion relation (15); the first-order rate 3 g Phi (18) beside it.
* ``ring_onset``: a seeded ring breaks up when the linear prediction
  (:func:`ringtheory.spectrum.predict_onset`) says, and the noise-free ring seeded by
  its own set-up's round-off (float64 or float32) breaks up after about four periods.
* ``fig2``: the round-off-seeded ring at 0.2, 4.1 and 5.8 rotation periods.

The paper's ring: n = 200 at radius 0.9, alpha = 0.07, c = 0.05.  It states
epsilon ~ 4/9 but not h; the break-up runs use the h that gives epsilon = 4/9
(``ringtheory.lattice.h_for_epsilon``, 0.784 particle spacings); the growth
rates use h = 1 and 1.5 spacings.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringtheory.checks.rules import CONFIRMED, criterion, measurement
from ringtheory.claims import Claim
from ringtheory.claims.rules import Mutation, Rule, cannot_fail_sentence, flag_fields
from ringtheory.criteria import (
    ABOUT_FACTOR,
    FIG2_BROADENED_FRACTION,
    FIG2_GROWTH_FACTOR,
    GROWTH_RTOL,
    ONSET_RTOL,
    ONSET_WIDTH_OVER_H,
)
from ringtheory.experiments.ring import fig2_run, growth_table, onset_results
from ringtheory.model import ETA2_OVER_H2
from ringtheory.paper_setup import RING

__all__ = [
    "FIG2_RULE",
    "FIG2_ROUNDOFF_RULE",
    "Fig2Rule",
    "Fig2RoundoffRule",
    "GROWTH_RULE",
    "GrowthRule",
    "ONSET_RULE",
    "OnsetRule",
    "growth_verdict",
    "onset_verdict",
    "fig2_at_printed_times",
    "fig2_verdict",
    "claim_ring_growth",
    "claim_ring_onset",
    "claim_fig2",
]



def _ring_text():
    return f"n={RING.n}, a={RING.radius:g}, alpha={RING.alpha:g}, c={RING.c:g}"


# --------------------------------------------------------------------------------------
# linear growth rates
# --------------------------------------------------------------------------------------

def _plot_growth(config, rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ringtheory.spectrum import first_order_growth, growth_rates

    spacing = RING.dtheta * RING.radius
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for f, col in zip(sorted({r["h_factor"] for r in rows}), ("C0", "C1")):
        spec = growth_rates(RING.n, RING.radius, f * spacing, RING.alpha, RING.c, model="paper")
        kk = spec.k[1:]
        ax.loglog(kk, spec.growth_rate[1:], color=col, lw=1.2, label=f"(15), h = {f:g} spacing")
        ax.loglog(kk, first_order_growth(spec)[1:], color=col, lw=1, ls="--",
                  label=f"3 g Phi (18), h = {f:g}")
        sel = [r for r in rows if r["h_factor"] == f]
        ax.loglog([r["k"] for r in sel], [r["measured"] for r in sel], "o", color=col,
                  label=f"SPH measured, h = {f:g}")
    ax.set_xlabel("k")
    ax.set_ylabel("growth rate per code time")
    ax.set_title(f"Single ring ({_ring_text()}): linear growth")
    ax.legend(fontsize=7)
    name = "ring_growth_rates.png"
    fig.savefig(config.out / name, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return name


@dataclass(frozen=True)
class GrowthRule(Rule):
    """``ring_growth_sph``: the measured rates against (15) and the full linearisation.

    Examples
    --------
    >>> from ringtheory.claims.ring import GrowthRule
    >>> rule = GrowthRule(rtol=0.01)
    >>> rule([{"measured": 1.0, "paper": 1.005, "full": 0.999}]), rule.describe()[:46]
    ('confirmed', 'confirmed if every measured rate is within 1 %')
    """

    rtol: float = GROWTH_RTOL

    def describe(self):
        return (f"confirmed if every measured rate is within {self.rtol * 100:g} % of (15), "
                f"the paper's dispersion relation; corrected if only the full linearisation "
                f"is (its rates are then the correction); else not reproduced")

    def __call__(self, rows):
        worst_paper = max(abs(r["measured"] / r["paper"] - 1) for r in rows)
        worst_full = max(abs(r["measured"] / r["full"] - 1) for r in rows)
        return measurement(worst_paper <= self.rtol, worst_full <= self.rtol)

    def mutations(self):
        """Every measured growth rate 20 % lower or higher: (15) would then be wrong."""
        return tuple(Mutation(f"measured growth rates x {f:g}",
                              lambda rows, f=f: ([dict(r, measured=f * r["measured"])
                                                  for r in rows],))
                     for f in (0.8, 1.2))

    def reference(self):
        """One made-up rate exactly on (15) and the full linearisation."""
        return ([{"measured": 1.0, "paper": 1.0, "full": 1.0}],)


def _onset_deviation(row):
    """|measured / predicted - 1| of an onset row (inf if it never broke up)."""
    m = row["measured_periods"]
    return abs(m / row["predicted_periods"] - 1) if m else math.inf


@dataclass(frozen=True)
class OnsetRule(Rule):
    """``ring_onset``: each measured onset against the linear prediction from its seed, and
    the onset of the ring seeded only by its set-up's round-off against the printed one.

    The seeds are stated before the run (white noise of a given rms; the round-off of the
    noise-free lattice in float64 or float32, :func:`ringtheory.experiments.ring.roundoff_seed`),
    never fitted to the printed four periods.

    Examples
    --------
    >>> from ringtheory.claims.ring import OnsetRule
    >>> rule = OnsetRule()
    >>> rows = [{"measured_periods": 3.2, "predicted_periods": 3.23}]
    >>> f32 = {"precision": "float32", "measured_periods": 4.9, "predicted_periods": 5.0}
    >>> f64 = {"precision": "float64", "measured_periods": 12.6, "predicted_periods": 13.4}
    >>> rule(rows, [f64, f32]), rule(rows, [f64]), "2.67 .. 6" in rule.describe()
    ('confirmed', 'not reproduced', True)
    """

    rtol: float = ONSET_RTOL
    factor: float = ABOUT_FACTOR
    periods: float = RING.onset_periods

    @property
    def window(self):
        """The onsets (rotation periods) that count as "approximately" the printed one."""
        return self.periods / self.factor, self.periods * self.factor

    def describe(self):
        lo, hi = self.window
        return (f"confirmed if every measured onset (white-noise and round-off seeds) is within "
                f"{self.rtol * 100:g} % of the linear prediction from its seed, and the ring "
                f"seeded only by the round-off of its own set-up, in float64 or in float32 (the "
                f"paper does not state its precision), breaks up within a factor "
                f"{self.factor:g} of the printed {self.periods:g} periods ({lo:.3g} .. "
                f"{hi:.3g}), else not reproduced")

    def about(self, roundoff):
        """The precisions whose round-off-seeded ring breaks up within :attr:`window`."""
        lo, hi = self.window
        return [r["precision"] for r in roundoff
                if r["measured_periods"] is not None and lo <= r["measured_periods"] <= hi]

    def __call__(self, rows, roundoff):
        agree = all(_onset_deviation(r) <= self.rtol for r in [*rows, *roundoff])
        return criterion(agree and bool(self.about(roundoff)))

    def mutations(self):
        """Changes of the physics under which "about four periods" would be wrong, and of
        the SPH run against its prediction.

        The growth rate 20 % higher or lower: every onset, measured and predicted, divided
        by the factor (an onset is so many e-foldings of the growing modes); the round-off
        seed 10 times larger or smaller: each round-off onset, measured and predicted,
        earlier or later by ln 10 e-foldings of its fastest linear mode (``fastest_rate``,
        per rotation period); and the SPH onsets 20 % off their linear prediction (the
        measured onsets alone x 0.8 or x 1.2)."""
        def scale(r, f):
            return dict(r, **{k: None if r[k] is None else r[k] / f
                              for k in ("measured_periods", "predicted_periods")})

        def rate(f):
            return Mutation(f"growth rate x {f:g} (every onset and its prediction / {f:g})",
                            lambda rows, roundoff: ([scale(r, f) for r in rows],
                                                    [scale(r, f) for r in roundoff]))

        def shift(r, f):
            dt = -math.log(f) / r["fastest_rate"]
            return dict(r, **{k: None if r[k] is None else r[k] + dt
                              for k in ("measured_periods", "predicted_periods")})

        def seed(f):
            return Mutation(f"round-off seed x {f:g} (its onsets {'-' if f > 1 else '+'}"
                            f" ln 10 / the fastest rate)",
                            lambda rows, roundoff: (rows, [shift(r, f) for r in roundoff]))

        def sph(f):
            return Mutation(f"SPH onsets x {f:g} (off the linear prediction)",
                            lambda rows, roundoff: tuple(
                                [dict(r, measured_periods=None if r["measured_periods"] is None
                                      else f * r["measured_periods"]) for r in x]
                                for x in (rows, roundoff)))

        return (rate(1.2), rate(0.8), seed(10.0), seed(0.1), sph(1.2), sph(0.8))

    def reference(self):
        """Made-up onsets as the paper states them: a white-noise ring on its prediction
        and the float32 round-off ring at the printed four periods (fastest linear mode
        2.37 e-folds per period, as the paper's ring's), the float64 one at 13."""
        per = {"fastest_rate": 2.37}
        return ([{"measured_periods": 4.0, "predicted_periods": 4.0}],
                [{"precision": "float64", "measured_periods": 13.0, "predicted_periods": 13.0,
                  **per},
                 {"precision": "float32", "measured_periods": self.periods,
                  "predicted_periods": self.periods, **per}])


@dataclass(frozen=True)
class Fig2Rule(Rule):
    """``fig2``: the snapshots at the printed times, intact, broadened, then broadened
    significantly with eccentric orbits (:func:`fig2_verdict`).

    Examples
    --------
    >>> from ringtheory.claims.ring import Fig2Rule
    >>> rule = Fig2Rule()
    >>> rule([1e-4, 2e-3, 1e-2], [3e-4, 5e-4, 2e-3], 2.2e-3, (0.2, 4.1, 5.8))
    'confirmed'
    >>> "grows 4x" in Fig2Rule(growth=4.0).describe()
    True
    """

    periods: tuple = RING.fig2_periods
    broadened: float = FIG2_BROADENED_FRACTION
    growth: float = FIG2_GROWTH_FACTOR

    def describe(self):
        p = self.periods
        return (f"confirmed if the snapshots are at the printed {p[0]:g}, {p[1]:g} and "
                f"{p[2]:g} periods, the ring is narrower than the onset width at {p[0]:g} "
                f"periods, at least {self.broadened:g} of it at {p[1]:g}, its width grows "
                f"{self.growth:g}x or more from {p[1]:g} to {p[2]:g} periods and its rms "
                f"eccentricity is {self.growth:g}x or more the {p[0]:g}-period value (the "
                f"leapfrog's shadow-orbit floor, ~3e-4) at {p[2]:g}, else not reproduced")

    def __call__(self, width, ecc, onset_width, periods):
        w, e = list(width), list(ecc)
        if not fig2_at_printed_times(periods, w, e, self.periods):
            return criterion(False)
        return criterion(w[0] < onset_width <= w[1] / self.broadened
                         and w[2] >= self.growth * w[1] and e[2] >= self.growth * e[0])

    def mutations(self):
        """The break-up 30 % later or earlier (of the printed four periods): the width at
        the middle snapshot as it would be that much earlier or later on its growth, at the
        rate measured between the first two snapshots (no saturation assumed); and the seed
        10 times larger or smaller (the first two widths, still linear, scaled by it)."""
        shift = 0.3 * RING.onset_periods

        def later(sign):
            def apply(width, ecc, onset_width, periods):
                w = list(width)
                if len(w) < 2 or len(periods) < 2 or not (w[0] > 0 and w[1] > 0):
                    return width, ecc, onset_width, periods
                rate = math.log(w[1] / w[0]) / (periods[1] - periods[0])
                w[1] = w[1] * math.exp(-sign * rate * shift)
                return w, ecc, onset_width, periods
            return Mutation(f"break-up time {'+' if sign > 0 else '-'}30 % ("
                            f"{'+' if sign > 0 else '-'}{shift:g} periods)", apply)

        def noise(f):
            def apply(width, ecc, onset_width, periods):
                w = list(width)
                return [f * x if i < 2 else x for i, x in enumerate(w)], ecc, onset_width, periods
            return Mutation(f"seed x {f:g}", apply)

        return (later(1), later(-1), noise(10.0), noise(0.1))

    def reference(self):
        """Made-up snapshots as the paper describes them, at the printed times."""
        return ([1e-4, 2e-3, 1e-2], [3e-4, 5e-4, 2e-3], 2.2e-3, self.periods)


@dataclass(frozen=True)
class Fig2RoundoffRule(Rule):
    """``fig2`` over the round-off-seeded rings: :class:`Fig2Rule` on each precision's run.

    Examples
    --------
    >>> from ringtheory.claims.ring import Fig2RoundoffRule
    >>> rule = Fig2RoundoffRule()
    >>> good = ([1e-4, 2e-3, 1e-2], [3e-4, 5e-4, 2e-3])
    >>> late = ([1e-7, 3e-4, 1e-2], [3e-4, 2e-4, 2e-3])     # broadened only after 4.1
    >>> rule([late, good], 2.2e-3, (0.2, 4.1, 5.8)), rule([late], 2.2e-3, (0.2, 4.1, 5.8))
    ('confirmed', 'not reproduced')
    """

    single: Fig2Rule = Fig2Rule()

    def describe(self):
        return ("confirmed if, for the ring seeded by the round-off of its own set-up in "
                "float64 or in float32 (either), " + self.single.describe()[len("confirmed if "):])

    def __call__(self, runs, onset_width, periods):
        return criterion(any(self.single(w, e, onset_width, periods) == CONFIRMED
                             for w, e in runs))

    def mutations(self):
        """:class:`Fig2Rule`'s mutations (break-up +-30 %, seed x 10 and / 10) applied to
        every precision's run alike."""
        def lift(m):
            def apply(runs, onset_width, periods):
                out = [m(w, e, onset_width, periods)[:2] for w, e in runs]
                return out, onset_width, periods
            return Mutation(m.name, apply)

        return tuple(lift(m) for m in self.single.mutations())

    def reference(self):
        """One made-up run as the paper describes it (:meth:`Fig2Rule.reference`)."""
        w, e, onset_width, periods = self.single.reference()
        return ([(w, e)], onset_width, periods)


#: the rules of ``ring_growth_sph``, ``ring_onset`` and ``fig2``
GROWTH_RULE = GrowthRule()
ONSET_RULE = OnsetRule()
FIG2_RULE = Fig2Rule()
FIG2_ROUNDOFF_RULE = Fig2RoundoffRule(FIG2_RULE)


def growth_verdict(rows):
    """Verdict of the growth measurements: each row's ``measured`` against ``paper`` / ``full``.

    ``confirmed`` if every measured rate is within :data:`GROWTH_RTOL` of (15)
    (the paper's model), ``corrected`` if only the full linearisation is,
    ``not reproduced`` otherwise.

    Examples
    --------
    >>> from ringtheory.claims.ring import growth_verdict
    >>> growth_verdict([{"measured": 1.0, "paper": 1.005, "full": 0.999}])
    'confirmed'
    >>> growth_verdict([{"measured": 1.0, "paper": 1.05, "full": 0.999}])   # only "full" agrees
    'corrected'
    >>> growth_verdict([{"measured": 1.0, "paper": 1.05, "full": 1.05}])
    'not reproduced'
    """
    return GROWTH_RULE(rows)


def claim_ring_growth(config):
    """``ring_growth_sph``: SPH-measured growth rates against (15) and (18).

    Examples
    --------
    The tiny mode's two measurements take ~9 s; with them cached (made-up rates 0.2 %
    above (15), as in :func:`growth_table`) the claim only predicts and plots:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.engine import save_json
    >>> from ringtheory.claims.ring import claim_ring_growth
    >>> from ringtheory.paper_setup import RING
    >>> from ringtheory.spectrum import growth_rates
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> spec = growth_rates(RING.n, RING.radius, RING.dtheta * RING.radius, RING.alpha, RING.c,
    ...                     model="paper")
    >>> for k in (50, 100):
    ...     _ = save_json(config.run_dir / f"growth_n200_h1_k{k}.json",
    ...                   {"measured": 1.002 * float(spec.growth_rate[k]), "stderr": 1e-5})
    >>> claim = claim_ring_growth(config)
    >>> claim.id, claim.verdict, claim.figures
    ('ring_growth_sph', 'confirmed', ('ring_growth_rates.png',))
    """
    rows = growth_table(config)
    fig = _plot_growth(config, rows)
    dev_paper = [r["measured"] / r["paper"] - 1 for r in rows]
    dev_full = [r["measured"] / r["full"] - 1 for r in rows]
    dev_first = [r["first_order"] / r["full"] - 1 for r in rows]
    worst_paper = max(abs(d) for d in dev_paper)
    worst_full = max(abs(d) for d in dev_full)
    table = "; ".join(
        f"h={r['h_factor']:g}, k={r['k']}: measured {r['measured']:.6g} (+-{r['stderr']:.1g}), "
        f"(15) paper {r['paper']:.6g} ({dp:+.2e}), full {r['full']:.6g} ({df:+.2e}), "
        f"3gPhi {r['first_order']:.6g} ({d1:+.1%} vs exact)"
        for r, dp, df, d1 in zip(rows, dev_paper, dev_full, dev_first))
    verdict = growth_verdict(rows)
    falsified = GROWTH_RULE.falsification(rows)
    return Claim(
        id="ring_growth_sph",
        claim="Linear stability of the viscous SPH ring: the omega ~ gamma mode is unstable for "
              "every k, at the rate of the dispersion relation (15); the simulation confirms it",
        paper_value="unstable mode exp(3 g Phi t) (18) from (15); 'predictions confirmed by the "
                    "simulation'",
        toolkit_value=f"measured/(15) - 1 within {worst_paper:.2e} (model 'paper'), "
                      f"{worst_full:.2e} (model 'full'); first-order 3gPhi off by up to "
                      f"{max(abs(d) for d in dev_first):.0%}",
        verdict=verdict,
        evidence=(f"SPH ring {_ring_text()}, eta^2={ETA2_OVER_H2:g} h^2, seeded with the "
                  "eigenmode k at amplitude 1e-7, run for 0.5 + 3 predicted e-foldings with the "
                  "ring filtered back to modes 0, +-k every 10 e-foldings of the fastest mode "
                  "(round-off would otherwise seed k ~ 100 and swamp slow modes); rate = "
                  "least-squares slope of log|c_k|. " + table
                  + ". Both the paper's (15) (first term of (A4) dropped) and the full "
                  "linearisation agree with the measurement to 1 %: the dropped term changes the "
                  "rate by less than the measurement error here. The first-order 3 g Phi (18) is "
                  "good at long wavelength but overestimates the short-wavelength rates. "
                  + GROWTH_RULE.sentence() + cannot_fail_sentence(falsified)),
        data={"rows": rows, "falsification": falsified},
        figures=(fig,),
        **flag_fields(falsified),
    )


# --------------------------------------------------------------------------------------
# noise-seeded break-up and Fig. 2
# --------------------------------------------------------------------------------------

def onset_verdict(rows, roundoff):
    """:data:`ONSET_RULE` on the noise series ``rows`` and the round-off-seeded rings
    ``roundoff`` (each with ``measured_periods`` and ``predicted_periods``).

    Examples
    --------
    >>> from ringtheory.claims.ring import onset_verdict
    >>> rows = [{"measured_periods": 3.2, "predicted_periods": 3.23}]
    >>> f32 = {"precision": "float32", "measured_periods": 4.9, "predicted_periods": 5.0}
    >>> onset_verdict(rows, [f32])
    'confirmed'
    >>> onset_verdict(rows, [dict(f32, measured_periods=6.5, predicted_periods=6.6)])  # late
    'not reproduced'
    >>> onset_verdict([{"measured_periods": None, "predicted_periods": 4.0}], [f32])
    'not reproduced'
    """
    return ONSET_RULE(rows, roundoff)


def claim_ring_onset(config):
    """``ring_onset``: the ring's instability, seeded by its own round-off, sets in after
    ~4 rotation periods.

    Examples
    --------
    The tiny mode runs one ring at noise 1e-4 for 3 periods and the float32 set-up for 6
    (a few seconds; the float64 set-up, which needs 16, is left out):

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.ring import claim_ring_onset
    >>> claim = claim_ring_onset(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.id, claim.verdict
    ('ring_onset', 'confirmed')
    >>> [(r["precision"], round(r["measured_periods"], 1)) for r in claim.data["roundoff"]]
    [('float32', 4.9)]
    """
    res = onset_results(config)
    rows, roundoff = res["rows"], res["roundoff"]
    worst = max(_onset_deviation(r) for r in [*rows, *roundoff])
    table = "; ".join(
        f"noise {r['amplitude']:.3g} (seed {r['seed']}): measured "
        + ("never" if r["measured_periods"] is None else f"{r['measured_periods']:.3f}")
        + f", predicted {r['predicted_periods']:.3f} periods"
        for r in rows)

    def _onset(r):
        return "never" if r["measured_periods"] is None else f"{r['measured_periods']:.2f}"

    seeds = "; ".join(
        f"{r['precision']} set-up: round-off q rms {r['q_rms']:.2e}, sigma rms "
        f"{r['sigma_rms']:.2e} (velocities dq {r['dq_rms']:.1e}, dsigma {r['dsigma_rms']:.1e}, "
        f"left out of the prediction), power in the fastest modes (k = "
        f"{r['fast_band_k'][0]}..{r['fast_band_k'][1]}) {r['fast_band_power']:.2f} x white; "
        f"onset measured {_onset(r)}, predicted {r['predicted_periods']:.2f} periods; width "
        f"e-folds at {r['fitted_rate']:.3f} per period (fastest linear mode "
        f"{r['fastest_rate']:.3f})" if r["fitted_rate"] is not None else
        f"{r['precision']} set-up: round-off q rms {r['q_rms']:.2e}; onset measured "
        f"{_onset(r)}, predicted {r['predicted_periods']:.2f} periods"
        for r in roundoff)
    need = res["noise_for_printed_onset"]
    ratios = ", ".join(f"{need / r['q_rms']:.3g} x the {r['precision']} round-off"
                       for r in roundoff)
    about = ONSET_RULE.about(roundoff)
    fastest = roundoff[0]["fastest_rate"]           # per rotation period
    lo, hi = ONSET_RULE.window
    decades = (hi - lo) * fastest / math.log(10)
    verdict = onset_verdict(rows, roundoff)
    falsified = ONSET_RULE.falsification(rows, roundoff)
    return Claim(
        id="ring_onset",
        claim="A single ring of ~200 particles at r = 0.9 (alpha=0.07, c=0.05) becomes unstable "
              "after approximately four rotation periods",
        paper_value="onset after ~4 rotation periods (ring broadened); noise level not stated",
        toolkit_value=("noise-free ring seeded by its set-up's round-off: onset at "
                       + ", ".join(f"{_onset(r)} periods ({r['precision']})" for r in roundoff)
                       + f"; measured/predicted within {worst:.1%} over all seeds"),
        verdict=verdict,
        evidence=(f"Ring n={RING.n}, a={RING.radius:g}, h = {res['h']:.5f} (epsilon = 4/9), "
                  f"eta^2 = {ETA2_OVER_H2:g} h^2. Onset = the rms radial width reaching "
                  f"{ONSET_WIDTH_OVER_H} h = {res['width']:.3g}; prediction = "
                  f"ringtheory.spectrum.predict_onset (every mode with its exact linear "
                  f"propagator, model 'full') from the seed's rms q and sigma. The seed is "
                  f"not fitted to the printed four periods: white noise of stated rms in q_i and "
                  f"sigma_i (" + table + "), and the noise-free lattice with only the round-off "
                  "of its positions and velocities, measured against the exact lattice in "
                  "30 digits (" + seeds + "). The printed four periods would need white noise "
                  f"{need:.3g} ({ratios}): the onset moves by one e-folding of the fastest mode "
                  f"({1 / fastest:.2f} periods) per factor e in the seed, so 'about four' (the "
                  f"rule's window) admits seeds over {decades:.1f} decades; "
                  + (f"the {' and '.join(about)} set-up's onset is about four periods. "
                     if about else "neither precision's onset is about four periods. ")
                  + ONSET_RULE.sentence() + cannot_fail_sentence(falsified)
                  + " Mutations: " + falsified["mutation"] + "."),
        data={**res, "falsification": falsified},
        **flag_fields(falsified),
    )


def fig2_at_printed_times(periods, width, ecc, printed=RING.fig2_periods):
    """True if the snapshots are Fig. 2's: one width and one eccentricity at each of
    :data:`RING`'s ``fig2_periods`` (0.2, 4.1, 5.8 rotation periods), in that order.

    Examples
    --------
    >>> from ringtheory.claims.ring import fig2_at_printed_times
    >>> fig2_at_printed_times((0.2, 4.1, 5.8), [1, 2, 3], [1, 2, 3])
    True
    >>> fig2_at_printed_times((0.2, 1.0), [1, 2], [1, 2])      # the tiny mode's snapshots
    False
    """
    printed = tuple(printed)
    return (len(periods) == len(printed) and len(list(width)) == len(list(ecc)) == len(printed)
            and all(abs(a - b) <= 1e-9 * b for a, b in zip(periods, printed)))


def fig2_verdict(width, ecc, onset_width, periods=RING.fig2_periods):
    """Verdict of Fig. 2 from the rms widths and eccentricities at the snapshot ``periods``.

    The paper's sequence: intact at 0.2, broadened at ~4 (the onset width reached near
    4.1), broadened significantly at 5.8 with eccentric orbits.  The rms osculating
    eccentricity has a floor ~3e-4 from the leapfrog's shadow orbit ((Omega dt)^2), so
    "eccentric" is measured against the 0.2-period value.  The snapshots must be at the
    printed times (:func:`fig2_at_printed_times`): others (the tiny framework test's two)
    cannot confirm the sequence.

    Examples
    --------
    >>> from ringtheory.claims.ring import fig2_verdict
    >>> fig2_verdict([1e-4, 2e-3, 1e-2], [3e-4, 5e-4, 2e-3], onset_width=2.2e-3)
    'confirmed'
    >>> fig2_verdict([1e-4, 2e-3, 3e-3], [3e-4, 5e-4, 2e-3], onset_width=2.2e-3)  # no growth
    'not reproduced'
    """
    return FIG2_RULE(width, ecc, onset_width, periods)


def claim_fig2(config):
    """``fig2``: the round-off-seeded ring at 0.2, 4.1 and 5.8 rotation periods.

    Examples
    --------
    The tiny mode's snapshots are at 0.2 and 1 period, which cannot confirm Fig. 2:

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.ring import claim_fig2
    >>> claim = claim_fig2(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.verdict, claim.data["periods"], claim.figures
    ('not reproduced', [0.2, 1.0], ('fig2_ring.png',))
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = fig2_run(config)
    h, width, fig_periods, runs = x["h"], x["width"], x["periods"], x["runs"]
    # constrained layout keeps each panel's labels clear of its neighbours' ticks; the
    # lower rows are r - mean r in units of h, so no axis needs an offset (a bare "1.5e-4"
    # above the axis read as unexplained) and each row compares on one scale (shared y)
    fig, axes = plt.subplots(2 * len(runs), len(fig_periods),
                             figsize=(4 * len(fig_periods), 3.75 * 2 * len(runs)),
                             layout="constrained", sharey="row", squeeze=False)
    for row, r in enumerate(runs):
        for col, (t, pos, ecc) in enumerate(r["snapshots"]):
            ax = axes[2 * row, col]
            ax.plot(pos[:, 0], pos[:, 1], ".", ms=3)
            ax.set_aspect("equal")
            ax.set_xlim(-1.1, 1.1)
            ax.set_ylim(-1.1, 1.1)
            ax.set_xlabel("x")
            ax.set_ylabel("y")
            ax.set_title(f"{r['precision']} set-up, {t:g} rotation periods", fontsize=9)
            ax2 = axes[2 * row + 1, col]
            phi = np.arctan2(pos[:, 1], pos[:, 0])
            rad = np.hypot(pos[:, 0], pos[:, 1])
            # about the ring's own mean radius, whose drift from a is in the title
            ax2.plot(phi, (rad - rad.mean()) / h, ".", ms=3)
            ax2.ticklabel_format(axis="y", useOffset=False)
            ax2.set_xlabel("azimuth (rad)")
            ax2.set_ylabel("(r - mean r) / h")
            ax2.set_title(f"rms width {r['records'][col]['width']:.2e}, rms e {ecc:.2e}\n"
                          f"mean r - a = {rad.mean() - RING.radius:.2e}", fontsize=9)
    fig.suptitle(f"Fig. 2: single ring, {_ring_text()}, seeded by its set-up's round-off")
    name = "fig2_ring.png"
    fig.savefig(config.out / name, dpi=100, bbox_inches="tight")
    plt.close(fig)
    series = [([q["width"] for q in r["records"]], [q["ecc_rms"] for q in r["records"]])
              for r in runs]
    per_run = {r["precision"]: {"width": w, "ecc_rms": e,
                                "verdict": FIG2_RULE(w, e, width, fig_periods),
                                "seed_q_rms": r["seed"]["q_rms"]}
               for r, (w, e) in zip(runs, series)}
    verdict = FIG2_ROUNDOFF_RULE(series, width, fig_periods)
    falsified = FIG2_ROUNDOFF_RULE.falsification(series, width, tuple(fig_periods))
    return Claim(
        id="fig2",
        claim="Fig. 2: the ring at 0.2, 4.1 and 5.8 rotation periods: slight oscillation, "
              "broadened, then broadened significantly with particles on eccentric orbits",
        paper_value="snapshots at 0.2, 4.1, 5.8 rotation periods",
        toolkit_value="; ".join(
            f"{p}: rms width " + ", ".join(f"{v:.2e}" for v in d["width"]) + ", rms e "
            + ", ".join(f"{v:.2e}" for v in d["ecc_rms"]) for p, d in per_run.items())
        + " at " + ", ".join(f"{v:g}" for v in fig_periods) + " periods",
        verdict=verdict,
        evidence=("The noise-free ring seeded only by the round-off of its set-up "
                  "(ringtheory.experiments.ring.roundoff_seed, as in ring_onset; no noise "
                  f"fitted to the printed times), h = {h:.5f}. Onset width {width:.3g}. "
                  + "; ".join(f"{p} set-up (seed q rms {d['seed_q_rms']:.2e}): "
                              f"{d['verdict']}, width at {fig_periods[1]:g} periods "
                              f"{d['width'][1] / width:.2g} of the onset width"
                              for p, d in per_run.items() if len(d["width"]) > 1)
                  + ". " + FIG2_ROUNDOFF_RULE.sentence() + " The growth after the onset is "
                  "non-linear and not fixed by the seed." + cannot_fail_sentence(falsified)
                  + " Mutations: " + falsified["mutation"] + "."),
        data={"onset_width": width, "runs": per_run, "periods": list(fig_periods),
              "falsification": falsified},
        figures=(name,),
        **flag_fields(falsified),
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("ring_growth_sph", claim_ring_growth), ("ring_onset", claim_ring_onset),
          ("fig2", claim_fig2))
