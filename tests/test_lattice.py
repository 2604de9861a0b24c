"""Lattice sums Phi, Psi, epsilon of the discrete ring (paper section 2, (13)-(20)).

Every reference value comes from an independent route computed here: the 2D
SPH pair force itself, mpmath at 40 digits, the Bessel closed form, SymPy.
"""
import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from ringtheory import lattice as L


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


def _mp_sums(k, n, h, eta2=0.0, dps=40):
    """Direct sums after (14) in mpmath (independent precision, cos/sin as printed)."""
    with mpmath.workdps(dps):
        h = mpmath.mpf(h)
        phi = psi = mpmath.mpf(0)
        for j in range(1, n):
            z = 2 * mpmath.pi * j / n
            r2 = 2 * (1 - mpmath.cos(z))
            w = mpmath.exp(-r2 / h**2) / (mpmath.pi * h**2)
            if eta2:
                w *= r2 / (r2 + mpmath.mpf(eta2))
            phi += (1 - mpmath.cos(k * z)) * (1 + mpmath.cos(z)) * w / 2
            psi += mpmath.sin(k * z) * mpmath.sin(z) * w / 2
        return float(phi), float(psi)


def sums_from_sph_force(k, n, h, eta2, alpha=0.07, c=0.05):
    r"""Brute-force route to (Phi, Psi): the 2D SPH viscous pair force on particle 0.

    The unperturbed ring (ring units, Omega = 1) with tangential velocity
    perturbations sigma'_j = cos(k Theta_j) (for Phi) and sin(k Theta_j) (for Psi);
    F_0 = sum_j (m_j/rho_j) alpha c h [v_0j.r_0j/(r_0j^2+eta^2)] grad_0 W_0j with plain
    2-vectors, grad W = -2 r W/h^2 and m/rho = h^2/epsilon; then F_phi = -g Phi and
    F_r = -g Psi (from (11), (12) with g = 2 alpha c h/epsilon).  A pair loop, for small n.
    """
    k = np.atleast_1d(np.asarray(k))
    eps = 0.5  # any positive value: it cancels between m/rho and g
    g = 2 * alpha * c * h / eps
    theta = 2 * np.pi * np.arange(n) / n
    pos = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    tang = np.stack([-np.sin(theta), np.cos(theta)], axis=1)
    phi = np.empty(k.shape)
    psi = np.empty(k.shape)
    for idx, kv in enumerate(k):
        out = []
        for pert in (np.cos(kv * theta), np.sin(kv * theta)):
            vel = tang * (1.0 + pert)[:, None]   # F is linear in the velocities
            force = np.zeros(2)
            for j in range(1, n):
                rij = pos[0] - pos[j]
                r2 = rij @ rij
                W = math.exp(-r2 / h**2) / (math.pi * h**2)
                gradW = -2.0 * rij / h**2 * W
                vij = (vel[0] - vel[j]) - (tang[0] - tang[j])
                force += (h**2 / eps) * alpha * c * h * (vij @ rij) / (r2 + eta2) * gradW
            out.append(force)
        f_cos, f_sin = out
        # particle 0 sits at theta = 0: radial = x, azimuthal = y
        phi[idx] = -f_cos[1] / g
        psi[idx] = -f_sin[0] / g
    return phi, psi


# ------------------------------------------------------------------ exact sums
@pytest.mark.parametrize("n", [7, 16, 40])
@pytest.mark.parametrize("h_over_dtheta", [0.5, 1.3, 3.0])
@pytest.mark.parametrize("eta2_over_h2", [0.0, 0.01, 1.0])
def test_sums_equal_sph_pair_force(n, h_over_dtheta, eta2_over_h2):
    # the brute-force 2D SPH viscous force (vectors, pair loop, eta kept) on a ring
    # with tangential velocity perturbations must give F_phi = -g Phi, F_r = -g Psi;
    # both are the same finite sum in double precision, so 1e-12 relative is round-off
    h = h_over_dtheta * 2 * np.pi / n
    eta2 = eta2_over_h2 * h**2
    k = np.arange(-n, 2 * n)
    phi, psi = L.lattice_sums(k, n, h, eta2=eta2)
    phi_f, psi_f = sums_from_sph_force(k, n, h, eta2)
    assert _rel(phi, phi_f) < 1e-12, (n, h_over_dtheta, _rel(phi, phi_f))
    assert _rel(psi, psi_f) < 1e-12, (n, h_over_dtheta, _rel(psi, psi_f))


