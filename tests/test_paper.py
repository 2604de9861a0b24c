"""The paper's printed equations and numbers, each re-obtained here independently.

galpy-style (``test_galpypaper.py``): every test pins what the paper prints,
re-derives or re-measures it with a method of its own (SymPy from the
equations of motion, mpmath quadrature and sums at 30 digits), decides the
verdict from that, and asserts that the claims ledger states the same
verdict.  The ledger's verdict is never the source of the expected value.
"""
import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from ringtheory.claims import LedgerConfig

I = sp.I


@pytest.fixture(scope="module")
def config(tmp_path_factory):
    return LedgerConfig(out=tmp_path_factory.mktemp("ledger"), progress=False)


def ledger_verdict(claim_id, config):
    from ringtheory.claims import get_claim_function

    return get_claim_function(claim_id)(config).verdict


# --------------------------------------------------------------------------------------
# printed numbers
# --------------------------------------------------------------------------------------

def test_period_5_4_confirmed(config):
    with mpmath.workdps(30):
        period = 2 * mpmath.pi * mpmath.mpf("0.9") ** mpmath.mpf("1.5")
    # paper: "rotational period of 5.4 dimensionless time units" (two figures)
    assert abs(float(period) - 5.36468) < 1e-5
    assert round(float(period), 1) == 5.4
    assert ledger_verdict("period_5.4", config) == "confirmed"


def test_tau_nu_arithmetic_matches_but_unit_is_one_over_omega(config):
    # tau_nu ~ eps sqrt(pi) dTheta / (6 alpha c) with eps = 4/9, dTheta = 2 pi/200
    with mpmath.workdps(30):
        eps, alpha, c = mpmath.mpf(4) / 9, mpmath.mpf("0.07"), mpmath.mpf("0.05")
        tau = eps * mpmath.sqrt(mpmath.pi) * (2 * mpmath.pi / 200) / (6 * alpha * c)
    assert abs(float(tau) - 1.178) < 5e-4  # the printed number is the formula's value ...
    # ... in units of 1/Omega: the inviscid roots of (7)-(8) are omega = +-1, the orbital
    # frequency, so tau is measured in 1/Omega and one rotation period is 2 pi of them.
    w = sp.symbols("omega")
    M = sp.Matrix([[-w**2 - 3, -2 * I * w], [2 * I * w, -w**2]])
    roots = set(sp.solve(sp.expand(M.det()), w))
    assert roots == {0, 1, -1}
    periods = float(tau) / (2 * math.pi)
    assert abs(periods - 0.1875) < 1e-3  # not the printed 1.178 rotation periods
    assert ledger_verdict("tau_nu", config) == "corrected"
    # the ledger's value is the fully corrected time scale: (19) is 4 times too large (see
    # test_eq19 below) and c must be in ring units, c sqrt(a/GM) at a = 0.9
    from ringtheory.claims import get_claim_function

    with mpmath.workdps(30):
        corrected = 4 * tau / mpmath.sqrt(mpmath.mpf("0.9")) / (2 * mpmath.pi)
    value = get_claim_function("tau_nu")(config).toolkit_value
    assert abs(float(value.split()[0]) - float(corrected)) < 1e-3, value   # 3 printed decimals
    assert 0.78 < float(corrected) < 0.80


# --------------------------------------------------------------------------------------
# section 2: equations of motion (5)-(8), SymPy from (3)-(4)
# --------------------------------------------------------------------------------------

def _linearised_eom():
    t, e = sp.symbols("tau epsilon")
    q, s = sp.Function("q")(t), sp.Function("sigma")(t)
    r = 1 + e * q
    phi = t + e * s  # + Theta, a constant
    radial = sp.diff(r, t, 2) - r * sp.diff(phi, t) ** 2 + 1 / r**2  # = F_r (G M = a = 1)
    azimuthal = r * sp.diff(phi, t, 2) + 2 * sp.diff(r, t) * sp.diff(phi, t)  # = F_phi
    lin = [sp.expand(sp.series(x, e, 0, 2).removeO().coeff(e, 1)) for x in (radial, azimuthal)]
    zeroth = [sp.simplify(x.subs(e, 0)) for x in (radial, azimuthal)]
    return t, q, s, lin, zeroth


