r"""
Section 1: the spreading annulus against the exact solution
===========================================================

The annulus of Fig. 1 (:math:`r_1 = 0.8`, :math:`r_0 = 0.85`, :math:`r_2 = 0.9`,
:math:`l = 0.025`, :math:`\nu = 2.5\times 10^{-4}`) set up as SPH particles in concentric
rings (:func:`ringtheory.sph.annulus`, here 5 rings and 1,271 particles instead of the
paper's 21 and 22,420), integrated with :func:`ringtheory.sph.run`, and its surface
density beside the Lynden-Bell & Pringle solution after eq. (1)
(:func:`ringtheory.surface_density`).  The rings stay thin and move as wholes, so the
SPH profile is the rings' Lagrangian surface density :math:`M_k/(2\pi R_k\,dR_k)`
(:func:`ringtheory.experiments.annulus.lagrangian_profile`, the ledger's "heavy
points" of Fig. 1).

The ledger's ``fig1`` claim does the same at 7 to 41 rings and over ten revolutions.
"""

# %%
# Set up the annulus and the exact solution
# -----------------------------------------
import matplotlib.pyplot as plt
import numpy as np

import ringtheory as rt
from ringtheory import sph
from ringtheory.experiments.annulus import lagrangian_profile
from ringtheory.model import rotation_period
from ringtheory.paper_setup import ANNULUS

shape = dict(nu=ANNULUS.nu, r0=ANNULUS.r0, l=ANNULUS.l, r1=ANNULUS.r1, r2=ANNULUS.r2)
scene = sph.annulus(5, 1271)
revolution = rotation_period(ANNULUS.r1)          # one revolution at r1, 4.50 code units
print(f"{scene.n} particles in 5 rings; a revolution at r1 lasts {revolution:.3f}")

# %%
# Run it for one revolution at the inner edge
# -------------------------------------------
# The state is sampled at five times; each call of ``sph.run`` continues the last state.
times = np.array([0.0, 0.1, 0.25, 0.5, 1.0]) * revolution
states = [sph.initial_state(scene)]
for t in times[1:]:
    states.append(sph.run(states[-1], t, progress=False))

r = np.linspace(0.74, 0.96, 300)
fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
for t, state, colour in zip(times, states, plt.cm.viridis(np.linspace(0, 0.85, len(times)))):
    ax.plot(r, rt.surface_density(r, t, **shape), color=colour,
            label=f"exact, t = {t / revolution:.2f} rev")
    x, m, ring = np.asarray(state.positions), np.asarray(state.masses), scene.ring_index
    R = np.array([np.hypot(*x[ring == k].T).mean() for k in range(5)])
    sigma = lagrangian_profile(R, [m[ring == k].sum() for k in range(5)])
    ax.plot(R, sigma, "o", color=colour, ms=6, mec="k")
    exact = rt.surface_density(R, t, **shape)
    print(f"t = {t / revolution:4.2f} rev: L1 = {np.abs(sigma - exact).sum() / exact.sum():.3f}")
ax.set(xlabel="r", ylabel=r"$\Sigma$", title="SPH annulus (points) and the exact solution")
ax.legend(fontsize=8)

# %%
# The particles after one revolution.  At 5 rings the profile leaves the exact one after
# about a third of a revolution (L1 above) and the inner ring breaks up after about two
# (the Reynolds-scan example); the ledger's ``fig1`` and ``inner_edge_onset`` claims
# follow the annulus at 7 to 41 rings.
x = np.asarray(states[-1].positions)
fig, ax = plt.subplots(figsize=(5, 5), layout="constrained")
ax.plot(x[:, 0], x[:, 1], ".", ms=1.5)
ax.set(aspect="equal", xlabel="x", ylabel="y", title="t = 1 revolution at r1")
