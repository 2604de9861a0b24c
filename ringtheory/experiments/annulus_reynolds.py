"""The annulus in its Reynolds number: the scan, its laws, the Re interval, and the two
explanations of the break-up (runs and numbers; no verdicts, no plots).

Equations.  The paper gives nu = 2.5e-4 but never G M, so the annulus's Reynolds number
``Re = r1^2 Omega(r1) / nu = sqrt(G M r1) / nu`` (3,578 at G M = 1) is not fixed by it.

What it measures: the scan ``G M = K^2`` at the printed nu (:func:`scan_series`,
:func:`scan_laws`), the break-up's two explanations (:func:`explanations`) and the
convergence checks (:func:`convergence_runs`).  No verdicts here: the rules are in
:mod:`ringtheory.claims.reynolds`.

Run alone (the tiny scan, two runs at 3 rings, a few seconds)::

    from ringtheory.experiments.config import LedgerConfig
    from ringtheory.experiments.annulus_reynolds import scan_laws, scan_series
    runs = scan_series(LedgerConfig(tiny=True, out="reynolds_runs"))
    laws = scan_laws(runs)

or ``python -m ringtheory.experiments.annulus_reynolds --help``.  Design notes:
``docs/design/experiments_annulus_reynolds.rst``.
"""
from __future__ import annotations

import math

import numpy as np

from ringtheory.criteria import BREAKUP_SCATTER, LINEAR_MARGIN
from ringtheory.experiments.annulus import (
    MAIN_H,
    breakup_pattern,
    long_series,
    series_times,
)
from ringtheory.paper_setup import ANNULUS

__all__ = [
    "COUPLING_EXPLANATION",
    "LINEAR_EXPLANATION",
    "SCAN_REVOLUTIONS",
    "SUMMARY_FIELDS",
    "convergence_reynolds",
    "convergence_runs",
    "explanations",
    "power_law",
    "reynolds_settings",
    "scan_laws",
    "scan_series",
    "scan_task",
    "shift_tolerance",
]

#: each scan run may go to this many revolutions at r1: at least to the onset window's
#: upper end (15, the paper's ten and half again), where it stops if ring 0 has not broken
#: up; past it only to follow a break-up's march through the rings (the paper: "This effect
#: marched its way through the remaining disk"), until every ring has reached 0.3 dr
SCAN_REVOLUTIONS = 30.0

#: the kernel cuts (in h) of the convergence check; 3.5h is the scenes' default
CUTS = (3.0, 4.0)
#: the seed of the other lattice phase in the convergence check
PHASE_SEED = 1


def reynolds_settings(config):
    """The scan and its checks for the configuration's mode.

    ``configs``: ``(n_rings, smoothing, h_factor, factors)`` -- each configuration and the
    Reynolds factors K (Re = K Re_1, G M = K^2) it is run at; ``main_rings`` the ring
    number whose runs decide (the paper's 21 in ``--full``); ``convergence_rings`` the
    configuration of the convergence checks (fixed h = 1.5 dr) and ``more_rings`` the
    ring number it is compared with; ``revolutions``.

    Examples
    --------
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_reynolds import reynolds_settings
    >>> s = reynolds_settings(LedgerConfig(progress=False))       # quick mode
    >>> s["configs"], s["main_rings"], s["more_rings"]
    (((7, 'fixed', 1.5, (1, 3, 10, 30, 100)),), 7, 11)
    """
    if config.tiny:
        return {"configs": ((3, "fixed", MAIN_H, (1, 30)),), "main_rings": 3,
                "convergence_rings": 3, "more_rings": 4, "revolutions": 0.3}
    if config.full:
        # denser where the 21-ring break-up crosses the onset window (K ~ 100-1000)
        factors = (1, 3, 10, 30, 60, 100, 200, 300, 500, 1000, 3000)
        return {"configs": ((11, "fixed", MAIN_H, factors), (21, "fixed", MAIN_H, factors),
                            (21, "fixed", 2.0, factors),
                            (21, "adaptive", MAIN_H, (1, 10, 100, 300, 1000))),
                "main_rings": 21, "convergence_rings": 21, "more_rings": 41,
                "revolutions": SCAN_REVOLUTIONS}
    # quick: 7 rings (the quick ledger's fig1 resolution), across the change of regime
    # (break-up from 1.7 to beyond 15 revolutions); the convergence runs at 7 rings too,
    # its base run is the scan's own, and 11 rings for the ring number
    return {"configs": ((7, "fixed", MAIN_H, (1, 3, 10, 30, 100)),), "main_rings": 7,
            "convergence_rings": 7, "more_rings": 11, "revolutions": SCAN_REVOLUTIONS}


