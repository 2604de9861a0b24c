"""The symbolic linear theory of a viscous ring of SPH particles (paper section 2 and appendix).

Every function here returns SymPy objects built by derivation, not by typing
the paper's result: the appendix kinematics (A1)-(A4), the equations of
motion (5)-(8), the viscous force (11)-(12), the mode equations (13)-(14), the
dispersion relation (15), the perturbative roots (16)-(18) and the continuum
viscosity ``nu = alpha h c / 8``.  Numbers come from the same expressions
through :func:`ringtheory._lambdify.numeric` (see :func:`mode_matrix`,
:func:`ring_linear_operator` and :mod:`ringtheory.dispersion`).

Ring units throughout: lengths in units of the ring radius ``a``, times in
units of ``sqrt(a**3/GM)`` (so the orbital frequency is 1), and
``g = 2 alpha c h / epsilon`` in those units.  From code units with G M = ``gm``:
``h -> h/a``, ``c -> c_ring = c sqrt(a/GM)``, so ``g = 2 alpha c sqrt(a/GM) (h/a) /
epsilon`` falls as ``GM^-1/2`` at fixed code-unit c; a root omega (a growth rate
``-Im omega`` per unit tau) is a function of g alone and becomes
``-Im omega sqrt(GM) a^-1.5`` per unit code time, a time tau becomes
``tau sqrt(a^3/GM)`` and a rotation period ``2 pi`` becomes ``2 pi a^1.5 / sqrt(GM)``
(:mod:`ringtheory.spectrum` does these conversions).

Design notes: ``docs/design/linear.rst``.
"""
from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from ringtheory import _validation as _v
from ringtheory._lambdify import numeric
from ringtheory.model import MODELS, check_model, kernel_expression

__all__ = [
    # symbols
    "omega", "g", "Phi", "Psi", "Phi_q", "zeta", "k", "h", "eta", "tau", "A", "B", "gamma",
    # derivations
    "appendix_kinematics", "equations_of_motion", "inviscid_roots", "kernel_gradient",
    "pair_force", "viscous_force_terms", "mode_sum_densities", "mode_equations",
    "dispersion_quartic", "dispersion_cubic", "printed_cubic", "perturbative_gammas",
    "stability_conditions", "continuum_viscosity", "shear_stress_viscosity", "dropped_term_ratio",
    "printed_appendix", "printed_equations_of_motion", "printed_mode_equations", "printed_gammas",
    "representative_ring",
    # numbers
    "pair_coefficients", "mode_matrix", "ring_linear_operator",
    "MODELS",
]

# ----------------------------------------------------------------------------- symbols
tau = sp.Symbol("tau", real=True)
zeta = sp.Symbol("zeta", real=True)
k = sp.Symbol("k", real=True)
h = sp.Symbol("h", positive=True)
eta = sp.Symbol("eta", nonnegative=True)
g = sp.Symbol("g", positive=True)
omega = sp.Symbol("omega")
gamma = sp.Symbol("gamma")
Phi, Psi, Phi_q = sp.symbols("Phi Psi Phi_q", real=True)
A, B = sp.symbols("A B")
_eps = sp.Symbol("epsilon_order")  # book-keeping parameter of the linearisation

# pair state: perturbations of particles i and j and their time derivatives
qi, qj, si, sj = sp.symbols("q_i q_j sigma_i sigma_j", real=True)
qdi, qdj, sdi, sdj = sp.symbols("qdot_i qdot_j sigmadot_i sigmadot_j", real=True)
_PERT = (qi, qj, si, sj, qdi, qdj, sdi, sdj)
_DDT = {qi: qdi, qj: qdj, si: sdi, sj: sdj}


def _first_order(expr):
    """Zeroth + first order of ``expr`` in the perturbations (q, sigma and their rates)."""
    scaled = expr.subs({p: _eps * p for p in _PERT}, simultaneous=True)
    return sp.expand(scaled.subs(_eps, 0) + sp.diff(scaled, _eps).subs(_eps, 0))


def _ddt(expr, t):
    """Total time derivative along the pair's motion (q, sigma are functions of t)."""
    return sp.diff(expr, t) + sum(sp.diff(expr, x) * xd for x, xd in _DDT.items())


def _tsimp(expr):
    """Canonical form of a trigonometric polynomial: via exponentials, expanded, back to cos/sin."""
    e = sp.expand(sp.expand(expr).rewrite(sp.exp))
    return sp.expand(sp.expand_complex(e.rewrite(sp.cos)))


def _canonical_exp(expr):
    """Merge exp() factors and simplify their (trigonometric) arguments, so equal kernels
    are recognised as equal generators by cancel()."""
    expr = sp.powsimp(expr, combine="exp")
    return expr.replace(sp.exp, lambda a: sp.exp(sp.expand(sp.trigsimp(sp.expand(a)))))


def _is_zero_trig(expr):
    """Exact zero test for trigonometric polynomials (exponential form cancels identically)."""
    return sp.expand(sp.expand(expr).rewrite(sp.exp)) == 0


