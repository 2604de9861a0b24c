"""Section 2, the lattice sums: Phi and Psi, (19), (20), the stability conditions, epsilon, tau_nu.

The sums and their limits are :mod:`ringtheory.lattice`'s, the exact spectrum
:mod:`ringtheory.spectrum`'s; the paper's ring is
:data:`ringtheory.paper_setup.RING`.  Each row sets one result beside the
printed form.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ringtheory.checks.rules import Close, Holds, Mutation, Row, SymbolicEqual
from ringtheory.model import ETA2_OVER_H2
from ringtheory.paper_setup import RING

__all__ = ["ROWS"]


def _lat():
    from ringtheory import lattice

    return lattice


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(np.asarray(b))))


# --------------------------------------------------------------------------- the sums after (14)
_N_SMALL, _H_SMALL = 40, 1.3 * 2 * np.pi / 40


@functools.cache
def _sums_two_ways():
    """Phi, Psi from the printed sums and from the SymPy-linearised SPH pair force (mode matrix)."""
    from ringtheory.linear import mode_matrix

    k = np.arange(0, _N_SMALL)
    phi, psi = _lat().lattice_sums(k, _N_SMALL, _H_SMALL)
    g = 1.0   # the mode matrix is linear in g
    M = mode_matrix(k, _N_SMALL, _H_SMALL, g, 0.0, "paper")
    # (14): dBdot/dtau = -2 Adot - g Phi Bdot;  (13): dAdot/dtau = 3 A + 2 Bdot - i g Psi Bdot
    phi_force = -M[:, 3, 3].real / g
    psi_force = (1j * (M[:, 2, 3] - 2.0)).real / g
    return {"printed": np.concatenate([phi, psi]), "force": np.concatenate([phi_force, psi_force])}


PHI_PSI = Row(
    "Phi_Psi", "lattice sums after (14) from the SPH viscous force (11)-(12)",
    derived=lambda: _sums_two_ways()["force"], printed=lambda: _sums_two_ways()["printed"],
    # two evaluations of the same 39-term sums in double precision
    rule=Close(rtol=1e-10, why="round-off of 39-term sums"),
    describe=lambda d, p: (
        "Psi = 1/2 sum_j sin(k z) sin z W_ij, Phi = 1/2 sum_j (1-cos k z)(1+cos z) W_ij",
        f"the linearised SPH pair force (ringtheory.linear.pair_force, SymPy) summed over a ring "
        f"(n={_N_SMALL}, h=1.3 dTheta, all k) gives the same sums to {_rel(d, p):.1e}",
        "v_ij.r_ij = (sigma'_j - sigma'_i) sin z holds exactly (not only to first order) for "
        "tangential velocity perturbations on the unperturbed ring, so (11)-(12) are the SPH "
        "force with the A4 first term dropped. The paper's Phi(k=0)=Psi(k=0)=0 also holds."),
)


@functools.cache
def _bessel_two_ways():
    k = np.arange(0, _N_SMALL)
    phi, psi = _lat().lattice_sums(k, _N_SMALL, _H_SMALL)
    pb, qb = _lat().lattice_sums_bessel(k, _N_SMALL, _H_SMALL)
    return {"direct": np.concatenate([phi, psi]), "bessel": np.concatenate([pb, qb])}


def _bessel_text(d, p):
    forms = _lat().bessel_sums_symbolic()
    return ("(not in the paper; compared with the direct sums)",
            f"Phi = {forms['Phi']}, Psi = {forms['Psi']}, It(m) = sum_p exp(-x) I_(m+pn)(x), "
            f"x = 2/h^2; agrees with the direct sums to {_rel(d, p):.1e}",
            "From exp(x cos z) = sum_l I_l(x) exp(i l z) and the discrete orthogonality of "
            "exp(i m z_j); the p=0 term is the continuum limit n -> infinity.")


PHI_PSI_BESSEL = Row(
    "Phi_Psi_bessel", "exact closed form of the sums in modified Bessel functions",
    derived=lambda: _bessel_two_ways()["bessel"], printed=lambda: _bessel_two_ways()["direct"],
    # scaled Bessel functions (scipy ive) against direct sums: both accurate to ~1e-14
    rule=Close(rtol=1e-10, why="double-precision Bessel functions and sums"),
    describe=_bessel_text,
)


# --------------------------------------------------------------------------- continuum limits
@functools.cache
def _continuum():
    L = _lat()
    n, h = RING.n, 0.79 * RING.dtheta
    k = np.arange(1, n // 2 + 1)
    ph, _ = L.lattice_sums(k, n, h)
    err_19 = np.abs(L.phi_long_wavelength(k, n, h) / ph - 1)
    return {"continuum": float(np.max(np.abs(L.lattice_sums_bessel(k, n, h, aliases=False)[0]
                                             / ph - 1))),
            "local": float(np.max(np.abs(L.lattice_sums_local(k, n, h)[0] / ph - 1))),
            "line": float(np.max(np.abs(L.lattice_sums_line(k, n, h)[0] / ph - 1))),
            "k_19_10pct": int(k[np.argmax(err_19 > 0.1)]) if np.any(err_19 > 0.1) else None,
            "h": h, "kmax": int(k[-1])}


def _continuum_text(d, p):
    k10 = d["k_19_10pct"]
    where = ("never" if k10 is None else f"from k = {k10} (hk = {k10 * d['h']:.2f}) on")
    return (p,
            f"n=200, h=0.79 dTheta, k=1..{d['kmax']}: largest relative error of Phi from the ring "
            f"continuum (Bessel p=0) {d['continuum']:.2f}, the local continuum {d['local']:.2f}, "
            f"the infinite straight lattice (aliases kept) {d['line']:.1e}; derived (19) is off by "
            f">10% {where}",
            "The infinite-sum step (straight discrete lattice) is excellent (curvature O(h^2)); the "
            "integral step fails at short wavelengths unless h/dTheta >~ 2 (aliasing error "
            "~exp(-(pi h/dTheta)^2/4)), and the paper's ring (epsilon = 4/9 means h = 0.78 dTheta) "
            "is not in that regime. The fastest-growing modes are exactly those short waves.")


CONTINUUM = Row(
    "continuum_limits", "where the continuum approximations of the sums hold",
    derived=_continuum,
    printed=lambda: ("only nearby particles contribute; sum replaced by an infinite sum, then by "
                     "an integral"),
    rule=Holds(lambda d, p: d["local"] <= 0.1,
               "the integral (local continuum) is within 10 % of the exact Phi for every k of "
               "the paper's ring"),
    describe=_continuum_text, data=lambda d, p: dict(d),
    # the integral 20 % off the exact sum: "replaced by an integral" would not hold
    mutations=(Mutation("the integral 20 % off the exact Phi",
                        lambda d, p: ({**d, "local": 0.2}, p)),),
)


# --------------------------------------------------------------------------- (19), (20)
@functools.cache
def _eq19_numbers():
    L = _lat()
    n2 = 2000
    h2 = 4 * 2 * np.pi / n2          # h/dTheta = 4, h = 0.0126: deep in the continuum, hk small at k=5
    ex, _ = L.lattice_sums(5, n2, h2)
    return {"exact": float(ex), "derived": float(L.phi_long_wavelength(5, n2, h2)), "n": n2}


def _eq19_text(d, p):
    import sympy as sp

    L = _lat()
    phi_loc, psi_loc = L.derived_local_sums()
    num = _eq19_numbers()
    ratio = sp.simplify(L.derived_phi_19() / L.printed_phi_19())
    return (str(p), str(d),
            "Derived (SymPy) from the paper's own recipe (1-cos kz ~ k^2 z^2/2, 1+cos z ~ 2, sum -> "
            "integral dz/dTheta, Gaussian W = exp(-z^2/h^2)/(pi h^2)) and as the k^2 term of the "
            f"local continuum limit Phi = {phi_loc}; derived/printed = {ratio}. Numerically, "
            f"n={num['n']}, h=4 dTheta, k=5: exact sum {num['exact']:.6g}, derived form "
            f"{num['derived']:.6g}, printed form {float(num['derived'] / ratio):.6g}. Also Psi ~ "
            f"{psi_loc} (= Phi/k at long wavelength).")


EQ19 = Row("eq19", "long-wavelength lattice sum Phi, (19)",
           derived=lambda: _lat().derived_phi_19(), printed=lambda: _lat().printed_phi_19(),
           rule=SymbolicEqual(), describe=_eq19_text, data=lambda d, p: dict(_eq19_numbers()))


def _eq20_parts():
    import sympy as sp

    s = _lat().symbols()
    k, h, d = s["k"], s["h"], s["dTheta"]
    alpha, c, eps = sp.symbols("alpha c epsilon", positive=True)
    g = 2 * alpha * c * h / eps
    return {"g": g, "printed": -6 * alpha * sp.I * c / (eps * sp.sqrt(sp.pi) * d) * (h * k) ** 2}


def _eq20_derived():
    import sympy as sp

    return sp.simplify(-3 * sp.I * _eq20_parts()["g"] * _lat().derived_phi_19())


def _eq20_text(d, p):
    import sympy as sp

    g = _eq20_parts()["g"]
    from_printed_19 = sp.simplify(-3 * sp.I * g * _lat().printed_phi_19() - p)
    return (str(p), str(d),
            f"(20) follows from (18) and the printed (19) (difference {from_printed_19}), so it "
            "inherits (19)'s factor: with the derived (19) the coefficient is 3/2, not 6; growth "
            f"rate 3 g Phi = {sp.simplify(3 * g * _lat().derived_phi_19())} per unit tau (tau in "
            "1/Omega). h and c are in ring units (h/a, c sqrt(a/GM)).")


EQ20 = Row("eq20", "long-wavelength growing root omega = gamma = -3 i g Phi, (20)",
           derived=_eq20_derived, printed=lambda: _eq20_parts()["printed"],
           rule=SymbolicEqual(), describe=_eq20_text)


# --------------------------------------------------------------------------- stability conditions
_STAB_H = (0.5, 0.79, 2.0)


@functools.cache
def _exact_root_signs():
    """Largest -Im(omega) over k >= 1 per root branch of (15) for the paper's ring."""
    from ringtheory.spectrum import growth_rates

    worst = np.full(3, -np.inf)
    for hr in _STAB_H:
        h = hr * RING.dtheta * RING.radius
        spec = growth_rates(RING.n, RING.radius, h, RING.alpha, RING.c, model="paper")
        worst = np.maximum(worst, np.max(-spec.omega[1:].imag, axis=0))
    return tuple(float(x) for x in worst)


