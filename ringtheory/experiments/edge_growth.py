"""The perturbation that breaks up the annulus's inner edge, measured in the SPH runs, beside
section 2's rate for ring 0 with its measured neighbours and the continuum's global modes.

From one long annulus run (:func:`ringtheory.experiments.annulus.long_series`, whose ring
records carry ring 0's lattice spectrum ``spectrum0`` and every recorded ring's
``lattice_peak``), :func:`edge_growth` finds the mode of ring 0 that first reaches
:data:`~ringtheory.criteria.GROWTH_SATURATION_DR` (its lattice wavenumber k, k / n0 and
the wavelength in particle spacings), fits its growth rate over its exponential phase
(:func:`exponential_phase`: the longest stretch of samples ending below saturation that
one exponential fits within :data:`~ringtheory.criteria.EXPONENTIAL_RESIDUAL`), reads its
seed (the fitted amplitude where that phase begins, and at t = 0) apart from the steady
lattice response (ring 0's largest other wavenumber before the phase), the same fit for
the largest m <= MODE_MAX of rings 0-2 (the long waves) and for each recorded ring's
short-wave envelope (the radial place), and section 2's rate at k for ring 0 with its
measured epsilon = rho h^2 / m (:func:`section2_rate`, the cubic (15) with g scaled by
epsilon_isolated / epsilon_measured).  :func:`continuum_spectrum` is the one door to the
continuum's global modes (``ringtheory.global_modes.growth_spectrum``); it returns None
while that module is absent.  Rates are per code time and as e-folds per revolution at r1.
No verdicts here: the rules are in :mod:`ringtheory.claims.reynolds`.
"""
from __future__ import annotations

import math

import numpy as np

from ringtheory.criteria import (
    BREAKUP_SCATTER,
    EXPONENTIAL_MIN_EFOLDS,
    EXPONENTIAL_RESIDUAL,
    GROWTH_SATURATION_DR,
)

__all__ = ["CONTINUUM_M", "continuum_spectrum", "edge_growth", "exponential_phase",
           "grown_from_first_sample", "section2_history", "section2_rate"]

#: the azimuthal numbers of the continuum spectrum asked for (issue 29: m = 0..16; m >= 1
#: are the non-axisymmetric ones the break-up and the spiral claim are about)
CONTINUUM_M = tuple(range(1, 17))
#: fewest samples an exponential phase is fitted over (a line and its residual need 3+)
MIN_SAMPLES = 4