@pytest.mark.parametrize("k,n,hr,eta2_over_h2", [
    (1, 2000, 4.0, 0.0),       # tiny Phi (~h^2 of the weights): tests the cancellation-free form
    (3, 200, 0.79, 0.0),
    (100, 200, 0.79, 0.01),
    (57, 113, 2.0, 0.0),
    (5, 12, 0.3, 0.0),
    (-4, 30, 1.0, 0.5),
])
def test_sums_against_mpmath(k, n, hr, eta2_over_h2):
    # 40-digit reference; double precision with the reduced (k j mod n) angles
    # keeps ~1e-13 relative even for the smallest sums
    h = hr * 2 * np.pi / n
    phi, psi = L.lattice_sums(k, n, h, eta2=eta2_over_h2 * h**2)
    mphi, mpsi = _mp_sums(k, n, h, eta2_over_h2 * h**2)
    assert abs(phi - mphi) <= 1e-12 * abs(mphi), (phi, mphi)
    # Psi can vanish by symmetry (k = n/2): absolute round-off floor set by the Phi scale
    assert abs(psi - mpsi) <= 1e-12 * abs(mpsi) + 1e-14 * abs(mphi), (psi, mpsi)


def test_symmetries_and_period():
    n, h = 50, 0.2
    k = np.arange(-120, 121)
    phi, psi = L.lattice_sums(k, n, h)
    phi_p, psi_p = L.lattice_sums(k + n, n, h)
    assert np.array_equal(phi, phi_p) and np.array_equal(psi, psi_p)          # period n, exactly
    phi_m, psi_m = L.lattice_sums(-k, n, h)
    np.testing.assert_allclose(phi_m, phi, rtol=1e-13)
    np.testing.assert_allclose(psi_m, -psi, rtol=1e-13, atol=1e-13 * np.abs(psi).max())
    p0, q0 = L.lattice_sums(0, n, h)
    assert p0 == 0.0 and q0 == 0.0                                            # printed after (14)
    assert np.all(phi >= 0)
    # shapes follow k
    p2, q2 = L.lattice_sums(np.arange(6).reshape(2, 3), n, h)
    assert p2.shape == (2, 3) and q2.shape == (2, 3)
    assert np.ndim(L.lattice_sums(3, n, h)[0]) == 0


@pytest.mark.parametrize("n,hr", [(5, 0.4), (40, 1.0), (200, 0.79), (333, 2.5)])
def test_sum_rules(n, hr):
    h = hr * 2 * np.pi / n
    k = np.arange(n)
    phi, psi = L.lattice_sums(k, n, h)
    # (1 - cos z)(1 + cos z) = sin^2 z: Phi(1) = Psi(1) exactly, for every ring
    assert math.isclose(phi[1], psi[1], rel_tol=1e-13)
    # sum over k of Psi vanishes (sum_k sin(k z_j) = 0 for every j)
    assert abs(psi.sum()) < 1e-12 * np.abs(psi).sum()
    # sum over k of Phi = (n/2) sum_j (1 + cos z_j) W_j; reference from the Bessel
    # closed form: sum_{j=0}^{n-1} (1 + cos z_j) e^{-r_j^2/h^2} = n (It0 + It1), minus j = 0
    x = 2 / h**2
    ref = n / 2 * (n * (L._aliased_ive(0, n, x) + L._aliased_ive(1, n, x)) - 2) / (np.pi * h**2)
    assert math.isclose(phi.sum(), float(ref), rel_tol=1e-11), (phi.sum(), ref)


# ------------------------------------------------------------------ epsilon
@pytest.mark.parametrize("n,hr", [(3, 0.3), (200, 0.79), (200, 3.0), (1000, 0.5)])
def test_ring_epsilon(n, hr):
    h = hr * 2 * np.pi / n
    with mpmath.workdps(40):
        ref = float(sum(mpmath.exp(-2 * (1 - mpmath.cos(2 * mpmath.pi * j / n)) / mpmath.mpf(h) ** 2)
                        for j in range(n)) / mpmath.pi)
    eps = L.ring_epsilon(n, h)
    assert math.isclose(eps, ref, rel_tol=1e-13)
    assert math.isclose(L.ring_epsilon_bessel(n, h), ref, rel_tol=1e-12)


