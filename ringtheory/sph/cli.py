"""``ringtheory simulate SCENE [options]``: run a scene, write snapshots (.npz) and a PNG.

The scenes, their options and their defaults come from the scene registry,
:data:`ringtheory.sph.scenes.REGISTRY` (``ring``, ``double_ring``, ``annulus``; the
former spelling ``double-ring`` is an alias, read as ``double_ring``).  A scene option
left out takes its builder's default (the paper's numbers, :mod:`ringtheory.paper_setup`);
an option the scene does not take is refused.

Design notes: ``docs/design/sph_cli.rst``.
"""
from __future__ import annotations

import argparse
import re
import sys
import time
from pathlib import Path

from ringtheory.model import rotation_period

__all__ = ["annulus_profile", "build_parser", "estimate_cost", "estimate_scene_cost", "main"]


def _registry(registry):
    if registry is None:
        from ringtheory.sph.scenes import REGISTRY

        return REGISTRY
    return registry


def _default_text(value):
    return "none" if value is None else repr(value)


def _option_help(keyword, registry):
    """An option's help with, per scene that takes it, the builder's default."""
    first = registry.options()[keyword]
    per = {}
    for entry in registry.values():
        if any(o.keyword == keyword for o in entry.options):
            per.setdefault(_default_text(entry.default(keyword)), []).append(entry.name)
    defaults = "; ".join(f"{', '.join(names)}: {value}" for value, names in per.items())
    return f"{first.help} [default {defaults}]" if first.help else f"[default {defaults}]"


def build_parser(registry=None):
    """The ``ringtheory simulate`` argument parser (scene, its options, run length, output).

    The scene choices and the scene options come from ``registry`` (default
    :data:`ringtheory.sph.scenes.REGISTRY`): one flag per builder keyword an entry
    offers, default None, which means the builder's own default (shown in ``--help``).

    Examples
    --------
    >>> from ringtheory.sph.cli import build_parser
    >>> args = build_parser().parse_args(["ring", "--n", "20", "--orbits", "0.1"])
    >>> args.scene, args.n, args.orbits, args.smoothing, args.out
    ('ring', 20, 0.1, None, 'sph_output')
    >>> build_parser().parse_args(["double-ring"]).scene        # the alias, read as the name
    'double_ring'
    """
    registry = _registry(registry)
    scenes = "; ".join(f"{e.name}: {e.summary}" for e in registry.values())
    aliases = ", ".join(f"{a!r} is read as {n!r}" for a, n in registry.aliases.items())
    p = argparse.ArgumentParser(
        prog="ringtheory simulate",
        description="Run one of the paper's SPH scenes (ringtheory.sph.scenes.REGISTRY). "
                    "A scene option left out takes the scene builder's default.")

    def scene_name(text):
        try:
            return registry.canonical(text)
        except ValueError:
            from ringtheory._options import did_you_mean

            names = list(registry) + list(registry.aliases)
            raise argparse.ArgumentTypeError(
                f"unknown scene {text!r}{did_you_mean(text, names)}; the scenes: "
                f"{', '.join(registry)}") from None

    p.add_argument("scene", type=scene_name, metavar="{" + ",".join(registry) + "}",
                   help=f"{scenes}" + (f" (alias: {aliases}, the same scene)" if aliases else ""))
    for keyword, opt in registry.options().items():
        if opt.type is bool:
            p.add_argument(opt.flag, dest=keyword, action="store_true", default=None,
                           help=_option_help(keyword, registry))
        else:
            p.add_argument(opt.flag, dest=keyword, type=opt.type, default=None,
                           choices=opt.choices, help=_option_help(keyword, registry))
    p.add_argument("--orbits", type=float, default=1.0,
                   help="run length in rotation periods at the scene's reference radius "
                        "(rings: their radius; annulus: r1)")
    p.add_argument("--t-end", type=float, default=None, help="run length in code time")
    p.add_argument("--dt", type=float, default=None, help="fixed step (default: automatic)")
    p.add_argument("--snapshot-every", type=int, default=100, help="steps between snapshots")
    p.add_argument("--out", default="sph_output", help="output directory")
    p.add_argument("--resume", default=None, help="continue from this snapshot .npz")
    p.add_argument("--force", action="store_true",
                   help="run even when the estimate of its memory (pairs x bytes per pair, "
                        "ringtheory.sph.cost) exceeds what the machine has free")
    from ringtheory._options import add_progress_flags

    add_progress_flags(p)
    return p