def _times(settings, gm):
    # every 0.05 revolutions to one revolution, then every 0.25 (as the long runs of fig1)
    return series_times(settings["revolutions"], gm=gm)


def _run(config, settings, n_rings, smoothing, h_factor, factor, stop="decided", **variant):
    gm = float(factor) ** 2
    return long_series(config, n_rings, smoothing, h_factor, stop, _times(settings, gm),
                       gm=gm, **variant)


def scan_task(out, n_rings, smoothing="fixed", h_factor=MAIN_H, reynolds_factor=1,
              revolutions=SCAN_REVOLUTIONS, support=None, dt_factor=1.0, stagger=True,
              phase_seed=None):
    """One run of the scan, as a sweep task: the ledger's own run and numbers.

    Parameters
    ----------
    out : str
        Report directory; the run is checkpointed under ``out/runs`` exactly as the
        ledger's (``ringtheory paper --out`` the same directory reuses it).
    n_rings, smoothing, h_factor
        The configuration (:func:`ringtheory.experiments.annulus.long_series`).
    reynolds_factor : float > 0
        K: Re = K Re_1 (Re_1 = 3,578, G M = 1), G M = K^2 at the printed nu.
    revolutions : float > 0
        Run length, revolutions at r1 (it stops earlier once every ring is broken).
    support, dt_factor, stagger, phase_seed
        The variants of the convergence checks.

    Returns
    -------
    dict
        ``observables``: the run's row of the ledger's scan table (:func:`run_summary`,
        the fields :data:`SUMMARY_FIELDS`); ``series``: its ``data["series"]`` entry.

    Examples
    --------
    A 3-ring annulus at ten times the G M = 1 Reynolds number (G M = 100), for a tenth
    of a revolution:

    >>> import tempfile
    >>> from ringtheory.experiments.annulus_reynolds import scan_task
    >>> r = scan_task(tempfile.mkdtemp(), n_rings=3, reynolds_factor=10, revolutions=0.1)
    >>> o = r["observables"]
    >>> round(o["reynolds"]), o["gm"], o["end_revolutions"], o["breakup_01_revolutions"]
    (35777, 100.0, 0.1, None)
    """
    from ringtheory._validation import positive_scalar
    from ringtheory.experiments.annulus import series_data
    from ringtheory.experiments.config import LedgerConfig

    factor = positive_scalar(reynolds_factor, "reynolds_factor")
    settings = {"revolutions": positive_scalar(revolutions, "revolutions")}
    config = LedgerConfig(out=out, progress=False)
    x = _run(config, settings, int(n_rings), smoothing, float(h_factor), factor,
             support=support, dt_factor=dt_factor, stagger=stagger, phase_seed=phase_seed)
    return {"observables": run_summary(x), "series": series_data([x])[0]}


def scan_series(config):
    """Every scan run of the mode (:func:`reynolds_settings`), computed once.

    Returns
    -------
    list of dict
        One ``long_series`` result per (configuration, Reynolds factor), each with
        ``reynolds_factor`` added.  Kept in ``config.cache``.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_reynolds import scan_series
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> [(x["n_rings"], x["reynolds_factor"], x["gm"]) for x in scan_series(config)]
    [(3, 1.0, 1.0), (3, 30.0, 900.0)]
    """
    key = ("reynolds_scan", str(config.out), config.mode)
    if key not in config.cache:
        s = reynolds_settings(config)
        runs = []
        for n_rings, smoothing, h_factor, factors in s["configs"]:
            for k in factors:
                x = _run(config, s, n_rings, smoothing, h_factor, k)
                runs.append(dict(x, reynolds_factor=float(k)))
        config.cache[key] = runs
    return config.cache[key]


def configuration_name(x):
    """``"21 rings, h = 1.5 dr"`` / ``"21 rings, adaptive h"``."""
    h = "adaptive h" if x["smoothing"] == "adaptive" else f"h = {x['h_over_dr']:g} dr"
    return f"{x['n_rings']} rings, {h}"


