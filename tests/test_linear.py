"""The symbolic linear theory: each printed equation against its derivation (exact SymPy checks),
and the numeric mode matrix against the cubic with independently summed lattice sums."""
import numpy as np
import pytest
import sympy as sp

from ringtheory import linear as L
from ringtheory.dispersion import dispersion_roots


def is_zero(expr):
    return sp.simplify(sp.expand(sp.expand(expr).rewrite(sp.exp))) == 0


# ----------------------------------------------------------------------------- appendix
def test_A2_velocity():
    kin, pr = L.appendix_kinematics(), L.printed_appendix()
    for derived in (kin["v_i"], kin["v_i_linear_position"]):
        assert all(is_zero(a - b) for a, b in zip(derived, pr["v_i"]))


def test_A3_final_lines_and_the_misprinted_intermediate_line():
    kin, pr = L.appendix_kinematics(), L.printed_appendix()
    assert is_zero(kin["vi_dot_ri"] - pr["vi_dot_ri"])
    assert is_zero(kin["vj_dot_ri"] - pr["vj_dot_ri"])
    # discrepancy: the printed intermediate line [..] cos(zeta) lacks the sin(zeta) cross terms
    missing = kin["vj_dot_ri"] - kin["vj_dot_ri_printed_first_line"]
    assert not is_zero(missing)
    assert is_zero(missing + (1 + L.qi + L.qj + L.sdj) * sp.sin(L.zeta))


def test_A4_and_rij2():
    kin, pr = L.appendix_kinematics(), L.printed_appendix()
    assert is_zero(kin["s"] - pr["s"])
    assert is_zero(kin["rij2_zeroth"] - pr["rij2"])
    assert kin["rotation_invariant"] is True
    # independent route: s = (1/2) d(r_ij^2)/dt along the motion (chain rule on the perturbations)
    half_rate = sum(sp.diff(kin["rij2"], x) * xd for x, xd in
                    ((L.qi, L.qdi), (L.qj, L.qdj), (L.si, L.sdi), (L.sj, L.sdj))) / 2
    assert is_zero(half_rate - kin["s"])


def test_dropped_A4_term_is_same_order_in_zeta():
    """Discrepancy: 'since zeta << 1 we can neglect the first term' -- both terms are O(zeta^2)."""
    lead_d, lead_k, ratio = L.dropped_term_ratio()
    assert sp.simplify(lead_d - L.A * L.zeta**2) == 0
    assert sp.simplify(lead_k - sp.I * L.k * L.B * L.zeta**2) == 0
    assert sp.simplify(ratio - L.A / (sp.I * L.k * L.B)) == 0 and ratio != 0
    # for the unstable mode, (14) gives A/B = (omega - i g Phi)/(2 i) at omega = -3 i g Phi: O(g)
    AB = ((L.omega - sp.I * L.g * L.Phi) / (2 * sp.I)).subs(L.omega, -3 * sp.I * L.g * L.Phi)
    assert sp.simplify(AB + 2 * L.g * L.Phi) == 0


# ----------------------------------------------------------------------------- (5)-(8)
def test_equations_5_6():
    for d, p in zip(L.equations_of_motion(), L.printed_equations_of_motion()):
        assert sp.simplify(d - p) == 0


def test_inviscid_roots_7_8():
    assert L.inviscid_roots() == {0: 2, 1: 1, -1: 1}


# ----------------------------------------------------------------------------- (11)-(12)
def test_kernel_gradient():
    d, p = L.kernel_gradient()
    assert all(sp.simplify(a - b) == 0 for a, b in zip(d, p))


def test_viscous_force_11_12_and_full_extra_terms():
    vt = L.viscous_force_terms()
    for i in range(2):
        assert sp.simplify(vt["derived"][i] - vt["printed"][i]) == 0
        assert sp.simplify(vt["full_extra"][i] - vt["full_extra_stated"][i]) == 0
        assert vt["full_extra"][i] != 0


