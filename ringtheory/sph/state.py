"""The state of an SPH run: positions, velocities and what the next step needs.

A :class:`State` carries everything the next step of the integrator
(:mod:`.integrator`) needs: the kept acceleration ``a_n`` (from the
*predicted* velocity, which the final velocity cannot reproduce), the pair
list with its reference positions, the step number and dt.  Snapshots
(:mod:`.snapshots`) store all of it, so a resumed run repeats the
uninterrupted one bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .forces import sph_accelerations
from .neighbours import PairList, build_pairs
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
    h_iterations : int
        Evaluations of n_i that the last h solve took (0 in fixed mode).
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
    h_iterations: int = 0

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
        return replace(self, positions=cp(self.positions), velocities=cp(self.velocities),
                       acceleration=cp(self.acceleration), density=cp(self.density),
                       h_values=cp(self.h_values), h_rate=cp(self.h_rate))


def initial_state(scene):
    """The :class:`State` at t = 0 of a :class:`Scene` (no step taken yet)."""
    if not isinstance(scene, Scene):
        raise ValueError(f"scene must be a ringtheory.sph.Scene, got {type(scene).__name__}")
    return State(time=0.0, positions=np.array(scene.positions), velocities=np.array(scene.velocities),
                 masses=np.array(scene.masses), scene=scene)


def _ensure_forces(state, skin, threads=None):
    """Build the pair list and a(x, v) if the state has none yet (in place)."""
    sc = state.scene
    if sc.smoothing == "adaptive":
        from .smoothing import ensure_adaptive

        ensure_adaptive(state, skin)
        return
    if state.pairs is None:
        state.pairs = build_pairs(state.positions, sc.support * sc.h, skin * sc.h, state.time,
                                  velocities=state.velocities)
    if state.acceleration is None:
        state.acceleration, state.density = sph_accelerations(
            state.positions, state.velocities, state.masses, state.pairs, **sc.physics(),
            threads=threads)
