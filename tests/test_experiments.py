"""The experiments layer (issue 22 item 1): each module runs alone, one annulus scene factory.

``python -m ringtheory.experiments.<name> --help`` shows the module's header (its
equations, what it measures, how to run it); a tiny run writes the experiment's result as
strict JSON; the annulus set-up variants come from the same factory as every other annulus
run (their scenes are the scene builder's, bit for bit).  About 5 s.
"""
import importlib
import json

import numpy as np
import pytest

MODULES = ("annulus", "annulus_setup", "annulus_cut", "annulus_reynolds", "ring", "double_ring")


@pytest.mark.parametrize("name", MODULES)
def test_help_shows_the_header(name, capsys):
    module = importlib.import_module(f"ringtheory.experiments.{name}")
    with pytest.raises(SystemExit) as stop:
        module.main(["--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    first = module.__doc__.strip().splitlines()[0]
    assert first in out
    for section in ("Equations", "What it measures", "Run alone"):
        assert section in module.__doc__, f"{name}: no '{section}' in the header"


def test_a_tiny_run_alone_writes_its_result(tmp_path, capsys):
    from ringtheory.experiments import annulus_cut
    from ringtheory.experiments.config import LedgerConfig

    assert annulus_cut.main(["--out", str(tmp_path), "--quiet"]) == 0
    path = tmp_path / "annulus_cut.json"
    assert capsys.readouterr().out.strip() == str(path)
    got = json.loads(path.read_text())
    # the same runs, read back by the function the claim calls
    again = annulus_cut.cut_runs(LedgerConfig(tiny=True, out=tmp_path, progress=False))
    assert [r["onsets"] for r in got["runs"]] == [r["onsets"] for r in again]
    assert [r["steps"] for r in got["runs"]] == [r["steps"] for r in again]


@pytest.mark.parametrize("kw", [{}, {"radial_velocity": "zero"}, {"switch": True},
                                {"radial_velocity": "torque"}])
def test_one_annulus_factory_for_the_setup_variants(kw):
    # the factory passes the variants' keywords through to the scene builder unchanged
    from ringtheory.experiments.annulus import annulus_particles, make_scene
    from ringtheory.paper_setup import ANNULUS
    from ringtheory.sph import annulus

    n = 3
    dr = (ANNULUS.r2 - ANNULUS.r1) / n
    ref = annulus(n, annulus_particles(n), r1=ANNULUS.r1, r2=ANNULUS.r2, r0=ANNULUS.r0,
                  l=ANNULUS.l, nu=ANNULUS.nu, h=1.5 * dr,
                  **{"radial_velocity": "pringle", "switch": False, **kw})
    got = make_scene(n, **kw)
    for field in ("positions", "velocities", "masses"):
        np.testing.assert_array_equal(getattr(got, field), getattr(ref, field))
    assert got.params == ref.params
