"""Time integration: KDK leapfrog with a velocity predictor, snapshots, resume.

The equations of motion are the paper's (3)-(4) in Cartesian form,
``dv/dt = -x/|x|^3 + F`` (G M = 1, optional softening) with F the SPH viscous
force of section 2 (:mod:`.forces`).

The scheme (second order for velocity-dependent forces, as in Phantom or
Gadget's predictor): with ``a_n = a(x_n, v*_n)`` kept from the previous step,

.. code-block:: text

    v_half  = v_n + dt/2 a_n
    x_{n+1} = x_n + dt v_half
    v*      = v_half + dt/2 a_n           (predicted velocity)
    a_{n+1} = a(x_{n+1}, v*)
    v_{n+1} = v_half + dt/2 a_{n+1}

Without viscosity it is the symplectic, time-reversible KDK leapfrog.  Central
gravity and the pairwise central viscous forces are kicked along x and r_ij,
so the total L_z is conserved to round-off.

Stability.  For the viscous damping part ``dv/dt = -lambda v`` the scheme's
amplification matrix on (v, dt a) is ``[[1 - z/2, (1 - z)/2], [-z, -z]]`` with
``z = lambda dt``: trace ``1 - 3z/2``, determinant ``-z/2``, and the Jury
conditions give stability exactly for ``0 <= z <= 1``.  So the step must obey
``dt <= 1 / lambda_max`` with lambda_max the largest eigenvalue of the
(mass-weighted symmetric, negative semi-definite) Jacobian of the viscous
acceleration with respect to the velocities; :func:`stability_limits` finds
it by Lanczos iteration on per-pair arrays.  The orbital part: for a
harmonic oscillator leapfrog is stable up to ``omega dt = 2``, but the Kepler
problem is not harmonic -- measured (tests/test_sph_integrator.py) a circular
orbit stays bound for 1000 steps up to ``Omega dt = 1.0`` and escapes to
positive energy from ``Omega dt = 1.1``.  The orbital limit is therefore
``dt < 1 / Omega_max``.  :func:`run` refuses a dt beyond either limit (such a
dt is also useless for accuracy: at ``Omega dt = 1`` the radius wanders by 40 %).

The default dt (``dt=None``) is fixed for the run:
``dt = min(2 pi r_min^{3/2} / 200, 0.5 / lambda_max)`` -- 200 steps per orbit at
the innermost particle and half the viscous limit.

Resume.  A :class:`State` carries everything the next step needs: the kept
acceleration ``a_n`` (from the *predicted* velocity, which the final velocity
cannot reproduce), the pair list with its reference positions, the step
number and dt.  Snapshots store all of it, so a resumed run repeats the
uninterrupted one bit for bit.
"""
from __future__ import annotations

import json
import math
import os
import sys
import time as _time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from .. import _validation as V
from .forces import _pair_geometry, _scatter, sph_accelerations
from .neighbours import PairList, build_pairs
from .scenes import Scene

__all__ = [
    "State",
    "NonFiniteStateError",
    "initial_state",
    "run",
    "step",
    "stability_limits",
    "save_snapshot",
    "load_snapshot",
    "DEFAULT_SKIN",
    "STEPS_PER_ORBIT",
]

#: Pair-list skin in units of h.
DEFAULT_SKIN = 0.5
#: Safety factor on the Lanczos estimate of lambda_max.
VISCOUS_MARGIN = 1.01
#: Default number of steps per orbit at the innermost particle.
STEPS_PER_ORBIT = 200


class NonFiniteStateError(RuntimeError):
    """The state became NaN/inf; ``.state`` is the last finite state, ``.path`` its snapshot."""

    def __init__(self, message, state=None, path=None):
        super().__init__(message)
        self.state = state
        self.path = path


@dataclass(eq=False)
class State:
    """A point of an SPH run.

    Attributes
    ----------
    time : float
    positions, velocities : (n, 2) arrays
    masses : (n,) array
    scene : Scene
        Initial conditions and SPH parameters (h, alpha, c, eta2, ...).
    step : int
        Steps taken since the scene.
    dt : float or None
        The run's fixed step (None until a run chooses it).
    acceleration : (n, 2) array or None
        ``a(x, v*)`` at this time, kept for the next kick.
    density : (n,) array or None
        Summation density at this time.
    pairs : PairList or None
    """

    time: float
    positions: np.ndarray
    velocities: np.ndarray
    masses: np.ndarray
    scene: Scene
    step: int = 0
    dt: float = None
    acceleration: np.ndarray = None
    density: np.ndarray = None
    pairs: PairList = None

    # the scene's parameters, for convenience
    @property
    def n(self):
        return len(self.masses)

    @property
    def h(self):
        return self.scene.h

    @property
    def alpha(self):
        return self.scene.alpha

    @property
    def c(self):
        return self.scene.c

    @property
    def eta2(self):
        return self.scene.eta2

    def copy(self):
        """A deep copy (arrays copied; the pair list shared read-only)."""
        cp = lambda a: None if a is None else np.array(a, copy=True)
        return replace(self, positions=cp(self.positions), velocities=cp(self.velocities),
                       acceleration=cp(self.acceleration), density=cp(self.density))