@functools.cache
def _scans():
    L = _lat()
    return L.stability_scan(), L.stability_scan(n_values=(12, 200), eta2_over_h2=ETA2_OVER_H2)


def _stability_evidence(name):
    bracket, decomp, diff = _lat().stability_continuum_symbolic()[name]
    scan, scan_eta = _scans()
    branch = 1 if name == "minus" else 2
    return {"bracket": str(bracket), "decomposition": str(decomp), "difference": str(diff),
            "proved": diff == 0,
            "counterexamples": sum(1 for cc in scan["counterexamples"] + scan_eta["counterexamples"]
                                   if cc[0] == name),
            "cases": scan["cases"] + scan_eta["cases"], "worst": scan[name],
            "worst_exact_rate": _exact_root_signs()[branch]}


def _stability_row(cid, name, text):
    sign = "-" if name == "minus" else "+"

    def describe(d, p):
        rate = d["worst_exact_rate"]
        return (p,
                f"continuum: bracket {d['bracket']} = {d['decomposition']} >= 0 (SymPy difference "
                f"{d['difference']}); exact sums: {d['cases']} (n, h, k) cases, "
                f"{d['counterexamples']} counterexamples, smallest (2Phi{sign}Psi)/(2Phi+|Psi|) = "
                f"{d['worst'][0]:.3g} at (n, h/dTheta, k) = {d['worst'][1]}",
                "Continuum proof: I_m(x) decreases in m >= 0. The discrete scan covers n in (6, 12, "
                "50, 200, 1000), h/dTheta in 0.2..5, all k = 1..n-1, and eta^2 = "
                f"{ETA2_OVER_H2:g} h^2 for n in (12, 200). Exact roots of (15) (paper's ring, n=200, "
                f"r=0.9, h/dTheta in {', '.join(f'{x:g}' for x in _STAB_H)}; all k >= 1): largest "
                f"growth rate of this branch {rate:.3e} per 1/Omega "
                f"({'all damped' if rate < 0 else 'SOME GROW'}).")

    return Row(cid, f"stability condition 2 Phi {sign} Psi >= 0", derived=lambda: _stability_evidence(name),
               printed=lambda: text,
               rule=Holds(lambda d, p: d["proved"] and d["counterexamples"] == 0
                          and d["worst_exact_rate"] < 0,
                          "the continuum bracket is a sum of non-negative terms (SymPy), the exact "
                          "sums have no counterexample and every exact root of the branch is damped"),
               describe=describe,
               # a counterexample in the exact sums, or a growing exact root: the mode
               # would not be stable for all k
               mutations=(Mutation("one counterexample in the exact sums",
                                   lambda d, p: ({**d, "counterexamples": 1}, p)),
                          Mutation("an exact root of the branch growing (rate +1e-3)",
                                   lambda d, p: ({**d, "worst_exact_rate": 1e-3}, p))),
               data=lambda d, p: {"scan": _scans()[0], "scan_eta": _scans()[1],
                                  "worst_exact_rate": d["worst_exact_rate"]})


