"""Printed numbers checked by arithmetic: the rotation period 5.4 and tau_nu.

Both follow from the paper's own parameters (:data:`ringtheory.paper_setup.RING`);
the arithmetic and its rule are the rows ``period_5.4`` and ``tau_nu`` of
:mod:`ringtheory.checks`.
"""
from __future__ import annotations

from ringtheory.claims import claim_from_check

__all__ = ["claim_period", "claim_tau_nu"]


def claim_period(config):
    """``period_5.4``: the ring at radius 0.9 has a rotation period of 5.4 (section 3).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.numbers import claim_period
    >>> claim = claim_period(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.id, claim.paper_value, claim.toolkit_value, claim.verdict
    ('period_5.4', '5.4', '5.3647', 'confirmed')
    """
    from ringtheory import checks

    return claim_from_check(
        checks.result("period_5.4"),
        claim="A ring at dimensionless radius 0.9 has a rotation period of 5.4 time units")


def claim_tau_nu(config):
    """``tau_nu``: tau_nu ~ eps sqrt(pi) dTheta / (6 alpha c) ~ 1.178 rotation periods.

    ``toolkit_value`` is the fully corrected time scale (the factor 4 of (19), c in
    ring units, in rotation periods at hk = 1); the evidence gives the printed
    formula's own value and the exact spectrum.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig
    >>> from ringtheory.claims.numbers import claim_tau_nu
    >>> claim = claim_tau_nu(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False))
    >>> claim.id, claim.verdict, claim.toolkit_value
    ('tau_nu', 'corrected', '0.791 rotation periods at hk = 1 (4.969/Omega)')
    """
    from ringtheory import checks

    return claim_from_check(
        checks.result("tau_nu"),
        claim="Time scale of the long-wavelength viscous instability, tau_nu ~ eps sqrt(pi) "
              "dTheta/(6 alpha c), is about 1.178 rotation periods")


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = (("tau_nu", claim_tau_nu), ("period_5.4", claim_period))
