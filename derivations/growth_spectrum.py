"""Growth-rate spectrum of the paper's ring: exact roots of (15), first order (18), (20), tau_nu.

For the ring of section 3 of Maddison, Murray & Monaghan (1995) (n = 200,
r = 0.9, alpha = 0.07, c = 0.05, G M = 1, eta^2 = 0.01 h^2) this script

* reproduces the printed tau_nu = 1.178 from the printed inputs and states its unit;
* compares, as a function of k, the exact growth rate (roots of (15) with the
  exact lattice sums; and the full linearisation keeping the A4 term) with
  the first-order (18) and the long-wavelength (20), printed and derived;
* gives the fastest mode and its e-folding time over a range of h (the paper
  does not state h), and the linear-theory onset time from white noise.

Writes ``growth_vs_k.png`` and ``efolding_vs_h.png``.

Run time: about 20 s (most of it SymPy building the full pair force once).
Run:  python derivations/growth_spectrum.py [--out DIR]
"""
import argparse
import math
import pathlib
import time

import numpy as np

from ringtheory import lattice as L
from ringtheory import spectrum as S
from ringtheory.model import rotation_period
from ringtheory.paper_setup import RING

# ------------------------------------------------------------------ setup
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="derivation_output", help="directory for the PNG charts")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
t0 = time.perf_counter()
N, RADIUS, ALPHA, C = RING.n, RING.radius, RING.alpha, RING.c
DTH = 2 * math.pi / N
PERIOD = rotation_period(RADIUS)

# ------------------------------------------------------------------ tau_nu as printed
tau = L.tau_nu_printed(ALPHA, C, 4 / 9, DTH)
print(f"tau_nu = eps sqrt(pi) dTheta/(6 alpha c) with the printed inputs = {tau:.4f}")
print(f"  unit: the section-2 time tau = t/sqrt(a^3/GM), i.e. 1/Omega -> {tau / (2 * math.pi):.4f} "
      f"rotation periods (printed: 'tau_nu ~ 1.178 rotation periods')")
c_ring = C * math.sqrt(RADIUS)
print(f"  with the derived (19) (x4) and c in ring units ({c_ring:.4f}): "
      f"{4 * L.tau_nu_printed(ALPHA, c_ring, 4 / 9, DTH):.3f}/Omega at hk = 1")

# ------------------------------------------------------------------ spectrum at the h of epsilon = 4/9
h49 = L.h_for_epsilon(N) * RADIUS           # code units
spec_p = S.growth_rates(N, RADIUS, h49, ALPHA, C, model="paper")
spec_f = S.growth_rates(N, RADIUS, h49, ALPHA, C, model="full")
first = S.first_order_growth(spec_p)
k = spec_p.k
hk = k * h49 / RADIUS
eps, g = spec_p.epsilon, spec_p.g
# (20): growth 3 g Phi with (19); per unit tau, times Omega for code time
grow20_derived = 3 * g * L.phi_long_wavelength(k, N, h49 / RADIUS) * RADIUS**-1.5
grow20_printed = 4 * grow20_derived
print(f"\nh = {h49:.5f} (h/dTheta = {h49 / RADIUS / DTH:.4f}, epsilon = {eps:.4f}), g = {g:.4e}")
print(f"  fastest k: paper {spec_p.fastest_k}, full {spec_f.fastest_k}; e-folding "
      f"{spec_p.efolding_periods:.4f} / {spec_f.efolding_periods:.4f} rotation periods")
print("  k    exact(15)   full      first(18)  (20)derived (20)printed   [growth per rotation period]")
for kk in (1, 2, 5, 10, 20, 50, 80, 100):
    print(f"  {kk:3d}  {spec_p.growth_rate[kk] * PERIOD:9.4f}  {spec_f.growth_rate[kk] * PERIOD:9.4f}"
          f"  {first[kk] * PERIOD:9.4f}  {grow20_derived[kk] * PERIOD:9.4f}"
          f"  {grow20_printed[kk] * PERIOD:9.4f}")
