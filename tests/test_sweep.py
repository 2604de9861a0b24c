"""ringtheory.sweep: tasks, checkpoints, resume, failures, and the same results on a
real dask.distributed cluster (LocalCluster of worker processes, and a scheduler and
worker started as subprocesses) as in-process."""
import json
import logging
import os
import pathlib
import re
import socket
import subprocess
import sys
import time

import pytest

from ringtheory import engine, sweep
from ringtheory.claims import LedgerConfig
from ringtheory.sweep import Task, run_sweep, sph_run

ROOT = pathlib.Path(__file__).resolve().parents[1]
# worker processes and subprocesses must import this checkout of ringtheory
ENV = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
           MPLBACKEND="Agg")
#: wall and CPU times printed in the evidence ("12.3 s", "4.80 us CPU per particle-step",
#: an extrapolated "6.1e+11 years") are the one thing allowed to differ
TIMING = re.compile(r"\d+(\.\d+)?(e[+-]?\d+)? (s|us|years)\b")


#: data fields that hold timings, or numbers derived from them (costs)
TIMING_KEYS = {"cost", "wall", "cpu", "wall_s", "cpu_s", "seconds", "cpu_us_per_particle_step",
               "remedy1"}


def _mask(v):
    if isinstance(v, str):
        return TIMING.sub("<t> s", v)
    if isinstance(v, dict):
        return {k: ("<t>" if k in TIMING_KEYS else _mask(x)) for k, x in v.items()}
    if isinstance(v, list):
        return [_mask(x) for x in v]
    if isinstance(v, float):
        return float(f"{v:.6g}")  # the same computation; summation order may differ in the ulp
    return v


def masked(entries):
    return [_mask(dict(e)) for e in entries]


def small_ring_tasks(out=None):
    """Four cheap SPH runs (40 particles, a third of an orbit) and one that fails."""
    obs = [{"name": "ring_width"}, {"name": "fourier_amplitude", "k": 3},
           {"name": "angular_momentum_drift"}]
    tasks = []
    for seed in (1, 2):
        for alpha in (0.05, 0.1):
            snap = None if out is None else str(out / f"s{seed}_a{alpha}.npz")
            tasks.append(Task(key=f"seed{seed}_alpha{alpha}", func=sph_run,
                              kwargs={"scene": "ring",
                                      "params": {"n": 40, "noise": 1e-4, "seed": seed,
                                                 "alpha": alpha},
                                      "t_end": 1.5, "observables": obs, "snapshot": snap}))
    tasks.insert(2, Task(key="bad", func=sph_run,
                         kwargs={"scene": "ring", "params": {"n": -3}, "t_end": 1.0,
                                 "observables": obs}))
    return tasks


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
            distributed.Client(cluster) as c:
        yield c


# --------------------------------------------------------------------------------------
# tasks and the serial engine
# --------------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, name", [
    (dict(key="a/b", func="m:f"), "key"),
    (dict(key="", func="m:f"), "key"),
    (dict(key="a", func="m.f"), "func"),
    (dict(key="a", func="m:f", kwargs=[1]), "kwargs"),
    (dict(key="a", func="m:f", kwargs={"x": object()}), "kwargs"),
])
def test_task_rejects_bad_fields(kwargs, name):
    with pytest.raises(ValueError, match=name):
        Task(**kwargs)


def test_task_names_its_function_as_checkpoints_before_the_engine_did(tmp_path):
    """A task holds its function (no import by name); its checkpoint digest is the one
    the string form "module:function" had, so sweep checkpoints written before the
    engine are still resumed."""
    kwargs = {"scene": "ring", "params": {"n": 20}, "t_end": 0.1,
              "observables": [{"name": "ring_width"}]}
    by_object = Task("r", sph_run, kwargs)
    by_name = Task("r", "ringtheory.sweep:sph_run", kwargs)
    assert by_object.digest == by_name.digest and by_object.resolve() is by_name.resolve()
    # the digest as the pre-engine sweep wrote it: sha256 of the canonical JSON
    import hashlib

    old = hashlib.sha256(json.dumps({"func": "ringtheory.sweep:sph_run", "kwargs": kwargs},
                                    sort_keys=True, separators=(",", ":")).encode()).hexdigest()
    assert by_object.digest == old
    first = run_sweep([by_name], out=tmp_path, progress=False)[0]
    again = run_sweep([by_object], out=tmp_path, progress=False)[0]
    assert again.resumed and again.value == first.value
    with pytest.raises(ValueError, match="module-level function"):
        Task("l", lambda: 1)