def exponential_phase(t, amplitude, *, ceiling=GROWTH_SATURATION_DR,
                      residual=EXPONENTIAL_RESIDUAL, min_efolds=EXPONENTIAL_MIN_EFOLDS):
    """The exponential phase of one amplitude series and its fitted growth rate.

    The phase ends at the last sample before the amplitude first reaches ``ceiling`` (the
    linear regime's end; the last sample if it never does) and reaches back, one sample at
    a time, as long as one exponential fits every sample of it with an rms residual of
    ``ln amplitude`` at most ``residual`` and each new sample lies within ``residual``
    of the exponential fitted without it: where it stops is the floor (the
    seed's plateau, the set-up transient or the steady response).  It counts only if it spans at least
    ``min_efolds`` e-folds and :data:`MIN_SAMPLES` samples.

    Parameters
    ----------
    t : (m,) array
        Sample times (code units), increasing.
    amplitude : (m,) array
        The mode's amplitude at each (> 0 where it is read).

    Returns
    -------
    dict or None
        ``rate`` (per code time), ``rate_stderr``, ``residual_rms`` (ln amplitude),
        ``window`` ``[t_start, t_end]``, ``samples``, ``efolds``, ``seed`` (the fitted
        amplitude at ``t_start``), ``seed_t0`` (extrapolated to t = 0), ``start`` and
        ``end`` (sample indices); None if no such phase.

    Examples
    --------
    A plateau at 1e-8 until t = 2, then growth at 1.5 per unit time to 1: the phase ends
    below 0.01 and begins at the corner:

    >>> import numpy as np
    >>> from ringtheory.experiments.edge_growth import exponential_phase
    >>> t = np.linspace(0.0, 14.0, 57)
    >>> a = np.maximum(1e-8, 1e-8 * np.exp(1.5 * (t - 2.0)))
    >>> p = exponential_phase(t, a, ceiling=0.01)
    >>> round(p["rate"], 3), round(p["window"][0], 2), round(p["window"][1], 2)
    (1.5, 2.0, 11.0)
    >>> exponential_phase(t, np.full(t.size, 1e-8)) is None     # nothing grows
    True
    """
    from ringtheory._validation import as_finite, check_shape, positive_scalar

    t = as_finite(t, "t")
    a = as_finite(amplitude, "amplitude")
    check_shape(a, "amplitude", t.shape)
    ceiling = positive_scalar(ceiling, "ceiling")
    residual = positive_scalar(residual, "residual")
    over = np.nonzero(a >= ceiling)[0]
    end = (int(over[0]) - 1) if over.size else t.size - 1
    if end + 1 < MIN_SAMPLES:
        return None
    # the phase reaches back no further than the last non-positive sample (no logarithm)
    zero = np.nonzero(a[: end + 1] <= 0)[0]
    first = int(zero[-1]) + 1 if zero.size else 0
    if end + 1 - first < MIN_SAMPLES:
        return None
    y = np.full(a.shape, -np.inf)
    y[a > 0] = np.log(a[a > 0])
    best = None
    for start in range(end - MIN_SAMPLES + 1, first - 1, -1):
        # the new sample must lie on the exponential fitted without it (within the
        # residual: a corner into the floor does not), and the whole stretch fit it
        if best is not None and abs(y[start] - (best[1] * t[start] + best[2])) > residual:
            break
        tt, yy = t[start:end + 1], y[start:end + 1]
        p, q = np.polyfit(tt, yy, 1)
        rms = float(np.sqrt(np.mean((yy - (p * tt + q)) ** 2)))
        if rms > residual:
            break
        best = (start, p, q, rms)
    if best is None:
        return None
    start, p, q, rms = best
    tt, yy = t[start:end + 1], y[start:end + 1]
    efolds = p * (tt[-1] - tt[0])
    if p <= 0 or efolds < min_efolds:
        return None
    dof = max(tt.size - 2, 1)
    res = yy - (p * tt + q)
    stderr = math.sqrt(float(res @ res) / dof / float(np.sum((tt - tt.mean()) ** 2)))
    return {"rate": float(p), "rate_stderr": stderr, "residual_rms": rms,
            "window": [float(tt[0]), float(tt[-1])], "samples": int(tt.size),
            "efolds": float(efolds), "seed": float(math.exp(p * tt[0] + q)),
            "seed_t0": float(math.exp(q)), "start": int(start), "end": int(end)}


