"""Section 2: the linearised ring -- (5)-(8), the force (11)-(12), (13)-(18), nu = alpha h c / 8.

The derivations are :mod:`ringtheory.linear`'s (SymPy) and
:mod:`ringtheory.dispersion`'s (the exact roots of (15)); each row sets one
beside the printed form.  The numbers of the illustrations come from
:func:`ringtheory.linear.representative_ring` (the paper's ring, section 3).
"""
from __future__ import annotations

import functools

import numpy as np

from ringtheory.checks.rules import Close, Equal, Holds, Mutation, Row, SymbolicEqual

__all__ = ["ROWS"]


def _L():
    from ringtheory import linear

    return linear


# --------------------------------------------------------------------------- (5)-(8)
def _eom(i):
    return Row(
        f"eq{5 + i}", ("radial", "tangential")[i] + " equation of motion, linearised",
        derived=lambda: _L().equations_of_motion()[i],
        printed=lambda: _L().printed_equations_of_motion()[i],
        rule=SymbolicEqual(),
        describe=lambda d, p: (f"{p} = a^2/GM F_{'r' if i == 0 else 'phi'}",
                               f"{d} = a^2/GM F_{'r' if i == 0 else 'phi'}",
                               ("from (3) with r = a(1+q), phi = Omega t + Theta + sigma, "
                                "t = tau sqrt(a^3/GM)") if i == 0 else "from (4), same substitution"),
    )


EQ5, EQ6 = _eom(0), _eom(1)

EQ7_8 = Row("eq7_8_roots", "inviscid frequencies",
            derived=lambda: dict(_L().inviscid_roots()), printed=lambda: {0: 2, 1: 1, -1: 1},
            rule=Equal(),
            describe=lambda d, p: ("omega = 0 (double), +1, -1",
                                   f"roots with multiplicity {dict(sorted(d.items()))}",
                                   "roots of det of (7), (8) with (9), (10), by SymPy"))

GRADW = Row("gradW", "gradient of the 2D Gaussian kernel",
            derived=lambda: tuple(_L().kernel_gradient()[0]),
            printed=lambda: tuple(_L().kernel_gradient()[1]),
            rule=SymbolicEqual(),
            describe=lambda d, p: ("grad_i W_ij = -2 r_ij W_ij / h^2", f"{list(d)}",
                                   "SymPy gradient of ringtheory.model.kernel_expression"))


# --------------------------------------------------------------------------- (11)-(14)
def _force(eid, i, name):
    def text(d, p):
        import sympy as sp

        from ringtheory.checks.rules import symbolic_equal

        vt = _L().viscous_force_terms()
        extra_ok = symbolic_equal(vt["full_extra"][i], vt["full_extra_stated"][i])
        return (f"sum_j {p}", f"sum_j {sp.simplify(d)}",
                "derived from F_i = sum_j (m_j/rho_j) alpha c h [s/(r^2+eta^2)] grad_i W with rho = "
                "epsilon m/h^2, g = 2 alpha c h/epsilon, eta = 0 and the reduced s. The full (A4) "
                f"adds sum_j {vt['full_extra_stated'][i]} (verified: {extra_ok})")

    return Row(eid, f"scaled {name} viscous force (pair term)",
               derived=lambda: _L().viscous_force_terms()["derived"][i],
               printed=lambda: _L().viscous_force_terms()["printed"][i],
               rule=SymbolicEqual(), describe=text)


EQ11, EQ12 = _force("eq11", 0, "radial"), _force("eq12", 1, "tangential")

EQ13 = Row("eq13", "radial mode equation",
           derived=lambda: _L().mode_equations("paper")[0],
           printed=lambda: _L().printed_mode_equations()[0], rule=SymbolicEqual(),
           describe=lambda d, p: (f"{p} = 0", f"{d} = 0",
                                  "odd parts of the pair sums vanish (they are odd under zeta -> "
                                  "-zeta); the even part is exactly g omega B Psi. Full (A4): "
                                  f"{_L().mode_equations('full')[0]} = 0"))
