"""Runs that cannot fit are refused before they start (issue 32, finding 3).

Reproduced first: ``ringtheory simulate ring --n 100000000`` printed nothing for two
minutes while its memory grew to 15.6 GB of the machine's 23.
"""
import time
import tracemalloc

import numpy as np
import pytest

from ringtheory import sph
from ringtheory.sph import cli, cost
from ringtheory.sph.state import DEFAULT_SKIN


@pytest.mark.parametrize("make", [lambda: sph.ring(200), lambda: sph.ring(2000, h=0.01),
                                  lambda: sph.double_ring(3, 200), lambda: sph.double_ring(1.5),
                                  lambda: sph.annulus(7, 2491), lambda: sph.annulus(3, 400)])
def test_the_pair_estimate_is_the_built_list_at_the_start(make):
    scene = make()
    state = sph.run(scene, 1e-9, progress=False)
    guess = cost.ring_pairs(scene.ring_radii, np.bincount(scene.ring_index),
                            (scene.support + DEFAULT_SKIN) * scene.h)
    # rings equally spaced: the count is exact but for the rounding of chords at the reach
    # and of the annulus's per-ring counts (measured: within 7 %)
    assert guess == pytest.approx(len(state.pairs.i), rel=0.1)


def test_the_estimate_from_options_is_the_estimate_from_the_scene():
    args = cli.build_parser().parse_args(["annulus", "--n-rings", "7", "--n-particles", "2491"])
    scene = sph.annulus(7, 2491)
    planned = cli.estimate_cost(args)
    direct = cost.ring_pairs(scene.ring_radii, np.bincount(scene.ring_index),
                             (scene.support + DEFAULT_SKIN) * scene.h)
    assert planned.particles == scene.n and planned.pairs == pytest.approx(direct, rel=0.02)


@pytest.mark.parametrize("argv", [["ring", "--n", "100000000"],
                                  ["annulus", "--n-particles", "50000000"]])
def test_a_run_that_cannot_fit_is_refused_at_once(tmp_path, capsys, argv, monkeypatch):
    monkeypatch.setattr(cost, "available_memory", lambda: 16e9)   # a 16 GB machine
    out = tmp_path / "run"
    tracemalloc.start()
    t0 = time.process_time()
    code = cli.main(argv + ["--out", str(out)])
    cpu = time.process_time() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    err = capsys.readouterr().err
    assert code == 2 and "refused" in err and "more than the 16 GB free" in err
    assert "--force" in err and "estimate:" in err
    assert peak < 50e6 and cpu < 2.0       # nothing of the run's size, no time spent
    assert not out.exists()


def test_a_long_run_prints_its_estimate_and_a_short_one_does_not(capsys):
    parse = cli.build_parser().parse_args
    long_run = parse(["annulus", "--n-rings", "21", "--n-particles", "22420", "--orbits", "10"])
    assert cli.estimate_cost(long_run).seconds > 60
    cli._check_cost(long_run, None)
    assert "estimate: 22,420 particles" in capsys.readouterr().err
    short = parse(["ring", "--n", "20", "--orbits", "0.1"])
    assert cli.estimate_cost(short).seconds < 1
    cli._check_cost(short, None)
    assert capsys.readouterr().err == ""


def test_a_sweep_with_a_run_that_cannot_fit_is_refused_before_any_run(tmp_path, capsys,
                                                                      monkeypatch):
    import json

    from ringtheory import sweep

    monkeypatch.setattr(cost, "available_memory", lambda: 16e9)
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"scene": "ring", "axes": {"n": [20, 100000000]},
                                "t_end": 0.1, "observables": ["ring_width"]}))
    t0 = time.process_time()
    assert sweep.main([str(spec), "--out", str(tmp_path / "out")]) == 2
    assert time.process_time() - t0 < 2.0
    err = capsys.readouterr().err
    assert "refused: the run n=100000000 would need" in err and "--force" in err
    assert not (tmp_path / "out").exists()
