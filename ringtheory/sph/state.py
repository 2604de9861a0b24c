"""The state of an SPH run: positions, velocities and what the next step needs.

A :class:`State` carries everything the next step of the integrator
(:mod:`.integrator`) needs: the kept acceleration ``a_n`` (from the
*predicted* velocity, which the final velocity cannot reproduce), the pair
list with its reference positions, the step number and dt.  Snapshots
(:mod:`.snapshots`) store all of it, so a resumed run repeats the
uninterrupted one bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .. import _validation as V
from . import _checks as C
from .forces import _sph_accelerations
from .neighbours import PairList, _build_pairs, _check_pair_list
from .scenes import Scene

__all__ = ["State", "initial_state", "DEFAULT_SKIN"]

#: Pair-list skin in units of h.
DEFAULT_SKIN = 0.5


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
    h_values : (n,) array or None
        Adaptive smoothing only: the solved h_i at this time (None in fixed
        mode; read :attr:`smoothing_lengths` instead).
    h_rate : (n,) array or None
        Adaptive smoothing only: ``d ln h_i / dt`` from the last force
        evaluation (starts the next h solve; kept for bit-identical resumes).
    h_rate_slope : (n,) array or None
        Adaptive smoothing only: the change of ``h_rate`` over the last step per
        unit time (the second-order term of the next solve's start; None before
        a first step, when the start is first order).
    h_correction : (n,) array or None
        Adaptive smoothing only: the Newton step in ``ln h_i`` that the last solve
        left untaken (its accepted residual, to within the tolerance); the next
        solve's start adds it, so a residual is not carried from step to step.
        None before a first solve, or in a snapshot from before it.
    h_iterations : int
        Evaluations of n_i that the last h solve took (0 in fixed mode).

    Examples
    --------
    >>> from ringtheory import sph
    >>> state = sph.run(sph.ring(20), 0.1, progress=False)
    >>> state.time, state.positions.shape, state.smoothing_lengths.shape
    (0.1, (20, 2), (20,))
    >>> state.scene.name
    'ring'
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
    h_values: np.ndarray = None
    h_rate: np.ndarray = None
    h_rate_slope: np.ndarray = None
    h_correction: np.ndarray = None
    h_iterations: int = 0
    # the dt that a run checked against the stability limits; not saved in
    # snapshots, so the dt of a loaded or hand-made state is checked again
    _checked_dt: float = field(default=None, init=False, repr=False)

    # the scene's parameters, for convenience
    @property
    def n(self):
        return len(self.masses)

    @property
    def h(self):
        return self.scene.h

    @property
    def smoothing_lengths(self):
        """Per-particle smoothing lengths h_i, shape (n,) (the scene's h in fixed mode;
        before the first force evaluation of an adaptive run, also the scene's h)."""
        if self.h_values is None:
            return np.full(self.n, self.scene.h)
        return np.array(self.h_values, copy=True)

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
        cp = lambda a: None if a is None else np.array(a, copy=True)  # noqa: E731
        new = replace(self, positions=cp(self.positions), velocities=cp(self.velocities),
                      acceleration=cp(self.acceleration), density=cp(self.density),
                      h_values=cp(self.h_values), h_rate=cp(self.h_rate),
                      h_rate_slope=cp(self.h_rate_slope), h_correction=cp(self.h_correction))
        new._checked_dt = self._checked_dt
        return new


def initial_state(scene):
    """The :class:`State` at t = 0 of a :class:`Scene` (no step taken yet).

    Examples
    --------
    >>> from ringtheory import sph
    >>> state = sph.initial_state(sph.ring(20))
    >>> state.time, state.step, state.pairs is None
    (0.0, 0, True)
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a ringtheory.sph.Scene, got {type(scene).__name__}")
    return State(time=0.0, positions=np.array(scene.positions), velocities=np.array(scene.velocities),
                 masses=np.array(scene.masses), scene=scene)


def _ensure_forces(state, skin, threads=None):
    """Build the pair list and a(x, v) if the state has none yet (in place)."""
    sc = state.scene
    if sc.smoothing == "adaptive":
        from .smoothing import _ensure_adaptive

        _ensure_adaptive(state, skin, threads)
        return
    if state.pairs is None:
        state.pairs = _build_pairs(state.positions, sc.support * sc.h, skin * sc.h, state.time,
                                   velocities=state.velocities, gm=sc.gm)
    if state.acceleration is None:
        # the viscous rate bound from the same pass: run() sets the default dt from it
        state.acceleration, state.density, bound = _sph_accelerations(
            state.positions, state.velocities, state.masses, state.pairs, **sc.physics(),
            threads=threads, rate_bound=True)
        if bound is not None:
            state._rate_bound = ((state.step, state.time), bound)


def _check_state(state, name="scene_or_state"):
    """Raise ``ValueError`` (message starting with ``name``) unless ``state`` is consistent.

    Checks what a step relies on: shapes agree with the scene's particle
    number, arrays are finite, masses and densities positive, ``dt`` (if set)
    finite and > 0, a kept acceleration comes with its density, and the
    pair list addresses these particles with the scene's cut-off and gm.  Costs
    O(n + pairs), once per call of a public function (never per step).
    """
    def bad(what):
        return ValueError(f"{name}: {what}")

    if not isinstance(state, State):
        raise bad(f"must be a State, got {type(state).__name__}")
    if not isinstance(state.scene, Scene):
        raise bad(f"scene must be a ringtheory.sph.Scene, got {type(state.scene).__name__}")
    n = state.scene.n
    try:
        V.finite_scalar(state.time, "time")
        if isinstance(state.step, bool) or not isinstance(state.step, (int, np.integer)) \
                or state.step < 0:
            raise ValueError(f"step must be an integer >= 0, got {state.step!r}")
        C.particle_positions(state.positions, "positions", n)
        C.particle_positions(state.velocities, "velocities", n)
        V.check_shape(V.as_positive(state.masses, "masses"), "masses", (n,))
        if state.dt is not None:
            V.positive_scalar(state.dt, "dt")
        if state.acceleration is not None:
            # (without an acceleration both are recomputed, the density too)
            if state.density is None:
                raise ValueError("density must be set when acceleration is")
            V.check_shape(np.asarray(state.acceleration), "acceleration", (n, 2))
            V.check_shape(V.as_positive(state.density, "density"), "density", (n,))
        adaptive = state.scene.smoothing == "adaptive"
        if (state.h_values is not None or state.h_rate is not None
                or state.h_rate_slope is not None or state.h_correction is not None):
            if not adaptive:
                raise ValueError("h_values, h_rate, h_rate_slope and h_correction must be None "
                                 "with smoothing='fixed' (the smoothing lengths are the "
                                 "scene's h)")
            if state.h_values is not None:
                V.check_shape(V.as_positive(state.h_values, "h_values"), "h_values", (n,))
            if state.h_rate is not None:
                V.check_shape(V.as_finite(state.h_rate, "h_rate"), "h_rate", (n,))
            if state.h_rate_slope is not None:
                V.check_shape(V.as_finite(state.h_rate_slope, "h_rate_slope"), "h_rate_slope",
                              (n,))
            if state.h_correction is not None:
                V.check_shape(V.as_finite(state.h_correction, "h_correction"), "h_correction",
                              (n,))
        if state.pairs is not None:
            pl = _check_pair_list(state.pairs, n)
            V.nonnegative_scalar(pl.skin, "pairs.skin")
            V.finite_scalar(pl.time, "pairs.time")
            if not all(np.isfinite(pl.drift)):
                raise ValueError(f"pairs.drift must be finite, got {pl.drift!r}")
            from .smoothing import AdaptivePairList

            kept = isinstance(pl, AdaptivePairList) if adaptive else True
            if kept and V.positive_scalar(pl.gm, "pairs.gm") != state.scene.gm:
                # (the list's model rotates at the wrong Omega: it would miss pairs)
                raise ValueError(f"pairs.gm must be the scene's gm = {state.scene.gm!r} (its "
                                 f"validity model follows the Kepler rotation), got {pl.gm!r}")
            if adaptive and isinstance(pl, AdaptivePairList):
                _check_adaptive_pairs(pl, state, n)
            elif not adaptive:
                # (an adaptive state with a fixed-h list gets a new list on its first step)
                cut = state.scene.support * state.scene.h
                if not abs(V.positive_scalar(pl.cutoff, "pairs.cutoff") - cut) <= 1e-12 * cut:
                    raise ValueError(f"pairs.cutoff must be the scene's support * h = {cut!r}, "
                                     f"got {pl.cutoff!r}")
    except ValueError as exc:
        raise bad(str(exc)) from None
    return state


def _check_adaptive_pairs(pl, state, n):
    """The per-particle cover of an adaptive pair list: shape (n,), finite and > 0,
    ``cutoff = max(cover)``, and wide enough for the state's h_i."""
    cover = V.check_shape(V.as_positive(pl.cover, "pairs.cover"), "pairs.cover", (n,))
    V.nonnegative_scalar(pl.skin_factor, "pairs.skin_factor")
    top = float(cover.max())
    if not abs(V.positive_scalar(pl.cutoff, "pairs.cutoff") - top) <= 1e-12 * top:
        raise ValueError(f"pairs.cutoff must be max(pairs.cover) = {top!r}, got {pl.cutoff!r}")
    if state.h_values is not None:
        need = state.scene.support * np.asarray(state.h_values, dtype=float)
        if not np.all(need <= cover * (1 + 1e-12)):
            k = int(np.argmax(need - cover))
            raise ValueError(f"pairs.cover does not cover support * h_values (particle {k}: "
                             f"{cover[k]:.6g} < {need[k]:.6g}): the list would miss pairs")

