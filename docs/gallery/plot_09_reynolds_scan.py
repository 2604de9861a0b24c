r"""
Sections 1 and 4: the annulus across its Reynolds number (a reduced scan)
=========================================================================

The paper never gives :math:`G M`, so the annulus's Reynolds number
:math:`Re = r_1^2\Omega(r_1)/\nu = \sqrt{G M r_1}/\nu` (3,578 at :math:`G M = 1`) is
open.  The ledger's ``fig1_reynolds`` and ``breakup_origin`` claims scan it
(:mod:`ringtheory.experiments.annulus_reynolds`): :math:`Re = K\,Re_1` with
:math:`G M = K^2` at the printed :math:`\nu`.  Here the same run code,
:func:`~ringtheory.experiments.annulus_reynolds.scan_task`, at 5 rings for a few K and six
revolutions at :math:`r_1` (the ledger: 7 to 21 rings, 15 revolutions).
"""

# %%
import os
import pathlib
import tempfile

import matplotlib.pyplot as plt

from ringtheory.criteria import BREAKUP_SCATTER
from ringtheory.experiments.annulus_reynolds import scan_task

out = pathlib.Path(os.environ.get("RINGTHEORY_GALLERY_OUT") or tempfile.mkdtemp()) / "reynolds"
factors = (0.5, 1, 2, 4)
rows = {K: scan_task(str(out), n_rings=5, reynolds_factor=K, revolutions=6) for K in factors}
for K, row in rows.items():
    o = row["observables"]
    breakup = o["breakup_01_revolutions"]
    breakup = "none" if breakup is None else f"{breakup:.2f} rev"
    print(f"K = {K:>3}: Re = {o['reynolds']:6.0f}, L1 > 0.05 from {o['l1_005_revolutions']:.2f} rev, "
          f"break-up (0.1 dr) {breakup}, {o['pattern']}")

# %%
# L1 distance to the exact solution, and the innermost ring's scatter, against
# revolutions at r1.
fig, axes = plt.subplots(1, 2, figsize=(9, 4), layout="constrained")
for K, row in rows.items():
    s = row["series"]
    label = f"K = {K:g} (Re = {s['reynolds']:.0f})"
    axes[0].plot(s["revolutions"], s["l1"], label=label)
    axes[1].semilogy(s["revolutions"], s["ring0_scatter_dr"], label=label)
axes[0].set(xlabel="revolutions at r1", ylabel="L1 to the exact profile")
axes[1].axhline(BREAKUP_SCATTER, color="k", lw=0.8)
axes[1].set(xlabel="revolutions at r1", ylabel="ring 0 scatter / dr")
axes[0].legend(fontsize=8)
