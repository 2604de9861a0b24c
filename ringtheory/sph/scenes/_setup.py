"""Set-up helpers shared by the scene builders (private).

The paper's ring variables and their placement (section 2): ``r = a(1+q)``,
``phi = Theta + sigma``; the defaults of h and eta^2; the checks every builder
makes of its physics keywords and of the particles it placed.
"""
from __future__ import annotations

import math

import numpy as np

from ... import _validation as V
from ...model import _kepler_frequency, default_eta2
from .. import _checks as C
from ..kernel import check_kernel


def _eta2(eta2, h):
    return default_eta2(h) if eta2 is None else V.nonnegative_scalar(eta2, "eta2")


def _default_h(h, value, source):
    """The given h (checked), or the builder's default ``value`` (checked, naming ``source``)."""
    if h is None:
        return C.smoothing_length(value, "h", source=source)
    return C.smoothing_length(h, "h")


def _check_placed(pos, vel, inputs):
    """Refuse non-finite positions or velocities, naming the builder inputs that made them."""
    for arr, what in ((pos, "positions"), (vel, "velocities")):
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{inputs} give non-finite particle {what} (overflow): choose "
                             f"smaller values")


def _ring_particles(n, radius, theta_offset=0.0):
    theta = theta_offset + 2.0 * math.pi * np.arange(n) / n
    return theta


def _place(radius, theta, q, sigma, dq, dsigma, gm=1.0):
    """Positions and velocities from the paper's ring variables (section 2).

    ``r = a(1+q)``, ``phi = Theta + sigma``; dq, dsigma are d/dtau with
    tau = t sqrt(GM/a^3), so ``v_r = a Omega dq``, ``v_phi = r Omega (1 + dsigma)``,
    ``Omega = sqrt(gm) a^-1.5``.
    """
    omega = _kepler_frequency(radius, gm)
    r = radius * (1.0 + q)
    phi = theta + sigma
    vr = radius * omega * dq
    vphi = r * omega * (1.0 + dsigma)
    cphi, sphi = np.cos(phi), np.sin(phi)
    pos = np.stack((r * cphi, r * sphi), axis=1)
    vel = np.stack((vr * cphi - vphi * sphi, vr * sphi + vphi * cphi), axis=1)
    return pos, vel


def _common(alpha, c, beta, softening, support, kernel="cut"):
    return dict(alpha=V.nonnegative_scalar(alpha, "alpha"), c=V.nonnegative_scalar(c, "c"),
                beta=V.nonnegative_scalar(beta, "beta"),
                softening=V.nonnegative_scalar(softening, "softening"),
                support=V.positive_scalar(support, "support"), kernel=check_kernel(kernel))