STAB_MINUS = _stability_row("stability_2Phi_minus_Psi", "minus",
                            "2 Phi - Psi >= 0 for all k (mode omega ~ 1 + gamma stable)")
STAB_PLUS = _stability_row("stability_2Phi_plus_Psi", "plus",
                           "2 Phi + Psi >= 0 for all k (mode omega ~ -1 + gamma stable)")


# --------------------------------------------------------------------------- epsilon = 4/9
#: the rule's bounds on h / dTheta ("particle spacing of order h")
_EPS_H_RANGE = (0.5, 2.0)
#: the mutations of the printed epsilon: a plausible epsilon 20 % lower or higher, and twice
#: it (half of it, 0.22, is below 1/pi, which no h reaches)
_EPS_FACTORS = (0.8, 1.25, 2.0)


def _epsilon(epsilon=RING.epsilon):
    h49 = _lat().h_for_epsilon(RING.n, epsilon)
    dth = RING.dtheta
    lo, hi = (_lat().ring_epsilon(RING.n, f * dth) for f in _EPS_H_RANGE)
    return {"h_over_dtheta": h49 / dth, "h": h49, "continuum": h49 / (math.sqrt(math.pi) * dth),
            "epsilon": epsilon, "passing_epsilon": [lo, hi], "epsilon_floor": 1 / math.pi}


