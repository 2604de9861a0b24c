"""The numbers the paper gives for its models, each cited to where it is printed.

Maddison, Murray & Monaghan (1995).  Everything else in the toolkit imports
these; a number the paper does not state (the ring's h, the noise level) is
not here but chosen, and justified, where it is used.

Code units G M = 1, the units of these numbers (a rotation period at radius r is
``2 pi r**1.5``, :func:`ringtheory.model.rotation_period`; the paper never gives G M,
and the toolkit takes it as ``gm`` where the orbit enters).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["ANNULUS", "DOUBLE_RING", "RING", "AnnulusSetup", "DoubleRingSetup", "RingSetup"]


@dataclass(frozen=True)
class RingSetup:
    """The single ring of sections 2 and 3.

    Attributes
    ----------
    n : int
        "approximately 200 equally spaced particles" (section 3).
    radius : float
        "placed at dimensionless radius of 0.9" (section 3).
    alpha, c : float
        "alpha = 0.07, c = 0.05" (section 2, after (20); repeated in section 3).
    epsilon : float
        "epsilon ~ 4/9" (section 2, after (20)); h is not stated.
    period_printed : float
        "a rotational period of 5.4 dimensionless time units" (section 3).
    tau_nu_printed_periods : float
        "tau_nu ~ 1.178 rotation periods" (section 2, after (20)).
    onset_periods : float
        "the viscous instability sets in after approximately four rotation periods" (section 3).
    fig2_periods : tuple of float
        Snapshot times of Fig. 2, "0.2, 4.1 and 5.8 rotational periods" (caption).

    Examples
    --------
    >>> from ringtheory.model import rotation_period
    >>> from ringtheory.paper_setup import RING, RingSetup
    >>> RING.n, RING.radius, RING.alpha, RING.c
    (200, 0.9, 0.07, 0.05)
    >>> round(rotation_period(RING.radius), 2), RING.period_printed     # 2 pi 0.9**1.5
    (5.36, 5.4)
    >>> round(RingSetup(n=100).dtheta, 6)                  # 2 pi / n of a coarser ring
    0.062832
    """

    n: int = 200
    radius: float = 0.9
    alpha: float = 0.07
    c: float = 0.05
    epsilon: float = 4.0 / 9.0
    period_printed: float = 5.4
    tau_nu_printed_periods: float = 1.178
    onset_periods: float = 4.0
    fig2_periods: tuple = (0.2, 4.1, 5.8)

    @property
    def dtheta(self):
        """Azimuthal particle spacing ``Delta Theta = 2 pi / n`` (section 2, after (19))."""
        return 2.0 * math.pi / self.n

    @property
    def c_ring(self):
        """The sound speed in ring units, ``c sqrt(a / G M)`` (the linear theory's unit)."""
        return self.c * math.sqrt(self.radius)


@dataclass(frozen=True)
class DoubleRingSetup:
    """The double ring of section 3 (same ring parameters as :data:`RING`).

    Attributes
    ----------
    threshold_h : float
        "less than 2h (the radius of influence of the SPH kernel)" (section 3).
    onset_periods : float
        "The inner rings broke up first after four rotation periods" (section 3).
    indistinguishable_orbits : float
        "The two rings were indistinguishable after eight orbits" (section 3).

    Examples
    --------
    >>> from ringtheory.paper_setup import DOUBLE_RING, RING
    >>> DOUBLE_RING.threshold_h, DOUBLE_RING.onset_periods, RING.onset_periods
    (2.0, 4.0, 4.0)
    """

    threshold_h: float = 2.0
    onset_periods: float = 4.0
    indistinguishable_orbits: float = 8.0


@dataclass(frozen=True)
class AnnulusSetup:
    """The spreading Gaussian annulus of section 1 and Fig. 1.

    Attributes
    ----------
    r1, r0, r2, l, nu : float
        "r1 = 0.80, r0 = 0.85, r2 = 0.90, l = 0.025 and nu = 2.5e-4" (Fig. 1 caption);
        the initial profile is (1).
    n_rings, n_particles : int
        "22,420 particles in 21 rings" (section 1).
    breakup_revolutions : float
        "After ten revolutions of the particles at r = r1 the inner edge of the
        disk started to break up" (section 1).

    Examples
    --------
    >>> from ringtheory.paper_setup import ANNULUS
    >>> ANNULUS.profile
    {'r0': 0.85, 'l': 0.025, 'r1': 0.8, 'r2': 0.9}
    >>> ANNULUS.nu, ANNULUS.n_particles // ANNULUS.n_rings      # about 1067 particles a ring
    (0.00025, 1067)
    """

    r1: float = 0.80
    r0: float = 0.85
    r2: float = 0.90
    l: float = 0.025  # noqa: E741 -- the paper's symbol
    nu: float = 2.5e-4
    n_rings: int = 21
    n_particles: int = 22420
    breakup_revolutions: float = 10.0

    @property
    def profile(self):
        """``dict(r0=, l=, r1=, r2=)``: the keyword arguments of the spreading solution."""
        return {"r0": self.r0, "l": self.l, "r1": self.r1, "r2": self.r2}


#: the single ring (sections 2 and 3)
RING = RingSetup()
#: the double ring (section 3)
DOUBLE_RING = DoubleRingSetup()
#: the spreading annulus (section 1, Fig. 1)
ANNULUS = AnnulusSetup()
