"""The README's Python examples run as written, and its two set-up commands
are the ones .ci/run relies on."""
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
BLOCKS = re.findall(r"```python\n(.*?)```", README, re.S)


def test_readme_has_python_examples():
    assert BLOCKS, "README.md lost its Python examples"


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_python_block_runs(index):
    exec(compile(BLOCKS[index], f"README.md block {index}", "exec"), {})


def test_readme_setup_commands():
    bash = re.findall(r"```bash\n(.*?)```", README, re.S)
    setup = [b.strip() for b in bash if b.strip().startswith("python3 -m venv")]
    assert setup == [
        'python3 -m venv .venv && . .venv/bin/activate && pip install . && ringtheory paper',
        'python3 -m venv .venv && . .venv/bin/activate && pip install ".[test]" && python -m pytest',
    ]
    # .ci/run must run the same test command
    assert "python -m pytest" in (ROOT / ".ci" / "run").read_text()


# -- the README's example commands, run from a fresh clone ------------------------------
#: README commands not run here, each with why (everything else in a ```bash block that
#: starts with ``ringtheory`` is run): the quick and full ledgers, the Reynolds sweeps and
#: the cluster forms take minutes to hours or a running scheduler
EXPENSIVE = {
    "ringtheory paper": "the quick ledger, about 4 minutes",
    "ringtheory paper --out DIR": "the quick ledger",
    "ringtheory paper --full": "over an hour",
    "ringtheory paper --full --run-budget 2": "hours",
    "ringtheory paper --only fig1_reynolds --only breakup_origin": "the Reynolds scan, ~2 min",
    "ringtheory sweep studies/reynolds.json --out rey11": "minutes of SPH",
    "ringtheory sweep studies/reynolds_21.json --out rey21 --workers 2": "a dask cluster, long",
    "ringtheory sweep studies/reynolds_21_adaptive.json --out rey21ad": "about an hour",
    "ringtheory paper --workers 2": "the quick ledger on a dask cluster",
    "ringtheory paper --scheduler tcp://HOST:8786": "needs a running scheduler",
}


def _commands():
    """``(command, heredoc files)`` of every ``ringtheory`` line in the README's bash
    blocks: comments dropped, a ``[--a | --b]`` synopsis dropped, files a block writes
    with ``cat > F <<'X'`` kept for the commands after them."""
    out = []
    for block in re.findall(r"```bash\n(.*?)```", README, re.S):
        files = {f: body for f, _, body in
                 re.findall(r"cat > (\S+) <<'(\w+)'\n(.*?)\n\2", block, re.S)}
        for line in block.splitlines():
            cmd = re.sub(r"\s+#.*$", "", line).strip()
            cmd = re.sub(r"\s*\[[^\]]*\]", "", cmd).strip()
            if cmd.startswith("ringtheory ") and cmd not in EXPENSIVE:
                out.append((cmd, files))
    return out


COMMANDS = _commands()


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    """A fresh clone of the committed tree (what a new user gets), or the tree itself
    when it is not a git checkout."""
    import shutil
    import subprocess

    where = tmp_path_factory.mktemp("clone") / "ringtheory"
    if shutil.which("git") and (ROOT / ".git").exists():
        subprocess.run(["git", "clone", "-q", str(ROOT), str(where)], check=True,
                       capture_output=True, timeout=120)
        return where
    return ROOT


def test_readme_commands_are_found():
    found = {c for c, _ in COMMANDS}
    assert any(c.startswith("ringtheory simulate") for c in found)
    assert "ringtheory paper --only eq19" in found
    assert "ringtheory sweep grid.json --out grid_out" in found


@pytest.mark.parametrize("command,files", COMMANDS, ids=[c for c, _ in COMMANDS])
def test_readme_command_runs_in_a_fresh_clone(clone, tmp_path, command, files):
    import os
    import shlex
    import subprocess
    import sys

    for name, body in files.items():
        (tmp_path / name).write_text(body + "\n")
    env = {**os.environ, "PYTHONPATH": str(clone), "MPLBACKEND": "Agg"}
    argv = [sys.executable, "-m", "ringtheory", *shlex.split(command)[1:], "--quiet"]
    proc = subprocess.run(argv, cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "Traceback" not in proc.stderr, proc.stderr[-2000:]
