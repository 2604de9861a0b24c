"""The package's code holds no measurements: no timing logs, no commit hashes, and module
docstrings of at most 25 lines (issue 31, target 6).

Measured figures live in ``benchmarks/`` and in ``docs/design/``; a constant's comment
says why it has its value and names the benchmark that chose it.
"""
import ast
import pathlib
import re

import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / "ringtheory"
FILES = sorted(PACKAGE.rglob("*.py"))

#: the issue's grep pattern, ``\b[0-9a-f]{7,40}\b|CPU-s|µs/|measured on``, made exact: a
#: commit hash is a hex word with both a letter and a digit (a plain decimal such as a
#: doctest's 1.666666666667 is not one), and "measured on" a whole word ("measured
#: onset" is the name of a quantity, not a timing log)
PATTERN = re.compile(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}\b"
                     r"|CPU-s|µs/|\bmeasured on\b")
#: a timing log without those tokens: a duration in CPU or wall seconds per something
TIMING = re.compile(r"\b\d[\d,.]*\s*(?:CPU[- ]?s|s per step|s a step|us per|µs per)\b")
MAX_DOCSTRING_LINES = 25


def _hits(text):
    return [(n, line.strip()) for n, line in enumerate(text.splitlines(), 1)
            if PATTERN.search(line) or TIMING.search(line)]


def test_the_patterns_find_what_they_are_for():
    # each pattern must be able to fail: a log line of the old kind is found
    assert _hits("machine (df2e4ac): 36 claims in 60 minutes (6,982 CPU-s)")
    assert _hits("#: 9-12 us per particle-step, 0.46 s a step")
    assert _hits("the runs were measured on an idle machine")
    assert not _hits("    1.666666666667\n    (100000000, True)\n each measured onset")


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_timing_log_or_commit_hash(path):
    hits = _hits(path.read_text(encoding="utf-8"))
    assert not hits, f"{path.name}: measurements belong in docs/design or benchmarks/: {hits}"


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_module_docstring_is_short(path):
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")), clean=False)
    n = len((doc or "").splitlines())
    assert n <= MAX_DOCSTRING_LINES, (
        f"{path.name}: module docstring of {n} lines; move the design notes to docs/design/")
