"""An independent 1D solver of the thin-disc diffusion equation (paper section 1).

.. math:: \\partial_t\\Sigma = \\frac{3}{r}\\partial_r\\left[r^{1/2}\\partial_r
          (\\nu\\Sigma r^{1/2})\\right]

by the method of lines, as a check on the Green's-function solution of
:mod:`ringtheory.spreading` that shares none of its code.  With constant
``nu``, ``x = r^{1/2}`` and ``F = Sigma r^{1/2}`` the equation becomes

.. math:: \\partial_t F = \\frac{3\\nu}{4x^2}\\,\\partial_x^2 F ,

discretised with second-order central differences on a grid uniform in x and
integrated in time with ``scipy.integrate.solve_ivp`` (BDF, sparse Jacobian).
The viscous torque is ``G = -3 pi nu Sigma r^{1/2} = -3 pi nu F`` (G M = 1),
so the zero-torque inner boundary at ``r_in`` is ``F(x_in) = 0``; with
``r_in = 0`` this is the boundary of the Lynden-Bell & Pringle solution.  At
``r_out``, far beyond the spread, ``F = 0`` as well.

The initial Gaussian (1) is truncated, so the cell values are cell averages
of ``F_0`` (computed exactly piecewise around the jumps); point sampling would
put an O(h) error in the mass and spoil the second order.
"""
from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from ringtheory import _validation as V

__all__ = ["SpreadingSolution", "solve_spreading", "convergence_order"]


@dataclass(frozen=True)
class SpreadingSolution:
    """Method-of-lines solution on the grid ``r = x**2``.

    Attributes
    ----------
    r : (n + 2,) ndarray
        Grid radii, boundaries included (``r[0] = r_in``, ``r[-1] = r_out``).
    t : (m,) ndarray
        Output times.
    sigma : (m, n + 2) ndarray
        Surface density at ``(t[i], r[j])``; 0 on the boundaries except at
        ``r_in = 0``, where ``Sigma(0) = dF/dx(0)`` is extrapolated.
    mass, angular_momentum : (m,) ndarray
        ``Int 2 pi r Sigma dr`` and ``Int 2 pi r^(3/2) Sigma dr`` by the
        trapezoidal rule in x (second order, like the scheme).
    n : int
        Interior nodes.
    resumed_from : float or None
        Time at which a checkpoint was picked up, if any.

    Examples
    --------
    >>> from ringtheory.paper_setup import ANNULUS
    >>> from ringtheory.spreading_solver import solve_spreading
    >>> sol = solve_spreading([1.0, 10.0], nu=ANNULUS.nu, n=100, **ANNULUS.profile)
    >>> sol.r.shape, sol.sigma.shape, float(sol.r[0])
    ((102,), (2, 102), 0.0)
    >>> round(float(sol.mass[1] / sol.mass[0]), 6)      # the zero-torque disc keeps its mass
    1.0
    """

    r: np.ndarray
    t: np.ndarray
    sigma: np.ndarray
    mass: np.ndarray
    angular_momentum: np.ndarray
    n: int
    r_in: float
    r_out: float
    nu: float
    resumed_from: float | None = None
    stats: dict = field(default_factory=dict, compare=False)


def _cell_average_F0(x, h, r0, l, r1, r2):
    """``(1/h) Int_{x-h/2}^{x+h/2} x' Sigma_0(x'^2) dx'`` for every node x,
    split at the jumps sqrt(r1), sqrt(r2), 8-point Gauss-Legendre per piece
    (the pieces are smooth; 8 points are exact to ~1e-16 for h << l)."""
    xg, wg = np.polynomial.legendre.leggauss(8)
    lo, hi = x - h / 2, x + h / 2
    out = np.zeros_like(x)
    edges = [lo]
    for jump in (math.sqrt(r1), math.sqrt(r2)):
        edges.append(np.clip(jump, lo, hi))
    edges.append(hi)
    for a, b in zip(edges[:-1], edges[1:]):
        mid, half = (a + b) / 2, (b - a) / 2
        xx = mid[:, None] + half[:, None] * xg[None, :]
        rr = xx * xx
        inside = (rr > r1) & (rr < r2)
        f = np.where(inside, xx * np.exp(-((rr - r0) / l) ** 2), 0.0)
        out += half * np.sum(wg[None, :] * f, axis=1)
    return out / h


def _operator(x, h, nu):
    """Sparse (n, n) matrix of ``3 nu/(4 x^2) d^2/dx^2`` with F = 0 at both ends."""
    import scipy.sparse as sps

    n = x.size
    coef = 3.0 * nu / (4.0 * x * x * h * h)
    main = -2.0 * coef
    off_lo = coef[1:]            # row j, column j-1
    off_hi = coef[:-1]           # row j, column j+1
    return sps.diags([off_lo, main, off_hi], [-1, 0, 1], shape=(n, n), format="csc")


