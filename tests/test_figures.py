"""Every figure a command writes has a title, labelled axes, no overlapping text and no
legend over its data (tests/figure_audit.py), and the pictures say what they show (issue
32, findings 2 and 7).

Reproduced first: ``simulate annulus --n-rings 11 --n-particles 6152 --t-end 1`` drew the
surface density in bins of width dr, which alias with rings spread 2.4 dr apart (0 and
about 1.0 against an exact peak of 0.41) while the ledger's ring profile gave L1 = 0.021;
fig2_ring.png's labels collided with tick labels and its lower-left panel carried a bare
1.5e-4 offset; annulus_breakup_xy.png had unlabelled axes, each panel its own range; the
sweep chart joined seed values on a continuous axis (ticks at 1.25, 1.75) and its progress
named runs by digest; the stdout table cut values without an ellipsis.
"""
import json

import numpy as np
import pytest
from figure_audit import recording

from ringtheory import paper, sph, sweep
from ringtheory.experiments.annulus import lagrangian_profile
from ringtheory.experiments.annulus_setup import _profile_l1
from ringtheory.sph import cli as simulate


@pytest.mark.parametrize("argv", [["ring", "--n", "40", "--orbits", "0.05"],
                                  ["double_ring", "--n", "40", "--orbits", "0.05"],
                                  ["annulus", "--n-rings", "5", "--n-particles", "600",
                                   "--t-end", "0.2"]])
def test_simulate_figures_pass_the_audit(tmp_path, monkeypatch, argv):
    with recording(monkeypatch) as seen:
        assert simulate.main(argv + ["--out", str(tmp_path), "--quiet"]) == 0
    assert seen and all(not faults for faults in seen.values()), seen


def test_simulate_annulus_draws_the_ledgers_ring_profile(tmp_path, monkeypatch):
    # the run: the rings spread past a cell width by t = 1
    import matplotlib.figure

    figs = []
    real = matplotlib.figure.Figure.savefig
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig",
                        lambda self, *a, **k: (figs.append(self), real(self, *a, **k))[1])
    argv = ["annulus", "--n-rings", "11", "--n-particles", "6152", "--t-end", "1",
            "--out", str(tmp_path), "--quiet"]
    assert simulate.main(argv) == 0
    state = sph.load_snapshot(sorted((tmp_path / "snapshots").glob("*.npz"))[-1])
    prof = simulate.annulus_profile(state.scene, state)
    # the ledger's profile and L1 (fig1's definition), on the same snapshot
    masses = np.bincount(state.scene.ring_index, weights=state.masses)
    assert np.allclose(prof["sigma"], lagrangian_profile(prof["R"], masses), rtol=1e-12)
    assert prof["l1"] == pytest.approx(_profile_l1(prof["R"], masses, state.time), rel=1e-9)
    assert prof["l1"] < 0.05          # a good run (the issue measured 0.021)
    ax = figs[-1].axes[2]
    assert f"L1 = {prof['l1']:.3f}" in ax.get_title()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("ring masses" in x for x in labels) and any("exact" in x for x in labels)
    # the rings are wider apart than a cell everywhere: no binned (aliased) points
    assert np.diff(prof["R"]).min() > state.scene.params["dr"]
    assert not any("cells of width dr" in x for x in labels)


def test_sweep_chart_of_seeds_and_progress_by_parameters(tmp_path, monkeypatch, capsys):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"scene": "ring", "fixed": {"n": 16, "noise": 1e-4},
                                "axes": {"seed": [1, 2, 3]}, "t_end": 0.05,
                                "observables": ["ring_width"]}))
    import matplotlib.figure

    figs = []
    with recording(monkeypatch) as seen:
        audited = matplotlib.figure.Figure.savefig
        monkeypatch.setattr(matplotlib.figure.Figure, "savefig",
                            lambda self, *a, **k: (figs.append(self), audited(self, *a, **k))[1])
        assert sweep.main([str(spec), "--out", str(tmp_path / "out"), "--verbose"]) == 0
    assert seen and all(not f for f in seen.values()), seen
    ax = figs[0].axes[0]
    assert all(line.get_linestyle() == "None" for line in ax.get_lines())   # not joined
    assert [t.get_text() for t in ax.get_xticklabels()] == ["1", "2", "3"]
    # a line per run (--verbose), each named by its parameters
    lines = [x for x in capsys.readouterr().err.splitlines() if x.startswith("[sweep ")]
    # named first by its parameters (the digest, if shown, only after them)
    assert len(lines) == 3 and all(x.split("] ", 1)[1].startswith("seed=") for x in lines), lines


def test_stdout_table_marks_a_cut_value():
    from ringtheory.claims import Claim

    long = Claim(id="x", claim="c", paper_value="p", toolkit_value="v" * 200,
                 verdict="confirmed", evidence="e")
    line = paper._summary([long]).splitlines()[0]
    assert line.endswith("\u2026") and len(line.split()[-1]) == 90


@pytest.mark.slow
def test_paper_figures_pass_the_audit(tmp_path, monkeypatch):
    claims = ["ring_growth_sph", "fig2", "fig1", "inner_edge_onset", "fig1_reynolds"]
    with recording(monkeypatch) as seen:
        paper.main(["--tiny", "--out", str(tmp_path), "--quiet"]
                   + [a for c in claims for a in ("--only", c)])
    assert {"fig2_ring.png", "annulus_breakup_xy.png", "reynolds_scan.png",
            "annulus_inner_edge.png", "fig1_annulus.png"} <= set(seen)
    assert all(not faults for faults in seen.values()), seen
