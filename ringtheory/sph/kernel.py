"""The paper's 2D Gaussian SPH kernel, its gradient and its truncation.

Design notes: ``docs/design/sph_kernel.rst``.
"""
from __future__ import annotations

import math

import numpy as np

from .._validation import as_nonnegative, positive_scalar

__all__ = ["KERNELS", "KERNEL_SUPPORT", "check_kernel", "kernel", "kernel_gradient_factor",
           "lone_particle_term", "truncation_cost"]

#: Cut-off radius of the Gaussian kernel in units of h (see module docstring).
KERNEL_SUPPORT = 4.0

#: the kernel of the summation density: the Gaussian cut sharply at ``support h``
#: (``"cut"``, the default) or shifted to zero there (``"shifted"``, module docstring)
KERNELS = ("cut", "shifted", "shifted_force")


def check_kernel(value):
    """``value`` if it is one of :data:`KERNELS`, else ValueError naming ``kernel``.

    Examples
    --------
    >>> from ringtheory.sph.kernel import check_kernel
    >>> check_kernel("shifted")
    'shifted'
    """
    if not isinstance(value, str) or value not in KERNELS:
        raise ValueError(f"kernel must be one of {KERNELS}, got {value!r}")
    return value


def _density_shift(kernel, support):
    """``e^{-R^2}`` for the shifted kernels, 0.0 for the cut one (unchecked)."""
    return math.exp(-support * support) if kernel != "cut" else 0.0


def _self_weight(kernel, support):
    """``pi h^2 W(0)`` of the density's kernel: 1, ``1 - e^{-R^2}`` (shifted) or
    ``1 - e^{-R^2} (1 + 2 R^2)`` (shifted_force)."""
    if kernel == "cut":
        return 1.0
    eR = math.exp(-support * support)
    return 1.0 - eR if kernel == "shifted" else 1.0 - eR * (1.0 + 2.0 * support * support)


def _shifted_force_terms(r2, inside, h, support):
    """Per pair, for ``kernel="shifted_force"``: the density weight's addition to the cut
    ``e`` (``-e^{-R^2} + 2 R e^{-R^2} (r/h - R)`` inside the cut) and the gradient weight's
    (``-R h e^{-R^2} / r``, 0 at r = 0 where r_ij vanishes anyway); both 0 outside."""
    eR = math.exp(-support * support)
    r = np.sqrt(r2)
    dens = (2.0 * support * eR / h) * r
    dens -= eR * (1.0 + 2.0 * support * support)
    dens *= inside
    with np.errstate(divide="ignore"):
        grad = np.where(r > 0, (-support * h * eR) / np.where(r > 0, r, 1.0), 0.0)
    grad *= inside
    return dens, grad


def kernel(r2, h):
    """Gaussian kernel W from squared separations (section 2).

    Parameters
    ----------
    r2 : array, any shape
        Squared separations ``|r_ij|^2``.
    h : float
        Smoothing length.

    Returns
    -------
    array, shape of ``r2``
        ``exp(-r2/h^2) / (pi h^2)`` (no truncation applied here), generated from
        the one SymPy expression of the kernel (:func:`ringtheory.model.kernel`).

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.sph import kernel
    >>> w = kernel(np.array([0.0, 1.0]), 1.0)       # W(0) = 1/(pi h^2), W(h) = W(0)/e
    >>> np.round(w, 4).tolist()
    [0.3183, 0.1171]
    """
    r2 = as_nonnegative(r2, "r2")
    h = _smoothing_length(h)
    from ringtheory.model import kernel as generated

    return generated(r2, h)


def kernel_gradient_factor(h):
    """The scalar ``-2/h^2`` with ``grad_i W_ij = (-2/h^2) W_ij r_ij`` (section 2).

    Examples
    --------
    >>> from ringtheory.sph.kernel import kernel_gradient_factor
    >>> kernel_gradient_factor(0.5)
    -8.0
    """
    h = _smoothing_length(h)
    return -2.0 / (h * h)