def initial_state(scene):
    """The :class:`State` at t = 0 of a :class:`Scene` (no step taken yet)."""
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a ringtheory.sph.Scene, got {type(scene).__name__}")
    return State(time=0.0, positions=np.array(scene.positions), velocities=np.array(scene.velocities),
                 masses=np.array(scene.masses), scene=scene)


def _as_state(obj):
    if isinstance(obj, State):
        return obj.copy()
    if isinstance(obj, Scene):
        return initial_state(obj)
    if isinstance(obj, (str, os.PathLike)):
        return load_snapshot(obj)
    raise ValueError(f"scene_or_state must be a Scene, a State or a snapshot path, got "
                     f"{type(obj).__name__}")


def _ensure_forces(state, skin):
    """Build the pair list and a(x, v) if the state has none yet."""
    sc = state.scene
    if state.pairs is None:
        state.pairs = build_pairs(state.positions, sc.support * sc.h, skin * sc.h, state.time)
    if state.acceleration is None:
        state.acceleration, state.density = sph_accelerations(
            state.positions, state.velocities, state.masses, state.pairs, **sc.physics())


def _viscous_jacobian(state):
    """A function applying (d a_visc / d v) to a velocity field w (n, 2), per pair.

    a_i = sum_j m_j f'_ij (w_ij . r_ij) r_ij with f' the derivative of the
    pair coefficient with respect to v_ij . r_ij (beta adds 2 beta |mu|).
    """
    sc = state.scene
    x, m, rho = state.positions, state.masses, state.density
    i, j, dx, dy, r2, e = _pair_geometry(x, state.pairs, sc.support * sc.h, sc.h)
    h = sc.h
    coeff = sc.alpha * sc.c
    if sc.beta:
        v = state.velocities
        mu = h * ((v[i, 0] - v[j, 0]) * dx + (v[i, 1] - v[j, 1]) * dy) / (r2 + sc.eta2)
        coeff = coeff + 2.0 * sc.beta * np.abs(mu)
    fprime = (coeff * h / (r2 + sc.eta2) * (2.0 / (rho[i] + rho[j]))
              * e * (-2.0 / (math.pi * h ** 4)))
    n = len(m)
    fx_i, fy_i = m[j] * fprime * dx, m[j] * fprime * dy
    fx_j, fy_j = m[i] * fprime * dx, m[i] * fprime * dy

    def apply(w):
        wr = (w[i, 0] - w[j, 0]) * dx + (w[i, 1] - w[j, 1]) * dy
        out = np.empty((n, 2))
        out[:, 0] = _scatter(i, fx_i * wr, n) - _scatter(j, fx_j * wr, n)
        out[:, 1] = _scatter(i, fy_i * wr, n) - _scatter(j, fy_j * wr, n)
        return out

    return apply


def _lanczos_largest(apply, shape, iterations, seed, rtol=1e-5):
    """Largest |eigenvalue| of a symmetric operator by Lanczos with full
    reorthogonalisation, stopped when the extreme Ritz value changes by < rtol.

    The extreme Ritz value approaches the eigenvalue from below; with the
    stop at 1e-5 it is within ~1e-5 of it (tests compare with dense eigenvalues)."""
    rng = np.random.default_rng(seed)
    size = int(np.prod(shape))
    Q = np.empty((iterations + 1, size))
    q = rng.standard_normal(size)
    Q[0] = q / np.linalg.norm(q)
    alphas, betas = [], []
    prev = None
    lam = 0.0
    for k in range(iterations):
        w = np.asarray(apply(Q[k].reshape(shape)), dtype=float).ravel()
        alphas.append(float(Q[k] @ w))
        for _ in range(2):                 # classical Gram-Schmidt, twice
            w -= (Q[:k + 1] @ w) @ Q[:k + 1]
        beta = float(np.linalg.norm(w))
        T = np.diag(alphas) + np.diag(betas, 1) + np.diag(betas, -1)
        lam = float(np.abs(np.linalg.eigvalsh(T)).max())
        if beta <= 1e-14 * lam or (prev is not None and abs(lam - prev) <= rtol * lam and k >= 10):
            break
        prev = lam
        betas.append(beta)
        Q[k + 1] = w / beta
    return lam