# ----------------------------------------------------------------------------- (A1)-(A4)
@functools.cache
def appendix_kinematics():
    """Derive the appendix: (A2), (A3), (A4) and ``r_ij**2`` to first order.

    The exact positions ``r_i = (1+q_i) (cos(t+Theta_i+sigma_i), sin(...))``
    (Omega = 1) are differentiated along the motion and expanded to first
    order in ``q, sigma`` and their rates.  Components are taken in the
    unperturbed frame of particle i, ``(rhat_io, zhat x rhat_io)``, with
    ``Theta_i = 0``, ``Theta_j = zeta`` and ``t = 0`` (every scalar below is
    invariant under a rotation, so this loses nothing; see
    ``rotation_invariant``).

    Returns
    -------
    dict of str -> sympy.Expr
        ``"v_i"`` (tuple: radial, tangential components, (A2)),
        ``"v_i_linear_position"`` (A2 from the paper's first-order position form),
        ``"vi_dot_ri"``, ``"vj_dot_ri"`` (A3), ``"vj_dot_ri_printed_first_line"``
        (the paper's intermediate line, as printed, for comparison),
        ``"s"`` (A4), ``"rij2"``, ``"rij2_zeroth"``,
        ``"rotation_invariant"`` (bool: s is the same at symbolic t, Theta_i).

    Examples
    --------
    >>> from ringtheory.checks.rules import symbolic_equal
    >>> from ringtheory.linear import appendix_kinematics, printed_appendix
    >>> derived, printed = appendix_kinematics(), printed_appendix()
    >>> symbolic_equal(derived["s"], printed["s"]), derived["rotation_invariant"]
    (True, True)
    >>> symbolic_equal(derived["rij2_zeroth"], printed["rij2"])   # the printed r_ij^2 is zeroth order
    True
    """
    t, th_i = sp.symbols("t Theta_i", real=True)

    def pos(q, s, th):
        return sp.Matrix([(1 + q) * sp.cos(t + th + s), (1 + q) * sp.sin(t + th + s)])

    def rhat(th):
        return sp.Matrix([sp.cos(t + th), sp.sin(t + th)])

    def phat(th):
        return sp.Matrix([-sp.sin(t + th), sp.cos(t + th)])

    th_j = th_i + zeta
    ri, rj = pos(qi, si, th_i), pos(qj, sj, th_j)
    vi, vj = ri.applyfunc(lambda e: _ddt(e, t)), rj.applyfunc(lambda e: _ddt(e, t))

    def at0(e):
        return _tsimp(_first_order(e).subs({t: 0, th_i: 0}))

    v_i = (at0(vi.dot(rhat(th_i))), at0(vi.dot(phat(th_i))))
    # the paper's first-order position form r_i = (1+q_i) rhat_io + sigma_i zhat x rhat_io
    ri_lin = (1 + qi) * rhat(th_i) + si * phat(th_i)
    vi_lin = ri_lin.applyfunc(lambda e: _ddt(e, t))
    v_i_lin = (at0(vi_lin.dot(rhat(th_i))), at0(vi_lin.dot(phat(th_i))))

    vi_ri = at0(vi.dot(ri))
    vj_ri = at0(vj.dot(ri))
    s_full = _first_order((vi - vj).dot(ri - rj))
    s = _tsimp(s_full.subs({t: 0, th_i: 0}))
    rij2 = at0((ri - rj).dot(ri - rj))
    # rotation invariance: s at general (t, Theta_i) equals s at (0, 0)
    invariant = _is_zero_trig(s_full - s)
    printed_line1 = ((qdj - sj) * (1 + qi) + (1 + qj + sdj) * si) * sp.cos(zeta)
    return {
        "v_i": v_i,
        "v_i_linear_position": v_i_lin,
        "vi_dot_ri": vi_ri,
        "vj_dot_ri": vj_ri,
        "vj_dot_ri_printed_first_line": at0(printed_line1),
        "s": s,
        "rij2": rij2,
        "rij2_zeroth": _tsimp(rij2.subs({p: 0 for p in _PERT})),
        "rotation_invariant": invariant,
    }


def printed_appendix():
    """The paper's printed forms of (A2), (A3), (A4), ``r_ij**2`` and the reduced ``s``.

    Examples
    --------
    >>> from ringtheory.linear import printed_appendix
    >>> print(printed_appendix()["rij2"])
    2 - 2*cos(zeta)
    """
    return {
        "v_i": (qdi - si, 1 + sdi + qi),
        "vi_dot_ri": qdi,
        "vj_dot_ri": (qdj + si - sj) * sp.cos(zeta) - (1 + qi + qj + sdj) * sp.sin(zeta),
        "s": (qdi + qdj) * (1 - sp.cos(zeta)) + (sdj - sdi) * sp.sin(zeta),
        "s_reduced": (sdj - sdi) * sp.sin(zeta),
        "rij2": 2 * (1 - sp.cos(zeta)),
    }


@functools.cache
def dropped_term_ratio():
    """Size of the dropped (A4) term against the kept one, for a mode, as zeta -> 0.

    With ``qdot_j = qdot_i exp(i k zeta)`` (amplitude ``A``) and
    ``sigmadot_j = sigmadot_i exp(i k zeta)`` (amplitude ``B``), both terms of
    (A4) are of order ``zeta**2``; the returned limit of their ratio is finite,
    ``A / (i k B)``, so ``zeta << 1`` alone does not make the first term negligible.

    Returns
    -------
    (sympy.Expr, sympy.Expr, sympy.Expr)
        leading term of the dropped part, of the kept part (both ``O(zeta**2)``),
        and the limit of their ratio.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.linear import dropped_term_ratio
    >>> dropped, kept, ratio = dropped_term_ratio()
    >>> A, B, k = sp.symbols("A B k")
    >>> sp.simplify(ratio.subs({s: sp.Symbol(str(s)) for s in ratio.free_symbols})
    ...             - A / (sp.I * k * B)) == 0
    True
    """
    e = sp.exp(sp.I * k * zeta)
    dropped = (A + A * e) * (1 - sp.cos(zeta))
    kept = (B * e - B) * sp.sin(zeta)
    lead_d = sp.series(dropped, zeta, 0, 3).removeO()
    lead_k = sp.series(kept, zeta, 0, 3).removeO()
    return sp.simplify(lead_d), sp.simplify(lead_k), sp.simplify(sp.limit(dropped / kept, zeta, 0))


# ----------------------------------------------------------------------------- (5)-(8)
@functools.cache
def equations_of_motion():
    """Linearise (3), (4) with ``r = a(1+q)``, ``phi = Omega t + Theta + sigma``, ``t = tau sqrt(a^3/GM)``.

    Returns
    -------
    (sympy.Expr, sympy.Expr)
        Left-hand sides of (5) and (6) (which equal ``a^2/GM F_r`` and
        ``a^2/GM F_phi``), in the functions ``q(tau)``, ``sigma(tau)``.

    Examples
    --------
    >>> from ringtheory.checks.rules import symbolic_equal
    >>> from ringtheory.linear import equations_of_motion, printed_equations_of_motion
    >>> symbolic_equal(equations_of_motion(), printed_equations_of_motion())     # (5), (6)
    True
    """
    a, GM, T, Theta = sp.symbols("a GM T Theta", positive=True)
    q, s = sp.Function("q")(tau), sp.Function("sigma")(tau)
    Omega = sp.sqrt(GM / a**3)
    # r(t) = a(1+q(t/T)), phi(t) = Omega t + Theta + sigma(t/T); d/dt = (1/T) d/dtau
    r = a * (1 + _eps * q)
    phi_dot = Omega + _eps * sp.diff(s, tau) / T
    r_dot = sp.diff(r, tau) / T
    r_ddot = sp.diff(r, tau, 2) / T**2
    phi_ddot = _eps * sp.diff(s, tau, 2) / T**2
    lhs3 = r_ddot - r * phi_dot**2 + GM / r**2          # = F_r
    lhs4 = r * phi_ddot + 2 * r_dot * phi_dot            # = F_phi
    out = []
    for lhs in (lhs3, lhs4):
        scaled = (lhs * a**2 / GM).subs(T, sp.sqrt(a**3 / GM))
        lin = sp.diff(scaled, _eps).subs(_eps, 0)        # zeroth order vanishes (circular orbit)
        assert sp.simplify(scaled.subs(_eps, 0)) == 0
        out.append(sp.simplify(lin))
    return tuple(out)