def test_epsilon_four_ninths():
    # h at which epsilon = 4/9 for the paper's n = 200; the continuum estimate
    # eps = h/(sqrt(pi) dTheta) (independent, self term not separated) gives
    # h/dTheta = 4 sqrt(pi)/9 = 0.788; the discrete sum differs from it by the
    # aliasing term ~ 2 exp(-pi^2 (h/dTheta)^2) ~ 0.5 %
    n = 200
    h = L.h_for_epsilon(n)
    assert math.isclose(L.ring_epsilon(n, h), 4 / 9, rel_tol=1e-12)
    hr = h / (2 * np.pi / n)
    assert abs(hr / (4 * math.sqrt(math.pi) / 9) - 1) < 0.01, hr
    with pytest.raises(ValueError, match="epsilon"):
        L.h_for_epsilon(n, 0.3)          # below the self term 1/pi


# ------------------------------------------------------------------ closed forms
def test_product_to_sum_identities_symbolic():
    forms = L.bessel_sums_symbolic()
    s = L.symbols()
    k, z = s["k"], s["zeta"]
    for lhs, rhs in (((1 - sp.cos(k * z)) * (1 + sp.cos(z)), forms["phi_weight"]),
                     (sp.sin(k * z) * sp.sin(z), forms["psi_weight"])):
        assert sp.simplify(sp.expand_trig(sp.expand(lhs - rhs))) == 0
        # and numerically at a few integer k, all zeta (guards against a vacuous simplify)
        f = sp.lambdify((k, z), lhs - rhs)
        zz = np.linspace(0, 2 * np.pi, 17)
        for kv in (1, 2, 7):
            assert np.max(np.abs(f(kv, zz))) < 1e-14


@pytest.mark.parametrize("m,n,x", [(0, 5, 3.0), (3, 7, 0.5), (4, 12, 40.0), (11, 12, 9.0)])
def test_aliasing_identity_mpmath(m, n, x):
    # sum_{j=0}^{n-1} e^{x cos z_j} cos(m z_j) = n sum_p I_{m + p n}(x), at 30 digits
    with mpmath.workdps(30):
        lhs = sum(mpmath.exp(x * mpmath.cos(2 * mpmath.pi * j / n)) * mpmath.cos(2 * mpmath.pi * m * j / n)
                  for j in range(n))
        # |p| <= 8: I_{|m + p n|}(x) has fallen below 1e-40 of I_m by then for these (n, x)
        rhs = n * sum(mpmath.besseli(abs(m + p * n), x) for p in range(-8, 9))
        assert abs(lhs - rhs) < mpmath.mpf(10) ** -25 * abs(lhs)
    # and the float implementation of the aliased e^{-x} I sum used by lattice_sums_bessel
    assert math.isclose(float(L._aliased_ive(m, n, x)), float(rhs * mpmath.exp(-x) / n), rel_tol=1e-13)


@pytest.mark.parametrize("n", [6, 40, 200, 1001])
@pytest.mark.parametrize("hr", [0.25, 0.79, 1.5, 4.0])
def test_bessel_closed_form_equals_sums(n, hr):
    # exact identity (aliasing sum): only round-off separates the two.  The Bessel
    # form is a difference of terms of size (n / (pi h^2)) It_0 (it carries the
    # self term j = 0, which cancels), so its floor is ~1e-13 of that scale (five ive
    # values, each good to a few 1e-15, times n); for h << dTheta that scale exceeds
    # Phi by ~exp(dTheta^2/h^2) and digits are lost
    h = hr * 2 * np.pi / n
    k = np.arange(0, n + 1)
    phi, psi = L.lattice_sums(k, n, h)
    pb, qb = L.lattice_sums_bessel(k, n, h)
    floor = 1e-13 * n / (np.pi * h**2) * float(L._aliased_ive(0, n, 2 / h**2))
    np.testing.assert_allclose(pb, phi, rtol=1e-11, atol=floor)
    np.testing.assert_allclose(qb, psi, rtol=1e-11, atol=floor)