def test_eta_enters_as_weight_r2_over_r2_plus_eta2():
    Fr_eta, Ft_eta = L.pair_force("paper")
    Fr0, Ft0 = (e.subs(L.eta, 0) for e in L.pair_force("paper"))
    r2 = 2 * (1 - sp.cos(L.zeta))
    assert sp.simplify(Fr_eta - Fr0 * r2 / (r2 + L.eta**2)) == 0
    assert sp.simplify(Ft_eta - Ft0 * r2 / (r2 + L.eta**2)) == 0


# ----------------------------------------------------------------------------- (13)-(14)
@pytest.mark.parametrize("model", ["paper", "full"])
def test_odd_parts_vanish_on_the_ring_and_even_parts_give_the_sums(model):
    d = L.mode_sum_densities(model)
    n, kk, hh, ee, gg, om, Av, Bv = 40, 3, 0.3, 0.002, 0.07, 0.4 + 0.1j, 0.3 - 0.2j, 1.1 + 0.5j
    zz = 2 * np.pi * np.arange(1, n) / n
    wf = sp.lambdify((L.zeta, L.h, L.eta), d["weight"], "numpy")
    w = wf(zz, hh, np.sqrt(ee))
    args = (L._X, L._Y, L.g, L.omega, L.A, L.B)
    vals = dict(X=np.exp(1j * zz), Y=np.exp(1j * kk * zz))
    sums = {}
    for name in ("radial_even", "radial_odd", "tangential_even", "tangential_odd", "Phi", "Psi", "Phi_q"):
        f = sp.lambdify(args, d[name], "numpy")
        sums[name] = np.sum(f(vals["X"], vals["Y"], gg, om, Av, Bv) * w)
    scale = abs(sums["radial_even"]) + abs(sums["tangential_even"])
    # the odd parts cancel in pairs zeta, 2 pi - zeta: rounding only
    assert abs(sums["radial_odd"]) < 1e-13 * scale and abs(sums["tangential_odd"]) < 1e-13 * scale
    # and the even parts are the mode-equation forces with the independently summed sums
    Phi_, Psi_, Phiq_ = sums["Phi"].real, sums["Psi"].real, sums["Phi_q"].real
    if model == "paper":
        Fr, Ft = gg * om * Bv * Psi_, -1j * gg * om * Bv * Phi_
    else:
        Fr = gg * om * Bv * Psi_ - 1j * gg * om * Av * Phiq_
        Ft = -1j * gg * om * Bv * Phi_ - gg * om * Av * Psi_
    assert sums["radial_even"] == pytest.approx(Fr, rel=1e-12)
    assert sums["tangential_even"] == pytest.approx(Ft, rel=1e-12)


def test_mode_equations_13_14():
    for d, p in zip(L.mode_equations("paper"), L.printed_mode_equations()):
        assert sp.expand(d - p) == 0


def test_full_mode_equations_add_qdot_terms():
    (f13, f14), (p13, p14) = L.mode_equations("full"), L.printed_mode_equations()
    assert sp.expand(f13 - p13 - sp.I * L.g * L.omega * L.Phi_q * L.A) == 0
    assert sp.expand(f14 - p14 - L.g * L.omega * L.Psi * L.A) == 0


# ----------------------------------------------------------------------------- (15)-(18)
def test_dispersion_15():
    quartic = L.dispersion_quartic("paper")
    assert quartic.eval(0) == 0
    assert sp.expand(L.dispersion_cubic("paper") - L.printed_cubic()) == 0
    assert sp.expand(L.cubic - L.printed_cubic()) == 0          # module-level closed form


def test_dispersion_full_differs_from_printed():
    g, P, S, Q, w = L.g, L.Phi, L.Psi, L.Phi_q, L.omega
    extra = sp.expand(L.dispersion_cubic("full") - L.printed_cubic())
    assert sp.expand(extra - (-sp.I * g * Q * w**2 + 2 * sp.I * g * S * w + g**2 * (S**2 - P * Q) * w)) == 0


