"""Section 3: printed numbers of the simulations that follow by arithmetic.

The measured claims of section 3 (growth, break-up, Fig. 2, the double ring)
need SPH runs and live in :mod:`ringtheory.claims.ring` and
:mod:`ringtheory.claims.double_ring`.
"""
from __future__ import annotations

from ringtheory.checks.rules import Close, Row
from ringtheory.model import rotation_period
from ringtheory.paper_setup import RING

__all__ = ["ROWS"]

PERIOD = Row(
    "period_5.4", "rotation period of the ring at radius 0.9",
    derived=lambda: rotation_period(RING.radius), printed=lambda: RING.period_printed,
    # the paper gives two significant figures: agreement means the value rounds to 5.4
    rule=Close(atol=0.05, why="the printed 5.4 has two significant figures"),
    describe=lambda d, p: (f"{p:g}", f"{d:.4f}",
                           f"2 pi r^1.5 at r = {RING.radius:g} with G M = 1 gives {d:.6f}, which "
                           f"rounds to {round(d, 1)} at the paper's two significant figures "
                           f"(relative difference from {p:g}: {(d - p) / p:+.2%})."),
    data=lambda d, p: {"period": d},
)

#: the arithmetic checks of section 3
ROWS = (PERIOD,)
