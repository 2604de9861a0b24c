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
