"""The :class:`Scene`: initial conditions and parameters of an SPH run.

A :class:`Scene` is positions, velocities, masses and the SPH parameters,
plus the labels a diagnostic needs (which ring each particle belongs to, its
unperturbed azimuth Theta_i and the rings' unperturbed radii).  The integrator
knows nothing about scenes beyond these fields; the builders of the paper's
scenes (one per module of this package) return one.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace

import numpy as np

from ... import _validation as V
from .. import _checks as C
from ..kernel import KERNEL_SUPPORT, check_kernel, lone_particle_term
from ..smoothing import check_smoothing

__all__ = ["Scene"]


def _frozen(a, dtype=float):
    a = np.array(a, dtype=dtype, copy=True)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Scene:
    """Initial conditions and parameters of an SPH run (code units, G M = ``gm``).

    Attributes
    ----------
    name : str
        ``"ring"``, ``"double_ring"``, ``"annulus"`` or a user's label.
    positions, velocities : (n, 2) arrays (read-only)
    masses : (n,) array (read-only)
    h, alpha, c : float
        Smoothing length, viscosity coefficient, (isothermal) sound speed.
    eta2 : float
        eta^2 of the viscous term, absolute (code units); default 0.01 h^2.
    beta : float
        Quadratic viscosity coefficient (0: the paper's force).
    switch : bool
        Monaghan's (1992) switch: viscosity only between approaching pairs.
    pressure : bool
        Isothermal pressure P = c^2 rho (the paper has none).
    softening : float
        Softening length of the central mass.
    support : float
        Kernel cut-off in units of h.
    kernel : {"cut", "shifted", "shifted_force"}
        The Gaussian cut sharply at ``support h`` (default); shifted to zero there in
        the summation density (``"shifted"``: the forces' gradient is the same; fixed
        and adaptive h); or shifted to zero with zero slope (``"shifted_force"``: the
        density and the pair force both vanish continuously at the cut; fixed h only).
        See :mod:`ringtheory.sph.kernel`.
    ring_index : (n,) int array
        Ring to which each particle belongs (0 for a single ring).
    theta0 : (n,) array
        Unperturbed azimuth Theta_i of each particle at t = 0.
    ring_radii : (nrings,) array
        Unperturbed radius of each ring.
    params : dict
        The builder's arguments (for the record and for snapshots).
    smoothing : {"fixed", "adaptive"}
        ``"fixed"`` (default): one h for all particles.  ``"adaptive"``: each
        particle's h_i follows its number density, ``h_i = eta_h n_i^{-1/2}``
        (:mod:`.smoothing`, the remedy of section 4).
    eta_h : float or None
        Adaptive mode: the constant of ``h_i = eta_h n_i^{-1/2}``.  Default
        (None): calibrated at t = 0 so that the middle ring
        (``ring_index == n_rings // 2``) gets h_i = h, i.e. ``eta_h^2`` is
        the mean of ``n_i h^2`` over that ring.  None in fixed mode.
    gm : float > 0
        G M of the central mass at the origin (default 1, the toolkit's code
        units): the gravity ``-gm x / |x|^3``, the Kepler rotation of the pair
        lists, the orbital step limit and every orbital diagnostic read it.  The
        velocities are the caller's: the builders make them Keplerian for their
        ``gm``, and :meth:`with_` with a new gm keeps the old velocities.

    Examples
    --------
    >>> from ringtheory import sph
    >>> scene = sph.ring(20)
    >>> scene.name, scene.positions.shape, scene.smoothing, scene.gm
    ('ring', (20, 2), 'fixed', 1.0)
    >>> round(scene.h, 4), scene.params["n"]
    (0.2827, 20)
    """

    name: str
    positions: np.ndarray
    velocities: np.ndarray
    masses: np.ndarray
    h: float
    alpha: float
    c: float
    eta2: float
    beta: float = 0.0
    switch: bool = False
    pressure: bool = False
    softening: float = 0.0
    support: float = KERNEL_SUPPORT
    ring_index: np.ndarray = None
    theta0: np.ndarray = None
    ring_radii: np.ndarray = None
    params: dict = field(default_factory=dict)
    smoothing: str = "fixed"
    eta_h: float = None
    gm: float = 1.0
    kernel: str = "cut"

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise ValueError(f"name must be a string, got {self.name!r}")
        pos = C.particle_positions(self.positions, "positions")
        n = len(pos)
        vel = V.check_shape(V.as_finite(self.velocities, "velocities"), "velocities", (n, 2))
        m = V.check_shape(V.as_positive(self.masses, "masses"), "masses", (n,))
        set_ = object.__setattr__
        set_(self, "positions", _frozen(pos))
        set_(self, "velocities", _frozen(vel))
        set_(self, "masses", _frozen(m))
        set_(self, "h", C.smoothing_length(self.h, "h"))
        set_(self, "alpha", V.nonnegative_scalar(self.alpha, "alpha"))
        set_(self, "c", V.nonnegative_scalar(self.c, "c"))
        set_(self, "eta2", V.nonnegative_scalar(self.eta2, "eta2"))
        set_(self, "beta", V.nonnegative_scalar(self.beta, "beta"))
        set_(self, "softening", V.nonnegative_scalar(self.softening, "softening"))
        set_(self, "support", V.positive_scalar(self.support, "support"))
        set_(self, "gm", V.positive_scalar(self.gm, "gm"))
        set_(self, "kernel", check_kernel(self.kernel))
        set_(self, "switch", C.boolean(self.switch, "switch"))
        set_(self, "pressure", C.boolean(self.pressure, "pressure"))
        if self.pressure and self.c == 0:
            raise ValueError("c must be > 0 when pressure=True")
        ri = np.zeros(n, int) if self.ring_index is None else V.as_integer(self.ring_index, "ring_index")
        ri = V.check_shape(ri, "ring_index", (n,))
        if ri.min() < 0:
            raise ValueError(f"ring_index must be >= 0 (rings are numbered 0, 1, ...), got "
                             f"minimum {ri.min()}")
        n_rings = int(ri.max()) + 1
        set_(self, "ring_index", _frozen(ri, dtype=np.int64))
        if self.theta0 is None:
            th = np.arctan2(pos[:, 1], pos[:, 0])
        else:
            th = V.check_shape(V.as_finite(self.theta0, "theta0"), "theta0", (n,))
        set_(self, "theta0", _frozen(th))
        if self.ring_radii is None:
            empty = sorted(set(range(n_rings)) - set(ri.tolist()))
            if empty:
                raise ValueError(f"ring_index leaves rings {empty[:5]} without particles; number "
                                 f"the rings 0..K-1 without gaps or give ring_radii")
            rr = [np.hypot(*pos[ri == k].T).mean() for k in range(n_rings)]
        else:
            rr = np.atleast_1d(V.as_positive(self.ring_radii, "ring_radii"))
            if rr.ndim != 1 or len(rr) != n_rings:
                raise ValueError(f"ring_radii must be a 1-D array with one radius per ring "
                                 f"({n_rings} for ring_index up to {n_rings - 1}), got shape "
                                 f"{rr.shape}")
        set_(self, "ring_radii", _frozen(np.atleast_1d(rr)))
        if not isinstance(self.params, dict):
            raise ValueError(f"params must be a dict, got {type(self.params).__name__}")
        set_(self, "params", dict(self.params))
        from ..smoothing import calibrate_eta_h

        check_smoothing(self.smoothing)
        if self.kernel == "shifted_force" and self.smoothing != "fixed":
            raise ValueError("kernel 'shifted_force' is implemented for smoothing='fixed' only, "
                             f"got smoothing={self.smoothing!r}")
        if self.smoothing == "fixed":
            set_(self, "eta_h", None)
        elif self.eta_h is None:
            mid = self.ring_index == len(self.ring_radii) // 2
            set_(self, "eta_h", calibrate_eta_h(pos, self.h, self.support,
                                                reference=mid if mid.any() else None))
        else:
            eta_h = V.positive_scalar(self.eta_h, "eta_h")
            lone = lone_particle_term(self.support)
            if not eta_h * eta_h > lone:
                raise ValueError(f"eta_h must be > {math.sqrt(lone):.6g}: a particle alone has "
                                 f"n_i h_i^2 = (1 - e^(-support^2))/pi, got {eta_h}")
            set_(self, "eta_h", eta_h)

    @property
    def n(self):
        """Number of particles."""
        return len(self.masses)

    def with_(self, **changes):
        """A copy with some fields replaced (``dataclasses.replace``).

        In adaptive mode eta_h is calibrated again unless given, when the
        positions, h, support, ring labels or the mode change."""
        if "eta_h" not in changes and set(changes) & {"positions", "h", "support", "ring_index",
                                                       "ring_radii", "smoothing"}:
            changes["eta_h"] = None
        return replace(self, **changes)

    def physics(self):
        """The keyword arguments of :func:`~.forces.sph_accelerations` (gm included)."""
        return dict(h=self.h, alpha=self.alpha, c=self.c, eta2=self.eta2, beta=self.beta,
                    switch=self.switch, pressure=self.pressure, softening=self.softening,
                    support=self.support, gm=self.gm, kernel=self.kernel)

    def params_json(self):
        return json.dumps(self.params, sort_keys=True, default=float)