def _integrals(x_all, F_all):
    """Mass 4 pi Int x^2 F dx and angular momentum 4 pi Int x^3 F dx (trapezoid)."""
    h = x_all[1] - x_all[0]

    def trap(y):
        return h * (np.sum(y, axis=-1) - 0.5 * (y[..., 0] + y[..., -1]))

    return 4 * np.pi * trap(x_all ** 2 * F_all), 4 * np.pi * trap(x_all ** 3 * F_all)


def solve_spreading(t_eval, *, nu, r0, l, r1, r2, n=400, r_in=0.0, r_out=None,
                    rtol=1e-10, atol=1e-14, method="BDF", progress=False,
                    checkpoint=None):
    """Solve the diffusion equation from the truncated Gaussian (1).

    Parameters
    ----------
    t_eval : (m,) array_like, > 0, increasing
        Output times (code units).
    nu : float > 0
        Constant kinematic viscosity.
    r0, l, r1, r2 : float
        The initial Gaussian of (1): centre, width > 0, window ``0 <= r1 < r2``.
    n : int >= 8
        Interior grid nodes, uniform in ``x = sqrt(r)``.
    r_in : float, 0 <= r_in <= r1
        Zero-torque inner boundary (``Sigma r^(1/2) = 0`` there).
    r_out : float > r2, optional
        Outer boundary (``Sigma = 0``); default ``r2 + 12 (l + sqrt(12 nu t_max))``,
        where the analytic solution is below ~1e-60 of its peak.
    rtol, atol : float > 0
        ``solve_ivp`` tolerances on F.
    method : {"BDF", "Radau"}
        Stiff integrator of ``solve_ivp``.
    progress : bool
        Print one line per output time to stderr.
    checkpoint : str or path, optional
        ``.npz`` file written after every output time; if it exists and was
        written for the same problem, the run resumes from its last time.

    Returns
    -------
    SpreadingSolution

    Examples
    --------
    The annulus of Fig. 1 after t = 10, beside the Green's-function solution:

    >>> import numpy as np
    >>> from ringtheory.paper_setup import ANNULUS
    >>> from ringtheory.spreading import surface_density
    >>> from ringtheory.spreading_solver import solve_spreading
    >>> sol = solve_spreading([10.0], nu=ANNULUS.nu, n=100, **ANNULUS.profile)
    >>> exact = surface_density(sol.r[1:-1], 10.0, nu=ANNULUS.nu, **ANNULUS.profile)
    >>> err = np.max(np.abs(sol.sigma[-1, 1:-1] - exact)) / np.max(exact)
    >>> bool(err < 0.01)           # second order: 0.5 % at n = 100, 4.6 % at n = 50
    True
    """
    import scipy.integrate as si

    from ringtheory.spreading import _check_profile

    nu = V.positive_scalar(nu, "nu")
    r0, l, r1, r2 = _check_profile(r0, l, r1, r2)
    t_eval = V.as_positive(t_eval, "t_eval")
    if t_eval.ndim != 1 or t_eval.size == 0:
        raise ValueError(f"t_eval must be a non-empty 1-D array, got shape {t_eval.shape}")
    if np.any(np.diff(t_eval) <= 0):
        raise ValueError("t_eval must be strictly increasing")
    n = V.integer_scalar(n, "n", minimum=8)
    r_in = V.nonnegative_scalar(r_in, "r_in")
    if not r_in <= r1:
        raise ValueError(f"r_in must be <= r1 (the zero-torque boundary lies inside the initial "
                         f"annulus' inner edge), got r_in={r_in!r}, r1={r1!r}")
    defaulted = r_out is None
    if r_out is None:
        r_out = r2 + 12.0 * (l + math.sqrt(12.0 * nu * float(t_eval[-1])))
        if not math.isfinite(r_out):
            raise ValueError(f"the default r_out = r2 + 12 (l + sqrt(12 nu t_max)) overflows for "
                             f"l={l!r}, nu={nu!r}, t_eval[-1]={float(t_eval[-1])!r}")
    r_out = V.positive_scalar(r_out, "r_out")
    if not r_out > r2:
        raise ValueError(f"r_out must be > r2, got r_out={r_out!r}")
    if not math.isfinite(r_out * r_out):
        # the operator's 3 nu / (4 x^2 dx^2) has x^2 dx^2 ~ r_out^2 / n^2
        names = "r_out (set from l, nu and t_eval)" if defaulted else "r_out"
        raise ValueError(f"{names} = {r_out!r} is too large: the grid's r_out^2 overflows "
                         f"(l={l!r}, nu={nu!r})")
    rtol = V.positive_scalar(rtol, "rtol")
    atol = V.positive_scalar(atol, "atol")
    if method not in ("BDF", "Radau"):
        raise ValueError(f"method must be 'BDF' or 'Radau', got {method!r}")

    x_in, x_out = math.sqrt(r_in), math.sqrt(r_out)
    h = (x_out - x_in) / (n + 1)
    x_all = x_in + h * np.arange(n + 2)
    x = x_all[1:-1]
    A = _operator(x, h, nu)
    key = np.array([nu, r0, l, r1, r2, n, r_in, r_out, rtol, atol])

    t_done, F, k0, resumed = 0.0, _cell_average_F0(x, h, r0, l, r1, r2), 0, None
    stored = []
    if checkpoint is not None and os.path.exists(checkpoint):
        with np.load(checkpoint) as ck:
            if ck["key"].shape == key.shape and np.array_equal(ck["key"], key):
                done_t = ck["t"]
                ok = done_t.size <= t_eval.size and np.array_equal(done_t, t_eval[:done_t.size])
                if ok and done_t.size:
                    stored = list(ck["F"])
                    F = stored[-1].copy()
                    t_done = float(done_t[-1])
                    k0 = done_t.size
                    resumed = t_done
    nfev = njev = 0
    t_start = time.perf_counter()
    for k in range(k0, t_eval.size):
        t_next = float(t_eval[k])
        sol = si.solve_ivp(lambda _t, y: A @ y, (t_done, t_next), F, method=method,
                           jac=A, rtol=rtol, atol=atol, t_eval=[t_next])
        if not sol.success:
            # on this linear, stiff, well-posed system a BDF/Radau failure is a tolerance
            # that cannot be met in float64 (atol = 1e-300: step below the float spacing)
            raise ValueError(f"solve_ivp could not meet rtol={rtol!r}, atol={atol!r} at "
                             f"t={t_done}: {sol.message} (loosen atol or rtol)")
        F = sol.y[:, -1]
        nfev += sol.nfev
        njev += sol.njev
        t_done = t_next
        stored.append(F.copy())
        if checkpoint is not None:
            tmp = f"{checkpoint}.tmp.npz"
            np.savez(tmp, key=key, t=t_eval[:k + 1], F=np.array(stored))
            os.replace(tmp, checkpoint)
        if progress:
            print(f"spreading_solver: t = {t_next:.6g} ({k + 1}/{t_eval.size}), "
                  f"{time.perf_counter() - t_start:.1f} s", file=sys.stderr, flush=True)

    Fs = np.array(stored)                               # (m, n)
    F_all = np.zeros((t_eval.size, n + 2))
    F_all[:, 1:-1] = Fs
    sigma = np.zeros_like(F_all)
    sigma[:, 1:-1] = Fs / x[None, :]
    if r_in == 0.0:
        # F = Sigma(0) x + O(x^5): one-sided second-order estimate of dF/dx(0)
        sigma[:, 0] = (4 * Fs[:, 0] - Fs[:, 1]) / (2 * h) if n > 1 else Fs[:, 0] / h
    mass, J = _integrals(x_all, F_all)
    if not (np.all(np.isfinite(sigma)) and np.all(np.isfinite(mass)) and np.all(np.isfinite(J))):
        names = "r_out (set from l, nu and t_eval)" if defaulted else "r_out"
        raise ValueError(f"the grid up to r_out={r_out!r} overflows the float range (Sigma, mass "
                         f"or angular momentum not finite): {names} too large; got l={l!r}, "
                         f"nu={nu!r}")
    return SpreadingSolution(r=x_all ** 2, t=t_eval.copy(), sigma=sigma, mass=mass,
                             angular_momentum=J, n=n, r_in=r_in, r_out=r_out, nu=nu,
                             resumed_from=resumed, stats={"nfev": nfev, "njev": njev})


