"""The scene registry: CONTRIBUTING.md's worked example runs through the CLI and the sweep,
``double-ring`` is an alias of ``double_ring`` with no divergence, and the registry refuses
what would make a name or a flag mean two things."""
import json
import pathlib
import re
import types

import numpy as np
import pytest

from ringtheory import sph, sweep
from ringtheory.sph import scenes
from ringtheory.sph.cli import build_parser, main
from ringtheory.sph.scenes import REGISTRY, Option, Registry, SceneEntry

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _example_module():
    """The scene module of CONTRIBUTING.md's "Add a scene", executed as written."""
    text = (ROOT / "CONTRIBUTING.md").read_text()
    block = re.search(r"<!-- scene-example:[^>]*-->\s*```python\n(.*?)```", text, re.S)
    assert block, "CONTRIBUTING.md lost its scene example"
    module = types.ModuleType("kicked_ring_scene")
    exec(compile(block.group(1), "CONTRIBUTING.md:kicked_ring_scene", "exec"), module.__dict__)
    return module


@pytest.fixture
def example():
    return _example_module()


def test_registry_lists_the_papers_scenes_with_builder_defaults():
    assert list(REGISTRY) == ["ring", "double_ring", "annulus"]
    assert REGISTRY["ring"].build is sph.ring
    assert REGISTRY["annulus"].build is sph.annulus
    assert REGISTRY["double_ring"].build is sph.double_ring
    # the defaults are the builders', which are paper_setup's
    from ringtheory.paper_setup import ANNULUS, RING

    assert REGISTRY["ring"].default("n") == RING.n
    assert REGISTRY["annulus"].default("n_particles") == ANNULUS.n_particles
    # every scene's canonical name is the name its builder gives the scene
    small = {"ring": {"n": 8}, "double_ring": {"n": 40}, "annulus": {"n_rings": 2,
                                                                     "n_particles": 40}}
    for name, entry in REGISTRY.items():
        assert entry(**small[name]).name == name


def test_example_scene_runs_through_the_cli(example, tmp_path, capsys):
    registry = REGISTRY.with_entry(example.SCENE)
    assert "kicked_ring" not in REGISTRY              # the toolkit's registry is untouched
    out = tmp_path / "kick"
    assert main(["kicked_ring", "--n", "30", "--kick", "0.02", "--t-end", "0.05",
                 "--out", str(out), "--no-progress"], registry=registry) == 0
    assert "scene kicked_ring: 30 particles" in capsys.readouterr().out
    last = sph.load_snapshot(max((out / "snapshots").glob("*.npz")))
    assert last.scene.name == "kicked_ring" and last.scene.params["kick"] == 0.02
    # the kick is outward: the ring has grown
    r0 = np.hypot(*last.scene.positions.T).mean()
    assert np.hypot(*last.positions.T).mean() > r0
    # an option the entry does not offer is refused, not ignored
    assert main(["kicked_ring", "--radius", "1.2", "--out", str(tmp_path / "r"),
                 "--no-progress"], registry=registry) == 2
    assert "--radius do(es) not apply to the scene 'kicked_ring'" in capsys.readouterr().err
    help_text = build_parser(registry).format_help()
    assert "kicked_ring: the paper's ring moving outward" in help_text


def test_example_scene_runs_through_the_sweep(example, tmp_path, monkeypatch):
    monkeypatch.setattr(scenes, "REGISTRY", REGISTRY.with_entry(example.SCENE))
    path = tmp_path / "spec.json"
    path.write_text(json.dumps({"scene": "kicked_ring", "fixed": {"n": 20},
                                "axes": {"kick": [0.0, 0.02]}, "t_end": 0.05,
                                "observables": ["ring_width"]}))
    spec = sweep.load_spec(path)
    assert spec["scene"] == "kicked_ring"
    tasks, axes = sweep.sweep_tasks(spec, tmp_path)
    assert axes == [{"kick": 0.0}, {"kick": 0.02}]
    result = sweep.sph_run(**{**tasks[1].kwargs, "snapshot": None})
    assert result["n_particles"] == 20 and result["t"] == 0.05
    # a keyword the builder does not take is refused with the builder's name
    path.write_text(json.dumps({"scene": "kicked_ring", "fixed": {"radiu": 1.0}, "t_end": 0.05,
                                "observables": ["ring_width"]}))
    with pytest.raises(sweep.SpecError, match="'radiu' is not a keyword of .*kicked_ring"):
        sweep.load_spec(path)


