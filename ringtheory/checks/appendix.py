"""The appendix: the kinematics (A2)-(A4) and the reduction of s.

The derivations are :func:`ringtheory.linear.appendix_kinematics`,
:func:`ringtheory.linear.dropped_term_ratio`; each row sets one beside the
printed form.
"""
from __future__ import annotations

from ringtheory.checks.rules import Row, SymbolicEqual

__all__ = ["ROWS"]


def _kin():
    from ringtheory.linear import appendix_kinematics

    return appendix_kinematics()


def _pr():
    from ringtheory.linear import printed_appendix

    return printed_appendix()


A2 = Row(
    "A2", "velocity of particle i to first order",
    derived=lambda: (tuple(_kin()["v_i"]), tuple(_kin()["v_i_linear_position"])),
    printed=lambda: (tuple(_pr()["v_i"]), tuple(_pr()["v_i"])),
    rule=SymbolicEqual(),
    describe=lambda d, p: (f"v_i = ({p[0][0]}) rhat + ({p[0][1]}) zhat x rhat",
                           f"v_i = ({d[0][0]}) rhat + ({d[0][1]}) zhat x rhat",
                           "derived from the exact polar position and from the paper's "
                           "first-order position form; both are compared with the printed "
                           "components"),
)


def _a3_text(d, p):
    import sympy as sp

    kin = _kin()
    missing = sp.simplify(kin["vj_dot_ri"] - kin["vj_dot_ri_printed_first_line"])
    return (f"v_i.r_i ~ {p[0]};  v_j.r_i ~ {p[1]}",
            f"v_i.r_i = {d[0]};  v_j.r_i = {d[1]}",
            "the final (first-order) lines are compared. The intermediate line printed for "
            "v_j.r_i, [(qdot_j - sigma_j)(1+q_i) + (1+q_j+sigmadot_j) sigma_i] cos(zeta), is not "
            f"v_j.r_i: it lacks {missing} (a typesetting slip; the next line is right)")


A3 = Row("A3", "v_i.r_i and v_j.r_i to first order",
         derived=lambda: (_kin()["vi_dot_ri"], _kin()["vj_dot_ri"]),
         printed=lambda: (_pr()["vi_dot_ri"], _pr()["vj_dot_ri"]),
         rule=SymbolicEqual(), describe=_a3_text)

A4 = Row("A4", "s = v_ij.r_ij to first order",
         derived=lambda: _kin()["s"], printed=lambda: _pr()["s"], rule=SymbolicEqual(),
         describe=lambda d, p: (str(p), str(d),
                                "also s = (1/2) d|r_ij|^2/dt from the first-order r_ij^2; "
                                f"rotation invariant: {_kin()['rotation_invariant']}"))


def _a4_reduction_text(d, p):
    from ringtheory.linear import dropped_term_ratio

    lead_d, lead_k, ratio = dropped_term_ratio()
    return (f"s ~ {p}   (since 0 < zeta << 1)",
            f"s = {d}; for a mode: dropped term ~ {lead_d}, kept term ~ {lead_k}; ratio -> {ratio}",
            "both terms are O(zeta^2) as zeta -> 0, so zeta << 1 does not justify the drop; "
            f"their ratio tends to {ratio}, finite. The drop is small only when |A| << k|B| (for "
            "the unstable mode A ~ -2 g Phi B, so it changes omega at O(g^2)); see 'k0_force' "
            "and 'dropped_term_growth'")


A4_REDUCTION = Row("A4_reduction", "dropping the first term of (A4) because zeta << 1",
                   derived=lambda: _kin()["s"], printed=lambda: _pr()["s_reduced"],
                   rule=SymbolicEqual(), describe=_a4_reduction_text)

RIJ2 = Row("rij2", "r_ij^2", derived=lambda: _kin()["rij2_zeroth"], printed=lambda: _pr()["rij2"],
           rule=SymbolicEqual(),
           describe=lambda d, p: (str(p), str(_kin()["rij2"]),
                                  "the printed form is the zeroth order (compared here); the "
                                  "first-order part multiplies s, whose zeroth order vanishes, so "
                                  "it does not enter the linear force"))


#: the appendix checks, in the paper's order
ROWS = (A2, A3, A4, A4_REDUCTION, RIJ2)
