"""``ringtheory simulate``: runs a small scene, writes snapshots and a PNG, resumes."""
import numpy as np

from ringtheory import sph
from ringtheory.sph.cli import main


def test_simulate_ring_writes_snapshots_and_png_and_resumes(tmp_path, capsys):
    out = tmp_path / "ring"
    rc = main(["ring", "--n", "60", "--orbits", "0.5", "--noise", "1e-4", "--seed", "1",
               "--snapshot-every", "20", "--out", str(out), "--no-progress"])
    assert rc == 0
    assert (out / "ring.png").stat().st_size > 1000
    snaps = sorted((out / "snapshots").glob("snapshot_*.npz"))
    assert len(snaps) >= 2
    text = capsys.readouterr().out
    assert "60 particles" in text and "L_z relative change" in text
    # resuming the CLI run from its first snapshot reproduces the last one
    last = sph.load_snapshot(snaps[-1])
    out2 = tmp_path / "resumed"
    rc = main(["ring", "--resume", str(snaps[0]), "--t-end", repr(last.time), "--out", str(out2),
               "--no-progress"])
    assert rc == 0
    final = sorted((out2 / "snapshots").glob("snapshot_*.npz"))[-1]
    assert np.array_equal(sph.load_snapshot(final).positions, last.positions)


def test_simulate_annulus_and_double_ring_small(tmp_path):
    assert main(["annulus", "--n-rings", "4", "--n-particles", "400", "--t-end", "0.1",
                 "--out", str(tmp_path / "a"), "--no-progress"]) == 0
    assert (tmp_path / "a" / "annulus.png").exists()
    assert main(["double-ring", "--n", "40", "--separation", "2.5", "--t-end", "0.2",
                 "--out", str(tmp_path / "d"), "--no-progress"]) == 0
    assert (tmp_path / "d" / "double_ring.png").exists()


def test_simulate_reports_bad_input(tmp_path, capsys):
    assert main(["ring", "--n", "1", "--out", str(tmp_path), "--no-progress"]) == 2
    assert "n must be" in capsys.readouterr().err
    assert main(["ring", "--n", "50", "--alpha", "5", "--c", "1", "--dt", "0.5",
                 "--out", str(tmp_path), "--no-progress"]) == 2
    assert "unstable" in capsys.readouterr().err


def test_simulate_annulus_adaptive_snapshots_and_resume(tmp_path, capsys):
    from ringtheory.sph import load_snapshot

    out = tmp_path / "ad"
    args = ["annulus", "--n-rings", "3", "--n-particles", "300", "--smoothing", "adaptive",
            "--orbits", "0.05", "--snapshot-every", "4", "--out", str(out), "--no-progress"]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "adaptive smoothing" in text and "h_i / h in" in text
    snap = load_snapshot(out / "snapshots" / "snapshot_00000004.npz")
    assert snap.scene.smoothing == "adaptive"
    final = load_snapshot(max((out / "snapshots").glob("snapshot_*.npz")))
    assert main(["annulus", "--resume", str(out / "snapshots" / "snapshot_00000004.npz"),
                 "--orbits", "0.05", "--out", str(tmp_path / "re"), "--no-progress"]) == 0
    again = load_snapshot(max((tmp_path / "re" / "snapshots").glob("snapshot_*.npz")))
    assert np.array_equal(again.positions, final.positions)
    assert np.array_equal(again.smoothing_lengths, final.smoothing_lengths)
