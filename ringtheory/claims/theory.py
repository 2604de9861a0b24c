"""Equations (2), (5)-(8), (11)-(20) and the statements around them, as ledger claims.

Each claim of this module rests on named rows of the checks registry
(:func:`ringtheory.checks.rows`), listed in :data:`THEORY_CLAIMS`; when a claim
rests on several rows the ledger verdict is the least favourable of theirs,
and every piece of evidence is kept.
"""
from __future__ import annotations

from ringtheory.checks.rules import CONFIRMED
from ringtheory.claims import Claim, claim_from_check

__all__ = ["THEORY_CLAIMS", "STATEMENTS", "claim_function", "combined_falsifiability",
           "equation_claim"]

#: ledger claim id -> (the statement, the check ids it rests on), in the paper's order
THEORY_CLAIMS = {
    "greens_function_solution": (
        "The Green's-function integral is the solution for the initial annulus (1) with "
        "constant nu", ("greens_function_solution",)),
    "eq2": ("Small-t approximation to the Green's-function solution for the spreading annulus",
            ("eq2",)),
    "pringle_vr": ("Initial radial velocity v_r = -3/(Sigma R^1/2) d/dR[nu Sigma R^1/2] "
                   "(Pringle 1981)", ("pringle_vr",)),
    "eq5": ("Linearised radial equation of motion: q'' - 3q - 2 sigma' = a^2 F_r / GM", ("eq5",)),
    "eq6": ("Linearised azimuthal equation of motion: sigma'' + 2 q' = a^2 F_phi / GM", ("eq6",)),
    "eq7": ("Inviscid radial equation q'' - 3q - 2 sigma' = 0", ("eq7_8_roots",)),
    "eq8": ("Inviscid azimuthal equation sigma'' + 2 q' = 0", ("eq7_8_roots",)),
    "eq11": ("Linearised radial SPH viscous force, -(g/2) sum (sigma_j' - sigma_i') sin(zeta) W",
             ("eq11",)),
    "eq12": ("Linearised tangential SPH viscous force, (g/2) sum (sigma_j' - sigma_i')(1 + cos "
             "zeta) W", ("eq12",)),
    "eq13": ("Mode equation (-omega^2 - 3) A - 2 i omega B = g B omega Psi", ("eq13",)),
    "eq14": ("Mode equation -omega^2 B + 2 i omega A = -g B i omega Phi", ("eq14",)),
    "eq15": ("Dispersion relation omega^3 - i g Phi omega^2 + (2 i g Psi - 1) omega - 3 i g Phi "
             "= 0", ("eq15",)),
    "eq15_full": ("(15) is the dispersion relation of the SPH ring (with the first term of (A4) "
                  "kept)", ("eq15_full",)),
    "k0_force": ("If k = 0 both Psi and Phi vanish, thus F_r = F_phi = 0", ("k0_force",)),
    "eq16": ("Perturbative root near omega = 1: gamma = i g (2 Phi - Psi)", ("eq16",)),
    "eq17": ("Perturbative root near omega = -1: gamma = i g (2 Phi + Psi)", ("eq17",)),
    "eq18": ("Perturbative unstable root near omega = 0: gamma = -3 i g Phi",
             ("eq18", "eq18_exact", "eq18_validity")),
    "eq19": ("Long-wavelength lattice sum Phi ~ k^2 h / (sqrt(pi) dTheta)", ("eq19",)),
    "eq20": ("Long-wavelength growth omega ~ -6 alpha i c (hk)^2 / (eps sqrt(pi) dTheta)",
             ("eq20",)),
    "stability_2Phi_minus_Psi": ("2 Phi - Psi >= 0 for all k: the omega = 1 + gamma mode is "
                                 "stable", ("stability_2Phi_minus_Psi",)),
    "stability_2Phi_plus_Psi": ("2 Phi + Psi >= 0 for all k: the omega = -1 + gamma mode is "
                                "stable", ("stability_2Phi_plus_Psi",)),
    "epsilon_4_9": ("In the models run, epsilon ~ 4/9", ("epsilon_4_9",)),
    "short_wavelength_fastest": ("Instabilities with wavelength about a particle spacing grow "
                                 "fastest", ("short_wavelength_fastest",)),
    "A4": ("Appendix: s = v_ij.r_ij = (q_i' + q_j')(1 - cos zeta) + (sigma_j' - sigma_i') sin "
           "zeta, first term negligible", ("A4",)),
    "A4_reduction": ("Since 0 < zeta << 1 the first term of (A4) can be neglected: s ~ "
                     "(sigma_j' - sigma_i') sin zeta", ("A4_reduction",)),
}