def test_eq5_eq6_linearisation_confirmed(config):
    t, q, s, (rad, azi), zeroth = _linearised_eom()
    assert zeroth == [0, 0]  # the unperturbed circular orbit solves (3)-(4)
    printed5 = sp.diff(q, t, 2) - 3 * q - 2 * sp.diff(s, t)
    printed6 = sp.diff(s, t, 2) + 2 * sp.diff(q, t)
    assert sp.simplify(rad - printed5) == 0
    assert sp.simplify(azi - printed6) == 0
    assert ledger_verdict("eq5", config) == "confirmed"
    assert ledger_verdict("eq6", config) == "confirmed"


def test_eq7_eq8_inviscid_roots_confirmed(config):
    # (9)-(10) in (7)-(8): omega = 0 (double), +-1
    w = sp.symbols("omega")
    M = sp.Matrix([[-w**2 - 3, -2 * I * w], [2 * I * w, -w**2]])
    assert sp.factor(M.det()) == sp.factor(w**2 * (w - 1) * (w + 1))
    assert ledger_verdict("eq7", config) == "confirmed"
    assert ledger_verdict("eq8", config) == "confirmed"


# --------------------------------------------------------------------------------------
# (A4) -> (11)-(12): the linearised SPH force, from the exact pair geometry
# --------------------------------------------------------------------------------------

def _pair_s_linear():
    """s = v_ij . r_ij to first order, from exact polar positions (no appendix algebra)."""
    e, t, z = sp.symbols("epsilon tau zeta")
    qi, si, qj, sj = [sp.Function(nm)(t) for nm in ("q_i", "s_i", "q_j", "s_j")]

    def pos(qq, ss, theta):
        r, ph = 1 + e * qq, t + theta + e * ss
        return sp.Matrix([r * sp.cos(ph), r * sp.sin(ph)])

    ri, rj = pos(qi, si, 0), pos(qj, sj, z)
    vi, vj = ri.diff(t), rj.diff(t)
    s = ((vi - vj).T * (ri - rj))[0]
    s1 = sp.simplify(sp.series(s, e, 0, 2).removeO().coeff(e, 1))
    return s1, (qi, si, qj, sj, t, z)


def test_A4_and_eq11_eq12_confirmed_with_dropped_term_stated(config):
    s1, (qi, si, qj, sj, t, z) = _pair_s_linear()
    a4 = (qi.diff(t) + qj.diff(t)) * (1 - sp.cos(z)) + (sj.diff(t) - si.diff(t)) * sp.sin(z)
    assert sp.simplify(sp.expand_trig(s1 - a4)) == 0  # (A4) is right
    # (11)-(12): force on i along r_hat_i and phi_hat_i, F = -g sum s r_ij W / r_ij^2 with
    # the unperturbed r_ij = (1 - cos z, -sin z) in (r_hat_i, phi_hat_i) and r_ij^2 = 2(1 - cos z)
    s_paper = (sj.diff(t) - si.diff(t)) * sp.sin(z)
    r2 = 2 * (1 - sp.cos(z))
    Fr = -s_paper * (1 - sp.cos(z)) / r2          # per g W, one pair
    Fphi = -s_paper * (-sp.sin(z)) / r2
    assert sp.simplify(Fr - (-sp.Rational(1, 2) * s_paper)) == 0
    assert sp.simplify(Fphi - sp.Rational(1, 2) * (sj.diff(t) - si.diff(t)) * (1 + sp.cos(z))) == 0
    assert ledger_verdict("eq11", config) == "confirmed"
    assert ledger_verdict("eq12", config) == "confirmed"


def _mode_sums_numeric(k, n, h):
    """Phi and Psi of section 2 by a direct 30-digit sum over the ring (mpmath)."""
    with mpmath.workdps(30):
        h = mpmath.mpf(h)
        Phi = Psi = mpmath.mpf(0)
        for j in range(1, n):
            z = 2 * mpmath.pi * j / n
            W = mpmath.exp(-2 * (1 - mpmath.cos(z)) / h**2) / (mpmath.pi * h**2)
            Phi += (1 - mpmath.cos(k * z)) * (1 + mpmath.cos(z)) * W / 2
            Psi += mpmath.sin(k * z) * mpmath.sin(z) * W / 2
        return float(Phi), float(Psi)


