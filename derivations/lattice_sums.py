"""Lattice sums Phi, Psi, epsilon of a discrete SPH ring: exact, closed form, limits, (19).

Re-derives the sums printed after (14) of Maddison, Murray & Monaghan (1995),
their modified-Bessel closed form, the local continuum limit, the long-wavelength
form (19) (derived coefficient 1/4 of the printed one), the stability conditions
2 Phi -+ Psi >= 0 (after (16) and (17)) and epsilon ~ 4/9.

Writes ``phi_vs_hk.png``: (19) printed and derived, the local continuum limit,
and the exact sums of rings with several h/dTheta, as a function of hk.

Run time: about 5 s.  Run:  python derivations/lattice_sums.py [--out DIR]
"""
import argparse
import math
import pathlib
import time

import numpy as np
import sympy as sp

from ringtheory import lattice as L

# ------------------------------------------------------------------ setup
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="derivation_output", help="directory for the PNG charts")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
t0 = time.perf_counter()
s = L.symbols()

# ------------------------------------------------------------------ derive: (19)
printed = L.printed_phi_19()
derived = L.derived_phi_19()
phi_local, psi_local = L.derived_local_sums()
print("Local continuum limit (SymPy integrals):")
print("  Phi ~", phi_local)
print("  Psi ~", psi_local)
print("(19) printed :", printed)
print("(19) derived :", derived, "  derived/printed =", sp.simplify(derived / printed))
print("(19) from the Bessel asymptotics:", L.bessel_asymptotic_phi(1),
      " equal to derived with dTheta = 2 pi/n:",
      sp.simplify(L.bessel_asymptotic_phi(1) - derived.subs(s["dTheta"], 2 * sp.pi / s["n"])) == 0)

# ------------------------------------------------------------------ closed form
forms = L.bessel_sums_symbolic()
print("\nExact closed form, It(m) = sum_p exp(-x) I_{m+pn}(x), x = 2/h^2:")
print("  Phi =", forms["Phi"])
print("  Psi =", forms["Psi"])
print("  eps =", forms["epsilon"])
for n, hr in ((12, 0.5), (200, 0.79), (1000, 3.0)):
    h = hr * 2 * np.pi / n
    k = np.arange(n)
    phi, psi = L.lattice_sums(k, n, h)
    pb, qb = L.lattice_sums_bessel(k, n, h)
    pc, qc = L.lattice_sums_bessel(k, n, h, aliases=False)
    print(f"  n={n:5d} h/dTheta={hr:4.2f}: |closed-exact|/max = {np.max(abs(pb - phi)) / phi.max():.1e}, "
          f"continuum (p=0) error = {np.max(abs(pc - phi)) / phi.max():.1e}")

# ------------------------------------------------------------------ compare: stability conditions
sym = L.stability_continuum_symbolic()
for name in ("minus", "plus"):
    print(f"\n2 Phi {'-' if name == 'minus' else '+'} Psi, continuum bracket:", sym[name][0])
    print("   = non-negative decomposition", sym[name][1], " (difference", sym[name][2], ")")
scan = L.stability_scan(n_values=(3, 4, 6, 12, 50, 200, 1000),
                        h_over_dtheta=(0.1, 0.2, 0.3, 0.5, 0.79, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0))
print(f"Exact sums, {scan['cases']} cases: counterexamples {len(scan['counterexamples'])}; "
      f"smallest relative margins {scan['minus'][0]:.4f} at {scan['minus'][1]}, "
      f"{scan['plus'][0]:.4f} at {scan['plus'][1]} (k = 1: Phi(1) = Psi(1) exactly)")

# ------------------------------------------------------------------ epsilon
n = 200
h49 = L.h_for_epsilon(n)
print(f"\nepsilon = 4/9 for n = 200 at h = {h49 / (2 * np.pi / n):.4f} dTheta = {h49:.5f} a")
for hr in (0.5, 0.79, 1.0, 2.0):
    print(f"  h/dTheta={hr:4.2f}: epsilon = {L.ring_epsilon(n, hr * 2 * np.pi / n):.4f}, "
          f"continuum h/(sqrt(pi) dTheta) = {hr / math.sqrt(math.pi):.4f}")

# ------------------------------------------------------------------ chart: (19) against the exact sums
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(7, 4.5))
hk = np.linspace(0.01, 6, 400)
# everything in units of h/(sqrt(pi) dTheta) * (1/h^2): Phi * sqrt(pi) h dTheta
ax.plot(hk, hk**2 / 4, "k--", label="(19) derived: $k^2h/(4\\sqrt{\\pi}\\Delta\\Theta)$")
ax.plot(hk, hk**2, "r:", label="(19) printed: $k^2h/(\\sqrt{\\pi}\\Delta\\Theta)$")
ax.plot(hk, 1 - np.exp(-hk**2 / 4), "k-", lw=1, label="local continuum $1-e^{-(hk)^2/4}$")
for hr, col in ((0.5, "C0"), (0.79, "C1"), (1.5, "C2"), (3.0, "C3")):
    h = hr * 2 * np.pi / n
    k = np.arange(0, n // 2 + 1)
    phi, _ = L.lattice_sums(k, n, h)
    dth = 2 * np.pi / n
    ax.plot(h * k, phi * math.sqrt(math.pi) * h * dth, "o", ms=2.5, color=col,
            label=f"exact, n=200, h={hr}$\\Delta\\Theta$")
ax.set_xlabel("$hk$")
ax.set_ylabel("$\\Phi\\,\\sqrt{\\pi}\\,h\\,\\Delta\\Theta$")
ax.set_ylim(0, 2.5)
ax.set_xlim(0, 6)
ax.set_title("Lattice sum $\\Phi$: (19) against the exact ring sums")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "phi_vs_hk.png", dpi=120)
plt.close(fig)
print(f"\nwrote {out / 'phi_vs_hk.png'}; {time.perf_counter() - t0:.1f} s")