def stability_limits(scene_or_state, *, iterations=100, seed=0, skin=DEFAULT_SKIN):
    """Explicit step limits of the KDK-predictor scheme for this state.

    Parameters
    ----------
    scene_or_state : Scene or State
    iterations : int
        Most Lanczos iterations for the viscous Jacobian's largest eigenvalue
        (it stops when the extreme Ritz value changes by < 1e-5).
    seed : int
        Seed of the Lanczos start vector.

    Returns
    -------
    dict
        ``viscous_rate``: lambda_max, largest eigenvalue magnitude of
        d a_visc / d v (per code time, Lanczos on per-pair arrays, relative accuracy ~1e-5);
        ``dt_viscous`` = 1/(1.01 lambda_max) (the scheme is unstable above
        1/lambda_max; 1 % margin);
        ``omega_max``: max r^{-3/2}; ``dt_orbital`` = 1/omega_max (measured
        escape of Kepler orbits above ~1.05/omega_max);
        ``dt_max`` the smaller of the two; ``dt_default`` the default step.
    """
    state = _as_state(scene_or_state)
    iterations = V.integer_scalar(iterations, "iterations", minimum=1)
    _ensure_forces(state, skin)
    n = state.n
    lam = 0.0
    if (state.scene.alpha or state.scene.beta) and len(state.pairs.i):
        # J = M^{-1} S with S symmetric: M^{1/2} J M^{-1/2} is symmetric
        # (negative semi-definite); Lanczos finds its largest |eigenvalue|
        sqm = np.sqrt(state.masses)[:, None]
        jac = _viscous_jacobian(state)
        lam = _lanczos_largest(lambda u: sqm * jac(u / sqm), (n, 2), iterations, seed)
    r = np.hypot(state.positions[:, 0], state.positions[:, 1])
    r_min = float(r.min())
    omega_max = r_min ** -1.5
    dt_orb = 1.0 / omega_max
    # Lanczos to ~1e-5 (checked against dense eigenvalues in the tests);
    # the 1 % margin keeps the refusal on the safe side
    dt_visc = math.inf if lam == 0 else 1.0 / (VISCOUS_MARGIN * lam)
    dt_default = min(2.0 * math.pi * r_min ** 1.5 / STEPS_PER_ORBIT, 0.5 * dt_visc)
    return {"viscous_rate": lam, "dt_viscous": dt_visc, "omega_max": omega_max,
            "dt_orbital": dt_orb, "dt_max": min(dt_orb, dt_visc), "dt_default": dt_default}


def step(state, dt, skin=DEFAULT_SKIN):
    """Advance ``state`` in place by one KDK-predictor step of length ``dt``.

    ``state.time`` is left to the caller (``run`` sets it so that the time
    of a resumed run is bit-identical).
    """
    sc = state.scene
    _ensure_forces(state, skin)
    a = state.acceleration
    half = 0.5 * dt
    v_half = state.velocities + half * a
    x = state.positions + dt * v_half
    v_pred = v_half + half * a
    pl = state.pairs
    t_new = state.time + dt
    if not pl.valid_for(x, t_new):
        pl = build_pairs(x, sc.support * sc.h, pl.skin, t_new, builds=pl.builds + 1)
    a_new, rho = sph_accelerations(x, v_pred, state.masses, pl, **sc.physics())
    state.positions = x
    state.velocities = v_half + half * a_new
    state.acceleration = a_new
    state.density = rho
    state.pairs = pl
    state.step += 1


class _Progress:
    """A minimal progress bar on stderr (no dependency)."""

    def __init__(self, t0, t1, enabled, width=30):
        self.t0, self.t1 = t0, t1
        self.enabled = enabled
        self.width = width
        self.start = _time.perf_counter()
        self.last = -1.0

    def update(self, t, step, force=False):
        if not self.enabled:
            return
        now = _time.perf_counter()
        if not force and now - self.last < 0.25:
            return
        self.last = now
        frac = 1.0 if self.t1 <= self.t0 else min(1.0, (t - self.t0) / (self.t1 - self.t0))
        done = int(round(frac * self.width))
        elapsed = now - self.start
        eta = elapsed * (1 - frac) / frac if frac > 0 else float("nan")
        sys.stderr.write(f"\r[{'#' * done}{'.' * (self.width - done)}] {100 * frac:5.1f}% "
                         f"t={t:.4g} step={step} elapsed={elapsed:.1f}s eta={eta:.1f}s ")
        sys.stderr.flush()

    def close(self, t, step):
        if self.enabled:
            self.update(t, step, force=True)
            sys.stderr.write("\n")
            sys.stderr.flush()