def test_eq13_eq14_eq15_confirmed(config):
    # (9)-(10) in (5)-(6) with the lattice sums: a plane wave makes the pair sums
    # sum_j (e^{ik zeta} - 1) sin(zeta) W = 2 i Psi and sum_j (e^{ik zeta}-1)(1+cos zeta) W = -2 Phi
    # (checked numerically on a ring), which turns (11)-(12) into the right-hand sides of (13)-(14).
    n, h, k = 40, 2 * math.pi / 40, 3
    Phi, Psi = _mode_sums_numeric(k, n, h)
    zs = 2 * np.pi * np.arange(1, n) / n
    W = np.exp(-2 * (1 - np.cos(zs)) / h**2) / (np.pi * h**2)
    assert abs(np.sum((np.exp(1j * k * zs) - 1) * np.sin(zs) * W) - 2j * Psi) < 1e-9 * abs(Psi)
    assert abs(np.sum((np.exp(1j * k * zs) - 1) * (1 + np.cos(zs)) * W) + 2 * Phi) < 1e-9 * Phi
    w, A, B, g, Ph, Ps = sp.symbols("omega A B g Phi Psi")
    Fr = -sp.Rational(1, 2) * g * (I * w * B) * (2 * I * Ps)     # (11) on the mode
    Fphi = sp.Rational(1, 2) * g * (I * w * B) * (-2 * Ph)       # (12) on the mode
    eq13 = sp.expand((-w**2 - 3) * A - 2 * I * w * B - Fr)
    eq14 = sp.expand(-w**2 * B + 2 * I * w * A - Fphi)
    assert sp.expand(eq13 - ((-w**2 - 3) * A - 2 * I * w * B - g * B * w * Ps)) == 0
    assert sp.expand(eq14 - (-w**2 * B + 2 * I * w * A + g * B * I * w * Ph)) == 0
    M = sp.Matrix([[sp.diff(eq13, A), sp.diff(eq13, B)], [sp.diff(eq14, A), sp.diff(eq14, B)]])
    quartic = sp.expand(M.det())
    printed15 = w**3 - I * g * Ph * w**2 + (2 * I * g * Ps - 1) * w - 3 * I * g * Ph
    quotient, remainder = sp.div(quartic, w, w)
    assert remainder == 0  # one root is omega = 0
    assert sp.simplify(sp.expand(quotient + printed15)) == 0 or sp.simplify(
        sp.expand(quotient - printed15)) == 0
    for cid in ("eq13", "eq14", "eq15"):
        assert ledger_verdict(cid, config) == "confirmed", cid


@pytest.mark.parametrize("branch, printed", [
    ("eq16", lambda g, Ph, Ps: I * g * (2 * Ph - Ps)),
    ("eq17", lambda g, Ph, Ps: I * g * (2 * Ph + Ps)),
    ("eq18", lambda g, Ph, Ps: -3 * I * g * Ph),
])
def test_eq16_eq17_eq18_first_order_roots_confirmed(branch, printed, config):
    # first-order perturbation of the roots 1, -1, 0 of (15) in g, by implicit differentiation
    w, g, Ph, Ps = sp.symbols("omega g Phi Psi")
    P = w**3 - I * g * Ph * w**2 + (2 * I * g * Ps - 1) * w - 3 * I * g * Ph
    w0 = {"eq16": 1, "eq17": -1, "eq18": 0}[branch]
    dw_dg = (-sp.diff(P, g) / sp.diff(P, w)).subs({w: w0, g: 0})
    assert sp.simplify(dw_dg * g - printed(g, Ph, Ps)) == 0
    assert ledger_verdict(branch, config) == "confirmed"