def _smoothing_length(h):
    """h > 0 with h^2 and 1/h^2 finite non-zero floats."""
    h = positive_scalar(h, "h")
    if not 0.0 < h * h < math.inf or not 1.0 / (h * h) < math.inf:
        raise ValueError(f"h={h!r} is out of range: h^2 and 1/h^2 must be finite non-zero floats")
    return h


def truncation_cost(support=KERNEL_SUPPORT):
    """What cutting the Gaussian at ``support * h`` costs.

    Parameters
    ----------
    support : float
        Cut-off radius in units of h.

    Returns
    -------
    dict
        ``missing_mass``: ``exp(-R^2)``, the kernel's lost normalisation;
        ``missing_viscosity``: ``exp(-R^2)(1 + R^2)``, the lost share of
        the continuum shear viscosity;
        ``relative_pairs``: ``(R/3)^2``, pair count against a 3h cut.

    Examples
    --------
    >>> from ringtheory.sph import truncation_cost
    >>> cost = truncation_cost(4.0)
    >>> sorted(cost)
    ['missing_mass', 'missing_viscosity', 'relative_pairs', 'support']
    >>> print(f"{cost['missing_mass']:.2e}", round(cost["relative_pairs"], 4))
    1.13e-07 1.7778
    """
    R = positive_scalar(support, "support")
    R2 = R * R
    if not math.isfinite(R2):
        raise ValueError(f"support={R!r} is out of range: support^2 must be a finite float")
    return {
        "support": R,
        "missing_mass": math.exp(-R2),
        "missing_viscosity": math.exp(-R2) * (1.0 + R2),
        "relative_pairs": (R / 3.0) ** 2,
    }


def lone_particle_term(support=KERNEL_SUPPORT):
    """``n_i h_i^2`` of a particle with no neighbour: ``(1 - e^{-R^2})/pi``, R = ``support``.

    The self term of the number density of the kernel shifted to zero at its cut,
    ``(e^{-r^2/h^2} - e^{-R^2})_+ / (pi h^2)`` (:mod:`.smoothing`); an adaptive
    ``eta_h^2`` must exceed it (:class:`~ringtheory.sph.Scene`).

    Examples
    --------
    >>> from ringtheory.sph.kernel import lone_particle_term
    >>> import math
    >>> abs(lone_particle_term(4.0) - (1 - math.exp(-16)) / math.pi) < 5e-10
    True
    >>> round(lone_particle_term(1.0), 6)
    0.20121
    """
    support = positive_scalar(support, "support")
    if not math.isfinite(support * support):
        raise ValueError(f"support={support!r} is out of range: support^2 must be a finite float")
    return _lone_particle_term(support)


# --------------------------------------------------------------------------
# unchecked helpers of the hot paths (same operations as the code they replaced)
# --------------------------------------------------------------------------

def _lone_particle_term(support):
    """:func:`lone_particle_term` without the checks."""
    return (1.0 - math.exp(-support * support)) / math.pi


def _gaussian(r2, h, cut2=None, out=None):
    """``e = exp(-r2/h^2)`` per pair, times ``(r2 < cut2)`` when ``cut2`` is given.

    Evaluated as ``r2 * (-1/(h*h))``, then ``exp`` in place (into ``out`` if given,
    which may be ``r2`` itself only when ``cut2`` is None), then the cut.
    """
    e = np.multiply(r2, -1.0 / (h * h), out=out)
    np.exp(e, out=e)
    if cut2 is not None:
        e *= r2 < cut2
    return e


def _norm(h):
    """``W(0) = 1/(pi h^2)``: ``W_ij = _norm(h) e_ij``."""
    return 1.0 / (math.pi * h * h)


def _gradient_norm(h):
    """``-2/(pi h^4)``: ``grad_i W_ij = _gradient_norm(h) e_ij r_ij``."""
    return -2.0 / (math.pi * h ** 4)


def _ring_epsilon(d, h, support):
    """``(1 + sum_{d_j < support h} exp(-(d_j/h)^2)) / pi``: ``n_i h^2`` (self term
    included, the paper's epsilon) of a particle from its neighbours' distances ``d``."""
    return (1.0 + np.sum(np.exp(-(d / h) ** 2)[d < support * h])) / math.pi
