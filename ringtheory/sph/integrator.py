"""Time integration: KDK leapfrog with a velocity predictor, and ``run``.

The equations of motion are the paper's (3)-(4) in Cartesian form,
``dv/dt = -gm x/|x|^3 + F`` (G M = the scene's ``gm``, default 1, optional softening)
with F the SPH viscous
force of section 2 (:mod:`.forces`).

The scheme (second order for velocity-dependent forces, as in Phantom or
Gadget's predictor): with ``a_n = a(x_n, v*_n)`` kept from the previous step,

Design notes: ``docs/design/sph_integrator.rst``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import _validation as V
from .._progress import Progress
from ..model import _kepler_frequency
from . import _checks as C
from .forces import _sph_accelerations
from .neighbours import _build_pairs
from .smoothing import _adaptive_step_forces
from .snapshots import _as_state, load_snapshot, save_snapshot
from .stability import (
    STEPS_PER_ORBIT,
    _viscous_limit,
    _viscous_rate_bound,
    quick_limits,
    stability_limits,
)
from .state import DEFAULT_SKIN, State, _check_state, _ensure_forces, initial_state

__all__ = [
    "NonFiniteStateError",
    "UnstableStepError",
    "run",
    "step",
    "DEFAULT_SKIN",
    "STEPS_PER_ORBIT",
    "MAX_STEPS",
    # defined in .state / .stability / .snapshots, importable from here as before
    "State",
    "initial_state",
    "stability_limits",
    "save_snapshot",
    "load_snapshot",
]


#: Default most steps one call of :func:`run` may take (a guard against a dt that
#: would never finish: 1e8 steps of even a 20-particle ring take about 2 hours).
MAX_STEPS = 10 ** 8


class UnstableStepError(ValueError):
    """A run's dt has become unstable on the way (the orbit of the innermost particle or
    the viscous rate outgrew it).  ``.state`` is the state where that was found (still
    finite), ``.path`` its snapshot (with ``snapshot_path``), ``.time`` its time.

    Examples
    --------
    >>> from ringtheory.sph import UnstableStepError
    >>> err = UnstableStepError("dt beyond the orbital limit")
    >>> isinstance(err, ValueError), err.state
    (True, None)
    """

    def __init__(self, message, state=None, path=None):
        super().__init__(message)
        self.state = state
        self.path = path
        self.time = None if state is None else state.time


class NonFiniteStateError(RuntimeError):
    """The state became NaN/inf; ``.state`` is the last finite state, ``.path`` its snapshot.

    Examples
    --------
    >>> from ringtheory.sph import NonFiniteStateError
    >>> err = NonFiniteStateError("positions became NaN", path="last_good.npz")
    >>> isinstance(err, RuntimeError), err.path
    (True, 'last_good.npz')
    """

    def __init__(self, message, state=None, path=None):
        super().__init__(message)
        self.state = state
        self.path = path


#: largest coordinate a step accepts: beyond it the squared separations of the pair search
#: overflow (e.g. a velocity of 1e307), and the step reports the state as non-finite
POSITION_LIMIT = 1e150


def step(state, dt, skin=DEFAULT_SKIN, threads=None):
    """Advance ``state`` in place by one KDK-predictor step of length ``dt``.

    ``state.time`` is left to the caller (``run`` sets it so that the time
    of a resumed run is bit-identical).  ``threads``: see
    :func:`~.forces.sph_accelerations` (the result does not depend on it).
    No input checks (``run`` makes them once); positions that overflow leave
    the force NaN for ``run`` to report.

    Examples
    --------
    >>> from ringtheory import sph
    >>> from ringtheory.sph.integrator import step
    >>> state = sph.initial_state(sph.ring(20))
    >>> step(state, 0.01)
    >>> state.step, state.time                   # the clock is left to the caller
    (1, 0.0)
    """
    sc = state.scene
    _ensure_forces(state, skin, threads)
    a = state.acceleration
    half = 0.5 * dt
    v_half = state.velocities + half * a
    x = state.positions + dt * v_half
    v_pred = v_half + half * a
    pl = state.pairs
    t_new = state.time + dt
    if not np.abs(x).max(initial=0.0) < POSITION_LIMIT:     # NaN fails the test too
        # an overflow: no pair list can be built (past POSITION_LIMIT the pair search's
        # squared distances overflow, and cKDTree fails with its own message); the
        # caller sees the non-finite state
        state.positions, state.velocities = x, v_half
        state.acceleration = np.full_like(a, np.nan)
        state.step += 1
        return
    if sc.smoothing == "adaptive":
        pl, a_new, rho = _adaptive_step_forces(state, x, v_pred, t_new, dt, threads)
    else:
        if not pl.valid_for(x, t_new):
            pl = _build_pairs(x, sc.support * sc.h, pl.skin, t_new, builds=pl.builds + 1,
                              velocities=v_pred, gm=sc.gm)
        a_new, rho = _sph_accelerations(x, v_pred, state.masses, pl, **sc.physics(),
                                        threads=threads)
    state.positions = x
    state.velocities = v_half + half * a_new
    state.acceleration = a_new
    state.density = rho
    state.pairs = pl
    state.step += 1


#: Adaptive smoothing: the viscous limit is measured again when the smallest
#: h_i falls below this fraction of its value at the last check (the viscous
#: rate grows as 1/h^2; the default dt is half the limit, so h_min can fall
#: to ~0.7 of its checked value before the step is unstable).
RECHECK_FRACTION = 0.85


#: Every this many steps the innermost particle's orbital limit is checked again
#: (particles stripped from a broken ring can spiral inwards), and, with fixed h,
#: the one-pass bound on lambda_max is computed
#: again (about one force evaluation, so ~1.5 % of the run); only if it no
#: longer proves dt stable is the Lanczos estimate made, and a dt beyond the
#: limit stops the run.  The bound grows as the annulus spreads (68.3 at t = 0,
#: 99.8 at t = 3 on the paper's annulus), and the default dt is 2/3 of
#: 1 / bound(0).
RECHECK_STEPS = 64


def _unstable(state, snapshot_path, message):
    """Stop the run: an :class:`UnstableStepError`, the state kept as a snapshot."""
    path = None
    if snapshot_path is not None:
        path = save_snapshot(state, snapshot_path / f"snapshot_{state.step:08d}.npz")
    raise UnstableStepError(
        message + (f"; state saved to {path}, resume it with a smaller dt" if path else ""),
        state=state, path=path)


def _recheck_viscous_limit(state, dt, allow_unstable, snapshot_path, cause):
    """Measure the viscous limit again (``cause`` says why); stop, keeping a
    snapshot, if dt now exceeds it."""
    if allow_unstable:
        return
    # (the Lanczos estimate alone: the bound that asked for it is known, and the
    # state is the run's own, checked at its start)
    lam, dt_visc = _viscous_limit(state)
    if dt > dt_visc:
        _unstable(state, snapshot_path,
                  f"dt={dt:.4g} became unstable at t = {state.time:.6g}: {cause}, and lambda_max "
                  f"dt = {dt * lam:.3g} > 1 (dt must be <= {dt_visc:.4g})")


def _recheck_orbital_limit(state, dt, snapshot_path):
    """Stop the run if the innermost particle's orbit has become too short for dt
    (``Omega_max dt >= 1``, the limit :func:`run` refuses at the start)."""
    x = state.positions
    r2 = x[:, 0] * x[:, 0] + x[:, 1] * x[:, 1] + state.scene.softening ** 2
    r_min = float(np.sqrt(r2.min()))
    gm = state.scene.gm
    if r_min > 0 and dt * _kepler_frequency(r_min, gm) < 1.0:
        return
    omega_dt = dt * _kepler_frequency(r_min, gm) if r_min > 0 else np.inf
    _unstable(state, snapshot_path,
              f"dt={dt:.4g} became unstable at t = {state.time:.6g}: a particle has moved in to "
              f"r = {r_min:.4g}, where Omega dt = {omega_dt:.3g}"
              f" >= 1 (Kepler orbits escape under KDK leapfrog from Omega dt ~ 1.05)")


def _non_finite_start(state, skin, threads, snapshot_path):
    """Raise for a non-finite a(x, v) at the start of a run.

    At rest (the same positions, v = 0) the forces finite: the velocities overflow the
    viscous terms (one particle at 1e307, say), a non-finite state as after a step, so
    :class:`NonFiniteStateError` with the given state saved as ``last_good.npz``.
    Otherwise the positions are at fault: ``ValueError``.
    """
    still = state.copy()
    still.velocities = np.zeros_like(still.velocities)
    still.acceleration = still.density = still.pairs = None
    still.h_rate = still.h_rate_slope = still.h_correction = None
    with np.errstate(all="ignore"):
        _ensure_forces(still, skin, threads)
    if not np.all(np.isfinite(still.acceleration)):
        raise ValueError("scene_or_state has a non-finite acceleration (a particle at the "
                         "unsoftened centre, or two at one point with eta2 = 0?)")
    path = None
    if snapshot_path is not None:
        good = state.copy()
        good.acceleration = good.density = None      # the velocities' a(x, v) overflowed
        path = save_snapshot(good, snapshot_path / "last_good.npz")
    raise NonFiniteStateError(
        f"the velocities overflow the forces at step {state.step} (t = {state.time:.6g}): "
        f"|v| up to {float(np.abs(state.velocities).max()):.3g}, a(x, v) non-finite, a(x, 0) "
        "finite" + (f"; state saved to {path}" if path else ""), state=state, path=path)


def run(scene_or_state, t_end, *, dt=None, progress=True, snapshot_every=None,
        snapshot_path=None, skin=DEFAULT_SKIN, allow_unstable=False, max_steps=MAX_STEPS,
        threads=None):
    """Integrate a scene (or continue a state / snapshot) to time ``t_end``.

    Parameters
    ----------
    scene_or_state : Scene, State, or path of a snapshot .npz
    t_end : float
        Absolute end time (code units; one orbit at r is ``2 pi r^1.5 / sqrt(gm)``).
    dt : float, optional
        Fixed step.  Default: the state's dt if it has one (a resumed run),
        else ``min(2 pi r_min^1.5 / (200 sqrt(gm)), (2/3) / bound)`` (see the module
        docstring).  The last step is shortened to land on ``t_end``.  The dt
        is checked against the stability limits (accepted at once if the
        one-pass bound proves it stable, else checked by
        :func:`stability_limits` and refused beyond them), also a dt read
        from a snapshot or set on a State by hand; only a state returned by
        ``run`` continues with its checked dt unchecked.  A dt so small that
        the clock would stop (below half the float spacing of the times
        reached) is refused.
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
    max_steps : int
        Refuse a run that would take more steps than this (default
        :data:`MAX_STEPS`), rather than run for ever.
    threads : int, optional
        Threads for the force's pair chunks (default
        :data:`~._threads.DEFAULT_THREADS`); the run is the same bit for bit with any number.

    Returns
    -------
    State
        ``time``, ``positions`` (n, 2), ``velocities`` (n, 2), ``masses`` (n,),
        ``scene`` and the integrator's internal state.

    Raises
    ------
    ValueError
        Bad arguments, or a dt the scheme cannot integrate stably.
    UnstableStepError
        (a ValueError) The dt became unstable during the run; the state then is
        attached and, with ``snapshot_path``, saved.
    NonFiniteStateError
        The state became non-finite; the last finite state is attached and,
        with ``snapshot_path``, saved as ``last_good.npz`` (earlier snapshots kept).

    Examples
    --------
    >>> from ringtheory import sph
    >>> scene = sph.ring(20)
    >>> state = sph.run(scene, 0.5, progress=False)
    >>> state.time, state.step
    (0.5, 19)
    >>> bool(abs(sph.angular_momentum(state) - sph.angular_momentum(scene)) < 1e-12)
    True
    """
    state = _check_state(_as_state(scene_or_state))
    t_end = V.finite_scalar(t_end, "t_end")
    if t_end < state.time:
        raise ValueError(f"t_end must be >= the state's time {state.time}, got {t_end}")
    skin = V.positive_scalar(skin, "skin")
    progress = C.boolean(progress, "progress")
    allow_unstable = C.boolean(allow_unstable, "allow_unstable")
    max_steps = V.integer_scalar(max_steps, "max_steps", minimum=1)
    if threads is not None:
        threads = V.integer_scalar(threads, "threads", minimum=1)
    if snapshot_every is not None:
        snapshot_every = V.integer_scalar(snapshot_every, "snapshot_every", minimum=1)
        if snapshot_path is None:
            raise ValueError("snapshot_path is required with snapshot_every")
    if snapshot_path is not None:
        snapshot_path = Path(snapshot_path)
        if snapshot_path.exists() and not snapshot_path.is_dir():
            raise ValueError(f"snapshot_path {str(snapshot_path)!r} exists and is not a directory")
        try:
            snapshot_path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ValueError(f"snapshot_path {str(snapshot_path)!r} cannot be created: "
                             f"{exc.strerror or exc}") from None
    _ensure_forces(state, skin, threads)
    if not np.all(np.isfinite(state.acceleration)):
        _non_finite_start(state, skin, threads, snapshot_path)
    if dt is not None:
        dt = V.positive_scalar(dt, "dt")
    elif state.dt is not None:
        dt = state.dt
    if dt is not None:
        _check_clock(dt, state.time, t_end, max_steps)
    # only a dt that a run has checked continues unchecked
    continuing = state._checked_dt is not None and dt == state._checked_dt
    if dt is None or not (allow_unstable or continuing):
        # the rigorous bound first (one pass over the pairs): it sets the
        # default and accepts any dt it proves stable; only a dt beyond it
        # needs the Lanczos estimate to be accepted or refused
        dt_default, dt_safe, omega_max = quick_limits(state, threads)
        if dt is None:
            dt = dt_default
            _check_clock(dt, state.time, t_end, max_steps)
        elif not allow_unstable and not (dt <= dt_safe and dt * omega_max < 1.0):
            lim = stability_limits(state, skin=skin)
            source = "" if dt != state.dt else " (the state's stored dt)"
            if dt >= lim["dt_orbital"]:
                raise ValueError(
                    f"dt={dt:.4g}{source} is unstable: Omega_max dt = {dt * lim['omega_max']:.3g} "
                    f">= 1; Kepler orbits escape under KDK leapfrog from Omega dt ~ 1.05 "
                    f"(dt must be < {lim['dt_orbital']:.4g})")
            if dt > lim["dt_viscous"]:
                raise ValueError(
                    f"dt={dt:.4g}{source} is unstable: lambda_max dt = "
                    f"{dt * lim['viscous_rate']:.3g} > 1, the KDK-predictor limit for the viscous "
                    f"damping rate lambda_max = {lim['viscous_rate']:.4g} (dt must be <= "
                    f"{lim['dt_viscous']:.4g})")
        if not allow_unstable:
            state._checked_dt = dt
    state.dt = dt
    adaptive = state.scene.smoothing == "adaptive"
    h_checked = float(np.min(state.h_values)) if adaptive else None
    bar = Progress(state.time, t_end, progress)
    last_path = None
    try:
        while t_end - state.time > 1e-12 * dt:
            good = state.copy()
            if not state.time + dt > state.time:     # guarded by _check_clock; never loop for ever
                raise ValueError(f"dt={dt!r} no longer advances the time t = {state.time!r}")
            remaining = t_end - state.time
            if remaining <= dt * (1 + 1e-12):
                step(state, remaining, threads=threads)
                state.time = t_end
            else:
                step(state, dt, threads=threads)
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
            if adaptive and float(np.min(state.h_values)) < RECHECK_FRACTION * h_checked:
                _recheck_viscous_limit(state, dt, allow_unstable, snapshot_path,
                                       f"the smallest adaptive h_i fell to "
                                       f"{float(np.min(state.h_values)):.4g}")
                h_checked = float(np.min(state.h_values))
            elif not adaptive and not allow_unstable and state.step % RECHECK_STEPS == 0:
                bound = _viscous_rate_bound(state, threads)
                if dt * bound > 1.0:
                    _recheck_viscous_limit(state, dt, allow_unstable, snapshot_path,
                                           f"the bound on the viscous rate grew to {bound:.4g}")
            if not allow_unstable and state.step % RECHECK_STEPS == 0:
                _recheck_orbital_limit(state, dt, snapshot_path)
            if snapshot_every is not None and state.step % snapshot_every == 0:
                last_path = save_snapshot(state, snapshot_path / f"snapshot_{state.step:08d}.npz")
            bar.update(state.time, state.step)
    finally:
        bar.close(state.time, state.step)
    if snapshot_path is not None and (snapshot_every is None or state.step % snapshot_every):
        save_snapshot(state, snapshot_path / f"snapshot_{state.step:08d}.npz")
    return state


def _check_clock(dt, t0, t1, max_steps):
    """Refuse a dt with which the run from t0 to t1 would never end."""
    t_hi = max(abs(t0), abs(t1))
    if not t_hi + dt > t_hi:
        raise ValueError(f"dt={dt!r} is below half the float spacing of the time t = {t_hi!r} "
                         f"({np.spacing(t_hi) / 2:.3g}): the clock would stop while the steps go "
                         f"on (dt must be > {np.spacing(t_hi) / 2:.3g})")
    steps = (t1 - t0) / dt
    if steps > max_steps:
        raise ValueError(f"dt={dt!r} needs {steps:.3g} steps from t = {t0!r} to t_end = {t1!r}, "
                         f"more than max_steps = {max_steps}: use a larger dt (or max_steps)")