def test_eq19_long_wavelength_phi_is_four_times_too_large(config):
    # direct 30-digit sum on a well-resolved ring (h = 8 dTheta, hk = 0.05) against the
    # printed k^2 h / (sqrt(pi) dTheta); the sum converges to a quarter of it.
    n = 4000
    dtheta = 2 * math.pi / n
    h = 8 * dtheta
    k = round(0.05 / h)
    Phi, _ = _mode_sums_numeric(k, n, h)
    printed = k**2 * h / (math.sqrt(math.pi) * dtheta)
    ratio = Phi / printed
    # corrections are O((hk)^2) ~ 3e-3 and exp(-pi^2 (h/dTheta)^2)-small lattice terms
    assert abs(ratio - 0.25) < 0.01, ratio
    assert ledger_verdict("eq19", config) == "corrected"
    assert ledger_verdict("eq20", config) == "corrected"
    # the ledger's corrected forms are the printed ones times the quarter measured above
    from ringtheory.claims import get_claim_function

    kk, hh, dT, al, cc, ep = sp.symbols("k h DeltaTheta alpha c epsilon", positive=True)
    loc = {"k": kk, "h": hh, "DeltaTheta": dT, "alpha": al, "c": cc, "epsilon": ep}
    quarter = sp.Rational(round(1 / ratio), 1) ** -1
    printed_19 = kk**2 * hh / (sp.sqrt(sp.pi) * dT)
    printed_20 = -6 * al * I * cc / (ep * sp.sqrt(sp.pi) * dT) * (hh * kk) ** 2
    for cid, printed_form in (("eq19", printed_19), ("eq20", printed_20)):
        toolkit = sp.sympify(get_claim_function(cid)(config).toolkit_value, locals=loc)
        assert sp.simplify(toolkit - quarter * printed_form) == 0, (cid, toolkit)


# --------------------------------------------------------------------------------------
# section 1: eq. (2), the small-t form of the Green's-function solution
# --------------------------------------------------------------------------------------

def test_eq2_prefactor_is_one_over_sqrt_12_pi_nu_t(config):
    # exact solution (the paper's first display) by 30-digit quadrature at a small time,
    # against (2) as printed, 1/(r^{3/4} sqrt(pi) 12 nu t), and the asymptotic form of
    # I_{1/4} carried through, 1/(r^{3/4} sqrt(12 pi nu t)).
    r0, l, r1, r2, nu = map(mpmath.mpf, ("0.85", "0.025", "0.80", "0.90", "2.5e-4"))
    t, r = mpmath.mpf("0.5"), mpmath.mpf("0.85")
    with mpmath.workdps(30):
        T = 6 * nu * t
        exact = mpmath.quad(lambda rp: rp ** mpmath.mpf(1.25) * mpmath.exp(-((rp - r0) / l) ** 2)
                            * mpmath.exp(-(r**2 + rp**2) / (2 * T)) * mpmath.besseli(0.25, rp * r / T),
                            [r1, r0, r2]) / (r ** mpmath.mpf(0.25) * T)
        integral = mpmath.quad(lambda rp: rp ** mpmath.mpf(0.75) * mpmath.exp(-((rp - r0) / l) ** 2)
                               * mpmath.exp(-(rp - r) ** 2 / (12 * nu * t)), [r1, r0, r2])
        printed = integral / (r ** mpmath.mpf(0.75) * mpmath.sqrt(mpmath.pi) * 12 * nu * t)
        corrected = integral / (r ** mpmath.mpf(0.75) * mpmath.sqrt(12 * mpmath.pi * nu * t))
    # the asymptotic I_{1/4} error is O(1/x), x = r r'/(6 nu t) ~ 1e3 here
    assert abs(corrected / exact - 1) < 2e-3
    assert abs(printed / exact - 1) > 0.5
    assert ledger_verdict("eq2", config) == "corrected"


