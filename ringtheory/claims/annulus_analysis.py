"""The agreement rule of the spreading annulus (``fig1``, ``annulus_setup_variants``).

The runs, profiles, fits and break-up times this rule reads are the experiment
:mod:`ringtheory.experiments.annulus` (the one annulus scene factory, the long runs, the
Lagrangian profile, the nu fit, the departure scaling and the cost).  Nothing here runs a
simulation.
"""
from __future__ import annotations

from ringtheory.claims.rules import Window, WithinUntil
from ringtheory.criteria import L1_TOLERANCE, ONSET_FACTOR
from ringtheory.experiments.annulus import horizon_time, onset_window, revolution_r1
from ringtheory.paper_setup import ANNULUS

__all__ = [
    "AGREEMENT",
    "L1_TOLERANCE",
    "agreement",
    "annulus_window",
    "thin_disc_sentence",
    "thin_disc_validity",
]



#: the agreement rule on one run ("good agreement ... until the inner edge breaks up after ten
#: revolutions"): ``fig1``'s and ``annulus_setup_variants``'s per-run rule, read through
#: :func:`annulus_window`
AGREEMENT = WithinUntil(
    "L1", L1_TOLERANCE,
    until=(f"its inner-edge break-up or {ANNULUS.breakup_revolutions:g} revolutions at r1, "
           "whichever is first"),
    late=(f"{ANNULUS.breakup_revolutions / ONSET_FACTOR:.1f} revolutions "
          f"({ANNULUS.breakup_revolutions:g} over {ONSET_FACTOR:g}, the inner_edge_onset "
          "window: agreement up to a break-up at 0.2 revolutions is not agreement until the "
          "break-up after ten)"))


def annulus_window(breakup_t, gm=1.0):
    """The :class:`~ringtheory.claims.rules.Window` of the annulus's time-series rules: up to
    the inner-edge break-up ``breakup_t`` (code units; None if none) or ten revolutions at
    r1, whichever is first (:func:`horizon_time`), and no earlier than
    :func:`onset_window`'s lower end.

    Examples
    --------
    >>> from ringtheory.claims.annulus_analysis import annulus_window, revolution_r1
    >>> rev = revolution_r1()
    >>> w = annulus_window(11 * rev)
    >>> round(w.horizon_t / rev, 6), w.late_enough, annulus_window(0.2 * rev).late_enough
    (10.0, True, False)
    """
    rev = revolution_r1(gm)
    return Window(horizon_time(None if breakup_t is None else breakup_t / rev, gm),
                  earliest_t=onset_window()[0] * rev)


def agreement(t, l1, breakup_t, tolerance=L1_TOLERANCE, paused=False, gm=1.0):
    """Whether a run follows the exact solution until the break-up after ten revolutions:
    the rule of ``fig1`` and of ``annulus_setup_variants``.

    Parameters
    ----------
    t, l1 : sequence of float
        Sample times (code units) and the L1 error at each.
    breakup_t : float or None
        The inner-edge break-up (ring 0's; code units); None if none.
    tolerance : float
        Largest L1 that counts as agreement.
    paused : bool
        The run was paused by the run budget (``config.run_budget_s``) at its last sample.
    gm : float
        G M of the run's central mass: its revolutions at r1 (default 1).

    Returns
    -------
    dict
        ``horizon_t``: that break-up or ten revolutions at r1, whichever is first
        (:func:`horizon_time`); ``reached`` (the run got there); ``late_enough`` (the
        horizon is no earlier than :func:`onset_window`'s lower end: an earlier break-up is
        not the paper's); ``holds`` (reached and late enough, with L1 <= ``tolerance`` at
        every sample up to the horizon); ``worst_l1`` (up to the horizon);
        ``held_until_t`` (the last sample before the first one above, None if the first is
        above); ``first_above_t`` (None if none); ``undecided`` (paused before the horizon
        with no sample above: the rest of the run could still make it hold).

    Examples
    --------
    Made-up L1 errors, sampled every revolution, with a break-up at 11:

    >>> from ringtheory.claims.annulus_analysis import agreement, revolution_r1
    >>> rev = revolution_r1()
    >>> t = [k * rev for k in range(13)]
    >>> agreement(t, [0.01] * 13, breakup_t=11 * rev)["holds"]
    True
    >>> a = agreement(t, [0.01] * 5 + [0.2] * 8, breakup_t=11 * rev)     # departs at 5
    >>> a["holds"], round(a["first_above_t"] / rev, 6)
    (False, 5.0)
    """
    import dataclasses

    rule = (AGREEMENT if tolerance == AGREEMENT.tolerance
            else dataclasses.replace(AGREEMENT, tolerance=tolerance))
    a = rule.assess(list(t), list(l1), annulus_window(breakup_t, gm), paused=paused)
    return {"horizon_t": a["horizon_t"], "reached": a["reached"],
            "late_enough": a["late_enough"], "holds": a["holds"], "worst_l1": a["worst"],
            "held_until_t": a["held_until_t"], "first_above_t": a["first_off_t"],
            "undecided": a["undecided"]}




