"""The single ring of sections 2-3 as ledger claims: measured growth rates, noisy break-up, Fig. 2.

The runs, the measurements and the predictions beside them are the experiment
:mod:`ringtheory.experiments.ring`; here are the rules, the evidence and the figures.

* ``ring_growth_sph``: the SPH ring seeded with linear eigenmodes
  (:func:`ringtheory.growth_measurement.measure_growth`) grows at the rate of
  the dispersion relation (15); the first-order rate 3 g Phi (18) beside it.
* ``ring_onset``: a noise-seeded ring breaks up when the linear prediction
  (:func:`ringtheory.spectrum.predict_onset`) says; the noise amplitude that
  gives the paper's onset of about four rotation periods.
* ``fig2``: the paper's ring at 0.2, 4.1 and 5.8 rotation periods.

The paper's ring: n = 200 at radius 0.9, alpha = 0.07, c = 0.05.  It states
epsilon ~ 4/9 but not h; the break-up runs use the h that gives epsilon = 4/9
(``ringtheory.lattice.h_for_epsilon``, 0.784 particle spacings); the growth
rates use h = 1 and 1.5 spacings.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ringtheory.checks.rules import criterion, measurement
from ringtheory.claims import Claim
from ringtheory.claims.rules import Rule
from ringtheory.criteria import (
    FIG2_BROADENED_FRACTION,
    FIG2_GROWTH_FACTOR,
    GROWTH_RTOL,
    ONSET_RTOL,
    ONSET_WIDTH_OVER_H,
    PLAUSIBLE_NOISE,
)
from ringtheory.experiments.ring import fig2_run, growth_table, onset_results
from ringtheory.model import ETA2_OVER_H2
from ringtheory.paper_setup import RING

__all__ = [
    "FIG2_RULE",
    "Fig2Rule",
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


@dataclass(frozen=True)
class OnsetRule(Rule):
    """``ring_onset``: each measured onset against its prediction, and the noise that gives
    the printed onset a plausible one.

    Examples
    --------
    >>> from ringtheory.claims.ring import OnsetRule
    >>> rule = OnsetRule()
    >>> rows = [{"measured_periods": 4.1, "predicted_periods": 4.0}]
    >>> rule(rows, 1e-7), rule(rows, 0.5), "within 10 %" in rule.describe()
    ('confirmed', 'not reproduced', True)
    """

    rtol: float = ONSET_RTOL
    noise: tuple = PLAUSIBLE_NOISE
    periods: float = RING.onset_periods

    def describe(self):
        lo, hi = self.noise
        return (f"confirmed if every measured onset is within {self.rtol * 100:g} % of its "
                f"prediction and the noise that gives {self.periods:g} periods is a plausible "
                f"set-up noise ({lo:g} .. {hi:g}), else not reproduced")

    def __call__(self, rows, amp4):
        devs = [(r["measured_periods"] / r["predicted_periods"] - 1) if r["measured_periods"]
                else math.inf for r in rows]
        lo, hi = self.noise
        return criterion(max(abs(d) for d in devs) <= self.rtol and lo <= amp4 <= hi)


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


#: the rules of ``ring_growth_sph``, ``ring_onset`` and ``fig2``
GROWTH_RULE = GrowthRule()
ONSET_RULE = OnsetRule()
FIG2_RULE = Fig2Rule()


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
                  + GROWTH_RULE.sentence()),
        data={"rows": rows},
        figures=(fig,),
    )


# --------------------------------------------------------------------------------------
# noise-seeded break-up and Fig. 2
# --------------------------------------------------------------------------------------

def onset_verdict(rows, amp4):
    """``confirmed`` if every measured onset is within :data:`ONSET_RTOL` of its prediction
    and the noise ``amp4`` that gives the paper's onset is plausible (:data:`PLAUSIBLE_NOISE`);
    else ``not reproduced``.

    Examples
    --------
    >>> from ringtheory.claims.ring import onset_verdict
    >>> rows = [{"measured_periods": 4.1, "predicted_periods": 4.0}]
    >>> onset_verdict(rows, amp4=1e-7)
    'confirmed'
    >>> onset_verdict(rows, amp4=0.5)                  # implausibly large set-up noise
    'not reproduced'
    >>> onset_verdict([{"measured_periods": None, "predicted_periods": 4.0}], amp4=1e-7)
    'not reproduced'
    """
    return ONSET_RULE(rows, amp4)


def claim_ring_onset(config):
    """``ring_onset``: the noisy ring's instability sets in after ~4 rotation periods.

    Examples
    --------
    The tiny mode runs one ring at noise 1e-4 for 3 periods (about 2 s):

    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.ring import claim_ring_onset
    >>> claim = claim_ring_onset(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.id, claim.verdict
    ('ring_onset', 'confirmed')
    >>> [(r["amplitude"], round(r["predicted_periods"], 2), round(r["measured_periods"], 2))
    ...  for r in claim.data["rows"]]
    [(0.0001, 1.17, 1.14)]
    """
    res = onset_results(config)
    rows = res["rows"]
    devs = [(r["measured_periods"] / r["predicted_periods"] - 1) if r["measured_periods"]
            else math.inf for r in rows]
    worst = max(abs(d) for d in devs)
    four = [r for r in rows if r["is_4_orbit_amplitude"]]
    measured4 = [r["measured_periods"] for r in four]
    table = "; ".join(
        f"noise {r['amplitude']:.3g} (seed {r['seed']}): measured "
        + ("never" if r["measured_periods"] is None else f"{r['measured_periods']:.3f}")
        + f", predicted {r['predicted_periods']:.3f} periods"
        for r in rows)
    verdict = onset_verdict(rows, res["amp4"])
    return Claim(
        id="ring_onset",
        claim="A single ring of ~200 particles at r = 0.9 (alpha=0.07, c=0.05) becomes unstable "
              "after approximately four rotation periods",
        paper_value="onset after ~4 rotation periods (ring broadened); noise level not stated",
        toolkit_value=(f"noise amplitude {res['amp4']:.3g} (rms q and sigma) gives onset at "
                       + ", ".join(f"{m:.2f}" for m in measured4 if m is not None)
                       + " periods (predicted 4.00); measured/predicted within "
                       f"{worst:.1%} over all amplitudes"),
        verdict=verdict,
        evidence=(f"Ring n={RING.n}, a={RING.radius:g}, h = {res['h']:.5f} (epsilon = 4/9), "
                  f"eta^2 = {ETA2_OVER_H2:g} h^2, "
                  f"white noise of rms `noise` in q_i and sigma_i (ringtheory.sph.ring), no "
                  f"velocity noise. Onset = the rms radial width reaching {ONSET_WIDTH_OVER_H} h "
                  f"= {res['width']:.3g}; prediction = ringtheory.spectrum.predict_onset (every "
                  f"mode with its exact linear propagator, model 'full'). " + table
                  + ". The onset time depends on the unstated noise only logarithmically "
                  "(about one e-folding of the fastest mode, 0.2 periods, per factor e). "
                  + ONSET_RULE.sentence()),
        data=res,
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
    """``fig2``: the noisy ring at 0.2, 4.1 and 5.8 rotation periods.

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
    h, width, amp, fig_periods = x["h"], x["width"], x["noise"], x["periods"]
    records, states = x["records"], x["snapshots"]
    # constrained layout keeps each panel's labels clear of its neighbours' ticks; the
    # lower row is r - a in units of h, so no axis needs an offset (a bare "1.5e-4" above
    # the axis read as unexplained) and the rows compare on one scale (shared y)
    fig, axes = plt.subplots(2, len(fig_periods), figsize=(4 * len(fig_periods), 7.5),
                             layout="constrained", sharey="row", squeeze=False)
    for col, (x, pos, ecc) in enumerate(states):
        ax = axes[0, col]
        ax.plot(pos[:, 0], pos[:, 1], ".", ms=3)
        ax.set_aspect("equal")
        ax.set_xlim(-1.1, 1.1)
        ax.set_ylim(-1.1, 1.1)
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_title(f"{x:g} rotation periods")
        ax2 = axes[1, col]
        phi = np.arctan2(pos[:, 1], pos[:, 0])
        r = np.hypot(pos[:, 0], pos[:, 1])
        # about the ring's own mean radius, whose drift from a is in the title
        ax2.plot(phi, (r - r.mean()) / h, ".", ms=3)
        ax2.ticklabel_format(axis="y", useOffset=False)
        ax2.set_xlabel("azimuth (rad)")
        ax2.set_ylabel("(r - mean r) / h")
        ax2.set_title(f"rms width {records[col]['width']:.2e}, rms e {ecc:.2e}\n"
                      f"mean r - a = {r.mean() - RING.radius:.2e}", fontsize=9)
    fig.suptitle(f"Fig. 2: single ring, {_ring_text()}, noise {amp:.2e}")
    name = "fig2_ring.png"
    fig.savefig(config.out / name, dpi=100, bbox_inches="tight")
    plt.close(fig)
    w = [r["width"] for r in records]
    e = [r["ecc_rms"] for r in records]
    verdict = fig2_verdict(w, e, width, fig_periods)
    return Claim(
        id="fig2",
        claim="Fig. 2: the ring at 0.2, 4.1 and 5.8 rotation periods: slight oscillation, "
              "broadened, then broadened significantly with particles on eccentric orbits",
        paper_value="snapshots at 0.2, 4.1, 5.8 rotation periods",
        toolkit_value="rms width " + ", ".join(f"{x:.2e}" for x in w) + "; rms eccentricity "
                      + ", ".join(f"{x:.2e}" for x in e) + " at " + ", ".join(
                          f"{x:g}" for x in fig_periods) + " periods",
        verdict=verdict,
        evidence=(f"Noise {amp:.3g} (the amplitude whose predicted onset is 4 periods, see "
                  f"ring_onset), seed 1, h = {h:.5f}. Onset width {width:.3g}. "
                  + FIG2_RULE.sentence() + " The growth after 4.1 periods is non-linear and "
                  "not fixed by the choice of noise."),
        data={"width": w, "ecc_rms": e, "noise": amp, "periods": list(fig_periods)},
        figures=(name,),
    )


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("ring_growth_sph", claim_ring_growth), ("ring_onset", claim_ring_onset),
          ("fig2", claim_fig2))
