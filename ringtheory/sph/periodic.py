"""A periodic 2D patch without gravity: the SPH viscosity measured over a uniform lattice.

A square lattice of equal-mass particles (spacing dr) in a periodic box, evaluated with
the package's own force (:func:`~.forces.sph_accelerations`, ``gravity=False``) on the
box plus ghost copies of its particles within ``2 R`` of it (R = ``support * h``: the
ghosts a real particle sees have full neighbourhoods, so their summation densities, which
enter ``rho_ij``, are the periodic ones).

* :func:`wave_damping`: the force of a shear wave ``v_x = A sin(k y)`` or a compression
  wave ``v_x = A sin(k x)`` projected on the wave: ``Gamma = -<a_x sin> / (A <sin^2>)``;
  the continuum gives ``nu k^2`` and ``(nu + zeta) k^2`` (:mod:`ringtheory.viscous_stress`).
* :func:`shear_wave_decay`: the standard SPH viscosity test, the patch integrated in time
  (classical RK4 on positions and velocities, ghosts rebuilt at every stage) and the
  wave's amplitude fitted to ``exp(-Gamma t)``: the measured ``nu = Gamma / k^2``.

Both take ``alpha`` as given, so a caller can scale the SPH viscosity while comparing
with an unscaled law (the mutation test of the nu claim).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .. import _validation as V
from ..model import default_eta2
from .forces import sph_accelerations
from .neighbours import build_pairs
from .scenes import ANNULUS_SUPPORT

__all__ = ["LATTICES", "WAVES", "WaveDamping", "measure_viscosity", "periodic_accelerations",
           "periodic_lattice", "shear_wave_decay", "wave_damping"]

#: the two waves: "shear" v_x = A sin(k y), "compression" v_x = A sin(k x)
WAVES = ("shear", "compression")


#: the lattices: "square"; "staggered", the annulus's local lattice (rows dr apart, spacing
#: dr along a row, every other row shifted by dr/2); "hexagonal" (triangular).  Each has
#: one particle per dr^2
LATTICES = ("square", "staggered", "hexagonal")


def periodic_lattice(nx, ny, dr=1.0, kind="square"):
    """A periodic lattice of ``nx * ny`` particles (rows along x), one per ``dr^2``.

    ``"square"``: ``((i + 1/2) dr, (j + 1/2) dr)``.  ``"staggered"``: the same with row j
    shifted by ``dr/2`` when j is odd (the annulus's rings: radial spacing dr, azimuthal
    spacing about dr, every other ring turned by half a spacing).  ``"hexagonal"``:
    spacing ``a = dr (2/sqrt 3)^(1/2)`` along a row, rows ``a sqrt(3)/2`` apart, odd rows
    shifted by ``a/2``.  ``ny`` must be even for the last two.

    Returns
    -------
    positions : (nx ny, 2) array
    box : (2,) array

    Examples
    --------
    >>> from ringtheory.sph.periodic import periodic_lattice
    >>> x, box = periodic_lattice(4, 3)
    >>> x.shape, box.tolist()
    ((12, 2), [4.0, 3.0])
    >>> x, box = periodic_lattice(4, 2, kind="hexagonal")
    >>> round(float(box.prod()) / len(x), 12)               # one particle per dr^2
    1.0
    """
    nx = V.integer_scalar(nx, "nx", minimum=1)
    ny = V.integer_scalar(ny, "ny", minimum=1)
    dr = V.positive_scalar(dr, "dr")
    if kind not in LATTICES:
        raise ValueError(f"kind must be one of {LATTICES}, got {kind!r}")
    if kind != "square" and ny % 2:
        raise ValueError(f"ny must be even for a {kind} lattice, got {ny}")
    ax = dr * math.sqrt(2.0 / math.sqrt(3.0)) if kind == "hexagonal" else dr
    ay = ax * math.sqrt(3.0) / 2.0 if kind == "hexagonal" else dr
    gx, gy = np.meshgrid(np.arange(nx) + 0.5, np.arange(ny) + 0.5, indexing="ij")
    if kind != "square":
        gx = gx + 0.5 * (np.arange(ny)[None, :] % 2)
    return (np.column_stack([gx.ravel() * ax, gy.ravel() * ay]),
            np.array([nx * ax, ny * ay]))


def _with_ghosts(positions, velocities, box, width):
    """The box's particles followed by their periodic copies within ``width`` of it."""
    lx, ly = box
    x = np.mod(positions, box)
    nx, ny = int(math.ceil(width / lx)), int(math.ceil(width / ly))
    xs, vs = [x], [velocities]
    for a in range(-nx, nx + 1):
        for b in range(-ny, ny + 1):
            if a == 0 and b == 0:
                continue
            y = x + np.array([a * lx, b * ly])
            keep = ((y[:, 0] > -width) & (y[:, 0] < lx + width)
                    & (y[:, 1] > -width) & (y[:, 1] < ly + width))
            xs.append(y[keep])
            vs.append(velocities[keep])
    return np.concatenate(xs), np.concatenate(vs)