def by_configuration(runs):
    """``{name: [runs ordered by Re]}``."""
    out = {}
    for x in runs:
        if not x.get("skipped"):
            out.setdefault(configuration_name(x), []).append(x)
    return {k: sorted(v, key=lambda x: x["reynolds"]) for k, v in out.items()}


def power_law(x, y):
    """Least-squares ``y = A x^p`` in log-log over the points with both values.

    Returns
    -------
    dict or None
        ``exponent`` p, ``prefactor`` A, ``range`` (the least and largest x fitted),
        ``points`` (how many), ``max_residual_log`` (the largest |ln y - ln fit|); None
        with fewer than two points.

    Examples
    --------
    >>> from ringtheory.experiments.annulus_reynolds import power_law
    >>> fit = power_law([1e3, 1e4, 1e5], [2.0, 4.0, 8.0])     # doubles per decade
    >>> round(fit["exponent"], 4), round(fit["prefactor"], 4), fit["points"]
    (0.301, 0.25, 3)
    >>> power_law([1e3, 1e4], [None, 3.0]) is None             # one point: no law
    True
    """
    pts = [(a, b) for a, b in zip(x, y) if a is not None and b is not None and a > 0 and b > 0]
    if len(pts) < 2:
        return None
    lx, ly = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    p, ln_a = np.polyfit(lx, ly, 1)
    resid = ly - (p * lx + ln_a)
    return {"exponent": float(p), "prefactor": float(math.exp(ln_a)),
            "range": [float(min(a for a, _ in pts)), float(max(a for a, _ in pts))],
            "points": len(pts), "max_residual_log": float(np.max(np.abs(resid)))}


def _local_exponents(x, y):
    """d ln y / d ln x between neighbouring points (where both have values)."""
    out = []
    pts = [(a, b) for a, b in zip(x, y) if a is not None and b is not None and a > 0 and b > 0]
    for (a0, b0), (a1, b1) in zip(pts, pts[1:]):
        out.append({"between": [a0, a1], "exponent": math.log(b1 / b0) / math.log(a1 / a0)})
    return out


def _law(x, y):
    return {"fit": power_law(x, y), "local": _local_exponents(x, y)}


def exact_width_ratio(nu_t):
    """RMS radial width of the exact solution at ``nu t`` over its width at t = 0.

    The mass-weighted rms of r under ``2 pi r Sigma(r, t)`` (``spreading.surface_density``,
    the paper's Green's-function integral) on a grid over 0.05-2 (the profile's mass
    outside it is below 1e-6 of the total for nu t <= 0.02): how far Fig. 1 has spread.
    """
    from ringtheory.spreading import initial_surface_density, surface_density

    r = np.linspace(0.05, 2.0, 4001)

    def width(sig):
        w = r * sig
        mean = np.sum(w * r) / np.sum(w)
        return math.sqrt(np.sum(w * (r - mean) ** 2) / np.sum(w))

    w0 = width(initial_surface_density(r, **ANNULUS.profile))
    if nu_t is None:
        return None
    return width(surface_density(r, nu_t / ANNULUS.nu, nu=ANNULUS.nu, **ANNULUS.profile)) / w0


#: the fields of :func:`run_summary`, in order (the columns a study may ask for)
SUMMARY_FIELDS = ("configuration", "reynolds", "gm", "nu_at_gm1", "l1_005_revolutions",
                  "l1_005_nu_t", "l1_01_revolutions", "l1_01_nu_t", "breakup_01_revolutions",
                  "breakup_03_revolutions", "breakup_01_nu_t", "first_rings",
                  "gap01_over_h_at_breakup", "pattern", "max_gap_over_h", "end_revolutions",
                  "cpu_s", "steps", "cpu_us_per_particle_step", "exact_width_ratio_at_breakup")