def section2_rate(n, radius, h, alpha, c, *, gm=1.0, epsilon=None, k=None, fastest=True):
    """Section 2's growth rate (per code time) for a ring whose epsilon = rho h^2 / m is
    ``epsilon`` (its measured value with its neighbours; default the isolated ring's).

    The cubic (15) with the exact lattice sums (as ``spectrum.growth_rates``: ring units
    of ``spectrum.ring_units``, eta^2 = 0.01 h^2), its g = 2 alpha c h / epsilon
    rescaled by epsilon_isolated / ``epsilon`` (the m_j / rho_j = h^2 / epsilon of the
    SPH force), solved by ``dispersion.dispersion_roots`` for every k = 0..n // 2, or at
    ``k`` alone with ``fastest=False`` (then ``fastest_k`` and ``fastest_rate`` are None).

    Returns
    -------
    dict
        ``rate`` at ``k`` (None: the fastest k), ``k``, ``fastest_k``, ``fastest_rate``,
        ``g``, ``epsilon``, ``epsilon_isolated``.

    Examples
    --------
    The paper's ring at its own epsilon, and with twice the density (a neighbour's share):
    not half the rate, since g Phi ~ 0.2 at k = n/2 and the root is not linear in g:

    >>> from ringtheory.experiments.edge_growth import section2_rate
    >>> a = section2_rate(200, 0.9, 0.02217, 0.07, 0.05)
    >>> b = section2_rate(200, 0.9, 0.02217, 0.07, 0.05, epsilon=2 * a["epsilon"])
    >>> a["fastest_k"], round(a["fastest_rate"], 4), round(b["fastest_rate"] / a["fastest_rate"], 3)
    (100, 0.4421, 0.565)
    """
    from ringtheory._validation import positive_scalar
    from ringtheory.dispersion import dispersion_roots
    from ringtheory.lattice import lattice_sums
    from ringtheory.spectrum import ring_units

    ru = ring_units(n, radius, h, alpha, c, gm=gm)
    eps = ru["epsilon"] if epsilon is None else positive_scalar(epsilon, "epsilon")
    g = ru["g"] * ru["epsilon"] / eps
    if k is None and not fastest:
        raise ValueError("k must be given when fastest is False")
    ks = np.arange(int(n) // 2 + 1) if fastest else np.array([int(k)])
    phi, psi = lattice_sums(ks, int(n), ru["h"], ru["eta2"])
    omega = np.asarray(dispersion_roots(g, phi, psi), dtype=complex)
    rate = np.max(-omega.imag, axis=-1) * ru["Omega"]
    top = int(1 + np.argmax(rate[1:])) if fastest else None
    kk = top if k is None else int(k)
    at = float(rate[kk]) if fastest else float(rate[0])
    return {"rate": at, "k": kk, "fastest_k": top,
            "fastest_rate": float(rate[top]) if fastest else None, "g": float(g),
            "epsilon": float(eps), "epsilon_isolated": float(ru["epsilon"])}


def section2_history(x, k, stop=None):
    """Section 2's rate (per code time) at lattice wavenumber ``k`` for ring 0 at every
    sample of run ``x``: its measured mean radius and epsilon = rho h^2 / m there.

    The same cubic (15) as :func:`section2_rate` (exact lattice sums with eta^2 = 0.01
    h^2, g = 2 alpha c h / epsilon in ring units), for the one k.  ``stop(i, rates)``,
    if given, is asked after each sample and ends the history early when true.

    Returns
    -------
    (m,) array

    Examples
    --------
    >>> from ringtheory.experiments.edge_growth import section2_history, section2_rate
    >>> x = {"records": [{"R": [0.9], "rho": [0.01]}], "ring0_particles": 200,
    ...      "ring_masses": [2e-3], "h": 0.02217, "alpha": 0.07, "c": 0.05, "gm": 1.0}
    >>> eps = 0.01 * 0.02217 ** 2 / 1e-5
    >>> rate = section2_history(x, 100)[0]
    >>> bool(abs(rate / section2_rate(200, 0.9, 0.02217, 0.07, 0.05, epsilon=eps,
    ...                               k=100)["rate"] - 1) < 1e-12)
    True
    """
    from ringtheory.dispersion import dispersion_roots
    from ringtheory.lattice import lattice_sums
    from ringtheory.model import kepler_frequency

    n0 = int(x["ring0_particles"])
    m0 = x["ring_masses"][0] / n0
    h, gm = float(x["h"]), float(x["gm"])
    out = []
    for rec in x["records"]:
        a = float(rec["R"][0])
        eps = float(rec["rho"][0]) * h * h / m0
        hr = h / a
        phi, psi = lattice_sums(int(k), n0, hr, 0.01 * hr * hr)
        g = 2.0 * x["alpha"] * x["c"] * math.sqrt(a / gm) * hr / eps
        omega = np.asarray(dispersion_roots(g, phi, psi), dtype=complex)
        out.append(float(np.max(-omega.imag)) * float(kepler_frequency(a, gm)))
        if stop is not None and stop(len(out) - 1, out):
            break
    return np.asarray(out)


def grown_from_first_sample(x, k, amplitude, target):
    """When ring 0's mode ``k`` reaches ``target`` (dr) grown from ``amplitude`` at the
    first sample at section 2's rate with the measured radius and epsilon of every sample
    (:func:`section2_history`, trapezoidal in t; past the last sample at its rate).

    Returns
    -------
    dict
        ``t`` (code time; None if the rate is not positive at the end and the target is
        not reached), ``mean_rate`` (the history's mean rate up to ``t``).

    Examples
    --------
    >>> from ringtheory.experiments.edge_growth import grown_from_first_sample
    >>> x = {"t": [0.0, 1.0], "records": [{"R": [0.9], "rho": [0.01]}] * 2,
    ...      "ring0_particles": 200, "ring_masses": [2e-3], "h": 0.02217, "alpha": 0.07,
    ...      "c": 0.05, "gm": 1.0}
    >>> g = grown_from_first_sample(x, 100, 1e-8, 1e-8 * math.e ** 5)
    >>> round(g["t"] * g["mean_rate"], 6)           # five e-folds
    5.0
    """
    t = np.asarray(x["t"], dtype=float)
    need = math.log(target / amplitude)
    total = [0.0]

    def reached(i, rates):             # the history is read only until the target
        if i:
            total[0] += 0.5 * (rates[i] + rates[i - 1]) * (t[i] - t[i - 1])
        return total[0] >= need

    rate = section2_history(x, k, stop=reached)
    t = t[: rate.size]
    grown = np.concatenate(([0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))))
    above = np.nonzero(grown >= need)[0]
    if above.size:
        i = int(above[0])
        if i == 0:
            return {"t": float(t[0]), "mean_rate": float(rate[0])}
        f = (need - grown[i - 1]) / (grown[i] - grown[i - 1])
        when = float(t[i - 1] + f * (t[i] - t[i - 1]))
    elif rate[-1] > 0:
        when = float(t[-1] + (need - grown[-1]) / rate[-1])
    else:
        return {"t": None, "mean_rate": float(np.mean(rate))}
    return {"t": when, "mean_rate": float(need / (when - t[0])) if when > t[0] else float(rate[0])}