def printed_equations_of_motion():
    """The paper's printed left-hand sides of (5) and (6).

    Examples
    --------
    >>> from ringtheory.linear import printed_equations_of_motion
    >>> radial, tangential = printed_equations_of_motion()
    >>> print(tangential)
    2*Derivative(q(tau), tau) + Derivative(sigma(tau), (tau, 2))
    """
    q, s = sp.Function("q")(tau), sp.Function("sigma")(tau)
    return (sp.diff(q, tau, 2) - 3 * q - 2 * sp.diff(s, tau),
            sp.diff(s, tau, 2) + 2 * sp.diff(q, tau))


@functools.cache
def inviscid_roots():
    """Roots in omega of (7), (8) with (9), (10): ``{0: 2, 1: 1, -1: 1}`` (value: multiplicity).

    Examples
    --------
    >>> from ringtheory.linear import inviscid_roots
    >>> sorted(inviscid_roots().items())
    [(-1, 1), (0, 2), (1, 1)]
    """
    M = sp.Matrix([[-omega**2 - 3, -2 * sp.I * omega], [2 * sp.I * omega, -omega**2]])
    return sp.roots(sp.Poly(M.det(), omega))


# ----------------------------------------------------------------------------- (11)-(12)
@functools.cache
def kernel_gradient():
    """``grad_i W_ij`` of the 2D Gaussian, derived; returns (derived, printed) 2-vectors.

    Examples
    --------
    >>> from ringtheory.linear import kernel_gradient
    >>> derived, printed = kernel_gradient()
    >>> (derived - printed).is_zero_matrix
    True
    """
    x, y = sp.symbols("x y", real=True)   # components of r_ij = r_i - r_j
    W = kernel_expression(x**2 + y**2, h)
    derived = sp.Matrix([sp.diff(W, x), sp.diff(W, y)])
    printed = -2 * sp.Matrix([x, y]) / h**2 * W
    return derived, printed


def _W(r2):
    return kernel_expression(r2, h)


@functools.cache
def pair_force(model="full"):
    """Linearised viscous force per unit mass on particle i from particle j, in ring units.

    Starting from ``F_i = sum_j (m_j/rho_j) alpha c h [s/(r_ij^2+eta^2)] grad_i W_ij``
    with ``rho_j = epsilon m_j / h^2`` and the derived kernel gradient, this is
    ``-g [s/(r^2+eta^2)] r_ij W`` with ``g = 2 alpha c h / epsilon``; since ``s``
    vanishes on the unperturbed ring, only its first-order part enters and
    ``r_ij``, ``W`` take their unperturbed values.

    Parameters
    ----------
    model : {"full", "paper"}
        ``"full"``: ``s`` is the whole derived (A4); ``"paper"``: its first term dropped.

    Returns
    -------
    (sympy.Expr, sympy.Expr)
        Radial and tangential components (along ``rhat_io`` and ``zhat x rhat_io``),
        linear in ``qdot_i, qdot_j, sigmadot_i, sigmadot_j``; symbols ``g, h, eta, zeta``.

    Examples
    --------
    >>> from ringtheory.linear import pair_force
    >>> radial, tangential = pair_force()
    >>> sorted(str(x) for x in radial.free_symbols)
    ['eta', 'g', 'h', 'qdot_i', 'qdot_j', 'sigmadot_i', 'sigmadot_j', 'zeta']
    """
    check_model(model)
    alpha, c, eps_, m = sp.symbols("alpha c epsilon m", positive=True)
    kin = appendix_kinematics()
    s = kin["s"]
    if model == "paper":
        s = s - s.coeff(qdi) * qdi - s.coeff(qdj) * qdj
    r2 = kin["rij2_zeroth"]
    grad, _ = kernel_gradient()
    x, y = sp.symbols("x y", real=True)
    rij = sp.Matrix([1 - sp.cos(zeta), -sp.sin(zeta)])    # r_i - r_j in (rhat_io, phihat_io)
    grad = grad.subs({x: rij[0], y: rij[1]}, simultaneous=True)
    rho = eps_ * m / h**2
    F = (m / rho) * alpha * c * h * s / (r2 + eta**2) * grad
    F = F.subs(alpha, g * eps_ / (2 * c * h))             # g = 2 alpha c h / epsilon
    return tuple(_canonical_exp(sp.factor_terms(sp.cancel(comp))) for comp in F)


@functools.cache
def viscous_force_terms():
    """The pair terms of (11) and (12) as derived (paper model, eta = 0) and as printed.

    Returns
    -------
    dict
        ``"derived"``: (radial, tangential) pair terms; ``"printed"``: the
        summands of (11), (12): ``-g/2 (sdot_j - sdot_i) sin(zeta) W`` and
        ``g/2 (sdot_j - sdot_i)(1 + cos zeta) W``; ``"full_extra"``: the extra
        (qdot) terms of the full model at eta = 0.

    Examples
    --------
    >>> from ringtheory.checks.rules import symbolic_equal
    >>> from ringtheory.linear import viscous_force_terms
    >>> terms = viscous_force_terms()
    >>> symbolic_equal(terms["derived"], terms["printed"])       # the summands of (11), (12)
    True
    """
    W = _W(2 * (1 - sp.cos(zeta)))
    Fr, Ft = (e.subs(eta, 0) for e in pair_force("paper"))
    Frf, Ftf = (e.subs(eta, 0) for e in pair_force("full"))
    printed = (-g / 2 * (sdj - sdi) * sp.sin(zeta) * W,
               g / 2 * (sdj - sdi) * (1 + sp.cos(zeta)) * W)
    expected_extra = (-g / 2 * (qdi + qdj) * (1 - sp.cos(zeta)) * W,
                      g / 2 * (qdi + qdj) * sp.sin(zeta) * W)
    return {"derived": (Fr, Ft), "printed": printed,
            "full_extra": (sp.simplify(Frf - Fr), sp.simplify(Ftf - Ft)),
            "full_extra_stated": expected_extra}


# ----------------------------------------------------------------------------- (13)-(14)
_X, _Y = sp.symbols("X Y", nonzero=True)   # exp(i zeta), exp(i k zeta), independent for generic k