def test_run_sweep_rejects_repeated_keys_and_non_tasks(tmp_path):
    t = Task(key="a", func="builtins:dict")
    with pytest.raises(ValueError, match="distinct keys"):
        run_sweep([t, t], progress=False)
    with pytest.raises(ValueError, match=r"tasks\[0\]"):
        run_sweep(["a"], progress=False)
    (tmp_path / "f").write_text("x")
    with pytest.raises(ValueError, match="out must be a directory"):
        run_sweep([t], out=tmp_path / "f", progress=False)


def test_serial_sweep_order_failure_checkpoint_and_resume(tmp_path):
    tasks = small_ring_tasks(tmp_path)
    res = run_sweep(tasks, out=tmp_path / "ck", progress=False)
    assert [r.key for r in res] == [t.key for t in tasks]
    bad = res[2]
    assert not bad.ok and "ValueError" in bad.error and "Traceback" in bad.traceback
    assert all(r.ok for i, r in enumerate(res) if i != 2)
    # seeds are parameters: the two seeds give different noise, the same seed the same numbers
    w = {r.key: r.value["observables"]["ring_width"] for r in res if r.ok}
    assert w["seed1_alpha0.05"] != w["seed2_alpha0.05"]
    # big arrays stay on disk: the value is the observables and the snapshot's path
    assert pathlib.Path(res[0].value["snapshot"]).is_file()
    assert len(json.dumps(res[0].value)) < 1000
    saved = sorted(p.name for p in (tmp_path / "ck").glob("*.json"))
    assert saved == sorted(f"{t.key}.json" for t in tasks)
    # resume: the four good tasks come from their checkpoints, the failed one is retried
    again = run_sweep(tasks, out=tmp_path / "ck", progress=False)
    assert [r.resumed for r in again] == [True, True, False, True, True]
    assert [r.value for r in again if r.ok] == [r.value for r in res if r.ok]
    # a checkpoint of other parameters under the same key is not reused
    changed = Task(key=tasks[0].key, func=tasks[0].func,
                   kwargs={**tasks[0].kwargs, "t_end": 1.0})
    assert not run_sweep([changed], out=tmp_path / "ck", progress=False)[0].resumed


def test_sweep_on_local_cluster_equals_serial(client, tmp_path):
    serial = run_sweep(small_ring_tasks(), progress=False)
    dist = run_sweep(small_ring_tasks(), client=client, out=tmp_path, progress=False)
    assert [r.key for r in dist] == [r.key for r in serial]
    assert [r.ok for r in dist] == [r.ok for r in serial] == [True, True, False, True, True]
    # bit for bit: the same code on the same numbers in another process
    assert [r.value for r in dist] == [r.value for r in serial]
    assert dist[2].error == serial[2].error and "Traceback" in dist[2].traceback
    workers = {r.worker for r in dist}
    assert all(w.startswith("tcp://") for w in workers)


@pytest.mark.parametrize("ids", [
    ["period_5.4"],
    # fig1 (framework-test size) runs two SPH annulus runs as cluster tasks
    pytest.param(["period_5.4", "fig1"], marks=pytest.mark.slow),
])
def test_ledger_on_local_cluster_equals_serial(client, tmp_path, ids):
    from ringtheory import paper

    serial = paper.run_ledger(LedgerConfig(out=tmp_path / "s", progress=False, tiny=True), ids)
    config = LedgerConfig(out=tmp_path / "d", progress=False, tiny=True)
    dist = paper.run_ledger(config, ids,
                            executor=engine.ClusterExecutor(client, "dask test cluster"))
    assert masked([c.ledger_entry() for c in dist]) == masked([c.ledger_entry() for c in serial])
    saved = json.loads((tmp_path / "d" / "results" / f"{ids[-1]}.json").read_text())
    assert saved["engine"] == "dask test cluster"
    if "fig1" in ids:
        assert (tmp_path / "d" / "fig1_annulus.png").is_file()  # written by a worker