def test_A4_reduction_and_k0_force_corrected(config):
    # "Since 0 < zeta << 1 we can neglect the first term": both terms of (A4) are O(zeta^2)
    # for a mode (sigma_j - sigma_i ~ i k zeta B), so zeta << 1 does not justify the drop;
    # and with the first term kept a uniform expansion (k = 0) feels a radial force.
    z, A, B, k = sp.symbols("zeta A B k", positive=True)
    dropped = 2 * A * (1 - sp.cos(z))                          # (qdot_i + qdot_j)(1 - cos z), qdot = A
    kept = (sp.exp(I * k * z) - 1) * B * sp.sin(z)             # (sigma_j' - sigma_i') sin z
    ratio = sp.limit(dropped / kept, z, 0)
    assert sp.simplify(ratio - A / (I * k * B)) == 0           # finite: not small in zeta
    s1, (qi, si, qj, sj, t, zz) = _pair_s_linear()
    uniform = s1.subs({qj: qi, sj: si}).doit()
    assert sp.simplify(uniform - 2 * qi.diff(t) * (1 - sp.cos(zz))) == 0  # != 0 for k = 0
    assert ledger_verdict("A4_reduction", config) == "corrected"
    assert ledger_verdict("k0_force", config) == "corrected"
    # the verdicts are computed: had the paper printed the toolkit's forms, both rows would
    # confirm them, and the k = 0 force the ledger reports is -g Phi_q(0) != 0
    from ringtheory import checks

    for cid in ("A4_reduction", "k0_force"):
        row = checks.get(cid)
        d = row.derived()
        assert row.evaluate(derived=d, printed=d).verdict == "confirmed", cid
    k0 = checks.result("k0_force").data
    n, h = k0["n"], k0["h"]
    zeta = 2 * np.pi * np.arange(1, n) / n
    r2 = 2 * (1 - np.cos(zeta))
    phi_q0 = np.sum((1 - np.cos(zeta)) * np.exp(-r2 / h**2) / (np.pi * h**2))
    assert k0["full"] == pytest.approx(-k0["g"] * phi_q0, rel=1e-9)


ANNULUS_IDS = ("fig1", "nu_alpha_h_c_over_8", "inner_edge_onset")
#: the annulus set-up claims (tests/test_claims_annulus_setup.py runs them)
SETUP_IDS = ("annulus_torque", "annulus_setup_variants", "inner_edge_mechanism",
             "breakup_kernel_cut")   # (tests/test_claims_annulus_cut.py runs the last)


