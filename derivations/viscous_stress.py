"""nu and zeta of the SPH viscous operator: the continuum limit, with the eta^2 factor.

Re-derives the kinematic viscosity of section 2's pair force (Maddison, Murray &
Monaghan 1995; the paper prints nu = alpha h c / 8 and ignores eta) and its bulk
viscosity, which the paper does not give: Taylor expansion of v_j about r_i, the sum
replaced by an integral, the Gaussian kernel's isotropic fourth moment.  Prints the
force nu lap v + zeta grad div v, nu = (alpha h c / 8) f(eta^2/h^2), zeta in the 2D and
the Navier-Stokes (3D-style) conventions, f at the toolkit's eta^2 = 0.01 h^2 and kernel
cuts, the finite-k damping of shear and compression waves; then checks them against the
package's SPH force on periodic lattices (square, the annulus's staggered, hexagonal).

Writes ``viscous_stress_lattice.png``: |nu_measured / nu - 1| and |zeta/nu / 2 - 1| on
each lattice against h/dr.

Run time: about 15 s.  Run:  python derivations/viscous_stress.py [--out DIR]
"""
import argparse
import pathlib
import time

import matplotlib
import sympy as sp

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ringtheory import viscous_stress as VS
from ringtheory.sph import periodic as P

# ------------------------------------------------------------------ setup
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="derivation_output", help="directory for the PNG chart")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
t0 = time.perf_counter()
s = VS.stress_symbols()

# ------------------------------------------------------------------ derive
res = VS.continuum_force()
print("SPH pair force  a_i = sum_j (m_j/rho_ij) alpha c h [v_ij.r_ij/(r_ij^2+eta^2)] grad_i W_ij")
print("(every pair, approaching and receding; rho_ij = (rho_i + rho_j)/2; W Gaussian)")
print("\nContinuum limit, flow v = v0 + G x + H(x,x)/2 about r_i:")
print("  force of the linear part G x :", res["linear_force"])
print("  angular fourth moment int n_a n_b n_c n_d dtheta = (pi/4)(d_ab d_cd + d_ac d_bd + "
      "d_ad d_bc):",
      all(sp.simplify(v - sp.pi / 4 * ((a == b) * (c == d) + (a == c) * (b == d)
                                       + (a == d) * (b == c))) == 0
          for (a, b, c, d), v in res["fourth_moment"].items()))
print("  a_x =", res["force"][0])
print("  a_y =", res["force"][1])
print("\n  a = nu lap v + zeta grad div v with")
print("  nu      =", res["nu"])
print("  zeta    =", res["zeta"], "   (2D: sigma = Sigma nu (grad v + grad v^T - I div v)"
      " + Sigma zeta I div v)")
print("  zeta_3d =", res["zeta_3d"], "   (Navier-Stokes form: ... - (2/3) I div v) + Sigma "
      "zeta_3 I div v)")
print("  zeta / nu =", sp.simplify(res["zeta"] / res["nu"]),
      "  zeta_3d / nu =", sp.simplify(res["zeta_3d"] / res["nu"]))
print("  nu at eta = 0:", sp.simplify(res["nu"].subs(s["e"], 0)), " (the paper's alpha h c / 8)")
print("\n  f(e) = 8 M / h^2, e = eta^2/h^2:", VS.moment_factor_expression())
print("  cut at R = sqrt(S) h, density with the same cut:", VS.moment_factor_expression(True))
for e in (0.0, 0.01, 0.04):
    cuts = ", ".join(f"{R:g} h: {VS.viscosity_factor(e, support=R):.6f}" for R in (3.0, 3.5, 4.0))
    print(f"  f({e:g}) = {VS.viscosity_factor(e):.6f}   cut at {cuts}")
print("  the annulus's c for the asked nu = 2.5e-4 (h = 0.00714, alpha = 1, 3.5 h cut):",
      f"{VS.sound_speed_for(2.5e-4, 1.0, 0.05 * 1.5 / 10.5, support=3.5):.5f}"
      f" (8 nu / (alpha h) = {8 * 2.5e-4 / (0.05 * 1.5 / 10.5):.5f})")

print("\nFinite k (continuum, exact in k): Gamma / (nu k^2) for a shear and (nu + zeta) k^2 for")
print("a compression wave, eta = 0.01 h, uncut; leading terms 1 - (kh)^2/12, 1 - 5 (kh)^2/36 at"
      " eta = 0:")
for kh in (0.1, 0.3, 0.6, 1.0):
    gt, gl = VS.wave_damping_rates(kh, 1.0, 1.0, 1.0)
    nu = VS.sph_viscosity(1.0, 1.0, 1.0)
    print(f"  kh = {kh:4.2f}: shear {gt / (nu * kh**2):.5f}  compression {gl / (3 * nu * kh**2):.5f}")

# ------------------------------------------------------------------ compare with the SPH force
print("\nThe package's SPH force on periodic lattices (3.5 h cut, eta^2 = 0.01 h^2; k -> 0 from")
print("two wavelengths): nu / continuum nu, zeta / nu")
h_values = (1.0, 1.25, 1.5, 2.0, 2.5)
table = {}
for lattice in P.LATTICES:
    rows = []
    for hd in h_values:
        m = P.measure_viscosity(hd, lattice=lattice)
        nu = VS.sph_viscosity(1.0, 1.0, hd, support=3.5)
        rows.append((m["nu"] / nu, m["zeta_over_nu"]))
        print(f"  {lattice:9s} h/dr = {hd:4.2f}: nu {m['nu'] / nu:.5f}   zeta/nu "
              f"{m['zeta_over_nu']:.5f}")
    table[lattice] = rows
print("  (hexagonal: isotropic to rank 4, the lattice error is the eta^2 term's, ~1e-3; square"
      " and staggered: a rank-4 anisotropy, measured to fall as ~(dr/h)^4)")
decay = P.shear_wave_decay(1.5, n_wave=32, n_across=4, efolds=0.1)
proj = P.wave_damping("shear", 1.5, n_wave=32, n_across=4)
print(f"  shear-wave decay at h = 1.5 dr (staggered, kh = {decay['kh']:.3f}, {decay['steps']} RK4"
      f" steps): nu = {decay['nu_measured']:.6f}, force projection {proj.nu_measured:.6f}")

# ------------------------------------------------------------------ chart
fig, ax = plt.subplots(figsize=(6, 4))
for lattice, rows in table.items():
    ax.semilogy(h_values, [abs(a - 1) for a, _ in rows], "o-", label=f"nu, {lattice}")
    ax.semilogy(h_values, [abs(b / 2 - 1) for _, b in rows], "s--", label=f"zeta/nu, {lattice}")
ax.axhline(0.01, color="grey", lw=0.8)
ax.set_xlabel("h / dr")
ax.set_ylabel("relative error against the continuum")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out / "viscous_stress_lattice.png", dpi=110)
print(f"\nwrote {out / 'viscous_stress_lattice.png'}; {time.perf_counter() - t0:.1f} s")
