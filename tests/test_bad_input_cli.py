"""Bad input to the command line: one line on stderr, a non-zero exit, never a traceback.

Each case runs ``python -m ringtheory ...`` in a subprocess (the way a user meets it) and
fails before any simulation or derivation starts, so the whole file stays a few seconds
of CPU per case.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from ringtheory import derive

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
GOOD_SPEC = {"scene": "ring", "fixed": {"n": 8}, "t_end": 0.01, "observables": ["ring_width"]}


@pytest.fixture
def files(tmp_path):
    """A folder of damaged inputs: a plain file, a directory named like a spec, bad TOML/JSON."""
    (tmp_path / "afile").write_text("x")
    (tmp_path / "spec_dir.json").mkdir()
    (tmp_path / "bad.toml").write_text("scene = [\n")
    (tmp_path / "bad.json").write_text("{not json")
    (tmp_path / "list.json").write_text("[]")
    (tmp_path / "binary.json").write_bytes(b"\xff\xfe\x00")
    (tmp_path / "no_scene.json").write_text(json.dumps({"t_end": 1, "observables": []}))
    (tmp_path / "good.json").write_text(json.dumps(GOOD_SPEC))
    (tmp_path / "empty.npz").write_bytes(b"")
    return tmp_path


CASES = [
    # (id, argv with {d} for the folder, expected exit code, text the message must contain)
    ("unknown command", ["bogus"], 2, "unknown command"),
    ("derive --only missing", ["derive", "--only", "nonexistent"], 2, "--only"),
    ("derive --json dir", ["derive", "--only", "section1", "--json", "{d}"], 1, "--json"),
    ("derive --json no folder", ["derive", "--only", "section1", "--json", "{d}/none/x.json"], 1,
     "--json"),
    ("derive --json under a file", ["derive", "--only", "section1", "--json", "{d}/afile/x.json"],
     1, "--json"),
    ("paper --out file", ["paper", "--out", "{d}/afile"], 1, "--out"),
    ("paper --workers 0", ["paper", "--workers", "0"], 2, "--workers"),
    ("paper --only unknown", ["paper", "--only", "no-such-claim", "--tiny", "--out", "{d}/rep"], 2,
     "claims"),
    ("simulate --out file", ["simulate", "ring", "--n", "8", "--out", "{d}/afile"], 2, "--out"),
    ("simulate --out under file", ["simulate", "ring", "--n", "8", "--out", "{d}/afile/s"], 2,
     "--out"),
    ("simulate --resume missing", ["simulate", "ring", "--resume", "{d}/none.npz", "--out", "{d}/s"],
     2, "does not exist"),
    ("simulate --resume dir", ["simulate", "ring", "--resume", "{d}/spec_dir.json", "--out", "{d}/s"],
     2, "directory"),
    ("simulate --resume empty", ["simulate", "ring", "--resume", "{d}/empty.npz", "--out", "{d}/s"],
     2, "empty"),
    ("simulate --n -3", ["simulate", "ring", "--n", "-3", "--out", "{d}/s"], 2, "n must"),
    ("sweep missing spec", ["sweep", "{d}/none.json", "--out", "{d}/sw"], 2, "not a file"),
    ("sweep spec is a dir", ["sweep", "{d}/spec_dir.json", "--out", "{d}/sw"], 2, "not a file"),
    ("sweep bad TOML", ["sweep", "{d}/bad.toml", "--out", "{d}/sw"], 2, "TOML"),
    ("sweep bad JSON", ["sweep", "{d}/bad.json", "--out", "{d}/sw"], 2, "JSON"),
    ("sweep binary JSON", ["sweep", "{d}/binary.json", "--out", "{d}/sw"], 2, "JSON"),
    ("sweep spec a list", ["sweep", "{d}/list.json", "--out", "{d}/sw"], 2, "table / object"),
    ("sweep spec without scene", ["sweep", "{d}/no_scene.json", "--out", "{d}/sw"], 2, "scene"),
    ("sweep --out file", ["sweep", "{d}/good.json", "--out", "{d}/afile"], 1, "--out"),
    ("sweep --out under file", ["sweep", "{d}/good.json", "--out", "{d}/afile/sub"], 1,
     "cannot write"),
]


@pytest.mark.parametrize("argv,code,text", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_cli_bad_input_is_one_line_and_an_exit_code(files, argv, code, text):
    argv = [a.replace("{d}", str(files)) for a in argv]
    proc = subprocess.run([sys.executable, "-m", "ringtheory", *argv], capture_output=True,
                          text=True, env=ENV, timeout=300)
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == code, proc.stderr
    assert text in proc.stderr, proc.stderr


def test_derive_json_write_failure_is_reported(monkeypatch, capsys):
    # a write that fails after the derivations (disk full) is one line and exit 1;
    # the derivations themselves are replaced by none (this tests the writing only)
    if not Path("/dev/full").exists():
        pytest.skip("needs /dev/full")
    monkeypatch.setattr(derive, "collect", lambda *a, **k: [])
    assert derive.main(["--only", "section1", "--json", "/dev/full"]) == 1
    assert "cannot write --json" in capsys.readouterr().err