def periodic_accelerations(positions, velocities, box, *, h, alpha, c, eta2=None,
                           support=ANNULUS_SUPPORT, mass=1.0):
    """The SPH viscous acceleration of a periodic patch (no gravity), and its density.

    Parameters
    ----------
    positions, velocities : (n, 2) arrays
        Positions are wrapped into the box.
    box : (2,) array of float > 0
    h, alpha, c : float > 0
    eta2 : float >= 0, optional
        Default ``0.01 h^2``.
    support : float > 0
        Kernel cut in units of h (default the annulus's 3.5).
    mass : float > 0
        Every particle's mass.

    Returns
    -------
    acc : (n, 2) array
    rho : (n,) array

    Examples
    --------
    A uniform flow feels no viscous force:

    >>> import numpy as np
    >>> from ringtheory.sph.periodic import periodic_accelerations, periodic_lattice
    >>> x, box = periodic_lattice(8, 8)
    >>> acc, rho = periodic_accelerations(x, np.ones_like(x), box, h=1.5, alpha=1.0, c=1.0)
    >>> float(np.abs(acc).max()), round(float(rho.mean()), 4)   # (1 - e^-R^2) m / dr^2
    (0.0, 1.0)
    """
    positions = V.check_shape(V.as_finite(positions, "positions"), "positions", (None, 2))
    n = len(positions)
    velocities = V.check_shape(V.as_finite(velocities, "velocities"), "velocities", (n, 2))
    box = V.check_shape(V.as_positive(box, "box"), "box", (2,))
    h = V.positive_scalar(h, "h")
    support = V.positive_scalar(support, "support")
    mass = V.positive_scalar(mass, "mass")
    eta2 = default_eta2(h) if eta2 is None else V.nonnegative_scalar(eta2, "eta2")
    cut = support * h
    x, v = _with_ghosts(positions, velocities, box, 2.0 * cut)
    pairs = build_pairs(x, cut, 0.0)
    acc, rho = sph_accelerations(x, v, np.full(len(x), mass), pairs, h=h, alpha=alpha, c=c,
                                 eta2=eta2, support=support, gravity=False)
    return acc[:n], rho[:n]


class WaveDamping(NamedTuple):
    """A wave's measured damping on the periodic lattice.

    ``gamma`` the damping rate; ``k`` the wavenumber; ``nu_measured = gamma / k^2``
    (nu for the shear wave, nu + zeta for the compression wave); ``h``, ``dr``, ``kh``;
    ``leak`` the largest force component not along the wave, over ``gamma A`` (0 up to
    round-off on these lattices, by their symmetry).

    Examples
    --------
    >>> from ringtheory.sph.periodic import wave_damping
    >>> d = wave_damping("compression", 1.5, n_wave=32, n_across=4, lattice="hexagonal")
    >>> d.wave, round(d.nu_measured / (3 * 1.5 / 8), 2), d.leak < 1e-10   # nu + zeta ~ 3 nu
    ('compression', 0.98, True)
    """

    wave: str
    gamma: float
    k: float
    nu_measured: float
    h: float
    dr: float
    kh: float
    leak: float


def _wave_geometry(wave, n_wave, n_across, mode, lattice):
    if wave not in WAVES:
        raise ValueError(f"wave must be one of {WAVES}, got {wave!r}")
    n_wave = V.integer_scalar(n_wave, "n_wave", minimum=4)
    n_across = V.integer_scalar(n_across, "n_across", minimum=1)
    mode = V.integer_scalar(mode, "mode", minimum=1)
    if 2 * mode >= n_wave:
        raise ValueError(f"mode={mode} must be < n_wave/2 = {n_wave / 2:g} (resolved wave)")
    nx, ny = (n_across, n_wave) if wave == "shear" else (n_wave, n_across)
    x, box = periodic_lattice(nx, ny, kind=lattice)
    axis = 1 if wave == "shear" else 0
    k = 2.0 * math.pi * mode / box[axis]
    return x, box, axis, k