@pytest.mark.slow
def test_claims_sharing_runs_compute_each_run_once(client, tmp_path):
    """fig1 and nu read the same annulus runs: on the cluster each run is one task."""
    from distributed import get_task_stream

    from ringtheory import paper

    ids = ["fig1", "nu_alpha_h_c_over_8"]
    serial = paper.run_ledger(LedgerConfig(out=tmp_path / "s", progress=False, tiny=True), ids)
    with get_task_stream(client) as ts:
        dist = paper.run_ledger(LedgerConfig(out=tmp_path / "d", progress=False, tiny=True),
                                ids, executor=engine.ClusterExecutor(client))
    runs = [d["key"] for d in ts.data if str(d["key"]).startswith("ringtheory-run-")]
    n_runs = len(list((tmp_path / "d" / "runs").iterdir()))
    from ringtheory.experiments.annulus import annulus_settings

    st = annulus_settings(LedgerConfig(tiny=True))
    # the long series and the Fig. 1 resolutions: each run once, as one task
    want = len(st["series"]) + len(set(st["resolution"]) | {st["fig_rings"]})
    # one task key per run folder; a claim that asks for a run whose task was already
    # released submits the key again, and that task resumes the finished run from disk
    assert n_runs == want and len(set(runs)) == n_runs
    assert masked([c.ledger_entry() for c in dist]) == masked([c.ledger_entry() for c in serial])


# --------------------------------------------------------------------------------------
# a scheduler and a worker started as processes, as on a cluster
# --------------------------------------------------------------------------------------

def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(proc):
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)


@pytest.fixture
def scheduler_address(tmp_path):
    pytest.importorskip("distributed")
    bindir = pathlib.Path(sys.executable).parent
    dask_cli = [str(bindir / "dask")] if (bindir / "dask").exists() else [
        sys.executable, "-m", "distributed.cli.dask_scheduler"]
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs, logs = [], []
    try:
        logs.append(log := open(tmp_path / "scheduler.log", "w"))  # noqa: SIM115 (closed below)
        procs.append(subprocess.Popen(dask_cli + ["scheduler", "--host", "127.0.0.1", "--port",
                                                  str(port), "--no-dashboard"],
                                      env=ENV, stdout=log, stderr=subprocess.STDOUT))
        logs.append(wlog := open(tmp_path / "worker.log", "w"))  # noqa: SIM115
        procs.append(subprocess.Popen(dask_cli + ["worker", address, "--nthreads", "1",
                                                  "--nworkers", "1", "--no-dashboard",
                                                  "--local-directory", str(tmp_path / "w")],
                                      env=ENV, stdout=wlog, stderr=subprocess.STDOUT))
        from distributed import Client

        deadline = time.time() + 90
        while True:  # wait until the worker has joined
            try:
                with Client(address, timeout="5s") as c:
                    if c.scheduler_info()["workers"]:
                        break
            except OSError:
                pass
            if time.time() > deadline or any(p.poll() is not None for p in procs):
                raise RuntimeError("dask scheduler/worker did not start:\n"
                                   + (tmp_path / "scheduler.log").read_text()
                                   + (tmp_path / "worker.log").read_text())
            time.sleep(0.5)
        yield address
    finally:  # stop both, also when the test fails
        for p in reversed(procs):
            _stop(p)
        for f in logs:
            f.close()


def _paper(args, tmp_path):
    return subprocess.run([sys.executable, "-m", "ringtheory", "paper", *args],
                          capture_output=True, text=True, env=ENV, timeout=300, cwd=tmp_path)