def _epsilon_text(d, p):
    lo, hi = d["passing_epsilon"]
    return (p,
            f"epsilon(n=200, h) = {d['epsilon']:.4g} at h = {d['h_over_dtheta']:.4f} dTheta = "
            f"{d['h']:.5f} a (continuum epsilon = h/(sqrt(pi) dTheta) would give "
            f"{d['continuum']:.4f} there)",
            "epsilon = (1/pi) sum_j exp(-r_ij^2/h^2) with the self term (1/pi) "
            "included; it equals 4/9 only for h close to 0.79 dTheta, i.e. a "
            "smoothing length about 0.8 of the particle spacing. This is an inversion, and it "
            f"cannot fail for any plausible epsilon: the rule holds for every epsilon from "
            f"{lo:.3f} (h = {_EPS_H_RANGE[0]:g} dTheta) to {hi:.3f} (h = {_EPS_H_RANGE[1]:g} "
            f"dTheta), and no h gives an epsilon below 1/pi = {d['epsilon_floor']:.3f} (the self "
            f"term), so it would fail only for an epsilon in {d['epsilon_floor']:.3f}-{lo:.3f} "
            f"or above {hi:.3f}; it checks that some h of the order of the spacing gives 4/9, "
            "not that the paper's runs had it.")


EPSILON = Row(
    "epsilon_4_9", "epsilon ~ 4/9 from the summation density",
    derived=_epsilon, printed=lambda: "epsilon ~ 4/9 (h not stated)",
    rule=Holds(lambda d, p: _EPS_H_RANGE[0] <= d["h_over_dtheta"] <= _EPS_H_RANGE[1],
               "the h giving epsilon = 4/9 on the n = 200 ring is of the order of the particle "
               "spacing (0.5 to 2 dTheta: the paper's 'particle spacing of order h')"),
    describe=_epsilon_text,
    data=lambda d, p: {"h_over_dtheta": d["h_over_dtheta"], "h": d["h"],
                       "passing_epsilon": d["passing_epsilon"],
                       "epsilon_floor": d["epsilon_floor"]},
    mutations=tuple(Mutation(f"epsilon x {f:g} ({f * RING.epsilon:.3f})",
                             lambda d, p, f=f: (_epsilon(f * d["epsilon"]), p))
                    for f in _EPS_FACTORS),
)