def _project(field, phase):
    """Component of ``field`` (n,) along ``sin(phase)`` and the largest residual."""
    s = np.sin(phase)
    amp = float(field @ s / (s @ s))
    return amp, float(np.abs(field - amp * s).max())


def wave_damping(wave, h_over_dr, *, mode=1, n_wave=32, n_across=8, alpha=1.0, c=1.0,
                 eta2_over_h2=None, support=ANNULUS_SUPPORT, lattice="staggered"):
    """Damping rate of a shear or compression wave from the SPH force at t = 0.

    Lattice spacing dr = 1, ``n_wave`` particles along the wave and ``n_across`` across,
    ``k = 2 pi mode / (n_wave dr)``; ``v_x = A sin(k y)`` ("shear") or ``A sin(k x)``
    ("compression"); ``Gamma = -<a_x, sin> / (A <sin, sin>)``.

    Parameters
    ----------
    wave : {"shear", "compression"}
    h_over_dr : float > 0
    mode, n_wave, n_across : int
    alpha, c : float > 0
        The SPH force's coefficients (``alpha c h`` enters).
    eta2_over_h2 : float >= 0, optional
        Default 0.01.
    support : float > 0
        Kernel cut in units of h.

    Returns
    -------
    WaveDamping

    Examples
    --------
    >>> from ringtheory.sph.periodic import wave_damping
    >>> d = wave_damping("shear", 1.5, n_wave=32, n_across=4)
    >>> round(d.kh, 4), round(d.nu_measured / (1.5 / 8), 3)     # nu ~ alpha c h / 8
    (0.2945, 0.97)
    """
    h = V.positive_scalar(h_over_dr, "h_over_dr")
    alpha = V.positive_scalar(alpha, "alpha")
    c = V.positive_scalar(c, "c")
    e = 0.01 if eta2_over_h2 is None else V.nonnegative_scalar(eta2_over_h2, "eta2_over_h2")
    x, box, axis, k = _wave_geometry(wave, n_wave, n_across, mode, lattice)
    amp = 1.0
    phase = k * x[:, axis]
    v = np.zeros_like(x)
    v[:, 0] = amp * np.sin(phase)
    acc, _ = periodic_accelerations(x, v, box, h=h, alpha=alpha, c=c, eta2=e * h * h,
                                    support=support)
    a_amp, resid = _project(acc[:, 0], phase)
    gamma = -a_amp / amp
    leak = max(resid, float(np.abs(acc[:, 1]).max())) / abs(gamma * amp)
    return WaveDamping(wave, float(gamma), float(k), float(gamma / k**2), h, 1.0,
                       float(k * h), float(leak))


def measure_viscosity(h_over_dr, *, lattice="staggered", n_wave=64, n_across=4, alpha=1.0,
                      c=1.0, eta2_over_h2=None, support=ANNULUS_SUPPORT):
    """nu and zeta of the SPH force on a periodic lattice, extrapolated to k -> 0.

    The shear and the compression wave of :func:`wave_damping` at modes 1 and 2 give
    ``Gamma / k^2`` at k and 2k; the continuum's finite-k error is ``a k^2`` (leading
    order, :func:`ringtheory.viscous_stress.wave_damping_rates`), so
    ``(4 X(k) - X(2k)) / 3`` removes it (Richardson).  ``nu`` from the shear wave,
    ``nu + zeta`` from the compression wave (2D convention).

    Returns
    -------
    dict
        ``nu``, ``zeta``, ``zeta_over_nu``, ``kh`` (the two kh), ``h_over_dr``,
        ``lattice``, ``waves`` (the four :class:`WaveDamping` as dicts).

    Examples
    --------
    >>> from ringtheory.sph.periodic import measure_viscosity
    >>> out = measure_viscosity(1.5, lattice="hexagonal", n_wave=32)
    >>> round(out["nu"] / (1.5 / 8), 4), round(out["zeta_over_nu"], 3)
    (0.9913, 2.0)
    """
    kw = dict(n_wave=n_wave, n_across=n_across, alpha=alpha, c=c, eta2_over_h2=eta2_over_h2,
              support=support, lattice=lattice)
    waves = {(w, m): wave_damping(w, h_over_dr, mode=m, **kw)
             for w in WAVES for m in (1, 2)}

    def extrapolated(w):
        return (4.0 * waves[(w, 1)].nu_measured - waves[(w, 2)].nu_measured) / 3.0

    nu, total = extrapolated("shear"), extrapolated("compression")
    return {"nu": nu, "zeta": total - nu, "zeta_over_nu": (total - nu) / nu,
            "kh": [waves[("shear", m)].kh for m in (1, 2)], "h_over_dr": float(h_over_dr),
            "lattice": lattice, "waves": [d._asdict() for d in waves.values()]}


