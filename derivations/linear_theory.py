"""The linear theory of the viscous SPH ring, re-derived: appendix (A1)-(A4), (5)-(18), nu = alpha h c / 8.

Every step calls the same functions of ``ringtheory.linear`` that the tests
call (no derivation is typed twice):

1. (A2)-(A4) and r_ij^2 from the exact polar positions, to first order;
   the size of the (A4) term the paper drops.
2. (5), (6) from (3), (4); the inviscid roots of (7), (8).
3. (11), (12) from the SPH viscous force with the Gaussian kernel (eta kept).
4. (13), (14): odd parts of the sums vanish; Phi, Psi (and Phi_q for the full force).
5. (15): the quartic, its omega = 0 root, the cubic; the full-force cubic.
6. (16)-(18) and the next order in g; stability conditions.
7. nu = alpha h c / 8 and the bulk viscosity, continuum limit of the 2D Gaussian.
8. The verdict table (``ringtheory.checks.section2`` and ``.appendix``).

Writes ``full_vs_paper_growth.png``: growth rate against k of the paper's ring
from the mode matrix, paper force (11)-(12) and full linearisation.

Run time: about 30 s.  Run:  python derivations/linear_theory.py [--out DIR]
"""
import argparse
import pathlib
import time

import numpy as np
import sympy as sp

from ringtheory import checks as registry
from ringtheory import linear as L
from ringtheory._report import format_checks

# ------------------------------------------------------------------ setup
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="derivation_output", help="directory for the PNG")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
t0 = time.perf_counter()


def show(label, expr):
    print(f"  {label:<34} {expr}")


# ------------------------------------------------------------------ 1. appendix
print("1. Appendix: r_i = (1+q_i)(cos(t+Theta_i+sigma_i), sin(...)), first order, "
      "Theta_i = 0, Theta_j = zeta")
kin = L.appendix_kinematics()
show("v_i (rhat, zhat x rhat)   (A2)", kin["v_i"])
show("v_i.r_i                   (A3)", kin["vi_dot_ri"])
show("v_j.r_i                   (A3)", kin["vj_dot_ri"])
show("s = v_ij.r_ij             (A4)", kin["s"])
show("r_ij^2", kin["rij2"])
lead_d, lead_k, ratio = L.dropped_term_ratio()
show("dropped / kept term, zeta -> 0", f"{lead_d} / {lead_k} -> {ratio}")
print("  => both terms are O(zeta^2): zeta << 1 alone does not justify dropping the first term.\n")

# ------------------------------------------------------------------ 2. (5)-(8)
print("2. Equations of motion, r = a(1+q), phi = Omega t + Theta + sigma, t = tau sqrt(a^3/GM)")
e5, e6 = L.equations_of_motion()
show("(5) lhs = a^2/GM F_r", e5)
show("(6) lhs = a^2/GM F_phi", e6)
show("(7),(8) roots {omega: mult}", L.inviscid_roots())
print()

# ------------------------------------------------------------------ 3. (11)-(12)
print("3. Viscous force: F_i = sum_j (m_j/rho_j) alpha c h [s/(r^2+eta^2)] grad_i W, rho = eps m/h^2")
gd, _ = L.kernel_gradient()
show("grad_i W_ij", list(gd))
Fr, Ft = L.pair_force("full")
show("pair term F_r (full, eta kept)", Fr)
show("pair term F_phi (full, eta kept)", Ft)
vt = L.viscous_force_terms()
show("(11) summand, paper s, eta = 0", sp.simplify(vt["derived"][0]))
show("(12) summand, paper s, eta = 0", sp.simplify(vt["derived"][1]))
show("extra with full (A4)", vt["full_extra"])
print()

# ------------------------------------------------------------------ 4. (13)-(14)
print("4. Mode equations with q = A e^{i(k Theta + omega tau)}, sigma = B e^{...}")
for model in ("paper", "full"):
    d = L.mode_sum_densities(model)
    show(f"odd part of radial summand/w ({model})", sp.factor(d["radial_odd"]))
    e13, e14 = L.mode_equations(model)
    show(f"(13) [{model}]", f"{e13} = 0")
    show(f"(14) [{model}]", f"{e14} = 0")
print("  odd parts change sign under X, Y -> 1/X, 1/Y (zeta -> -zeta): they cancel on the ring.\n")

# ------------------------------------------------------------------ 5. (15)
print("5. Dispersion relation")
show("quartic (paper)", sp.factor(L.dispersion_quartic("paper").as_expr()))
show("cubic (15) derived", L.dispersion_cubic("paper"))
show("cubic (15) printed", L.printed_cubic())
show("derived - printed", sp.expand(L.dispersion_cubic("paper") - L.printed_cubic()))
show("cubic, full linearisation", L.dispersion_cubic("full"))
print()

# ------------------------------------------------------------------ 6. (16)-(18)
print("6. Perturbative roots omega = omega0 + gamma, gamma = g c1 + g^2 c2")
for model in ("paper", "full"):
    gam = L.perturbative_gammas(2, model)
    for w0, eq in ((1, "(16)"), (-1, "(17)"), (0, "(18)")):
        show(f"{eq} omega0 = {w0:+d} [{model}]", f"{gam[w0][0]}   + {gam[w0][1]}")
    show(f"growth rates -Im omega [{model}]", L.stability_conditions(model))
print()

# ------------------------------------------------------------------ 7. nu
print("7. Continuum viscosity of the SPH viscous term (2D Gaussian, uniform medium)")
visc = L.continuum_viscosity(True)
show("nu (eta = 0)", visc["nu_eta0"])
show("bulk zeta_b (eta = 0)", visc["zeta_bulk_eta0"])
show("nu (eta kept)", visc["nu"])
print()

# ------------------------------------------------------------------ 8. verdicts
print("8. Verdicts")
checks = [registry.result(row.id) for section in ("section2", "appendix")
          for row in registry.section_rows(section)]
print(format_checks(checks))

# ------------------------------------------------------------------ plot
ring = L.representative_ring()
n, h, g = ring["n"], ring["h"], ring["g"]
ks = np.arange(n // 2 + 1)
rates = {}
for model in ("paper", "full"):
    lam = np.linalg.eigvals(L.mode_matrix(ks, n, h, g, 0.0, model))
    rates[model] = lam.real.max(axis=-1)

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
for model, style in (("paper", "-"), ("full", "--")):
    ax1.plot(ks, rates[model], style, label=f"model = {model}")
ax1.set_xlabel("k")
ax1.set_ylabel("growth rate per tau (max Re lambda)")
ax1.set_title(f"ring n={n}, h={h:.4f}, g={g:.3g} (ring units)")
ax1.legend()
rel = np.abs(rates["full"] - rates["paper"]) / np.maximum(np.abs(rates["paper"]), 1e-300)
ax2.semilogy(ks[1:], rel[1:])
ax2.set_xlabel("k")
ax2.set_ylabel("|full - paper| / paper")
ax2.set_title("effect of the dropped (A4) term")
fig.tight_layout()
path = out / "full_vs_paper_growth.png"
fig.savefig(path, dpi=110)
plt.close(fig)
print(f"wrote {path}  ({time.perf_counter() - t0:.1f} s)")