EQ14 = Row("eq14", "tangential mode equation",
           derived=lambda: _L().mode_equations("paper")[1],
           printed=lambda: _L().printed_mode_equations()[1], rule=SymbolicEqual(),
           describe=lambda d, p: (f"{p} = 0", f"{d} = 0",
                                  "the even part is -i g omega B Phi. Full (A4): "
                                  f"{_L().mode_equations('full')[1]} = 0"))


# --------------------------------------------------------------------------- (15)
def _eq15_text(d, p):
    import sympy as sp

    quartic = _L().dispersion_quartic("paper")
    return (f"{p} = 0", f"{d} = 0",
            f"quartic = {sp.factor(quartic.as_expr())}: omega = 0 is a root; the cubic is the "
            "rest, made monic")


EQ15 = Row("eq15", "dispersion relation", derived=lambda: _L().dispersion_cubic("paper"),
           printed=lambda: _L().printed_cubic(), rule=SymbolicEqual(), describe=_eq15_text)

EQ15_FULL = Row(
    "eq15_full", "dispersion relation of the full linearisation",
    derived=lambda: _L().dispersion_cubic("full"), printed=lambda: _L().printed_cubic(),
    rule=SymbolicEqual(),
    describe=lambda d, p: (f"{p} = 0", f"{d} = 0",
                           "keeping the first term of (A4) adds Phi_q = 1/2 sum (1+cos k zeta)"
                           "(1-cos zeta) W, doubles the Psi coefficient (2 -> 4, the tangential "
                           "force on qdot) and adds O(g^2) terms; omega = 0 is still a root of "
                           "the quartic"))


# --------------------------------------------------------------------------- (16)-(18)
def _root(eid, w0):
    def text(d, p):
        gam2 = _L().perturbative_gammas(2)
        full = _L().perturbative_gammas(2, "full")
        return (f"gamma = {p}", f"gamma = {d}  + ({gam2[w0][1]}) at second order",
                f"full linearisation: gamma = {full[w0][0]} + ({full[w0][1]})")

    return Row(eid, f"first-order root near omega = {w0}",
               derived=lambda: _L().perturbative_gammas(1)[w0][0],
               printed=lambda: _L().printed_gammas()[w0], rule=SymbolicEqual(), describe=text)


EQ16, EQ17, EQ18 = _root("eq16", 1), _root("eq17", -1), _root("eq18", 0)


def _stability_printed():
    L = _L()
    return (3 * L.g * L.Phi, -L.g * (2 * L.Phi - L.Psi), -L.g * (2 * L.Phi + L.Psi))


def _stability_text(d, p):
    import sympy as sp

    f = _L().stability_conditions("full")
    return ("stable iff 2 Phi - Psi >= 0 (omega ~ 1), 2 Phi + Psi >= 0 (omega ~ -1); "
            "omega ~ 0 grows as exp(3 g Phi t)",
            f"growth rates {d[0]}, {d[1]}, {d[2]}",
            f"full linearisation: growth rates {f[0]}, {sp.factor(f[1])}, {sp.factor(f[-1])}: "
            "the omega ~ +-1 conditions become 2 Phi + Phi_q/2 -+ 2 Psi >= 0 (whether they hold "
            "for all k is a lattice-sum question)")


STABILITY = Row("stability", "growth rates -Im(omega) of the three branches (first order)",
                derived=lambda: tuple(_L().stability_conditions()[w0] for w0 in (0, 1, -1)),
                printed=_stability_printed, rule=SymbolicEqual(), describe=_stability_text)


# --------------------------------------------------------------------------- the dropped (A4) term
@functools.cache
def _ring():
    return _L().representative_ring()


@functools.cache
def _k0():
    L = _L()
    ring = _ring()
    n, h, g = ring["n"], ring["h"], ring["g"]
    zz = 2 * np.pi * np.arange(1, n) / n
    W = np.asarray(_kernel(2 * (1 - np.cos(zz)), h))
    return {"full": float(L.mode_matrix(0, n, h, g, 0.0, "full")[2, 2].real),
            "paper": float(L.mode_matrix(0, n, h, g, 0.0, "paper")[2, 2].real),
            "Phi_q0": float(np.sum((1 - np.cos(zz)) * W)), **ring}


