"""Printed numbers checked by arithmetic: the rotation period 5.4 and tau_nu.

Both follow from the paper's own parameters (section 2 and 3): a ring of
n = 200 particles at radius 0.9, alpha = 0.07, c = 0.05, epsilon ~ 4/9 and
Delta Theta = 2 pi / 200.
"""
from __future__ import annotations

import math

from ringtheory.claims import Claim

__all__ = [
    "PAPER_RING",
    "rotation_period",
    "tau_nu_printed_formula",
    "claim_period",
    "claim_tau_nu",
]

#: the single-ring model of sections 2-3, as printed
PAPER_RING = {"n": 200, "radius": 0.9, "alpha": 0.07, "c": 0.05, "epsilon": 4.0 / 9.0}


def rotation_period(radius):
    """Keplerian rotation period ``2 pi r**1.5`` in code units (G M = 1).

    Parameters
    ----------
    radius : float
        Orbital radius (> 0).
    """
    from ringtheory._validation import positive_scalar

    radius = positive_scalar(radius, "radius")
    return 2.0 * math.pi * radius**1.5


def tau_nu_printed_formula(alpha, c, epsilon, delta_theta):
    """The paper's long-wavelength time scale, section 2 (after eq. 20).

    .. math:: \\tau_\\nu \\sim \\frac{\\epsilon \\sqrt{\\pi}\\, \\Delta\\Theta}{6 \\alpha c}

    in ring time units ``sqrt(a**3 / G M)`` (``1 / Omega``), as it follows from
    (20) where ``omega`` is in units of ``Omega``.
    """
    from ringtheory._validation import positive_scalar

    alpha = positive_scalar(alpha, "alpha")
    c = positive_scalar(c, "c")
    epsilon = positive_scalar(epsilon, "epsilon")
    delta_theta = positive_scalar(delta_theta, "delta_theta")
    return epsilon * math.sqrt(math.pi) * delta_theta / (6.0 * alpha * c)


def claim_period(config):
    """``period_5.4``: the ring at radius 0.9 has a rotation period of 5.4 (section 3)."""
    period = rotation_period(PAPER_RING["radius"])
    printed = 5.4
    # the paper gives two significant figures: confirmed if the value rounds to 5.4
    verdict = "confirmed" if round(period, 1) == printed else "corrected"
    return Claim(
        id="period_5.4",
        claim="A ring at dimensionless radius 0.9 has a rotation period of 5.4 time units",
        paper_value="5.4",
        toolkit_value=f"{period:.4f}",
        verdict=verdict,
        evidence=(f"2 pi r^1.5 at r = 0.9 with G M = 1 gives {period:.6f}, which rounds to "
                  f"{round(period, 1)} at the paper's two significant figures "
                  f"(relative difference from 5.4: {(period - printed) / printed:+.2%})."),
        data={"period": period},
    )


def claim_tau_nu(config):
    """``tau_nu``: tau_nu ~ eps sqrt(pi) dTheta / (6 alpha c) ~ 1.178 rotation periods.

    The derivation (unit of tau, the factor 4 of (19), c in ring units, the exact
    spectrum) is ``ringtheory.lattice``'s ``tau_nu`` check; the ledger adds the
    arithmetic of the printed formula.
    """
    from ringtheory.claims import claim_from_check
    from ringtheory.claims.theory import checks_for

    p = PAPER_RING
    tau = tau_nu_printed_formula(p["alpha"], p["c"], p["epsilon"], 2.0 * math.pi / p["n"])
    found = checks_for("tau_nu", "ringtheory.lattice")
    arithmetic = (f"Ledger arithmetic: eps sqrt(pi) dTheta/(6 alpha c) with eps = 4/9, "
                  f"dTheta = 2 pi/200, alpha = 0.07, c = 0.05 is {tau:.4f}, the printed 1.178, "
                  f"but in units of 1/Omega (the roots of (7)-(8) are omega = +-1 = the orbital "
                  f"frequency), i.e. {tau / (2 * math.pi):.4f} rotation periods.")
    statement = ("Time scale of the long-wavelength viscous instability, tau_nu ~ eps sqrt(pi) "
                 "dTheta/(6 alpha c), is about 1.178 rotation periods")
    if not found:
        return Claim(id="tau_nu", claim=statement,
                     paper_value="tau_nu ~ 1.178 rotation periods",
                     toolkit_value=f"{tau:.4f} / Omega = {tau / (2 * math.pi):.4f} rotation periods",
                     verdict="corrected", evidence=arithmetic + " (ringtheory.lattice has no "
                     "tau_nu check, so the exact spectrum is not compared here.)",
                     data={"tau_ring_units": tau})
    claim = claim_from_check(found[0], id="tau_nu", claim=statement, extra_evidence=arithmetic)
    return claim