def run(scene_or_state, t_end, *, dt=None, progress=True, snapshot_every=None,
        snapshot_path=None, skin=DEFAULT_SKIN, allow_unstable=False):
    """Integrate a scene (or continue a state / snapshot) to time ``t_end``.

    Parameters
    ----------
    scene_or_state : Scene, State, or path of a snapshot .npz
    t_end : float
        Absolute end time (code units; one orbit at r is ``2 pi r^1.5``).
    dt : float, optional
        Fixed step.  Default: the state's dt if it has one (a resumed run),
        else ``min(2 pi r_min^1.5 / 200, 0.5 / lambda_max)`` (see the module
        docstring).  The last step is shortened to land on ``t_end``.  A new
        dt is checked against :func:`stability_limits` (refused beyond them);
        a continuing run with its own dt is not re-checked.
    progress : bool
        Progress bar on stderr.
    snapshot_every : int, optional
        Write a snapshot every this many steps (counted from the scene), and
        one at the end.
    snapshot_path : path, optional
        Directory for ``snapshot_<step>.npz`` files (created if needed).
    skin : float
        Pair-list skin in units of h (used when a list is first built).
    allow_unstable : bool
        Skip the refusal of a dt beyond the stability limits (for measuring them).

    Returns
    -------
    State
        ``time``, ``positions`` (n, 2), ``velocities`` (n, 2), ``masses`` (n,),
        ``scene`` and the integrator's internal state.

    Raises
    ------
    ValueError
        Bad arguments, or a dt the scheme cannot integrate stably.
    NonFiniteStateError
        The state became non-finite; the last finite state is attached and,
        with ``snapshot_path``, saved as ``last_good.npz`` (earlier snapshots kept).
    """
    state = _as_state(scene_or_state)
    t_end = V.finite_scalar(t_end, "t_end")
    if t_end < state.time:
        raise ValueError(f"t_end must be >= the state's time {state.time}, got {t_end}")
    skin = V.positive_scalar(skin, "skin")
    if snapshot_every is not None:
        snapshot_every = V.integer_scalar(snapshot_every, "snapshot_every", minimum=1)
        if snapshot_path is None:
            raise ValueError("snapshot_path is required with snapshot_every")
    if snapshot_path is not None:
        snapshot_path = Path(snapshot_path)
        snapshot_path.mkdir(parents=True, exist_ok=True)
    if not np.all(np.isfinite(state.positions)) or not np.all(np.isfinite(state.velocities)):
        raise ValueError("scene_or_state is not finite")
    _ensure_forces(state, skin)
    if not np.all(np.isfinite(state.acceleration)):
        raise ValueError("scene_or_state has a non-finite acceleration (a particle at the "
                         "unsoftened centre?)")
    if dt is not None:
        dt = V.positive_scalar(dt, "dt")
    elif state.dt is not None:
        dt = state.dt
    # a continuing run keeps the dt that was checked when it was chosen
    continuing = state.dt is not None and dt == state.dt
    if dt is None or not (allow_unstable or continuing):
        lim = stability_limits(state, skin=skin)
        if dt is None:
            dt = lim["dt_default"]
        elif not allow_unstable:
            if dt >= lim["dt_orbital"]:
                raise ValueError(
                    f"dt={dt:.4g} is unstable: Omega_max dt = {dt * lim['omega_max']:.3g} >= 1; "
                    f"Kepler orbits escape under KDK leapfrog from Omega dt ~ 1.05 "
                    f"(dt must be < {lim['dt_orbital']:.4g})")
            if dt > lim["dt_viscous"]:
                raise ValueError(
                    f"dt={dt:.4g} is unstable: lambda_max dt = {dt * lim['viscous_rate']:.3g} > 1, "
                    f"the KDK-predictor limit for the viscous damping rate lambda_max = "
                    f"{lim['viscous_rate']:.4g} (dt must be <= {lim['dt_viscous']:.4g})")
    state.dt = dt
    bar = _Progress(state.time, t_end, progress)
    last_path = None
    try:
        while t_end - state.time > 1e-12 * dt:
            good = state.copy()
            remaining = t_end - state.time
            if remaining <= dt * (1 + 1e-12):
                step(state, remaining)
                state.time = t_end
            else:
                step(state, dt)
                state.time = good.time + dt
            if not (np.all(np.isfinite(state.positions)) and np.all(np.isfinite(state.velocities))
                    and np.all(np.isfinite(state.acceleration))):
                path = None
                if snapshot_path is not None:
                    path = save_snapshot(good, snapshot_path / "last_good.npz")
                raise NonFiniteStateError(
                    f"state became non-finite at step {state.step} (t = {state.time:.6g}); last "
                    f"finite state t = {good.time:.6g}, step {good.step}"
                    + (f", saved to {path}" if path else "")
                    + (f"; last periodic snapshot {last_path}" if last_path else ""),
                    state=good, path=path)
            if snapshot_every is not None and state.step % snapshot_every == 0:
                last_path = save_snapshot(state, snapshot_path / f"snapshot_{state.step:08d}.npz")
            bar.update(state.time, state.step)
    finally:
        bar.close(state.time, state.step)
    if snapshot_path is not None and (snapshot_every is None or state.step % snapshot_every):
        save_snapshot(state, snapshot_path / f"snapshot_{state.step:08d}.npz")
    return state