# --------------------------------------------------------------------------- tau_nu
def tau_nu_values():
    """The printed tau_nu formula and its corrected form, for the paper's ring.

    Returns
    -------
    dict
        ``printed_formula`` (units of 1/Omega, the printed alpha, c, epsilon, dTheta),
        ``printed_formula_periods``, ``corrected`` (the factor 4 of the derived (19)
        and c in ring units, c sqrt(a/GM); 1/Omega) and ``corrected_periods``: the
        e-folding time of (20) at hk = 1.
    """
    tau_formula = _lat().tau_nu_printed
    ratio = float(_lat().printed_phi_19() / _lat().derived_phi_19())   # 4: (19) as printed / derived
    tau = tau_formula(RING.alpha, RING.c, RING.epsilon, RING.dtheta)
    corrected = ratio * tau_formula(RING.alpha, RING.c_ring, RING.epsilon, RING.dtheta)
    return {"printed_formula": tau, "printed_formula_periods": tau / (2 * np.pi),
            "factor_19": ratio, "c_ring": RING.c_ring,
            "corrected": corrected, "corrected_periods": corrected / (2 * np.pi)}


@functools.cache
def _tau_nu():
    from ringtheory.spectrum import h_range_prediction

    return {**tau_nu_values(), "exact": h_range_prediction()}


def _tau_text(d, p):
    rows = d["exact"]
    txt = "; ".join(f"h/dTheta={r['h_over_dtheta']:.2f}: eps={r['epsilon']:.3f}, fastest k="
                    f"{r['fastest_k']} (hk={r['fastest_k'] * r['h'] / RING.radius:.2f}), e-folding "
                    f"{r['efolding_periods']:.3f} periods (full model: k={r['fastest_k_full']}, "
                    f"{r['efolding_periods_full']:.3f}; first order (18) at that k: "
                    f"{r['first_order_periods']:.3f})" for r in rows)
    best = min(r["efolding_periods"] for r in rows)
    worst = max(r["efolding_periods"] for r in rows)
    return (f"tau_nu ~ eps sqrt(pi) dTheta/(6 alpha c) ~ {p:g} rotation periods",
            f"{d['corrected_periods']:.3f} rotation periods at hk = 1 "
            f"({d['corrected']:.3f}/Omega)",
            f"The printed formula gives {d['printed_formula']:.4f} in units of the section-2 time "
            f"tau, i.e. 1/Omega (the roots of (7)-(8) are omega = +-1 = the orbital frequency): "
            f"{d['printed_formula_periods']:.4f} rotation periods, not {p:g}. It is the e-folding "
            "time of (20) at hk = 1 (the (hk)^2 is dropped). With the derived (19) (factor "
            f"{d['factor_19']:g}) and c in ring units (c sqrt(a/GM) = {d['c_ring']:.4f} at a = "
            f"{RING.radius:g}) the same expression is {d['corrected']:.3f}/Omega = "
            f"{d['corrected_periods']:.3f} rotation periods at hk = 1. Exact roots of (15) for the "
            f"paper's ring (n={RING.n}, r={RING.radius:g}, alpha={RING.alpha:g}, c={RING.c:g}, "
            f"eta^2={ETA2_OVER_H2:g} h^2, epsilon "
            "from the summation density): " + txt + ". So the fastest mode (wavelength "
            f"{min(RING.n / r['fastest_k'] for r in rows):.1f}-"
            f"{max(RING.n / r['fastest_k'] for r in rows):.1f} particle spacings) e-folds in "
            f"{best:.2f}-{worst:.2f} rotation periods over this range of h, at hk > 1, far outside "
            "the hk << 1 regime of tau_nu.")