def _kernel(r2, h):
    from ringtheory.model import kernel

    return kernel(r2, h)


def _k0_text(d, p):
    k0 = _k0()
    return ("if k = 0 both Psi = 0 and Phi = 0, thus F_r = 0 and F_phi = 0 "
            f"(dF_r/dqdot = {p})",
            f"paper model: dF_r/dqdot = {k0['paper']:.3g}; full: dF_r/dqdot = {d:.6g} = "
            f"-g Phi_q(0) = {-k0['g'] * k0['Phi_q0']:.6g}",
            "true for the reduced s only. With (A4) in full a uniform radial expansion "
            "(qdot_i = qdot_j) has s = 2 qdot (1 - cos zeta) != 0 and feels F_r = -g Phi_q qdot, "
            f"Phi_q(k=0) = sum (1 - cos zeta) W (representative ring n={k0['n']}, h={k0['h']:.4g}, "
            f"g={k0['g']:.3g}, epsilon={k0['epsilon']:.3f})")


K0 = Row("k0_force", "the force on a k = 0 perturbation",
         derived=lambda: _k0()["full"], printed=lambda: 0.0,
         # the paper model's k = 0 sum is 0 up to the round-off of ~200 terms of O(1)
         rule=Close(atol=1e-12, why="round-off of a 200-term sum"),
         describe=_k0_text, data=lambda d, p: dict(_k0()))