def run_summary(x):
    """The scan's table row of one run (:data:`SUMMARY_FIELDS`)."""
    fa = x["first_above"]
    onsets = x["onsets"]
    out = {"configuration": configuration_name(x), "reynolds": x["reynolds"], "gm": x["gm"],
            "nu_at_gm1": math.sqrt(ANNULUS.r1) / x["reynolds"],
            "l1_005_revolutions": fa["0.05"]["revolutions"], "l1_005_nu_t": fa["0.05"]["nu_t"],
            "l1_01_revolutions": fa["0.1"]["revolutions"], "l1_01_nu_t": fa["0.1"]["nu_t"],
            "breakup_01_revolutions": onsets["0.1"][0], "breakup_03_revolutions": onsets["0.3"][0],
            "breakup_01_nu_t": (None if onsets["0.1"][0] is None else
                                onsets["0.1"][0] * x["t"][-1] / x["revolutions"][-1]
                                * ANNULUS.nu),
            "first_rings": x["breakup_rings"], "gap01_over_h_at_breakup": x["gap01_over_h_at_onset"],
            "pattern": breakup_pattern(onsets["0.1"], x["breakup_rings"]),
            "max_gap_over_h": x["max_gap_over_h"], "end_revolutions": x["revolutions"][-1],
            "cpu_s": x["cost"]["cpu_s"], "steps": x["cost"]["steps"],
            "cpu_us_per_particle_step": x["cost"]["cpu_us_per_particle_step"]}
    out["exact_width_ratio_at_breakup"] = exact_width_ratio(out["breakup_01_nu_t"])
    return out


def scan_laws(runs):
    """How departure and break-up scale with Re, per configuration, and with the rings.

    Returns
    -------
    dict
        Per configuration name: ``departure_revolutions`` and ``departure_nu_t`` (L1 first
        >= 0.05) and ``breakup_revolutions`` and ``breakup_nu_t`` (ring 0 at 0.1 dr), each
        ``{"fit": power_law, "local": [...]}`` against Re; ``ring_number``: for each pair of
        fixed-h configurations at the same h, the ratio of their break-up revolutions at
        the Re values both ran.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_reynolds import scan_laws, scan_series
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> laws = scan_laws(scan_series(config))
    >>> sorted(laws["configurations"]["3 rings, h = 1.5 dr"])
    ['breakup_nu_t', 'breakup_revolutions', 'departure_nu_t', 'departure_revolutions']
    >>> laws["configurations"]["3 rings, h = 1.5 dr"]["breakup_revolutions"]["fit"] is None
    True
    """
    out = {}
    rows = {name: [run_summary(x) for x in xs] for name, xs in by_configuration(runs).items()}
    for name, rs in rows.items():
        re_ = [r["reynolds"] for r in rs]
        out[name] = {
            "departure_revolutions": _law(re_, [r["l1_005_revolutions"] for r in rs]),
            "departure_nu_t": _law(re_, [r["l1_005_nu_t"] for r in rs]),
            "breakup_revolutions": _law(re_, [r["breakup_01_revolutions"] for r in rs]),
            "breakup_nu_t": _law(re_, [r["breakup_01_nu_t"] for r in rs]),
        }
    pairs = []
    fixed = {n: rs for n, rs in rows.items() if "adaptive" not in n}
    names = sorted(fixed)
    for a in names:
        for b in names:
            ha, hb = a.split(", ")[1], b.split(", ")[1]
            na, nb = int(a.split()[0]), int(b.split()[0])
            if ha != hb or not na < nb:
                continue
            ba = {round(r["reynolds"], 6): r["breakup_01_revolutions"] for r in fixed[a]}
            ratios = [{"reynolds": r["reynolds"], "ratio": r["breakup_01_revolutions"] /
                       ba[round(r["reynolds"], 6)]}
                      for r in fixed[b] if round(r["reynolds"], 6) in ba and
                      ba[round(r["reynolds"], 6)] and r["breakup_01_revolutions"]]
            pairs.append({"fewer": a, "more": b, "breakup_ratio": ratios})
    return {"configurations": out, "ring_number": pairs}


def _mode_at(x, revolutions):
    """Ring 0's dominant m-mode (and its amplitude in dr) at the sample nearest ``revolutions``."""
    if not x["modes"]:
        return None
    i = int(np.argmin([abs(r - revolutions) for r in x["revolutions"]]))
    amp = x["modes"][i][0]
    m = int(np.argmax(amp)) + 1
    return {"revolutions": x["revolutions"][i], "m": m, "amplitude_dr": float(amp[m - 1])}


#: the two explanations of :func:`explanations`, by name (the claim counts each)
LINEAR_EXPLANATION = "section-2 instability of ring 0 with its measured neighbours"
COUPLING_EXPLANATION = "loss of coupling (gap > 2h)"


