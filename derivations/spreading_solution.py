"""Section 1: the spreading annulus -- eq. (2), Pringle's v_r, and where methods fail.

Re-derives, with SymPy, from the functions in ``ringtheory.spreading`` (so the
derivation is never typed twice):

1. the large-argument form of I_{1/4}: SymPy's ``besseli(1/4, x).series(x, oo)``
   gives the leading term e^x/sqrt(2 pi x) used by the paper; its next term is
   checked against mpmath (DLMF 10.40.1 says +3/(32 x));
2. the small-t form (2) by substituting that term into the Green's-function
   solution after (1), which settles the extent of the square root: the
   prefactor is 1/(r^(3/4) sqrt(pi) sqrt(12 nu t)), not 1/(r^(3/4) sqrt(pi) 12 nu t);
   the t -> 0 limit (which must return Sigma_0) confirms it;
3. Pringle's v_r for the Gaussian and its consistency with the diffusion
   equation; the Green's function solving the diffusion equation exactly.

Then charts where each method fails, for the figure-1 annulus:

* ``spreading_overflow.png``: where the printed integrand, evaluated as typed
  (unscaled ``scipy.special.iv`` times ``exp(-(r^2+r'^2)/12 nu t)``), is inf/NaN
  or falsely 0, in the (nu t / l^2, r) plane;
* ``spreading_small_t_error.png``: the relative error of (2) against the exact
  solution over (nu t / l^2, r), with the next-order estimate 9 nu t/(16 r^2);
* ``spreading_quadrature.png``: per-point adaptive quadrature without break
  points against the fast path and mpmath, as the kernel narrows (small t)
  and in the far tails.

Run time ~20-40 s.  Run: ``python derivations/spreading_solution.py [--out DIR]``.
"""
import argparse
import math
import os
import time
import warnings

import mpmath as mp
import numpy as np
import scipy.integrate as si
import scipy.special as sc
import sympy as sp

from ringtheory import spreading as S
from ringtheory.paper_setup import ANNULUS

# ----------------------------------------------------------------- setup
ap = argparse.ArgumentParser(description="Section 1 derivations and failure maps")
ap.add_argument("--out", default="derivation_output")
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)
t_start = time.perf_counter()
P = dict(nu=ANNULUS.nu, **ANNULUS.profile)        # figure 1: nu, r0, l, r1, r2
sym = S.symbols()
r, rp, t, nu, x = sym["r"], sym["rp"], sym["t"], sym["nu"], sym["x"]

# ----------------------------------------------------------------- 1. I_{1/4} at large x
q = sp.Rational(1, 4)
ser = sp.besseli(q, x).series(x, sp.oo, n=3).removeO()
lead = sp.exp(x) / sp.sqrt(2 * sp.pi * x)
ratio = sp.expand(sp.simplify(ser / lead)).removeO()
c0_sympy = sp.limit(ratio, x, sp.oo)
c1_sympy = sp.expand(ratio).coeff(x, -1)
with mp.workdps(30):
    X = mp.mpf(10) ** 4
    c1_mp = (mp.besseli(mp.mpf(1) / 4, X) * mp.exp(-X) * mp.sqrt(2 * mp.pi * X) - 1) * X
print("1. I_{1/4}(x) for large x")
print(f"   SymPy series / (e^x/sqrt(2 pi x)) = {ratio}")
print(f"   leading term: {c0_sympy} x e^x/sqrt(2 pi x) (as the paper states)")
print(f"   next term: SymPy says {c1_sympy}/x, mpmath at x = 1e4 gives {mp.nstr(c1_mp, 8)}/x, "
      f"DLMF 10.40.1 gives 3/32 = {3 / 32}")
print("   -> only the leading term is used; SymPy's O(1/x) coefficient has the wrong sign"
      if abs(float(c1_sympy) - 3 / 32) > 1e-12 else "   -> SymPy's next term agrees")

# ----------------------------------------------------------------- 2. eq. (2)
pre, expr2 = S.small_t_kernel_expression()
root_all = rp ** sp.Rational(3, 4) / (r ** sp.Rational(3, 4) * sp.sqrt(sp.pi * 12 * nu * t))
root_pi = rp ** sp.Rational(3, 4) / (r ** sp.Rational(3, 4) * sp.sqrt(sp.pi) * 12 * nu * t)
print("\n2. small-t form (2)")
print(f"   derived prefactor: {sp.simplify(pre)}")
print(f"   equals r'^(3/4)/(r^(3/4) sqrt(pi * 12 nu t)) : {sp.simplify(pre - root_all) == 0}")
print(f"   equals r'^(3/4)/(r^(3/4) sqrt(pi) * 12 nu t) : {sp.simplify(pre - root_pi) == 0}")
u = sp.Symbol("u", real=True)
gauss_int = sp.integrate(sp.exp(-u**2 / (12 * nu * t)), (u, -sp.oo, sp.oo))
print(f"   t -> 0: Int exp(-(r'-r)^2/(12 nu t)) dr' = {gauss_int}, so the settled prefactor "
      f"gives Sigma -> Sigma0(r) x {sp.simplify(gauss_int / sp.sqrt(sp.pi * 12 * nu * t))}; "
      f"the literal one gives x {sp.simplify(gauss_int / (sp.sqrt(sp.pi) * 12 * nu * t))}")
