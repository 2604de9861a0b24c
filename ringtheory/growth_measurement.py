"""Measured growth rate of one linear mode of the SPH ring (paper sections 2-3).

:func:`measure_growth_rate` seeds the SPH ring (``ringtheory.sph.ring``) with
the linear eigenmode k of ``ringtheory.spectrum.eigenmode`` at a tiny
amplitude, integrates it with ``ringtheory.sph.run``, projects the particle
displacements on the mode and fits the exponential growth of the projected
amplitude.  The result is compared with the exact roots of (15) (``model=
"paper"``) and with the full linearisation of the SPH force (``model="full"``)
by ``ringtheory.claims.ring``.

Mode projection
---------------
Particle i sits unperturbed at ``(a, Omega t + Theta_i)``, ``Theta_i = 2 pi i/n``
(the ring scene's order), ``Omega = sqrt(gm) a^-1.5`` with ``gm`` = G M (default 1;
every function here takes it).  Its perturbations are ``q_i = r_i/a - 1`` and
``sigma_i = phi_i - Omega t - Theta_i`` (wrapped to (-pi, pi]).  Their k-th
azimuthal Fourier amplitudes

.. math:: Q_k = \\frac{1}{n}\\sum_i q_i e^{-i k \\Theta_i}, \\qquad
          S_k = \\frac{1}{n}\\sum_i \\sigma_i e^{-i k \\Theta_i}

are projected on the eigenvector ``(A, B)`` of (9)-(10):
``c_k = (A^* Q_k + B^* S_k) / (|A|^2 + |B|^2)``; for the unstable root
``|c_k(t)| \\propto exp(s t)`` with ``s`` the growth rate per code time.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ringtheory._validation import (
    as_finite,
    check_shape,
    finite_scalar,
    integer_scalar,
    nonnegative_scalar,
    positive_scalar,
    ring_particles,
)
from ringtheory.model import _kepler_frequency, rotation_period

__all__ = [
    "GrowthMeasurement",
    "ring_perturbations",
    "mode_amplitude",
    "fit_exponential_rate",
    "measure_growth_rate",
    "measure_growth",
    "keep_modes",
]


#: longest SPH run measure_growth starts, in orbits (200 steps each by default)
_MAX_ORBITS = 1e4


def _finite_complex(x, name):
    try:
        value = complex(x)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a complex number, got {x!r}") from exc
    if not (math.isfinite(value.real) and math.isfinite(value.imag)):
        raise ValueError(f"{name} must be finite, got {x!r}")
    return value


def _ring_radius(radius, gm=1.0):
    """``(radius, gm)`` checked: both finite > 0, and Omega = sqrt(gm) radius**-1.5 a finite
    non-zero float."""
    radius = positive_scalar(radius, "radius")
    gm = positive_scalar(gm, "gm")
    with np.errstate(over="ignore"):
        omega = _kepler_frequency(np.float64(radius), gm)
    if not 0 < omega < math.inf:
        raise ValueError(f"radius = {radius!r} is outside the float range (Omega = sqrt(gm) "
                         f"radius**-1.5 = {omega}, gm = {gm!r})")
    return radius, gm


def ring_perturbations(positions, t, radius, *, gm=1.0):
    """Radial and azimuthal perturbations ``q_i``, ``sigma_i`` of a ring (eqs. 9-10).

    Parameters
    ----------
    positions : (n, 2) array
        Particle positions in code units, particle i unperturbed at azimuth
        ``2 pi i / n`` at t = 0.
    t : float
        Code time.
    radius : float
        Unperturbed ring radius a.
    gm : float > 0
        G M of the central mass (default 1): ``Omega = sqrt(gm) a^-1.5``.

    Returns
    -------
    q, sigma : (n,) arrays
        ``q_i = r_i/a - 1``; ``sigma_i = phi_i - Omega t - Theta_i`` wrapped to (-pi, pi].

    Examples
    --------
    An 8-particle ring seeded with its k = 2 eigenmode (azimuthal-dominated, ``|B| = 1``):

    >>> import numpy as np
    >>> from ringtheory.growth_measurement import ring_perturbations
    >>> from ringtheory.sph.scenes import ring
    >>> scene = ring(8, 1.0, h=0.5, alpha=0.07, c=0.05, mode=2, amplitude=1e-3)
    >>> q, sigma = ring_perturbations(scene.positions, 0.0, 1.0)
    >>> print(np.round(sigma * 1e3, 4) + 0.0)                 # 1e-3 cos(2 Theta)
    [ 1.  0. -1.  0.  1.  0. -1.  0.]
    >>> bool(np.max(np.abs(q)) < 1e-5)
    True
    """
    positions = check_shape(as_finite(positions, "positions"), "positions", (None, 2))
    t = finite_scalar(t, "t")
    radius, gm = _ring_radius(radius, gm)
    n = positions.shape[0]
    return _q_sigma(positions, t, radius, 2.0 * np.pi * np.arange(n) / n, gm)


def _q_sigma(positions, t, radius, theta, gm=1.0):
    """The ring variables q, sigma (:func:`ringtheory.sph.diagnostics.ring_variables`)."""
    from ringtheory.sph.diagnostics import ring_variables

    return ring_variables(positions, t, radius, theta, gm)


def mode_amplitude(positions, t, radius, k, A=1.0, B=0.0, *, gm=1.0):
    """Complex amplitude of mode k in the ring's displacements (module docstring).

    Parameters
    ----------
    positions : (n, 2) array
    t : float
        Code time.
    radius : float
        Ring radius a.
    k : int
        Azimuthal wave number, ``0 <= k <= n/2``.
    A, B : complex
        Eigenvector components of q and sigma (eqs. 9-10); the default (1, 0)
        returns the radial Fourier amplitude ``Q_k`` alone.
    gm : float > 0
        G M of the central mass (default 1).

    Returns
    -------
    complex
        ``(A^* Q_k + B^* S_k) / (|A|^2 + |B|^2)``.

    Examples
    --------
    A real mode ``amplitude cos(k Theta)`` projects to half its amplitude on ``e^{ik Theta}``:

    >>> from ringtheory import eigenmode
    >>> from ringtheory.growth_measurement import mode_amplitude
    >>> from ringtheory.sph.scenes import ring
    >>> scene = ring(8, 1.0, h=0.5, alpha=0.07, c=0.05, mode=2, amplitude=1e-3)
    >>> mode = eigenmode(8, 1.0, 0.5, 0.07, 0.05, 2)
    >>> c2 = mode_amplitude(scene.positions, 0.0, 1.0, 2, mode.A, mode.B)
    >>> round(float(abs(c2)) * 1e3, 6)
    0.5
    >>> bool(abs(mode_amplitude(scene.positions, 0.0, 1.0, 3, mode.A, mode.B)) < 1e-15)
    True
    """
    q, sigma = ring_perturbations(positions, t, radius, gm=gm)
    n = q.size
    k = integer_scalar(k, "k", minimum=0)
    if k > n // 2:
        raise ValueError(f"k must be <= n/2 = {n // 2}, got {k}")
    A = _finite_complex(A, "A")
    B = _finite_complex(B, "B")
    scale = max(abs(A), abs(B))
    if scale == 0:
        raise ValueError("A and B must not both be zero")
    A, B = A / scale, B / scale                 # (A, B) and its multiples: same projection
    norm = abs(A) ** 2 + abs(B) ** 2            # up to the factor 1/scale, restored below
    phase = np.exp(-1j * k * 2.0 * np.pi * np.arange(n) / n)
    Q = np.mean(q * phase)
    S = np.mean(sigma * phase)
    return (np.conj(A) * Q + np.conj(B) * S) / norm / scale


def fit_exponential_rate(t, amplitude):
    """Least-squares slope of ``log|amplitude|`` against t, and its standard error.

    Parameters
    ----------
    t : (m,) array
        Times (m >= 3).
    amplitude : (m,) array, complex or real, non-zero

    Returns
    -------
    rate, stderr : float
        Fitted ``d log|amplitude| / dt`` and its standard error.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.growth_measurement import fit_exponential_rate
    >>> t = np.linspace(0.0, 2.0, 5)
    >>> rate, stderr = fit_exponential_rate(t, 1e-7 * np.exp(0.44 * t))
    >>> round(rate, 6), bool(stderr < 1e-12)
    (0.44, True)
    """
    t = as_finite(t, "t")
    amp = np.abs(as_finite(amplitude, "amplitude", dtype=complex))
    if t.ndim != 1 or t.size < 3:
        raise ValueError(f"t must be a 1-D array of at least 3 times, got shape {t.shape}")
    check_shape(amp, "amplitude", (t.size,))
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(amp)) and np.all(amp > 0)):
        raise ValueError("t and amplitude must be finite and amplitude non-zero")
    y = np.log(amp)
    design = np.vstack([t, np.ones_like(t)]).T
    coef, *_ = np.linalg.lstsq(design, y, rcond=None)
    resid = y - design @ coef
    dof = max(t.size - 2, 1)
    s2 = float(resid @ resid) / dof
    var = s2 / float(np.sum((t - t.mean()) ** 2))
    return float(coef[0]), math.sqrt(var)


@dataclass(frozen=True)
class GrowthMeasurement:
    """One measured growth rate and how it was obtained.

    Attributes
    ----------
    k : int
    rate : float
        Fitted growth rate per code time.
    rate_stderr : float
        Standard error of the fit.
    predicted_rate : float
        ``eigenmode(..., model=model).growth_rate`` used to seed and size the run.
    model : str
        The linear model whose eigenmode seeded the run.
    times : (m,) array
        Snapshot times (code units).
    amplitude : (m,) complex array
        Projected mode amplitude at each time.
    window : (float, float)
        Fitted time window.
    t_end, dt : float
        Run length and time step.
    steps : int
    seconds : float
        Wall time of the run.
    filters : int
        How many times the ring was filtered back to modes 0, +-k (:func:`keep_modes`).
    filter_interval : float
        Code time between filters.
    gm : float
        G M of the central mass of the run.

    Examples
    --------
    >>> from ringtheory.growth_measurement import measure_growth
    >>> m = measure_growth(200, 0.9, 0.02217, 0.07, 0.05, 100, samples=20)
    >>> m.k, m.model, m.times.shape, m.filters
    (100, 'full', (21,), 0)
    >>> round(m.predicted_rate, 4), bool(abs(m.rate / m.predicted_rate - 1) < 1e-3)
    (0.4421, True)
    """

    k: int
    rate: float
    rate_stderr: float
    predicted_rate: float
    model: str
    times: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    window: tuple
    t_end: float
    dt: float
    steps: int
    seconds: float
    filters: int = 0
    filter_interval: float = math.inf
    gm: float = 1.0

def _ring_state_variables(positions, velocities, t, radius, theta, gm=1.0):
    """q, sigma, dq/dtau, dsigma/dtau of every particle (eqs. 9-10, appendix A2)."""
    omega = _kepler_frequency(radius, gm)
    x, y = positions[:, 0], positions[:, 1]
    r = np.hypot(x, y)
    vr = (x * velocities[:, 0] + y * velocities[:, 1]) / r
    vphi = (x * velocities[:, 1] - y * velocities[:, 0]) / r
    q, sigma = _q_sigma(positions, t, radius, theta, gm)
    return q, sigma, vr / (radius * omega), vphi / (r * omega) - 1.0


def _place_ring(q, sigma, dq, dsigma, t, radius, theta, gm=1.0):
    """Positions and velocities from the ring variables (inverse of the above): the scene
    builder's placement, with the particles' unperturbed angles advanced to time ``t``."""
    from ringtheory.sph.scenes import _place

    return _place(radius, theta + _kepler_frequency(radius, gm) * t, q, sigma, dq, dsigma, gm)


def keep_modes(positions, velocities, t, radius, k, theta=None, *, gm=1.0):
    """Remove every azimuthal Fourier component except 0 and +-k from a ring.

    Applied to the four ring variables ``q, sigma, dq/dtau, dsigma/dtau``
    (eqs. 9-10).  In the linear regime the modes evolve independently, so this
    leaves the evolution of mode k untouched and only removes the round-off
    seeded parasites (the fastest mode, k ~ n/2, grows by e^40 in ~70 code time
    on the paper's ring and would otherwise swamp a slow mode).

    Parameters
    ----------
    positions, velocities : (n, 2) arrays
    t : float
        Code time (the reference angle is ``Omega t``).
    radius : float
    k : int
    theta : (n,) array, optional
        Unperturbed azimuths; default ``2 pi i / n``.
    gm : float > 0
        G M of the central mass (default 1): the ring variables' Omega and the
        Keplerian velocities of the placement.

    Returns
    -------
    positions, velocities : (n, 2) arrays

    Examples
    --------
    A k = 3 radial ripple on a ring seeded with k = 2 is filtered out; k = 2 stays:

    >>> import numpy as np
    >>> from ringtheory.growth_measurement import keep_modes, mode_amplitude
    >>> from ringtheory.sph.scenes import ring
    >>> scene = ring(8, 1.0, h=0.5, alpha=0.07, c=0.05, mode=2, amplitude=1e-3)
    >>> theta = np.asarray(scene.theta0)
    >>> noisy = scene.positions * (1 + 1e-4 * np.cos(3 * theta))[:, None]
    >>> round(float(abs(mode_amplitude(noisy, 0.0, 1.0, 3))) * 1e4, 4)
    0.5
    >>> pos, vel = keep_modes(noisy, scene.velocities, 0.0, 1.0, 2)
    >>> bool(abs(mode_amplitude(pos, 0.0, 1.0, 3)) < 1e-15)
    True
    >>> round(float(abs(mode_amplitude(pos, 0.0, 1.0, 2, A=0, B=1))) * 1e3, 6)  # k = 2
    0.5
    """
    positions = check_shape(as_finite(positions, "positions"), "positions", (None, 2))
    n = positions.shape[0]
    velocities = check_shape(as_finite(velocities, "velocities"), "velocities", (n, 2))
    t = finite_scalar(t, "t")
    radius, gm = _ring_radius(radius, gm)
    k = integer_scalar(k, "k", minimum=0)
    theta = (2.0 * np.pi * np.arange(n) / n if theta is None
             else check_shape(as_finite(theta, "theta"), "theta", (n,)))
    phase = np.exp(1j * k * theta)
    kept = []
    for x in _ring_state_variables(positions, velocities, t, radius, theta, gm):
        xk = np.mean(x * np.conj(phase))
        factor = 1.0 if 2 * k == n else 2.0
        kept.append(np.mean(x) + factor * np.real(xk * phase))
    return _place_ring(*kept, t, radius, theta, gm)


def measure_growth(n, radius, h, alpha, c, k, *, eta2=None, amplitude=1e-7, efolds=3.0,
                   skip_efolds=0.5, samples=100, dt=None, filter_efolds=10.0, progress=False,
                   gm=1.0):
    """Run the SPH ring seeded with eigenmode k and fit its growth (sections 2-3).

    Parameters
    ----------
    n : int >= 3 (``ringtheory._validation.RING_MINIMUM["linear"]``)
        Particles in the ring (paper: 200).
    radius : float
        Ring radius a in code units (paper: 0.9).
    h : float
        Smoothing length, code units.
    alpha, c : float
        Viscosity coefficient and sound speed (paper: 0.07, 0.05).
    k : int
        Azimuthal wave number, ``1 <= k <= n/2``.
    eta2 : float, optional
        eta^2 in code units; default ``0.01 h^2``.
    amplitude : float
        Seed amplitude (``max(|A|, |B|) = 1``); 1e-7 keeps the run linear:
        after ``efolds`` e-foldings it is ~2e-6, and the neglected second-order
        terms are that much smaller than the first-order ones.
    efolds : float
        Run length in predicted e-folding times (``1 / growth_rate`` of the
        ``model="full"`` eigenmode).
    skip_efolds : float
        Initial part (in e-folding times, at least one orbit) left out of the
        fit, so that any transient from the seeding has decayed.
    samples : int >= 10
        Number of amplitude samples over the run.
    dt : float, optional
        Time step; default the integrator's (200 steps per orbit).
    filter_efolds : float
        Every ``filter_efolds / max_rate`` code time (``max_rate`` the fastest
        growth rate of the ring, ``growth_rates(..., model="full")``) the ring
        is filtered back to its Fourier modes 0 and +-k (:func:`keep_modes`),
        so that modes seeded by round-off (1e-16) stay below ~1e-16 e^10 of the
        radius, far under the 1e-7 seed.  Runs shorter than that are not filtered.
    progress : bool
        A progress line on stderr per sample block.
    gm : float > 0
        G M of the central mass (default 1): the ring's orbits, its eigenmode (ring-unit
        sound speed ``c sqrt(radius / gm)``) and the rates per code time follow it.

    Returns
    -------
    GrowthMeasurement

    Examples
    --------
    Mode k = 100 of the paper's ring, 20 samples (under a second):

    >>> from ringtheory.growth_measurement import measure_growth
    >>> m = measure_growth(200, 0.9, 0.02217, 0.07, 0.05, 100, samples=20)
    >>> round(m.rate, 3), round(m.predicted_rate, 3)
    (0.442, 0.442)
    >>> [round(x, 3) for x in m.window]        # one orbit skipped, then 3 e-foldings
    [5.365, 12.151]
    """
    import time

    from ringtheory.spectrum import eigenmode, growth_rates
    from ringtheory.sph.integrator import run
    from ringtheory.sph.scenes import ring

    n = ring_particles(n)
    radius = positive_scalar(radius, "radius")
    gm = positive_scalar(gm, "gm")
    h = positive_scalar(h, "h")
    alpha = positive_scalar(alpha, "alpha")
    c = positive_scalar(c, "c")
    k = integer_scalar(k, "k", minimum=1)
    if k > n // 2:
        raise ValueError(f"k must be <= n/2 = {n // 2}, got {k}")
    if eta2 is not None:
        eta2 = nonnegative_scalar(eta2, "eta2")
    amplitude = positive_scalar(amplitude, "amplitude")
    efolds = positive_scalar(efolds, "efolds")
    skip_efolds = nonnegative_scalar(skip_efolds, "skip_efolds")
    samples = integer_scalar(samples, "samples", minimum=10)
    filter_efolds = positive_scalar(filter_efolds, "filter_efolds")
    if dt is not None:
        dt = positive_scalar(dt, "dt")

    mode = eigenmode(n, radius, h, alpha, c, k, eta2=eta2, model="full", gm=gm)
    predicted = float(mode.growth_rate)
    if not predicted > 0:
        raise ValueError(f"mode k={k} does not grow (predicted rate {predicted}); nothing to fit")
    period = rotation_period(radius, gm)
    t_skip = max(skip_efolds / predicted, period)
    t_end = t_skip + efolds / predicted
    if not t_end <= _MAX_ORBITS * period:
        raise ValueError(f"the run would last {t_end / period:.3g} orbits (> {_MAX_ORBITS:g}): the "
                         f"predicted rate {predicted:.3g} is too small for efolds={efolds!r}, "
                         f"skip_efolds={skip_efolds!r} (alpha, c or h too small, or eta2 too large)")
    in_window = int(np.count_nonzero(np.linspace(0.0, t_end, samples + 1) >= t_skip))
    if in_window < 3:
        raise ValueError(f"efolds={efolds!r} is too short for the fit: the window [{t_skip:.6g}, "
                         f"{t_end:.6g}] holds {in_window} of the samples={samples} sample times "
                         f"(at least 3 needed); raise efolds or samples, or lower skip_efolds")
    # the eigenmode held above seeds the ring (ring() would solve the same mode again)
    scene = ring(n, radius, h=h, alpha=alpha, c=c, eta2=eta2, mode=k, amplitude=amplitude, gm=gm,
                 eigenmode=mode)
    A, B = complex(mode.A), complex(mode.B)
    steps = steps_at_restart = 0

    # round-off seeds every other mode; the fastest grows at max_rate.  Filter the
    # ring back to modes 0, +-k whenever it has had time to grow by e^filter_efolds.
    max_rate = float(np.max(growth_rates(n, radius, h, alpha, c, eta2=eta2,
                                         model="full", gm=gm).growth_rate))
    filter_interval = filter_efolds / max_rate if max_rate > 0 else math.inf
    times = np.linspace(0.0, t_end, samples + 1)
    amps = np.empty(times.size, dtype=complex)
    amps[0] = mode_amplitude(scene.positions, 0.0, radius, k, A, B, gm=gm)
    theta = np.asarray(scene.theta0)
    state, offset, last_filter, filters = scene, 0.0, 0.0, 0
    t0 = time.perf_counter()
    for s, t in enumerate(times[1:], 1):
        state = run(state, float(t) - offset, dt=dt, progress=False)
        dt = state.dt
        steps += state.step - steps_at_restart
        steps_at_restart = state.step
        now = offset + state.time
        amps[s] = mode_amplitude(state.positions, now, radius, k, A, B, gm=gm)
        if s < samples and now - last_filter >= filter_interval:
            pos, vel = keep_modes(state.positions, state.velocities, now, radius, k, theta, gm=gm)
            state = scene.with_(positions=pos, velocities=vel)
            offset, last_filter, steps_at_restart = now, now, 0
            filters += 1
        if progress and (s % max(1, samples // 10) == 0 or s == samples):
            import sys

            print(f"  growth k={k}: t={now:.4g}/{t_end:.4g}  |c|={abs(amps[s]):.3e}",
                  file=sys.stderr, flush=True)
    seconds = time.perf_counter() - t0
    sel = times >= t_skip
    rate, err = fit_exponential_rate(times[sel], amps[sel])
    return GrowthMeasurement(k=k, rate=rate, rate_stderr=err, predicted_rate=predicted,
                             model="full", times=times, amplitude=amps,
                             window=(float(t_skip), float(t_end)), t_end=float(t_end),
                             dt=float(dt), steps=int(steps), seconds=seconds, filters=filters,
                             filter_interval=float(filter_interval), gm=gm)


def measure_growth_rate(n, radius, h, alpha, c, k, *, eta2=None, amplitude=1e-7, efolds=3.0,
                        skip_efolds=0.5, samples=100, dt=None, progress=False, gm=1.0):
    """Measured growth rate (per code time) of linear mode k of the SPH ring.

    Seeds ``ringtheory.sph.ring(..., mode=k, amplitude=amplitude)`` with the
    eigenmode of ``ringtheory.spectrum.eigenmode`` (full linearisation), runs
    ``ringtheory.sph.run`` for ``skip_efolds + efolds`` predicted e-folding
    times, projects the displacements on the mode (module docstring) and fits
    ``log|c_k(t)|`` by least squares after the first ``skip_efolds``.  To be
    compared with ``growth_rates(...).growth_rate[k]`` (eq. 15) -- the
    measurement itself does not assume either model beyond the seeding and
    the run length.

    Parameters
    ----------
    n, radius, h, alpha, c, k, eta2, amplitude, efolds, skip_efolds, samples, dt, progress, gm
        See :func:`measure_growth`.

    Returns
    -------
    float
        The fitted growth rate, per unit code time.

    Examples
    --------
    Mode k = 100 of the paper's ring (under a second), against (15):

    >>> from ringtheory import growth_rates, measure_growth_rate
    >>> rate = measure_growth_rate(200, 0.9, 0.02217, 0.07, 0.05, 100)
    >>> predicted = growth_rates(200, 0.9, 0.02217, 0.07, 0.05).growth_rate[100]
    >>> bool(abs(rate / predicted - 1) < 1e-3)
    True
    """
    return measure_growth(n, radius, h, alpha, c, k, eta2=eta2, amplitude=amplitude,
                          efolds=efolds, skip_efolds=skip_efolds, samples=samples, dt=dt,
                          progress=progress, gm=gm).rate