def _planned_rings(name, kw):
    """``(radii, counts, h, reference radius)`` of a scene of the paper from its keywords,
    without building it (None for a scene the estimate does not know)."""
    import math

    if name == "ring":
        n, a = int(kw["n"]), float(kw["radius"])
        h = kw["h"] if kw["h"] is not None else 2.0 * math.pi * a / n
        return [a], [n], float(h), a
    if name == "double_ring":
        n, a = int(kw["n"]), float(kw["radius"])
        h = float(kw["h"] if kw["h"] is not None else 2.0 * math.pi * a / n)
        gap = 0.5 * float(kw["separation"]) * h
        return [a - gap, a + gap], [n, n], h, a
    if name == "annulus":
        from ringtheory.model import ANNULUS_H_OVER_DR

        k, n = int(kw["n_rings"]), int(kw["n_particles"])
        r1, r2 = float(kw["r1"]), float(kw["r2"])
        dr = (r2 - r1) / k
        radii = [r1 + (i + 0.5) * dr for i in range(k)]
        counts = [n * r / sum(radii) for r in radii]
        h = float(kw["h"] if kw["h"] is not None else ANNULUS_H_OVER_DR * dr)
        return radii, counts, h, r1
    return None


def estimate_scene_cost(scene, params, *, t_end=None, orbits=1.0, dt=None, registry=None):
    """The :class:`ringtheory.sph.cost.RunCost` of a run of ``scene`` built from
    ``params`` (its other keywords: the builder's defaults) to ``t_end`` (default
    ``orbits`` rotation periods at the scene's reference radius), from the keywords alone:
    nothing of the run's size is allocated.  None when the scene is not one the estimate
    knows or its keywords are not valid (the builder then says what is wrong).  Steps:
    the run length over the default step's orbital bound (or ``dt``), so the time is a
    lower bound where the viscous limit is smaller.

    Examples
    --------
    >>> from ringtheory.sph.cli import estimate_scene_cost
    >>> cost = estimate_scene_cost("ring", {"n": 100_000_000})
    >>> cost.particles == 100_000_000, cost.memory > 1e10
    (True, True)
    """
    import math

    from ringtheory.sph.cost import run_cost
    from ringtheory.sph.state import DEFAULT_SKIN

    registry = _registry(registry)
    try:
        entry = registry[registry.canonical(scene)]
        kw = {k: p.default for k, p in entry.parameters().items()}
        kw.update(params)
        planned = _planned_rings(entry.name, kw)
        if planned is None:
            return None
        radii, counts, h, a = planned
        gm = float(kw.get("gm", 1.0))
        if min(radii) <= 0 or h <= 0 or gm <= 0 or min(counts) < 1:
            return None
        t_end = t_end if t_end is not None else orbits * rotation_period(a, gm)
        dt = dt or 2.0 * math.pi * min(radii) ** 1.5 / (200.0 * math.sqrt(gm))
        if not (t_end > 0 and dt > 0):
            return None
        return run_cost(radii, counts, h, float(kw["support"]), DEFAULT_SKIN,
                        math.ceil(t_end / dt), smoothing=kw.get("smoothing") or "fixed")
    except (KeyError, TypeError, ValueError, OverflowError, ZeroDivisionError):
        return None


def estimate_cost(args, registry=None):
    """:func:`estimate_scene_cost` of the run that ``ringtheory simulate`` arguments ask for.

    Examples
    --------
    >>> from ringtheory.sph.cli import build_parser, estimate_cost
    >>> cost = estimate_cost(build_parser().parse_args(["ring", "--n", str(10 ** 8)]))
    >>> cost.particles == 10 ** 8, cost.memory > 1e10
    (True, True)
    """
    registry = _registry(registry)
    return estimate_scene_cost(args.scene, _given(args, registry), t_end=args.t_end,
                               orbits=args.orbits, dt=args.dt, registry=registry)


def _check_cost(args, registry):
    """Print the estimate of a run over a minute (any run with --verbose); refuse one
    whose memory estimate exceeds what the machine has free, unless --force."""
    from ringtheory.sph.cost import check_fits

    cost = estimate_cost(args, registry)
    if cost is None:
        return
    check_fits(cost.memory, cost.describe(), cost.seconds, prog="ringtheory simulate",
               force=args.force, verbose=args.verbose, quiet=args.quiet)