T1 = 2 * math.pi * P["r1"] ** 1.5
print(f"   figure 1, one period at r1 (t = {T1:.3f}): literal reading too large by "
      f"1/sqrt(12 nu t) = {1 / math.sqrt(12 * P['nu'] * T1):.3f}")

# ----------------------------------------------------------------- 3. v_r, Green's function
vr = S.radial_velocity_expression()
print("\n3. Pringle's v_r for the Gaussian")
print(f"   v_r = {vr}   (= -3 nu (1/(2r) - 2 (r - r0)/l^2))")
Sig0 = S.initial_profile_expression(r)
r0s, ls = sym["r0"], sym["l"]
cont = -sp.diff(r * Sig0 * vr, r) / r
diffusion = 3 / r * sp.diff(sp.sqrt(r) * sp.diff(nu * Sig0 * sp.sqrt(r), r), r)
print(f"   continuity with this v_r reproduces the diffusion equation at t = 0: "
      f"{sp.simplify(cont - diffusion) == 0}")
v_zero = [z for z in sp.solve(sp.numer(sp.together(vr)), r) if z.subs({ls: 1, r0s: 1}) > 0]
print(f"   v_r = 0 at r = {v_zero[0]} ~ r0 + l^2/(4 r0): inflow inside, outflow outside")
print(f"   Green's function residual in the diffusion equation: {S.greens_pde_residual()}")

# ----------------------------------------------------------------- charts
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

l2nu = P["l"] ** 2 / P["nu"]
tau = np.logspace(-6, 2, 81)                      # nu t / l^2
tt = tau * l2nu
rr = np.linspace(0.70, 1.00, 121)

# (a) overflow of the printed integrand, as typed, on 64 Gauss nodes of the window
xg, wg = np.polynomial.legendre.leggauss(64)
rpn = (P["r1"] + P["r2"]) / 2 + (P["r2"] - P["r1"]) / 2 * xg
status = np.zeros((rr.size, tt.size))
with np.errstate(all="ignore"):
    for j, tj in enumerate(tt):
        s2 = 12 * P["nu"] * tj
        R = rr[:, None]
        naive = (rpn ** 1.25 * np.exp(-((rpn - P["r0"]) / P["l"]) ** 2)
                 * np.exp(-(R**2 + rpn**2) / s2) * sc.iv(0.25, R * rpn / (s2 / 2))
                 / (R ** 0.25 * s2 / 2))
        val = naive @ wg
        status[:, j] = np.where(~np.isfinite(val), 2, np.where(val == 0, 1, 0))
exact = S.surface_density(rr[:, None], tt[None, :], **P)
status = np.where((status == 1) & (exact < 1e-300), 0, status)   # a true 0 is fine
n_bad = int(np.sum(status == 2))
t_overflow = tt[np.argmax(np.any(status == 2, axis=0) == False)] if np.any(status == 2) else None
fig, ax = plt.subplots(figsize=(7, 4.5))
ax.pcolormesh(tau, rr, status, cmap=matplotlib.colors.ListedColormap(["#e8f0e8", "#f0c060", "#c03030"]),
              vmin=0, vmax=2, shading="auto")
xmax = rr[:, None] * P["r2"] / (6 * P["nu"] * tt[None, :])
ax.contour(tau, rr, np.log10(xmax), levels=[math.log10(713.0)], colors="k", linestyles="--")
ax.set_xscale("log")
ax.set_xlabel(r"$\nu t / l^2$")
ax.set_ylabel("r")
ax.set_title("printed integrand as typed: red inf/NaN, amber falsely 0;\n"
             "dashed: x = r r2/(6 nu t) = 713 (iv overflow)")
fig.tight_layout()
fig.savefig(os.path.join(args.out, "spreading_overflow.png"), dpi=110)
plt.close(fig)
frac_bad = n_bad / status.size
print(f"\n(a) printed integrand as typed: inf/NaN on {100 * frac_bad:.0f}% of the "
      f"(nu t/l^2 in [1e-6, 1e2], r in [0.7, 1]) map, wherever x = r r'/(6 nu t) > ~713 "
      f"(nu t/l^2 < {0.9 * 0.9 / (6 * 713 * P['l'] ** 2):.2g}); the fast path is finite everywhere: "
      f"{bool(np.all(np.isfinite(exact)))}")

# (b) small-t error map
rr_b = np.linspace(0.05, 1.2, 116)
ex = S.surface_density(rr_b[:, None], tt[None, :], **P)
ap2 = S.surface_density_small_t(rr_b[:, None], tt[None, :], **P)
with np.errstate(all="ignore"):
    err = np.where(ex > 1e-280, np.abs(ap2 / ex - 1), np.nan)
