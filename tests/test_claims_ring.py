"""Single-ring claims (growth rates, onset, Fig. 2): each verdict re-obtained independently.

The independent route uses the SPH module's own seeding and diagnostics
(``sph.ring(mode=k)``, ``sph.fourier_amplitudes``, ``sph.ring_width``) rather
than ``ringtheory.growth_measurement`` or the claim code, and the linear theory
(``spectrum.growth_rates`` / ``predict_onset``) as the reference.
"""
import math

import numpy as np
import pytest

from ringtheory import sph
from ringtheory.claims import LedgerConfig

N, A_RING, ALPHA, C = 200, 0.9, 0.07, 0.05
PERIOD = 2 * math.pi * A_RING**1.5


@pytest.mark.parametrize("h_factor, k", [(1.0, 100), (1.5, 50)])
def test_growth_verdict_confirmed_by_fourier_amplitudes(h_factor, k):
    # ring_growth_sph is 'confirmed': rate of B_k between two times of a seeded run
    from ringtheory.spectrum import growth_rates

    h = h_factor * 2 * math.pi * A_RING / N
    spec = growth_rates(N, A_RING, h, ALPHA, C, model="paper")
    rate = spec.growth_rate[k]
    scene = sph.ring(N, A_RING, h=h, alpha=ALPHA, c=C, mode=k, amplitude=1e-7)
    t1, t2 = 1.0 / rate, 3.0 / rate
    s1 = sph.run(scene, t1, progress=False)
    b1 = abs(sph.fourier_amplitudes(s1).B[k])
    s2 = sph.run(s1, t2, progress=False)
    b2 = abs(sph.fourier_amplitudes(s2).B[k])
    measured = math.log(b2 / b1) / (t2 - t1)
    # 1 %: the claim's rule; two-point rates of a clean seeded mode reach ~1e-4
    assert abs(measured / rate - 1) < 0.01, (k, measured, rate)


def _onset(scene, width, t_max, every):
    state, t_prev, w_prev = scene, 0.0, sph.ring_width(scene, 0)
    t = 0.0
    while t < t_max:
        t += every
        state = sph.run(state, t, progress=False)
        w = sph.ring_width(state, 0)
        if w >= width:
            frac = math.log(width / w_prev) / math.log(w / w_prev)
            return t_prev + frac * (t - t_prev)
        t_prev, w_prev = t, w
    return None


def test_onset_verdict_confirmed_against_predict_onset():
    # ring_onset is 'confirmed': a noisy ring (a seed the ledger does not use) breaks up
    # when the linear prediction says
    from ringtheory.lattice import h_for_epsilon
    from ringtheory.spectrum import growth_rates, predict_onset

    h = h_for_epsilon(N, 4 / 9) * A_RING
    width = 0.1 * h
    noise = 1e-6
    pred = predict_onset(growth_rates(N, A_RING, h, ALPHA, C, model="full"), noise, width)
    scene = sph.ring(N, A_RING, h=h, alpha=ALPHA, c=C, noise=noise, seed=7)
    t_on = _onset(scene, width, 2 * pred.time, 0.1 * PERIOD)
    # 10 %: the claim's rule (seed-to-seed scatter of a threshold crossing is a few %)
    assert t_on is not None and abs(t_on / pred.time - 1) < 0.10, (t_on, pred.time)


def test_noise_for_four_period_onset():
    from ringtheory.experiments.ring import noise_for_onset, paper_ring_h
    from ringtheory.spectrum import growth_rates, predict_onset

    h = paper_ring_h()
    amp = noise_for_onset(4.0, h, 0.1 * h)
    got = predict_onset(growth_rates(N, A_RING, h, ALPHA, C, model="full"), amp, 0.1 * h)
    assert abs(got.periods - 4.0) < 1e-3
    # the fastest mode e-folds in ~0.19 periods, so 4 periods from noise 1e-7..1e-6 of a
    # to a width 2e-3: a set-up noise, far above round-off
    assert 1e-8 < amp < 1e-5


def test_fig2_sequence_confirmed():
    # fig2 is 'confirmed': intact at 0.2, broadened near 4.1, much broader and eccentric at 5.8
    from ringtheory.experiments.ring import noise_for_onset, paper_ring_h

    h = paper_ring_h()
    amp = noise_for_onset(4.0, h, 0.1 * h)
    state = sph.ring(N, A_RING, h=h, alpha=ALPHA, c=C, noise=amp, seed=11)
    widths, ecc = [], []
    for x in (0.2, 4.1, 5.8):
        state = sph.run(state, x * PERIOD, progress=False)
        widths.append(sph.ring_width(state, 0))
        ecc.append(float(np.sqrt(np.mean(sph.eccentricities(state) ** 2))))
    assert widths[0] < 0.1 * h <= 2 * widths[1]
    assert widths[2] >= 3 * widths[1] and ecc[2] >= 3 * ecc[0], (widths, ecc)


@pytest.mark.slow  # the quick ledger (tests/test_paper.py) covers this path
def test_tiny_ring_claims_run(tmp_path):
    # the claim code end to end on the smallest configuration (framework check only)
    from ringtheory.claims.ring import claim_fig2, claim_ring_growth, claim_ring_onset

    config = LedgerConfig(out=tmp_path, progress=False, tiny=True)
    for fn in (claim_ring_growth, claim_ring_onset, claim_fig2):
        got = fn(config)
        assert got.verdict in ("confirmed", "corrected", "not reproduced") and got.evidence
        for fig in got.figures:
            assert (tmp_path / fig).stat().st_size > 0


@pytest.mark.slow
def test_ledger_ring_verdicts_quick(tmp_path):
    # `python -m pytest -m slow tests/test_claims_ring.py` (about 1.5 minutes)
    from ringtheory.claims.ring import claim_fig2, claim_ring_growth, claim_ring_onset

    config = LedgerConfig(out=tmp_path, progress=False)
    assert claim_ring_growth(config).verdict == "confirmed"
    assert claim_ring_onset(config).verdict == "confirmed"
    assert claim_fig2(config).verdict == "confirmed"