def shear_wave_decay(h_over_dr, *, mode=1, n_wave=32, n_across=8, alpha=1.0, c=1.0,
                     eta2_over_h2=None, support=ANNULUS_SUPPORT, efolds=0.2, amplitude=1e-6,
                     lattice="staggered"):
    """nu from the decay in time of a shear wave ``v_x = A sin(k y)`` on the periodic patch.

    The patch (as :func:`wave_damping`) is integrated with classical RK4 (positions move
    with the flow; ghosts rebuilt at each stage) for ``efolds`` e-foldings of the
    continuum rate ``(alpha c h / 8) k^2``, with a step ``dt = h / (4 alpha c)`` or
    smaller (a quarter of the inverse of the force's largest rate bound ``2 alpha c /
    h``: RK4's error per e-fold is then ~(Gamma dt)^4, below 1e-10).  The amplitude
    (projection of v_x on ``sin(k y)``) is recorded at each step and ``ln A`` fitted by a
    straight line: ``nu = -slope / k^2``.  ``amplitude`` is small so that the particles
    move by ~1e-7 dr: the lattice stays the one of :func:`wave_damping`.

    Returns
    -------
    dict
        ``nu_measured``, ``gamma``, ``k``, ``kh``, ``t`` and ``amplitude`` (the record),
        ``fit_rms`` (rms residual of ln A about the line), ``steps``, ``dt``.

    Examples
    --------
    >>> from ringtheory.sph.periodic import shear_wave_decay, wave_damping
    >>> out = shear_wave_decay(1.5, n_wave=32, n_across=4, efolds=0.05)
    >>> d = wave_damping("shear", 1.5, n_wave=32, n_across=4)
    >>> abs(out["nu_measured"] / d.nu_measured - 1) < 1e-6    # decay = force projection
    True
    """
    h = V.positive_scalar(h_over_dr, "h_over_dr")
    alpha = V.positive_scalar(alpha, "alpha")
    c = V.positive_scalar(c, "c")
    efolds = V.positive_scalar(efolds, "efolds")
    amplitude = V.positive_scalar(amplitude, "amplitude")
    e = 0.01 if eta2_over_h2 is None else V.nonnegative_scalar(eta2_over_h2, "eta2_over_h2")
    x, box, axis, k = _wave_geometry("shear", n_wave, n_across, mode, lattice)
    rate = alpha * c * h / 8.0 * k * k
    t_end = efolds / rate
    steps = max(8, int(math.ceil(t_end / (h / (4.0 * alpha * c)))))
    dt = t_end / steps
    v = np.zeros_like(x)
    v[:, 0] = amplitude * np.sin(k * x[:, axis])
    kw = dict(h=h, alpha=alpha, c=c, eta2=e * h * h, support=support)

    def accel(xx, vv):
        return periodic_accelerations(xx, vv, box, **kw)[0]

    def amp_of(xx, vv):   # Lagrangian: each particle's own phase at t = 0
        return _project(vv[:, 0], k * x0[:, axis])[0]

    x0 = x.copy()
    t, amps = [0.0], [amp_of(x, v)]
    for n in range(steps):
        k1x, k1v = v, accel(x, v)
        k2x, k2v = v + 0.5 * dt * k1v, accel(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v)
        k3x, k3v = v + 0.5 * dt * k2v, accel(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v)
        k4x, k4v = v + dt * k3v, accel(x + dt * k3x, v + dt * k3v)
        x = x + dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v = v + dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        t.append((n + 1) * dt)
        amps.append(amp_of(x, v))
    tt, la = np.array(t), np.log(np.array(amps))
    slope, icpt = np.polyfit(tt, la, 1)
    rms = float(np.sqrt(np.mean((la - (slope * tt + icpt)) ** 2)))
    return {"nu_measured": float(-slope / k**2), "gamma": float(-slope), "k": float(k),
            "kh": float(k * h), "t": tt.tolist(), "amplitude": list(map(float, amps)),
            "fit_rms": rms, "steps": steps, "dt": float(dt)}