def test_perturbative_16_17_18_and_stability():
    gam, pr = L.perturbative_gammas(1), L.printed_gammas()
    for w0 in (0, 1, -1):
        assert sp.expand(gam[w0][0] - pr[w0]) == 0
    st = L.stability_conditions()
    assert sp.simplify(st[0] - 3 * L.g * L.Phi) == 0
    assert sp.simplify(st[1] + L.g * (2 * L.Phi - L.Psi)) == 0
    assert sp.simplify(st[-1] + L.g * (2 * L.Phi + L.Psi)) == 0


def test_roots_substituted_back_to_second_order():
    cubic = L.dispersion_cubic("paper")
    gam = L.perturbative_gammas(2)
    for w0 in (0, 1, -1):
        resid = sp.expand(cubic.subs(L.omega, w0 + gam[w0][0] + gam[w0][1]))
        assert all(sp.expand(resid.coeff(L.g, n)) == 0 for n in (0, 1, 2))
        assert sp.expand(resid.coeff(L.g, 3)) != 0          # the series really is truncated


# ----------------------------------------------------------------------------- numbers
def ring_sums(k, n, h, eta2=0.0):
    """Phi, Psi, Phi_q by direct summation (independent of ringtheory.linear)."""
    zz = 2 * np.pi * np.arange(1, n) / n
    r2 = 2 * (1 - np.cos(zz))
    w = np.exp(-r2 / h**2) / (np.pi * h**2) * r2 / (r2 + eta2)
    Phi = 0.5 * np.sum((1 - np.cos(k * zz)) * (1 + np.cos(zz)) * w)
    Psi = 0.5 * np.sum(np.sin(k * zz) * np.sin(zz) * w)
    Phiq = 0.5 * np.sum((1 + np.cos(k * zz)) * (1 - np.cos(zz)) * w)
    return Phi, Psi, Phiq


@pytest.mark.parametrize("k", [0, 1, 5, 12, 20])
@pytest.mark.parametrize("eta2", [0.0, 0.0009])
def test_paper_mode_matrix_matches_cubic_15(k, eta2):
    n, h, g = 40, 0.3, 0.01
    Phi, Psi, _ = ring_sums(k, n, h, eta2)
    lam = np.linalg.eigvals(L.mode_matrix(k, n, h, g, eta2, model="paper"))
    omegas = np.append(dispersion_roots(g, Phi, Psi), 0.0)
    # eigenvalues vs roots: well-conditioned simple roots, 1e-10 is generous; the double zero
    # root (omega = 0 of the quartic and the shift mode) is defective: sqrt(eps) tolerance
    d = np.array([np.min(np.abs(1j * omegas - x)) for x in lam])
    assert np.max(d) < 1e-7, (lam, 1j * omegas)


@pytest.mark.parametrize("k", [1, 7, 20])
def test_full_mode_matrix_matches_full_cubic(k):
    n, h, g = 40, 0.3, 0.02
    Phi, Psi, Phiq = ring_sums(k, n, h)
    poly = sp.Poly(L.dispersion_cubic("full").subs({L.g: g, L.Phi: Phi, L.Psi: Psi, L.Phi_q: Phiq}), L.omega)
    roots = np.append(np.roots([complex(c) for c in poly.all_coeffs()]), 0.0)
    lam = np.linalg.eigvals(L.mode_matrix(k, n, h, g, model="full"))
    d = np.array([np.min(np.abs(1j * roots - x)) for x in lam])
    assert np.max(d) < 1e-7


def test_ring_operator_spectrum_is_union_of_mode_matrices_paper():
    n, h, g, eta2 = 20, 0.4, 0.03, 0.0016
    ev = np.linalg.eigvals(L.ring_linear_operator(n, h, g, eta2, model="paper"))
    em = np.linalg.eigvals(L.mode_matrix(np.arange(n), n, h, g, eta2, model="paper")).ravel()
    assert max(np.min(np.abs(em - e)) for e in ev) < 1e-6     # defective zero eigenvalues: sqrt(eps)