def _weight():
    r2 = 2 * (1 - sp.cos(zeta))
    return _W(r2) * r2 / (r2 + eta**2)


def _to_XY(expr):
    """Trigonometric expression in zeta, k zeta -> rational function of X = e^{i zeta}, Y = e^{i k zeta}."""
    expr = sp.expand(expr).rewrite(sp.exp)
    expr = expr.subs({sp.exp(sp.I * k * zeta): _Y, sp.exp(-sp.I * k * zeta): 1 / _Y}, simultaneous=True)
    expr = expr.subs({sp.exp(sp.I * zeta): _X, sp.exp(-sp.I * zeta): 1 / _X}, simultaneous=True)
    expr = sp.cancel(sp.together(expr))
    if expr.has(zeta):
        raise ArithmeticError(f"could not write {expr} in X, Y")
    return expr


def _even_odd_XY(expr):
    flipped = expr.subs({_X: 1 / _X, _Y: 1 / _Y}, simultaneous=True)
    return sp.cancel((expr + flipped) / 2), sp.cancel((expr - flipped) / 2)


@functools.cache
def mode_sum_densities(model="full"):
    """Per-pair summands of the mode equations after substituting (9), (10).

    With ``q_j = A exp(i(k Theta_j + omega tau))`` etc. the pair force divided
    by ``exp(i(k Theta_i + omega tau))`` and by the pair weight
    ``w = W r^2/(r^2+eta^2)`` (even in zeta) is written as a rational function
    of ``X = exp(i zeta)``, ``Y = exp(i k zeta)`` and split into the parts
    even and odd under ``zeta -> -zeta`` (``X, Y -> 1/X, 1/Y``).  On the
    symmetric ring (``zeta`` and ``-zeta`` both present) the odd parts sum to zero.

    Returns
    -------
    dict
        ``"radial_even"``, ``"radial_odd"``, ``"tangential_even"``,
        ``"tangential_odd"`` (rational in X, Y; multiply by w for the summand),
        and the sum densities ``"Phi"``, ``"Psi"``, ``"Phi_q"`` divided by w,
        also in X, Y; ``"weight"``: w as a function of zeta, h, eta.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.linear import mode_sum_densities
    >>> d = mode_sum_densities()
    >>> sym = {str(x): x for x in d["radial_odd"].free_symbols}
    >>> {str(x) for x in d["Psi"].free_symbols} == {"X", "Y"}
    True
    >>> d["radial_odd"].subs({sym["X"]: 1, sym["Y"]: 1})          # odd parts vanish at zeta = 0
    0
    """
    check_model(model)
    Fr, Ft = pair_force(model)
    w = _weight()
    e = sp.exp(sp.I * k * zeta)
    sub = {qdi: sp.I * omega * A, qdj: sp.I * omega * A * e,
           sdi: sp.I * omega * B, sdj: sp.I * omega * B * e}
    out = {"weight": w}
    for name, F in (("radial", Fr), ("tangential", Ft)):
        ratio = sp.cancel(_canonical_exp(F.subs(sub, simultaneous=True) / w))
        if ratio.has(h) or ratio.has(eta):
            raise ArithmeticError(f"{name} pair term does not carry the weight w: {ratio}")
        out[name + "_even"], out[name + "_odd"] = _even_odd_XY(_to_XY(ratio))
    half = sp.Rational(1, 2)
    out["Phi"] = _to_XY(half * (1 - sp.cos(k * zeta)) * (1 + sp.cos(zeta)))
    out["Psi"] = _to_XY(half * sp.sin(k * zeta) * sp.sin(zeta))
    out["Phi_q"] = _to_XY(half * (1 + sp.cos(k * zeta)) * (1 - sp.cos(zeta)))
    return out


def _match(target, basis):
    """Coefficients c (free of X, Y) with target == sum c_n basis_n, as polynomial identity."""
    cs = sp.symbols(f"c0:{len(basis)}")
    num = sp.numer(sp.together(target - sum(c * b for c, b in zip(cs, basis))))
    eqs = sp.Poly(sp.expand(num), _X, _Y).coeffs()
    sol = sp.solve(eqs, cs, dict=True)
    if len(sol) != 1:
        raise ArithmeticError(f"{target} is not a combination of {basis}")
    return [sp.simplify(sol[0].get(c, 0)) for c in cs]


@functools.cache
def mode_equations(model="paper"):
    """(13), (14) as derived: the even pair summands expressed through Phi, Psi (, Phi_q).

    The even summands are matched, as a polynomial identity in
    ``X = exp(i zeta)``, ``Y = exp(i k zeta)``, to
    ``c_Psi * Psi_density + c_Phi * Phi_density + c_Phiq * Phi_q_density``
    with coefficients independent of zeta, so the summed force is
    ``c_Psi Psi + c_Phi Phi + c_Phiq Phi_q``.

    Returns
    -------
    (sympy.Expr, sympy.Expr)
        ``lhs - rhs`` of the radial (13) and tangential (14) mode equations in
        ``omega, A, B, g, Phi, Psi`` (and ``Phi_q`` for ``model="full"``).

    Examples
    --------
    >>> from ringtheory.checks.rules import symbolic_equal
    >>> from ringtheory.linear import mode_equations, printed_mode_equations
    >>> symbolic_equal(mode_equations("paper"), printed_mode_equations())     # (13), (14)
    True
    """
    d = mode_sum_densities(model)
    basis = ((d["Psi"], Psi), (d["Phi"], Phi), (d["Phi_q"], Phi_q))
    forces = []
    for name in ("radial", "tangential"):
        cs = _match(d[name + "_even"], [b for b, _ in basis])
        forces.append(sum(c * s for c, (_, s) in zip(cs, basis)))
    Fr, Ft = forces
    lhs5, lhs6 = equations_of_motion()
    q, s = sp.Function("q")(tau), sp.Function("sigma")(tau)
    mode = sp.exp(sp.I * omega * tau)
    sub = {q: A * mode, s: B * mode}
    e13 = sp.simplify(lhs5.subs(sub).doit() / mode - Fr)
    e14 = sp.simplify(lhs6.subs(sub).doit() / mode - Ft)
    return sp.expand(e13), sp.expand(e14)


def printed_mode_equations():
    """(13), (14) as printed, as ``lhs - rhs``.

    Examples
    --------
    >>> from ringtheory.linear import printed_mode_equations
    >>> radial, tangential = printed_mode_equations()
    >>> sorted(str(x) for x in radial.free_symbols)
    ['A', 'B', 'Psi', 'g', 'omega']
    """
    return ((-omega**2 - 3) * A - 2 * sp.I * omega * B - g * B * omega * Psi,
            -omega**2 * B + 2 * sp.I * omega * A + g * B * sp.I * omega * Phi)