def _given(args, registry):
    """The scene options given on the command line: ``{keyword: value}``."""
    return {k: getattr(args, k) for k in registry.options() if getattr(args, k) is not None}


def _scene(args, registry):
    """The scene ``args`` name, built from the options given (the rest: builder defaults)."""
    entry = registry[args.scene]
    given = _given(args, registry)
    offered = {o.keyword for o in entry.options}
    foreign = [k for k in given if k not in offered]
    if foreign:
        flags = ", ".join(registry.options()[k].flag for k in foreign)
        own = ", ".join(o.flag for o in entry.options)
        raise ValueError(f"{flags} do(es) not apply to the scene {entry.name!r} (its options: "
                         f"{own})")
    return entry(**given)


_SNAPSHOT_NAME = re.compile(r"snapshot_(\d+)\.npz")


def _check_resume(registry, args, start):
    """Refuse a resume whose command line asks for another scene or new scene options."""
    given = _given(args, registry)
    if given:
        flags = ", ".join(registry.options()[k].flag for k in given)
        raise ValueError(f"--resume continues the snapshot's own scene; {flags} would build a new "
                         f"scene and cannot be combined with it")
    if start.scene.name != args.scene:
        raise ValueError(f"--resume {args.resume} holds a {start.scene.name!r} scene, not "
                         f"{args.scene!r}: run `ringtheory simulate {start.scene.name}"
                         f" --resume ...` to continue it")


def _check_out(out, resume, start):
    """Refuse an --out whose snapshots/ holds another run's files (see the module docstring)."""
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {str(out)!r} exists and is not a directory")
    folder = out / "snapshots"
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"--out {str(out)!r}: {str(folder)!r} exists and is not a directory")
    existing = sorted(folder.glob("*.npz")) if folder.is_dir() else []
    if not existing:
        return
    if resume is not None and Path(resume).resolve().parent == folder.resolve():
        later = []
        for p in existing:
            m = _SNAPSHOT_NAME.fullmatch(p.name)
            same = p.resolve() == Path(resume).resolve()
            if not same and (m is None or int(m.group(1)) > start.step):
                later.append(p.name)
        if not later:
            return      # a continuation of the latest snapshot: only later steps are added
        raise ValueError(f"--out {str(out)!r} holds snapshots beyond the resumed step "
                         f"{start.step} ({', '.join(later[:3])}{', ...' if len(later) > 3 else ''}"
                         f"); continuing there would mix two runs: choose a new --out")
    raise ValueError(f"--out {str(out)!r} already holds {len(existing)} snapshot file(s) of an "
                     f"earlier run in {str(folder)!r}; choose a new --out (or remove them) so "
                     f"that two runs are not mixed")


def _reference_radius(scene, registry):
    """The radius at which ``--orbits`` counts periods: the registry entry's
    ``orbit_radius`` parameter, else the innermost ring's radius."""
    entry = registry.get(scene.name)
    key = entry.orbit_radius if entry is not None else None
    if key in scene.params:
        return float(scene.params[key])
    return float(scene.ring_radii.min())


def annulus_profile(scene, state):
    """What the Sigma(r) panel of ``simulate annulus`` shows: the ring-based profile
    (:func:`ringtheory.sph.ring_surface_density`, the ledger's), the exact solution at the
    ring radii and their L1 error ``sum |S_sph - S| / sum S`` (the ledger's definition).

    Returns
    -------
    dict
        ``R``, ``sigma`` (the rings), ``exact`` (at ``R``) and ``l1``.

    Examples
    --------
    >>> from ringtheory import sph
    >>> from ringtheory.sph.cli import annulus_profile
    >>> scene = sph.annulus(7, 2491)
    >>> round(annulus_profile(scene, scene)["l1"], 2)       # the rings sample eq. (1) at t = 0
    0.0
    """
    import numpy as np

    from ringtheory import sph
    from ringtheory.spreading import initial_surface_density, surface_density

    p = scene.params
    R, sigma = sph.ring_surface_density(state)
    shape = {"r0": p["r0"], "l": p["l"], "r1": p["r1"], "r2": p["r2"]}
    t = float(getattr(state, "time", 0.0))      # a Scene is the state at t = 0
    exact = (surface_density(R, t, nu=p["nu"], **shape) if t > 0
             else initial_surface_density(R, **shape))
    exact = np.asarray(exact, float)
    return {"R": R, "sigma": sigma, "exact": exact,
            "l1": float(np.sum(np.abs(sigma - exact)) / np.sum(np.abs(exact)))}


