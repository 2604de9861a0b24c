"""Bad input to ringtheory.sph and ``ringtheory simulate``: every case is answered.

One parametrised test per class: inputs that used to hang, inputs that gave a
silently wrong result, inputs that gave an obscure error, damaged snapshot
files, and the command line.  Each asserts the exception type and that the
message names the argument (or the file); the hang cases run under a
deadline, so a regression fails instead of blocking the suite.
"""
import contextlib
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ringtheory import sph
from ringtheory.sph.cli import main
from ringtheory.sph.neighbours import radial_drift
from ringtheory.sph.smoothing import build_adaptive_pairs

# a deadline far above what a refusal costs (it takes milliseconds plus at most
# one stability estimate of a 20-particle ring) and far below "never returns"
DEADLINE = 20


@contextlib.contextmanager
def deadline(seconds=DEADLINE):
    """Fail with TimeoutError if the block runs longer than ``seconds`` (SIGALRM)."""
    def on_alarm(signum, frame):
        raise TimeoutError(f"no answer within {seconds} s: the call hangs")

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


RING = sph.ring(20)


def _reordered(pl):
    """A copy of ``pl`` whose pairs were put out of (i, j) order after it was built."""
    new = sph.PairList(i=pl.i, j=pl.j, reference=pl.reference, cutoff=pl.cutoff, skin=pl.skin)
    new.i, new.j = pl.i[::-1].copy(), pl.j[::-1].copy()
    return new


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A short ring run with snapshots every 5 steps (38 steps in all)."""
    folder = tmp_path_factory.mktemp("run") / "snapshots"
    sph.run(RING, 1.0, progress=False, snapshot_every=5, snapshot_path=folder)
    return folder


@pytest.fixture(scope="module")
def good_snapshot(run_dir):
    return run_dir / "snapshot_00000010.npz"


def _written(path, data=b"x"):
    """``path`` after writing ``data`` to it (a file where a folder may be expected)."""
    path.write_bytes(data)
    return path


def _edited(src, dst, **changes):
    """A copy of snapshot ``src`` with entries replaced (None deletes one)."""
    with np.load(src) as f:
        data = {k: f[k] for k in f.files}
    for key, value in changes.items():
        if value is None:
            data.pop(key)
        else:
            data[key] = np.asarray(value)
    np.savez(dst, **data)
    return dst


# ---------------------------------------------------------------------------
# hangs: each must be refused, quickly
# ---------------------------------------------------------------------------
def _late_state():
    return sph.State(1e6, RING.positions, RING.velocities, RING.masses, RING)


HANGS = {
    "dt=1e-300": (lambda tmp, snap: sph.run(RING, 1.0, dt=1e-300, progress=False),
                  "dt=1e-300 is below half the float spacing"),
    # at t = 1e6 the float spacing is 1.2e-10: a dt of 1e-11 stops the clock
    "dt below half the spacing of the time": (
        lambda tmp, snap: sph.run(_late_state(), 1e6 + 1e-9, dt=1e-11, progress=False),
        "dt=1e-11 is below half the float spacing"),
    "dt needing 1e9 steps": (lambda tmp, snap: sph.run(RING, 1.0, dt=1e-9, progress=False),
                             "max_steps"),
    "t_end needing 4e10 steps": (lambda tmp, snap: sph.run(RING, 1e9, progress=False),
                                 "more than max_steps"),
    "t_end = 1e18: the default dt stops the clock": (
        lambda tmp, snap: sph.run(RING, 1e18, progress=False), "below half the float spacing"),
    "snapshot dt = 0": (lambda tmp, snap: sph.run(_edited(snap, tmp / "s.npz", dt=0.0), 2.0,
                                                  progress=False), "'dt' must be a finite number > 0"),
    "snapshot dt < 0": (lambda tmp, snap: sph.run(_edited(snap, tmp / "s.npz", dt=-0.1), 2.0,
                                                  progress=False), "'dt' must be a finite number > 0"),
    "snapshot dt = NaN after steps": (
        lambda tmp, snap: sph.run(_edited(snap, tmp / "s.npz", dt=np.nan), 2.0, progress=False),
        "'dt' is NaN"),
    "snapshot dt = inf": (lambda tmp, snap: sph.run(_edited(snap, tmp / "s.npz", dt=np.inf), 2.0,
                                                    progress=False), "'dt' must be a finite"),
    "snapshot dt not a number": (
        lambda tmp, snap: sph.run(_edited(snap, tmp / "s.npz", dt="abc"), 2.0, progress=False),
        "'dt' must be a number"),
    "snapshot dt = 100 (beyond the stability limits)": (
        lambda tmp, snap: sph.run(_edited(snap, tmp / "s.npz", dt=100.0), 200.0, progress=False),
        "dt=100 (the state's stored dt) is unstable"),
    "State(dt=100) by hand": (
        lambda tmp, snap: sph.run(sph.State(0.0, RING.positions, RING.velocities, RING.masses,
                                            RING, dt=100.0), 200.0, progress=False),
        "dt=100 (the state's stored dt) is unstable"),
    "State(dt=0) by hand": (
        lambda tmp, snap: sph.run(sph.State(0.0, RING.positions, RING.velocities, RING.masses,
                                            RING, dt=0.0), 1.0, progress=False),
        "dt must be > 0"),
}


@pytest.mark.parametrize("case", list(HANGS))
def test_would_hang_is_refused(case, tmp_path, good_snapshot):
    call, message = HANGS[case]
    with deadline(), pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        call(tmp_path, good_snapshot)


def test_clock_that_barely_advances_still_finishes():
    # control for the spacing rule: at t = 1e6 a dt of 1e-10 (> half the
    # spacing 5.8e-11) advances the clock, so the run ends
    with deadline():
        st = sph.run(_late_state(), 1e6 + 1e-9, dt=1e-10, progress=False)
    assert st.time == 1e6 + 1e-9


# ---------------------------------------------------------------------------
# silent wrong results: now a ValueError naming the argument
# ---------------------------------------------------------------------------
PL = sph.build_pairs(RING.positions, RING.support * RING.h, 0.5 * RING.h)
PHYS = RING.physics()
X, VEL, M = RING.positions, RING.velocities, RING.masses


def _scene(**kw):
    base = dict(positions=X[:2], velocities=VEL[:2], masses=M[:2], h=0.1, alpha=0.0, c=0.0,
                eta2=0.0)
    base.update(kw)
    return sph.Scene("test", **base)


SILENT = {
    "ring(switch='no')": (lambda: sph.ring(20, switch="no"), "switch must be True or False"),
    "ring(pressure='no')": (lambda: sph.ring(20, pressure="no"), "pressure must be True or False"),
    "double_ring(switch=1)": (lambda: sph.double_ring(2.0, 20, switch=1), "switch must be True"),
    "annulus(radial_velocity='no')": (lambda: sph.annulus(3, 30, radial_velocity="no"),
                                      "radial_velocity must be one of"),
    "annulus(stagger='yes')": (lambda: sph.annulus(3, 30, stagger="yes"), "stagger must be True"),
    "ring(mode_model='bad') without a mode": (lambda: sph.ring(20, mode_model="bad"), "mode_model"),
    "Scene(ring_index=[-1, -1])": (lambda: _scene(ring_index=[-1, -1]), "ring_index must be >= 0"),
    "Scene(ring_index=[0, 2])": (lambda: _scene(ring_index=[0, 2]), "ring_index leaves rings"),
    "Scene(ring_radii too short)": (lambda: _scene(ring_index=[0, 1], ring_radii=[1.0]),
                                    "ring_radii must be"),
    "Scene(switch='no')": (lambda: _scene(switch="no"), "switch must be True or False"),
    "kernel(h=0)": (lambda: sph.kernel(1.0, 0.0), "h must be > 0"),
    "kernel(h<0)": (lambda: sph.kernel(1.0, -1.0), "h must be > 0"),
    "kernel(r2<0)": (lambda: sph.kernel(-1.0, 1.0), "r2 must be >= 0"),
    "central_gravity((3, 3) positions)": (lambda: sph.central_gravity(np.ones((3, 3))),
                                          "positions must have shape"),
    "central_gravity(softening<0)": (lambda: sph.central_gravity(X, -1.0), "softening must be"),
    "build_pairs(cutoff=-1)": (lambda: sph.build_pairs(X, -1.0, 0.5), "cutoff must be > 0"),
    "build_pairs((3, 3) positions)": (lambda: sph.build_pairs(np.ones((3, 3)), 1.0, 0.5),
                                      "positions must have shape"),
    "build_pairs(skin<0)": (lambda: sph.build_pairs(X, 1.0, -0.5), "skin must be >= 0"),
    "summation_density(h=0)": (lambda: sph.summation_density(X, M, PL, 0.0), "h must be > 0"),
    "summation_density(h<0)": (lambda: sph.summation_density(X, M, PL, -RING.h), "h must be > 0"),
    "summation_density(pairs with a shorter cut-off)": (
        lambda: sph.summation_density(X, M, sph.build_pairs(X, RING.h, 0.0), RING.h),
        "pairs was built with cutoff"),
    "sph_accelerations(h=0)": (lambda: sph.sph_accelerations(X, VEL, M, PL, **{**PHYS, "h": 0.0}),
                               "h must be > 0"),
    "sph_accelerations(pairs of other positions)": (
        lambda: sph.sph_accelerations(X[:5], VEL[:5], M[:5], PL, **PHYS), "pairs holds particle"),
    "sph_accelerations((3, 3) positions)": (
        lambda: sph.sph_accelerations(np.ones((3, 3)), VEL[:3], M[:3], PL, **PHYS),
        "positions must have shape"),
    "sph_accelerations(gravity='no')": (
        lambda: sph.sph_accelerations(X, VEL, M, PL, **PHYS, gravity="no"), "gravity must be True"),
    "sph_accelerations(eta2<0)": (
        lambda: sph.sph_accelerations(X, VEL, M, PL, **{**PHYS, "eta2": -1.0}), "eta2 must be"),
    "run(progress='no')": (lambda: sph.run(RING, 0.1, progress="no"), "progress must be True"),
    "run(allow_unstable='no')": (lambda: sph.run(RING, 0.1, allow_unstable="no", progress=False),
                                 "allow_unstable must be True"),
    "energy(components='no')": (lambda: sph.energy(RING, components="no"),
                                "components must be True"),
    "eccentricities of a particle at the origin": (
        lambda: sph.eccentricities(RING.with_(positions=np.vstack([[0.0, 0.0], X[1:]]),
                                              softening=0.1)), "particle at the origin"),
    "binned_surface_density(edges and bins)": (
        lambda: sph.binned_surface_density(RING, edges=[0.5, 1.0], bins=3), "edges or bins"),
    "Scene(ring_radii too long)": (lambda: _scene(ring_radii=[1.0, 2.0]), "ring_radii must be"),
    # the speed options: threads, the pair list's velocities, its (i, j) order
    "sph_accelerations(threads=0)": (
        lambda: sph.sph_accelerations(X, VEL, M, PL, **PHYS, threads=0), "threads must be >= 1"),
    "sph_accelerations(threads=1.5)": (
        lambda: sph.sph_accelerations(X, VEL, M, PL, **PHYS, threads=1.5),
        "threads must be an integer"),
    "run(threads=0)": (lambda: sph.run(RING, 0.1, threads=0, progress=False),
                       "threads must be >= 1"),
    "build_pairs(velocities of 3 particles)": (
        lambda: sph.build_pairs(X, 1.0, 0.5, velocities=VEL[:3]), "velocities must have shape"),
    "build_pairs(NaN velocities)": (
        lambda: sph.build_pairs(X, 1.0, 0.5, velocities=np.full_like(VEL, np.nan)),
        "velocities must be finite"),
    "radial_drift((3, 3) positions)": (
        lambda: radial_drift(np.ones((3, 3)), np.ones((3, 2))), "positions must have shape"),
    "PairList(float indices)": (
        lambda: sph.PairList(i=PL.i + 0.5, j=PL.j, reference=X, cutoff=PL.cutoff, skin=PL.skin),
        "pairs.i and pairs.j must be 1-D integer arrays"),
    "sph_accelerations(pairs out of (i, j) order)": (
        lambda: sph.sph_accelerations(X, VEL, M, _reordered(PL), **PHYS), "must be sorted by i"),
    # adaptive smoothing's public functions
    "number_density(smoothing_lengths=0)": (
        lambda: sph.number_density(X, PL, 0.0), "smoothing_lengths must be > 0"),
    "number_density(smoothing_lengths of 3)": (
        lambda: sph.number_density(X, PL, np.full(3, RING.h)), "smoothing_lengths must have shape"),
    "number_density(h beyond the list)": (
        lambda: sph.number_density(X, PL, 2 * RING.h), "would miss interacting pairs"),
    "solve_smoothing_lengths(eta_h=NaN)": (
        lambda: sph.solve_smoothing_lengths(X, PL, np.full(20, RING.h), np.nan, cap=RING.h),
        "eta_h must be finite"),
    "solve_smoothing_lengths(eta_h of a lone particle)": (
        lambda: sph.solve_smoothing_lengths(X, PL, np.full(20, RING.h), 0.1, cap=RING.h),
        "eta_h must be >"),
    "solve_smoothing_lengths(cap beyond the list)": (
        lambda: sph.solve_smoothing_lengths(X, PL, np.full(20, RING.h), 1.0, cap=8 * RING.h),
        "would miss interacting pairs"),
    "adaptive_accelerations(switch='no')": (
        lambda: sph.adaptive_accelerations(X, VEL, M, PL, np.full(20, RING.h),
                                           **{**PHYS, "switch": "no"}),
        "switch must be True or False"),
    "adaptive_accelerations(NaN smoothing_lengths)": (
        lambda: sph.adaptive_accelerations(X, VEL, M, PL, np.full(20, np.nan), **PHYS),
        "smoothing_lengths must be finite"),
    "build_adaptive_pairs(skin<0)": (
        lambda: build_adaptive_pairs(X, np.full(20, RING.h), 4.0, -1.0), "skin must be >= 0"),
    "viscous_rate_bound(<a number>)": (lambda: sph.viscous_rate_bound(3.0), "must be a Scene"),
    "viscous_rate_bound(threads=0)": (lambda: sph.viscous_rate_bound(RING, threads=0),
                                      "threads must be >= 1"),
}


# G M of the central mass: every place that takes it refuses 0, < 0, NaN and inf, naming it
_BAD_GM = {"0": 0.0, "-1": -1.0, "nan": np.nan, "inf": np.inf}
_GM_TAKERS = {
    "ring": lambda gm: sph.ring(20, gm=gm),
    "double_ring": lambda gm: sph.double_ring(2.0, 20, gm=gm),
    "annulus": lambda gm: sph.annulus(3, 30, gm=gm),
    "Scene": lambda gm: _scene(gm=gm),
    "central_gravity": lambda gm: sph.central_gravity(X, gm=gm),
    "sph_accelerations": lambda gm: sph.sph_accelerations(X, VEL, M, PL, **{**PHYS, "gm": gm}),
    "adaptive_accelerations": lambda gm: sph.adaptive_accelerations(
        X, VEL, M, PL, np.full(20, RING.h), **{**PHYS, "gm": gm}),
    "build_pairs": lambda gm: sph.build_pairs(X, 1.0, 0.5, gm=gm),
    "build_adaptive_pairs": lambda gm: build_adaptive_pairs(X, np.full(20, RING.h), 4.0, 0.5,
                                                            gm=gm),
}
SILENT.update({f"{name}(gm={label})": ((lambda f=f, g=g: f(g)), "gm must be")
               for name, f in _GM_TAKERS.items() for label, g in _BAD_GM.items()})
SILENT["PairList(gm=0)"] = (
    lambda: sph.PairList(i=PL.i, j=PL.j, reference=X, cutoff=PL.cutoff, skin=PL.skin, gm=0.0),
    "pairs.gm must be > 0")
SILENT["run(a state whose pair list has another gm)"] = (
    lambda: sph.run(sph.State(0.0, X, VEL, M, RING, pairs=sph.build_pairs(
        X, RING.support * RING.h, 0.5 * RING.h, gm=4.0)), 0.1, progress=False),
    "pairs.gm must be the scene's gm")


@pytest.mark.parametrize("case", list(SILENT))
def test_silently_wrong_input_is_refused(case):
    call, message = SILENT[case]
    with pytest.raises(ValueError, match=message):
        call()


def test_validated_and_hot_path_forces_agree():
    # the public, validated force and the integrator's unchecked core are one computation
    from ringtheory.sph.forces import _sph_accelerations

    a, rho = sph.sph_accelerations(X, VEL, M, PL, **PHYS)
    b, rho_b = _sph_accelerations(X, VEL, M, PL, **PHYS)
    assert np.array_equal(a, b) and np.array_equal(rho, rho_b)


# ---------------------------------------------------------------------------
# obscure errors: now a ValueError that names the argument at fault
# ---------------------------------------------------------------------------
OBSCURE = {
    "ring(20, radius=1e-300)": (lambda tmp: sph.ring(20, radius=1e-300), "radius=1e-300"),
    "ring(radius=1e300)": (lambda tmp: sph.ring(radius=1e300), "radius=1e[+]300"),
    "ring(radius=1e200): default h too large": (lambda tmp: sph.ring(20, radius=1e200),
                                                r"h=.* \(the default 2 pi radius / n\)"),
    "ring(h=1e-300)": (lambda tmp: sph.ring(20, h=1e-300), "h=1e-300 is outside"),
    "ring(noise=1e308)": (lambda tmp: sph.ring(20, noise=1e308, seed=1), "noise=1e[+]308"),
    "annulus(r0=5)": (lambda tmp: sph.annulus(3, 30, r0=5), "r0=5.0 and l=0.025"),
    "annulus(l=1e-300)": (lambda tmp: sph.annulus(3, 30, l=1e-300), "l=1e-300"),
    "annulus(r2=1e300)": (lambda tmp: sph.annulus(3, 30, r2=1e300), "r2=1e[+]300"),
    "Scene with 0 particles": (lambda tmp: _scene(positions=np.zeros((0, 2)),
                                                  velocities=np.zeros((0, 2)), masses=np.zeros(0)),
                               "positions must hold at least one particle"),
    "Scene(name=5)": (lambda tmp: sph.Scene(5, X, VEL, M, h=0.1, alpha=0, c=0, eta2=0),
                      "name must be a string"),
    "Scene(params=5)": (lambda tmp: _scene(params=5), "params must be a dict"),
    "run(snapshot_path=<a file>)": (
        lambda tmp: sph.run(RING, 0.1, progress=False,
                            snapshot_path=_written(tmp / "f")),
        "snapshot_path .* is not a directory"),
    "save_snapshot(<a Scene>)": (lambda tmp: sph.save_snapshot(RING, tmp / "s.npz"),
                                 "state must be a ringtheory.sph.State"),
    "save_snapshot(<missing folder>)": (
        lambda tmp: sph.save_snapshot(sph.initial_state(RING), tmp / "no" / "s.npz"),
        "does not exist"),
    "stability_limits(skin=-1)": (lambda tmp: sph.stability_limits(RING, skin=-1), "skin must"),
    "stability_limits(seed='a')": (lambda tmp: sph.stability_limits(RING, seed="a"), "seed must"),
    "truncation_cost(1e300)": (lambda tmp: sph.truncation_cost(1e300), "support=1e[+]300"),
    "angular_momentum(State with 3 positions)": (
        lambda tmp: sph.angular_momentum(sph.State(0.0, X[:3], VEL, M, RING)),
        r"state_or_scene: positions must have shape \(20, 2\)"),
    "run(State with (20, 3) velocities)": (
        lambda tmp: sph.run(sph.State(0.0, X, np.zeros((20, 3)), M, RING), 1.0, progress=False),
        "velocities must have shape"),
}


@pytest.mark.parametrize("case", list(OBSCURE))
def test_obscure_error_names_the_argument(case, tmp_path):
    call, message = OBSCURE[case]
    with pytest.raises(ValueError, match=message):
        call(tmp_path)


def test_position_overflow_ends_in_non_finite_state_error_with_last_good(tmp_path):
    # velocities near the float maximum and dt = 2: the first drift overflows
    # the positions of all 20 particles (the pair list cannot be built)
    fast = RING.with_(velocities=RING.velocities * (1.5e308 / np.abs(RING.velocities).max()))
    with deadline(), pytest.raises(sph.NonFiniteStateError, match="non-finite") as info:
        sph.run(fast, 10.0, dt=2.0, allow_unstable=True, progress=False, snapshot_path=tmp_path)
    assert info.value.path == tmp_path / "last_good.npz"
    saved = sph.load_snapshot(tmp_path / "last_good.npz")
    assert saved.step == 0 and np.array_equal(saved.velocities, fast.velocities)


@pytest.mark.parametrize("smoothing", ["fixed", "adaptive"])
def test_one_velocity_that_overflows_the_pair_search_ends_in_non_finite_state_error(
        tmp_path, smoothing):
    # one particle at 1e307: its first drift is finite (~3e305) but its squared distances
    # are not, so cKDTree would fail with its own overflow message; the run reports the
    # state as non-finite instead, and keeps the last good one
    scene = sph.ring(50, noise=1e-6, seed=1, smoothing=smoothing)
    v = np.array(scene.velocities)
    v[3] = [1e307, 0.0]
    fast = scene.with_(velocities=v)
    with deadline(), pytest.raises(sph.NonFiniteStateError, match="non-finite") as info:
        sph.run(fast, 1.0, progress=False, snapshot_path=tmp_path)
    assert info.value.path == tmp_path / "last_good.npz"
    saved = sph.load_snapshot(tmp_path / "last_good.npz")
    assert saved.step == 0 and np.array_equal(saved.velocities, v)


@pytest.mark.parametrize("smoothing", ["fixed", "adaptive"])
def test_a_particle_at_the_centre_is_bad_input_not_a_non_finite_state(smoothing):
    # the other side of the start check: forces non-finite at rest too (gravity at r = 0),
    # so the positions are at fault -- ValueError, not NonFiniteStateError
    scene = sph.ring(50, noise=1e-6, seed=1, smoothing=smoothing)
    x = np.array(scene.positions)
    x[3] = [0.0, 0.0]
    with np.errstate(all="ignore"), pytest.raises(ValueError, match="non-finite acceleration"):
        sph.run(scene.with_(positions=x), 0.1, progress=False)


# ---------------------------------------------------------------------------
# damaged snapshot files: a ValueError naming the path and the fault
# ---------------------------------------------------------------------------
def _truncated(src, dst):
    raw = src.read_bytes()
    dst.write_bytes(raw[: len(raw) // 2])
    return dst


def _corrupted(src, dst):
    raw = bytearray(src.read_bytes())
    mid = len(raw) // 2
    raw[mid:mid + 64] = b"\0" * 64           # inside a member: its CRC no longer matches
    dst.write_bytes(bytes(raw))
    return dst


def _folder(path):
    path.mkdir()
    return path


def _npy(path):
    np.save(path, np.zeros(3))
    return path


DAMAGED = {
    "truncated": (_truncated, "cannot be read as an .npz archive"),
    "empty": (lambda src, dst: _written(dst, b""), "cannot be read as an .npz archive"),
    "not an archive": (lambda src, dst: _written(dst, b"hello " * 20),
                       "cannot be read as an .npz archive"),
    "corrupted member": (_corrupted, "is damaged"),
    "a directory": (lambda src, dst: _folder(dst), "is a directory"),
    "a single .npy array": (lambda src, dst: _npy(dst.with_suffix(".npy")), "single .npy array"),
    "missing key": (lambda src, dst: _edited(src, dst, masses=None), r"missing entries \['masses'\]"),
    "pair indices out of range": (
        lambda src, dst: _edited(src, dst, pairs_i=np.load(src)["pairs_i"] + 100),
        "pairs holds particle indices outside"),
    "incomplete pair list": (lambda src, dst: _edited(src, dst, pairs_j=None),
                             "pair list is incomplete"),
    "positions of another particle number": (
        lambda src, dst: _edited(src, dst, positions=np.zeros((5, 2))),
        r"positions must have shape \(20, 2\)"),
    "(20, 3) positions": (lambda src, dst: _edited(src, dst, positions=np.zeros((20, 3))),
                          r"positions must have shape \(20, 2\)"),
    "NaN velocities": (lambda src, dst: _edited(src, dst, velocities=np.full((20, 2), np.nan)),
                       "velocities must be finite"),
    "negative step": (lambda src, dst: _edited(src, dst, step=-3), "step must be an integer >= 0"),
    "boolean stored as a string": (lambda src, dst: _edited(src, dst, scene_switch="no"),
                                   "'scene_switch' must be a boolean"),
    "broken params_json": (lambda src, dst: _edited(src, dst, params_json="{bad"),
                           "'params_json' is not valid JSON"),
    "wrong pair cut-off": (lambda src, dst: _edited(src, dst, pairs_cutoff=0.01),
                           "pairs.cutoff must be the scene's support"),
    "another format": (lambda src, dst: _edited(src, dst, format="other/1"),
                       "is not a ringtheory.sph snapshot"),
    "scene with a negative mass": (
        lambda src, dst: _edited(src, dst, scene_masses=-np.load(src)["scene_masses"]),
        "its scene is invalid: masses must be > 0"),
    "scene_gm = 0": (lambda src, dst: _edited(src, dst, scene_gm=0.0),
                     "its scene is invalid: gm must be > 0"),
    "scene_gm stored as a string": (lambda src, dst: _edited(src, dst, scene_gm="one"),
                                    "'scene_gm' must be a number"),
    "pairs_gm = NaN": (lambda src, dst: _edited(src, dst, pairs_gm=np.nan),
                       "'pairs_gm' must be a finite number > 0"),
    "pairs_gm other than the scene's": (lambda src, dst: _edited(src, dst, pairs_gm=4.0),
                                        "pairs.gm must be the scene's gm"),
    "pairs_gm without a pair list": (
        lambda src, dst: _edited(src, dst, **{k: None for k in (
            "pairs_i", "pairs_j", "pairs_reference", "pairs_cutoff", "pairs_skin", "pairs_time",
            "pairs_builds", "pairs_drift")}),
        "'pairs_gm' belongs to a pair list"),
}


@pytest.mark.parametrize("case", list(DAMAGED))
def test_damaged_snapshot_names_path_and_fault(case, tmp_path, good_snapshot):
    make, message = DAMAGED[case]
    path = make(good_snapshot, tmp_path / "damaged.npz")
    with pytest.raises(ValueError, match=message) as info:
        sph.load_snapshot(path)
    assert str(path) in str(info.value)


@pytest.fixture(scope="module")
def adaptive_snapshot(tmp_path_factory):
    """A snapshot after 4 steps of a small adaptive-smoothing annulus."""
    folder = tmp_path_factory.mktemp("adaptive")
    sc = sph.annulus(3, 150, smoothing="adaptive")
    st = sph.run(sc, 0.0, progress=False)
    sph.run(st, 4.5 * st.dt, progress=False, snapshot_every=4, snapshot_path=folder)
    return folder / "snapshot_00000004.npz"


def _scaled(src, dst, **factors):
    with np.load(src) as f:
        return _edited(src, dst, **{k: f[k] * v for k, v in factors.items()})


DAMAGED_ADAPTIVE = {
    "h_values without h_rate": (lambda src, dst: _edited(src, dst, h_rate=None),
                                r"\['h_values', 'h_rate'\] must be stored together"),
    "negative h_values": (lambda src, dst: _scaled(src, dst, h_values=-1.0),
                          "h_values must be > 0"),
    "h_values of 3 particles": (lambda src, dst: _edited(src, dst, h_values=np.ones(3)),
                                r"h_values must have shape \(150\)"),
    "NaN h_rate": (lambda src, dst: _scaled(src, dst, h_rate=np.nan), "h_rate must be finite"),
    "infinite h_rate_slope": (lambda src, dst: _scaled(src, dst, h_rate_slope=np.inf),
                              "h_rate_slope must be finite"),
    "h_rate_slope of 3 particles": (lambda src, dst: _edited(src, dst, h_rate_slope=np.ones(3)),
                                    r"h_rate_slope must have shape \(150\)"),
    "h_rate_slope without h_values": (
        lambda src, dst: _edited(src, dst, h_values=None, h_rate=None),
        "'h_rate_slope' needs 'h_values' and 'h_rate'"),
    "NaN h_correction": (lambda src, dst: _scaled(src, dst, h_correction=np.nan),
                         "h_correction must be finite"),
    "h_correction of 3 particles": (lambda src, dst: _edited(src, dst, h_correction=np.ones(3)),
                                    r"h_correction must have shape \(150\)"),
    "h_correction without h_values": (
        lambda src, dst: _edited(src, dst, h_values=None, h_rate=None, h_rate_slope=None),
        "'h_correction' needs 'h_values' and 'h_rate'"),
    "eta_h without the mode": (lambda src, dst: _edited(src, dst, scene_smoothing=None),
                               "must be stored together"),
    "unknown smoothing mode": (lambda src, dst: _edited(src, dst, scene_smoothing="variable"),
                               "its scene is invalid: smoothing must be one of"),
    "eta_h of a lone particle": (lambda src, dst: _edited(src, dst, scene_eta_h=0.1),
                                 "its scene is invalid: eta_h must be >"),
    "cover without its skin factor": (lambda src, dst: _edited(src, dst, pairs_skin_factor=None),
                                      "must be stored together"),
    "pair list without a cover": (
        lambda src, dst: _edited(src, dst, pairs_cover=None, pairs_skin_factor=None),
        "has no per-particle cover"),
    "cover too small for h_values": (
        lambda src, dst: _scaled(src, dst, pairs_cover=0.5, pairs_cutoff=0.5),
        "pairs.cover does not cover support"),
    "cut-off other than the largest cover": (lambda src, dst: _scaled(src, dst, pairs_cutoff=2.0),
                                             r"pairs.cutoff must be max\(pairs.cover\)"),
    "NaN pair drift": (lambda src, dst: _edited(src, dst, pairs_drift=[np.nan, 0.0]),
                       "'pairs_drift' must be two finite numbers"),
}


@pytest.mark.parametrize("case", list(DAMAGED_ADAPTIVE))
def test_damaged_adaptive_snapshot_names_path_and_fault(case, tmp_path, adaptive_snapshot):
    make, message = DAMAGED_ADAPTIVE[case]
    path = make(adaptive_snapshot, tmp_path / "damaged.npz")
    with pytest.raises(ValueError, match=message) as info:
        sph.load_snapshot(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize("key, value, message", [
    ("h_values", np.ones(20), "'h_rate' belong to adaptive smoothing"),
    ("pairs_cover", np.ones(20), "belongs to an adaptive pair list"),
    ("pairs_drift", np.zeros(3), "'pairs_drift' must be two finite numbers"),
])
def test_fixed_snapshot_with_adaptive_entries_is_refused(key, value, message, tmp_path,
                                                         good_snapshot):
    # each with its partner entry, so that only the mismatch with the fixed scene is wrong
    extra = {"h_values": {"h_rate": np.zeros(20)}, "pairs_cover": {"pairs_skin_factor": 0.5},
             "pairs_drift": {}}[key]
    path = _edited(good_snapshot, tmp_path / "d.npz", **{key: value}, **extra)
    with pytest.raises(ValueError, match=message) as info:
        sph.load_snapshot(path)
    assert str(path) in str(info.value)


def test_an_intact_adaptive_snapshot_loads(adaptive_snapshot):
    st = sph.load_snapshot(adaptive_snapshot)
    assert st.scene.smoothing == "adaptive" and st.step == 4
    assert st.smoothing_lengths.shape == (150,) and st.pairs.cover.shape == (150,)
    assert st.h_rate_slope.shape == (150,)          # the second-order start is kept
    assert st.h_correction.shape == (150,)          # and the last solve's untaken step


def test_an_intact_snapshot_still_loads(good_snapshot):
    st = sph.load_snapshot(good_snapshot)
    assert st.step == 10 and st.dt > 0


# ---------------------------------------------------------------------------
# the command line: one line on stderr, non-zero exit, no traceback; runs never mixed
# ---------------------------------------------------------------------------
_OUT = {}


@pytest.fixture(autouse=True)
def _earlier_run(run_dir):
    # the module's run has the layout of ``simulate ring --n 20 --t-end 1
    # --snapshot-every 5 --out <run>``: <run>/snapshots/snapshot_*.npz
    _OUT["run"] = run_dir.parent


def _cli_run(tmp, name):
    """A copy, at ``tmp/name``, of the --out folder of an earlier 38-step ring run."""
    return Path(shutil.copytree(_OUT["run"], tmp / name))


def _snaps(out):
    return sorted(p.name for p in (out / "snapshots").glob("*.npz"))


CLI = {
    "--out is a file": (lambda tmp: ["ring", "--out", str(_written(tmp / "f"))],
                        "--out .* exists and is not a directory"),
    "--out below a file": (lambda tmp: ["ring", "--out", str(_written(tmp / "f") / "sub")],
                           "--out .* cannot be created"),
    "fresh run into an --out with snapshots": (
        lambda tmp: ["ring", "--n", "20", "--out", str(_cli_run(tmp, "a"))],
        "already holds 8 snapshot file"),
    "resume from an early snapshot into the same --out": (
        lambda tmp: ["ring", "--resume", str(_cli_run(tmp, "a") / "snapshots" /
                                             "snapshot_00000005.npz"),
                     "--t-end", "2", "--out", str(tmp / "a")],
        "holds snapshots beyond the resumed step 5"),
    "annulus --resume of a ring snapshot": (
        lambda tmp: ["annulus", "--resume", str(_cli_run(tmp, "a") / "snapshots" /
                                                "snapshot_00000038.npz"), "--out", str(tmp / "b")],
        "holds a 'ring' scene, not 'annulus'"),
    "--resume with scene options": (
        lambda tmp: ["ring", "--resume", str(_cli_run(tmp, "a") / "snapshots" /
                                             "snapshot_00000038.npz"), "--n", "30", "--alpha", "1",
                     "--out", str(tmp / "b")],
        "--n, --alpha would build a new scene"),
    "--resume of a truncated snapshot": (
        lambda tmp: ["ring", "--resume", str(_truncated(_cli_run(tmp, "a") / "snapshots" /
                                                        "snapshot_00000010.npz", tmp / "t.npz")),
                     "--out", str(tmp / "b")],
        "cannot be read as an .npz archive"),
    "--resume of a snapshot with dt = 0": (
        lambda tmp: ["ring", "--resume", str(_edited(_cli_run(tmp, "a") / "snapshots" /
                                                     "snapshot_00000010.npz", tmp / "z.npz",
                                                     dt=0.0)), "--t-end", "2",
                     "--out", str(tmp / "b")],
        "'dt' must be a finite number > 0"),
    "--resume of a snapshot with dt = 100": (
        lambda tmp: ["ring", "--resume", str(_edited(_cli_run(tmp, "a") / "snapshots" /
                                                     "snapshot_00000010.npz", tmp / "z.npz",
                                                     dt=100.0)), "--t-end", "200",
                     "--out", str(tmp / "b")],
        "dt=100 .* is unstable"),
    "--dt 1e-300": (lambda tmp: ["ring", "--n", "20", "--dt", "1e-300", "--out", str(tmp / "b")],
                    "below half the float spacing"),
    "--resume with --gm": (
        lambda tmp: ["ring", "--resume", str(_cli_run(tmp, "a") / "snapshots" /
                                             "snapshot_00000038.npz"), "--gm", "4",
                     "--out", str(tmp / "b")],
        "--gm would build a new scene"),
    **{f"--gm {v}": ((lambda tmp, v=v: ["annulus", "--n-rings", "3", "--n-particles", "30",
                                        "--gm", v, "--out", str(tmp / "b")]), "--gm must be")
       for v in ("0", "-1", "nan", "inf")},
}


@pytest.mark.parametrize("case", list(CLI))
def test_cli_refuses_with_one_line(case, tmp_path, capsys):
    argv = CLI[case][0](tmp_path)
    before = {p: p.stat().st_mtime_ns for p in tmp_path.rglob("*.npz")}
    capsys.readouterr()
    with deadline():
        rc = main(argv + ["--no-progress"])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert err.startswith("ringtheory simulate: ")
    assert re.search(CLI[case][1], err), err
    # a refused run touched no earlier snapshot
    assert {p: p.stat().st_mtime_ns for p in tmp_path.rglob("*.npz")} == before


def test_cli_continues_from_the_latest_snapshot_in_its_own_out(tmp_path):
    out = _cli_run(tmp_path, "a")
    old = _snaps(out)
    assert main(["ring", "--resume", str(out / "snapshots" / old[-1]), "--t-end", "1.5",
                 "--snapshot-every", "5", "--out", str(out), "--no-progress"]) == 0
    new = _snaps(out)
    assert new[:len(old)] == old and len(new) > len(old)      # only later steps added
    assert all(int(n[9:17]) > int(old[-1][9:17]) for n in new[len(old):])


def test_cli_entry_point_prints_no_traceback(tmp_path):
    # through the real ``python -m ringtheory`` entry point
    target = tmp_path / "f"
    target.write_text("x")
    out = subprocess.run([sys.executable, "-m", "ringtheory", "simulate", "ring", "--out",
                          str(target), "--no-progress"], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr and "exists and is not a directory" in out.stderr
