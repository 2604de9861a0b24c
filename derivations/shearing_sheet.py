"""The local (shearing-sheet) dispersion relation of the viscous disc, re-derived (issue 29, item 2).

Not an equation of the paper: the continuum question behind its "genuine instability or an
artifact of the numerical method?" (section 1).  Every step calls ``ringtheory.shearing_sheet``,
the functions the tests call:

1. the linearised sheet (continuity, x and y momentum) from the full equations: the operator A;
2. the dispersion relation det(s I - A) = 0, a cubic, in the 2D and the 3D stress conventions;
3. the inviscid limit s = +-i sqrt(kappa^2 + c^2 k^2), s = 0;
4. the small-nu rates; the epicyclic growth against the issue's hypothesis
   -(k^2/2)[zeta - nu (1 + 3 beta)]; the critical beta; the SPH stress's factorisation;
5. a table at the paper's annulus (nu = 2.5e-4, r0 = 0.85, l = 0.025, G M = 1; c = 0, as the
   SPH, and c = 0.05, the paper's sound speed as an isothermal pressure);
6. the local rate of the annulus (k = pi / width at r1) across the Reynolds scan (G M = K^2);
7. the same for the width of the Lynden-Bell & Pringle profile at the printed break-up time.

Writes ``shearing_sheet_growth.png``: Re s of the fastest root against nu k^2 / Omega.

Run time: about 20 s.  Run:  python derivations/shearing_sheet.py [--out DIR]
"""
import argparse
import pathlib
import time

import numpy as np
import sympy as sp

from ringtheory import shearing_sheet as SS
from ringtheory.experiments.annulus import reynolds_number
from ringtheory.model import kepler_frequency, rotation_period
from ringtheory.paper_setup import ANNULUS, RING
from ringtheory.spreading import surface_density

# ------------------------------------------------------------------ setup
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="derivation_output", help="directory for the PNG")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
t0 = time.perf_counter()
S = SS.symbols()
KEPLER = {S.c: 0, S.q: sp.Rational(3, 2)}
CASES = (("SPH pair operator", 2.0), ("Navier-Stokes, 3D convention, zero bulk", 1 / 3),
         ("zero bulk, 2D convention", 0.0))


def show(label, expr):
    print(f"  {label:<40} {expr}")


def verdict(same):
    return "agrees" if same else "DISAGREES"


# ------------------------------------------------------------------ 1. the linearised sheet
print("1. Shearing sheet: x radial, y azimuthal, v_y0 = -q Omega x, uniform Sigma_0;")
print("   X = (delta Sigma / Sigma_0, u_x, u_y) exp(i k x + s t);  s X = A X")
show("background residuals (2d, 3d)", (SS.background_residuals("2d"), SS.background_residuals("3d")))
A = SS.linear_operator("2d")
for i, name in enumerate(("continuity", "x momentum", "y momentum")):
    show(f"A row {i} ({name})", list(A[i, :]))
print()

# ------------------------------------------------------------------ 2. dispersion relation
print("2. Dispersion relation det(s I - A) = s^3 + a2 s^2 + a1 s + a0 = 0")
for conv, lam in (("2d", "I div v"), ("3d", "(2/3) I div v")):
    print(f"   convention {conv!r}: T = Sigma nu (grad v + grad v^T - {lam}) + Sigma zeta I div v,"
          f" z = zeta/nu")
    for name, a in zip(("a2", "a1", "a0"), SS.dispersion_coefficients_symbolic(conv)[1:]):
        show(name, a)
shift = {S.zeta_over_nu: S.zeta_over_nu + sp.Rational(1, 3)}
same = all(sp.expand(x.subs(shift) - y) == 0 for x, y in
           zip(SS.dispersion_coefficients_symbolic("2d"), SS.dispersion_coefficients_symbolic("3d")))
show("3d(z) == 2d(z + 1/3)", same)
print()

