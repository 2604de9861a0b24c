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
(the ring scene's order).  Its perturbations are ``q_i = r_i/a - 1`` and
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
    check_shape,
    finite_scalar,
    integer_scalar,
    nonnegative_scalar,
    positive_scalar,
)

__all__ = [
    "GrowthMeasurement",
    "ring_perturbations",
    "mode_amplitude",
    "fit_exponential_rate",
    "measure_growth_rate",
    "measure_growth",
]


def _finite_complex(x, name):
    try:
        value = complex(x)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a complex number, got {x!r}") from exc
    if not (math.isfinite(value.real) and math.isfinite(value.imag)):
        raise ValueError(f"{name} must be finite, got {x!r}")
    return value


def ring_perturbations(positions, t, radius):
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

    Returns
    -------
    q, sigma : (n,) arrays
        ``q_i = r_i/a - 1``; ``sigma_i = phi_i - Omega t - Theta_i`` wrapped to (-pi, pi].
    """
    positions = check_shape(np.asarray(positions, dtype=float), "positions", (None, 2))
    if not np.all(np.isfinite(positions)):
        raise ValueError("positions must be finite")
    t = finite_scalar(t, "t")
    radius = positive_scalar(radius, "radius")
    n = positions.shape[0]
    theta = 2.0 * np.pi * np.arange(n) / n
    r = np.hypot(positions[:, 0], positions[:, 1])
    phi = np.arctan2(positions[:, 1], positions[:, 0])
    sigma = np.angle(np.exp(1j * (phi - radius**-1.5 * t - theta)))
    return r / radius - 1.0, sigma


def mode_amplitude(positions, t, radius, k, A=1.0, B=0.0):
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

    Returns
    -------
    complex
        ``(A^* Q_k + B^* S_k) / (|A|^2 + |B|^2)``.
    """
    q, sigma = ring_perturbations(positions, t, radius)
    n = q.size
    k = integer_scalar(k, "k", minimum=0)
    if k > n // 2:
        raise ValueError(f"k must be <= n/2 = {n // 2}, got {k}")
    A = _finite_complex(A, "A")
    B = _finite_complex(B, "B")
    norm = abs(A) ** 2 + abs(B) ** 2
    if norm == 0:
        raise ValueError("A and B must not both be zero")
    phase = np.exp(-1j * k * 2.0 * np.pi * np.arange(n) / n)
    Q = np.mean(q * phase)
    S = np.mean(sigma * phase)
    return (np.conj(A) * Q + np.conj(B) * S) / norm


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
    """
    t = np.asarray(t, dtype=float)
    amp = np.abs(np.asarray(amplitude))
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
