"""The annulus set-up claims (ringtheory.claims.annulus_setup): their verdict rules give
either answer when the evidence is pushed past them, and the claims run."""
import json
import math

import numpy as np
import pytest

from ringtheory.claims import LedgerConfig
from ringtheory.claims import annulus_setup as A
from ringtheory.experiments.annulus import revolution_r1

REV = revolution_r1()


def _variant(l1_of_rev, end_rev, breakup_rev=None, step=0.25):
    revs = np.arange(step, end_rev + 1e-9, step)
    t = list(revs * REV)
    l1 = [l1_of_rev(r) for r in revs]
    return {"agreement": A.agreement(t, l1, None if breakup_rev is None else breakup_rev * REV)}


def test_variants_verdict():
    good = _variant(lambda r: 0.02, 12.0)                      # within 5 % past ten revolutions
    assert A.variants_verdict([good]) == "confirmed"
    late = _variant(lambda r: 0.02 if r < 6 else 0.06, 12.0)   # departs at 6 rev
    assert A.variants_verdict([late]) == "not reproduced"
    assert A.variants_verdict([late, good]) == "confirmed"      # "some variant"
    short = _variant(lambda r: 0.02, 5.0)                      # stopped before its horizon
    assert A.variants_verdict([short]) == "not reproduced"
    # an inner-edge break-up near ten revolutions is the horizon: agreement until it is enough
    broke = _variant(lambda r: 0.02 if r <= 8 else 0.5, 9.0, breakup_rev=8.0)
    assert A.variants_verdict([broke]) == "confirmed"
    assert broke["agreement"]["held_until_t"] == pytest.approx(8.0 * REV)
    after = _variant(lambda r: 0.02 if r < 7 else 0.5, 9.0, breakup_rev=8.0)
    assert A.variants_verdict([after]) == "not reproduced"
    assert after["agreement"]["first_above_t"] == pytest.approx(7.0 * REV)
    # ... but agreement up to a break-up at 3 revolutions is not "for ten revolutions"
    early = _variant(lambda r: 0.02 if r <= 3 else 0.5, 4.0, breakup_rev=3.0)
    assert A.variants_verdict([early]) == "not reproduced"
    assert not early["agreement"]["late_enough"] and early["agreement"]["reached"]


def test_torque_verdict():
    t = [0.0, 1.0, 2.0, 3.0]
    assert A.torque_verdict(t, [0.99, 0.95, 1.08, 0.2], 2.0)[0] == "confirmed"   # 3.0 is after
    verdict, held, first = A.torque_verdict(t, [0.99, 0.95, 0.85, 0.2], 2.0)
    assert (verdict, held, first) == ("not reproduced", 1.0, 2.0)
    assert A.torque_verdict(t, [0.99, 1.11, 1.0, 1.0], 3.0)[0] == "not reproduced"
    assert A.torque_verdict(t, [0.85, 1.0, 1.0, 1.0], 3.0)[1] is None
    # the horizon must be reached: the same good fractions, but the run ends at 3.0 before
    # a horizon at 5.0 (no break-up by the end of a run that stops early), cannot confirm
    assert A.torque_verdict(t, [0.99, 0.95, 1.08, 1.0], 3.0)[0] == "confirmed"
    assert A.torque_verdict(t, [0.99, 0.95, 1.08, 1.0], 5.0)[0] == "not reproduced"
    assert A.horizon_reached(t, 3.0) and not A.horizon_reached(t, 5.0)
    assert not A.horizon_reached([], 1.0)
    # a NaN fraction is off, not within
    assert A.torque_verdict(t, [0.99, float("nan"), 1.0, 1.0], 3.0)[0] == "not reproduced"