# ------------------------------------------------------------------ 3. inviscid limit
print("3. Inviscid limit (nu = 0)")
show("D(s), nu = 0, factored", sp.factor(SS.dispersion_relation_symbolic().subs(S.nu, 0)))
show("roots", sp.solve(SS.dispersion_relation_symbolic().subs(S.nu, 0), S.s))
print()

# ------------------------------------------------------------------ 4. small nu
print("4. First order in nu k^2 / Omega (Re s is odd in nu: error O(nu^3); Im s shifts at O(nu^2))")
for name, r in zip(("epicyclic +", "epicyclic -", "secular"), SS.small_nu_rates_symbolic()):
    show(name, sp.simplify(r))
g2 = SS.epicyclic_growth_symbolic("2d")
show("epicyclic Re s, c = 0, q = 3/2 (2d)", sp.factor(g2.subs(KEPLER)))
show("epicyclic Re s, c = 0, q = 3/2 (3d)", sp.factor(SS.epicyclic_growth_symbolic("3d").subs(KEPLER)))
show("epicyclic Re s, c k >> Omega (2d)",
     sp.factor(sp.limit(g2.subs(S.q, sp.Rational(3, 2)) / S.k**2, S.k, sp.oo)) * S.k**2)
hyp = SS.hypothesis_growth()
print(f"   hypothesis -(k^2/2)[zeta - nu (1 + 3 beta)] (c = 0, q = 3/2, 2d): derivation "
      f"{verdict(sp.simplify(g2.subs(KEPLER) - hyp) == 0)}")
print(f"   with pressure it does not hold: Re s - hypothesis = "
      f"{sp.factor(sp.simplify(g2.subs(S.q, sp.Rational(3, 2)) - hyp))}")
bc2, bc3 = SS.critical_beta_symbolic("2d"), SS.critical_beta_symbolic("3d")
show("critical beta (grows above), 2d / 3d", f"{bc2} / {bc3}")
for name, z in CASES:
    print(f"     {name:<42} zeta/nu (2d) = {z:.4g}: beta_c = {float(bc2.subs(S.zeta_over_nu, z)):+.4f}")
D_sph = SS.dispersion_relation_symbolic().subs(KEPLER | {S.zeta_over_nu: 2, S.beta: 0})
show("SPH stress (z = 2, beta = 0, c = 0)", sp.factor(D_sph))
print("   => the SPH operator's epicyclic damping nu k^2 / 2 (while nu k^2 < 2 Omega) and secular")
print("      rate -3 nu k^2 are exact.\n")

# ------------------------------------------------------------------ 5. table
omega0 = kepler_frequency(ANNULUS.r0)
period1 = rotation_period(ANNULUS.r1)
print(f"5. The paper's annulus: nu = {ANNULUS.nu}, Omega(r0 = {ANNULUS.r0}) = {omega0:.4f}, "
      f"period at r1 = {period1:.4f};")
print(f"   Omega at r0, k = pi / (r2 - r1) = {np.pi / (ANNULUS.r2 - ANNULUS.r1):.2f} (the SPH's truncation), "
      f"pi / (2 l) = {np.pi / (2 * ANNULUS.l):.2f} (the Gaussian's width);"
      " growth = max Re s (1/time), e-f = e-folds per period at r1")
head = (f"   {'case':<42} {'beta':>4} {'c':>5} {'k':>6} {'growth':>10} {'1st ord':>10} "
        f"{'e-f':>7} | {'k fastest':>9} {'growth':>9} {'e-f':>6}")
print(head)
for name, z in CASES:
    for beta in (0.0, 1.0):
        for c in (0.0, RING.c):
            kw = dict(omega=omega0, nu=ANNULUS.nu, zeta_over_nu=z, beta=beta, c=c)
            f = SS.fastest_growth(**kw)
            fk = f"{f.k:9.1f}" if not f.at_edge else f"{'(edge)':>9}"
            for k in (np.pi / (ANNULUS.r2 - ANNULUS.r1), np.pi / (2 * ANNULUS.l)):
                s = SS.growth_rates(k, **kw)
                s1 = SS.small_nu_rates(k, **kw)
                print(f"   {name:<42} {beta:4.1f} {c:5.2f} {k:6.1f} {s.real.max():10.3e} "
                      f"{s1.real.max():10.3e} {s.real.max() * period1:7.3f} | {fk} "
                      f"{f.rate:9.2e} {f.rate * period1:6.3f}")