# ----------------------------------------------------------------------------- (15)
@functools.cache
def dispersion_quartic(model="paper"):
    """Determinant of the (A, B) system of (13), (14): a quartic in omega (a polynomial).

    Examples
    --------
    >>> from ringtheory.linear import dispersion_quartic
    >>> quartic = dispersion_quartic()
    >>> quartic.degree(), quartic.eval(0)             # omega = 0 is a root
    (4, 0)
    """
    e13, e14 = mode_equations(model)
    M = sp.Matrix([[e13.coeff(A), e13.coeff(B)], [e14.coeff(A), e14.coeff(B)]])
    return sp.Poly(sp.expand(M.det()), omega)


@functools.cache
def dispersion_cubic(model="paper"):
    """The cubic (15), derived: the quartic divided by its root omega = 0, made monic.

    Returns
    -------
    sympy.Expr
        Monic cubic in ``omega`` with coefficients in ``g, Phi, Psi`` (and
        ``Phi_q`` for ``model="full"``).

    Examples
    --------
    >>> from ringtheory.checks.rules import symbolic_equal
    >>> from ringtheory.linear import dispersion_cubic, printed_cubic
    >>> symbolic_equal(dispersion_cubic(), printed_cubic())              # (15)
    True
    """
    quartic = dispersion_quartic(model)
    if quartic.eval(0) != 0:
        raise ArithmeticError("omega = 0 is not a root of the quartic")
    cubic, rem = sp.div(quartic, sp.Poly(omega, omega))
    assert rem.is_zero
    cubic = cubic.monic()
    return sp.expand(cubic.as_expr())


def printed_cubic():
    """(15) as printed.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.linear import printed_cubic
    >>> cubic = printed_cubic()
    >>> sym = {str(x): x for x in cubic.free_symbols}
    >>> sorted(sp.solve(cubic.subs(sym["g"], 0), sym["omega"]))     # inviscid: 0, +-1
    [-1, 0, 1]
    """
    return omega**3 - sp.I * g * Phi * omega**2 + (2 * sp.I * g * Psi - 1) * omega - 3 * sp.I * g * Phi


# ----------------------------------------------------------------------------- (16)-(18)
@functools.cache
def perturbative_gammas(order=2, model="paper"):
    """Roots of (15) near omega0 = 0, 1, -1 as power series in g.

    Put ``omega = omega0 + gamma`` with ``gamma = sum_{n=1}^{order} c_n g^n``,
    expand the cubic in g and solve order by order.

    Returns
    -------
    dict of int -> list of sympy.Expr
        ``{omega0: [c_1 g, c_2 g^2, ...]}`` for omega0 in (0, 1, -1): the
        first entry is (18), (16), (17) respectively.

    Examples
    --------
    >>> from ringtheory.checks.rules import symbolic_equal
    >>> from ringtheory.linear import perturbative_gammas, printed_gammas
    >>> gammas, printed = perturbative_gammas(order=1), printed_gammas()
    >>> all(symbolic_equal(gammas[w0][0], printed[w0]) for w0 in (0, 1, -1))  # (16)-(18)
    True
    """
    cubic = dispersion_cubic(model)
    out = {}
    for w0 in (0, 1, -1):
        cs = sp.symbols(f"c1:{order + 1}")
        gam = sum(c * g**(n + 1) for n, c in enumerate(cs))
        poly = sp.expand(cubic.subs(omega, w0 + gam))
        sol = {}
        for n in range(1, order + 1):
            coeff = sp.expand(poly.coeff(g, n).subs(sol))
            sol[cs[n - 1]] = sp.simplify(sp.solve(coeff, cs[n - 1])[0])
        out[w0] = [sp.expand(sol[c] * g**(n + 1)) for n, c in enumerate(cs)]
    return out


def printed_gammas():
    """(18), (16), (17) as printed, keyed by omega0.

    Examples
    --------
    >>> from ringtheory.linear import printed_gammas
    >>> print(printed_gammas()[0])                               # (18)
    -3*I*Phi*g
    """
    return {0: -3 * sp.I * g * Phi, 1: sp.I * g * (2 * Phi - Psi), -1: sp.I * g * (2 * Phi + Psi)}


@functools.cache
def stability_conditions(model="paper"):
    """First-order growth rates ``-Im(omega)`` (per unit tau) of the three branches.

    A mode ``exp(i omega tau)`` grows when ``Im(omega) < 0``.  Returns
    ``{omega0: growth_rate_expr}`` with real ``g, Phi, Psi``; stability of a
    branch is ``growth_rate <= 0``.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.linear import stability_conditions
    >>> rates = stability_conditions()
    >>> g, Phi = sorted(rates[0].free_symbols, key=str, reverse=True)
    >>> sp.simplify(rates[0] - 3 * g * Phi) == 0         # the branch near 0 grows as 3 g Phi
    True
    """
    out = {}
    for w0, series in perturbative_gammas(1, model).items():
        out[w0] = sp.simplify(-sp.im(sp.expand(series[0])))
    return out