def test_mechanism_verdict():
    t = [0.0, 1.0, 2.0, 3.0, 4.0]
    up = [0.01, 0.012, 0.015, 0.02, 0.5]                   # 4.0 is after the break-up at 3.0
    assert A.mechanism_verdict(t, up, 3.0, 2.0, 1.0, 1.0, 2.0)[0] == "confirmed"
    down = [0.09, 0.05, 0.04, 0.03, 0.5]                   # the quick run's shape
    verdict, tests = A.mechanism_verdict(t, down, 3.0, 2.0, 1.0, 1.0, 2.0)
    assert verdict == "not reproduced" and not tests["grows"] and tests["drag_at_apastron"]
    # growth, but the drag is larger at periastron; or apastron away from the neighbour
    assert A.mechanism_verdict(t, up, 3.0, 1.0, 2.0, 1.0, 2.0)[0] == "not reproduced"
    assert A.mechanism_verdict(t, up, 3.0, 2.0, 1.0, 2.5, 2.0)[0] == "not reproduced"
    # rising slope but ending below the start is not growth
    dip = [0.05, 0.01, 0.02, 0.04, 0.5]
    assert A.mechanism_verdict(t, dip, 3.0, 2.0, 1.0, 1.0, 2.0)[1]["grows"] is False
    # a rise of a few per cent inside the wobble of the samples is not growth
    wobble = [0.0446, 0.0475, 0.0431, 0.0468, 0.0472]
    w = A.mechanism_verdict(t, wobble, 4.0, 2.0, 1.0, 1.0, 2.0)[1]
    assert w["slope"] > 0 and w["e_last"] > w["e_first"] and not w["grows"]
    assert w["rise"] < A.GROWTH_SIGNIFICANCE * w["scatter"]
    # too few samples before the break-up to tell
    assert A.mechanism_verdict(t, up, 0.5, 2.0, 1.0, 1.0, 2.0)[0] == "not reproduced"
    # the window starts at ring 0's isolation: a fall before it does not count
    late_up = [0.09, 0.02, 0.03, 0.04, 0.5]
    assert A.mechanism_verdict(t, late_up, 3.0, 2.0, 1.0, 1.0, 2.0)[0] == "not reproduced"
    assert A.mechanism_verdict(t, late_up, 3.0, 2.0, 1.0, 1.0, 2.0, 1.0)[0] == "confirmed"


def test_mechanism_reads_the_nonaxisymmetric_eccentricity():
    # the quick run's shape in the window: e_rms ~ 0.045 is the m = 0 breathing, wobbling;
    # the m >= 1 part (E and the residual) rises 24x.  The rule reads the latter.
    t = [0.0, 1.0, 2.0, 3.0, 4.0]
    breathing = [0.0446, 0.0475, 0.0431, 0.0468, 0.0472]
    rest = [1.4e-4, 3e-4, 6e-4, 1.5e-3, 3.4e-3]
    recs = [{"e_coherent": 1e-9, "e_incoherent": x, "e_breathing": b} for x, b in
            zip(rest, breathing)]
    e_na = [A.nonaxisymmetric_eccentricity(r) for r in recs]
    e_rms = [math.hypot(b, x) for b, x in zip(breathing, rest)]     # the fit is orthogonal
    assert A.mechanism_verdict(t, e_na, 4.0, 2.0, 1.0, 1.0, 2.0)[0] == "confirmed"
    assert A.mechanism_verdict(t, e_rms, 4.0, 2.0, 1.0, 1.0, 2.0)[0] == "not reproduced"
    # mutation: the non-axisymmetric part not growing (flat, or falling) -> not reproduced,
    # whatever the breathing does
    for flat in ([1e-3] * 5, rest[::-1]):
        recs = [{"e_coherent": 0.0, "e_incoherent": x, "e_breathing": 0.01 * (1 + k)}
                for k, x in enumerate(flat)]
        e_na = [A.nonaxisymmetric_eccentricity(r) for r in recs]
        assert A.mechanism_verdict(t, e_na, 4.0, 2.0, 1.0, 1.0, 2.0)[0] == "not reproduced"
    # the m = 1 part counts too: a growing fixed ellipse is non-axisymmetric
    recs = [{"e_coherent": x, "e_incoherent": 0.0, "e_breathing": 0.05} for x in rest]
    assert A.mechanism_verdict(t, [A.nonaxisymmetric_eccentricity(r) for r in recs], 4.0,
                               2.0, 1.0, 1.0, 2.0)[0] == "confirmed"