def test_quick_ledger_runs(tmp_path):
    """The whole quick ledger, as `ringtheory paper` runs it, except that the three annulus
    claims run in the tiny configuration: their quick runs go to 12 revolutions at r1
    (about a minute of CPU on their own), which the slow-marked test below covers.

    Run alone with ``python -m pytest tests/test_paper.py::test_quick_ledger_runs``.
    """
    import json

    from ringtheory import paper
    from ringtheory.claims import REGISTRY
    from ringtheory.claims.annulus import fig1_verdict, inner_edge_verdict

    out = tmp_path / "report"
    others = [cid for cid, _, _ in REGISTRY if cid not in ANNULUS_IDS + SETUP_IDS]
    args = ["--out", str(out), "--quiet"] + [a for cid in others for a in ("--only", cid)]
    assert paper.main(args) == 0
    doc = json.loads((out / "ledger.json").read_text())
    assert doc["meta"]["mode"] == "quick" and doc["meta"]["engine"] == "serial"
    entries = doc["claims"]
    ids = {e["id"]: e for e in entries}
    required = {"eq2", "eq5", "eq6", *(f"eq{n}" for n in range(11, 21)), "tau_nu",
                "period_5.4", "ring_onset", "double_ring_2h", "fig2"}
    assert required <= set(ids)
    for e in entries:
        assert set(e) - {"data"} == {"id", "claim", "paper_value", "toolkit_value", "verdict",
                                     "evidence", "falsifiable", "mutation"}
        assert e["verdict"] in ("confirmed", "corrected", "not reproduced")
    # whether each rule can fail: epsilon_4_9 cannot (an inversion), and it is not counted
    # among the confirmations; every other claim of this run states its mutation
    assert ids["epsilon_4_9"]["falsifiable"] is False
    assert doc["meta"]["summary"]["cannot fail"] == sum(
        e["falsifiable"] is False and e["verdict"] == "confirmed" for e in entries) >= 1
    assert doc["meta"]["summary"]["confirmed"] == sum(
        e["falsifiable"] is not False and e["verdict"] == "confirmed" for e in entries)
    for cid in ("ring_growth_sph", "ring_onset", "fig2", "double_ring_2h", "fig1_reynolds"):
        assert ids[cid]["falsifiable"] is True, cid
        assert ids[cid]["mutation"].startswith("flips it: "), cid
    md = (out / "ledger.md").read_text()
    assert "## Falsifiability" in md and "| epsilon_4_9 | confirmed | **false**" in md
    # every SPH claim carries the numbers behind its verdict in the ledger itself
    for cid in ("ring_growth_sph", "ring_onset", "fig2", "double_ring_2h"):
        assert ids[cid].get("data"), cid
    dr = ids["double_ring_2h"]["data"]
    assert {r["smoothing"] for r in dr["rows"]} == {"fixed"}
    assert {r["smoothing"] for r in dr["rows_adaptive"]} == {"adaptive"}
    # the adaptive runs straddle 2h, as the fixed ones do
    seps = [r["separation_h"] for r in dr["rows_adaptive"]]
    assert min(seps) < 2 < max(seps)
    # each of these is re-obtained independently in tests/test_claims_*.py and above
    expected = {"period_5.4": "confirmed", "tau_nu": "corrected", "eq2": "corrected",
                "eq19": "corrected", "eq20": "corrected", "eq15": "confirmed",
                "ring_growth_sph": "confirmed", "ring_onset": "confirmed", "fig2": "not reproduced",
                "double_ring_2h": "not reproduced"}
    assert {k: ids[k]["verdict"] for k in expected} == expected
    for png in ("fig2_ring.png", "ring_growth_rates.png"):
        assert (out / png).stat().st_size > 0
    # resume: a second run recomputes nothing and gives the same ledger
    assert paper.main(args) == 0
    assert json.loads((out / "ledger.json").read_text())["claims"] == entries

    # the annulus claims, tiny: every code path, and the verdicts recomputed from the data
    tiny = tmp_path / "tiny"
    targs = ["--out", str(tiny), "--quiet", "--tiny"] + [a for cid in ANNULUS_IDS
                                                          for a in ("--only", cid)]
    assert paper.main(targs) == 0
    # the verdicts recomputed by the rules from ledger.json's data alone
    ledger = {e["id"]: e for e in json.loads((tiny / "ledger.json").read_text())["claims"]}
    for cid, rule in (("fig1", lambda d: fig1_verdict(d["series"])[0]),
                      ("inner_edge_onset", lambda d: inner_edge_verdict(d["series"]))):
        entry = ledger[cid]
        for x in entry["data"]["series"]:
            assert {"n_rings", "smoothing", "h_over_dr", "t", "l1",
                    "breakup_revolutions"} <= set(x)
            assert (x["h_over_dr"] is None) == (x["smoothing"] == "adaptive")
        assert rule(entry["data"]) == entry["verdict"]
    assert len({x["n_rings"] for x in ledger["fig1"]["data"]["series"]}) >= 2  # the scaling
    for png in ("fig1_annulus.png", "annulus_l1.png", "annulus_resolution.png",
                "annulus_inner_edge.png", "annulus_breakup_xy.png"):
        assert (tiny / png).stat().st_size > 0


@pytest.mark.slow
def test_quick_ledger_annulus_claims(tmp_path):
    """The annulus claims of the quick ledger (7-ring runs to 12 revolutions at r1; a few
    minutes): verdicts re-obtained independently in tests/test_claims_annulus.py."""
    import json

    from ringtheory import paper

    out = tmp_path / "report"
    assert paper.main(["--out", str(out), "--quiet"]
                      + [a for cid in ANNULUS_IDS for a in ("--only", cid)]) == 0
    ids = {e["id"]: e for e in json.loads((out / "ledger.json").read_text())["claims"]}
    assert {k: ids[k]["verdict"] for k in ANNULUS_IDS} == {
        "fig1": "not reproduced", "nu_alpha_h_c_over_8": "confirmed",
        "inner_edge_onset": "not reproduced"}
