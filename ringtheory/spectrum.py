"""Growth-rate spectrum of a viscous SPH ring: the exact roots of (15) for every k.

Paper, section 2, (13)-(20).  The linear theory is written in *ring units*
(lengths / a, times / :math:`T_0 = \\sqrt{a^3/GM}`, frequencies in units of the
orbital frequency :math:`\\Omega = \\sqrt{GM}\\,a^{-3/2}`); the functions here take
*code units* (``radius`` = a and ``h`` in code lengths, ``c`` in code velocity,
``gm`` = G M, default 1) and convert:

Design notes: ``docs/design/spectrum.rst``.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from ringtheory._validation import (
    integer_scalar,
    nonnegative_scalar,
    positive_scalar,
    ring_particles,
)
from ringtheory.lattice import _lattice_sums, _ring_epsilon
from ringtheory.model import MODELS, _kepler_frequency, check_model, default_eta2, rotation_period
from ringtheory.paper_setup import RING

__all__ = [
    "ring_g",
    "ring_units",
    "growth_rates",
    "GrowthSpectrum",
    "eigenmode",
    "Eigenmode",
    "predict_onset",
    "OnsetPrediction",
    "first_order_growth",
    "h_range_prediction",
]

#: largest g Phi for the float64 eigenvalues of the mode matrix (absolute errors ~1e-16 g Phi,
#: so the O(1) roots keep ~8 digits there)
_FULL_MAX = 1e8


def _params(n, radius, h, alpha, c, eta2):
    """The code-unit parameters checked (gm is checked by :func:`ring_units`)."""
    n = ring_particles(n)
    radius = positive_scalar(radius, "radius")
    h = positive_scalar(h, "h")
    alpha = positive_scalar(alpha, "alpha")
    c = positive_scalar(c, "c")
    # (h * h, not h**2: an overflow is inf, refused below, not a Python OverflowError)
    eta2 = default_eta2(h) if eta2 is None else nonnegative_scalar(eta2, "eta2")
    if not eta2 < math.inf:
        raise ValueError(f"h = {h!r} is too large: the default eta2 = 0.01 h^2 overflows")
    return n, radius, h, alpha, c, eta2


def ring_units(n, radius, h, alpha, c, eta2=None, gm=1.0):
    """Ring-unit parameters of a ring given in code units.

    Parameters
    ----------
    n : int >= 3
    radius, h, alpha, c : float > 0 (code units)
    eta2 : float >= 0, optional (default 0.01 h^2, code units)
    gm : float > 0
        G M of the central mass (default 1).

    Returns
    -------
    dict
        ``h`` (h/a), ``eta2`` (eta^2/a^2, default 0.01 h^2), ``c`` (c sqrt(a/gm)),
        ``epsilon`` (:func:`ringtheory.lattice.ring_epsilon`), ``g``
        (:func:`ring_g`, which scales as ``gm^-1/2`` at fixed c), ``Omega``
        (sqrt(gm) a^{-3/2}, code units), ``period`` (2 pi a^{3/2} / sqrt(gm)).

    Examples
    --------
    The paper's ring (section 3) at the h that gives epsilon = 4/9:

    >>> from ringtheory.spectrum import ring_units
    >>> u = ring_units(200, 0.9, 0.02217, 0.07, 0.05)
    >>> round(u["h"], 5), round(u["epsilon"], 4), round(u["g"], 6), round(u["period"], 4)
    (0.02463, 0.4445, 0.000368, 5.3647)
    """
    n, radius, h, alpha, c, eta2 = _params(n, radius, h, alpha, c, eta2)
    return _ring_units(n, radius, h, alpha, c, eta2, positive_scalar(gm, "gm"))


def _ring_units(n, radius, h, alpha, c, eta2, gm):
    """:func:`ring_units` of parameters checked by :func:`_params` (and gm > 0)."""
    with np.errstate(all="ignore"):                 # float64, no Python OverflowError
        R = np.float64(radius)
        G = np.float64(gm)
        hr = float(np.float64(h) / R)
        out = {"n": n, "h": hr, "eta2": float(np.float64(eta2) / R / R),
               "c": float(np.float64(c) * np.sqrt(R / G)),
               "Omega": float(_kepler_frequency(R, G)), "period": float(rotation_period(R, G))}
    for key, names in (("h", "h / radius"), ("c", "c sqrt(radius / gm)"),
                       ("Omega", "sqrt(gm) radius**-1.5"), ("period", "radius**1.5 / sqrt(gm)")):
        if not 0.0 < out[key] < math.inf:
            raise ValueError(f"{names} = {out[key]!r} is outside the float range (radius={radius!r}, "
                             f"h={h!r}, c={c!r}, gm={gm!r})")
    if not out["eta2"] < math.inf:
        raise ValueError(f"eta2 / radius**2 overflows (eta2={eta2!r}, radius={radius!r})")
    eps = _ring_epsilon(n, hr)                      # (n and h / radius > 0 checked above)
    with np.errstate(all="ignore"):
        out["g"] = float(2.0 * alpha * np.float64(out["c"]) * hr / eps)
    if not 0.0 < out["g"] < math.inf:
        raise ValueError(f"g = 2 alpha c h / epsilon = {out['g']!r} is outside the float range "
                         f"(alpha={alpha!r}, c={c!r}, h={h!r}, radius={radius!r})")
    out["epsilon"] = eps
    return {k: out[k] for k in ("n", "h", "eta2", "c", "epsilon", "g", "Omega", "period")}


def ring_g(n, radius, h, alpha, c, gm=1.0):
    r"""The viscous coefficient :math:`g = 2\alpha c h/\epsilon` of (11)-(12), in ring units.

    .. math::

        g = \frac{2\alpha\,(c\sqrt{a/GM})\,(h/a)}{\epsilon(n, h/a)}

    with code-unit inputs: ``radius`` = a, ``h`` and ``c`` in code units, ``gm`` =
    G M (default 1), and :math:`\epsilon` from the summation density
    (:func:`ringtheory.lattice.ring_epsilon`).  At fixed ``c``, g scales as
    :math:`GM^{-1/2}`; see the module docstring.

    Returns
    -------
    float

    Examples
    --------
    >>> from ringtheory import ring_g
    >>> round(float(ring_g(200, 0.9, 0.02217, 0.07, 0.05)) * 1e4, 3)   # section 3's ring, x 1e4
    3.681
    """
    return ring_units(n, radius, h, alpha, c, 0.0, gm)["g"]


def _freeze(*arrays):
    for a in arrays:
        if isinstance(a, np.ndarray):
            a.setflags(write=False)


@dataclass(frozen=True, eq=False)
class GrowthSpectrum:
    """Mode frequencies of a viscous ring for k = 0 … n//2 (result of :func:`growth_rates`).

    Attributes
    ----------
    k : int array (n//2+1,)
    omega : complex array (n//2+1, 3)
        Roots of (15) (or of the full mode matrix), in units of the orbital
        frequency, ordered [omega ~ gamma, omega ~ 1 + gamma, omega ~ -1 + gamma].
    growth_rate : float array (n//2+1,)
        Largest growth rate of the three modes,
        :math:`\\max(-\\mathrm{Im}\\,\\omega)\\,\\sqrt{GM}\\,a^{-3/2}`, per unit code time
        (negative if all three decay).
    fastest_k : int
        The k (>= 1) of the largest growth rate.
    efolding_periods : float
        E-folding time of the fastest mode in rotation periods
        :math:`2\\pi a^{3/2}/\\sqrt{GM}` (a function of g alone).
    Phi, Psi : float arrays (n//2+1,)
        Exact lattice sums used (with the eta factor).
    n, radius, h, alpha, c, eta2, model, g, epsilon
        Inputs (code units) and derived ring-unit g and epsilon.
    gm : float
        G M of the central mass (default 1).

    Examples
    --------
    >>> from ringtheory import growth_rates
    >>> s = growth_rates(200, 0.9, 0.02217, 0.07, 0.05)
    >>> s.omega.shape, int(s.fastest_k), round(s.period, 4)
    ((101, 3), 100, 5.3647)
    >>> round(s.efolding_periods, 4), round(s.efolding_time, 4)     # periods, code time
    (0.4217, 2.2621)
    """

    k: np.ndarray
    omega: np.ndarray
    growth_rate: np.ndarray
    fastest_k: int
    efolding_periods: float
    Phi: np.ndarray
    Psi: np.ndarray
    n: int
    radius: float
    h: float
    alpha: float
    c: float
    eta2: float
    model: str
    g: float
    epsilon: float
    gm: float = 1.0

    def __post_init__(self):
        _freeze(self.k, self.omega, self.growth_rate, self.Phi, self.Psi)

    @property
    def period(self):
        """Rotation period at the ring, 2 pi radius^1.5 / sqrt(gm) (code time)."""
        return rotation_period(self.radius, self.gm)

    @property
    def efolding_time(self):
        """E-folding time of the fastest mode, code time."""
        return self.efolding_periods * self.period

    @property
    def mode_growth_rates(self):
        """Growth rate of each of the three modes, (n//2+1, 3), per unit code time
        (``-Im omega`` times Omega = sqrt(gm) radius^-1.5)."""
        return -self.omega.imag * _kepler_frequency(self.radius, self.gm)


def _reduced(M):
    """Drop the B row/column of a mode matrix (..., 4, 4) whose B column is zero.

    The forces depend only on velocities and the Coriolis/tidal terms on A and the
    velocities, so column 1 (B) vanishes: a static azimuthal displacement pattern
    is an equilibrium, eigenvalue 0 exactly, and the other three eigenvalues are
    those of the remaining 3x3 block (expansion of det along that column).
    """
    col = np.abs(M[..., :, 1]).max()
    if col > 1e-12 * max(1.0, np.abs(M).max()):
        raise RuntimeError(f"mode matrix has a non-zero B column (max {col:.3g}); cannot factor "
                           "out the omega = 0 root")
    idx = [0, 2, 3]
    return M[..., idx, :][..., :, idx]


def _matrix_roots(k, n, h, g, eta2, model):
    """Eigen-frequencies omega = -i lambda of the reduced mode matrix, (K, 3), ordered.

    Ordered like ``dispersion_roots``: each root is followed from g = 0, where the
    roots are exactly (0, 1, -1), along s g for s from ~1e-3/|force terms| to 1 in
    geometric steps (40 per decade, the schedule of ``ringtheory.dispersion``),
    matching nearest roots at each step.  The mode matrix is affine in g (every
    force term carries g), so M(s g) = M(0) + s [M(g) - M(0)]; this is checked at
    s = 1/2.  Where two branches collide on the path, the labelling past the
    collision is a convention (as for ``dispersion_roots``).
    """
    from ringtheory.dispersion import match_roots
    from ringtheory.linear import mode_matrix

    k = np.asarray(k)
    M0 = _reduced(mode_matrix(k, n, h, 0.0, eta2=eta2, model=model))
    M1 = _reduced(mode_matrix(k, n, h, g, eta2=eta2, model=model))
    dM = M1 - M0
    if g > 0:
        Mh = _reduced(mode_matrix(k, n, h, 0.5 * g, eta2=eta2, model=model))
        if not np.allclose(Mh, M0 + 0.5 * dM, rtol=1e-12, atol=1e-14 * max(1.0, np.abs(M1).max())):
            raise RuntimeError("mode matrix is not affine in g; continuation schedule invalid")
    prev = np.broadcast_to(np.array([0.0, 1.0, -1.0], dtype=complex), k.shape + (3,)).copy()
    size = float(np.abs(dM).max()) if dM.size else 0.0
    s_min = min(1.0, 1e-3 / max(size, 1e-300))
    steps = max(2, int(np.ceil(40 * np.log10(1.0 / s_min))) + 1) if s_min < 1 else 1
    for t in np.geomspace(s_min, 1.0, steps):
        om = -1j * np.linalg.eigvals(M0 + t * dM)
        prev = match_roots(prev, om)
    return prev


def growth_rates(n, radius, h, alpha, c, eta2=None, model="paper", gm=1.0):
    r"""Exact mode frequencies of a ring of ``n`` SPH particles for every k = 0 … n//2.

    ``model="paper"``: the three roots of the cubic (15),

    .. math:: \omega^3 - ig\Phi\omega^2 + (2ig\Psi - 1)\omega - 3ig\Phi = 0,

    with the exact lattice sums :math:`\Phi(k), \Psi(k)`
    (:func:`ringtheory.lattice.lattice_sums`, including the
    :math:`r^2/(r^2+\eta^2)` factor; pass ``eta2=0`` for the paper's
    :math:`\eta = 0`), the exact :math:`\epsilon` from the summation density
    and :math:`g` in ring units (:func:`ring_g`), solved by
    ``ringtheory.dispersion.dispersion_roots``.

    ``model="full"``: the eigenvalues :math:`\lambda = i\omega` of
    ``ringtheory.linear.mode_matrix(model="full")``, which keeps the first term
    of (A4) that the paper drops, and :math:`\eta`; the structural root
    :math:`\omega = 0` is factored out exactly and the other three are ordered by
    continuation in g from (0, 1, -1).

    Units: ``radius`` = a, ``h`` in code lengths, ``c`` in code velocity, ``eta2``
    in code lengths squared, ``gm`` = G M.  Ring units are
    :math:`\tilde h = h/a`, :math:`\tilde\eta^2 = \eta^2/a^2`, and

    .. math:: g = 2\alpha\,(c\sqrt{a/GM})\,(h/a)/\epsilon,

    since forces per unit mass scale with :math:`a/T_0^2`, :math:`T_0 = \sqrt{a^3/GM}`.
    A perturbation :math:`\propto e^{i\omega\tau}` (:math:`\tau = t/T_0`) grows at
    :math:`-\mathrm{Im}\,\omega` per unit :math:`\tau`, i.e.
    :math:`-\mathrm{Im}\,\omega\;\sqrt{GM}\,a^{-3/2}` per unit code time.  With G M:
    ``omega`` and ``efolding_periods`` depend on it through g alone (g ~ c / sqrt(GM)),
    ``growth_rate`` carries one more sqrt(GM) and the code times 1/sqrt(GM).

    Parameters
    ----------
    n : int, >= 3
    radius, h, alpha, c : float > 0
    eta2 : float >= 0, optional
        :math:`\eta^2` in code units; default ``0.01 * h**2``.
    model : {"paper", "full"}
    gm : float > 0
        G M of the central mass (default 1).

    Returns
    -------
    GrowthSpectrum
        ``k`` (n//2+1,), ``omega`` (n//2+1, 3) in orbital-frequency units,
        ``growth_rate`` (n//2+1,) per code time, ``fastest_k``,
        ``efolding_periods``.

    Examples
    --------
    The ring of section 3 at epsilon = 4/9: the fastest mode is the shortest wavelength.

    >>> import numpy as np
    >>> from ringtheory import growth_rates
    >>> s = growth_rates(200, 0.9, 0.02217, 0.07, 0.05)
    >>> print(np.round(s.growth_rate[[10, 50, 100]], 4))      # per code time
    [0.0134 0.2531 0.4421]
    >>> int(s.fastest_k)
    100
    """
    check_model(model)
    n, radius, h, alpha, c, eta2 = _params(n, radius, h, alpha, c, eta2)
    ru = _ring_units(n, radius, h, alpha, c, eta2, positive_scalar(gm, "gm"))
    k = np.arange(n // 2 + 1)
    Phi, Psi = _lattice_sums(k.astype(np.int64), n, ru["h"], ru["eta2"])
    big = ru["g"] * max(float(np.max(np.abs(Phi))), float(np.max(np.abs(Psi))))
    if not big <= 1e300:
        raise ValueError(f"alpha, c, h give g = {ru['g']:.3g} and g * Phi = {big:.3g} > 1e300: "
                         f"the dispersion relation overflows; c = {c!r} (or alpha, h) is too large")
    if model == "full" and big > _FULL_MAX:
        raise ValueError(f"model='full': g * Phi = {big:.3g} > {_FULL_MAX:g}; its float64 eigenvalues "
                         f"have absolute errors ~1e-16 g Phi and would lose the O(1) roots "
                         f"(c = {c!r}, alpha = {alpha!r} too large; model='paper' has no such limit)")
    if model == "paper":
        from ringtheory.dispersion import dispersion_roots

        omega = np.asarray(dispersion_roots(ru["g"], Phi, Psi), dtype=complex)
    else:
        omega = _matrix_roots(k, n, ru["h"], ru["g"], ru["eta2"], model)
    if not np.all(np.isfinite(omega)):
        raise ValueError(f"the mode frequencies overflow for g = {ru['g']:.3g}: alpha, c or h too "
                         f"large (alpha={alpha!r}, c={c!r}, h={h!r})")
    rate = np.max(-omega.imag, axis=-1) * ru["Omega"]
    fastest = int(1 + np.argmax(rate[1:]))
    efold = 1.0 / (rate[fastest] * ru["period"]) if rate[fastest] > 0 else math.inf
    return GrowthSpectrum(k=k, omega=omega, growth_rate=rate, fastest_k=fastest,
                          efolding_periods=float(efold), Phi=np.asarray(Phi), Psi=np.asarray(Psi),
                          n=n, radius=radius, h=h, alpha=alpha, c=c, eta2=eta2, model=model,
                          g=ru["g"], epsilon=ru["epsilon"], gm=float(gm))


def first_order_growth(spectrum):
    r"""First-order growth rate (18), :math:`3g\Phi(k)\,\sqrt{GM}\,a^{-3/2}`, per code time, (n//2+1,).

    From ``ringtheory.dispersion.perturbative_roots`` (the :math:`\omega \approx \gamma`
    root, :math:`\gamma = -3ig\Phi`), with the spectrum's exact :math:`\Phi`, g.

    Examples
    --------
    (18) beside the exact rates: close at long wavelengths, 20 % high at k = n/2:

    >>> import numpy as np
    >>> from ringtheory import growth_rates
    >>> from ringtheory.spectrum import first_order_growth
    >>> s = growth_rates(200, 0.9, 0.02217, 0.07, 0.05)
    >>> print(np.round(first_order_growth(s)[[10, 50, 100]], 4))
    [0.0134 0.2692 0.5302]
    >>> print(np.round(s.growth_rate[[10, 50, 100]], 4))
    [0.0134 0.2531 0.4421]
    """
    from ringtheory.dispersion import perturbative_roots

    if not isinstance(spectrum, GrowthSpectrum):
        raise ValueError(f"spectrum must be a GrowthSpectrum (from growth_rates), got "
                         f"{type(spectrum).__name__}")
    roots = np.asarray(perturbative_roots(spectrum.g, spectrum.Phi, spectrum.Psi), dtype=complex)
    return -roots[..., 0].imag * _kepler_frequency(spectrum.radius, spectrum.gm)


@dataclass(frozen=True, eq=False)
class Eigenmode:
    """One linear eigenmode of the ring (result of :func:`eigenmode`).

    Attributes
    ----------
    k : int
    omega : complex
        Frequency in orbital-frequency units (the fastest-growing root for k);
        the mode goes as :math:`e^{i(k\\Theta + \\omega\\tau)}`.
    A, B : complex
        Amplitudes of q (radial, relative) and sigma (azimuthal, radians),
        normalised to ``max(|A|, |B|) = 1`` with the larger one real positive.
    growth_rate : float
        :math:`-\\mathrm{Im}\\,\\omega\\;\\sqrt{GM}\\,a^{-3/2}`, per unit code time.
    n, radius, model
    gm : float
        G M of the central mass (default 1).

    Examples
    --------
    The fastest mode of the paper's ring is a zigzag, k = n/2, azimuthal-dominated:

    >>> import numpy as np
    >>> from ringtheory import eigenmode
    >>> mode = eigenmode(200, 0.9, 0.02217, 0.07, 0.05, 100, model="paper")
    >>> round(abs(mode.A), 4), round(abs(mode.B), 4), round(-mode.omega.imag, 4)
    (0.2642, 1.0, 0.3774)
    >>> q, sigma, dq, dsigma = mode.perturbation(np.linspace(0, 2 * np.pi, 200, endpoint=False))
    >>> round(float(np.max(np.abs(q))), 4), round(float(np.max(np.abs(sigma))), 4)
    (0.2642, 1.0)
    """

    k: int
    omega: complex
    A: complex
    B: complex
    growth_rate: float
    n: int
    radius: float
    model: str
    gm: float = 1.0

    def perturbation(self, theta, amplitude=1.0):
        """q, sigma and their tau-derivatives on angles ``theta`` (m,), at tau = 0.

        ``q = Re(amp A e^{ik theta})``, ``sigma = Re(amp B e^{ik theta})``,
        ``dq/dtau = Re(i omega amp A e^{ik theta})`` (multiply by Omega =
        sqrt(gm) a^{-3/2} for code time).  Returns four (m,) arrays.
        """
        theta = np.asarray(theta, dtype=float)
        ph = amplitude * np.exp(1j * self.k * theta)
        iw = 1j * self.omega
        return (np.real(self.A * ph), np.real(self.B * ph),
                np.real(iw * self.A * ph), np.real(iw * self.B * ph))


def eigenmode(n, radius, h, alpha, c, k, *, eta2=None, model="full", gm=1.0):
    r"""The fastest-growing linear eigenmode of wave number k (for seeding an SPH ring).

    Solves the mode matrix ``ringtheory.linear.mode_matrix(k, n, h/a, g, eta2/a^2,
    model)`` (:math:`d/d\tau\,[A, B, \dot A, \dot B] = M[A, B, \dot A, \dot B]`),
    drops the structural :math:`\omega = 0` root (static azimuthal pattern),
    and returns the eigenvector of the eigenvalue with the largest real part.
    For ``model="paper"`` the frequency is a root of (15) and
    :math:`A = B(\omega - ig\Phi)/(2i)` (from (14)).  Units as in :func:`growth_rates`.

    How it scales with G M: omega and (A, B) are ring-unit numbers, functions of
    g = 2 alpha (c sqrt(a/GM)) (h/a) / epsilon alone; ``growth_rate`` (per code time)
    is ``-Im omega sqrt(GM) a^{-3/2}``.  A ring with c scaled as sqrt(GM) has the
    same mode, its growth rate times sqrt(GM) and the velocities of the seeded
    perturbation (``d/dt = Omega d/dtau``) times sqrt(GM).

    Parameters
    ----------
    n : int >= 3
    radius, h, alpha, c : float > 0 (code units)
    k : int, 1 <= k <= n - 1
    eta2 : float >= 0, optional (default 0.01 h^2, code units)
    model : {"full", "paper"}
    gm : float > 0
        G M of the central mass (default 1).

    Returns
    -------
    Eigenmode

    Examples
    --------
    The fastest mode of the paper's ring, k = 100, at the rate of :func:`growth_rates`:

    >>> from ringtheory import eigenmode
    >>> mode = eigenmode(200, 0.9, 0.02217, 0.07, 0.05, 100, model="paper")
    >>> round(float(mode.growth_rate), 4)
    0.4421
    """
    from ringtheory.linear import mode_matrix

    check_model(model)
    n, radius, h, alpha, c, eta2 = _params(n, radius, h, alpha, c, eta2)
    k = integer_scalar(k, "k", minimum=1)
    if k > n - 1:
        raise ValueError(f"k must be <= n - 1 = {n - 1}, got {k}")
    ru = _ring_units(n, radius, h, alpha, c, eta2, positive_scalar(gm, "gm"))
    Phi_k, Psi_k = _lattice_sums(np.asarray(k, dtype=np.int64), n, ru["h"], ru["eta2"])
    big = ru["g"] * max(abs(float(Phi_k)), abs(float(Psi_k)))
    if big > _FULL_MAX:
        raise ValueError(f"g * Phi = {big:.3g} > {_FULL_MAX:g}: the float64 eigenvector would lose "
                         f"the O(1) roots (alpha = {alpha!r}, c = {c!r} too large)")
    M = _reduced(mode_matrix(k, n, ru["h"], ru["g"], eta2=ru["eta2"], model=model))
    if not np.all(np.isfinite(M)):
        raise ValueError(f"the mode matrix overflows for g = {ru['g']:.3g}: alpha, c or h too large")
    lam, vec = np.linalg.eig(M)
    if not (np.all(np.isfinite(lam)) and np.all(np.isfinite(vec))):
        raise ValueError(f"the eigenmode is not representable for g = {ru['g']:.3g}: alpha, c or h "
                         f"too large (alpha={alpha!r}, c={c!r}, h={h!r})")
    i = int(np.argmax(lam.real))
    lam_i = lam[i]
    A, dA, dB = vec[:, i]
    B = dB / lam_i
    scale = A if abs(A) >= abs(B) else B
    A, B = A / scale, B / scale
    omega = complex(-1j * lam_i)
    return Eigenmode(k=k, omega=omega, A=complex(A), B=complex(B),
                     growth_rate=float(lam_i.real * ru["Omega"]), n=n, radius=radius, model=model,
                     gm=float(gm))


# --------------------------------------------------------------------------
# onset prediction
# --------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class OnsetPrediction:
    """When a noisy ring's RMS radial width reaches ``width`` (result of :func:`predict_onset`).

    Attributes
    ----------
    time : float
        Predicted time (code units, scaling as 1/sqrt(GM) at fixed g); ``inf`` if not
        reached before ``t_max``.
    periods : float
        The same in rotation periods 2 pi a^{3/2} / sqrt(GM) (a function of g alone).
    width : float
        Target RMS radial width (code lengths).
    initial_width : float
        Expected RMS radial width at t = 0.
    amplitude, azimuthal_amplitude : float
    model : str
    radius : float
    gm : float
        G M of the central mass (the spectrum's).

    Examples
    --------
    >>> from ringtheory import growth_rates, predict_onset
    >>> h = 0.02217
    >>> onset = predict_onset(growth_rates(200, 0.9, h, 0.07, 0.05), 1.73e-7, 0.1 * h)
    >>> round(onset.periods, 2), round(onset.initial_width * 1e7, 3)    # width from 1.55e-7
    (4.0, 1.553)
    >>> round(float(onset.width_at(onset.time) / onset.width), 6)
    1.0
    """

    time: float
    periods: float
    width: float
    initial_width: float
    amplitude: float
    azimuthal_amplitude: float
    model: str
    radius: float
    _lam: np.ndarray = field(repr=False)
    _cq: np.ndarray = field(repr=False)
    _cs: np.ndarray = field(repr=False)
    gm: float = 1.0

    def width_at(self, t):
        """Expected RMS radial width (code lengths) at code times ``t`` (any shape).

        ``inf`` only where the width itself exceeds the float range; computed as
        ``exp(log_width_at(t))``.
        """
        with np.errstate(over="ignore"):
            return np.exp(self.log_width_at(t))

    def log_width_at(self, t):
        """Natural log of :meth:`width_at`, without overflow or underflow.

        The propagators are summed with the fastest exponential ``max Re(lambda tau)``
        factored out and the amplitudes scaled by the larger of the two, so that a
        width of 1e300, or an amplitude of 1e-300, keeps its full relative precision.
        """
        t = np.asarray(t, dtype=float)
        tau = t.reshape(-1, 1, 1) * _kepler_frequency(self.radius, self.gm)
        lt = self._lam[None, :, :] * tau                                   # (T, K, 4)
        top = np.max(lt.real, axis=(1, 2), keepdims=True)                  # (T, 1, 1)
        e = np.exp(lt - top)
        pq = np.abs((self._cq[None] * e).sum(-1)) ** 2                     # |P_AA|^2 / e^2top
        ps = np.abs((self._cs[None] * e).sum(-1)) ** 2                     # |P_AB|^2 / e^2top
        n = self._lam.shape[0] + 1
        a = max(self.amplitude, self.azimuthal_amplitude)
        ms = ((self.amplitude / a) ** 2 * pq + (self.azimuthal_amplitude / a) ** 2 * ps).sum(-1) / n
        with np.errstate(divide="ignore"):
            out = math.log(self.radius * a) + top[:, 0, 0] + 0.5 * np.log(ms[:, 0] if ms.ndim > 1
                                                                          else ms)
        return out.reshape(t.shape)


def predict_onset(spectrum, amplitude, width, *, azimuthal_amplitude=None, t_max=None):
    r"""Predict when a ring seeded with white noise reaches a given RMS radial width.

    Model (linear theory, every mode at its exact rate):

    * at t = 0 every particle has an independent random relative radial
      displacement :math:`q_i` of RMS ``amplitude`` and azimuthal displacement
      :math:`\sigma_i` of RMS ``azimuthal_amplitude`` (default ``amplitude``),
      and no velocity perturbation (:math:`\dot q_i = \dot\sigma_i = 0`);
    * the noise spreads evenly over the Fourier modes k = 1 … n-1:
      :math:`E|Q_k|^2 = \text{amplitude}^2/n`, independently per k;
    * each mode evolves with its exact linear propagator
      :math:`e^{M_k\tau}` (``ringtheory.linear.mode_matrix`` of the spectrum's
      model, all four roots, so transients and decaying modes are included);
      the radial part is :math:`Q_k(\tau) = P_{AA}Q_k(0) + P_{AB}S_k(0)`;
    * the RMS radial width about the mean radius is
      :math:`w(t) = a\,[\sum_{k=1}^{n-1} E|Q_k(\tau)|^2]^{1/2}`, the expected
      RMS of :math:`r_i - \bar r` (k = 0, the mean radius, is left out).

    The predicted onset is the first t with :math:`w(t) = ` ``width``.  Linear
    theory only: it says when the fastest modes have grown to ``width``, not
    what happens after (non-linear saturation, orbit crossing).

    Parameters
    ----------
    spectrum : GrowthSpectrum or dict
        A :func:`growth_rates` result, or a dict of its arguments
        (``n, radius, h, alpha, c`` and optionally ``eta2, model, gm``); G M is the
        spectrum's.
    amplitude : float > 0
        RMS relative radial displacement :math:`\delta r/a` at t = 0.
    width : float > 0
        Target RMS radial width, code lengths.
    azimuthal_amplitude : float >= 0, optional
        RMS azimuthal displacement (radians); default ``amplitude``.
    t_max : float > 0, optional
        Search horizon (code time); default 60 e-folding times of the fastest
        mode beyond the time the pure exponential would need, at most 10^4 periods.

    Returns
    -------
    OnsetPrediction
        ``time``, ``periods``, and ``width_at(t)`` for the whole predicted curve.

    Examples
    --------
    The noise that makes the paper's ring broaden to 0.1 h after about four periods
    (section 3):

    >>> from ringtheory import growth_rates, predict_onset
    >>> h = 0.02217
    >>> onset = predict_onset(growth_rates(200, 0.9, h, 0.07, 0.05), 1.73e-7, 0.1 * h)
    >>> round(float(onset.periods), 2)
    4.0
    """
    from scipy.optimize import brentq

    from ringtheory.linear import mode_matrix

    if isinstance(spectrum, dict):
        try:
            spectrum = growth_rates(**spectrum)
        except TypeError as exc:
            raise ValueError(f"spectrum: a dict must hold growth_rates arguments (n, radius, h, "
                             f"alpha, c, and optionally eta2, model, gm): {exc}") from exc
    if not isinstance(spectrum, GrowthSpectrum):
        raise ValueError(f"spectrum must be a GrowthSpectrum or a dict of growth_rates arguments, "
                         f"got {type(spectrum).__name__}")
    amplitude = positive_scalar(amplitude, "amplitude")
    width = positive_scalar(width, "width")
    az = amplitude if azimuthal_amplitude is None else nonnegative_scalar(
        azimuthal_amplitude, "azimuthal_amplitude")
    s = spectrum
    ru = ring_units(s.n, s.radius, s.h, s.alpha, s.c, s.eta2, s.gm)
    k = np.arange(1, s.n)
    M = mode_matrix(k, s.n, ru["h"], ru["g"], eta2=ru["eta2"], model=s.model)     # (K, 4, 4)
    lam, V = np.linalg.eig(M)
    Vinv = np.linalg.inv(V)
    cq = V[:, 0, :] * Vinv[:, :, 0]          # P_AA = sum_m V[0,m] e^{lam_m tau} Vinv[m,0]
    cs = V[:, 0, :] * Vinv[:, :, 1]          # P_AB
    pred = OnsetPrediction(time=math.nan, periods=math.nan, width=width, initial_width=math.nan,
                           amplitude=amplitude, azimuthal_amplitude=az, model=s.model,
                           radius=s.radius, _lam=lam, _cq=cq, _cs=cs, gm=s.gm)
    log_w0 = float(pred.log_width_at(0.0))
    log_width = math.log(width)
    rate = float(np.max(lam.real)) * ru["Omega"]
    if t_max is None:
        if rate > 0:
            t_max = (max(log_width - log_w0, 0.0) + 60.0) / rate
        else:
            t_max = 1e4 * ru["period"]
        t_max = min(t_max, 1e4 * ru["period"])
    else:
        t_max = positive_scalar(t_max, "t_max")
    if log_w0 >= log_width:
        t_on = 0.0
    else:
        grid = np.linspace(0.0, t_max, 2001)
        f = pred.log_width_at(grid) - log_width
        above = np.nonzero(f >= 0)[0]
        if above.size == 0:
            t_on = math.inf
        else:
            j = int(above[0])
            t_on = brentq(lambda t: float(pred.log_width_at(t)) - log_width,
                          grid[j - 1], grid[j], xtol=1e-12 * grid[j], rtol=1e-12)
    w0 = math.exp(log_w0)
    return OnsetPrediction(time=float(t_on), periods=float(t_on / ru["period"]), width=width,
                           initial_width=w0, amplitude=amplitude, azimuthal_amplitude=az,
                           model=s.model, radius=s.radius, _lam=lam, _cq=cq, _cs=cs, gm=s.gm)


# --------------------------------------------------------------------------
# the paper's ring over a range of h
# --------------------------------------------------------------------------

@functools.cache
def _h_range_prediction(h_over_dtheta, n, radius, alpha, c, models, gm=1.0):
    from ringtheory.lattice import h_for_epsilon

    rows = []
    dth = 2 * math.pi / n
    hrs = list(h_over_dtheta)
    h49 = h_for_epsilon(n, 4 / 9) / dth
    if not any(abs(x - h49) < 1e-9 for x in hrs):
        hrs.append(h49)
    for hr in sorted(hrs):
        h = hr * dth * radius
        row = {"h_over_dtheta": hr, "h": h}
        for model in models:
            sp_ = growth_rates(n, radius, h, alpha, c, model=model, gm=gm)
            key = "" if model == "paper" else "_" + model
            row["epsilon"] = sp_.epsilon
            row["g"] = sp_.g
            row["fastest_k" + key] = sp_.fastest_k
            row["growth_rate" + key] = float(sp_.growth_rate[sp_.fastest_k])
            row["efolding_periods" + key] = sp_.efolding_periods
            if model == "paper":
                row["first_order_periods"] = float(
                    1 / (3 * sp_.g * sp_.Phi[sp_.fastest_k] * _kepler_frequency(radius, gm)
                         * sp_.period))
        rows.append(row)
    return rows


def h_range_prediction(h_over_dtheta=(0.5, 0.75, 1.0, 1.5, 2.0, 3.0), n=RING.n, radius=RING.radius,
                       alpha=RING.alpha, c=RING.c, models=MODELS, gm=1.0):
    """Exact spectrum of the paper's ring (section 3) over a range of smoothing lengths.

    The paper does not state h; this covers ``h_over_dtheta`` (h in units of the
    particle spacing a ΔΘ) plus the h at which epsilon = 4/9.  eta^2 = 0.01 h^2.
    ``gm`` = G M (default 1): g, ``efolding_periods`` and ``first_order_periods`` depend
    on it through g ~ c / sqrt(GM), ``growth_rate`` carries one more sqrt(GM).

    Returns
    -------
    list of dict
        Per h: ``h_over_dtheta``, ``h`` (code), ``epsilon``, ``g``, and per model
        (suffix ``_full`` for the full model) ``fastest_k``, ``growth_rate``
        (per code time), ``efolding_periods``; ``first_order_periods`` from (18).

    Examples
    --------
    >>> from ringtheory.spectrum import h_range_prediction
    >>> rows = h_range_prediction((1.0, 2.0), models=("paper",))
    >>> [(round(r["h_over_dtheta"], 3), round(r["epsilon"], 4), r["fastest_k"]) for r in rows]
    [(0.784, 0.4444, 100), (1.0, 0.5643, 100), (2.0, 1.1287, 83)]
    >>> round(rows[0]["efolding_periods"], 4), round(rows[0]["first_order_periods"], 4)
    (0.4217, 0.3516)
    """
    hs = tuple(float(positive_scalar(x, "h_over_dtheta")) for x in np.atleast_1d(h_over_dtheta))
    return [dict(r) for r in _h_range_prediction(hs, ring_particles(n),
                                                 positive_scalar(radius, "radius"),
                                                 positive_scalar(alpha, "alpha"),
                                                 positive_scalar(c, "c"), tuple(models),
                                                 positive_scalar(gm, "gm"))]
