"""Double-ring claim (section 3): its verdict re-obtained independently.

``double_ring_2h`` is 'not reproduced', and the verdict stands on the paper's own
statement: rings 3h apart do break up inner-first at the same phase of their own
orbits, but after 10 periods they are still two radial peaks, not "indistinguishable
after eight orbits" (never merged).  Also measured, not part of the rule (the paper
does not print it): two rings 1h apart (inside the paper's 2h) do not stay one band --
the viscous shear pushes them apart and after the break-up their centres are more than
2h apart.  Checked with the SPH module's own scene and diagnostics, another noise seed.
"""
import math

import numpy as np
import pytest

from ringtheory import sph
from ringtheory.claims import LedgerConfig

PERIOD = 2 * math.pi * 0.9**1.5


def _mean_radii(state):
    x = np.asarray(state.positions)
    r = np.hypot(x[:, 0], x[:, 1])
    idx = np.asarray(state.scene.ring_index)
    return r[idx == 0].mean(), r[idx == 1].mean()


def _run_pair(separation, periods, seed):
    from ringtheory.experiments.ring import noise_for_onset, paper_ring_h

    h = paper_ring_h()
    noise = noise_for_onset(4.0, h, 0.1 * h)
    scene = sph.double_ring(separation, n=200, radius=0.9, h=h, alpha=0.07, c=0.05,
                            noise=noise, seed=seed)
    return h, scene, sph.run(scene, periods * PERIOD, progress=False)


def test_rings_closer_than_2h_do_not_stay_one_band():
    # 1h apart: the shear torque pushes the rings apart (inner in, outer out), and once
    # broken up their centres are more than 2h apart: not "one ring"
    h, scene, state = _run_pair(1.0, 10.0, seed=5)
    r0, r1 = _mean_radii(state)
    assert (r1 - r0) / h > 2.0, (r1 - r0) / h
    # the pair forces conserve angular momentum, so the drift is the viscous torque
    assert abs(sph.angular_momentum(state) / sph.angular_momentum(scene) - 1) < 1e-10


def test_rings_farther_than_2h_still_two_peaks_after_ten_periods():
    # 3h apart: after 10 periods (8 orbits and more) the two broken rings are still two
    # radial peaks: centre distance above 2 x their rms width (unimodality bound)
    h, _, state = _run_pair(3.0, 10.0, seed=5)
    r0, r1 = _mean_radii(state)
    w0, w1 = sph.ring_width(state)
    assert (r1 - r0) > 2.0 * np.sqrt(0.5 * (w0**2 + w1**2)), (r1 - r0, w0, w1)


@pytest.mark.slow  # the quick ledger (tests/test_paper.py) covers this path
def test_tiny_double_ring_claim_runs(tmp_path):
    from ringtheory.claims.double_ring import claim_double_ring_2h

    got = claim_double_ring_2h(LedgerConfig(out=tmp_path, progress=False, tiny=True))
    assert got.id == "double_ring_2h" and "separation 1 h" in got.evidence
    # tiny shrinks the runs (2 periods), not the rule: no onset within 2 periods
    assert got.verdict == "not reproduced"


@pytest.mark.slow
def test_ledger_double_ring_verdict_quick(tmp_path):
    # `python -m pytest -m slow tests/test_claims_double_ring.py` (about 25 s)
    from ringtheory.claims.double_ring import claim_double_ring_2h

    got = claim_double_ring_2h(LedgerConfig(out=tmp_path, progress=False))
    assert got.verdict == "not reproduced"
    rows = {r["separation_h"]: r for r in got.data["rows"]}
    # what is reproduced: above 2h the inner ring breaks up first, at the outer's phase
    for sep in (2.5, 3.0):
        a, b = rows[sep]["onset_periods"]
        assert a < b
    # ... after about four of its own periods (3.98 and 3.99 measured)
    assert got.data["tests"]["onset_above"] and got.data["tests"]["phase_above"]
    # what is not: one peak by the printed eight orbits; the verdict stands on it alone
    assert not got.data["tests"]["merged_above"]
    assert got.data["failing_tests"] == ["merged_above"]
    assert "never merged" in got.evidence and got.falsifiable is True
