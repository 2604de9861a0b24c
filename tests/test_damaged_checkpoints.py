"""A damaged run checkpoint is named on the console and the run starts again from its
scene: it never reaches a verdict (issue 32, finding 1).

Reproduced first: with ``state.npz`` of an unfinished double-ring run cut short,
``ringtheory paper --only double_ring_2h`` printed ``not reproduced`` (the claim's
computation raised ``BadZipFile``) and a cut ``records.json`` restarted the run without a
word.
"""
import json

import pytest

from ringtheory import paper, sph
from ringtheory.claims import LedgerConfig
from ringtheory.engine import checkpointed_series


def _diag(state):
    return {"x0": float(state.positions[0, 0]), "n": state.n}


def _cut(path, keep=0.3):
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * keep)])


@pytest.mark.parametrize("damaged", ["state.npz", "records.json"])
def test_damaged_checkpoint_restarts_the_run_and_says_so(tmp_path, capsys, damaged):
    times = [0.05, 0.1, 0.15]
    clean, _ = checkpointed_series(LedgerConfig(out=tmp_path / "clean", progress=False),
                                   "ring20", lambda: sph.ring(20), times, _diag)
    config = LedgerConfig(out=tmp_path / "cut", progress=False)   # --quiet: still warned
    checkpointed_series(config, "ring20", lambda: sph.ring(20), times[:2], _diag)
    _cut(config.run_dir / "ring20" / damaged)
    capsys.readouterr()
    again, seconds = checkpointed_series(config, "ring20", lambda: sph.ring(20), times, _diag)
    err = capsys.readouterr().err
    assert f"ring20/{damaged}" in err and "starting the run again from t = 0" in err
    assert seconds > 0
    # from the scene, the records are the undamaged run's, bit for bit (wall/cpu aside)
    strip = [{k: v for k, v in r.items() if k not in ("wall", "cpu")} for r in again]
    assert strip == [{k: v for k, v in r.items() if k not in ("wall", "cpu")} for r in clean]


@pytest.mark.parametrize("damaged", ["state.npz", "records.json"])
def test_paper_with_a_damaged_double_ring_checkpoint(tmp_path, capsys, damaged):
    out = tmp_path / "report"
    args = ["--tiny", "--only", "double_ring_2h", "--out", str(out), "--quiet"]
    assert paper.main(args) == 0
    before = json.loads((out / "ledger.json").read_text())["claims"][0]
    # make every run unfinished (its last record dropped) and damage its checkpoint
    folders = sorted(p for p in (out / "runs").iterdir() if (p / "state.npz").exists())
    assert folders
    for folder in folders:
        rec = folder / "records.json"
        rec.write_text(json.dumps(json.loads(rec.read_text())[:-1]))
        (folder / "stopped_early").unlink(missing_ok=True)
        _cut(folder / damaged)
    capsys.readouterr()
    assert paper.main(args + ["--fresh"]) == 0
    err = capsys.readouterr().err
    for folder in folders:
        assert f"{folder.name}/{damaged}" in err, err
    after = json.loads((out / "ledger.json").read_text())["claims"][0]
    assert "BadZipFile" not in after["evidence"]
    assert (after["verdict"], after["toolkit_value"]) == (before["verdict"],
                                                          before["toolkit_value"])