def explanations(x):
    """The two explanations of one run's inner-edge break-up, with their numbers.

    Linear (section 2): the growing mode of ring 0 measured in the run
    (:func:`ringtheory.experiments.edge_growth.edge_growth`: its lattice wavenumber k and
    its own amplitude at the first sample, the seed -- not ring 0's total scatter, which
    is mostly the steady response to the ring lattice), grown at section 2's rate for
    ring 0 with its measured radius and epsilon = rho h^2 / m at every sample (the cubic
    (15) at k, ``edge_growth.grown_from_first_sample``) to the break-up scatter (one mode
    of amplitude A has rms A / sqrt 2: A = sqrt(2) 0.1 dr), at t_lin; it is
    ``consistent`` with the measured break-up within :data:`LINEAR_MARGIN` of t_lin.
    Beside it (``phase_predicted_revolutions``), the same from the start of the mode's
    exponential phase at the phase's coupled rate, which tests the rate alone.
    Coupling (section 3): the first sample at which the gap from ring 0 to ring 1
    exceeds 2h; it explains the break-up when it comes no later.

    Returns
    -------
    dict or None
        ``breakup_revolutions`` (measured), ``linear`` (None when the run's records carry
        no lattice spectrum; the phase's numbers None when ring 0's mode has no
        exponential phase; else
        ``growth_rate`` (coupled, per code time), ``measured_rate``, ``isolated_rate``,
        ``k``, ``k_over_n``, ``epsilon``, ``epsilon_isolated``, ``first_amplitude_dr``,
        ``history_mean_rate``, ``seed_dr``, ``seed_revolutions``, ``steady_dr``,
        ``predicted_revolutions``, ``phase_predicted_revolutions``, ``ratio`` (measured /
        predicted), ``consistent``), ``growth`` (the full measurement),
        ``coupling``: ``gap_over_2h_revolutions``, ``before_breakup`` (the gap passed 2h
        no later than the break-up), ``lead_revolutions``; ``lattice``: ring 0's dominant
        m-mode (m <= MODE_MAX) at the first sample and at the break-up; ``supported``:
        the explanations the numbers support.  None when ring 0 does not break up.

    Examples
    --------
    A made-up run with no lattice spectrum in its records, breaking up at 6 revolutions
    after its gap to ring 1 passed 2h at 2.5: only the loss of coupling can be judged:

    >>> from ringtheory.experiments.annulus_reynolds import explanations
    >>> x = {"onsets": {"0.1": [6.0, 7.0]}, "gap01_over_2h_revolutions": 2.5, "modes": [],
    ...      "records": [{"t": 0.1}], "revolutions": [0.1], "t": [0.5]}
    >>> e = explanations(x)
    >>> e["linear"] is None, e["supported"]
    (True, ['loss of coupling (gap > 2h)'])
    """
    from ringtheory.experiments.edge_growth import edge_growth, grown_from_first_sample

    b = x["onsets"][f"{BREAKUP_SCATTER:g}"][0]
    if b is None or x.get("skipped"):
        return None
    rev = x["t"][-1] / x["revolutions"][-1]
    growth = edge_growth(x)
    linear = None
    if growth is not None:
        fit = growth["fit"]
        rate = growth["section2"]["coupled"]["rate"]
        target = math.sqrt(2.0) * BREAKUP_SCATTER
        # from the mode's own amplitude at the first sample, at the rate of every sample's
        # measured radius and epsilon: the prediction (no exponential phase needed)
        grown = (grown_from_first_sample(x, growth["k"], growth["first_amplitude_dr"], target)
                 if growth["first_amplitude_dr"] > 0 else {"t": None, "mean_rate": None})
        pred = grown["t"]
        # from the start of its exponential phase at the phase's coupled rate: the rate alone
        t_seed = fit["window"][0] if fit else None
        phase = (t_seed + math.log(target / growth["seed_dr"]) / rate
                 if fit and rate > 0 else None)
        consistent = (pred is not None
                      and LINEAR_MARGIN[0] * pred / rev <= b <= LINEAR_MARGIN[1] * pred / rev)
        linear = {"growth_rate": rate if fit else None, "measured_rate": growth["rate"],
                  "isolated_rate": growth["section2"]["isolated"]["rate"] if fit else None,
                  "k": growth["k"], "k_over_n": growth["k_over_n"],
                  "epsilon": growth["epsilon"], "epsilon_isolated": growth["epsilon_isolated"],
                  "efolding_revolutions": (1.0 / rate) / rev if fit and rate > 0 else None,
                  "measured_efolding_revolutions": growth["efolding_revolutions"],
                  "first_amplitude_dr": growth["first_amplitude_dr"],
                  "history_mean_rate": grown["mean_rate"],
                  "phase_predicted_revolutions": None if phase is None else phase / rev,
                  "seed_dr": growth["seed_dr"],
                  "seed_revolutions": None if t_seed is None else t_seed / rev,
                  "steady_dr": growth["steady"]["amplitude_dr"] if growth["steady"] else None,
                  "predicted_revolutions": None if pred is None else pred / rev,
                  "ratio": None if pred is None else b / (pred / rev),
                  "consistent": bool(consistent)}
    g2 = x.get("gap01_over_2h_revolutions")
    previous = _isolated_scatter_reading(x, b, rev)
    coupling = {"gap_over_2h_revolutions": g2,
                "before_breakup": bool(g2 is not None and g2 <= b * (1 + 1e-12)),
                "lead_revolutions": None if g2 is None else b - g2}
    lattice = {"start": _mode_at(x, 0.0), "breakup": _mode_at(x, b)}
    supported = [name for name, ok in ((LINEAR_EXPLANATION,
                                        linear is not None and linear["consistent"]),
                                       (COUPLING_EXPLANATION, coupling["before_breakup"]))
                 if ok]
    return {"breakup_revolutions": b, "linear": linear, "growth": growth,
            "previous_linear": previous, "coupling": coupling, "lattice": lattice,
            "supported": supported}