def _plot_profile(ax, scene, state):
    import numpy as np

    from ringtheory import sph
    from ringtheory.spreading import initial_surface_density, surface_density

    p = scene.params
    prof = annulus_profile(scene, state)
    R = prof["R"]
    ax.plot(R, prof["sigma"], "ko", ms=4, label="SPH: ring masses / (2 pi R dR)")
    lo, hi = min(R.min(), p["r1"]) - 2 * p["dr"], max(R.max(), p["r2"]) + 2 * p["dr"]
    grid = np.linspace(max(lo, 1e-6), hi, 400)
    shape = {"r0": p["r0"], "l": p["l"], "r1": p["r1"], "r2": p["r2"]}
    theory = (surface_density(grid, state.time, nu=p["nu"], **shape) if state.time > 0
              else initial_surface_density(grid, **shape))
    ax.plot(grid, theory, "-", label="exact (Lynden-Bell & Pringle)")
    # bins of fixed width alias with rings spread further apart than a bin: binned
    # points only where the cells (width dr) are wider than the local ring spacing
    spacing = np.gradient(R)
    edges = np.linspace(p["r1"], p["r2"], p["n_rings"] + 1)
    centres, binned = sph.binned_surface_density(state, edges=edges)
    wide = p["dr"] > np.interp(centres, R, spacing)
    if wide.any():
        ax.plot(centres[wide], binned[wide], "s", mfc="none", ms=5, color="tab:gray",
                label="SPH: mass in cells of width dr")
    ax.set_title(f"Sigma(r), t = {state.time:.4g}: L1 = {prof['l1']:.3f}")
    ax.set_xlabel("r")
    ax.set_ylabel("Sigma")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.15), frameon=False)


