r"""
Section 3: the double ring, closer and farther than 2h
======================================================

The paper: two rings less than :math:`2h` apart act as one; farther apart, the inner
ring breaks up first (after about four rotation periods) and the outer one at its
equivalent phase.  Here :func:`ringtheory.sph.double_ring` at separations of 1 h and
3 h, seeded with the noise whose predicted single-ring onset is four periods (the
ledger's ``double_ring_2h`` claim runs 1, 1.5, 2.5 and 3 h for ten periods).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

from ringtheory import sph
from ringtheory.criteria import ONSET_WIDTH_OVER_H
from ringtheory.experiments.ring import noise_for_onset, paper_ring_h
from ringtheory.model import rotation_period
from ringtheory.paper_setup import RING

h = paper_ring_h()
noise = noise_for_onset(RING.onset_periods, h, ONSET_WIDTH_OVER_H * h)
period = rotation_period(RING.radius)
print(f"h = {h:.5f}, noise {noise:.2e}, period at r = 0.9: {period:.3f}")

# %%
# Run both separations for eight periods, recording each ring's rms radial width.
periods = np.linspace(0, 8, 33)
runs = {}
for separation in (1.0, 3.0):
    state = sph.initial_state(sph.double_ring(separation, h=h, noise=noise, seed=1))
    widths = [sph.ring_width(state)]
    for p in periods[1:]:
        state = sph.run(state, p * period, progress=False)
        widths.append(sph.ring_width(state))
    runs[separation] = (np.array(widths), np.asarray(state.positions))

fig, axes = plt.subplots(1, 2, figsize=(9, 4), layout="constrained", sharey=True)
for ax, (separation, (widths, _)) in zip(axes, runs.items()):
    for ring, style in ((0, "-"), (1, "--")):
        ax.semilogy(periods, widths[:, ring] / h, style, label=f"ring {ring}")
    ax.axhline(ONSET_WIDTH_OVER_H, color="k", lw=0.8)
    ax.set(xlabel="rotation periods at r = 0.9", title=f"separation {separation:g} h")
axes[0].set_ylabel("rms radial width / h")
axes[0].legend()

# %%
# The particles at the end: at 1 h the two rings have merged into one band.
fig, axes = plt.subplots(1, 2, figsize=(9, 4.5), layout="constrained")
for ax, (separation, (_, x)) in zip(axes, runs.items()):
    ax.plot(x[:, 0], x[:, 1], ".", ms=2)
    ax.set(aspect="equal", title=f"separation {separation:g} h, 8 periods")