rel = np.abs(first[1:] / spec_p.growth_rate[1:] - 1)
print(f"  first order (18) vs exact: largest relative error {rel.max():.3f} (at k = {1 + np.argmax(rel)})")

# ------------------------------------------------------------------ over a range of h
hrs = (0.4, 0.5, 0.6, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0)
rows = S.h_range_prediction(h_over_dtheta=hrs)
print("\nh/dTheta  epsilon  k_fast  e-fold[periods] paper / full / first order (18)")
for r in rows:
    print(f"  {r['h_over_dtheta']:5.3f}   {r['epsilon']:6.3f}  {r['fastest_k']:4d}   "
          f"{r['efolding_periods']:7.4f} / {r['efolding_periods_full']:7.4f} / "
          f"{r['first_order_periods']:7.4f}")

# ------------------------------------------------------------------ onset from white noise
target = h49          # ring broadened to an RMS radial width of one smoothing length
print(f"\nLinear-theory onset (RMS radial width reaches h = {target:.4f}), full model, h = h(eps=4/9):")
for amp in (1e-15, 1e-10, 1e-6, 1e-3):
    pr = S.predict_onset(spec_f, amp, target)
    print(f"  white-noise relative amplitude {amp:7.0e}: {pr.periods:6.2f} rotation periods")
pr = S.predict_onset(spec_f, 1e-6, target)
w4 = float(pr.width_at(4 * PERIOD))
print(f"  the paper's onset after ~4 periods needs a seed amplitude ~{1e-6 * target / w4:.1e} "
      f"(linear theory: the width is proportional to the seed)")

# ------------------------------------------------------------------ charts
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(7, 4.5))
kk = k[1:]
ax.semilogy(kk, spec_p.growth_rate[1:] * PERIOD, "C0-", lw=2, label="exact roots of (15)")
ax.semilogy(kk, spec_f.growth_rate[1:] * PERIOD, "C1--", label="full linearisation (A4 kept, $\\eta$)")
ax.semilogy(kk, first[1:] * PERIOD, "C2:", lw=2, label="first order (18): $3g\\Phi$, exact $\\Phi$")
ax.semilogy(kk, grow20_derived[1:] * PERIOD, "k-.", lw=1, label="(20) with derived (19)")
ax.semilogy(kk, grow20_printed[1:] * PERIOD, "r:", lw=1, label="(20) as printed")
ax.set_xlabel("wave number $k$")
ax.set_ylabel("growth rate per rotation period")
ax.set_title(f"Paper's ring: n=200, r=0.9, h={h49 / RADIUS / DTH:.2f}$\\Delta\\Theta$ ($\\epsilon$=4/9)")
ax.set_ylim(1e-4, 1e2)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "growth_vs_k.png", dpi=120)
plt.close(fig)

fig, ax = plt.subplots(figsize=(6, 4))
x = [r["h_over_dtheta"] for r in rows]
ax.plot(x, [r["efolding_periods"] for r in rows], "C0o-", label="exact (15)")
ax.plot(x, [r["efolding_periods_full"] for r in rows], "C1x--", label="full linearisation")
ax.plot(x, [r["first_order_periods"] for r in rows], "C2s:", label="first order (18)")
ax.axhline(RING.tau_nu_printed_periods, color="r", lw=0.8, ls=":",
           label=f"printed $\\tau_\\nu$ = {RING.tau_nu_printed_periods:g}")
ax.axhline(tau / (2 * math.pi), color="k", lw=0.8, ls=":", label="printed formula, in periods")
ax.set_xlabel("$h/\\Delta\\Theta$")
ax.set_ylabel("e-folding time of the fastest mode [periods]")
ax.set_yscale("log")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "efolding_vs_h.png", dpi=120)
plt.close(fig)
print(f"\nwrote {out / 'growth_vs_k.png'}, {out / 'efolding_vs_h.png'}; {time.perf_counter() - t0:.1f} s")
