"""Equations (2), (5)-(8), (11)-(20): the theory modules' own checks, as ledger claims.

The derivations live in the theory modules (``ringtheory.spreading``,
``ringtheory.linear``, ``ringtheory.lattice``); each exposes
``equation_checks() -> list[Check]``.  This module runs each provider once per
process and turns the checks whose id names an equation into ledger claims
(:func:`ringtheory.claims.claim_from_check`).  Several checks with the same
equation number (``eq15``, ``eq15_roots`` ...) are merged: the ledger verdict is
the least favourable of them, and every piece of evidence is kept.
"""
from __future__ import annotations

import functools
import importlib
import re

from ringtheory.claims import Claim, claim_from_check

__all__ = ["PROVIDER_OF", "provider_checks", "checks_for", "equation_claim"] + [
    f"claim_eq{n}" for n in (2, 5, 6, 7, 8, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20)
] + ["claim_A4", "claim_stability_minus", "claim_stability_plus", "claim_epsilon",
     "claim_short_wavelength", "claim_A4_reduction", "claim_eq15_full", "claim_k0_force",
     "claim_greens_function", "claim_pringle_vr"]

#: equation id -> theory module whose equation_checks() covers it (INTERFACES.md)
PROVIDER_OF = {
    "eq2": "ringtheory.spreading",
    **{f"eq{n}": "ringtheory.linear" for n in (5, 6, 7, 8, 11, 12, 13, 14, 15, 16, 17, 18)},
    "eq19": "ringtheory.lattice",
    "eq20": "ringtheory.lattice",
    # further statements of section 2 and the appendix
    "A4": "ringtheory.linear",
    "stability_2Phi_minus_Psi": "ringtheory.lattice",
    "stability_2Phi_plus_Psi": "ringtheory.lattice",
    "epsilon_4_9": "ringtheory.lattice",
    "short_wavelength_fastest": "ringtheory.lattice",
    "A4_reduction": "ringtheory.linear",
    "eq15_full": "ringtheory.linear",
    "k0_force": "ringtheory.linear",
    "greens_function_solution": "ringtheory.spreading",
    "pringle_vr": "ringtheory.spreading",
}

#: the statement each equation makes, for the ledger
STATEMENTS = {
    "eq2": "Small-t approximation to the Green's-function solution for the spreading annulus",
    "eq5": "Linearised radial equation of motion: q'' - 3q - 2 sigma' = a^2 F_r / GM",
    "eq6": "Linearised azimuthal equation of motion: sigma'' + 2 q' = a^2 F_phi / GM",
    "eq7": "Inviscid radial equation q'' - 3q - 2 sigma' = 0",
    "eq8": "Inviscid azimuthal equation sigma'' + 2 q' = 0",
    "eq11": "Linearised radial SPH viscous force, -(g/2) sum (sigma_j' - sigma_i') sin(zeta) W",
    "eq12": "Linearised tangential SPH viscous force, (g/2) sum (sigma_j' - sigma_i')(1 + cos zeta) W",
    "eq13": "Mode equation (-omega^2 - 3) A - 2 i omega B = g B omega Psi",
    "eq14": "Mode equation -omega^2 B + 2 i omega A = -g B i omega Phi",
    "eq15": "Dispersion relation omega^3 - i g Phi omega^2 + (2 i g Psi - 1) omega - 3 i g Phi = 0",
    "eq16": "Perturbative root near omega = 1: gamma = i g (2 Phi - Psi)",
    "eq17": "Perturbative root near omega = -1: gamma = i g (2 Phi + Psi)",
    "eq18": "Perturbative unstable root near omega = 0: gamma = -3 i g Phi",
    "eq19": "Long-wavelength lattice sum Phi ~ k^2 h / (sqrt(pi) dTheta)",
    "eq20": "Long-wavelength growth omega ~ -6 alpha i c (hk)^2 / (eps sqrt(pi) dTheta)",
    "A4": "Appendix: s = v_ij.r_ij = (q_i' + q_j')(1 - cos zeta) + (sigma_j' - sigma_i') sin zeta, "
          "first term negligible",
    "stability_2Phi_minus_Psi": "2 Phi - Psi >= 0 for all k: the omega = 1 + gamma mode is stable",
    "stability_2Phi_plus_Psi": "2 Phi + Psi >= 0 for all k: the omega = -1 + gamma mode is stable",
    "epsilon_4_9": "In the models run, epsilon ~ 4/9",
    "short_wavelength_fastest": "Instabilities with wavelength about a particle spacing grow fastest",
    "A4_reduction": "Since 0 < zeta << 1 the first term of (A4) can be neglected: "
                    "s ~ (sigma_j' - sigma_i') sin zeta",
    "eq15_full": "(15) is the dispersion relation of the SPH ring (with the first term of (A4) "
                 "kept)",
    "k0_force": "If k = 0 both Psi and Phi vanish, thus F_r = F_phi = 0",
    "greens_function_solution": "The Green's-function integral is the solution for the "
                                "initial annulus (1) with constant nu",
    "pringle_vr": "Initial radial velocity v_r = -3/(Sigma R^1/2) d/dR[nu Sigma R^1/2] "
                  "(Pringle 1981)",
}