def continuum_spectrum(run, zeta_over_nu, m_values=CONTINUUM_M):
    """The continuum's global modes for the run's annulus, or None without the solver.

    The one door to ``ringtheory.global_modes.growth_spectrum(m_values, *, profile, nu,
    gm, zeta_over_nu, beta)`` (the frozen Gaussian of the paper's annulus, the run's nu and
    G M, constant nu): a list of objects with ``.m``, ``.rate`` (per code time),
    ``.rate_per_rev_r1`` and ``.r_peak``.  None while that module is not installed (the
    rules then answer "undetermined").

    Examples
    --------
    >>> from ringtheory.experiments.edge_growth import continuum_spectrum
    >>> import importlib.util
    >>> spec = continuum_spectrum({"nu": 2.5e-4, "gm": 1.0}, 2.0, m_values=(1,))
    >>> spec is None or all(hasattr(g, "rate") for g in spec)
    True
    """
    try:
        from ringtheory.global_modes import growth_spectrum
    except ImportError:
        return None
    return list(growth_spectrum(tuple(m_values), profile="gaussian", nu=run["nu"],
                                gm=run["gm"], zeta_over_nu=float(zeta_over_nu), beta=0.0))


def _series(records, key):
    return [r.get(key) for r in records]


def _ring_counts(x):
    idx = x.get("ring_index")
    if idx is None:
        return None
    return [int(v) for v in np.bincount(np.asarray(idx))]


def _long_waves(t, records, i_end, ring):
    """The fit of ring ``ring``'s largest m <= MODE_MAX at sample ``i_end``."""
    amp = np.array([r["modes"][ring] for r in records], dtype=float)   # (samples, MODE_MAX)
    m = int(np.argmax(amp[i_end])) + 1
    fit = exponential_phase(t[: i_end + 1], amp[: i_end + 1, m - 1])
    return {"ring": ring, "m": m, "amplitude_dr": float(amp[i_end, m - 1]), "fit": fit}