def _max_growth(model):
    ring = _ring()
    n = ring["n"]
    ks = np.arange(n // 2 + 1)
    lam = np.linalg.eigvals(_L().mode_matrix(ks, n, ring["h"], ring["g"], 0.0, model))
    return lam.real.max(axis=-1)          # growth rate per unit tau, per k


def _dropped_text(d, p):
    rel = float(np.max(np.abs(d - p)) / np.max(np.abs(p)))
    return ("(11)-(12) with s ~ (sigmadot_j - sigmadot_i) sin(zeta): growth rates per k "
            f"(max {p.max():.6g} per tau at k = {int(np.argmax(p))})",
            f"full linearisation: max growth rate {d.max():.6g} per tau at k = "
            f"{int(np.argmax(d))}; max difference over k relative to the largest rate {rel:.2g}",
            "eigenvalues of the mode matrix for the representative ring; the first-order growth "
            "3 g Phi is the same in both models, the difference is O(g^2) for small g")


DROPPED_GROWTH = Row(
    "dropped_term_growth", "effect of the dropped (A4) term on the growth rates",
    derived=lambda: _max_growth("full"), printed=lambda: _max_growth("paper"),
    # 1 %: the accuracy to which the SPH growth measurements test the theory
    rule=Close(rtol=1e-2, why="the 1 % to which SPH growth rates are compared with (15)"),
    describe=_dropped_text,
    data=lambda d, p: {"relative_difference": float(np.max(np.abs(d - p)) / np.max(np.abs(p)))},
)


@functools.cache
def _damping():
    ring = _ring()
    n = ring["n"]
    ks = np.arange(1, n // 2 + 1)
    damp = {}
    for model in ("paper", "full"):
        lam = np.linalg.eigvals(_L().mode_matrix(ks, n, ring["h"], ring["g"], 0.0, model))
        near_plus1 = np.abs(lam.imag - 1) < 0.5      # the omega ~ 1 + gamma branch (lambda = i omega)
        damp[model] = np.nanmax(np.where(near_plus1, -lam.real, np.nan), axis=-1)
    return ks, damp["full"] / damp["paper"]


def _epicyclic_text(d, p):
    ks, ratio = _damping()
    return ("gamma = i g (2 Phi - Psi)   (16)",
            f"full: gamma = {d}; representative ring: full/paper damping rate {ratio[0]:.4f} at "
            f"k = 1, {ratio[9]:.4f} at k = 10, {ratio[-1]:.6f} at k = {ks[-1]}",
            "the dropped (A4) term changes the first-order damping of the epicyclic branches from "
            "2 Phi -+ Psi to 2 Phi + Phi_q/2 -+ 2 Psi; for long waves (k << 1/h) the two differ by "
            "a factor ~2 (eigenvalues of the mode matrix). The unstable branch (18) is unaffected "
            "at first order")


EPICYCLIC = Row("epicyclic_damping",
                "damping of the omega ~ 1 + gamma branch, paper vs full force",
                derived=lambda: _L().perturbative_gammas(2, "full")[1][0],
                printed=lambda: _L().printed_gammas()[1], rule=SymbolicEqual(),
                describe=_epicyclic_text,
                data=lambda d, p: {"ratio_k1": float(_damping()[1][0]),
                                   "ratio_kmax": float(_damping()[1][-1])})


# --------------------------------------------------------------------------- nu = alpha h c / 8
def _nu_printed():
    sy = _L().continuum_viscosity(True)["symbols"]
    nu = sy["alpha"] * sy["h"] * sy["c"] / 8
    return (nu, nu)


def _nu_text(d, p):
    import sympy as sp

    from ringtheory.model import ETA2_OVER_H2

    L = _L()
    visc = L.continuum_viscosity(True)
    sy = visc["symbols"]
    factor = float(sp.N((visc["nu"] / _nu_printed()[0]).subs(L.eta, sp.sqrt(ETA2_OVER_H2)
                                                                * sy["h"])))
    two_routes = sp.simplify(L.shear_stress_viscosity(True) - visc["nu"]) == 0
    return ("nu = alpha h c / 8",
            f"nu = {d[0]} (eta = 0, quadratic field), {d[1]} (eta = 0, shear flux); nu(eta) = "
            f"{visc['nu']}",
            "sum_j m_j/rho_j -> integral d^2r' over a uniform medium (rho the true density); two "
            "routes: the momentum flux of a linear shear flow, sigma_xy = rho nu S, and the force "
            "of a quadratic velocity field matched to nu lap v + zeta_b grad div v (2D); with eta "
            f"they agree exactly too ({two_routes}). Bulk kinematic viscosity zeta_b = "
            f"{visc['zeta_bulk_eta0']} = 2 nu (2D, traceless-shear convention). With eta^2 = "
            f"{ETA2_OVER_H2:g} h^2: nu = {factor:.4f} alpha h c/8")


def _nu_data(d, p):
    import sympy as sp

    from ringtheory.model import ETA2_OVER_H2

    L = _L()
    visc = L.continuum_viscosity(True)
    return {"eta_factor_0.01": float(sp.N((visc["nu"] / _nu_printed()[0]).subs(
        L.eta, sp.sqrt(ETA2_OVER_H2) * visc["symbols"]["h"])))}


NU = Row("nu_alpha_h_c_over_8", "continuum shear viscosity of the SPH viscous term",
         derived=lambda: (_L().continuum_viscosity(True)["nu_eta0"],
                          _L().shear_stress_viscosity(False)),
         printed=_nu_printed, rule=SymbolicEqual(), describe=_nu_text, data=_nu_data)


# --------------------------------------------------------------------------- (18) beyond first order
@functools.cache
def _exact_grid():
    from ringtheory.dispersion import dispersion_roots

    xg = np.geomspace(1e-4, 1e2, 40)
    yg = np.concatenate([-np.geomspace(1e2, 1e-5, 30), [0.0], np.geomspace(1e-5, 1e2, 30)])
    XX, YY = np.meshgrid(xg, yg)
    rts = dispersion_roots(1.0, XX, YY)
    ratio0 = -rts[..., 0].imag / (3 * XX)
    return {"points": int(XX.size), "min_growing": int(np.sum(-rts.imag > 0, axis=-1).min()),
            "ratio_min": float(ratio0.min()), "ratio_max": float(ratio0.max())}


def _eq18_exact_text(d, p):
    import sympy as sp

    L = _L()
    zs = sp.Symbol("z", real=True)
    p_psi0 = sp.expand(sp.I * L.dispersion_cubic("paper").subs({L.omega: -sp.I * zs, L.Psi: 0}))
    at0, at3 = sp.expand(p_psi0.subs(zs, 0)), sp.factor(p_psi0.subs(zs, 3 * L.g * L.Phi))
    return (p,
            f"on a {d['points']}-point grid of g Phi in [1e-4, 100], g Psi in [-100, 100]: at least "
            f"{d['min_growing']} growing root everywhere; growth of the gamma branch / (3 g Phi) in "
            f"[{d['ratio_min']:.3g}, {d['ratio_max']:.8f}]",
            "the instability does not depend on the first-order approximation, and 3 g Phi is an "
            f"upper bound of the exact growth rate on the grid. Proof for Psi = 0: with omega = "
            f"-i z, i x (15) = {p_psi0}, which is {at0} at z = 0 and {at3} at z = 3 g Phi: opposite "
            "signs for g Phi > 0, so a real growth rate 0 < z < 3 g Phi exists")


EQ18_EXACT = Row(
    "eq18_exact", "the omega ~ gamma branch from the exact roots of (15)",
    derived=_exact_grid,
    printed=lambda: "exp{3 g Phi t}: unstable for all values of k (from the first-order root)",
    rule=Holds(lambda d, p: d["min_growing"] >= 1 and d["ratio_min"] > 0,
               "every grid point has a growing root and the gamma branch grows everywhere"),
    describe=_eq18_exact_text, data=lambda d, p: dict(d),
    # one grid point without a growing root: "unstable for all values of k" would be wrong
    mutations=(Mutation("a grid point without a growing root",
                        lambda d, p: ({**d, "min_growing": 0}, p)),),
)


@functools.cache
def _validity():
    from ringtheory.dispersion import error_crossing, first_order_error

    x = 1e-3
    err = float(first_order_error(x, x)[0])
    return {"x1": error_crossing(1.0, 0.01, 0), "x10": error_crossing(1.0, 0.1, 0),
            "err_small": err, "second_order_estimate": 2 * x, "x_small": x}


EQ18_VALIDITY = Row(
    "eq18_validity", "where the first-order growth root (18) fails",
    derived=_validity, printed=lambda: "|gamma| << 1",
    # the second-order root gives a relative error 2 g |Psi| (1 + O(g)): at g Phi = g Psi = 1e-3
    # the O(g) correction is ~1e-3, so 1 % tests the leading term
    rule=Holds(lambda d, p: abs(d["err_small"] / d["second_order_estimate"] - 1) <= 0.01,
               "the relative error of (18) at g Phi = g Psi = 1e-3 equals the second-order "
               "estimate 2 g |Psi| to 1 % (the error vanishes with gamma)"),
    describe=lambda d, p: (p,
                           f"along Psi = Phi: relative error of gamma {d['err_small']:.4g} at g Phi "
                           f"= {d['x_small']:g} (second-order estimate {d['second_order_estimate']:g}); "
                           f"passes 1% at g Phi = {d['x1']:.3g}, 10% at g Phi = {d['x10']:.3g}",
                           "the second-order root gives gamma = -3 i g Phi (1 + 2 i g Psi): the "
                           "relative error is ~ 2 g |Psi| for small g; map: "
                           "derivations/root_accuracy.py"),
    data=lambda d, p: dict(d),
    # the error of (18) at small g 1.5 times the estimate: not vanishing as the estimate says
    mutations=(Mutation("the error of (18) 1.5 times the second-order estimate",
                        lambda d, p: ({**d, "err_small": 1.5 * d["second_order_estimate"]}, p)),),
)

#: the checks of section 2 (equations of motion to the roots), in the paper's order
ROWS = (EQ5, EQ6, EQ7_8, GRADW, EQ11, EQ12, EQ13, EQ14, EQ15, EQ15_FULL, EQ16, EQ17, EQ18,
        STABILITY, K0, DROPPED_GROWTH, EPICYCLIC, NU, EQ18_EXACT, EQ18_VALIDITY)
