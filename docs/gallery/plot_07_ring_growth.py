r"""
Section 3: a single ring's growth spectrum, measured by SPH
===========================================================

The linear theory of section 2 predicts, for each azimuthal mode :math:`k` of the ring,
the growth rate of the unstable :math:`\omega \approx \gamma` branch of the cubic (15)
(:func:`ringtheory.growth_rates`, exact lattice sums; first order it is
:math:`3 g \Phi`, eq. (18)).  :func:`ringtheory.measure_growth_rate` seeds the SPH ring
with the eigenmode of mode :math:`k`, runs it and fits the growth of the mode's
amplitude.  The paper's ring: 200 particles at :math:`r = 0.9`, :math:`\alpha = 0.07`,
:math:`c = 0.05`, :math:`h` giving :math:`\epsilon = 4/9`.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import ringtheory as rt
from ringtheory.lattice import h_for_epsilon
from ringtheory.model import rotation_period
from ringtheory.paper_setup import RING

h = h_for_epsilon(RING.n, RING.epsilon) * RING.radius     # epsilon = 4/9
spectrum = rt.growth_rates(RING.n, RING.radius, h, RING.alpha, RING.c)
full = rt.growth_rates(RING.n, RING.radius, h, RING.alpha, RING.c, model="full")
k = np.arange(len(spectrum.growth_rate))
period = rotation_period(RING.radius)
print(f"h = {h:.5f}; fastest mode k = {k[np.argmax(spectrum.growth_rate)]}, "
      f"e-folding time {1 / spectrum.growth_rate.max() / period:.3f} periods")

# %%
# Measure a few modes with SPH (each a fraction of a second to a few seconds: the run
# lasts 3.5 predicted e-foldings, so slow modes cost most).
ks = (10, 20, 35, 50, 75, 100)
measured = [rt.measure_growth_rate(RING.n, RING.radius, h, RING.alpha, RING.c, kk) for kk in ks]
for kk, m in zip(ks, measured):
    print(f"k = {kk:3d}: SPH {m:.5f}, (15) {spectrum.growth_rate[kk]:.5f}, "
          f"ratio {m / spectrum.growth_rate[kk]:.4f}")

fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
ax.plot(k, spectrum.growth_rate, label="(15), force (11)-(12)")
ax.plot(k, full.growth_rate, "--", label="(15), full linearisation")
ax.plot(ks, measured, "o", mec="k", label="SPH measurement")
ax.set(xlabel="mode k", ylabel="growth rate (per code time)", xlim=(0, RING.n // 2),
       title="Growth rate of the paper's ring")
ax.legend()