# ----------------------------------------------------------------------------
# snapshots
# ----------------------------------------------------------------------------
_SCENE_FLOATS = ("h", "alpha", "c", "eta2", "beta", "softening", "support")
_SCENE_BOOLS = ("switch", "pressure")


def save_snapshot(state, path):
    """Write ``state`` (and everything needed to resume it) to an .npz file.

    Written to a temporary file and renamed, so an interrupted write never
    replaces a good snapshot.  Returns the path.
    """
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_suffix(".npz")
    sc = state.scene
    data = {
        "format": np.array("ringtheory.sph.snapshot/1"),
        "time": np.array(state.time),
        "step": np.array(state.step),
        "dt": np.array(np.nan if state.dt is None else state.dt),
        "positions": state.positions,
        "velocities": state.velocities,
        "masses": state.masses,
        "scene_name": np.array(sc.name),
        "scene_positions": sc.positions,
        "scene_velocities": sc.velocities,
        "scene_masses": sc.masses,
        "ring_index": sc.ring_index,
        "theta0": sc.theta0,
        "ring_radii": sc.ring_radii,
        "params_json": np.array(sc.params_json()),
    }
    for k in _SCENE_FLOATS:
        data["scene_" + k] = np.array(getattr(sc, k))
    for k in _SCENE_BOOLS:
        data["scene_" + k] = np.array(bool(getattr(sc, k)))
    if state.acceleration is not None:
        data["acceleration"] = state.acceleration
        data["density"] = state.density
    if state.pairs is not None:
        pl = state.pairs
        data.update(pairs_i=pl.i, pairs_j=pl.j, pairs_reference=pl.reference,
                    pairs_cutoff=np.array(pl.cutoff), pairs_skin=np.array(pl.skin),
                    pairs_time=np.array(pl.time), pairs_builds=np.array(pl.builds))
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, **data)
    os.replace(tmp, path)
    return path


def load_snapshot(path):
    """Read a :class:`State` written by :func:`save_snapshot`."""
    path = Path(path)
    if not path.exists():
        raise ValueError(f"path {str(path)!r} does not exist")
    with np.load(path, allow_pickle=False) as f:
        if "format" not in f or str(f["format"]) != "ringtheory.sph.snapshot/1":
            raise ValueError(f"path {str(path)!r} is not a ringtheory.sph snapshot")
        kw = {k: float(f["scene_" + k]) for k in _SCENE_FLOATS}
        kw.update({k: bool(f["scene_" + k]) for k in _SCENE_BOOLS})
        scene = Scene(str(f["scene_name"]), f["scene_positions"], f["scene_velocities"],
                      f["scene_masses"], ring_index=f["ring_index"], theta0=f["theta0"],
                      ring_radii=f["ring_radii"], params=json.loads(str(f["params_json"])), **kw)
        dt = float(f["dt"])
        pairs = None
        if "pairs_i" in f:
            pairs = PairList(i=f["pairs_i"], j=f["pairs_j"], reference=f["pairs_reference"],
                             cutoff=float(f["pairs_cutoff"]), skin=float(f["pairs_skin"]),
                             time=float(f["pairs_time"]), builds=int(f["pairs_builds"]))
        return State(time=float(f["time"]), positions=f["positions"], velocities=f["velocities"],
                     masses=f["masses"], scene=scene, step=int(f["step"]),
                     dt=None if math.isnan(dt) else dt,
                     acceleration=f["acceleration"] if "acceleration" in f else None,
                     density=f["density"] if "density" in f else None, pairs=pairs)