fig, ax = plt.subplots(figsize=(7, 4.5))
cs = ax.contourf(tau, rr_b, np.log10(err), levels=np.arange(-10, 1.01, 1), cmap="viridis")
fig.colorbar(cs, label=r"log$_{10}$ |(2)/exact - 1|")
est = 9 * P["nu"] * tt[None, :] / (16 * rr_b[:, None] ** 2)
ax.contour(tau, rr_b, np.log10(est), levels=[-4, -2], colors="w", linestyles="--")
ax.set_xscale("log")
ax.set_xlabel(r"$\nu t / l^2$")
ax.set_ylabel("r")
ax.set_title("small-t form (2), root settled: relative error\n"
             "(white dashed: 9 nu t/(16 r^2) = 1e-4, 1e-2)")
fig.tight_layout()
fig.savefig(os.path.join(args.out, "spreading_small_t_error.png"), dpi=110)
plt.close(fig)
k = np.argmin(np.abs(rr_b - 0.85))
for target in (1e-6, 1e-3, 1e-1):
    j = np.argmin(np.abs(err[k] - target)) if np.any(np.isfinite(err[k])) else 0
    print(f"(b) small-t form at r = 0.85: error {err[k, j]:.2g} at nu t/l^2 = {tau[j]:.3g} "
          f"(estimate {9 * P['nu'] * tt[j] / (16 * 0.85**2):.2g})")

# (c) quadrature without break points, as the kernel narrows and in the tails
tq = np.logspace(-7, 1, 17) * l2nu
rows = []
for rq in (0.8437, 0.95):
    for tj in tq:
        s2 = 12 * P["nu"] * tj
        f = lambda y, rq=rq, s2=s2: (y ** 1.5 * float(S._bessel_ratio(np.array(rq * y / (s2 / 2))))
                                     * math.exp(-((y - P["r0"]) / P["l"]) ** 2 - (y - rq) ** 2 / s2))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            val = si.quad(f, P["r1"], P["r2"], limit=200)[0]
        with np.errstate(divide="ignore"):
            q_val = math.exp(math.log(2) - 1.25 * math.log(s2) + math.log(val)) if val > 0 else 0.0
        fast = float(S.surface_density(rq, tj, **P))
        rows.append((rq, tj, q_val, fast))
# mpmath reference on a subset (every other time)
ref = {}
for rq, tj, _, _ in rows[::2]:
    ref[(rq, tj)] = S._sigma_mpmath_point(rq, tj, *P.values(), 16)[0]
fig, ax = plt.subplots(figsize=(7, 4.5))
for rq, mk in ((0.8437, "o"), (0.95, "s")):
    sel = [(tj, qv, fv) for (r_, tj, qv, fv) in rows if r_ == rq and (r_, tj) in ref]
    tv = np.array([a for a, _, _ in sel]) / l2nu
    eq = [float(abs(mp.mpf(qv) - ref[(rq, a)]) / ref[(rq, a)]) if ref[(rq, a)] > 1e-300 else np.nan
          for a, qv, _ in sel]
    ef = [float(abs(mp.mpf(fv) - ref[(rq, a)]) / ref[(rq, a)]) if ref[(rq, a)] > 1e-300 else np.nan
          for a, _, fv in sel]
    ax.loglog(tv, np.maximum(eq, 1e-17), mk + "-", label=f"quad, no break points, r = {rq}")
    ax.loglog(tv, np.maximum(ef, 1e-17), mk + ":", label=f"fast path, r = {rq}")
ax.axhline(1e-12, color="grey", lw=0.8)
ax.set_xlabel(r"$\nu t / l^2$")
ax.set_ylabel("relative error vs mpmath (floored at 1e-17)")
ax.set_title("adaptive quad misses the narrow kernel; far-tail values\nbelow 1e-300 are left out")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(os.path.join(args.out, "spreading_quadrature.png"), dpi=110)
plt.close(fig)
worst_q = max(float(abs(mp.mpf(qv) - ref[(a, b)]) / ref[(a, b)]) for a, b, qv, _ in rows
              if (a, b) in ref and ref[(a, b)] > 1e-300)
worst_f = max(float(abs(mp.mpf(fv) - ref[(a, b)]) / ref[(a, b)]) for a, b, _, fv in rows
              if (a, b) in ref and ref[(a, b)] > 1e-300)
print(f"(c) quad without break points: worst relative error {worst_q:.2g}; fast path {worst_f:.2g} "
      f"(values > 1e-300; r = 0.8437 and 0.95, nu t/l^2 in [1e-7, 10])")
print(f"\nwrote {args.out}/spreading_overflow.png, spreading_small_t_error.png, "
      f"spreading_quadrature.png in {time.perf_counter() - t_start:.1f} s")