def test_mode_matrix_broadcasts():
    M = L.mode_matrix(np.arange(5)[:, None], 30, np.array([0.2, 0.3]), 0.01)
    assert M.shape == (5, 2, 4, 4) and M.dtype == complex
    np.testing.assert_allclose(M[3, 1], L.mode_matrix(3, 30, 0.3, 0.01), rtol=1e-14)


# ----------------------------------------------------------------------------- nu
def test_continuum_viscosity_symbolic():
    v = L.continuum_viscosity(True)
    al, c, h = (v["symbols"][s] for s in ("alpha", "c", "h"))
    assert sp.simplify(v["nu_eta0"] - al * h * c / 8) == 0
    assert sp.simplify(v["zeta_bulk_eta0"] - al * h * c / 4) == 0
    assert sp.simplify(v["zeta_bulk"] - 2 * v["nu"]) == 0


def test_shear_stress_route_gives_the_same_nu():
    v = L.continuum_viscosity(True)
    assert sp.simplify(L.shear_stress_viscosity(True) - v["nu"]) == 0
    al, c, h = (v["symbols"][s] for s in ("alpha", "c", "h"))
    assert sp.simplify(L.shear_stress_viscosity(False) - al * h * c / 8) == 0


@pytest.mark.parametrize("eta2_over_h2", [0.0, 0.01])
def test_continuum_viscosity_against_lattice_sum(eta2_over_h2):
    """Sum the SPH viscous force over a fine square lattice with a quadratic velocity field."""
    v = L.continuum_viscosity(True)
    al, c, hs = (v["symbols"][s] for s in ("alpha", "c", "h"))
    alpha, cs, h = 0.3, 0.7, 0.1
    eta2 = eta2_over_h2 * h**2
    sub = {al: alpha, c: cs, hs: h, L.eta: np.sqrt(eta2)}
    nu = float(v["nu"].subs(sub)) if eta2 > 0 else float(v["nu_eta0"].subs(sub))
    zb = 2 * nu
    rng = np.random.default_rng(7)
    H = rng.normal(size=6)
    dx = h / 40                                           # lattice spacing
    ax = np.arange(-6 * h, 6 * h + dx / 2, dx) + dx / 3   # offset: no particle at the origin
    X, Y = np.meshgrid(ax, ax)
    vx = H[0] * X**2 + H[1] * X * Y + H[2] * Y**2
    vy = H[3] * X**2 + H[4] * X * Y + H[5] * Y**2
    rx, ry = -X, -Y                                       # r_ij = r_i - r_j with r_i = 0, v_i = 0
    s = (-vx) * rx + (-vy) * ry
    r2 = rx**2 + ry**2
    W = np.exp(-r2 / h**2) / (np.pi * h**2)
    pref = dx**2 * alpha * cs * h * s / (r2 + eta2) * (-2 / h**2) * W
    f = np.array([np.sum(pref * rx), np.sum(pref * ry)])
    lap = np.array([2 * H[0] + 2 * H[2], 2 * H[3] + 2 * H[5]])
    grad_div = np.array([2 * H[0] + H[4], H[1] + 2 * H[5]])
    expected = nu * lap + zb * grad_div
    # midpoint-type lattice sum of an integrand with a kink at r = 0 (|r|^3-like): error
    # ~ (dx/h)^2 ~ 1e-3 relative, measured 2e-4 at dx = h/40
    np.testing.assert_allclose(f, expected, rtol=2e-3, atol=2e-3 * np.max(np.abs(expected)))


# ----------------------------------------------------------------------------- report
@pytest.fixture(scope="module")
def checks():
    from ringtheory import checks as registry

    return [registry.result(row.id) for section in ("section2", "appendix")
            for row in registry.section_rows(section)]