print()

# ------------------------------------------------------------------ 6. Reynolds scan
print("6. Local rate of the annulus at r1, k = pi / (r2 - r1), c = 0, beta = 0, across the scan"
      " (G M = K^2, nu fixed)")
print(f"   {'K':>5} {'Re':>8} | " + " | ".join(f"{name[:22]:>22}" for name, _ in CASES))
for K in (1, 3, 10, 30, 100, 1000):
    cells = []
    for _, z in CASES:
        g = SS.annulus_local_growth(zeta_over_nu=z, gm=K**2)
        fastest = "(edge)" if g.fastest.at_edge else f"({g.efolds_fastest:.4f})"
        cells.append(f"{g.efolds_fit:8.4f} {fastest:>9}")
    print(f"   {K:5d} {reynolds_number(gm=K**2):8.0f} | " + " | ".join(f"{c:>22}" for c in cells))
print("   e-folds per period at r1 at k = pi / width (in brackets: the fastest k >= pi / width;")
print("   '(edge)': no maximum inside the k range, the supremum is approached at its end)")
print("   c = 0: s / Omega depends on nu k^2 / Omega alone, so the fastest local rate per period")
print("   does not depend on Re; only its wavenumber does, k* ~ sqrt(Omega / nu) ~ Re^(1/2).\n")

# ------------------------------------------------------------------ 7. the spread profile
print("7. The Lynden-Bell & Pringle profile at the printed break-up time (10 revolutions at r1):")
print("   width = its full width at half maximum (the Gaussian truncated at r1, r2 as in the SPH);")
print("   local rate at k = pi / width, c = 0, beta = 0, e-folds per period at r1")
r = np.linspace(0.05, 2.0, 3901)
print(f"   {'K':>5} {'t':>8} {'width':>7} {'k':>6} | " + " | ".join(f"{n[:22]:>22}" for n, _ in CASES))
for K in (1, 10, 100, 1000):
    t_b = ANNULUS.breakup_revolutions * rotation_period(ANNULUS.r1, K**2)
    sig = surface_density(r, t_b, nu=ANNULUS.nu, **ANNULUS.profile)
    above = r[sig >= sig.max() / 2]
    width = float(above.max() - above.min())
    cells = [f"{SS.annulus_local_growth(width, zeta_over_nu=z, gm=K**2).efolds_fit:22.4f}"
             for _, z in CASES]
    print(f"   {K:5d} {t_b:8.3f} {width:7.4f} {np.pi / width:6.1f} | " + " | ".join(cells))
print()

# ------------------------------------------------------------------ figure
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

x = np.geomspace(1e-3, 10, 400)
fig, ax = plt.subplots(figsize=(6.4, 4.2))
for name, z in CASES:
    for beta, ls in ((0.0, "-"), (1.0, "--")):
        s = SS.growth_rates(np.sqrt(x), omega=1.0, nu=1.0, zeta_over_nu=z, beta=beta)
        ax.plot(x, s.real.max(axis=1), ls, label=f"{name}, beta = {beta:g}")
ax.axhline(0, color="k", lw=0.5)
ax.set_xscale("log")
ax.set_xlabel("nu k^2 / Omega")
ax.set_ylabel("max Re s / Omega  (c = 0, q = 3/2)")
ax.set_ylim(-0.6, 0.4)
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out / "shearing_sheet_growth.png", dpi=120)
print(f"wrote {out / 'shearing_sheet_growth.png'};  {time.perf_counter() - t0:.1f} s")
