"""One set of habits across derive, paper, simulate and sweep (issue 32, finding 5).

Reproduced first: ``simulate`` took ``--no-progress`` where the others took ``--quiet``;
``--nu -1e-4`` gave argparse's "expected one argument"; ``paper --only fig1_reynold`` listed
the ids without a suggestion; ``derive``'s summary did not say it counts check rows;
``derive --json`` into a folder that takes no file computed everything first; a refused
``simulate`` left its empty folder behind.
"""
import contextlib
import io

import pytest

from ringtheory import derive, paper, sweep
from ringtheory.sph import cli as simulate

COMMANDS = {"derive": derive.main, "paper": paper.main, "simulate": simulate.main,
            "sweep": sweep.main}


@pytest.mark.parametrize("name", COMMANDS)
def test_every_command_takes_the_same_progress_flags(name):
    out = io.StringIO()
    with contextlib.redirect_stdout(out), pytest.raises(SystemExit):
        COMMANDS[name](["--help"])
    text = out.getvalue()
    assert "--quiet" in text and "--no-progress" in text and "--verbose" in text


def test_paper_help_is_short_plain_text():
    """``paper --help`` is at most 30 lines, with no Sphinx markup and no measured time."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out), pytest.raises(SystemExit):
        paper.main(["--help"])
    text = out.getvalue()
    assert len(text.splitlines()) <= 30, text
    assert "``" not in text and ":data:" not in text and "CPU-s" not in text


@pytest.mark.parametrize("argv,text", [
    (["annulus", "--nu", "-1e-4"], "nu must be > 0"),
    (["ring", "--gm", "-1"], "--gm must be > 0"),
    (["ring", "--n", "20", "--dt", "-1"], "dt must be > 0"),
])
def test_simulate_negative_values_reach_the_range_check_and_leave_no_folder(
        tmp_path, capsys, argv, text):
    out = tmp_path / "new" / "run"
    assert simulate.main(argv + ["--out", str(out), "--quiet"]) == 2
    assert text in capsys.readouterr().err
    assert not (tmp_path / "new").exists()


def test_near_miss_names_get_a_suggestion(tmp_path, capsys):
    with pytest.raises(SystemExit):
        paper.main(["--only", "fig1_reynold", "--tiny", "--out", str(tmp_path)])
    assert "did you mean 'fig1_reynolds'?" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        derive.main(["--only", "sectoin3"])
    assert "did you mean 'section3'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        simulate.main(["rng"])
    assert "did you mean 'ring'?" in capsys.readouterr().err


def test_derive_only_takes_a_check_id_and_its_summary_says_what_it_counts(capsys):
    assert derive.main(["--only", "period_5.4", "--quiet"]) == 0
    out, err = capsys.readouterr()
    assert out.splitlines()[-1].startswith("summary: 1 confirmed (1 check rows;")
    assert "ledger claims" in out.splitlines()[-1] and err == ""


def test_derive_json_that_cannot_be_written_is_refused_before_the_work(monkeypatch, capsys,
                                                                       tmp_path):
    target = "/proc/ringtheory-no-such.json"    # /proc takes no new file, even for root
    monkeypatch.setattr(derive, "collect",
                        lambda *a, **k: pytest.fail("derived before checking --json"))
    assert derive.main(["--json", target]) == 1
    assert "--json" in capsys.readouterr().err