def test_checks_of_section_2_and_the_appendix(checks):
    from ringtheory import checks as registry

    ids = {c.id for c in checks}
    required = {"A2", "A3", "A4", "rij2", "eq5", "eq6", "eq7_8_roots", "eq11", "eq12", "eq13", "eq14",
                "eq15", "eq16", "eq17", "eq18", "nu_alpha_h_c_over_8"}
    assert required <= ids
    verdicts = {c.id: c.verdict for c in checks}
    for eid in required:
        assert verdicts[eid] == "confirmed", eid
    # the stated discrepancies: the derived forms differ from the printed ones (exact
    # SymPy comparisons here, independent of the rows), so the rows say 'corrected'
    assert sp.expand(L.dispersion_cubic("full") - L.printed_cubic()) != 0
    assert sp.expand(L.perturbative_gammas(1, "full")[1][0] - L.printed_gammas()[1]) != 0
    kin, pr = L.appendix_kinematics(), L.printed_appendix()
    assert sp.expand(kin["s"] - pr["s_reduced"]) != 0
    for cid in ("A4_reduction", "k0_force", "eq15_full", "epicyclic_damping"):
        assert verdicts[cid] == "corrected", cid
        # and each would be 'confirmed' had the paper printed the derived form
        row = registry.get(cid)
        d = row.derived()
        assert row.evaluate(derived=d, printed=d).verdict == "confirmed", cid


def test_epicyclic_damping_ratio_matches_first_order_formulas(checks):
    """The full/paper damping ratio at k = 1 from the eigenvalues equals the first-order formulas."""
    c = next(c for c in checks if c.id == "epicyclic_damping")
    ring = L.representative_ring()
    Phi, Psi, Phiq = ring_sums(1, ring["n"], ring["h"])
    predicted = (2 * Phi + Phiq / 2 - 2 * Psi) / (2 * Phi - Psi)
    # g Phi ~ 1e-7 at k = 1: second-order corrections are ~1e-7 relative
    assert c.data["ratio_k1"] == pytest.approx(predicted, rel=1e-5)
    assert abs(c.data["ratio_k1"] - 1) > 0.1           # a factor, not a rounding difference


def test_eq18_exact_growth_is_positive_and_bounded_by_first_order(checks):
    c = next(c for c in checks if c.id == "eq18_exact")
    assert c.verdict == "confirmed"
    assert c.data["min_growing"] >= 1 and 0 < c.data["ratio_min"] and c.data["ratio_max"] <= 1 + 1e-12
    # independent spot check with numpy.roots at Psi = 0: a purely imaginary root -i z, 0 < z < 3 g Phi
    for x in (1e-3, 0.1, 1.0, 30.0):
        r = np.roots([1, -1j * x, -1, -3j * x])
        z = -r[np.abs(r.real) < 1e-9 * (1 + np.abs(r))].imag      # purely growing/decaying roots
        assert np.any((z > 0) & (z < 3 * x)), r


def test_k0_check_uses_the_independent_sum(checks):
    c = next(c for c in checks if c.id == "k0_force")
    n, h = c.data["n"], c.data["h"]
    _, _, Phiq0 = ring_sums(0, n, h)
    assert c.data["Phi_q0"] == pytest.approx(Phiq0, rel=1e-12)   # Phi_q(0) = sum (1 - cos zeta) W


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs,name", [
    (dict(k=1.5), "k"), (dict(k=np.nan), "k"), (dict(n=1), "n"), (dict(n=2.5), "n"),
    (dict(h=0.0), "h"), (dict(h=-1.0), "h"), (dict(h=np.nan), "h"), (dict(g=np.inf), "g"),
    (dict(g=-0.1), "g"), (dict(eta2=-1e-3), "eta2"), (dict(model="exact"), "model"),
])
def test_mode_matrix_bad_input(kwargs, name):
    args = dict(k=2, n=16, h=0.3, g=0.01, eta2=0.0, model="full")
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        L.mode_matrix(**args)


@pytest.mark.parametrize("kwargs,name", [
    (dict(n=0), "n"), (dict(h=[0.1, 0.2]), "h"), (dict(g=np.nan), "g"), (dict(model=None), "model"),
])
def test_ring_operator_bad_input(kwargs, name):
    args = dict(n=16, h=0.3, g=0.01, eta2=0.0, model="full")
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        L.ring_linear_operator(**args)
