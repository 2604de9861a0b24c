"""Global non-axisymmetric modes of the viscous annulus: a radial eigenvalue problem.

The 2D thin disc about a point mass ``gm`` with stress ``T = Sigma nu (grad v + grad v^T -
I div v) + Sigma zeta I div v`` (2D convention; ``zeta = zeta_over_nu * nu``; 2 is the SPH
pair operator, 1/3 Navier-Stokes written in 3D, 0 no bulk term), ``nu = nu0 (Sigma /
Sigma_peak)^beta`` and optional isothermal pressure ``c^2``.  SymPy linearises the
nonlinear equations about a frozen axisymmetric background (``Sigma0(r)``, Pringle's
``u_r0 = -3 (Sigma0 sqrt r)^-1 d/dr(nu Sigma0 sqrt r)``, ``u_phi0 = (gm/r + c^2 r dlnSigma0/dr)^1/2``)
for ``(q, du_r, du_phi) exp(i m phi + s t)`` with ``q = dSigma / Sigma0``: the continuity
equation is linearised in its logarithmic form, so the background's own spreading
(``d ln Sigma0 / dt``, which the frozen profile leaves out) is not mistaken for growth.
Chebyshev collocation in r; ``du_r = du_phi = 0`` at both ends of a domain where Sigma0 is
negligible (``bc="free"``: ``d du_r/dr = d(du_phi/r)/dr = 0``, for the check that rates do
not depend on it); ``q`` needs no condition (the background flow leaves the domain at both
ends).  Eigenvalues are kept only where two resolutions (``n_r`` and ~1.5 ``n_r``) agree.
The Gaussian of eq. (1) is taken untruncated on ``r0 +- 4 l`` (its SPH truncation at r1, r2
is smoothed by the kernel); ``("lbp", t)`` is the Lynden-Bell & Pringle solution of the
truncated Gaussian at time t, which is independent of ``gm``.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from ringtheory import _validation as V
from ringtheory._lambdify import numeric
from ringtheory.model import kepler_frequency, rotation_period
from ringtheory.paper_setup import ANNULUS

__all__ = ["GlobalMode", "GlobalSpectrum", "perturbation_equations", "global_modes",
           "fastest_mode", "growth_spectrum", "plot_growth_spectrum", "DEFAULT_N_R",
           "ZETA_CASES"]

#: radial collocation points of the base resolution (the check runs at ~1.5 times it);
#: chosen from benchmarks/bench_global_modes.py (the fastest rates agree to three digits
#: or better between n_r and 1.5 n_r on the paper's Gaussian, see RESULTS_global_modes.md)
DEFAULT_N_R = 48
#: the stress cases of the continuum problem, zeta / nu in the 2D convention
ZETA_CASES = {"SPH pair operator": 2.0, "Navier-Stokes (3D convention)": 1.0 / 3.0,
              "no bulk viscosity (2D)": 0.0}
#: half-width of the Gaussian's default domain in units of l (Sigma0 = e^-16 at its ends: the
#: rates agree with +- 5 l to 6 digits, tests/test_global_modes.py)
_GAUSS_HALF_WIDTH = 4.0
#: the LBP / callable default domain: where Sigma0 exceeds this fraction of its peak
_TAIL_FRACTION = 1e-7
#: two eigenvalues (n_r, ~1.5 n_r) are one mode when they differ by less than this fraction
#: of the orbital frequency at the domain's centre (times 1 + m): far above round-off
#: (~1e-12 of it) and far below the spacing of the physical modes (~1e-3 of it)
_MATCH_TOL = 1e-6


# --------------------------------------------------------------------------
# SymPy: the linearised equations
# --------------------------------------------------------------------------
@functools.cache
def perturbation_equations():
    """The linearised continuity, radial and azimuthal equations, derived by SymPy.

    Returns
    -------
    dict
        ``"symbols"``: the parameters ``(r, m, s, nu0, beta, zeta_over_nu, c, gm)`` and
        ``L0..L3`` (``ln Sigma0`` normalised to 0 at the peak, and its r-derivatives);
        ``"unknowns"``: ``q0, q1, q2, u0, ..., v2`` (each unknown and its first two
        r-derivatives); ``"equations"``: the three linear forms (continuity, radial,
        azimuthal), each ``= 0``; ``"u_r0"``, ``"u_phi0"``: the background;
        ``"dlnsigma_dt"``: the background's ``d ln Sigma0 / dt`` (its spreading).

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.global_modes import perturbation_equations
    >>> eq = perturbation_equations()
    >>> r, m, s, nu0, beta, z, c, gm = eq["symbols"][:8]
    >>> q0 = eq["unknowns"][0]
    >>> sp.simplify(eq["equations"][0].diff(q0).subs(c, 0))    # s + i m Omega_K
    I*sqrt(gm)*m/r**(3/2) + s
    """
    import sympy as sp

    r = sp.Symbol("r", positive=True)
    phi, t, eps = sp.symbols("phi t epsilon", real=True)
    m, s = sp.symbols("m s")
    nu0, beta, z, c, gm = sp.symbols("nu0 beta zeta_over_nu c gm", real=True)
    lsym = sp.symbols("L0:4", real=True)
    L = sp.Function("L")(r)
    fq, fu, fv = (sp.Function(n)(r) for n in ("q", "u", "v"))
    wave = sp.exp(sp.I * m * phi + s * t)
    d = sp.diff

    u_r0 = -3 * nu0 * sp.exp(beta * L) * ((1 + beta) * d(L, r) + 1 / (2 * r))
    u_phi0 = sp.sqrt(gm / r + c**2 * r * d(L, r))
    ln_sigma = L + eps * fq * wave
    ur = u_r0 + eps * fu * wave
    up = u_phi0 + eps * fv * wave
    sigma = sp.exp(ln_sigma)
    nu = nu0 * sp.exp(beta * ln_sigma)
    # strain rate (physical polar components), stress, its divergence
    err = d(ur, r)
    epp = d(up, phi) / r + ur / r
    erp = (r * d(up / r, r) + d(ur, phi) / r) / 2
    div = err + epp
    trr = sigma * nu * (err - epp) + sigma * z * nu * div
    tpp = sigma * nu * (epp - err) + sigma * z * nu * div
    trp = 2 * sigma * nu * erp
    f_r = d(trr, r) + d(trp, phi) / r + (trr - tpp) / r
    f_p = d(trp, r) + d(tpp, phi) / r + 2 * trp / r
    # continuity divided by Sigma (d ln Sigma/dt + v.grad ln Sigma + div v = 0), momentum
    cont = d(ln_sigma, t) + ur * d(ln_sigma, r) + up / r * d(ln_sigma, phi) + div
    mom_r = (d(ur, t) + ur * d(ur, r) + up / r * d(ur, phi) - up**2 / r + gm / r**2
             + c**2 * d(ln_sigma, r) - f_r / sigma)
    mom_p = (d(up, t) + ur * d(up, r) + up / r * d(up, phi) + ur * up / r
             + c**2 * d(ln_sigma, phi) / r - f_p / sigma)

    unknowns = [sp.Symbol(f"{n}{k}") for n in "quv" for k in range(3)]

    def plain(expr):
        for k in (3, 2, 1):
            expr = expr.subs(d(L, r, k), lsym[k])
        for f, n in ((fq, "q"), (fu, "u"), (fv, "v")):
            for k in (2, 1):
                expr = expr.subs(d(f, r, k), sp.Symbol(f"{n}{k}"))
            expr = expr.subs(f, sp.Symbol(f"{n}0"))
        return expr.subs(L, lsym[0])

    equations = [plain(sp.expand(d(e, eps).subs(eps, 0) / wave)) for e in (cont, mom_r, mom_p)]
    dlnsigma_dt = plain(-(d(u_r0, r) + u_r0 / r + u_r0 * d(L, r)))
    return {"symbols": (r, m, s, nu0, beta, z, c, gm) + tuple(lsym), "unknowns": unknowns,
            "equations": equations, "u_r0": plain(u_r0), "u_phi0": plain(u_phi0),
            "dlnsigma_dt": dlnsigma_dt}


@functools.cache
def _coefficient_functions():
    """Lambdified ``(A, B)``: ``A[i][j][k]`` the coefficient, in equation i, of the k-th
    r-derivative of unknown j at s = 0; ``B[i][j]`` the coefficient of ``s`` times unknown j."""
    eq = perturbation_equations()
    sym = eq["symbols"]
    r, m, s, nu0, beta, z, c, gm = sym[:8]
    args = (r, m, nu0, beta, z, c, gm) + sym[8:]
    unk = eq["unknowns"]
    a_exprs, b_exprs = [], []
    for e in eq["equations"]:
        a_exprs.append([[e.diff(unk[3 * j + k]).subs(s, 0) for k in range(3)]
                        for j in range(3)])
        b_exprs.append([e.diff(unk[3 * j]).diff(s) for j in range(3)])
    spread = numeric((r, nu0, beta) + sym[8:], eq["dlnsigma_dt"])
    return numeric(args, a_exprs), numeric(args, b_exprs), spread


# --------------------------------------------------------------------------
# profiles and the Chebyshev grid
# --------------------------------------------------------------------------
def _cheb(n):
    """Gauss-Lobatto nodes x_j = cos(pi j / n) and the differentiation matrix (Trefethen)."""
    x = np.cos(np.pi * np.arange(n + 1) / n)
    w = np.ones(n + 1)
    w[0] = w[-1] = 2.0
    w *= (-1.0) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :]
    dmat = np.outer(w, 1.0 / w) / (dx + np.eye(n + 1))
    dmat -= np.diag(dmat.sum(axis=1))
    return x, dmat


@dataclass(frozen=True)
class _Profile:
    domain: tuple
    logs: object          # r -> (L0, L1, L2, L3), ln(Sigma0 / peak) and its derivatives
    sigma: object         # r -> Sigma0 / peak
    r_ref: float          # the radius whose rotation period counts the e-folds
    r_peak: float         # where Sigma0 peaks


def _fit_logs(sigma_fn, domain, n_fit=200):
    """Chebyshev interpolant of ln Sigma0 on ``domain`` (n_fit nodes) and its derivatives."""
    from numpy.polynomial import chebyshev as C

    a, b = domain
    x = np.cos(np.pi * (np.arange(n_fit + 1) + 0.5) / (n_fit + 1))
    rr = a + (b - a) * (x + 1) / 2
    sig = np.asarray(sigma_fn(rr), dtype=float)
    if sig.shape != rr.shape or not np.all(np.isfinite(sig)) or np.any(sig <= 0):
        raise ValueError("profile must give finite Sigma > 0 on the domain")
    coef = C.chebfit(x, np.log(sig), n_fit)
    derivs = [coef] + [C.chebder(coef, k) * (2 / (b - a)) ** k for k in (1, 2, 3)]
    fine = np.linspace(-1, 1, 2001)
    peak_x = fine[np.argmax(C.chebval(fine, coef))]
    ln_peak = C.chebval(peak_x, coef)

    def logs(r):
        xx = 2 * (np.asarray(r) - a) / (b - a) - 1
        out = [C.chebval(xx, dd) for dd in derivs]
        out[0] = out[0] - ln_peak
        return tuple(out)

    return logs, a + (b - a) * (peak_x + 1) / 2


def _profile(profile, nu, domain):
    """The background of ``profile`` (see :func:`global_modes`)."""
    pr = ANNULUS.profile
    if isinstance(profile, str) and profile == "gaussian":
        r0, l = pr["r0"], pr["l"]
        dom = domain or (r0 - _GAUSS_HALF_WIDTH * l, r0 + _GAUSS_HALF_WIDTH * l)

        def logs(r):
            x = (np.asarray(r) - r0) / l
            return (-x**2, -2 * x / l, np.full_like(x, -2 / l**2), np.zeros_like(x))

        return _Profile(dom, logs, lambda r: np.exp(logs(r)[0]), pr["r1"], r0)
    if isinstance(profile, tuple) and len(profile) == 2 and profile[0] == "lbp":
        from ringtheory.spreading import surface_density

        t = V.positive_scalar(profile[1], "profile time t")

        def sigma_fn(r):
            return surface_density(np.asarray(r, dtype=float), t, nu=nu, **pr)

        dom = domain or _tail_domain(sigma_fn, pr["r0"])
        logs, rp = _fit_logs(sigma_fn, dom)
        return _Profile(dom, logs, lambda r: np.exp(logs(r)[0]), pr["r1"], rp)
    if callable(profile):
        if domain is None:
            raise ValueError("domain must be given (r_in, r_out) for a callable profile")
        logs, rp = _fit_logs(profile, domain)
        return _Profile(domain, logs, lambda r: np.exp(logs(r)[0]), domain[0], rp)
    raise ValueError(f"profile must be 'gaussian', ('lbp', t) or a callable, got {profile!r}")


def _tail_domain(sigma_fn, r0):
    """Where Sigma0 exceeds ``_TAIL_FRACTION`` of its peak, searched on (0.02 r0, 3 r0)."""
    rr = np.linspace(0.02 * r0, 3 * r0, 3001)
    sig = np.asarray(sigma_fn(rr), dtype=float)
    keep = np.nonzero(sig > _TAIL_FRACTION * sig.max())[0]
    return float(rr[keep[0]]), float(rr[keep[-1]])


def _check_domain(domain):
    if domain is None:
        return None
    d = V.as_positive(domain, "domain")
    if d.shape != (2,) or not d[0] < d[1]:
        raise ValueError(f"domain must be (r_in, r_out) with 0 < r_in < r_out, got {domain!r}")
    return float(d[0]), float(d[1])


# --------------------------------------------------------------------------
# the discrete operator
# --------------------------------------------------------------------------
def _operator(m, prof, n, p, bc):
    """Reduced matrix M (s x = M x) on n + 1 nodes, the nodes, and the map x_int -> x."""
    a_fn, b_fn, _ = _coefficient_functions()
    x, dmat = _cheb(n)
    lo, hi = prof.domain
    r = lo + (hi - lo) * (1 - x) / 2          # r increasing with the node index
    dr = -dmat * 2 / (hi - lo)
    d2 = dr @ dr
    logs = prof.logs(r)
    args = (r, float(m), p["nu"], p["beta"], p["zeta_over_nu"], p["c"], p["gm"]) + logs
    acoef, bcoef = a_fn(*args), b_fn(*args)
    size = n + 1
    eye = np.eye(size)
    amat = np.zeros((3 * size, 3 * size), dtype=complex)
    bdiag = np.zeros(3 * size, dtype=complex)
    for i in range(3):
        for j in range(3):
            c0, c1, c2 = (np.broadcast_to(np.asarray(cc, dtype=complex), r.shape)
                          for cc in acoef[i][j])
            amat[i * size:(i + 1) * size, j * size:(j + 1) * size] = (
                c0[:, None] * eye + c1[:, None] * dr + c2[:, None] * d2)
        for j in range(3):
            bj = np.broadcast_to(np.asarray(bcoef[i][j], dtype=complex), r.shape)
            if j != i and np.any(bj != 0):
                raise RuntimeError("the s-terms are not diagonal")   # derivation check
            if j == i:
                bdiag[i * size:(i + 1) * size] = bj
    if p.get("continuity", "log") == "absolute":
        # linearised in dSigma instead: + q d ln Sigma0/dt, the frozen background's own
        # rate of change, appears as growth (or decay) of the perturbation
        _, _, spread_fn = _coefficient_functions()
        rate = np.broadcast_to(np.asarray(spread_fn(r, p["nu"], p["beta"], *logs)), r.shape)
        amat[:size, :size] -= np.diag(rate.astype(complex)) * bdiag[:size, None]
    mmat = -amat / bdiag[:, None]
    # boundary rows: u and v at both ends
    bidx = np.array([size, 2 * size - 1, 2 * size, 3 * size - 1])
    g = np.zeros((4, 3 * size), dtype=complex)
    if bc == "dirichlet":
        g[np.arange(4), bidx] = 1.0
    else:  # free: du/dr = 0, d(v/r)/dr = dv/dr - v/r = 0
        for row, (blk, node) in enumerate(((1, 0), (1, n), (2, 0), (2, n))):
            g[row, blk * size:(blk + 1) * size] = dr[node]
            if blk == 2:
                g[row, blk * size + node] -= 1.0 / r[node]
    interior = np.setdiff1d(np.arange(3 * size), bidx)
    elim = -np.linalg.solve(g[:, bidx], g[:, interior])          # x_b = elim @ x_i
    red = mmat[np.ix_(interior, interior)] + mmat[np.ix_(interior, bidx)] @ elim
    full = np.zeros((3 * size, interior.size), dtype=complex)
    full[interior, np.arange(interior.size)] = 1.0
    full[bidx] = elim
    return red, r, full


def _params(nu, gm, zeta_over_nu, beta, c, continuity="log"):
    if continuity not in ("log", "absolute"):
        raise ValueError(f"continuity must be 'log' or 'absolute', got {continuity!r}")
    return {"continuity": continuity, "nu": V.positive_scalar(nu, "nu"), "gm": V.positive_scalar(gm, "gm"),
            "zeta_over_nu": V.nonnegative_scalar(zeta_over_nu, "zeta_over_nu"),
            "beta": V.finite_scalar(beta, "beta"), "c": V.nonnegative_scalar(c, "c")}


def _check_common(m, n_r, bc):
    m = V.integer_scalar(m, "m", minimum=0)
    n_r = V.integer_scalar(n_r, "n_r", minimum=8)
    if bc not in ("dirichlet", "free"):
        raise ValueError(f"bc must be 'dirichlet' or 'free', got {bc!r}")
    return m, n_r


def _match(s_lo, s_hi, tol):
    """Eigenvalues of s_lo with a mutual nearest neighbour in s_hi within tol."""
    s_lo = s_lo[np.isfinite(s_lo)]
    s_hi = s_hi[np.isfinite(s_hi)]
    dist = np.abs(s_lo[:, None] - s_hi[None, :])
    j = np.argmin(dist, axis=1)
    back = np.argmin(dist, axis=0)
    ok = (dist[np.arange(s_lo.size), j] <= tol) & (back[j] == np.arange(s_lo.size))
    return s_lo[ok], s_hi[j[ok]]


@dataclass(frozen=True)
class GlobalSpectrum:
    """The resolution-checked eigenvalues of one m, fastest growing first.

    Attributes
    ----------
    m : int
    s : ndarray of complex
        Eigenvalues at ``n_r`` (``exp(i m phi + s t)``: Re s > 0 grows), sorted by
        descending Re s; only those that ~1.5 ``n_r`` reproduces.
    s_check : ndarray of complex
        The matching eigenvalues at the check resolution.
    r : ndarray
        The collocation radii at ``n_r``.
    modes : ndarray, shape (len(s), 3, n_r + 1)
        ``(q, du_r, du_phi)`` of each eigenvalue on ``r`` (q = dSigma / Sigma0), each
        scaled so that max |dSigma / Sigma_peak| = 1.
    sigma0 : ndarray
        ``Sigma0 / Sigma_peak`` on ``r``.
    spreading_rate : float
        ``|d ln Sigma0 / dt|`` at the peak of Sigma0 (the background's own rate of change).
    params : dict

    Examples
    --------
    >>> from ringtheory.global_modes import global_modes
    >>> sp = global_modes(2, gm=100.0, n_r=24)
    >>> sp.m, sp.n_r, sp.r.shape == sp.sigma0.shape
    (2, 24, True)
    """

    m: int
    s: np.ndarray
    s_check: np.ndarray
    r: np.ndarray
    modes: np.ndarray
    sigma0: np.ndarray
    spreading_rate: float
    n_r: int
    domain: tuple
    params: dict = field(default_factory=dict)


@dataclass(frozen=True)
class GlobalMode:
    """The fastest growing resolved mode of one m.

    Attributes
    ----------
    m : int
    rate : float
        Re s (1/time, code units); > 0 grows.
    frequency : float
        Im s (the pattern turns at ``-frequency / m``).
    r_peak : float
        Radius of max |dSigma| of the eigenfunction.
    rate_per_rev_r1 : float
        e-folds per rotation period at the profile's r1 (``rate * rotation_period(r1, gm)``).
    digits : float
        Agreement of Re s between the last two resolutions, ``-log10 |dRe s / Re s|``
        (capped at 15).
    converged : bool
        The fastest eigenvalue of the finer resolution is this mode, to ``digits >= 3``.
    spreading_rate : float
        The background's ``|d ln Sigma0 / dt|`` at its peak (same units as ``rate``).
    slower_than_spreading : bool
        ``|rate| < spreading_rate``: the frozen profile is no fair background for it.
    n_r : int
        The base resolution of the pair that decided (the check is ~1.5 n_r).

    Examples
    --------
    >>> from ringtheory.global_modes import fastest_mode
    >>> g = fastest_mode(0, gm=1e4, zeta_over_nu=2.0, n_r=48)       # SPH stress: damped
    >>> g.converged, g.rate < 0, g.slower_than_spreading
    (True, True, True)
    """

    m: int
    rate: float
    frequency: float
    r_peak: float
    rate_per_rev_r1: float
    digits: float
    converged: bool
    spreading_rate: float
    slower_than_spreading: bool
    zeta_over_nu: float
    gm: float
    nu: float
    n_r: int


#: digits of Re s the fastest mode must reach between two resolutions (the brief's three)
_DIGITS = 3.0


def _setup(m, profile, nu, gm, zeta_over_nu, beta, c, n_r, domain, bc, continuity):
    m, n_r = _check_common(m, n_r, bc)
    p = _params(nu, gm, zeta_over_nu, beta, c, continuity)
    prof = _profile(profile, p["nu"], _check_domain(domain))
    omega = kepler_frequency(0.5 * (prof.domain[0] + prof.domain[1]), p["gm"])
    return m, n_r, p, prof, omega


def _eigvals(m, prof, n, p, bc):
    import scipy.linalg as sl

    red, r, full = _operator(m, prof, n, p, bc)
    s = sl.eigvals(red, check_finite=False)
    return s[np.isfinite(s)], (red, r, full)


def _vector(op, s, omega, sigma0):
    """Eigenfunction (q, du_r, du_phi) of eigenvalue s by inverse iteration (two solves)."""
    red, r, full = op
    rng = np.random.default_rng(0)
    vec = rng.standard_normal(red.shape[0]) + 0j
    mat = red - (s * (1 + 1e-12) + 1e-13 * omega) * np.eye(red.shape[0])
    for _ in range(2):
        vec = np.linalg.solve(mat, vec)
        vec /= np.linalg.norm(vec)
    x = (full @ vec).reshape(3, r.size)
    k = np.argmax(np.abs(x[0] * sigma0))
    return x / (x[0, k] * sigma0[k])


def _spreading(prof, p):
    _, _, spread_fn = _coefficient_functions()
    rp = np.array(prof.r_peak)
    return abs(float(np.real(spread_fn(prof.r_peak, p["nu"], p["beta"], *prof.logs(rp)))))


def _digits(a, b):
    if a == b:
        return 15.0
    return float(min(15.0, -math.log10(abs(a - b) / max(abs(b), 1e-300))))


def global_modes(m, *, profile="gaussian", nu=ANNULUS.nu, gm=1.0, zeta_over_nu=2.0,
                 beta=0.0, c=0.0, n_r=DEFAULT_N_R, domain=None, bc="dirichlet",
                 continuity="log"):
    """Resolution-checked eigenvalues and eigenfunctions of azimuthal number ``m``.

    Parameters
    ----------
    m : int >= 0
    profile : "gaussian", ("lbp", t) or callable
        The paper's Gaussian (untruncated, on r0 +- 4 l), the Lynden-Bell & Pringle ring
        at time t (code units), or ``Sigma(r)`` (then ``domain`` is required).
    nu : float > 0
        Kinematic viscosity at the profile's peak (default: the paper's 2.5e-4).
    gm : float > 0
    zeta_over_nu : float >= 0
        Bulk over shear viscosity in the 2D convention (2: SPH; 1/3: Navier-Stokes in 3D).
    beta : float
        ``nu = nu0 (Sigma / Sigma_peak)^beta``.
    c : float >= 0
        Isothermal sound speed (0: the paper's pressureless disc).
    n_r : int >= 8
        Chebyshev intervals; ~1.5 n_r checks each eigenvalue (kept only where they agree).
    domain : (r_in, r_out), optional
    bc : "dirichlet" or "free"
    continuity : "log" or "absolute"
        "log" (default): continuity linearised as d ln Sigma/dt + v.grad ln Sigma + div v
        = 0, exact about the spreading background.  "absolute": linearised in dSigma with
        the background frozen, which adds ``q d ln Sigma0/dt`` (large in the tails) -- for
        comparison with codes that perturb Sigma itself.

    Returns
    -------
    GlobalSpectrum

    Examples
    --------
    >>> from ringtheory.global_modes import global_modes
    >>> sp = global_modes(1, gm=100.0, n_r=32)
    >>> bool(sp.s.real[0] >= sp.s.real[-1]), sp.modes.shape[1:] == (3, 33)
    (True, True)
    """
    m, n_r, p, prof, omega = _setup(m, profile, nu, gm, zeta_over_nu, beta, c, n_r, domain,
                                    bc, continuity)
    s_lo, op = _eigvals(m, prof, n_r, p, bc)
    s_hi, _ = _eigvals(m, prof, int(round(1.5 * n_r)), p, bc)
    s_keep, s_chk = _match(s_lo, s_hi, _MATCH_TOL * omega * (1 + m))
    order = np.argsort(-s_keep.real)
    s_keep, s_chk = s_keep[order], s_chk[order]
    sigma0 = prof.sigma(op[1])
    modes = np.array([_vector(op, s, omega, sigma0) for s in s_keep]).reshape(-1, 3, n_r + 1)
    return GlobalSpectrum(m, s_keep, s_chk, op[1], modes, sigma0, _spreading(prof, p), n_r,
                          prof.domain, dict(p, r_ref=prof.r_ref, bc=bc))


def fastest_mode(m, *, profile="gaussian", nu=ANNULUS.nu, gm=1.0, zeta_over_nu=2.0,
                 beta=0.0, c=0.0, n_r=DEFAULT_N_R, n_max=None, domain=None,
                 bc="dirichlet", continuity="log"):
    """The fastest growing (largest Re s) resolved mode of ``m``, as a :class:`GlobalMode`.

    Parameters are those of :func:`global_modes`, and ``n_max`` (default 3.4 n_r): the
    resolution rises by 1.5 from ``n_r`` until the fastest eigenvalue of the finer grid
    is reproduced by the coarser one to three digits of Re s (``converged``), at most to
    ``n_max``; else the last pair's fastest matched mode is returned with
    ``converged=False`` (all NaN if no eigenvalue agrees at all).  For m = 0 the trivial
    modes (s = 0 to round-off, a mass or orbit shift) are skipped.

    Examples
    --------
    >>> from ringtheory.global_modes import fastest_mode
    >>> g = fastest_mode(1, gm=1e4, zeta_over_nu=0.0, n_r=48)
    >>> g.m, g.converged, round(g.rate, 3)
    (1, True, 4.37)
    """
    m, n_r, p, prof, omega = _setup(m, profile, nu, gm, zeta_over_nu, beta, c, n_r, domain,
                                    bc, continuity)
    n_max = V.integer_scalar(n_max if n_max is not None else int(3.4 * n_r), "n_max",
                             minimum=n_r)
    levels = [n_r]
    while int(round(1.5 * levels[-1])) <= n_max:
        levels.append(int(round(1.5 * levels[-1])))
    if len(levels) < 2:
        raise ValueError(f"n_max must be at least 1.5 n_r = {1.5 * n_r}, got {n_max}")
    tol = _MATCH_TOL * omega * (1 + m)

    def nontrivial(s):
        return s[np.abs(s) > 1e-9 * omega] if m == 0 else s

    s_lo, op_lo = _eigvals(m, prof, levels[0], p, bc)
    s_lo = nontrivial(s_lo)
    best = None
    for n_lo, n_hi in zip(levels, levels[1:]):
        s_hi, op_hi = _eigvals(m, prof, n_hi, p, bc)
        s_hi = nontrivial(s_hi)
        keep, chk = _match(s_lo, s_hi, tol)
        if keep.size:
            k = int(np.argmax(keep.real))
            digits = _digits(keep[k].real, chk[k].real)
            # nothing on the finer grid grows faster (m = 0: s and conj(s) tie)
            converged = bool(chk[k].real >= s_hi.real.max() - tol and digits >= _DIGITS)
            s_best = keep[k]
            if m == 0 and s_best.imag < 0:       # the real equations: report Im s >= 0
                s_best = s_best.conjugate()
            best = (s_best, digits, converged, op_lo, n_lo)
            if converged:
                break
        s_lo, op_lo = s_hi, op_hi
    spread = _spreading(prof, p)
    if best is None:
        # no eigenvalue agrees between any two resolutions up to n_max: nothing to report
        nan = float("nan")
        return GlobalMode(m=m, rate=nan, frequency=nan, r_peak=nan, rate_per_rev_r1=nan,
                          digits=0.0, converged=False, spreading_rate=spread,
                          slower_than_spreading=False, zeta_over_nu=p["zeta_over_nu"],
                          gm=p["gm"], nu=p["nu"], n_r=levels[-1])
    s, digits, converged, op, n_used = best
    sigma0 = prof.sigma(op[1])
    x = _vector(op, s, omega, sigma0)
    r_peak = float(op[1][np.argmax(np.abs(x[0] * sigma0))])
    rate = float(s.real)
    return GlobalMode(m=m, rate=rate, frequency=float(s.imag), r_peak=r_peak,
                      rate_per_rev_r1=rate * rotation_period(prof.r_ref, p["gm"]),
                      digits=digits, converged=converged, spreading_rate=spread,
                      slower_than_spreading=bool(abs(rate) < spread),
                      zeta_over_nu=p["zeta_over_nu"], gm=p["gm"], nu=p["nu"], n_r=n_used)


def growth_spectrum(m_values=range(17), **kwargs):
    """:func:`fastest_mode` for each m of ``m_values`` (default 0..16).

    Examples
    --------
    >>> from ringtheory.global_modes import growth_spectrum
    >>> [g.m for g in growth_spectrum([1, 2], gm=1e4, n_r=24)]
    [1, 2]
    """
    ms = list(m_values)
    if not ms:
        raise ValueError("m_values must not be empty")
    return [fastest_mode(m, **kwargs) for m in ms]


def plot_growth_spectrum(spectra, sph_points=None, path="growth_spectrum.png", *,
                         per_rev=True, title=None):
    """Growth rate against m, one line per spectrum, optional SPH points.

    Parameters
    ----------
    spectra : dict label -> list of GlobalMode
    sph_points : sequence of (m, rate), optional
        Rates measured in SPH (same units as the plot: per revolution at r1 if
        ``per_rev``, else 1/time).
    path : str or path
    per_rev : bool
        Plot e-folds per rotation period at r1 (else Re s in code units).  Modes not
        converged to three digits are drawn as open circles.

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from ringtheory.global_modes import growth_spectrum, plot_growth_spectrum
    >>> modes = growth_spectrum([1, 2], gm=100.0, n_r=24)
    >>> out = plot_growth_spectrum({"zeta = 2 nu": modes}, sph_points=[(1, 0.0)],
    ...                            path=pathlib.Path(tempfile.mkdtemp()) / "g.png")
    >>> out.exists()
    True
    """
    import pathlib

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not spectra:
        raise ValueError("spectra must not be empty")
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    for label, modes in spectra.items():
        ms = np.array([g.m for g in modes])
        ys = np.array([g.rate_per_rev_r1 if per_rev else g.rate for g in modes])
        ok = np.array([g.converged for g in modes], dtype=bool)
        line, = ax.plot(ms, ys, lw=1.0, label=label)
        ax.plot(ms[ok], ys[ok], "o", ms=3.5, color=line.get_color())
        # not converged to three digits at n_max: open markers
        ax.plot(ms[~ok], ys[~ok], "o", ms=5, mfc="none", color=line.get_color())
    if sph_points:
        pts = np.asarray(sph_points, dtype=float)
        ax.plot(pts[:, 0], pts[:, 1], "k*", ms=9, label="SPH measured")
        if pts[:, 0].max() > 4 * max(max(g.m for g in v) for v in spectra.values()):
            # the SPH lattice modes sit at m ~ n/2, far beyond the continuum's m: log-like
            # axes so both show (linear within |m| < 1 and |rate| < 1e-3)
            ax.set_xscale("symlog", linthresh=1.0)
            ax.set_yscale("symlog", linthresh=1e-3)
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_xlabel("azimuthal number m")
    ax.set_ylabel("growth rate Re s [e-folds per rotation at r1]" if per_rev
                  else "growth rate Re s [1 / code time]")
    ax.set_title(title or "Global modes of the viscous annulus (frozen profile)", fontsize=10)
    ax.text(0.01, 0.01, "open circles: not converged to 3 digits", transform=ax.transAxes,
            fontsize=7, color="0.4")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    fig.tight_layout()
    out = pathlib.Path(path)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
