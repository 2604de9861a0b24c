"""Time integration: KDK leapfrog with a velocity predictor, and ``run``.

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

Stability (:mod:`.stability`): the viscous part is stable exactly for
``dt <= 1 / lambda_max`` and Kepler orbits stay bound for ``dt < 1 / Omega_max``;
:func:`run` refuses a dt beyond either limit (such a dt is also useless for
accuracy: at ``Omega dt = 1`` the radius wanders by 40 %).  The default dt
(``dt=None``) is fixed for the run:
``dt = min(2 pi r_min^{3/2} / 200, (2/3) / bound)`` with ``bound >= lambda_max``
the one-pass bound of :func:`~.stability.viscous_rate_bound` (about
``0.5 / lambda_max`` on the paper's annulus).  A requested dt the bound
proves stable is accepted without the Lanczos estimate; any other is checked
by it and refused beyond the limits.

Resume.  A :class:`~.state.State` carries everything the next step needs and
snapshots (:mod:`.snapshots`) store all of it, so a resumed run repeats the
uninterrupted one bit for bit.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import _validation as V
from .._progress import Progress
from .forces import sph_accelerations
from .neighbours import build_pairs
from .snapshots import _as_state, load_snapshot, save_snapshot
from .stability import STEPS_PER_ORBIT, quick_limits, stability_limits
from .state import DEFAULT_SKIN, State, _ensure_forces, initial_state

__all__ = [
    "NonFiniteStateError",
    "run",
    "step",
    "DEFAULT_SKIN",
    "STEPS_PER_ORBIT",
    # defined in .state / .stability / .snapshots, importable from here as before
    "State",
    "initial_state",
    "stability_limits",
    "save_snapshot",
    "load_snapshot",
]


class NonFiniteStateError(RuntimeError):
    """The state became NaN/inf; ``.state`` is the last finite state, ``.path`` its snapshot."""

    def __init__(self, message, state=None, path=None):
        super().__init__(message)
        self.state = state
        self.path = path


def step(state, dt, skin=DEFAULT_SKIN, threads=None):
    """Advance ``state`` in place by one KDK-predictor step of length ``dt``.

    ``state.time`` is left to the caller (``run`` sets it so that the time
    of a resumed run is bit-identical).  ``threads``: see
    :func:`~.forces.sph_accelerations` (the result does not depend on it).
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
    if not pl.valid_for(x, t_new):
        pl = build_pairs(x, sc.support * sc.h, pl.skin, t_new, builds=pl.builds + 1,
                         velocities=v_pred)
    a_new, rho = sph_accelerations(x, v_pred, state.masses, pl, **sc.physics(), threads=threads)
    state.positions = x
    state.velocities = v_half + half * a_new
    state.acceleration = a_new
    state.density = rho
    state.pairs = pl
    state.step += 1


def run(scene_or_state, t_end, *, dt=None, progress=True, snapshot_every=None,
        snapshot_path=None, skin=DEFAULT_SKIN, allow_unstable=False, threads=None):
    """Integrate a scene (or continue a state / snapshot) to time ``t_end``.

    Parameters
    ----------
    scene_or_state : Scene, State, or path of a snapshot .npz
    t_end : float
        Absolute end time (code units; one orbit at r is ``2 pi r^1.5``).
    dt : float, optional
        Fixed step.  Default: the state's dt if it has one (a resumed run),
        else ``min(2 pi r_min^1.5 / 200, (2/3) / bound)`` (see the module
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
    threads : int, optional
        Threads for the force's pair chunks (default
        :data:`~.forces.DEFAULT_THREADS`); the run is the same bit for bit with any number.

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
    _ensure_forces(state, skin, threads)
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
        # the rigorous bound first (one pass over the pairs): it sets the
        # default and accepts any dt it proves stable; only a dt beyond it
        # needs the Lanczos estimate to be accepted or refused
        dt_default, dt_safe, omega_max = quick_limits(state, threads)
        if dt is None:
            dt = dt_default
        elif not allow_unstable and not (dt <= dt_safe and dt * omega_max < 1.0):
            lim = stability_limits(state, skin=skin)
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
    bar = Progress(state.time, t_end, progress)
    last_path = None
    try:
        while t_end - state.time > 1e-12 * dt:
            good = state.copy()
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
            if snapshot_every is not None and state.step % snapshot_every == 0:
                last_path = save_snapshot(state, snapshot_path / f"snapshot_{state.step:08d}.npz")
            bar.update(state.time, state.step)
    finally:
        bar.close(state.time, state.step)
    if snapshot_path is not None and (snapshot_every is None or state.step % snapshot_every):
        save_snapshot(state, snapshot_path / f"snapshot_{state.step:08d}.npz")
    return state