def convergence_order(errors, n_values):
    """Observed orders ``log(e_k/e_{k+1}) / log(n_{k+1}/n_k)``.

    Parameters
    ----------
    errors : (k,) array_like, > 0
    n_values : (k,) array_like, > 0, strictly increasing

    Returns
    -------
    (k-1,) ndarray

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.spreading_solver import convergence_order
    >>> print(np.round(convergence_order([1e-3, 2.5e-4, 6.25e-5], [100, 200, 400]), 6))
    [2. 2.]
    """
    e = V.as_positive(errors, "errors")
    nv = V.as_positive(n_values, "n_values")
    if e.shape != nv.shape or e.ndim != 1 or e.size < 2:
        raise ValueError(f"errors and n_values must be 1-D of the same length >= 2, got shapes "
                         f"{e.shape} and {nv.shape}")
    ratio = nv[1:] / nv[:-1]
    if not np.all(ratio > 1):
        raise ValueError(f"n_values must be strictly increasing, got {nv.tolist()!r}")
    with np.errstate(over="ignore", under="ignore"):
        q = e[:-1] / e[1:]
    # ratios of errors beyond the float range: the difference of logs instead
    return np.where((q > 0) & np.isfinite(q), np.log(np.where(q > 0, q, 1)),
                    np.log(e[:-1]) - np.log(e[1:])) / np.log(ratio)
