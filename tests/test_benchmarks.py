"""The benchmark scripts run (at a tiny size) and print their ratio lines.

Only that they work is tested here: the speed-ups they report are machine-
dependent measurements, never asserted in tests."""
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _run(args, tmp_path):
    out = subprocess.run([sys.executable, *args], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout


def test_bench_sph_runs(tmp_path):
    # every part but --against (which needs the git history): the ratio lines
    # and the cost/accuracy chart, at a tiny size
    text = _run([str(ROOT / "benchmarks" / "bench_sph.py"), "--n-rings", "3",
                 "--n-particles", "300", "--steps", "3", "--repeat", "1",
                 "--out", str(tmp_path / "bench"), "--chart-rings", "3", "--chart-t", "0.1",
                 "--breakdown", "1.5"],
                tmp_path)
    for line in ("speed-up vs baseline", "start-up of a fresh run", "threads:",
                 "PySPH", "chart cut", "where the time goes", "with builds and re-checks free"):
        assert line in text, line
    assert (tmp_path / "bench" / "bench_sph.png").exists()


def test_bench_sph_accuracy_reader_runs():
    """--against needs the git history, so it is not run here; its Fig. 1 L1 reader is
    (it once imported a helper from a module it had moved out of)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_sph", ROOT / "benchmarks" / "bench_sph.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    from ringtheory import sph

    sc = sph.annulus(3, 300)
    l1 = bench._ring_l1(sc, sc.positions, 0.25)
    assert 0 <= l1 < 1


def test_bench_spreading_runs(tmp_path):
    text = _run([str(ROOT / "benchmarks" / "bench_spreading.py"), "--quick",
                 "--out", str(tmp_path / "bench")], tmp_path)
    assert "faster per point" in text
    assert any(p.suffix == ".png" for p in (tmp_path / "bench").iterdir())


def test_bench_adaptive_runs(tmp_path):
    text = _run([str(ROOT / "benchmarks" / "bench_adaptive.py"), "--n-rings", "3",
                 "--n-particles", "300", "--steps", "2", "--rounds", "1", "--cost",
                 "--chart", str(tmp_path / "h.png"), "--times", "0", "0.1",
                 "--out", str(tmp_path / "runs"), "--no-progress"], tmp_path)
    assert "adaptive / fixed cost per step" in text and "evaluations of n_i per step" in text
    assert "max gap" in text and (tmp_path / "h.png").exists()


def test_bench_edge_growth_runs(tmp_path):
    # 3 rings for a tenth of a revolution: no break-up, so no phase, but every line
    text = _run([str(ROOT / "benchmarks" / "bench_edge_growth.py"), "--rings", "3", "4",
                 "--factor", "30", "--revolutions", "0.1", "--out", str(tmp_path / "eg")],
                tmp_path)
    assert "3 rings, Re 1.07e+05" in text and "rate ~ n_rings^" in text
    assert (tmp_path / "eg" / "edge_growth.json").exists()


def test_bench_global_modes_runs(tmp_path):
    text = _run([str(ROOT / "benchmarks" / "bench_global_modes.py"), "--quick",
                 "--out", str(tmp_path / "bench")], tmp_path)
    assert "ledger set" in text and "cost ratio" in text
    for name in ("RESULTS_global_modes.md", "global_modes.json", "bench_global_modes.png",
                 "global_modes_spectrum.png"):
        assert (tmp_path / "bench" / name).exists(), name


@pytest.mark.slow
def test_bench_continuum_dedalus_runs(tmp_path):
    """The Dedalus scan at a tiny size (nr too small to accept a mode: rows say none) and
    its --table merge (~30 s on a loaded machine, most of it Dedalus's import and build)."""
    pytest.importorskip("dedalus")
    text = _run([str(ROOT / "benchmarks" / "bench_continuum_dedalus.py"), "--ms", "1",
                 "--gm", "1", "--nr", "24", "--zeta", "2", "--out", str(tmp_path / "a")],
                tmp_path)
    assert "m= 1" in text and (tmp_path / "a" / "continuum_dedalus.json").exists()
    _run([str(ROOT / "benchmarks" / "bench_continuum_dedalus.py"), "--table",
          str(tmp_path / "a" / "continuum_dedalus.json"), "--out", str(tmp_path / "b")], tmp_path)
    assert "| 2 | 1 | 3578 | 1 |" in (tmp_path / "b" / "continuum_dedalus.md").read_text()