# ----------------------------------------------------------------------------- nu = alpha h c / 8
@functools.cache
def continuum_viscosity(with_eta=True):
    """Shear and bulk kinematic viscosity of the SPH viscous term in the continuum limit.

    Replace ``sum_j m_j/rho_j`` by ``integral d^2 r'`` over a uniform medium
    (so rho is the true density of the medium) and take a velocity field
    quadratic about the point (a linear field gives no force: the integrand is
    odd).  The force per unit mass

    .. math::

        f = \\alpha c h \\int \\frac{v_{ij}\\cdot r_{ij}}{r_{ij}^2+\\eta^2}\\,\\nabla_i W_{ij}\\, d^2 r_j

    is computed symbolically for a general quadratic field and matched to the
    2D Navier-Stokes form ``nu lap v + (zeta_b + nu (1 - 2/d)) grad div v``
    with d = 2 (traceless shear stress), i.e. ``nu lap v + zeta_b grad div v``.

    Returns
    -------
    dict
        ``"nu"``, ``"zeta_bulk"`` (in ``alpha, c, h`` and, if ``with_eta``,
        ``eta``), ``"nu_eta0"``, ``"zeta_bulk_eta0"``.

    Examples
    --------
    Without eta (the cheaper call; ``with_eta=True`` takes a few seconds):

    >>> from ringtheory.linear import continuum_viscosity
    >>> visc = continuum_viscosity(with_eta=False)
    >>> print(visc["nu"], visc["zeta_bulk"])                 # nu = alpha h c / 8 of section 2
    alpha*c*h/8 alpha*c*h/4
    """
    alpha, c = sp.symbols("alpha c", positive=True)
    rr, th = sp.symbols("r theta", positive=True)
    H = sp.symbols("H0:6")   # v_x = H0 x^2 + H1 x y + H2 y^2, v_y = H3 x^2 + H4 x y + H5 y^2
    # u = r_j - r_i; v_ij.r_ij = (v(0)-v(u)).(-u) = v(u).u - v(0).u ; only the quadratic part survives
    ux, uy = rr * sp.cos(th), rr * sp.sin(th)
    vx = H[0] * ux**2 + H[1] * ux * uy + H[2] * uy**2
    vy = H[3] * ux**2 + H[4] * ux * uy + H[5] * uy**2
    s = vx * ux + vy * uy
    W = kernel_expression(rr**2, h)
    grad_i = sp.Matrix([2 * ux / h**2 * W, 2 * uy / h**2 * W])  # grad_i W at r_ij = -u
    e2 = eta**2 if with_eta else 0
    radial = rr**5 / (rr**2 + e2) * sp.exp(-rr**2 / h**2)     # every term carries this factor
    uu = sp.Symbol("u", positive=True)                          # u = r^2, dr r^5 = u^2 du / 2
    J = sp.integrate(uu**2 / (uu + e2) * sp.exp(-uu / h**2) / 2, (uu, 0, sp.oo), conds="none")
    integrand = alpha * c * h * s / (rr**2 + e2) * grad_i * rr   # polar measure r dr dtheta
    f = []
    for comp in integrand:
        ang = sp.integrate(sp.expand(comp), (th, 0, 2 * sp.pi))
        angular = sp.simplify(ang / radial)
        if angular.has(rr):
            raise ArithmeticError("unexpected radial dependence in the continuum force")
        f.append(sp.simplify(angular * J))
    nu_, zb = sp.symbols("nu zeta_b")
    lap = (2 * H[0] + 2 * H[2], 2 * H[3] + 2 * H[5])
    div_grad = (2 * H[0] + H[4], H[1] + 2 * H[5])              # grad(div v) at the origin
    ns = [nu_ * lap[i] + zb * div_grad[i] for i in range(2)]
    eqs = []
    for i in range(2):
        diff = sp.expand(f[i] - ns[i])
        eqs += [diff.coeff(Hn) for Hn in H]
    sol = sp.solve(eqs, (nu_, zb), dict=True)
    if len(sol) != 1:
        raise ArithmeticError("the SPH continuum force is not of Navier-Stokes form")
    nu_sol, zb_sol = sp.simplify(sol[0][nu_]), sp.simplify(sol[0][zb])
    out = {"nu": nu_sol, "zeta_bulk": zb_sol, "force": tuple(f),
           "symbols": {"alpha": alpha, "c": c, "h": h, "eta": eta}}
    out["nu_eta0"] = sp.simplify(sp.limit(nu_sol, eta, 0)) if with_eta else nu_sol
    out["zeta_bulk_eta0"] = sp.simplify(sp.limit(zb_sol, eta, 0)) if with_eta else zb_sol
    return out


@functools.cache
def shear_stress_viscosity(with_eta=True):
    r"""nu from the momentum flux of a linear shear flow ``v = (S y, 0)`` (an independent route).

    The x-force per unit length that the medium above ``y = 0`` exerts on the
    medium below is, with ``u = r_j - r_i`` and the overlap measure ``u_y`` of
    pairs straddling the line,

    .. math:: \sigma_{xy} = \rho\,\alpha c h \int_{u_y>0} u_y \frac{v_{ij}\cdot r_{ij}}{u^2+\eta^2}
              \,\partial_{x_i} W \, d^2u,

    and Navier-Stokes gives ``sigma_xy = rho nu S``.

    Returns
    -------
    sympy.Expr
        ``nu`` in ``alpha, c, h`` (and ``eta`` if ``with_eta``); symbols as in
        :func:`continuum_viscosity`.

    Examples
    --------
    >>> from ringtheory.linear import shear_stress_viscosity
    >>> print(shear_stress_viscosity(with_eta=False))        # the same nu by another route
    alpha*c*h/8
    """
    alpha, c = sp.symbols("alpha c", positive=True)
    rr, th, S = sp.symbols("r theta S", positive=True)
    ux, uy = rr * sp.cos(th), rr * sp.sin(th)
    s = S * uy * ux                                   # v_ij.r_ij = (-S u_y xhat).(-u)
    W = kernel_expression(rr**2, h)
    dWx = 2 * ux / h**2 * W                           # d/dx_i W(r_i - r_j) at r_i - r_j = -u
    e2 = eta**2 if with_eta else 0
    ang = sp.integrate(sp.expand(uy * s * dWx * rr / S), (th, 0, sp.pi))   # rr: polar measure
    # the integrand (with 1/(u^2+eta^2)) is angular * r^5 exp(-r^2/h^2)/(r^2+eta^2)
    angular = sp.simplify(ang / (rr**5 * sp.exp(-rr**2 / h**2)))
    if angular.has(rr):
        raise ArithmeticError("unexpected radial dependence in the shear stress")
    uu = sp.Symbol("u", positive=True)
    J = sp.integrate(uu**2 / (uu + e2) * sp.exp(-uu / h**2) / 2, (uu, 0, sp.oo), conds="none")
    # sigma_xy / (rho S) = alpha c h * angular * J
    return sp.simplify(alpha * c * h * angular * J)


# ----------------------------------------------------------------------------- numbers
@functools.cache
def _pair_coefficient_function(model):
    """Lambdified per-pair coefficients of (qdot_i, qdot_j, sdot_i, sdot_j) in F_r and F_phi."""
    Fr, Ft = pair_force(model)
    eta2 = sp.Symbol("eta2", nonnegative=True)
    coeffs = []
    for F in (Fr, Ft):
        for var in (qdi, qdj, sdi, sdj):
            coeffs.append(sp.diff(F, var).subs(eta, sp.sqrt(eta2)))
    return numeric((zeta, h, eta2, g), coeffs)


