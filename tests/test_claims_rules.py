"""The verdict rules of the measured claims: each can give every verdict it claims to.

The SPH runs are expensive; their rules are plain functions of the evidence, so
here each is fed evidence that passes and evidence pushed past the rule (a
measurement perturbed beyond its tolerance), and must answer accordingly.
"""
import pytest

from ringtheory.claims import annulus, double_ring, ring


def _growth_rows(measured_over_paper, measured_over_full):
    return [{"measured": 1.0, "paper": 1.0 / measured_over_paper, "full": 1.0 / measured_over_full}]


@pytest.mark.parametrize("dev_paper, dev_full, want", [
    (1.002, 1.002, "confirmed"),        # the measurement's own ~0.2 %
    (1.05, 1.002, "corrected"),         # only the full linearisation within 1 %
    (1.05, 1.05, "not reproduced"),     # neither
])
def test_growth_verdict(dev_paper, dev_full, want):
    assert ring.growth_verdict(_growth_rows(dev_paper, dev_full)) == want


def _onset_rows(ratio):
    return [{"measured_periods": 4.0 * ratio, "predicted_periods": 4.0},
            {"measured_periods": 3.9, "predicted_periods": 4.0}]


def test_onset_verdict():
    assert ring.onset_verdict(_onset_rows(1.02), 1.7e-7) == "confirmed"
    assert ring.onset_verdict(_onset_rows(1.2), 1.7e-7) == "not reproduced"       # 20 % late
    assert ring.onset_verdict(_onset_rows(1.02), 0.5) == "not reproduced"         # implausible noise
    never = [{"measured_periods": None, "predicted_periods": 4.0}]
    assert ring.onset_verdict(never, 1.7e-7) == "not reproduced"


def test_fig2_verdict():
    # the quick ledger's measured sequence (widths, eccentricities at 0.2, 4.1, 5.8 periods)
    w, e, onset = [4.4e-7, 2.6e-3, 1.25e-2], [2.9e-4, 9.5e-4, 1.9e-3], 2.46e-3
    assert ring.fig2_verdict(w, e, onset) == "confirmed"
    assert ring.fig2_verdict([w[0], w[1], 2 * w[1]], e, onset) == "not reproduced"   # no growth
    assert ring.fig2_verdict(w, [e[0], e[1], e[0]], onset) == "not reproduced"       # not eccentric
    assert ring.fig2_verdict(w, e, onset, tiny=True) == "confirmed"
    assert ring.fig2_verdict([w[1], w[0]], e, onset, tiny=True) == "not reproduced"


def _dr_row(sep, onsets, own, merged, max_sep):
    return {"separation_h": sep, "onset_periods": onsets, "onset_own_periods": own,
            "indistinguishable_periods": merged, "max_separation_h": max_sep}


def test_double_ring_verdict():
    good = [_dr_row(1.0, [4.0, 4.1], [4.2, 4.0], 1.0, 1.5),
            _dr_row(3.0, [3.8, 4.3], [4.1, 4.2], 7.5, 4.0)]
    assert double_ring.double_ring_verdict(good)[0] == "confirmed"
    drift = [dict(good[0], max_separation_h=2.5), good[1]]          # the quick ledger's failure
    verdict, tests = double_ring.double_ring_verdict(drift)
    assert verdict == "not reproduced" and not tests["one_band_below"]
    outer_first = [good[0], dict(good[1], onset_periods=[4.3, 3.8])]
    assert double_ring.double_ring_verdict(outer_first)[0] == "not reproduced"


def test_annulus_verdicts():
    assert annulus.fig1_verdict(0.036, [0.05, 0.03, 0.02])[0] == "confirmed"
    assert annulus.fig1_verdict(0.08, [0.05, 0.03, 0.02])[0] == "not reproduced"     # L1 > 5 %
    assert annulus.fig1_verdict(0.03, [0.02, 0.03, 0.04])[0] == "not reproduced"     # grows
    assert annulus.nu_verdict(0.955) == "confirmed"
    assert annulus.nu_verdict(0.90) == "corrected"
    v = {"onset_revolutions": 9.0, "first_ring": 0}
    assert annulus.inner_edge_verdict([v]) == "confirmed"
    assert annulus.inner_edge_verdict([dict(v, onset_revolutions=1.84)]) == "not reproduced"
    assert annulus.inner_edge_verdict([dict(v, first_ring=3)]) == "not reproduced"
    assert annulus.inner_edge_verdict([dict(v, onset_revolutions=None)]) == "not reproduced"
