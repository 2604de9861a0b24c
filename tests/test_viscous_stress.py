"""The continuum limit of the SPH viscous force (ringtheory.viscous_stress), checked against
independent quadratures and against the older route in ringtheory.linear."""
import math

import mpmath as mp
import numpy as np
import pytest

from ringtheory import viscous_stress as VS


def test_fourth_moment_factor_matches_quadrature():
    # f(e) = int_0^inf u^2/(u+e) e^-u du, and the cut form / (1 - e^-S): mpmath at 30 digits
    mp.mp.dps = 30
    for e in (1e-4, 0.01, 0.1, 1.0):
        ref = mp.quad(lambda u: u**2 / (u + e) * mp.exp(-u), [0, 1, mp.inf])
        assert VS.viscosity_factor(e) == pytest.approx(float(ref), rel=1e-13)
        for R in (2.0, 3.5, 4.0):
            S = R * R
            cut = mp.quad(lambda u: u**2 / (u + e) * mp.exp(-u), [0, 1, S]) / (1 - mp.exp(-S))
            assert VS.viscosity_factor(e, support=R) == pytest.approx(float(cut), rel=1e-12)
    assert VS.viscosity_factor(0.0) == 1.0
    assert VS.viscosity_factor(0.0, support=3.5) == pytest.approx(
        (1 - (1 + 12.25) * math.exp(-12.25)) / (1 - math.exp(-12.25)), rel=1e-14)


def test_the_printed_factor_at_the_default_softening():
    # the brief's 0.9904 at eta^2 = 0.01 h^2
    assert VS.viscosity_factor(0.01) == pytest.approx(0.99041, abs=5e-6)


def test_force_is_nu_lap_plus_two_nu_grad_div():
    import sympy as sp

    out = VS.continuum_force()
    s = VS.stress_symbols()
    assert out["linear_force"] == (0, 0)
    assert sp.simplify(out["zeta"] - 2 * out["nu"]) == 0
    assert sp.simplify(out["zeta_3d"] - sp.Rational(5, 3) * out["nu"]) == 0
    assert sp.simplify(out["nu"].subs(s["e"], 0)
                       - s["alpha"] * s["c"] * s["h"] / 8) == 0
    # the angular fourth moment is isotropic: (pi/4)(d_ab d_cd + d_ac d_bd + d_ad d_bc)
    for (a, b, c, d), val in out["fourth_moment"].items():
        iso = (a == b) * (c == d) + (a == c) * (b == d) + (a == d) * (b == c)
        assert sp.simplify(val - sp.pi / 4 * iso) == 0


def test_agrees_with_the_momentum_route_of_linear():
    import sympy as sp

    from ringtheory import linear

    old = linear.continuum_viscosity(with_eta=False)
    new = VS.continuum_force()
    s, t = VS.stress_symbols(), old["symbols"]
    sub = {s["alpha"]: t["alpha"], s["c"]: t["c"], s["h"]: t["h"], s["e"]: 0}
    assert sp.simplify(new["nu"].subs(sub) - old["nu"]) == 0
    # linear's zeta_bulk is the coefficient of grad div v, this module's 2D zeta
    assert sp.simplify(new["zeta"].subs(sub) - old["zeta_bulk"]) == 0


def test_stress_convention_divergence_gives_the_force():
    # div of Sigma nu (grad v + grad v^T - I div v) + Sigma zeta I div v, constant Sigma
    import sympy as sp

    x, y, nu, zeta = sp.symbols("x y nu zeta")
    vx, vy = sp.Function("vx")(x, y), sp.Function("vy")(x, y)
    g = sp.Matrix([[vx.diff(x), vx.diff(y)], [vy.diff(x), vy.diff(y)]])   # g[a, b] = d_b v_a
    div = vx.diff(x) + vy.diff(y)
    for conv, z, trace in (("2d", zeta, 1), ("3d", zeta - nu / 3, sp.Rational(2, 3))):
        sig = nu * (g + g.T - trace * div * sp.eye(2)) + z * div * sp.eye(2)
        f = [sig[a, 0].diff(x) + sig[a, 1].diff(y) for a in range(2)]
        lap = [vx.diff(x, 2) + vx.diff(y, 2), vy.diff(x, 2) + vy.diff(y, 2)]
        gd = [div.diff(x), div.diff(y)]
        for a in range(2):
            assert sp.simplify(f[a] - nu * lap[a] - zeta * gd[a]) == 0, conv


def test_wave_rates_small_k_and_finite_k():
    nu = VS.sph_viscosity(1.0, 1.0, 1.0)
    gt, gl = VS.wave_damping_rates(1e-3, 1.0, 1.0, 1.0)
    assert gt / (nu * 1e-6) == pytest.approx(1.0, rel=1e-6)
    assert gl / (3 * nu * 1e-6) == pytest.approx(1.0, rel=1e-6)
    # finite k against a direct 2D quadrature of (2 alpha c / h) int x^2 (1 - cos k y) w
    from scipy import integrate

    k, h, e2 = 0.7, 1.0, 0.01

    def w(r):
        return np.exp(-r * r / h**2) / (np.pi * h**2 * (r * r + e2))

    for wave, gam in zip(("shear", "compression"), VS.wave_damping_rates(k, 1.0, 1.0, h)):
        def f(th, r):
            xx, yy = r * np.cos(th), r * np.sin(th)
            ph = yy if wave == "shear" else xx
            return 2.0 * xx * xx * (1 - np.cos(k * ph)) * w(r) * r

        ref, _ = integrate.dblquad(f, 0, 12.0, 0, 2 * np.pi, epsabs=1e-13, epsrel=1e-11)
        assert gam == pytest.approx(ref, rel=1e-8), wave
    # the leading finite-k corrections at eta = 0: 1 - (kh)^2/12, 1 - 5 (kh)^2/36
    kh = 0.05
    gt, gl = VS.wave_damping_rates(kh, 1.0, 1.0, 1.0, eta2=0.0)
    assert gt / (kh**2 / 8) - 1 == pytest.approx(-kh**2 / 12, rel=1e-3)
    assert gl / (3 * kh**2 / 8) - 1 == pytest.approx(-5 * kh**2 / 36, rel=1e-3)


def test_sound_speed_inverts_the_viscosity():
    c = VS.sound_speed_for(2.5e-4, 1.0, 0.00714, support=3.5)
    assert VS.sph_viscosity(1.0, c, 0.00714, support=3.5) == pytest.approx(2.5e-4, rel=1e-14)
    assert c * 1.0 * 0.00714 / 8 / 2.5e-4 == pytest.approx(1 / 0.990349, rel=1e-5)


@pytest.mark.parametrize("call", [
    lambda: VS.viscosity_factor(-0.1), lambda: VS.viscosity_factor(float("nan")),
    lambda: VS.viscosity_factor(0.01, support=0.0), lambda: VS.sph_viscosity(1.0, 1.0, -1.0),
    lambda: VS.sph_viscosity(1.0, float("inf"), 1.0), lambda: VS.sph_viscosity(1, 1, 1, eta2=-1),
    lambda: VS.sph_bulk_viscosity(1.0, 1.0, 1.0, convention="1d"),
    lambda: VS.sound_speed_for(0.0, 1.0, 1.0), lambda: VS.wave_damping_rates(0.0, 1, 1, 1),
])
def test_bad_input(call):
    with pytest.raises(ValueError):
        call()