def edge_growth(x):
    """The growing perturbation of one annulus run's inner edge, measured.

    Parameters
    ----------
    x : dict
        A :func:`ringtheory.experiments.annulus.long_series` result (with its
        ``records``).

    Returns
    -------
    dict or None
        None when the records carry no lattice spectrum (a run made before ring_profile
        recorded it: rerun it in a fresh ``--out``).  Else ``n0``; ``k``, ``k_over_n``,
        ``wavelength_spacings`` of ring 0's saturating mode, ``first_t`` and
        ``first_amplitude_dr`` (its amplitude at the first sample); ``saturated`` (it reached
        :data:`GROWTH_SATURATION_DR`), ``saturation_revolutions``; ``fit``
        (:func:`exponential_phase`, or None), ``rate``, ``efolding_revolutions``,
        ``rate_per_rev_r1``, ``seed_dr`` and ``seed_t0_dr``; ``steady`` (``k`` and
        ``amplitude_dr``: ring 0's largest other wavenumber, median over the samples
        before the phase); ``epsilon`` (ring 0's measured rho h^2 / m over the phase) and
        ``epsilon_isolated``; ``section2`` (coupled: the rate at k with the measured
        epsilon; ``isolated``: with the isolated ring's; each with its fastest k);
        ``long_waves`` (rings 0-2's largest m <= MODE_MAX and its fit); ``rings`` (each
        recorded ring's short-wave envelope: its peak k, particles, saturation time and
        fit); ``place`` (the recorded ring whose envelope saturates first) and
        ``first_breakup_rings`` (every ring's 0.1 dr crossing, from the run).

    Examples
    --------
    A run whose records predate the lattice spectrum has nothing to measure (a made-up
    run with one growing mode is measured in tests/test_edge_growth.py):

    >>> from ringtheory.experiments.edge_growth import edge_growth
    >>> edge_growth({"records": [{"t": 0.1, "modes": [[0.0]]}]}) is None
    True
    """
    records = x.get("records") or []
    if not records or "spectrum0" not in records[0]:
        return None
    t = np.asarray(x["t"], dtype=float)
    rev = x["t"][-1] / x["revolutions"][-1]
    spec = np.asarray(_series(records, "spectrum0"), dtype=float)      # (samples, n0//2+1)
    n0 = int(x["ring0_particles"])
    biggest = spec[:, 1:].max(axis=1)
    over = np.nonzero(biggest >= GROWTH_SATURATION_DR)[0]
    saturated = bool(over.size)
    i_sat = int(over[0]) if saturated else len(t) - 1
    k = int(np.argmax(spec[i_sat, 1:])) + 1
    fit = exponential_phase(t, spec[:, k])
    before = slice(0, fit["start"] if fit else i_sat)
    others = spec[before].copy()
    others[:, [0, k]] = 0.0
    steady_k = [int(np.argmax(row)) for row in others]
    steady = ({"k": int(np.bincount(steady_k).argmax()),
               "amplitude_dr": float(np.median(others.max(axis=1)))} if len(steady_k) else None)
    # ring 0's epsilon = rho h^2 / m over the phase (its particles share one mass)
    m0 = x["ring_masses"][0] / n0
    lo, hi = (fit["start"], fit["end"] + 1) if fit else (0, i_sat + 1)
    rho0 = np.array([r["rho"][0] for r in records[lo:hi]])
    radius = float(np.mean([r["R"][0] for r in records[lo:hi]]))
    eps = float(np.mean(rho0)) * x["h"] ** 2 / m0
    args = dict(n=n0, radius=radius, h=x["h"], alpha=x["alpha"], c=x["c"], gm=x["gm"], k=k)
    coupled = section2_rate(**args, epsilon=eps)
    isolated = section2_rate(**args, fastest=False)
    period_r1 = rev
    rate = fit["rate"] if fit else None
    counts = _ring_counts(x)
    rings = []
    for ring in range(len(records[0]["lattice_peak"])):
        env = np.array([r["lattice_peak"][ring][1] for r in records], dtype=float)
        ks = [int(r["lattice_peak"][ring][0]) for r in records]
        cross = np.nonzero(env >= GROWTH_SATURATION_DR)[0]
        j = int(cross[0]) if cross.size else len(t) - 1
        f = exponential_phase(t, env)
        n_ring = counts[ring] if counts else None
        rings.append({"ring": ring, "k": ks[j], "particles": n_ring,
                      "k_over_n": None if not n_ring else ks[j] / n_ring,
                      "saturation_revolutions": float(t[j] / rev) if cross.size else None,
                      "fit": f, "efolding_revolutions": (1.0 / f["rate"] / rev) if f else None})
    sat = [r for r in rings if r["saturation_revolutions"] is not None]
    place = min(sat, key=lambda r: r["saturation_revolutions"])["ring"] if sat else None
    onsets = x["onsets"][f"{BREAKUP_SCATTER:g}"]
    crossed = [v for v in onsets if v is not None]
    first = [i for i, v in enumerate(onsets) if v is not None and v <= min(crossed) * (1 + 1e-12)]
    return {"n0": n0, "k": k, "k_over_n": k / n0, "wavelength_spacings": n0 / k,
            "first_t": float(t[0]), "first_amplitude_dr": float(spec[0, k]),
            "saturated": saturated,
            "saturation_revolutions": float(t[i_sat] / rev) if saturated else None,
            "fit": fit, "rate": rate,
            "efolding_revolutions": None if not rate else 1.0 / rate / period_r1,
            "rate_per_rev_r1": None if rate is None else rate * period_r1,
            "seed_dr": fit["seed"] if fit else None, "seed_t0_dr": fit["seed_t0"] if fit else None,
            "steady": steady, "epsilon": eps, "epsilon_isolated": isolated["epsilon"],
            "ring0_radius": radius,
            "section2": {"coupled": coupled, "isolated": isolated,
                         "coupled_over_measured": (coupled["rate"] / rate) if rate else None},
            "long_waves": [_long_waves(t, records, i_sat, ring)
                           for ring in range(len(records[0]["modes"]))],
            "rings": rings, "place": place, "first_breakup_rings": first,
            "period_r1": period_r1}