def pair_coefficients(zeta_values, h_value, g_value, eta2=0.0, model="full"):
    """Per-pair linear force coefficients, from the symbolic :func:`pair_force`.

    Parameters
    ----------
    zeta_values : array (...)
        ``Theta_j - Theta_i`` of each pair, radians.
    h_value, g_value, eta2 : arrays broadcasting with ``zeta_values``
        Smoothing length, viscous coefficient and softening ``eta**2`` (ring units).
    model : {"full", "paper"}

    Returns
    -------
    ndarray (2, 4, ...)
        ``[component (radial, tangential), variable (qdot_i, qdot_j, sdot_i, sdot_j), ...]``;
        0 for pairs whose kernel factor underflows (``r^2/h^2 > 700``), a ValueError
        where the force overflows.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.linear import pair_coefficients
    >>> coef = pair_coefficients(np.array([0.1, 0.2]), 0.1, 1e-3)
    >>> coef.shape                     # (component, variable, pair)
    (2, 4, 2)
    """
    return _finite_coefficients(zeta_values, h_value, g_value, eta2, model)


def _pair_coefficients_raw(zeta_values, h_value, g_value, eta2, model):
    """:func:`pair_coefficients` as lambdified, with the float products ``0 * inf`` left in."""
    check_model(model)
    f = _pair_coefficient_function(model)
    zv = _v.as_finite(zeta_values, "zeta_values")
    if np.any(np.mod(zv, 2 * np.pi) == 0):
        raise ValueError("zeta_values must not be a multiple of 2 pi (a particle is not its own pair)")
    with np.errstate(under="ignore"):
        chord2 = (2 * np.sin(zv / 2)) ** 2
    if np.any(chord2 < np.finfo(float).tiny):
        raise ValueError(f"zeta_values must be farther than ~1e-154 from a multiple of 2 pi (the "
                         f"squared chord 4 sin^2(zeta/2) underflows, 0/0 in the force), got "
                         f"{zv.ravel()[np.argmin(chord2.ravel())]!r}")
    args = (zv, _v.as_positive(h_value, "h_value"), _v.as_finite(g_value, "g_value"),
            _v.as_nonnegative(eta2, "eta2"))
    try:
        z, hh, gg, ee = np.broadcast_arrays(*args)
    except ValueError as exc:
        raise ValueError(f"zeta_values, h_value, g_value and eta2 must broadcast together, got "
                         f"shapes {[a.shape for a in args]}") from exc
    vals = [np.broadcast_to(np.asarray(c, dtype=float), z.shape) for c in f(z, hh, ee, gg)]
    return np.stack(vals).reshape((2, 4) + z.shape)


#: r^2/h^2 beyond which the kernel factor exp(-r^2/h^2) < e^-700 makes a pair
#: coefficient (kernel times powers of 1/h, r and eta of at most a few orders)
#: negligible: NaN or inf there is the float product 0 * inf of an exact ~0
_KERNEL_CUTOFF = 700.0


def _finite_coefficients(zeta_values, h_value, g_value, eta2, model):
    """:func:`pair_coefficients` with the underflowed kernel terms set to their value, 0.

    For ``h`` far below the particle spacing (say 1e-300) the lambdified
    coefficients evaluate ``exp(-r^2/h^2) * h^-p`` as ``0 * inf``; the exact value
    is below 1e-300.  Any other non-finite coefficient (``g`` so large that the
    force overflows) is refused.
    """
    with np.errstate(all="ignore"):
        C = _pair_coefficients_raw(zeta_values, h_value, g_value, eta2, model)
        z, hh = np.broadcast_arrays(np.asarray(zeta_values, dtype=float), np.asarray(h_value, dtype=float))
        x = (2 * np.sin(z / 2) / hh) ** 2                   # r^2 / h^2 on the chord
    bad = ~np.isfinite(C)
    if np.any(bad):
        far = np.broadcast_to(x > _KERNEL_CUTOFF, C.shape)
        if np.any(bad & ~far):
            raise ValueError(f"the linearised pair force overflows the float range for "
                             f"h={np.asarray(h_value).ravel()[:3]}, g={np.asarray(g_value).ravel()[:3]}: "
                             f"g (or 1/h) is too large")
        C = np.where(bad, 0.0, C)
    return C


def _ring_args(n, h_value, g_value, eta2):
    n = _v.ring_particles(n)
    hv = _v.as_positive(h_value, "h")
    gv = _v.as_nonnegative(g_value, "g")
    ev = _v.as_nonnegative(eta2, "eta2")
    return n, hv, gv, ev


def mode_matrix(k, n, h, g, eta2=0.0, model="full"):
    """Mode matrix of the linearised viscous ring, from (5), (6) and the pair force.

    For ``q_i = A exp(i k Theta_i)``, ``sigma_i = B exp(i k Theta_i)`` on a ring
    of ``n`` equally spaced particles (``Theta_i = 2 pi i / n``),

    .. math:: \\frac{d}{d\\tau}(A, B, \\dot A, \\dot B)^T = M (A, B, \\dot A, \\dot B)^T,

    with rows ``dA = Adot``, ``dB = Bdot``, ``dAdot = 3A + 2 Bdot + F_r``,
    ``dBdot = -2 Adot + F_phi`` (equations (5), (6)); the force sums run over
    the ``n - 1`` other particles.  Eigenvalues are ``lambda = i omega``.
    For ``model="paper"`` and ``eta2 = 0`` this is (13), (14) with the sums
    Phi and Psi of the paper (finite ring).

    Parameters
    ----------
    k : int or int array (...)
        Wave number(s).
    n : int
        Number of particles (>= 3: at n = 2 the sums Phi, Psi vanish).
    h : float or array broadcasting with k
        Smoothing length in ring units (> 0).
    g : float or array broadcasting with k
        ``2 alpha c h / epsilon`` in ring units (>= 0).
    eta2 : float or array
        ``eta**2`` in ring units (>= 0); default 0.
    model : {"full", "paper"}

    Returns
    -------
    ndarray, complex, shape (..., 4, 4)

    Examples
    --------
    The fastest mode of the paper's ring: ``Re lambda`` is its growth rate per tau:

    >>> import numpy as np
    >>> from ringtheory.linear import mode_matrix, representative_ring
    >>> ring = representative_ring()
    >>> M = mode_matrix(100, ring["n"], ring["h"], ring["g"])
    >>> M.shape, round(float(np.max(np.linalg.eigvals(M).real)), 4)
    ((4, 4), 0.3819)
    """
    check_model(model)
    kk = _v.as_integer(k, "k")
    n, hv, gv, ev = _ring_args(n, h, g, eta2)
    try:
        kk, hv, gv, ev = np.broadcast_arrays(kk, hv, gv, ev)
    except ValueError as exc:
        raise ValueError(f"k, h, g and eta2 must broadcast together, got shapes {kk.shape}, "
                         f"{hv.shape}, {gv.shape}, {ev.shape}") from exc
    m = np.arange(1, n)
    z = 2 * np.pi * m / n                                     # zeta_j for j = i + m
    C = _finite_coefficients(z, hv[..., None], gv[..., None], ev[..., None], model)
    phase = np.exp(1j * kk[..., None] * z)
    # sum_j [c_i + c_j exp(i k zeta)] for q (variables 0, 1) and sigma (2, 3)
    Frq = (C[0, 0] + C[0, 1] * phase).sum(-1)
    Frs = (C[0, 2] + C[0, 3] * phase).sum(-1)
    Ftq = (C[1, 0] + C[1, 1] * phase).sum(-1)
    Fts = (C[1, 2] + C[1, 3] * phase).sum(-1)
    M = np.zeros(kk.shape + (4, 4), dtype=complex)
    M[..., 0, 2] = 1.0
    M[..., 1, 3] = 1.0
    M[..., 2, 0] = 3.0
    M[..., 2, 2] = Frq
    M[..., 2, 3] = 2.0 + Frs
    M[..., 3, 2] = -2.0 + Ftq
    M[..., 3, 3] = Fts
    if not np.all(np.isfinite(M)):
        raise ValueError("the mode matrix overflows the float range: g (or 1/h) is too large")
    return M


