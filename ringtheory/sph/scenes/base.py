"""The paper's three scenes as data: a ring, a double ring, the annulus.

A :class:`Scene` is positions, velocities, masses and the SPH parameters,
plus the labels a diagnostic needs (which ring each particle belongs to, its
unperturbed azimuth Theta_i and the rings' unperturbed radii).  The integrator
knows nothing about scenes beyond these fields.

Resolution: each builder takes the particle numbers as arguments and defaults
to the paper's case (200 particles per ring; 21 rings and 22,420 particles for
the annulus).  The ring's particle number is its physics (the spectrum depends
on n), so it is not a resolution knob.  For the annulus, 7 rings (2,491
particles) already follow Lynden-Bell & Pringle's width to 3 % over 0.2
orbits; at t = 2.5 the Kolmogorov distance to LBP falls 0.175 -> 0.121 ->
0.105 for 7 -> 14 -> 21 rings (tests/test_sph_resolution.py), so questions
about early spreading need no more than ~2,500 particles.  The smoothing length
h is not stated in the paper; the ring's
default is the particle spacing ``2 pi a / n`` (which gives epsilon = 0.564;
the paper's epsilon ~ 4/9 corresponds to h ~ 0.79 spacing).

G M.  Every builder takes ``gm`` (G M of the central mass, default 1, the code
units of the paper's numbers; the paper never gives G M).  The orbits are
Keplerian for it (``Omega = sqrt(gm) a^-1.5``), a seeded eigenmode is the one of
the ring-unit sound speed ``c sqrt(a/gm)``, and the SPH annulus's one dimensionless
number, its Reynolds number ``Re = r1^2 Omega(r1) / nu = sqrt(gm r1) / nu``, depends
on it.  A run at (K^2 gm, K nu) -- for a ring (K^2 gm, K c) -- is the run at (gm, nu)
with times divided by K and velocities multiplied by K (tests/test_gm_scaling.py).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace

import numpy as np

from .. import _validation as V
from ..model import _kepler_frequency, default_eta2
from ..paper_setup import ANNULUS, RING
from . import _checks as C
from .kernel import KERNEL_SUPPORT
from .smoothing import check_smoothing

__all__ = ["Scene", "ring", "double_ring", "annulus", "RADIAL_VELOCITIES"]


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
        from .smoothing import calibrate_eta_h

        check_smoothing(self.smoothing)
        if self.smoothing == "fixed":
            set_(self, "eta_h", None)
        elif self.eta_h is None:
            mid = self.ring_index == len(self.ring_radii) // 2
            set_(self, "eta_h", calibrate_eta_h(pos, self.h, self.support,
                                                reference=mid if mid.any() else None))
        else:
            eta_h = V.positive_scalar(self.eta_h, "eta_h")
            lone = (1.0 - math.exp(-self.support ** 2)) / math.pi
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
                    support=self.support, gm=self.gm)

    def params_json(self):
        return json.dumps(self.params, sort_keys=True, default=float)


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


def _ring_perturbation(n, radius, h, alpha, c, eta2, theta, noise, seed, mode, amplitude,
                       mode_model="full", gm=1.0):
    q = np.zeros(n)
    sigma = np.zeros(n)
    dq = np.zeros(n)
    dsigma = np.zeros(n)
    if noise:
        rng = np.random.default_rng(seed)
        with np.errstate(over="ignore"):       # an overflow is reported by ring()
            q += noise * rng.standard_normal(n)
            sigma += noise * rng.standard_normal(n)
    info = {}
    if mode is not None:
        from ringtheory.spectrum import eigenmode

        # (ring units: c sqrt(a/gm); omega and (A, B) are d/dtau, tau = Omega t)
        em = eigenmode(n, radius, h, alpha, c, mode, eta2=eta2, model=mode_model, gm=gm)
        phase = np.exp(1j * mode * theta)
        iw = 1j * complex(em.omega)
        q += amplitude * np.real(em.A * phase)
        sigma += amplitude * np.real(em.B * phase)
        dq += amplitude * np.real(iw * em.A * phase)
        dsigma += amplitude * np.real(iw * em.B * phase)
        info = {"mode_omega": [complex(em.omega).real, complex(em.omega).imag],
                "mode_growth_rate": float(em.growth_rate)}
    return q, sigma, dq, dsigma, info


def _common(alpha, c, beta, softening, support):
    return dict(alpha=V.nonnegative_scalar(alpha, "alpha"), c=V.nonnegative_scalar(c, "c"),
                beta=V.nonnegative_scalar(beta, "beta"),
                softening=V.nonnegative_scalar(softening, "softening"),
                support=V.positive_scalar(support, "support"))


def ring(n=RING.n, radius=RING.radius, *, h=None, alpha=RING.alpha, c=RING.c, eta2=None,
         noise=0.0, seed=None, mode=None, amplitude=1e-6, mode_model="full", mass=None, beta=0.0,
         switch=False, pressure=False, softening=0.0, support=KERNEL_SUPPORT, smoothing="fixed",
         gm=1.0):
    """A single ring of ``n`` equally spaced equal-mass particles (sections 2-3).

    Parameters
    ----------
    n : int >= 2
        Number of particles (paper: about 200).
    radius : float
        Ring radius a (paper: 0.9, period ``2 pi a^1.5 / sqrt(gm) = 5.36`` at gm = 1).
    h : float, optional
        Smoothing length; default the particle spacing ``2 pi a / n``.
    alpha, c : float
        Viscosity coefficient and sound speed (paper: 0.07 and 0.05).
    eta2 : float, optional
        eta^2 in code units; default ``0.01 h^2``.
    noise : float
        Relative amplitude of random displacements: ``q_i`` and ``sigma_i``
        (radial displacement / a and azimuthal shift in radians) drawn from
        ``noise * N(0, 1)``; velocities keep ``dq = dsigma = 0``.
    seed : int or None
        Seed of the local ``numpy.random.default_rng`` for ``noise``.
    mode : int, optional
        Seed the linear eigenmode of wave number k = ``mode`` from
        :func:`ringtheory.spectrum.eigenmode` (model "full"):
        ``q_i = amplitude Re(A e^{i k Theta_i})``, ``sigma_i = amplitude Re(B e^{i k Theta_i})``
        and the matching velocities ``d/dtau = i omega``; 1 <= mode <= n - 1.
        The mode is the one of ``gm``: omega and (A, B) of the ring-unit sound speed
        ``c sqrt(radius / gm)``, and ``d/dt = sqrt(gm) radius^-1.5 d/dtau``.
        The mode's omega and growth rate (per code time) are recorded in ``params``.
    amplitude : float
        Amplitude of the seeded eigenmode (``max(|A|, |B|) = 1`` in the mode).
    mode_model : {"full", "paper"}
        Linear model of the seeded eigenmode (``ringtheory.spectrum.eigenmode``).
    mass : float, optional
        Particle mass; default ``1/n`` (no self-gravity, so only the ratios
        ``m/rho`` matter).
    beta, switch, pressure, softening, support, smoothing
        See :class:`Scene` (``smoothing="adaptive"``: h_i from the number
        density, calibrated so that this uniform ring keeps h_i = h).
    gm : float > 0
        G M of the central mass (default 1): circular speed ``sqrt(gm / a)``.  The
        viscosity ``nu = alpha h c / 8`` does not depend on it; the ring-unit sound
        speed ``c sqrt(a/gm)`` does.

    Returns
    -------
    Scene
        ``params`` holds radius, n, noise, seed, mode, amplitude, epsilon, gm.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory import sph
    >>> scene = sph.ring(20, radius=0.9)
    >>> bool(np.allclose(np.hypot(*scene.positions.T), 0.9))
    True
    >>> round(float(scene.masses.sum()), 12)
    1.0
    """
    check_smoothing(smoothing)
    gm = V.positive_scalar(gm, "gm")
    n = V.integer_scalar(n, "n", minimum=2)
    radius = C.orbit_radius(radius, "radius", gm)
    h = _default_h(h, 2.0 * math.pi * radius / n, "the default 2 pi radius / n")
    eta2 = _eta2(eta2, h)
    noise = V.nonnegative_scalar(noise, "noise")
    amplitude = V.finite_scalar(amplitude, "amplitude")
    switch, pressure = C.boolean(switch, "switch"), C.boolean(pressure, "pressure")
    if mode_model not in ("full", "paper"):
        raise ValueError(f"mode_model must be 'full' or 'paper', got {mode_model!r}")
    if seed is not None:
        seed = V.integer_scalar(seed, "seed", minimum=0)
    if mode is not None:
        mode = V.integer_scalar(mode, "mode", minimum=1)
        if mode > n - 1:
            raise ValueError(f"mode must be <= n - 1 = {n - 1}, got {mode}")
    mass = 1.0 / n if mass is None else V.positive_scalar(mass, "mass")
    com = _common(alpha, c, beta, softening, support)
    theta = _ring_particles(n, radius)
    q, sigma, dq, dsigma, info = _ring_perturbation(n, radius, h, com["alpha"], com["c"], eta2,
                                                    theta, noise, seed, mode, amplitude,
                                                    mode_model, gm)
    with np.errstate(over="ignore", invalid="ignore"):      # checked just below
        pos, vel = _place(radius, theta, q, sigma, dq, dsigma, gm)
    _check_placed(pos, vel, f"noise={noise!r} and amplitude={amplitude!r}")
    d = 2.0 * radius * np.sin(math.pi * np.arange(1, n) / n)
    epsilon = (1.0 + np.sum(np.exp(-(d / h) ** 2)[d < com["support"] * h])) / math.pi
    params = dict(radius=radius, n=n, noise=noise, seed=seed, mode=mode, amplitude=amplitude,
                  mode_model=mode_model if mode is not None else None, epsilon=float(epsilon),
                  gm=gm, **info)
    return Scene("ring", pos, vel, np.full(n, mass), h=h, eta2=eta2, switch=switch,
                 smoothing=smoothing, gm=gm,
                 pressure=pressure, ring_index=np.zeros(n, int), theta0=theta,
                 ring_radii=[radius], params=params, **com)


def double_ring(separation, n=RING.n, radius=RING.radius, *, h=None, alpha=RING.alpha,
                c=RING.c, eta2=None, noise=0.0, seed=None, beta=0.0, switch=False, pressure=False,
                softening=0.0, support=KERNEL_SUPPORT, smoothing="fixed", gm=1.0):
    """Two concentric rings ``separation * h`` apart, centred on ``radius`` (section 3).

    Parameters
    ----------
    separation : float > 0
        Radial distance between the rings in units of h (the paper compares
        separations below and above 2h).
    n : int
        Particles per ring.
    radius : float
        Mean radius; the rings sit at ``radius -+ separation h / 2``.
    h : float, optional
        Default the particle spacing ``2 pi radius / n``.
    alpha, c, eta2, noise, seed, beta, switch, pressure, softening, support, smoothing, gm
        As for :func:`ring` (noise draws independent displacements for all 2n;
        adaptive eta_h is calibrated on the outer ring).

    Returns
    -------
    Scene
        ``ring_index`` 0 for the inner ring and 1 for the outer; ``params`` holds
        separation, radius, n, noise, seed, gm.

    Examples
    --------
    >>> from ringtheory import sph
    >>> scene = sph.double_ring(3.0, n=20)
    >>> scene.positions.shape
    (40, 2)
    >>> gap = scene.ring_radii[1] - scene.ring_radii[0]
    >>> round(float(gap / scene.h), 6)
    3.0
    """
    check_smoothing(smoothing)
    gm = V.positive_scalar(gm, "gm")
    separation = V.positive_scalar(separation, "separation")
    n = V.integer_scalar(n, "n", minimum=2)
    radius = C.orbit_radius(radius, "radius", gm)
    h = _default_h(h, 2.0 * math.pi * radius / n, "the default 2 pi radius / n")
    eta2 = _eta2(eta2, h)
    noise = V.nonnegative_scalar(noise, "noise")
    switch, pressure = C.boolean(switch, "switch"), C.boolean(pressure, "pressure")
    if seed is not None:
        seed = V.integer_scalar(seed, "seed", minimum=0)
    com = _common(alpha, c, beta, softening, support)
    radii = np.array([radius - 0.5 * separation * h, radius + 0.5 * separation * h])
    if radii[0] <= 0:
        raise ValueError(f"separation too large: inner ring radius {radii[0]} <= 0")
    for a in radii:
        C.orbit_radius(a, "radius -+ separation h / 2", gm)
    rng = np.random.default_rng(seed)
    theta = _ring_particles(n, radius)
    pos, vel = [], []
    for a in radii:
        q = noise * rng.standard_normal(n) if noise else np.zeros(n)
        s = noise * rng.standard_normal(n) if noise else np.zeros(n)
        with np.errstate(over="ignore", invalid="ignore"):  # checked just below
            p, v = _place(a, theta, q, s, np.zeros(n), np.zeros(n), gm)
        _check_placed(p, v, f"noise={noise!r}")
        pos.append(p)
        vel.append(v)
    params = dict(separation=separation, radius=radius, n=n, noise=noise, seed=seed, gm=gm)
    return Scene("double_ring", np.concatenate(pos), np.concatenate(vel), np.full(2 * n, 1.0 / n),
                 smoothing=smoothing, gm=gm,
                 h=h, eta2=eta2, switch=switch, pressure=pressure,
                 ring_index=np.repeat([0, 1], n), theta0=np.tile(theta, 2), ring_radii=radii,
                 params=params, **com)


#: Kernel cut of the annulus, in units of h: the cheapest cut that keeps the
#: scene's accuracy against the 4h cut (measured on the paper's annulus,
#: 22,420 particles, same step, particle radii against 4h, with the 4h run's
#: own time-step error against dt/2 beside them):
#:
#: ====  =================  =================  =================  ============
#: cut   t = 1              t = 2              t = 3              CPU to t = 3
#: ====  =================  =================  =================  ============
#: 3.5h  1.3e-4 dr          9.6e-4 dr          2.6e-3 dr          0.85x of 4h
#: 3h    2.6e-3 dr          1.9e-2 dr          4.7e-2 dr          0.67x of 4h
#: dt    4.4e-3 dr          1.0e-2 dr          1.4e-2 dr          (4h, dt/2)
#: ====  =================  =================  =================  ============
#:
#: 3h drifts from 4h by more than the time-step error from t = 2; 3.5h stays far
#: below it.  Fig. 1 L1 changes by < 1e-4 to t = 1 at either.  The inner-edge
#: break-up is not converged in the cut at all: at 7 rings, h = 1.5 dr, ring 0's
#: scatter reaches 0.1 dr at 1.3, 1.7, 2.0, 2.5, 2.85 and 3.4 revolutions at r1
#: for cuts of 3, 3.5, 4, 4.5, 5 and 6h (the same to 0.05 revolution with dt/2):
#: the truncated Gaussian's jump at the cut, ``e^{-R^2}`` of the kernel, seeds the
#: instability, and a smaller seed needs more e-folds to grow.  So past the
#: break-up the cut changes the run: over the paper's ten revolutions the radii
#: differ from 4h (commit 88145ce) by 1.7e-2 dr at t = 5 and the Fig. 1 L1 by
#: 0.01-0.14 from t = 10 to 45, against a round-off floor (the same code with
#: another skin) below 2e-3 (``benchmarks/bench_sph.py --against 88145ce --t-end
#: 44.96 --floor-skin 0.55``).  The ledger's fig1 rule is decided before that
#: (L1 passes 0.05 at 0.3 revolutions), and ``breakup_kernel_cut`` measures the
#: break-up's dependence on the cut.
ANNULUS_SUPPORT = 3.5


def annulus(n_rings=ANNULUS.n_rings, n_particles=ANNULUS.n_particles, *, r1=ANNULUS.r1,
            r2=ANNULUS.r2, r0=ANNULUS.r0, l=ANNULUS.l, nu=ANNULUS.nu,
            alpha=1.0, h=None, eta2=None, radial_velocity="pringle", stagger=True, beta=0.0,
            switch=False, pressure=False, softening=0.0, support=ANNULUS_SUPPORT,
            smoothing="fixed", gm=1.0):
    """The spreading Gaussian annulus of section 1 (figure 1).

    ``n_rings`` concentric rings at the midpoints ``r_k = r1 + (k + 1/2) dr``
    of equal-width cells ``dr = (r2 - r1)/n_rings``; ring k holds
    ``N_k ~ n_particles r_k / sum r`` particles (largest-remainder rounding to
    the exact total), which gives a uniform number density (azimuthal spacing
    ``2 pi sum(r)/n_particles``, about dr).  Each particle of ring k has mass
    ``m_k = Sigma0(r_k) 2 pi r_k dr / N_k`` so that Sigma binned on the cells
    equals eq. (1) (peak 1) at t = 0, the normalisation of
    :mod:`ringtheory.spreading`.  Velocities are Keplerian plus a radial
    velocity per ring, by default Pringle's v_r
    (:func:`ringtheory.spreading.initial_radial_velocity`; see ``radial_velocity``).
    The surface density of eq. (1) and Pringle's v_r do not depend on G M (the
    diffusion equation of Sigma holds nu alone); the orbits do, and with them the
    Reynolds number ``Re = r1^2 Omega(r1) / nu = sqrt(gm r1) / nu`` (paper's case,
    gm = 1: Re = 3578).

    The choice of SPH parameters (not stated in the paper): ``h = 1.5 dr``,
    ``alpha = 1`` and then ``c = 8 nu / (alpha h)`` so that the continuum
    viscosity is ``nu = alpha h c / 8`` (paper case: h = 0.00714, c = 0.28).
    Only the product ``alpha c h`` enters the force when there is no pressure.
    Why 1.5 dr: the discrete SPH shear viscosity equals ``alpha h c / 8`` only
    when the particle spacing is << h and h << l.  Measured on this annulus
    at t = 0 (azimuthal viscous force per ring against the continuum
    ``(1/(Sigma r^2)) d/dr(nu Sigma r^3 dOmega/dr)``, tests/test_sph_scenes.py):
    h = dr gives 0.87-0.90 of it (spacing-limited, the same at 42 rings),
    h = 1.5 dr gives 0.98-1.06, h = 2 dr 1.00-1.14 (smoothing over h/l).
    1.5 dr is also the cheapest per orbit (the viscous step limit scales as
    h^2 / nu).

    Parameters
    ----------
    n_rings : int >= 1
    n_particles : int >= n_rings
        Paper: 21 rings, 22,420 particles.
    r1, r2, r0, l : float
        Annulus edges, Gaussian centre and width of eq. (1).
    nu : float > 0
        Kinematic viscosity (paper 2.5e-4).
    alpha : float > 0
    h : float, optional
        Default ``1.5 dr``.
    eta2 : float, optional
        Default ``0.01 h^2``.
    radial_velocity : {"pringle", "zero", "torque"}
        The initial radial velocity of each ring.  ``"pringle"`` (default, as in
        the paper): Pringle's continuum v_r of the Gaussian at the ring radius.
        ``"zero"``: circular Keplerian orbits.  ``"torque"``: the v_r that the
        SPH's own torque at t = 0 sustains.  A ring of Keplerian particles
        (specific angular momentum ``j = (gm r)^(1/2)``) under the torque per unit
        mass ``T_k = <r a_phi>_k`` drifts at ``v_r = T_k / (dj/dr) =
        2 (R_k / gm)^(1/2) T_k`` (``= 2 a_phi / Omega``); T_k is the ring mean of the
        SPH force alone (:func:`~.diagnostics.sph_ring_torques`) on the Keplerian
        scene (v_r = 0).  With the continuum torque in place of T_k this is
        Pringle's v_r (tests/test_sph_scenes.py).  The v_r it adds changes the
        torque itself by < 1e-6 of it (measured at 7 and 21 rings, h = dr and
        1.5 dr: 1e-14 to 2e-7), so no iteration is made.  True and False are read as ``"pringle"`` and
        ``"zero"`` (the former boolean form).  ``params["v_r"]`` records the
        value of each ring.
    stagger : bool
        Rotate every other ring by half its azimuthal spacing.
    beta, switch, pressure, softening
        See :class:`Scene`.
    support : float
        Kernel cut in units of h; default :data:`ANNULUS_SUPPORT` = 3.5 (the
        rings keep ``KERNEL_SUPPORT`` = 4 for their growth rates at 1e-3).
    smoothing : {"fixed", "adaptive"}
        See :class:`Scene`.  Adaptive: eta_h is calibrated so that the middle
        ring keeps h_i = h at t = 0 (interior rings within 0.5 % of h; the
        edge rings get about 1.24 h at h = 1.5 dr, 1.16 h at h = dr, from
        their missing outer neighbours).
    gm : float > 0
        G M of the central mass (default 1): Keplerian speeds ``sqrt(gm / r)``.

    Returns
    -------
    Scene
        ``params`` holds r1, r2, r0, l, nu, dr, n_per_ring, the ring radii and gm.

    Examples
    --------
    >>> from ringtheory import sph
    >>> scene = sph.annulus(3, 200)
    >>> scene.positions.shape, scene.support
    ((200, 2), 3.5)
    >>> [round(float(r), 4) for r in scene.ring_radii]
    [0.8167, 0.85, 0.8833]
    """
    from ringtheory.spreading import initial_radial_velocity, initial_surface_density

    check_smoothing(smoothing)
    gm = V.positive_scalar(gm, "gm")
    n_rings = V.integer_scalar(n_rings, "n_rings", minimum=1)
    n_particles = V.integer_scalar(n_particles, "n_particles", minimum=n_rings)
    r1 = C.orbit_radius(r1, "r1", gm)
    r2 = C.orbit_radius(r2, "r2", gm)
    if not r1 < r2:
        raise ValueError(f"r1 must be < r2, got r1={r1}, r2={r2}")
    r0 = V.finite_scalar(r0, "r0")
    l = V.positive_scalar(l, "l")
    nu = V.positive_scalar(nu, "nu")
    alpha = V.positive_scalar(alpha, "alpha")
    radial_velocity = _radial_velocity_option(radial_velocity)
    stagger = C.boolean(stagger, "stagger")
    switch, pressure = C.boolean(switch, "switch"), C.boolean(pressure, "pressure")
    dr = (r2 - r1) / n_rings
    h = _default_h(h, 1.5 * dr, "the default 1.5 (r2 - r1) / n_rings")
    eta2 = _eta2(eta2, h)
    c = 8.0 * nu / (alpha * h)
    if not math.isfinite(c):
        raise ValueError(f"nu={nu!r}, alpha={alpha!r} and h={h!r} give a non-finite sound speed "
                         f"c = 8 nu / (alpha h)")
    radii = r1 + (np.arange(n_rings) + 0.5) * dr
    share = n_particles * radii / radii.sum()
    counts = np.floor(share).astype(int)
    short = n_particles - counts.sum()
    counts[np.argsort(-(share - counts), kind="stable")[:short]] += 1
    if counts.min() < 2:
        raise ValueError(f"n_particles={n_particles} too small for {n_rings} rings")
    with np.errstate(over="ignore", under="ignore"):        # an underflow is reported below
        sigma0 = initial_surface_density(radii, r0=r0, l=l, r1=r1, r2=r2)
    # the particle masses follow Sigma0: a ring where eq. (1) underflows would get mass 0
    cell_mass = sigma0 * 2.0 * math.pi * radii * dr / counts
    if not np.all(cell_mass > 0):
        k = int(np.argmin(cell_mass))
        raise ValueError(f"r0={r0!r} and l={l!r} put the ring at r = {radii[k]:.6g} "
                         f"{abs(radii[k] - r0) / l:.3g} widths l from r0, where the surface "
                         f"density of eq. (1) underflows to {sigma0[k]:.3g}: its particles would "
                         f"have no mass (keep r0 within about 25 l of [r1, r2])")
    with np.errstate(over="ignore", invalid="ignore"):      # checked just below
        vr = (initial_radial_velocity(radii, nu=nu, r0=r0, l=l)
              if radial_velocity == "pringle" else np.zeros(n_rings))
    if not np.all(np.isfinite(vr)):
        raise ValueError(f"nu={nu!r}, r0={r0!r} and l={l!r} give a non-finite initial radial "
                         f"velocity (Pringle's v_r overflows)")
    pos, vel, mass, index, theta0 = [], [], [], [], []
    for k, (a, nk) in enumerate(zip(radii, counts)):
        offset = math.pi / nk if (stagger and k % 2) else 0.0
        theta = _ring_particles(nk, a, offset)
        p, v = _place(a, theta, np.zeros(nk), np.zeros(nk), np.zeros(nk), np.zeros(nk), gm)
        cth, sth = np.cos(theta), np.sin(theta)
        v = v + vr[k] * np.stack((cth, sth), axis=1)
        pos.append(p)
        vel.append(v)
        mass.append(np.full(nk, sigma0[k] * 2.0 * math.pi * a * dr / nk))
        _check_placed(p, v, f"r1={r1!r}, r2={r2!r}, nu={nu!r}")
        index.append(np.full(nk, k))
        theta0.append(theta)
    params = dict(n_rings=n_rings, n_particles=n_particles, r1=r1, r2=r2, r0=r0, l=l, nu=nu,
                  dr=dr, n_per_ring=[int(x) for x in counts], radial_velocity=radial_velocity,
                  stagger=bool(stagger), v_r=[float(x) for x in vr], gm=gm)
    scene = Scene("annulus", np.concatenate(pos), np.concatenate(vel), np.concatenate(mass),
                  smoothing=smoothing, gm=gm,
                  h=h, alpha=alpha, c=c, eta2=eta2, beta=beta, switch=switch, pressure=pressure,
                  softening=softening, support=support, ring_index=np.concatenate(index),
                  theta0=np.concatenate(theta0), ring_radii=radii, params=params)
    if radial_velocity == "torque":
        scene = _with_torque_radial_velocity(scene)
    return scene


#: the initial radial-velocity options of :func:`annulus`
RADIAL_VELOCITIES = ("pringle", "zero", "torque")


def _radial_velocity_option(value):
    if isinstance(value, (bool, np.bool_)):
        return "pringle" if value else "zero"
    if not (isinstance(value, str) and value in RADIAL_VELOCITIES):
        raise ValueError(f"radial_velocity must be one of {RADIAL_VELOCITIES} (or True/False for "
                         f"'pringle'/'zero'), got {value!r}")
    return value


def _with_torque_radial_velocity(scene):
    """The Keplerian annulus ``scene`` with each ring's v_r = 2 (R_k / gm)^(1/2) <r a_phi>_k."""
    from ._sph_force import ring_mean_torque, sph_only_acceleration

    x = scene.positions
    a = sph_only_acceleration(x, scene.velocities, scene.masses, scene)
    torque = ring_mean_torque(x, a, scene.ring_index)     # = diagnostics.sph_ring_torques
    vr = 2.0 * np.sqrt(scene.ring_radii / scene.gm) * torque
    rhat = x / np.hypot(x[:, 0], x[:, 1])[:, None]
    vel = scene.velocities + vr[scene.ring_index][:, None] * rhat
    _check_placed(x, vel, "radial_velocity='torque'")
    params = dict(scene.params, v_r=[float(v) for v in vr])
    return scene.with_(velocities=vel, params=params)