TAU_NU = Row(
    "tau_nu", "viscous time scale tau_nu ~ 1.178 rotation periods",
    derived=lambda: _tau_nu()["corrected_periods"], printed=lambda: RING.tau_nu_printed_periods,
    # the paper prints four significant figures
    rule=Close(rtol=5e-4, why="the printed 1.178 has four significant figures"),
    describe=lambda d, p: _tau_text(_tau_nu(), p),
    data=lambda d, p: {"tau_printed_formula": _tau_nu()["printed_formula"],
                       "tau_periods": _tau_nu()["printed_formula_periods"],
                       "tau_corrected_hk1": _tau_nu()["corrected"],
                       "tau_corrected_periods": _tau_nu()["corrected_periods"],
                       "exact": _tau_nu()["exact"]},
)


# --------------------------------------------------------------------------- the dropped (A4) term
@functools.cache
def _a4_spectrum():
    from ringtheory.spectrum import growth_rates

    h = 0.79 * RING.dtheta * RING.radius
    sp_ = growth_rates(RING.n, RING.radius, h, RING.alpha, RING.c, model="paper")
    sf = growth_rates(RING.n, RING.radius, h, RING.alpha, RING.c, model="full")
    return {"paper": -sp_.omega[1, 1:].imag, "full": -sf.omega[1, 1:].imag,
            "growth_rel_change": float(np.max(np.abs(sf.growth_rate[1:] / sp_.growth_rate[1:] - 1)))}


A4_SPECTRUM = Row(
    "A4_spectrum", "dropping the first term of (A4): effect on the mode frequencies",
    derived=lambda: _a4_spectrum()["full"], printed=lambda: _a4_spectrum()["paper"],
    rule=Close(rtol=1e-2, why="the 1 % to which SPH growth rates are compared with (15)"),
    describe=lambda d, p: (
        "0 < zeta << 1, so the first term of (A4) can be neglected: omega~+1 / omega~-1 growth "
        f"rates at k = 1 {p[0]:.3e} / {p[1]:.3e} per 1/Omega (paper model)",
        f"n=200, r=0.9, h=0.79 dTheta, full linearisation: {d[0]:.3e} / {d[1]:.3e} per 1/Omega at "
        f"k = 1; unstable-mode growth rates change by at most "
        f"{_a4_spectrum()['growth_rel_change']:.1e} (relative, all k)",
        "For the unstable omega ~ gamma mode the drop is harmless. For the epicyclic omega ~ +-1 "
        "modes at long wavelength it is not: (sigma'_j - sigma'_i) sin z ~ k z^2 and (q'_i + "
        "q'_j)(1 - cos z) ~ z^2 are of the same order when k ~ 1, so zeta << 1 alone does not "
        "justify it; their damping changes by a factor ~2 at k = 1 (both stay damped)."),
    data=lambda d, p: {"growth_rel_change": _a4_spectrum()["growth_rel_change"]},
)


@functools.cache
def _gamma_small():
    from ringtheory.spectrum import first_order_growth, growth_rates

    h = _lat().h_for_epsilon(RING.n, RING.epsilon) * RING.radius
    sp_ = growth_rates(RING.n, RING.radius, h, RING.alpha, RING.c, model="paper")
    kf = sp_.fastest_k
    return {"printed_condition": RING.alpha * RING.c / (RING.epsilon * math.sqrt(math.pi)
                                                       * RING.dtheta),
            "gamma_fastest": float(-sp_.omega[kf, 0].imag),
            "first_order_error": float(first_order_growth(sp_)[kf] / sp_.growth_rate[kf] - 1),
            "k": int(kf), "h_over_dtheta": h / RING.radius / RING.dtheta,
            "hk": kf * h / RING.radius}