def ring_linear_operator(n, h, g, eta2=0.0, model="full"):
    """Real linear operator of the viscous ring on ``[q, sigma, dq, dsigma]`` (each length n).

    ``d/dtau x = L x`` with (5), (6) for every particle and the pair force of
    :func:`pair_force` summed over all other particles (``Theta_i = 2 pi i/n``).

    Parameters
    ----------
    n : int
        Number of particles (>= 3: at n = 2 the sums Phi, Psi vanish).
    h, g, eta2 : float
        Smoothing length, ``2 alpha c h / epsilon`` and ``eta**2``, ring units.
    model : {"full", "paper"}

    Returns
    -------
    ndarray, float, shape (4n, 4n)

    Examples
    --------
    Its spectrum is the union of the mode matrices' (a 20-particle ring):

    >>> import numpy as np
    >>> from ringtheory.linear import mode_matrix, ring_linear_operator
    >>> L = ring_linear_operator(20, 0.3, 1e-3)
    >>> L.shape
    (80, 80)
    >>> top = np.max(np.linalg.eigvals(L).real)
    >>> bool(np.isclose(top, np.max(np.linalg.eigvals(mode_matrix(np.arange(11), 20, 0.3, 1e-3)).real)))
    True
    """
    check_model(model)
    n, hv, gv, ev = _ring_args(n, h, g, eta2)
    for name, x in (("h", hv), ("g", gv), ("eta2", ev)):
        if x.ndim != 0:
            raise ValueError(f"{name} must be a scalar, got shape {x.shape}")
    idx = np.arange(n)
    I, J = np.meshgrid(idx, idx, indexing="ij")
    off = I != J
    z = 2 * np.pi * (J - I) / n
    C = _finite_coefficients(z[off], float(hv), float(gv), float(ev), model)  # (2, 4, npairs)
    ii, jj = I[off], J[off]
    L = np.zeros((4 * n, 4 * n))
    L[idx, 2 * n + idx] = 1.0
    L[n + idx, 3 * n + idx] = 1.0
    rq, rs = 2 * n + idx, 3 * n + idx
    L[rq, idx] = 3.0
    L[rq, 3 * n + idx] += 2.0
    L[rs, 2 * n + idx] += -2.0
    for comp, rows0 in ((0, 2 * n), (1, 3 * n)):
        for var, (cols0, which) in enumerate(((2 * n, "i"), (2 * n, "j"), (3 * n, "i"), (3 * n, "j"))):
            cols = cols0 + (ii if which == "i" else jj)
            np.add.at(L, (rows0 + ii, cols), C[comp, var])
    if not np.all(np.isfinite(L)):
        raise ValueError("the linear operator overflows the float range: g (or 1/h) is too large")
    return L


# ----------------------------------------------------------------------------- module closed forms
_CLOSED_FORMS = {
    "cubic": lambda: dispersion_cubic("paper"),
    "cubic_full": lambda: dispersion_cubic("full"),
    "first_order_roots": lambda: [perturbative_gammas(1)[w0][0] + w0 for w0 in (0, 1, -1)],
}


def __getattr__(name):
    if name in _CLOSED_FORMS:
        value = _CLOSED_FORMS[name]()
        globals()[name] = value
        return value
    raise AttributeError(f"module 'ringtheory.linear' has no attribute {name!r}")


# ----------------------------------------------------------------------------- illustration
def representative_ring(n=None, alpha_value=None, c_code=None, radius=None, h_over_spacing=0.79,
                        gm=1.0):
    """Parameters of a ring like the paper's (section 3), in ring units, for illustrations.

    Defaults are the paper's ring (:data:`ringtheory.paper_setup.RING`); ``epsilon``
    is :func:`ringtheory.lattice.ring_epsilon` (the SPH density of the ring divided
    by ``m/h^2``, self term included), and ``h`` is chosen relative to the spacing
    so that epsilon is close to the paper's 4/9.  ``c_code`` is in code units with
    G M = ``gm`` (default 1): its ring-unit value is ``c_code sqrt(radius / gm)``, so
    g scales as ``gm^-1/2``.

    Returns
    -------
    dict with ``n, h, epsilon, g`` (ring units).

    Examples
    --------
    >>> from ringtheory.linear import representative_ring
    >>> ring = representative_ring()
    >>> ring["n"], round(ring["h"], 5), round(ring["epsilon"], 4), round(float(ring["g"]), 6)
    (200, 0.02482, 0.4476, 0.000368)
    """
    from ringtheory.lattice import ring_epsilon
    from ringtheory.paper_setup import RING

    n = RING.n if n is None else n
    alpha_value = RING.alpha if alpha_value is None else alpha_value
    c_code = RING.c if c_code is None else c_code
    radius = RING.radius if radius is None else radius
    gm = _v.positive_scalar(gm, "gm")
    h_ring = h_over_spacing * 2 * np.pi / n
    epsilon = ring_epsilon(n, h_ring)
    c_ring = c_code * np.sqrt(radius / gm)            # c / sqrt(GM/a)
    g_ring = 2 * alpha_value * c_ring * h_ring / epsilon
    return {"n": n, "h": h_ring, "epsilon": epsilon, "g": g_ring}