def test_double_ring_alias_is_the_same_scene_everywhere(tmp_path, capsys):
    assert REGISTRY.canonical("double-ring") == "double_ring"
    assert REGISTRY["double-ring"] is REGISTRY["double_ring"]
    assert "'double-ring' is read as 'double_ring'" in build_parser().format_help()
    # the CLI: both spellings give the same run, bit for bit
    finals = []
    for spelling in ("double-ring", "double_ring"):
        out = tmp_path / spelling
        assert main([spelling, "--n", "20", "--separation", "2.5", "--t-end", "0.05",
                     "--out", str(out), "--no-progress"]) == 0
        finals.append(sph.load_snapshot(max((out / "snapshots").glob("*.npz"))))
        assert (out / "double_ring.png").exists()
    assert np.array_equal(finals[0].positions, finals[1].positions)
    # the sweep: the alias is read as the name, so the tasks and their digests are the same
    digests = []
    for spelling in ("double-ring", "double_ring"):
        path = tmp_path / f"{spelling}.json"
        path.write_text(json.dumps({"scene": spelling, "fixed": {"n": 20}, "t_end": 0.05,
                                    "observables": ["ring_width"]}))
        spec = sweep.load_spec(path)
        assert spec["scene"] == "double_ring"
        tasks, _ = sweep.sweep_tasks(spec, tmp_path / "same")
        digests.append([t.digest for t in tasks])
    assert digests[0] == digests[1]
    with pytest.raises(ValueError, match=r"scene must be one of \['ring', 'double_ring', "
                                         r"'annulus'\] \(alias: double-ring = double_ring\)"):
        sweep.sph_run("double ring", {"n": 8}, 0.01, [])


def test_cli_defaults_are_the_builders(tmp_path, capsys):
    """The CLI passes only what is given: its scene is the builder's default scene."""
    out = tmp_path / "r"
    assert main(["ring", "--n", "24", "--t-end", "0.01", "--out", str(out),
                 "--no-progress"]) == 0
    scene = sph.load_snapshot(max((out / "snapshots").glob("*.npz"))).scene
    ref = sph.ring(24)
    assert np.array_equal(scene.positions, ref.positions)
    assert np.array_equal(scene.velocities, ref.velocities)
    assert scene.params_json() == ref.params_json()
    assert (scene.h, scene.alpha, scene.c, scene.eta2) == (ref.h, ref.alpha, ref.c, ref.eta2)
    help_text = build_parser().format_help()
    assert "viscosity coefficient [default ring, double_ring: 0.07; annulus: 1.0]" in \
        " ".join(help_text.split())


def _toy(n=3, *, h=0.1):
    return sph.ring(n, h=h)


def test_registry_refuses_ambiguity():
    with pytest.raises(ValueError, match="'ring' is already registered"):
        REGISTRY.with_entry(SceneEntry("ring", _toy, "again"))
    with pytest.raises(ValueError, match="'double-ring' is already registered"):
        REGISTRY.with_entry(SceneEntry("toy", _toy, "toy", aliases=("double-ring",)))
    with pytest.raises(ValueError, match="option --n has type float .* one flag, one meaning"):
        REGISTRY.with_entry(SceneEntry("toy", _toy, "toy", options=(Option("n", float),)))
    with pytest.raises(ValueError, match="--radius is not a keyword of its builder"):
        SceneEntry("toy", _toy, "toy", options=(Option("radius", float),))
    with pytest.raises(ValueError, match="'separation' has none"):
        SceneEntry("toy", lambda separation: None, "toy")
    with pytest.raises(ValueError, match="must be a Python identifier"):
        SceneEntry("toy-scene", _toy, "toy")
    assert len(Registry()) == 0 and "toy" in REGISTRY.with_entry(SceneEntry("toy", _toy, "t"))