GAMMA_SMALL = Row(
    "gamma_small", "consistency condition |gamma| << 1 after (20)",
    derived=_gamma_small, printed=lambda: "alpha c / (epsilon sqrt(pi) dTheta) << 1",
    rule=Holds(lambda d, p: abs(d["first_order_error"]) <= 0.1,
               "the first-order root (18), which assumes |gamma| << 1, is within 10 % of the "
               "exact growth rate at the fastest mode of the paper's ring"),
    describe=lambda d, p: (
        p,
        f"with the printed inputs alpha c/(eps sqrt(pi) dTheta) = {d['printed_condition']:.3f}; but "
        f"at the fastest mode of the paper's ring (h = {d['h_over_dtheta']:.2f} dTheta, k = "
        f"{d['k']}, hk = {d['hk']:.2f}) the exact |Im gamma| = {d['gamma_fastest']:.3f}, and (18) "
        f"is off by {d['first_order_error']:+.1%}",
        "|gamma| from (20) is 6 (3/2 once (19) is corrected) (hk)^2 alpha c/(eps sqrt(pi) dTheta); "
        "the printed condition drops both the numerical factor and the (hk)^2. The fastest modes "
        "have hk > 2, where gamma is not small and the first-order root (18) overestimates the "
        "growth."),
    data=lambda d, p: {k: d[k] for k in ("printed_condition", "gamma_fastest", "first_order_error")},
    # (18) 20 % off the exact rate at the fastest mode: |gamma| << 1 would not hold there
    mutations=(Mutation("(18) 20 % off the exact rate",
                        lambda d, p: ({**d, "first_order_error": 0.2}, p)),),
)


# --------------------------------------------------------------------------- short waves
_SHORT_H = (0.5, 0.79, 1.0, 2.0)


def _fastest_k():
    n = RING.n
    out = []
    for hr in _SHORT_H:
        ph, _ = _lat().lattice_sums(np.arange(0, n // 2 + 1), n, hr * RING.dtheta)
        out.append(int(np.argmax(ph)))
    return out


SHORT_WAVES = Row(
    "short_wavelength_fastest", "the fastest growth is at short wavelength",
    derived=_fastest_k,
    printed=lambda: ("most rapid growth for short wavelengths; wavelength ~ a particle spacing "
                     "grows fastest"),
    rule=Holds(lambda d, p: all(k == RING.n // 2 for k in d),
               "Phi(k), which sets the growth 3 g Phi, peaks at k = n/2 (a wavelength of two "
               "spacings) for every h/dTheta examined"),
    describe=lambda d, p: (p,
                           f"n=200: k of the largest Phi for h/dTheta = "
                           f"{', '.join(f'{x:g}' for x in _SHORT_H)}: {d} (k = n/2 is a wavelength "
                           "of two particle spacings)",
                           "Phi(k) (which sets the first-order growth 3 g Phi of (18)) is largest at "
                           "the shortest wavelength the lattice carries, lambda = 2 dTheta, for "
                           "h/dTheta up to at least 2; the local limit (1-exp(-(hk)^2/4))/(sqrt(pi) "
                           "h dTheta) would place it at hk >> 1."),
    # Phi peaking at a longer wavelength for one h: not the shortest the lattice carries
    mutations=(Mutation("Phi peaking at k = n/2 - 1 for the first h",
                        lambda d, p: ([d[0] - 1] + list(d[1:]), p)),),
)

#: the lattice-sum checks of section 2, in the paper's order
ROWS = (PHI_PSI, PHI_PSI_BESSEL, CONTINUUM, EQ19, EQ20, STAB_MINUS, STAB_PLUS, EPSILON, TAU_NU,
        A4_SPECTRUM, GAMMA_SMALL, SHORT_WAVES)