#: ledger claim id -> its statement
STATEMENTS = {cid: statement for cid, (statement, _) in THEORY_CLAIMS.items()}


def equation_claim(claim_id):
    """The ledger claim ``claim_id``, from the checks it rests on.

    Examples
    --------
    >>> from ringtheory.claims.theory import equation_claim
    >>> claim = equation_claim("eq7")
    >>> claim.id, claim.verdict, claim.data
    ('eq7', 'confirmed', {'checks': ['eq7_8_roots']})
    """
    from ringtheory import checks
    from ringtheory.checks.rules import least_favourable

    statement, ids = THEORY_CLAIMS[claim_id]
    found = checks.results(ids)
    claims = [claim_from_check(c, id=claim_id) for c in found]
    if len(claims) == 1:
        only = claims[0]
        return Claim(id=claim_id, claim=statement, paper_value=only.paper_value,
                     toolkit_value=only.toolkit_value, verdict=only.verdict,
                     evidence=f"check [{found[0].id}]: {only.evidence}",
                     data={"checks": [found[0].id]}, falsifiable=only.falsifiable,
                     mutation=only.mutation)
    falsifiable, mutation = combined_falsifiability(found)
    evidence = " ".join(f"[{chk.id}] {c.verdict}: {c.evidence}" for chk, c in zip(found, claims))
    return Claim(
        id=claim_id, claim=statement,
        paper_value=claims[0].paper_value,
        toolkit_value=" ; ".join(f"[{chk.id}] {c.toolkit_value}" for chk, c in zip(found, claims)),
        verdict=least_favourable(c.verdict for c in claims),
        evidence=f"{len(found)} checks, the least favourable verdict stands. " + evidence,
        data={"checks": [c.id for c in found]}, falsifiable=falsifiable, mutation=mutation,
    )


def combined_falsifiability(parts):
    """``(falsifiable, mutation)`` of a claim resting on several checks (``parts``, each with
    ``verdict``, ``falsifiable``, ``mutation`` and ``id``), whose verdict is the least
    favourable of theirs: falsifiable if one of them is not confirmed or can fail (a
    mutation that flips one part flips the least favourable verdict); None if none
    declares a mutation.

    Examples
    --------
    >>> from types import SimpleNamespace as S
    >>> from ringtheory.checks.rules import CONFIRMED
    >>> from ringtheory.claims.theory import combined_falsifiability
    >>> a = S(id="a", verdict=CONFIRMED, falsifiable=False, mutation="cannot fail")
    >>> b = S(id="b", verdict=CONFIRMED, falsifiable=True, mutation="x 2 flips it")
    >>> combined_falsifiability([a, b])
    (True, '[a] cannot fail; [b] x 2 flips it')
    >>> combined_falsifiability([a])[0]
    False
    """
    flags = [p.falsifiable for p in parts]
    if any(p.verdict != CONFIRMED for p in parts) or any(f is True for f in flags):
        falsifiable = True
    elif all(f is None for f in flags):
        falsifiable = None
    else:
        falsifiable = False
    return falsifiable, "; ".join(f"[{p.id}] {p.mutation}" for p in parts)


def claim_function(claim_id):
    """``config -> Claim`` for one of :data:`THEORY_CLAIMS` (the config is not needed).

    Examples
    --------
    >>> from ringtheory.claims.theory import claim_function
    >>> claim_fn = claim_function("eq7")
    >>> claim_fn.__name__, claim_fn(None).verdict
    ('claim_eq7', 'confirmed')
    >>> claim_function("eq99")
    Traceback (most recent call last):
    ...
    ValueError: claim_id must be one of [...], got 'eq99'
    """
    if claim_id not in THEORY_CLAIMS:
        raise ValueError(f"claim_id must be one of {list(THEORY_CLAIMS)}, got {claim_id!r}")

    def claim_fn(config):
        return equation_claim(claim_id)

    claim_fn.__name__ = f"claim_{claim_id}"
    claim_fn.__doc__ = f"``{claim_id}``: {STATEMENTS[claim_id]} (from ringtheory.checks)."
    return claim_fn


def __getattr__(name):
    """``claim_<id>`` for every id of :data:`THEORY_CLAIMS` (the names ``REGISTRY`` lists)."""
    if name.startswith("claim_") and name[len("claim_"):] in THEORY_CLAIMS:
        return claim_function(name[len("claim_"):])
    raise AttributeError(f"module 'ringtheory.claims.theory' has no attribute {name!r}")


#: this module's claims, in the paper's order (:data:`ringtheory.claims.REGISTRY` collects them)
CLAIMS = tuple((cid, claim_function(cid)) for cid in THEORY_CLAIMS)
