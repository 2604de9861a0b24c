"""The one lambdify layer: SymPy expression -> NumPy function.

Every closed form that the toolkit evaluates numerically goes through
:func:`numeric`, with an explicit argument order and module map, so numeric
code never re-types a formula that SymPy already holds.  Modules cache the
result (``functools.cache`` on a builder) so SymPy runs once, on first use,
never at import time.
"""
from __future__ import annotations

__all__ = ["numeric"]

#: SymPy function name -> NumPy/SciPy implementation, for names that plain
#: ``"numpy"`` printing does not map (extend here, never in a caller).
def _module_map():
    import scipy.special as sc

    return {
        "besseli": sc.iv,
        "besselj": sc.jv,
        "erf": sc.erf,
        "erfc": sc.erfc,
        "expint": _expint,
        "gamma": sc.gamma,
    }


def _expint(n, x):
    """SymPy's ``expint(n, x)`` (``E_n(x)``) for integer order n: SciPy's ``expn``."""
    import scipy.special as sc

    return sc.expn(n, x)


def numeric(args, expr, *, modules=None, cse=True):
    """Compile ``expr`` to a vectorised function of ``args`` (in that order).

    Parameters
    ----------
    args : sequence of sympy.Symbol
        The positional arguments of the generated function, in order.
    expr : sympy expression, or a (nested) list/tuple/Matrix of them
    modules : list, optional
        Extra module maps placed before the defaults
        ``[_module_map(), "scipy", "numpy"]``.
    cse : bool
        Common-subexpression elimination in the generated code.

    Returns
    -------
    callable
        ``f(*arrays)`` evaluating ``expr`` with NumPy broadcasting.
    """
    import sympy as sp

    mods = list(modules or []) + [_module_map(), "scipy", "numpy"]
    return sp.lambdify(tuple(args), expr, modules=mods, cse=cse)