def _isolated_scatter_reading(x, b, rev):
    """The reading :func:`explanations` gave before it measured the growing mode (kept
    to say how the count changes): the isolated ring's fastest section-2 rate, seeded
    with ring 0's whole rms scatter at the first sample, consistent between 0.8 times
    that time and 1.25 times the time with the mode's 1/sqrt(n0) share of it."""
    from ringtheory.experiments.edge_growth import section2_rate

    sc = x.get("ring0_scatter_dr") or []
    first = next((i for i, v in enumerate(sc) if v > 0), None)
    n0 = x.get("ring0_particles")
    if first is None or not n0:
        return None
    rate = section2_rate(n0, x["ring0_radius"], x["h"], x["alpha"], x["c"],
                         gm=x["gm"])["fastest_rate"]
    if rate <= 0:
        return None
    pred = x["t"][first] + math.log(BREAKUP_SCATTER / sc[first]) / rate
    late = pred + 0.5 * math.log(n0) / rate
    return {"growth_rate": rate, "seed_scatter_dr": float(sc[first]),
            "predicted_revolutions": pred / rev, "predicted_latest_revolutions": late / rev,
            "consistent": bool(LINEAR_MARGIN[0] * pred / rev <= b <= LINEAR_MARGIN[1] * late / rev)}