def thin_disc_validity(gm=1.0, tolerance=L1_TOLERANCE):
    """How well the thin-disc theory behind the exact solution holds for the Fig. 1 annulus
    at G M = ``gm`` (the printed nu, l, r0, r1), and the G M from which it holds to
    ``tolerance``.

    Lynden-Bell & Pringle's diffusion equation assumes the viscous evolution slow against
    the orbit: ``nu / (l^2 Omega(r0))`` (one orbit against the viscous time across the
    Gaussian's width) and Pringle's v_r at the inner edge over the Kepler speed there,
    ``|v_r(r1)| / v_K(r1)``, small.  Both scale as ``1/sqrt(G M)`` at fixed nu, as the
    Reynolds number ``Re = sqrt(G M r1) / nu`` grows.  The theory's neglected terms are of
    their order, so the printed "good agreement" (L1 <= ``tolerance``) is a fair test only
    where both are below ``tolerance``: from ``gm_fair`` (``reynolds_fair``) on.

    Returns
    -------
    dict
        ``gm``, ``reynolds``, ``nu_over_l2_omega``, ``edge_vr_over_vk``, ``tolerance``,
        ``holds`` (both at most ``tolerance``), ``gm_fair`` and ``reynolds_fair``.

    Examples
    --------
    >>> from ringtheory.claims.annulus_analysis import thin_disc_validity
    >>> d = thin_disc_validity()
    >>> round(d["nu_over_l2_omega"], 2), round(d["edge_vr_over_vk"], 3), d["holds"]
    (0.31, 0.108, False)
    >>> round(d["reynolds"]), round(d["reynolds_fair"], -2), thin_disc_validity(100.0)["holds"]
    (3578, 22400.0, True)
    """
    import math

    from ringtheory._validation import positive_scalar
    from ringtheory.model import kepler_frequency
    from ringtheory.spreading import initial_radial_velocity

    gm = positive_scalar(gm, "gm")
    tolerance = positive_scalar(tolerance, "tolerance")
    a = ANNULUS
    ratio = a.nu / (a.l ** 2 * float(kepler_frequency(a.r0, gm)))
    edge = abs(float(initial_radial_velocity(a.r1, nu=a.nu, r0=a.r0, l=a.l))) / math.sqrt(
        gm / a.r1)
    # both fall as 1/sqrt(G M): they reach the tolerance at G M (worst / tolerance)^2
    gm_fair = gm * (max(ratio, edge) / tolerance) ** 2
    return {"gm": gm, "reynolds": math.sqrt(gm * a.r1) / a.nu, "nu_over_l2_omega": ratio,
            "edge_vr_over_vk": edge, "tolerance": tolerance,
            "holds": bool(ratio <= tolerance and edge <= tolerance), "gm_fair": gm_fair,
            "reynolds_fair": math.sqrt(gm_fair * a.r1) / a.nu}


def thin_disc_sentence(d):
    """The evidence's sentence on :func:`thin_disc_validity` ``d``.

    Examples
    --------
    >>> from ringtheory.claims.annulus_analysis import thin_disc_sentence, thin_disc_validity
    >>> thin_disc_sentence(thin_disc_validity())[:62]
    'At G M = 1 (Re = 3,578) the thin-disc theory itself fails here'
    """
    if d["holds"]:
        return (f"At G M = {d['gm']:g} (Re = {d['reynolds']:,.0f}) thin-disc theory holds to the "
                f"agreement tolerance: nu/(l^2 Omega(r0)) = {d['nu_over_l2_omega']:.3g}, edge "
                f"|v_r|/v_K = {d['edge_vr_over_vk']:.3g}, both <= {d['tolerance']:g}. ")
    return (f"At G M = {d['gm']:g} (Re = {d['reynolds']:,.0f}) the thin-disc theory itself fails "
            f"here: nu/(l^2 Omega(r0)) = {d['nu_over_l2_omega']:.2f} and Pringle's v_r at the "
            f"inner edge is {d['edge_vr_over_vk']:.2f} of the Kepler speed, so the viscous "
            "evolution is not slow against the orbit and the exact solution is not the "
            "benchmark the paper's statement needs; a verdict here answers the units, not the "
            f"paper. Both fall as 1/sqrt(G M) and are below the L1 tolerance {d['tolerance']:g} "
            f"from G M = {d['gm_fair']:.3g} (Re = {d['reynolds_fair']:,.0f}) on: the printed "
            "statement is tested fairly there, by fig1_reynolds, which scans Re at the printed "
            "nu. ")
