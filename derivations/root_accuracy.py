"""Where the first-order roots (16)-(18) of the dispersion relation (15) fail.

Maps the relative error of the first-order frequency shifts gamma against the
exact roots of (15) on a log grid of g Phi and g Psi (the cubic depends on
nothing else), for the three branches omega ~ gamma, 1 + gamma, -1 + gamma.
Prints where the error passes 1 % and 10 % along rays Psi/Phi = const, and
the (g Phi, g Psi) of the paper's ring (n = 200, alpha = 0.07, c = 0.05 at
r = 0.9, epsilon ~ 4/9) for every k with Psi > 0.  Negative Psi needs no
separate map: omega(-Psi) = -conj(omega(Psi)) with the +-1 branches swapped
(tests/test_dispersion.py checks this), so the error of branch 1+gamma at -Psi
is that of branch -1+gamma at +Psi.

Writes ``root_accuracy.png`` (three panels, 1 % and 10 % contours).

Run time: about 15 s.  Run:  python derivations/root_accuracy.py [--out DIR]
"""
import argparse
import pathlib
import time

import numpy as np

from ringtheory.dispersion import (
    dispersion_roots,
    error_crossing,
    first_order_error,
    perturbative_roots,
)
from ringtheory.lattice import h_for_epsilon, lattice_sums, ring_epsilon
from ringtheory.paper_setup import RING
from ringtheory.spectrum import ring_g

# ------------------------------------------------------------------ setup
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="derivation_output", help="directory for the PNG")
parser.add_argument("--points", type=int, default=101, help="grid points per axis")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
t0 = time.perf_counter()

x = np.geomspace(1e-4, 10.0, args.points)     # g Phi
y = np.geomspace(1e-6, 10.0, args.points)     # g Psi
X, Y = np.meshgrid(x, y)

# ------------------------------------------------------------------ derive
err = first_order_error(X, Y)                 # (ny, nx, 3)
branches = ["omega ~ gamma  (18)", "omega ~ 1 + gamma  (16)", "omega ~ -1 + gamma  (17)"]

print("Relative error of the first-order shift gamma, |gamma_1st - gamma| / |gamma|")
print(f"grid: g Phi in [1e-4, 10], g Psi in [1e-6, 10], {args.points} x {args.points} log-spaced\n")
ratios = (0.0, 0.5, 1.0, 2.0, 3.0)
for b, name in enumerate(branches):
    print(name)
    print("   Psi/Phi    g Phi at 1 %    g Phi at 10 %")
    for r in ratios:
        c1 = error_crossing(r, 0.01, b)
        c10 = error_crossing(r, 0.10, b)
        note = "   (first-order gamma = 0 on this ray)" if (b == 1 and r == 2.0) else ""
        print(f"   {r:7.2f}    {c1:12.4g}    {c10:12.4g}{note}")
    frac1 = np.mean(err[..., b] > 0.01)
    frac10 = np.mean(err[..., b] > 0.10)
    print(f"   fraction of the map above 1 %: {frac1:.2f}, above 10 %: {frac10:.2f}\n")

print("Small-g law (second order of ringtheory.linear.perturbative_gammas):")
print("   growth branch: error ~ 2 |g Psi|;  +-1 branches: error ~ |4x^2 -+ 3xy + y^2/2| / |2x -+ y|")
print("   (x = g Phi, y = g Psi): (16) fails near Psi = 2 Phi, where its first-order shift vanishes.\n")

# the paper's ring (ringtheory.paper_setup.RING), for orientation
n, radius, alpha, c = RING.n, RING.radius, RING.alpha, RING.c
# h with epsilon = 4/9 (the paper's value), found from the lattice's own epsilon
h_ring = float(h_for_epsilon(n, RING.epsilon))
g = float(ring_g(n, radius, h_ring * radius, alpha, c))
ks = np.arange(1, n // 2 + 1)
Phi, Psi = lattice_sums(ks, n, h_ring)
gx, gy = g * np.asarray(Phi), g * np.asarray(Psi)
e_ring = first_order_error(gx, gy)
kmax = int(ks[np.argmax(gx)])
print(f"paper's ring (n={n}, h/a={h_ring:.4g}, epsilon={float(ring_epsilon(n, h_ring)):.3f}, g={g:.3g}):")
print(f"   max g Phi = {gx.max():.3g} at k = {kmax}; max |g Psi| = {np.abs(gy).max():.3g}")
print(f"   max first-order error over k: growth {e_ring[:, 0].max():.2%}, "
      f"1+gamma {e_ring[:, 1].max():.2%}, -1+gamma {e_ring[:, 2].max():.2%}")
j = int(np.argmax(gx))
exact = -dispersion_roots(g, Phi[j], Psi[j])[0].imag
first = -perturbative_roots(g, Phi[j], Psi[j])[0].imag
print(f"   at k = {kmax}: growth rate per tau exact {exact:.5g}, first order 3 g Phi = {first:.5g} "
      f"(ratio {first / exact:.4f})")
inside = (gy >= y[0]) & (gx >= x[0])
ring_pts = (gx[inside], gy[inside])

# ------------------------------------------------------------------ plot
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), sharey=True)
levels = np.array([1e-4, 1e-3, 1e-2, 1e-1, 1, 10])
for b, ax in enumerate(axes):
    e = np.clip(err[..., b], 1e-6, 1e3)
    cf = ax.contourf(X, Y, np.log10(e), levels=np.arange(-6, 3.5, 0.5), cmap="viridis")
    cs = ax.contour(X, Y, e, levels=[0.01, 0.1], colors=["w", "r"], linewidths=1.5)
    ax.clabel(cs, fmt={0.01: "1%", 0.1: "10%"})
    if ring_pts is not None:
        ax.plot(*ring_pts, "k.", ms=2, label="paper's ring, k = 1..100 (g Psi > 1e-6)")
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(y[0], y[-1])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("g Phi")
    ax.set_title(branches[b])
axes[0].set_ylabel("g Psi")
if ring_pts is not None:
    axes[0].legend(loc="lower right", fontsize=7)
fig.colorbar(cf, ax=axes, label="log10 relative error of gamma (first order)")
path = out / "root_accuracy.png"
fig.savefig(path, dpi=110)
plt.close(fig)
print(f"wrote {path}  ({time.perf_counter() - t0:.1f} s)")