def convergence_reynolds(runs, n_rings):
    """The Reynolds factor of the convergence checks: where the ``n_rings`` fixed-h
    configuration at h = 1.5 dr reproduces the paper (``holds``, from the claim's rule,
    passed in as each run's ``"reproduces"``), the middle one of those; otherwise the one
    whose ring-0 break-up lies nearest ten revolutions in log (None if none breaks up).

    Examples
    --------
    >>> from ringtheory.experiments.annulus_reynolds import convergence_reynolds
    >>> runs = [{"n_rings": 21, "smoothing": "fixed", "h_over_dr": 1.5, "reynolds_factor": k,
    ...          "onsets": {"0.1": [b]}} for k, b in ((100, 5.0), (200, 8.7), (300, 12.4))]
    >>> convergence_reynolds(runs, 21)           # none reproduces: break-up nearest ten
    200
    """
    mine = [x for x in runs if not x.get("skipped") and x["n_rings"] == n_rings
            and x["smoothing"] == "fixed" and x["h_over_dr"] == MAIN_H]
    good = [x for x in mine if x.get("reproduces")]
    if good:
        return good[len(good) // 2]["reynolds_factor"]
    broke = [x for x in mine if x["onsets"]["0.1"][0]]
    if not broke:
        return None
    ten = ANNULUS.breakup_revolutions
    best = min(broke, key=lambda x: abs(math.log(x["onsets"]["0.1"][0] / ten)))
    return best["reynolds_factor"]


#: the convergence variant with the kernel and its force shifted to zero at the cut
SHIFTED_VARIANT = "shifted force"


def convergence_runs(config, factor, n_rings, more_rings, full_statement=False):
    """The convergence checks at Reynolds factor ``factor``: the base run and its variants.

    The base run is the scan's own (the ``"decided"`` rule).  The variants time ring 0's
    break-up only (the ``"inner"`` rule), unless ``full_statement``: when the base run
    meets the printed statement each variant must be followed as far as the base run
    (every ring's break-up, for the march), so that ``fig1_reynolds`` can test it on them.

    Returns
    -------
    dict
        ``{"base", "dt/2", "cut 3h", "cut 4h", "unstaggered", "phase seed 1",
        "shifted force", "<more_rings> rings"}`` -> run (``long_series``), at fixed
        h = 1.5 dr.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> from ringtheory.experiments.annulus_reynolds import convergence_runs
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> runs = convergence_runs(config, 30, 3, 4)
    >>> list(runs)
    ['base', 'dt/2', 'cut 3h', 'cut 4h', 'unstaggered', 'phase seed 1', 'shifted force', '4 rings']
    >>> runs["cut 3h"]["support"], runs["dt/2"]["dt_factor"], runs["4 rings"]["n_rings"]
    (3.0, 0.5, 4)
    """
    s = reynolds_settings(config)
    stop = "decided" if full_statement else "inner"
    variants = {"dt/2": {"dt_factor": 0.5}}
    for cut in CUTS:
        variants[f"cut {cut:g}h"] = {"support": cut}
    variants["unstaggered"] = {"stagger": False}
    variants[f"phase seed {PHASE_SEED}"] = {"phase_seed": PHASE_SEED}
    # the kernel and its force shifted to zero at the cut: the cut's jump, a seed of the
    # break-up, removed (ringtheory.sph.kernel)
    variants[SHIFTED_VARIANT] = {"kernel": "shifted_force"}
    out = {"base": _run(config, s, n_rings, "fixed", MAIN_H, factor)}
    out.update({name: _run(config, s, n_rings, "fixed", MAIN_H, factor, stop=stop, **kw)
                for name, kw in variants.items()})
    out[f"{more_rings} rings"] = _run(config, s, more_rings, "fixed", MAIN_H, factor, stop=stop)
    return out


def shift_tolerance(base, dt_half):
    """How far a variant's break-up may move and still count as the same break-up.

    The larger of twice the time-step shift (``|t(dt/2) - t(dt)|``, the integration's own
    error) and twice the sampling interval around the base run's break-up (a crossing is
    located to within one interval), relative to the base break-up.  None if either run
    did not break up.

    Examples
    --------
    Sampled every 0.25 revolutions around a break-up at 5 revolutions, with dt/2 moving it
    by 0.05: the sampling sets the tolerance, 2 x 0.25 / 5:

    >>> from ringtheory.experiments.annulus_reynolds import shift_tolerance
    >>> revs = [0.25 * k for k in range(1, 41)]
    >>> base = {"onsets": {"0.1": [5.0]}, "revolutions": revs}
    >>> half = {"onsets": {"0.1": [5.05]}, "revolutions": revs}
    >>> round(shift_tolerance(base, half), 6)
    0.1
    """
    b, d = base["onsets"]["0.1"][0], dt_half["onsets"]["0.1"][0]
    if b is None or d is None:
        return None
    revs = base["revolutions"]
    i = int(np.searchsorted(revs, b - 1e-12))
    interval = revs[i] - revs[i - 1] if 0 < i < len(revs) else revs[0]
    return max(2.0 * abs(d - b), 2.0 * interval) / b


def _alone(config):
    from ringtheory.experiments.annulus import series_data

    runs = scan_series(config)
    return {"settings": reynolds_settings(config), "runs": series_data(runs),
            "laws": scan_laws(runs)}


def main(argv=None):
    """Run the Reynolds scan and its laws alone (``python -m ringtheory.experiments.annulus_reynolds
    --help``); returns the exit code."""
    from ringtheory.experiments._cli import run_alone

    return run_alone(argv, name="annulus_reynolds", doc=__doc__, compute=_alone)


if __name__ == "__main__":
    raise SystemExit(main())