@pytest.mark.parametrize("args", [
    ["--only", "period_5.4"],
    # fig1 (framework-test size) submits its SPH runs as tasks from inside the worker
    pytest.param(["--tiny", "--only", "period_5.4", "--only", "fig1"], marks=pytest.mark.slow),
])
def test_paper_on_a_scheduler_equals_serial(scheduler_address, tmp_path, args):
    serial = _paper(args + ["--out", str(tmp_path / "s")], tmp_path)
    assert serial.returncode == 0, serial.stderr
    dist = _paper(args + ["--out", str(tmp_path / "d"), "--scheduler", scheduler_address],
                  tmp_path)
    assert dist.returncode == 0, dist.stderr
    docs = [json.loads((tmp_path / d / "ledger.json").read_text()) for d in ("s", "d")]
    ledger = [doc["claims"] for doc in docs]
    assert masked(ledger[0]) == masked(ledger[1]) and len(ledger[0]) == args.count("--only")
    assert f"engine: dask scheduler {scheduler_address}" in dist.stdout
    assert docs[0]["meta"]["engine"] == "serial"
    assert docs[1]["meta"]["engine"].startswith(f"dask scheduler {scheduler_address}")
    assert f"Engine: dask scheduler {scheduler_address}" in (tmp_path / "d" / "ledger.md").read_text()
    assert "Engine: serial" in (tmp_path / "s" / "ledger.md").read_text()
    # the fixture's worker is started by `dask worker`, whose nanny sets the trim variable
    assert "MALLOC_TRIM_THRESHOLD_=65536 in this worker's environment" in dist.stderr


def test_local_cluster_workers_do_not_get_the_nannys_trim_threshold():
    """dask's nanny sets MALLOC_TRIM_THRESHOLD_=65536 in each worker, which makes NumPy's
    large temporaries cost a mapping each (the SPH step ~3.7 times the CPU,
    benchmarks/bench_worker_env.py); the engine's LocalCluster drops it."""
    distributed = pytest.importorskip("distributed")
    from ringtheory.engine import WORKER_ENVIRON_UNSET, open_executor, worker_environment_warning

    def env():
        return {k: os.environ.get(k) for k in WORKER_ENVIRON_UNSET}

    with open_executor(workers=1) as ex:
        seen = ex.client.run(env)
        warned = ex.client.run(worker_environment_warning)
    assert list(seen.values()) == [{k: os.environ.get(k) for k in WORKER_ENVIRON_UNSET}]
    assert list(warned.values()) == [worker_environment_warning()]
    # control: a LocalCluster with dask's defaults does set it (so the check can fail)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cl, distributed.Client(cl) as c:
        plain = c.run(env)
    assert list(plain.values())[0]["MALLOC_TRIM_THRESHOLD_"] == "65536"


# --------------------------------------------------------------------------------------
# the extra missing, the sweep command, resume after a kill
# --------------------------------------------------------------------------------------