def test_continuum_limit_approached_as_h_over_dtheta_grows():
    # continuum (p = 0) form vs the exact discrete sums: the error is the aliasing
    # term, ~exp(-(h n/2)^2/4) at k = n/2, so it must fall fast with h/dTheta
    n = 200
    errs = []
    for hr in (0.5, 1.0, 1.5, 2.0, 3.0, 4.0):
        h = hr * 2 * np.pi / n
        k = np.arange(0, n // 2 + 1)
        phi, psi = L.lattice_sums(k, n, h)
        pc, qc = L.lattice_sums_bessel(k, n, h, aliases=False)
        errs.append(max(_rel(pc, phi), _rel(qc, psi)))
        # leading alias at the worst k: e^{-x} I_{n/2-1}(x) / (e^{-x} I_0(x)) ~ exp(-(pi hr)^2 (1-2/n)^2 / 4),
        # times a prefactor of order ten (the orders k, k +- 1 each alias); round-off floor 1e-13
        bound = 30 * math.exp(-((np.pi * hr * (1 - 2 / n)) ** 2) / 4) + 1e-13
        assert errs[-1] < bound, (hr, errs[-1], bound)
    assert all(b < a for a, b in zip(errs[:-2], errs[1:-1])), errs
    assert errs[0] > 0.1          # at h = dTheta/2 the continuum form is badly wrong
    assert errs[-1] < 1e-10


@pytest.mark.parametrize("hk", [0.2, 1.0, 3.0])
def test_local_limit_small_h(hk):
    # h -> 0 with h/dTheta = 4 fixed: exact sums -> local continuum forms at fixed hk;
    # curvature corrections are O(h^2) (h = 1.3e-3 here, so ~1e-5 relative, with margin)
    n = 20000
    h = 4 * 2 * np.pi / n
    k = int(round(hk / h))
    phi, psi = L.lattice_sums(k, n, h)
    pl, ql = L.lattice_sums_local(k, n, h)
    assert abs(phi / pl - 1) < 1e-4, (phi, pl)
    assert abs(psi / ql - 1) < 1e-4, (psi, ql)


def test_derived_19_symbolic_and_against_printed():
    s = L.symbols()
    derived = L.derived_phi_19()
    printed = L.printed_phi_19()
    # the paper's recipe gives k^2 h / (4 sqrt(pi) dTheta): 1/4 of the printed (19)
    assert sp.simplify(derived - s["k"] ** 2 * s["h"] / (4 * sp.sqrt(sp.pi) * s["dTheta"])) == 0
    assert sp.simplify(derived / printed) == sp.Rational(1, 4)
    # third route: large-x asymptotics of the Bessel continuum form (DLMF 10.40.1)
    asym = L.bessel_asymptotic_phi(1)
    assert sp.simplify(asym - derived.subs(s["dTheta"], 2 * sp.pi / s["n"])) == 0


def test_derived_19_numerically():
    # hk << 1, h << 1, h/dTheta = 4: exact/derived = 1 - (hk)^2/8 + O(h^2) (next term of the
    # local form); the printed (19) is off by the factor 4 (discrepancy stated, not hidden)
    n = 4000
    h = 4 * 2 * np.pi / n
    for k in (2, 5, 10):
        exact, _ = L.lattice_sums(k, n, h)
        derived = L.phi_long_wavelength(k, n, h)
        printed = (k**2 * h / (math.sqrt(math.pi) * 2 * np.pi / n))
        assert abs(exact / derived - (1 - (h * k) ** 2 / 8)) < 1e-4, (k, exact / derived)
        assert abs(exact / printed - 0.25) < 0.01, (k, exact / printed)
    np.testing.assert_allclose(L.phi_long_wavelength([1, 2], 200, 0.03),
                               np.array([1, 4]) * 0.03 / (4 * math.sqrt(math.pi) * 2 * np.pi / 200),
                               rtol=1e-14)


# ------------------------------------------------------------------ stability conditions
def test_stability_continuum_symbolic():
    out = L.stability_continuum_symbolic()
    for name in ("minus", "plus"):
        bracket, decomposition, diff = out[name]
        assert diff == 0
    # monotonicity of I_m in m, on which the proof rests, checked numerically
    import scipy.special as sc
    x = np.geomspace(1e-3, 1e4, 60)
    m = np.arange(0, 60)
    vals = sc.ive(m[:, None], x[None, :])
    assert np.all(np.diff(vals, axis=0) <= 0)


def test_stability_scan_exact_sums():
    # the scan can fail: it lists every (n, h/dTheta, k) with 2 Phi -/+ Psi < 0.
    # Smallest relative margin 1/3 occurs at k = 1 (Phi(1) = Psi(1)) or k = n-1
    scan = L.stability_scan(n_values=(3, 4, 6, 12, 50, 200), h_over_dtheta=(0.1, 0.3, 0.79, 1.5, 5.0, 20.0))
    assert scan["counterexamples"] == []
    assert math.isclose(scan["minus"][0], 1 / 3, rel_tol=1e-9)
    assert math.isclose(scan["plus"][0], 1 / 3, rel_tol=1e-9)
    scan_eta = L.stability_scan(n_values=(12, 50), eta2_over_h2=0.01)
    assert scan_eta["counterexamples"] == []


@settings(max_examples=40, deadline=None)
@given(n=st.integers(3, 300), hr=st.floats(0.05, 30.0), k=st.integers(-1000, 1000))
def test_stability_conditions_random(n, hr, k):
    h = hr * 2 * np.pi / n
    phi, psi = L.lattice_sums(k, n, h)
    tol = 1e-12 * (2 * phi + abs(psi))
    assert 2 * phi - psi >= -tol and 2 * phi + psi >= -tol, (n, hr, k, phi, psi)


# ------------------------------------------------------------------ tau_nu, checks
def test_tau_nu_printed_arithmetic():
    # the printed number 1.178 is reproduced from the printed inputs ...
    tau = L.tau_nu_printed(0.07, 0.05, 4 / 9, 2 * np.pi / 200)
    assert round(tau, 3) == 1.178
    # ... but it is in units of 1/Omega: in rotation periods it is 0.188, not 1.178
    assert round(tau / (2 * np.pi), 3) == 0.188


def test_lattice_sum_checks():
    from ringtheory import checks as registry

    checks = {row.id: registry.result(row.id) for row in registry.section_rows("section2_sums")}
    for cid in ("Phi_Psi", "eq19", "eq20", "stability_2Phi_minus_Psi", "stability_2Phi_plus_Psi",
                "epsilon_4_9", "tau_nu", "continuum_limits", "short_wavelength_fastest"):
        assert cid in checks
    # (19): the direct sum deep in the continuum is a quarter of the printed form (computed
    # here from lattice_sums, independent of the row), so the row's comparison corrects it
    n, h = 2000, 4 * 2 * np.pi / 2000
    phi5, _ = L.lattice_sums(5, n, h)
    assert abs(phi5 / (25 * h / (np.sqrt(np.pi) * 2 * np.pi / n)) - 0.25) < 0.01
    assert checks["eq19"].verdict == "corrected"
    assert checks["eq20"].verdict == "corrected"
    assert checks["tau_nu"].verdict == "corrected"
    assert checks["Phi_Psi"].verdict == "confirmed"
    assert checks["stability_2Phi_minus_Psi"].verdict == "confirmed"
    assert checks["stability_2Phi_plus_Psi"].verdict == "confirmed"
    assert abs(checks["epsilon_4_9"].data["h_over_dtheta"] - 0.784) < 0.01
    assert checks["gamma_small"].data["gamma_fastest"] > 0.1
    # the paper's ring is outside the continuum regime; the straight discrete lattice is not
    assert checks["continuum_limits"].verdict == "not reproduced"
    # the Phi_Psi row's route (the SymPy-linearised pair force) against the brute-force
    # SPH force of this file, n = 40, h = 1.3 dTheta: the same sums to round-off
    k = np.arange(0, 40)
    phi_b, psi_b = sums_from_sph_force(k, 40, 1.3 * 2 * np.pi / 40, 0.0)
    row = registry.get("Phi_Psi").derived()
    assert _rel(row[:40], phi_b) < 1e-12 and _rel(row[40:], psi_b) < 1e-12


@pytest.mark.parametrize("fn", [L.phi_long_wavelength, L.lattice_sums_local, L.lattice_sums_bessel])
def test_bad_input_closed_forms(fn):
    with pytest.raises(ValueError, match="k"):
        fn(0.5, 10, 0.1)
    with pytest.raises(ValueError, match="h"):
        fn(1, 10, 0.0)
    with pytest.raises(ValueError, match="n"):
        fn(1, 2, 0.1)


def test_bad_input_epsilon():
    for args, name in (((2, 0.1), "n"), ((10, 0.0), "h"), ((10, np.nan), "h"), ((10.5, 0.1), "n")):
        with pytest.raises(ValueError, match=name):
            L.ring_epsilon(*args)


# ------------------------------------------------------------------ infinite-lattice (straight line) limit
def test_line_sums_symbolic_p0_is_local_limit():
    s = L.symbols()
    phi_q, psi_q = L.derived_line_sums()
    q = sp.Symbol("q", real=True)
    phi_loc, psi_loc = L.derived_local_sums()
    assert sp.simplify(phi_q.subs(q, 0) - phi_loc) == 0
    assert sp.simplify(psi_q.subs(q, 0) - psi_loc) == 0
    # and the Poisson transform is right: compare with a direct quadrature at one point
    import scipy.integrate as si
    kv, qv, hv, dv = 3.0, 5.0, 0.4, 0.1
    f = sp.lambdify((s["k"], q, s["h"], s["dTheta"]), phi_q)
    ref, _ = si.quad(lambda z: (1 - np.cos(kv * z)) * np.cos(qv * z) * np.exp(-z**2 / hv**2)
                     / (np.pi * hv**2 * dv), -10 * hv, 10 * hv, epsabs=1e-14, epsrel=1e-13)
    assert math.isclose(f(kv, qv, hv, dv), ref, rel_tol=1e-10)


@pytest.mark.parametrize("hr", [0.5, 0.79, 2.0])
def test_line_limit_keeps_discreteness(hr):
    # h << 1 (n = 20000): the straight discrete line matches the exact ring for every k
    # to the curvature correction O(h^2) ~ 1e-8, while the continuum (no aliases) form
    # misses the short waves when h/dTheta is below ~2
    n = 20000
    h = hr * 2 * np.pi / n
    k = np.arange(1, n // 2 + 1)
    phi, psi = L.lattice_sums(k, n, h)
    pl, ql = L.lattice_sums_line(k, n, h)
    assert np.max(np.abs(pl / phi - 1)) < 1e-6
    assert np.max(np.abs(ql - psi)) < 1e-6 * np.max(np.abs(psi))
    pc, _ = L.lattice_sums_local(k, n, h)
    if hr < 1:
        assert np.max(np.abs(pc / phi - 1)) > 0.1


def test_line_limit_error_is_curvature():
    # at fixed h/dTheta the line form's error falls as h^2 (curvature): n x10 -> error /100
    hr = 0.79
    errs = []
    for n in (200, 2000):
        h = hr * 2 * np.pi / n
        k = np.arange(1, n // 2 + 1)
        phi, _ = L.lattice_sums(k, n, h)
        pl, _ = L.lattice_sums_line(k, n, h)
        errs.append(np.max(np.abs(pl / phi - 1)))
    assert 50 < errs[0] / errs[1] < 200, errs


def test_continuum_form_reduces_k():
    # the lattice carries k mod n, so the continuum form is taken at k in (-n/2, n/2]
    n, h = 40, 2.5 * 2 * np.pi / 40
    k = np.arange(1, n)
    pc, qc = L.lattice_sums_bessel(k, n, h, aliases=False)
    np.testing.assert_allclose(pc, pc[::-1], rtol=1e-12)        # Phi(n - k) = Phi(k)
    # Psi(n - k) = -Psi(k), except at k = n/2 where the exact Psi vanishes but the
    # continuum form (taken at +n/2, not averaged with -n/2) does not
    odd = k != n // 2
    np.testing.assert_allclose(qc[odd], -qc[::-1][odd], rtol=1e-12, atol=1e-12 * np.abs(qc).max())
