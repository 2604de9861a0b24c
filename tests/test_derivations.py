"""Every script in derivations/ runs to completion (so none can rot).

Each script is run in its own subprocess, as a user would run it
(``python derivations/NAME.py --out DIR``), with a timeout well above the
~60 s budget each script promises.  It must exit 0, print its results, write
nothing outside DIR, and write every PNG its docstring names (````NAME.png````)
into DIR.
"""
import ast
import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCRIPTS = sorted((ROOT / "derivations").glob("*.py"))
TIMEOUT = 300   # s; scripts promise < ~60 s on an idle machine, the CI box is shared and noisy


def promised_pngs(script):
    doc = ast.get_docstring(ast.parse(script.read_text())) or ""
    return sorted(set(re.findall(r"``([A-Za-z0-9_.-]+\.png)``", doc)))


def test_there_are_derivation_scripts():
    assert SCRIPTS, "derivations/ has no scripts"


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_script_has_a_docstring_saying_how_to_run_it(script):
    doc = ast.get_docstring(ast.parse(script.read_text()))
    assert doc and "--out" in doc, f"{script.name}: docstring must say how to run it (with --out)"


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_derivation_script_runs(script, tmp_path):
    out = tmp_path / "out"
    work = tmp_path / "cwd"
    work.mkdir()
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, str(script), "--out", str(out)], cwd=work,
                          capture_output=True, text=True, timeout=TIMEOUT, env=env)
    assert proc.returncode == 0, f"{script.name} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    assert proc.stdout.strip(), f"{script.name} printed nothing"
    stray = sorted(p.name for p in work.iterdir())
    assert not stray, f"{script.name} wrote outside --out: {stray}"
    for png in promised_pngs(script):
        path = out / png
        assert path.is_file() and path.stat().st_size > 1000, f"{script.name} did not write {png}"
