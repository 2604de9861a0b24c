"""``ringtheory sweep``: task files named by the task's digest, so specs share a ``--out``.

Before, grid point i of every spec was ``tasks/run{i:04d}.json`` and
``snapshots/run{i:04d}.npz``: a second spec run into the same ``--out`` overwrote the
first's task files and snapshots, and the first, run again, computed everything anew
(while the table it had written pointed to the other spec's snapshots).  Now a key is
``run-`` and the task's digest (:func:`ringtheory.sweep.task_key`); a ``--out`` written
with the old names still resumes.  Tiny rings (20-24 particles, a few steps): the whole
file takes a few seconds.
"""
import json
import re

import pytest

from ringtheory import engine, sph, sweep
from ringtheory.sweep import Task, sph_run

#: two different specs with the same grid shape: under the old names their points collide
SPEC_A = {"scene": "ring", "fixed": {"n": 20, "noise": 1e-4, "seed": 1},
          "axes": {"alpha": [0.05, 0.1]}, "t_end": 0.1,
          "observables": ["ring_width", "angular_momentum_drift"]}
SPEC_B = {"scene": "ring", "fixed": {"n": 24, "noise": 1e-4, "seed": 2},
          "axes": {"alpha": [0.05, 0.1]}, "t_end": 0.2,
          "observables": ["ring_width", "angular_momentum_drift"]}


def _write(path, spec):
    path.write_text(json.dumps(spec))
    return str(path)


def _sweep(capsys, spec_path, out):
    """``ringtheory sweep SPEC --out OUT`` in this process: (computed, resumed), rows."""
    assert sweep.main([spec_path, "--out", str(out), "--quiet"]) == 0
    err = capsys.readouterr().err
    m = re.search(r"(\d+) runs: (\d+) computed, (\d+) resumed", err)
    assert m, err
    rows = json.loads((out / "table.json").read_text())
    return (int(m.group(2)), int(m.group(3))), rows


def _direct(spec, alpha):
    """The run of one grid point, computed here without any checkpoint: the reference."""
    obs = [{"name": o} for o in spec["observables"]]
    return sph_run(spec["scene"], {**spec["fixed"], "alpha": alpha}, spec["t_end"], obs)


def test_two_specs_share_one_out(tmp_path, capsys):
    a, b = _write(tmp_path / "a.json", SPEC_A), _write(tmp_path / "b.json", SPEC_B)
    out = tmp_path / "out"
    (done, resumed), rows_a = _sweep(capsys, a, out)
    assert (done, resumed) == (2, 0)
    (done, resumed), rows_b = _sweep(capsys, b, out)
    assert (done, resumed) == (2, 0)          # nothing of A's is taken for B's
    # the second spec did not overwrite the first's runs: A again is all resumed, same rows
    (done, resumed), again_a = _sweep(capsys, a, out)
    assert (done, resumed) == (0, 2)
    assert again_a == rows_a
    (done, resumed), again_b = _sweep(capsys, b, out)
    assert (done, resumed) == (0, 2) and again_b == rows_b
    # four distinct task files, one per run, and the results are each spec's own
    assert len({r["key"] for r in rows_a + rows_b}) == 4
    assert len(list((out / "tasks").glob("run-*.json"))) == 4
    for spec, rows in ((SPEC_A, rows_a), (SPEC_B, rows_b)):
        for row in rows:
            ref = _direct(spec, row["alpha"])
            assert row["ok"] and row["n_particles"] == spec["fixed"]["n"]
            # the same run, so the same numbers (the sweep's task is sph_run itself)
            assert row["ring_width"] == ref["observables"]["ring_width"]
            assert row["steps"] == ref["steps"]
            state = sph.load_snapshot(row["snapshot"])   # its own snapshot, not the other's
            assert state.n == spec["fixed"]["n"] and state.time == pytest.approx(spec["t_end"])
    assert ({r["ring_width"] for r in rows_a}.isdisjoint(r["ring_width"] for r in rows_b))


def test_a_run_given_twice_or_shared_is_one_key(tmp_path):
    spec = sweep.load_spec(_write(tmp_path / "dup.json",
                                  {**SPEC_A, "axes": {"alpha": [0.05, 0.1, 0.05]}}))
    tasks, points = sweep.sweep_tasks(spec, tmp_path / "o")
    keys = [t.key for t in tasks]
    assert len(set(keys)) == 3 and keys[2] == keys[0] + "-2"
    assert points == [{"alpha": 0.05}, {"alpha": 0.1}, {"alpha": 0.05}]
    # the key does not depend on --out: another directory names the same runs alike
    other, _ = sweep.sweep_tasks(spec, tmp_path / "elsewhere")
    assert [t.key for t in other] == keys
    # and a spec with the same run at another grid place shares its key
    swapped = sweep.load_spec(_write(tmp_path / "swap.json",
                                     {**SPEC_A, "axes": {"alpha": [0.1, 0.05]}}))
    assert [t.key for t in sweep.sweep_tasks(swapped, tmp_path / "o")[0]] == keys[1::-1]


def test_an_out_written_with_the_old_names_resumes(tmp_path, capsys):
    """A --out of an older sweep (run0000.json ..., as its sweep_tasks named them) is read,
    not recomputed, and its table keeps the old keys and snapshots."""
    a = _write(tmp_path / "a.json", SPEC_A)
    out = tmp_path / "old"
    spec = sweep.load_spec(a)
    # what the old sweep_tasks made: key run{i:04d}, snapshot snapshots/run{i:04d}.npz
    old = [Task(key=f"run{i:04d}", func=sph_run,
                kwargs={"scene": "ring", "params": {**spec["fixed"], "alpha": alpha},
                        "t_end": spec["t_end"], "observables": spec["observables"],
                        "snapshot": str((out / "snapshots" / f"run{i:04d}.npz").resolve())})
           for i, alpha in enumerate(SPEC_A["axes"]["alpha"])]
    (out / "snapshots").mkdir(parents=True)       # as the old main did
    first = engine.run_tasks(old, out=out / "tasks", progress=False)
    assert all(r.ok for r in first), [r.error for r in first]
    (done, resumed), rows = _sweep(capsys, a, out)
    assert (done, resumed) == (0, 2)
    assert [r["key"] for r in rows] == ["run0000", "run0001"]
    assert [r["ring_width"] for r in rows] == [r.value["observables"]["ring_width"]
                                               for r in first]
    # a second spec into that directory does not touch the old files, and is right
    before = {p.name: p.read_text() for p in (out / "tasks").glob("*.json")}
    b = _write(tmp_path / "b.json", SPEC_B)
    (done, resumed), rows_b = _sweep(capsys, b, out)
    assert (done, resumed) == (2, 0) and all(r["key"].startswith("run-") for r in rows_b)
    assert all((out / "tasks" / k).read_text() == v for k, v in before.items())
    (done, resumed), again = _sweep(capsys, a, out)
    assert (done, resumed) == (0, 2) and again == rows
