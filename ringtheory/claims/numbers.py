"""Printed numbers checked by arithmetic: the rotation period 5.4 and tau_nu.

Both follow from the paper's own parameters (:data:`ringtheory.paper_setup.RING`);
the arithmetic and its rule are the rows ``period_5.4`` and ``tau_nu`` of
:mod:`ringtheory.checks`.
"""
from __future__ import annotations

from ringtheory.claims import claim_from_check

__all__ = ["claim_period", "claim_tau_nu"]


def claim_period(config):
    """``period_5.4``: the ring at radius 0.9 has a rotation period of 5.4 (section 3)."""
    from ringtheory import checks

    return claim_from_check(
        checks.result("period_5.4"),
        claim="A ring at dimensionless radius 0.9 has a rotation period of 5.4 time units")


def claim_tau_nu(config):
    """``tau_nu``: tau_nu ~ eps sqrt(pi) dTheta / (6 alpha c) ~ 1.178 rotation periods.

    ``toolkit_value`` is the fully corrected time scale (the factor 4 of (19), c in
    ring units, in rotation periods at hk = 1); the evidence gives the printed
    formula's own value and the exact spectrum.
    """
    from ringtheory import checks

    return claim_from_check(
        checks.result("tau_nu"),
        claim="Time scale of the long-wavelength viscous instability, tau_nu ~ eps sqrt(pi) "
              "dTheta/(6 alpha c), is about 1.178 rotation periods")