def _recheck(cid, data, verdict):
    """Each claim's verdict recomputed from its own data."""
    if cid == "annulus_setup_variants":
        assert A.variants_verdict(data["series"]) == verdict
    elif cid == "annulus_torque":
        assert A.torque_verdict(data["t"], data["torque_fraction"],
                                data["horizon_t"])[0] == verdict
        assert data["reached_horizon"] == A.horizon_reached(data["t"], data["horizon_t"])
        assert data["horizon_t"] <= 10.0 * REV * (1 + 1e-12)   # the break-up or ten revolutions
    else:
        ts = data["tests"]
        want = "confirmed" if (ts["grows"] and ts["drag_at_apastron"]
                               and ts["apastron_near_neighbour"]) else "not reproduced"
        assert want == verdict
        assert A.mechanism_verdict(data["t"], data["e_nonaxisymmetric"],
                                   None if data["onset_revolutions"]
                                   is None else data["onset_revolutions"] * REV,
                                   data["drag_apastron"], data["drag_periastron"],
                                   data["gap_near_apastron_h"], data["gap_near_periastron_h"],
                                   data["window_start_t"])[1] == ts


CLAIMS = {"annulus_torque": A.claim_annulus_torque,
          "annulus_setup_variants": A.claim_annulus_setup_variants,
          "inner_edge_mechanism": A.claim_inner_edge_mechanism}


def test_tiny_setup_claims_run_and_resume(tmp_path):
    config = LedgerConfig(out=tmp_path, progress=False, tiny=True)
    got = {cid: fn(config) for cid, fn in CLAIMS.items()}
    for cid, c in got.items():
        assert c.id == cid
        json.dumps(c.data)                                  # the ledger can store it
        _recheck(cid, c.data, c.verdict)
    # the torque rule's sentence states the horizon test
    assert A.TORQUE_RULE.sentence() in got["annulus_torque"].evidence
    assert "and the run reaches that time" in A.TORQUE_RULE.sentence()
    # a second configuration on the same directory reads the runs back
    again = LedgerConfig(out=tmp_path, progress=False, tiny=True)
    for cid, fn in CLAIMS.items():
        assert fn(again).ledger_entry() == got[cid].ledger_entry()
    labels = [x["label"] for x in got["annulus_setup_variants"].data["series"]]
    from ringtheory.experiments.annulus_setup import setup_settings

    assert len(labels) == len(setup_settings(config)["variants"])


@pytest.mark.slow
def test_quick_setup_claims(tmp_path):
    """Quick mode (7 rings; ~25 s of CPU in all): the verdicts follow from the data, and the
    numbers that the method fixes come out as measured independently."""
    config = LedgerConfig(out=tmp_path, progress=False)
    got = {cid: fn(config) for cid, fn in CLAIMS.items()}
    for cid, c in got.items():
        _recheck(cid, c.data, c.verdict)
    tq = got["annulus_torque"].data
    # t = 0: the mass-weighted interior torque fraction at 7 rings, h = 1.5 dr (0.990,
    # tests/test_sph_annulus_setup.py)
    assert abs(tq["torque_fraction"][0] - 0.990) < 0.005
    # the coupling falls with the ring gap as on the stretched annulus (~1, 0.87, 0.45,
    # 0.10 at gap/h <= 0.8, 1, 1.5, 2): pooled run samples, bands wide for the run's mix
    curve = {c["gap_over_h"][0]: c["median_ratio"] for c in tq["coupling_curve"]}
    assert curve[1.7] < 0.4 < curve[0.8]
    var = {x["label"]: x for x in got["annulus_setup_variants"].data["series"]}
    pringle = var["v_r Pringle, h = 1.5 dr"]
    # the fixed-h departure of the research runs: L1 > 0.05 at 0.30-0.32 rev, > 0.1 at 0.38
    assert 0.25 < pringle["first_above"]["0.05"] < 0.4
    assert var["v_r = 0, h = 1.5 dr"]["l1"][0] > 0.2       # 0.33-0.35 at 0.05 rev
    mech = got["inner_edge_mechanism"].data
    # Pringle's v_r starts ring 0 at e = |v_r| / v_K = 0.103 * 0.807^0.5
    assert mech["e_rms"][0] == pytest.approx(0.10332 * 0.807143 ** 0.5, rel=1e-3)