_RANK = {"confirmed": 0, "corrected": 1, "not reproduced": 2}


@functools.cache
def provider_checks(module_name):
    """``equation_checks()`` of ``module_name``, computed once per process (tuple)."""
    module = importlib.import_module(module_name)
    return tuple(module.equation_checks())


#: provider check ids that also cover a ledger id they do not start with
ALIASES = {"eq8": ("eq7_8",), "eq7": ("eq7_8",)}

#: ledger ids that must match the provider's id exactly (their longer relatives are
#: separate ledger entries)
EXACT = {"A4", "eq15"}


def checks_for(eq_id, module_name=None):
    """Every check of the provider whose id is ``eq_id`` or starts with it.

    ``eq1`` does not match ``eq15``: after the equation id the next character
    must not be a digit.  ``eq8`` also takes the ``eq7_8...`` checks
    (:data:`ALIASES`); the ids in :data:`EXACT` take only their own check.
    """
    module_name = module_name or PROVIDER_OF[eq_id]
    if eq_id in EXACT:
        return [c for c in provider_checks(module_name) if str(c.id) == eq_id]
    pattern = re.compile(rf"^{re.escape(eq_id)}(?!\d)", re.IGNORECASE)
    alias = ALIASES.get(eq_id, ())
    return [c for c in provider_checks(module_name)
            if pattern.match(str(c.id)) or (alias and str(c.id).startswith(alias))]


def equation_claim(eq_id):
    """The ledger claim for one equation, merged from its provider's checks."""
    module_name = PROVIDER_OF[eq_id]
    found = checks_for(eq_id, module_name)
    if not found:
        ids = [c.id for c in provider_checks(module_name)]
        return Claim(
            id=eq_id, claim=STATEMENTS[eq_id], paper_value="(see paper)", toolkit_value="",
            verdict="not reproduced",
            evidence=f"{module_name}.equation_checks() has no check for {eq_id} "
                     f"(its ids: {ids}); the ledger cannot state a result it did not compute.")
    claims = [claim_from_check(c, id=eq_id) for c in found]
    worst = max(claims, key=lambda c: _RANK[c.verdict])
    if len(claims) == 1:
        only = claims[0]
        return Claim(id=eq_id, claim=STATEMENTS[eq_id], paper_value=only.paper_value,
                     toolkit_value=only.toolkit_value, verdict=only.verdict,
                     evidence=f"{module_name} check [{found[0].id}]: {only.evidence}",
                     data={"checks": [found[0].id]})
    evidence = " ".join(f"[{chk.id}] {c.verdict}: {c.evidence}" for chk, c in zip(found, claims))
    return Claim(
        id=eq_id, claim=STATEMENTS[eq_id],
        paper_value=claims[0].paper_value,
        toolkit_value=" ; ".join(f"[{chk.id}] {c.toolkit_value}" for chk, c in zip(found, claims)),
        verdict=worst.verdict,
        evidence=f"{module_name}: {len(found)} checks, the least favourable verdict stands. "
                 + evidence,
        data={"checks": [c.id for c in found]},
    )


def _make(eq_id):
    def claim_fn(config):
        return equation_claim(eq_id)

    claim_fn.__name__ = f"claim_{eq_id}"
    claim_fn.__doc__ = f"``{eq_id}``: {STATEMENTS[eq_id]} (from {PROVIDER_OF[eq_id]})."
    return claim_fn


claim_eq2 = _make("eq2")
claim_eq5 = _make("eq5")
claim_eq6 = _make("eq6")
claim_eq7 = _make("eq7")
claim_eq8 = _make("eq8")
claim_eq11 = _make("eq11")
claim_eq12 = _make("eq12")
claim_eq13 = _make("eq13")
claim_eq14 = _make("eq14")
claim_eq15 = _make("eq15")
claim_eq16 = _make("eq16")
claim_eq17 = _make("eq17")
claim_eq18 = _make("eq18")
claim_eq19 = _make("eq19")
claim_eq20 = _make("eq20")
claim_A4 = _make("A4")
claim_stability_minus = _make("stability_2Phi_minus_Psi")
claim_stability_plus = _make("stability_2Phi_plus_Psi")
claim_epsilon = _make("epsilon_4_9")
claim_short_wavelength = _make("short_wavelength_fastest")
claim_A4_reduction = _make("A4_reduction")
claim_eq15_full = _make("eq15_full")
claim_k0_force = _make("k0_force")
claim_greens_function = _make("greens_function_solution")
claim_pringle_vr = _make("pringle_vr")