def test_without_the_extra_the_flags_say_so_and_serial_works(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    # simulate an install without dask: importing distributed (or dask) fails
    (site / "sitecustomize.py").write_text(
        "import sys\nsys.modules['distributed'] = None\nsys.modules['dask'] = None\n")
    env = dict(ENV, PYTHONPATH=str(site) + os.pathsep + ENV["PYTHONPATH"])
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"scene": "ring", "fixed": {"n": 20}, "t_end": 0.1,
                                "observables": ["ring_width"]}))
    for cmd in (["paper", "--only", "period_5.4", "--out", str(tmp_path / "p"), "--workers", "2"],
                ["paper", "--only", "period_5.4", "--out", str(tmp_path / "p"),
                 "--scheduler", "tcp://127.0.0.1:1"],
                ["sweep", str(spec), "--out", str(tmp_path / "s"), "--workers", "2"]):
        proc = subprocess.run([sys.executable, "-m", "ringtheory", *cmd], capture_output=True,
                              text=True, env=env, timeout=120)
        assert proc.returncode != 0, cmd
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and 'pip install "ringtheory[distributed]"' in lines[0], proc.stderr
    proc = subprocess.run([sys.executable, "-m", "ringtheory", "paper", "--only", "period_5.4",
                           "--out", str(tmp_path / "p"), "--quiet"],
                          capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0 and "engine: serial" in proc.stdout, proc.stderr


def _sweep(args, **kw):
    return subprocess.run([sys.executable, "-m", "ringtheory", "sweep", *args],
                          capture_output=True, text=True, env=ENV, timeout=300, **kw)


def _spec(path, **over):
    spec = {"scene": "ring", "fixed": {"n": 40, "noise": 1e-4},
            "axes": {"seed": [1, 2, 3], "alpha": [0.05, 0.1]}, "t_end": 2.0,
            "observables": ["ring_width", {"name": "fourier_amplitude", "k": 4},
                            "energy_drift"]}
    spec.update(over)
    path.write_text(json.dumps(spec))
    return path


def _account(stderr):
    m = re.search(r"(\d+) runs: (\d+) computed, (\d+) resumed", stderr)
    assert m, stderr
    return tuple(int(x) for x in m.groups())


def test_sweep_command_writes_table_and_charts(tmp_path):
    spec = _spec(tmp_path / "grid.json")
    proc = _sweep([str(spec), "--out", str(tmp_path / "o")])
    assert proc.returncode == 0, proc.stderr
    rows = json.loads((tmp_path / "o" / "table.json").read_text())
    assert len(rows) == 6 and {(r["seed"], r["alpha"]) for r in rows} == {
        (s, a) for s in (1, 2, 3) for a in (0.05, 0.1)}
    assert all(r["ok"] and r["ring_width"] > 0 and r["fourier_amplitude_k4"] > 0 for r in rows)
    csv_lines = (tmp_path / "o" / "table.csv").read_text().splitlines()
    assert len(csv_lines) == 7 and csv_lines[0].startswith("key,seed,alpha,ring_width")
    for col in ("ring_width", "fourier_amplitude_k4", "energy_drift"):
        assert (tmp_path / "o" / f"{col}.png").stat().st_size > 1000
    assert _account(proc.stderr) == (6, 6, 0)
    # stderr to a pipe: the opening line, one progress line at the start and one at the
    # end (the six runs take less than the 30 s between two), and the account; a line per
    # run only with --verbose
    lines = proc.stderr.splitlines()
    assert len(lines) <= 4 and "\r" not in proc.stderr, lines
    assert lines[-2].startswith("[sweep] 6/6 runs done"), lines
    loud = _sweep([str(spec), "--out", str(tmp_path / "o"), "--verbose"])
    assert len([x for x in loud.stderr.splitlines() if x.startswith("[sweep ")]) == 6


@pytest.mark.skipif(sys.version_info < (3, 11), reason="TOML specs need tomllib")
def test_toml_spec_reads_as_its_json_twin(tmp_path):
    toml = tmp_path / "grid.toml"
    toml.write_text('scene = "double_ring"\nt_end = 0.5\nobservables = ["eccentricity_rms", '
                    '{name = "ring_width", ring = 1}]\n[fixed]\nn = 30\n[axes]\n'
                    "separation = [1.0, 3.0]\n")
    twin = tmp_path / "grid.json"
    twin.write_text(json.dumps({"scene": "double_ring", "t_end": 0.5, "fixed": {"n": 30},
                                "axes": {"separation": [1.0, 3.0]},
                                "observables": ["eccentricity_rms",
                                                {"name": "ring_width", "ring": 1}]}))
    spec = sweep.load_spec(toml)
    assert spec == sweep.load_spec(twin)
    tasks, points = sweep.sweep_tasks(spec, tmp_path / "o")
    assert points == [{"separation": 1.0}, {"separation": 3.0}]
    assert tasks[1].kwargs["params"] == {"n": 30, "separation": 3.0}
    (tmp_path / "bad.toml").write_text("scene = ")
    with pytest.raises(sweep.SpecError, match="not valid TOML"):
        sweep.load_spec(tmp_path / "bad.toml")


@pytest.mark.parametrize("change, field", [
    ({"scene": "rings"}, "'scene'"),
    ({"fixed": {"nn": 3}}, "'fixed.nn'"),
    ({"axes": {"seed": []}}, "'axes.seed'"),
    ({"axes": {"n": [20]}, "fixed": {"n": 20}}, "'fixed' and 'axes'"),
    ({"t_end": -1}, "'t_end'"),
    ({"t_end": "long"}, "'t_end'"),
    ({"observables": ["width"]}, r"'observables\[0\]'"),
    ({"observables": [{"name": "fourier_amplitude"}]}, r"'observables\[0\].k'"),
    ({"observables": [{"name": "ring_width", "k": 2}]}, r"'observables\[0\].k'"),
    ({"runs": 3}, "unknown spec field"),
])
def test_spec_errors_name_the_field(tmp_path, change, field):
    spec = _spec(tmp_path / "bad.json", **change)
    with pytest.raises(sweep.SpecError, match=field):
        sweep.load_spec(spec)


def test_sweep_command_bad_input_is_one_line(tmp_path):
    (tmp_path / "bad.json").write_text("{not json")
    (tmp_path / "file").write_text("x")
    spec = _spec(tmp_path / "ok.json")
    for args in ([str(tmp_path / "bad.json"), "--out", str(tmp_path / "o")],
                 [str(tmp_path / "missing.json"), "--out", str(tmp_path / "o")],
                 [str(spec), "--out", str(tmp_path / "file")]):
        proc = _sweep(args)
        assert proc.returncode != 0 and "Traceback" not in proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr


def test_killed_sweep_resumes_and_computes_only_the_rest(tmp_path):
    spec = _spec(tmp_path / "grid.json", t_end=4.0, observables=["ring_width"])
    out = tmp_path / "o"
    proc = subprocess.Popen([sys.executable, "-m", "ringtheory", "sweep", str(spec), "--out",
                             str(out), "--quiet"], env=ENV, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 240
        while len(list((out / "tasks").glob("run*.json"))) < 2:
            assert proc.poll() is None, "the sweep ended before it could be killed"
            assert time.time() < deadline
            time.sleep(0.05)
        proc.kill()
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    done = len(list((out / "tasks").glob("run*.json")))
    assert 2 <= done < 6, "kill the sweep before it finished"
    before = {p.name: p.read_text() for p in (out / "tasks").glob("run*.json")}
    again = _sweep([str(spec), "--out", str(out)])
    assert again.returncode == 0, again.stderr
    assert _account(again.stderr) == (6, 6 - done, done)
    # the checkpoints of the first session were read, not rewritten
    assert all((out / "tasks" / k).read_text() == v for k, v in before.items())
    assert len(json.loads((out / "table.json").read_text())) == 6


def test_the_run_budget_reaches_the_claims_on_a_cluster(tmp_path, cluster_claim_tasks):
    """run_ledger passes config.run_budget_s to every claim task, and compute_claim (the
    task function, passed as the function itself) applies it: fig1's runs pause there as
    in the serial ledger."""
    from ringtheory import paper

    config = LedgerConfig(out=tmp_path / "d", progress=False, tiny=True, run_budget_s=1e-9)
    seen = cluster_claim_tasks(config, ["fig1"])
    assert [t.kwargs["run_budget_s"] for t in seen] == [1e-9]
    assert seen[0].func is paper.compute_claim and seen[0].name == "ringtheory.paper:compute_claim"
    got = paper.compute_claim(**seen[0].kwargs)
    assert not got["error"] and got["claim"]["data"]["incomplete_runs"]
    serial = paper.run_ledger(LedgerConfig(out=tmp_path / "s", progress=False, tiny=True,
                                           run_budget_s=1e-9), ["fig1"])[0]
    assert got["claim"]["data"]["incomplete_runs"] == serial.data["incomplete_runs"]
