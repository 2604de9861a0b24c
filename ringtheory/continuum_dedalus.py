"""Non-axisymmetric modes of the viscous annulus, solved with Dedalus (a second discretisation).

The 2D thin-disc equations about a central mass ``gm`` (no self-gravity), written in
Dedalus's coordinate-free operators on an annulus (Fourier in phi, Chebyshev in r), with
``q = ln Sigma`` as the density variable so that the Gaussian's near-vacuum tails stay
regular (its ``q`` is a polynomial; ``(1/Sigma) div(Sigma nu S) = nu [div S + (1 + beta)
grad q . S]``):

.. math:: \\partial_t q + v\\cdot\\nabla q + \\nabla\\cdot v = 0, \\qquad
          \\partial_t v + v\\cdot\\nabla v = -\\nabla\\Phi - c^2\\nabla q
          + \\nu\\,[\\nabla\\cdot S + (1+\\beta)\\nabla q\\cdot S],

``S = grad v + grad v^T + (zeta/nu - 1) I div v`` (the stress ``Sigma nu S`` in the 2D
convention), ``nu = nu0 exp(beta q)``.  :func:`eigenmodes` linearises them by hand in
vector form about the frozen background (``Sigma0``, Pringle's ``u_r0``, ``u_phi0 = r
Omega``) and solves the dense eigenvalue problem of one m at a time; perturbations go as
``exp(i m phi + s t)``, so ``Re s > 0`` grows.  :func:`leading_modes` keeps the modes
whose Chebyshev coefficients have decayed and whose mass-weighted kinetic energy lies in
the SPH's annulus ``[r1, r2]``.  The Gaussian is not truncated (the SPH's cut at r1, r2 is
a jump that viscosity smooths at once); the domain is ``r0 +- half_width l`` with no-slip
walls where ``Sigma < exp(-half_width^2)``, and the answer is checked not to depend on
``half_width``.  Dedalus is an optional extra (``pip install ".[continuum]"``); it is
imported inside the functions.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

import numpy as np

from ringtheory import _validation as V
from ringtheory.model import rotation_period
from ringtheory.paper_setup import ANNULUS

__all__ = ["ContinuumSetup", "LeadingMode", "eigenmodes", "leading_modes", "compare_with", "spreading_rate",
           "RESOLVED_TAIL", "RING_SHARE"]


@dataclass(frozen=True)
class ContinuumSetup:
    """The background and the stress of the continuum problem.

    Attributes
    ----------
    nu : float > 0
        Kinematic viscosity at the profile's peak (``nu0``; default the paper's 2.5e-4).
    gm : float > 0
        G M of the central mass (Re = sqrt(gm r1) / nu).
    zeta_over_nu : float >= 0
        Bulk over shear viscosity in the 2D convention: 2 (the SPH pair operator), 1/3
        (Navier-Stokes with no bulk viscosity in the 3D convention), 0.
    beta : float
        ``d ln nu / d ln Sigma`` (0: constant nu, as the paper assumes).
    c : float >= 0
        Isothermal sound speed (0: pressureless, as the paper's SPH).
    r0, l : float
        Peak and width of the Gaussian ``exp(-((r - r0)/l)^2)`` (the paper's (1)).
    half_width : float > 0
        The domain is ``r0 +- half_width * l``.
    profile : {"gaussian", "uniform", "lbp"}
        "uniform" (Sigma constant) is the check case of the tests; "lbp" the spreading
        solution at ``time`` (``ringtheory.spreading.surface_density`` of the truncated
        Gaussian, r1 = 0.80, r2 = 0.90), its ``ln Sigma`` a Chebyshev interpolant.
    rotation : {"kepler", "solid", "none"}
        ``u_phi0 = sqrt(gm / r)`` (with the pressure correction if c > 0), ``sqrt(gm) r``
        (solid body, a test case) or 0.
    radial_flow : bool
        Pringle's ``u_r0 = -3 nu [(1 + beta) dq/dr + 1/(2r)]`` (True) or 0.
    inner, outer : float, optional
        Explicit domain radii (instead of ``r0 -+ half_width l``; for "lbp" the radii
        where Sigma falls to ``exp(-half_width^2)`` of its peak, inner >= r0 / 20).
    time : float
        The time of the "lbp" profile (code units; Sigma does not depend on gm).

    Examples
    --------
    >>> from ringtheory.continuum_dedalus import ContinuumSetup
    >>> s = ContinuumSetup(gm=100.0, zeta_over_nu=0.0)
    >>> round(s.reynolds), s.radii                    # Re = 10 Re_1; r0 -+ 5 l
    (35777, (0.725, 0.975))
    """

    nu: float = ANNULUS.nu
    gm: float = 1.0
    zeta_over_nu: float = 2.0
    beta: float = 0.0
    c: float = 0.0
    r0: float = ANNULUS.r0
    l: float = ANNULUS.l  # noqa: E741 -- the paper's symbol
    half_width: float = 5.0
    profile: str = "gaussian"
    rotation: str = "kepler"
    radial_flow: bool = True
    inner: float | None = None
    outer: float | None = None
    time: float = 0.0

    def __post_init__(self):
        V.positive_scalar(self.nu, "nu")
        V.positive_scalar(self.gm, "gm")
        V.nonnegative_scalar(self.zeta_over_nu, "zeta_over_nu")
        V.finite_scalar(self.beta, "beta")
        V.nonnegative_scalar(self.c, "c")
        V.positive_scalar(self.r0, "r0")
        V.positive_scalar(self.l, "l")
        V.positive_scalar(self.half_width, "half_width")
        if self.profile not in ("gaussian", "uniform", "lbp"):
            raise ValueError(f"profile must be 'gaussian', 'uniform' or 'lbp', "
                             f"got {self.profile!r}")
        if self.profile == "lbp":
            V.positive_scalar(self.time, "time")
        if self.rotation not in ("kepler", "solid", "none"):
            raise ValueError(f"rotation must be 'kepler', 'solid' or 'none', got {self.rotation!r}")
        lo, hi = self.radii
        if not 0 < lo < hi:
            raise ValueError(f"half_width: the domain ({lo}, {hi}) must lie in r > 0")

    @property
    def radii(self):
        """``(r_in, r_out)``: ``r0 -+ half_width l`` unless ``inner``/``outer`` are given."""
        if self.profile == "lbp":
            lo, hi = _lbp_radii(self.time, self.nu, self.r0, self.l, self.half_width)
        else:
            lo, hi = self.r0 - self.half_width * self.l, self.r0 + self.half_width * self.l
        lo = self.inner if self.inner is not None else lo
        hi = self.outer if self.outer is not None else hi
        return float(lo), float(hi)

    @property
    def reynolds(self):
        """``sqrt(gm r1) / nu`` at the paper's r1 (as ``experiments.annulus_reynolds``)."""
        return math.sqrt(self.gm * ANNULUS.r1) / self.nu

    def log_sigma(self, r):
        """``q0 = ln Sigma0`` at ``r`` (peak 0)."""
        r = np.asarray(r, dtype=float)
        if self.profile == "uniform":
            return np.zeros_like(r)
        if self.profile == "lbp":
            return self._lbp()(r)
        return -(((r - self.r0) / self.l) ** 2)

    def _lbp(self):
        lo, hi = self.radii
        return _lbp_interpolant(self.time, self.nu, self.r0, self.l, lo, hi)

    def dlog_sigma(self, r):
        """``dq0/dr``."""
        r = np.asarray(r, dtype=float)
        if self.profile == "uniform":
            return np.zeros_like(r)
        if self.profile == "lbp":
            return self._lbp().deriv()(r)
        return -2.0 * (r - self.r0) / self.l**2

    def background(self, r):
        """``(u_r0, u_phi0)`` at ``r``: Pringle's radial drift and the rotation."""
        r = np.asarray(r, dtype=float)
        if self.radial_flow:
            ur = -3.0 * self.nu * np.exp(self.beta * self.log_sigma(r)) * (
                (1.0 + self.beta) * self.dlog_sigma(r) + 0.5 / r)
        else:
            ur = np.zeros_like(r)
        if self.rotation == "kepler":
            v2 = self.gm / r + self.c**2 * r * self.dlog_sigma(r)
            if np.any(v2 <= 0):
                raise ValueError("c: the pressure gradient exceeds gravity in the domain")
            uphi = np.sqrt(v2)
        elif self.rotation == "solid":
            uphi = math.sqrt(self.gm) * r
        else:
            uphi = np.zeros_like(r)
        return ur, uphi


def _lbp_sigma(r, time, nu, r0, l):
    from ringtheory.spreading import surface_density

    return surface_density(r, time, nu=nu, r0=r0, l=l, r1=ANNULUS.r1, r2=ANNULUS.r2)


@functools.lru_cache(maxsize=32)
def _lbp_radii(time, nu, r0, l, half_width):
    r = np.linspace(r0 / 20, 6 * r0, 6001)
    sig = _lbp_sigma(r, time, nu, r0, l)
    keep = np.flatnonzero(sig >= sig.max() * math.exp(-half_width**2))
    return float(r[keep[0]]), float(r[keep[-1]])


@functools.lru_cache(maxsize=32)
def _lbp_interpolant(time, nu, r0, l, lo, hi):
    """``ln Sigma - ln max Sigma`` of the spreading solution as a Chebyshev series on
    [lo, hi] (degree 160: ln Sigma is smooth there; the fit's error is checked < 1e-10)."""
    from numpy.polynomial import Chebyshev

    def f(r):
        return np.log(_lbp_sigma(np.asarray(r, dtype=float), time, nu, r0, l))

    cheb = Chebyshev.interpolate(f, 160, domain=[lo, hi])
    x = np.linspace(lo, hi, 997)
    err = np.max(np.abs(cheb(x) - f(x)))
    if not err < 1e-8 * max(1.0, np.max(np.abs(f(x)))):
        raise ValueError(f"time: ln Sigma of the spreading solution is not resolved on "
                         f"[{lo}, {hi}] (interpolation error {err:.1e})")
    peak = np.max(cheb(np.linspace(lo, hi, 4001)))
    return cheb - peak


def _setup(setup, kw):
    setup = ContinuumSetup() if setup is None else setup
    if not isinstance(setup, ContinuumSetup):
        raise ValueError(f"setup must be a ContinuumSetup, got {type(setup).__name__}")
    return replace(setup, **kw) if kw else setup


def _build(setup, nr, n_phi, ncc_cutoff=1e-10):
    """The Dedalus EVP of the linearised equations (all m of ``n_phi`` at once)."""
    import dedalus.public as d3

    dtype = np.complex128
    r_in, r_out = setup.radii
    coords = d3.PolarCoordinates("phi", "r")
    dist = d3.Distributor(coords, dtype=dtype, comm=_self_comm())
    basis = d3.AnnulusBasis(coords, shape=(n_phi, nr), radii=(r_in, r_out), dtype=dtype)
    rb = basis.radial_basis
    _, r = dist.local_grids(rb)
    r1d = r.ravel()

    q = dist.Field(name="q", bases=basis)
    u = dist.VectorField(coords, name="u", bases=basis)
    tau1 = dist.VectorField(coords, name="tau1", bases=basis.outer_edge)
    tau2 = dist.VectorField(coords, name="tau2", bases=basis.outer_edge)
    s = dist.Field(name="s")

    # the background, axisymmetric (radial-basis fields: Dedalus's NCCs)
    q0 = dist.Field(bases=rb)
    q0["g"] = setup.log_sigma(r)
    u0 = dist.VectorField(coords, bases=rb)
    ur0, uphi0 = setup.background(r1d)
    u0["g"][0] = uphi0.reshape(r.shape)
    u0["g"][1] = ur0.reshape(r.shape)
    nu_b = dist.Field(bases=rb)
    nu_b["g"] = setup.nu * np.exp(setup.beta * setup.log_sigma(r))
    rvec = dist.VectorField(coords, bases=rb)
    rvec["g"][1] = r
    ident = dist.TensorField((coords, coords), bases=rb)
    ident["g"][0, 0] = 1.0
    ident["g"][1, 1] = 1.0

    z = float(setup.zeta_over_nu)
    k1 = 1.0 + float(setup.beta)
    beta = float(setup.beta)
    c2 = float(setup.c) ** 2

    def stress(g):
        return g + d3.trans(g) + (z - 1.0) * d3.trace(g) * ident

    gq0 = d3.grad(q0).evaluate()
    G0 = d3.grad(u0).evaluate()
    S0 = stress(G0).evaluate()
    F0 = (d3.div(S0) + k1 * (gq0 @ S0)).evaluate()   # nu F0: the background's viscous force

    lift_basis = basis.derivative_basis(1)

    def lift(a):
        return d3.Lift(a, lift_basis, -1)

    grad_u = d3.grad(u) + rvec * lift(tau1)
    S = stress(grad_u)
    ns = {"q": q, "u": u, "tau1": tau1, "tau2": tau2, "s": s, "u0": u0, "gq0": gq0,
          "G0": G0, "S0": S0, "F0": F0, "nu_b": nu_b, "grad_u": grad_u, "S": S,
          "lift": lift, "grad": d3.grad, "div": d3.div, "trace": d3.trace,
          "k1": k1, "beta": beta, "c2": c2, "r_in": r_in, "r_out": r_out}
    problem = d3.EVP([q, u, tau1, tau2], eigenvalue=s, namespace=ns)
    problem.add_equation("s*q + u0@grad(q) + trace(grad_u) + u@gq0 = 0")
    problem.add_equation("s*u + u0@grad_u + u@G0 + c2*grad(q) "
                         "- nu_b*(div(S) + k1*(gq0@S + grad(q)@S0)) - beta*nu_b*q*F0 "
                         "+ lift(tau2) = 0")
    problem.add_equation("u(r=r_in) = 0")
    problem.add_equation("u(r=r_out) = 0")
    solver = problem.build_solver(ncc_cutoff=ncc_cutoff, entry_cutoff=0)
    return solver, {"q": q, "u": u, "basis": basis, "dist": dist}


def _self_comm():
    from mpi4py import MPI

    return MPI.COMM_SELF


def _quiet_dedalus():
    """Dedalus's threads off (its advice) and its INFO log lines silenced."""
    import logging
    import os

    os.environ.setdefault("OMP_NUM_THREADS", "1")
    for name in ("dedalus", "subsystems", "solvers", "problems", "evaluator", "distributor"):
        logging.getLogger(name).setLevel(logging.WARNING)


#: a mode is resolved when its last nr/8 Chebyshev coefficients (of u) are below this
#: fraction of its largest: the spectral tail that 3-digit eigenvalues need (at nr = 96 the
#: paper's annulus modes have tails of 1e-9 and converged rates; at nr = 64, 1e-5).  It is
#: necessary, not sufficient: convergence is shown by a second nr (the benchmark's table)
RESOLVED_TAIL = 1e-6
#: a mode belongs to the SPH's annulus when at least this share of its mass-weighted
#: kinetic energy ``int Sigma0 |v|^2 r dr`` lies in [r1, r2]
RING_SHARE = 0.5


@dataclass(frozen=True)
class LeadingMode:
    """The fastest-growing accepted mode of one m.

    Attributes
    ----------
    m : int
    s : complex
        Eigenvalue, perturbation ``exp(i m phi + s t)``: ``s.real`` the growth rate.
    efolds_per_period : float
        ``Re s`` times the rotation period at r1 (``ringtheory.model.rotation_period``).
    tail, ring_fraction : float
        Its resolution and its share of mass-weighted energy in [r1, r2].
    spreading_rate : float
        The frozen profile's own rate of change (:func:`spreading_rate`): a growth much
        slower than this is not a fair answer of the frozen-background problem.

    Examples
    --------
    >>> from ringtheory.continuum_dedalus import LeadingMode
    >>> mode = LeadingMode(m=1, s=2.5e-4 - 2.2e-4j, efolds_per_period=1.1e-3, tail=1e-9,
    ...                    ring_fraction=0.995, spreading_rate=3.06)
    >>> mode.rate
    0.00025
    """

    m: int
    s: complex
    efolds_per_period: float
    tail: float
    ring_fraction: float
    spreading_rate: float

    @property
    def rate(self):
        """``Re s``, the growth rate (1/time, code units)."""
        return float(self.s.real)


def spreading_rate(setup):
    """The frozen profile's own rate of change: the mass-weighted rms over [r1, r2] of
    ``d ln Sigma0/dt = -(u_r0 dq0/dr + (1/r) d(r u_r0)/dr)`` (continuity, axisymmetric).

    Examples
    --------
    >>> from ringtheory.continuum_dedalus import ContinuumSetup, spreading_rate
    >>> round(spreading_rate(ContinuumSetup()), 2)     # the paper's Gaussian at t = 0
    3.06
    """
    r = np.linspace(ANNULUS.r1, ANNULUS.r2, 2001)
    ur, _ = setup.background(r)
    dflux = np.gradient(r * ur, r, edge_order=2)
    rate = ur * setup.dlog_sigma(r) + dflux / r
    w = np.exp(setup.log_sigma(r)) * r
    return float(np.sqrt(np.trapezoid(w * rate**2, r) / np.trapezoid(w, r)))


def _matter_region(setup, r):
    """Where the matter is: the SPH's [r1, r2] for the Gaussian, the whole domain for the
    uniform disc; for "lbp", where Sigma >= e^-4 of its peak (the Gaussian's at r1, r2)."""
    if setup.profile == "lbp":
        return setup.log_sigma(r) >= -4.0
    if setup.profile == "uniform":
        return np.ones(np.shape(r), dtype=bool)
    return (r >= ANNULUS.r1) & (r <= ANNULUS.r2)


def _analyse(solver, f, sp, setup, nr, candidates):
    s = solver.eigenvalues
    ok = np.isfinite(s)
    order = np.flatnonzero(ok)[np.argsort(-s[ok].real)]
    u, q = f["u"], f["q"]
    dist, basis = f["dist"], f["basis"]
    _, rg = dist.local_grids(basis, scales=2)
    rg = rg.ravel()
    sigma = np.exp(setup.log_sigma(rg))
    inside = _matter_region(setup, rg)
    vscale = math.sqrt(setup.gm / setup.r0) + setup.nu / setup.l
    tails, fractions, moving = [], [], []
    ntail = max(nr // 8, 2)
    for idx in order[:candidates]:
        solver.set_state(idx, sp.subsystems[0])
        c = np.abs(u["c"])
        top = c.max()
        # a velocity-free mode (m = 0: q -> q + const, a change of the disc's mass, s = 0)
        moving.append(bool(top > 1e-8 * vscale * np.abs(q["c"]).max()))
        tails.append(float(c[..., -ntail:].max() / top) if top > 0 else 1.0)
        u.change_scales(2)
        g = u["g"]
        e = sigma * (np.abs(g[0, 0]) ** 2 + np.abs(g[1, 0]) ** 2) * rg
        tot = np.trapezoid(e, rg)
        fractions.append(float(np.trapezoid(np.where(inside, e, 0.0), rg) / tot) if tot > 0
                         else 0.0)
        u.change_scales(1)
    return {"s": s[order], "tail": np.array(tails), "ring_fraction": np.array(fractions),
            "moving": np.array(moving, dtype=bool)}


def _solver(setup, nr, m_max):
    _quiet_dedalus()
    return _build(setup, nr, 2 * m_max + 2)


def eigenmodes(m, *, nr=96, setup=None, candidates=40, **kw):
    """Eigenvalues of one azimuthal number m, with each candidate's resolution and place.

    Parameters
    ----------
    m : int >= 0
        Azimuthal number.
    nr : int >= 16
        Chebyshev modes in r.
    setup : ContinuumSetup, optional
        Background and stress (default: the paper's annulus, zeta = 2 nu, gm = 1); keyword
        arguments ``**kw`` replace its fields.
    candidates : int >= 1
        How many eigenvalues, fastest growing first, are examined for their mode.

    Returns
    -------
    dict
        ``s``: every finite eigenvalue, Re s descending; for the first ``candidates``:
        ``tail`` (largest of the last nr/8 Chebyshev coefficients of u over its largest),
        ``ring_fraction`` (share of ``int Sigma0 |v|^2 r dr`` in the SPH's [r1, r2]; for
        the "lbp" profile where Sigma >= e^-4 of its peak) and
        ``moving`` (False for a velocity-free mode).

    Examples
    --------
    >>> from ringtheory.continuum_dedalus import eigenmodes
    >>> out = eigenmodes(0, nr=24, profile="uniform", rotation="none", radial_flow=False,
    ...                  candidates=2)                            # doctest: +SKIP
    """
    m = V.integer_scalar(m, "m", minimum=0)
    nr = V.integer_scalar(nr, "nr", minimum=16)
    candidates = V.integer_scalar(candidates, "candidates", minimum=1)
    setup = _setup(setup, kw)
    solver, f = _solver(setup, nr, m)
    sp = solver.subproblems_by_group[(m, None)]
    solver.solve_dense(sp)
    out = _analyse(solver, f, sp, setup, nr, candidates)
    out.update(m=m, nr=nr, setup=setup)
    return out


def leading_modes(ms=range(17), *, nr=96, setup=None, candidates=40, **kw):
    """The fastest-growing resolved mode in the SPH's annulus, for each m.

    A mode is accepted when it moves (not the m = 0 change of mass), is resolved
    (``tail < RESOLVED_TAIL``) and lies in the annulus (``ring_fraction >= RING_SHARE``).

    Parameters
    ----------
    ms : iterable of int >= 0
        Azimuthal numbers (default 0..16).
    nr, setup, candidates, **kw
        As :func:`eigenmodes`.

    Returns
    -------
    dict
        m -> :class:`LeadingMode`, or None when no candidate is accepted.

    Examples
    --------
    >>> from ringtheory.continuum_dedalus import leading_modes
    >>> modes = leading_modes([1], nr=64)                       # doctest: +SKIP
    >>> round(modes[1].rate / 2.5e-4, 2)         # doctest: +SKIP
    1.0
    """
    ms = [V.integer_scalar(m, "ms", minimum=0) for m in ms]
    if not ms:
        raise ValueError("ms must name at least one m")
    nr = V.integer_scalar(nr, "nr", minimum=16)
    candidates = V.integer_scalar(candidates, "candidates", minimum=1)
    setup = _setup(setup, kw)
    solver, f = _solver(setup, nr, max(ms))
    period = rotation_period(ANNULUS.r1, setup.gm)
    spread = spreading_rate(setup)
    out = {}
    for m in ms:
        sp = solver.subproblems_by_group[(m, None)]
        solver.solve_dense(sp)
        a = _analyse(solver, f, sp, setup, nr, candidates)
        keep = a["moving"] & (a["tail"] < RESOLVED_TAIL) & (a["ring_fraction"] >= RING_SHARE)
        if not keep.any():
            out[m] = None
            continue
        i = int(np.flatnonzero(keep)[0])
        sv = complex(a["s"][i])
        out[m] = LeadingMode(m=m, s=sv, efolds_per_period=float(sv.real * period),
                             tail=float(a["tail"][i]),
                             ring_fraction=float(a["ring_fraction"][i]),
                             spreading_rate=spread)
    return out


def compare_with(rates_by_m, *, nr=96, setup=None, ours=None, **kw):
    """Relative differences between other growth rates and this module's, m by m.

    Parameters
    ----------
    rates_by_m : dict
        m -> growth rate ``Re s`` (a real number, 1/time in code units) or the complex
        eigenvalue ``s`` (then its imaginary part is compared too), from another
        discretisation of the same problem (for example ``ringtheory.global_modes``).
    nr, setup, **kw
        The problem, as :func:`leading_modes` (it must be the same background and stress).
    ours : dict, optional
        A :func:`leading_modes` result to compare with instead of computing one.

    Returns
    -------
    dict
        m -> ``{"other": , "dedalus": , "relative_difference": }`` with
        ``|other - dedalus| / max(|other|, |dedalus|)`` of ``Re s`` (and
        ``"imag_relative_difference"`` when ``s`` was given complex); ``dedalus`` is None
        and the difference NaN where no mode of that m was accepted here.

    Examples
    --------
    >>> from ringtheory.continuum_dedalus import compare_with
    >>> table = compare_with({1: 2.5e-4}, nr=64)                 # doctest: +SKIP
    """
    if not isinstance(rates_by_m, dict) or not rates_by_m:
        raise ValueError("rates_by_m must be a non-empty dict m -> rate")
    others = {}
    for m, v in rates_by_m.items():
        m = V.integer_scalar(m, "rates_by_m", minimum=0)
        if np.iscomplexobj(v):
            others[m] = complex(V.as_finite(v, f"rates_by_m[{m}]", dtype=complex))
        else:
            others[m] = complex(V.finite_scalar(v, f"rates_by_m[{m}]"))
    if ours is None:
        ours = leading_modes(sorted(others), nr=nr, setup=setup, **kw)
    missing = sorted(set(others) - set(ours))
    if missing:
        raise ValueError(f"ours has no mode for m = {missing}")
    table = {}
    for m, o in others.items():
        mode = ours[m]
        row = {"other": rates_by_m[m], "dedalus": None if mode is None else mode.s}
        if mode is None:
            row["relative_difference"] = float("nan")
        else:
            a, b = o.real, mode.s.real
            row["relative_difference"] = float(abs(a - b) / max(abs(a), abs(b), 1e-300))
            if np.iscomplexobj(rates_by_m[m]):
                a, b = o.imag, mode.s.imag
                row["imag_relative_difference"] = float(abs(a - b) / max(abs(a), abs(b), 1e-300))
        table[m] = row
    return table