def plot_state(scene, state, path):
    """Two panels (t = 0 and now) of particle positions, plus Sigma(r) for an annulus
    (:func:`annulus_profile`: the rings' profile, the exact solution, their L1)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt


    panels = 3 if scene.name == "annulus" else 2
    from matplotlib.ticker import MaxNLocator

    fig, axes = plt.subplots(1, panels, figsize=(5 * panels, 5))
    axes[1].sharex(axes[0])     # the two times on one scale: radii compare across panels
    axes[1].sharey(axes[0])
    for ax, obj, label in ((axes[0], scene, "t = 0"), (axes[1], state, f"t = {state.time:.4g}")):
        x = obj.positions
        ax.scatter(x[:, 0], x[:, 1], s=1, c=scene.ring_index, cmap="viridis")
        ax.set_aspect("equal")
        ax.xaxis.set_major_locator(MaxNLocator(5))
        ax.yaxis.set_major_locator(MaxNLocator(5))
        ax.set_title(f"{scene.name}, {label}")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
    if scene.name == "annulus":
        _plot_profile(axes[2], scene, state)
    fig.tight_layout()
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return path


def _remove_empty(created):
    """Remove the folders of ``created`` (made by this call, deepest first) that hold no
    file: an empty ``snapshots/`` included."""
    for folder in created:
        for sub in (folder / "snapshots", folder):
            try:
                sub.rmdir()          # only an empty folder goes
            except OSError:
                pass


def _interrupted(snapshots):
    """After Ctrl-C: one line naming the last snapshot kept (and how to resume from it)."""
    from ringtheory._options import INTERRUPTED
    from ringtheory._progress import emit

    kept = sorted(snapshots.glob("snapshot_*.npz")) if snapshots.is_dir() else []
    if kept:
        emit(f"ringtheory simulate: interrupted: {len(kept)} snapshots kept in {snapshots}; "
             f"resume with --resume {kept[-1]}", sys.stderr)
    else:
        emit(f"ringtheory simulate: interrupted: no snapshot kept in {snapshots} "
             "(--snapshot-every N keeps one every N steps, to resume from)", sys.stderr)
    return INTERRUPTED


def main(argv=None, *, registry=None):
    """Run ``ringtheory simulate`` with ``argv``; return the exit code.

    0 on success, 2 for a refused argument or an unwritable output, 3 when the state
    turns non-finite (the message goes to stderr), 130 when Ctrl-C stopped it (one line
    names the last snapshot kept).  ``registry``: the scenes to offer
    (default :data:`ringtheory.sph.scenes.REGISTRY`).

    Examples
    --------
    >>> import os, tempfile
    >>> from ringtheory.sph.cli import main
    >>> out = tempfile.mkdtemp()
    >>> main(["ring", "--n", "20", "--orbits", "0.1", "--out", out, "--no-progress"])
    scene ring: 20 particles, h = 0.2827, alpha = 0.07, c = 0.05, eta^2 = 0.000799, gm = 1
    ran to t = 0.536468 (0.100 orbits at r = 0.9) in 20 steps of dt = 0.02682; wall ...
    L_z relative change ...
    snapshots in ...; picture ...ring.png
    0
    >>> sorted(os.listdir(out))
    ['ring.png', 'snapshots']
    >>> main(["ring", "--gm", "-1", "--out", out])           # refused: exit code 2
    2
    """
    from ringtheory._options import interrupt_once, negative_values

    registry = _registry(registry)
    parser = build_parser(registry)
    args = parser.parse_args(negative_values(sys.argv[1:] if argv is None else argv))
    from ringtheory import sph

    out = Path(args.out)
    # a refused run leaves no folder behind: the ones this call creates are removed
    created = [p for p in (out, *out.parents) if not p.exists()]
    try:
        from ringtheory._validation import positive_scalar

        if getattr(args, "gm", None) is not None:
            positive_scalar(args.gm, "--gm")
        if args.resume:
            start = sph.load_snapshot(args.resume)
            _check_resume(registry, args, start)
            scene = start.scene
        else:
            _check_cost(args, registry)     # before anything of the run's size exists
            scene = _scene(args, registry)
            start = scene
        _check_out(out, args.resume, start)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ValueError(f"--out {str(out)!r} cannot be created: {exc.strerror or exc}") from None
        a = _reference_radius(scene, registry)
        period = rotation_period(a, scene.gm)
        t_end = args.t_end if args.t_end is not None else args.orbits * period
        t0 = time.perf_counter()
        with interrupt_once():
            state = sph.run(start, t_end, dt=args.dt, progress=not args.quiet,
                            snapshot_every=args.snapshot_every, snapshot_path=out / "snapshots")
    except KeyboardInterrupt:
        return _interrupted(out / "snapshots")
    except ValueError as exc:
        _remove_empty(created)
        print(f"ringtheory simulate: {exc}", file=sys.stderr)
        return 2
    except sph.NonFiniteStateError as exc:
        print(f"ringtheory simulate: {exc}", file=sys.stderr)
        return 3
    except OSError as exc:         # e.g. a snapshot that cannot be written (disk full)
        print(f"ringtheory simulate: {exc}", file=sys.stderr)
        return 2
    wall = time.perf_counter() - t0
    try:
        png = plot_state(scene, state, out / f"{scene.name}.png")
    except OSError as exc:
        print(f"ringtheory simulate: the picture could not be written: {exc}", file=sys.stderr)
        return 2
    L0, L1 = sph.angular_momentum(scene), sph.angular_momentum(state)
    print(f"scene {scene.name}: {scene.n} particles, h = {scene.h:.4g}, alpha = {scene.alpha:.4g}, "
          f"c = {scene.c:.4g}, eta^2 = {scene.eta2:.3g}, gm = {scene.gm:.4g}")
    print(f"ran to t = {state.time:.6g} ({state.time / period:.3f} orbits at "
          f"r = {a:.3g}) in {state.step} steps of dt = {state.dt:.4g}; wall {wall:.1f} s; "
          f"pair lists built {state.pairs.builds} times")
    print(f"L_z relative change {L1 / L0 - 1:.2e}; ring widths {sph.ring_width(state)}")
    if scene.smoothing == "adaptive":
        hs = state.smoothing_lengths
        print(f"adaptive smoothing (eta_h = {scene.eta_h:.5g}): h_i / h in "
              f"[{hs.min() / scene.h:.3f}, {hs.max() / scene.h:.3f}]; last h solve "
              f"{state.h_iterations} evaluations of n_i")
    print(f"snapshots in {out / 'snapshots'}; picture {png}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
