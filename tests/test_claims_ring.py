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
    # reported beside the claim (not its seed): the white noise whose predicted onset is 4.0
    from ringtheory.experiments.ring import noise_for_onset, paper_ring_h
    from ringtheory.spectrum import growth_rates, predict_onset

    h = paper_ring_h()
    amp = noise_for_onset(4.0, h, 0.1 * h)
    got = predict_onset(growth_rates(N, A_RING, h, ALPHA, C, model="full"), amp, 0.1 * h)
    assert abs(got.periods - 4.0) < 1e-3
    # the fastest mode e-folds in ~0.42 periods, so 4 periods from noise 1e-7..1e-6 of a
    # to a width 2e-3: ~10x single-precision round-off, ~4e9 x double precision
    assert 1e-8 < amp < 1e-5


def test_lattice_perturbation_reads_a_known_displacement():
    # the seed measurement: a ring displaced by known q, sigma (the scene's own rng) is read
    # back; 1e-6 displacements, so the linear projection is exact to ~1e-12 relative
    from ringtheory.experiments.ring import _lattice_perturbation

    scene = sph.ring(N, A_RING, h=0.02, alpha=ALPHA, c=C, noise=1e-6, seed=3)
    rng = np.random.default_rng(3)
    q, sigma = 1e-6 * rng.standard_normal(N), 1e-6 * rng.standard_normal(N)
    got_q, got_s, got_dq, got_ds = _lattice_perturbation(scene)
    assert np.max(np.abs(got_q - q)) < 1e-11 and np.max(np.abs(got_s - sigma)) < 1e-11
    # the velocity error against the lattice's: v_phi = r Omega along the displaced azimuth,
    # so (to first order) -sigma radially and q azimuthally
    assert np.max(np.abs(got_dq + sigma)) < 1e-11 and np.max(np.abs(got_ds - q)) < 1e-11


def test_roundoff_seed_is_machine_epsilon():
    from ringtheory.experiments.ring import paper_ring_h, roundoff_seed

    h = paper_ring_h()
    # float32: rounding a coordinate |x| < 0.9 to single precision errs by at most half an
    # ulp, ulp <= 2^-24 (binade [0.5, 1)), uniformly: rms <= 2^-24 / sqrt(12), / a = 0.9;
    # smaller coordinates round finer, so the rms lies between half that and that
    _, seed = roundoff_seed(h, "float32")
    top = 2.0**-24 / math.sqrt(12) / A_RING
    for key in ("q_rms", "sigma_rms"):
        assert 0.5 * top < seed[key] <= top, (key, seed[key], top)
    # float64: the lattice's own error -- q from rounding cos, sin and a * (..) (a few
    # 2^-53 / sqrt(12) / a), sigma dominated by the rounding of Theta_i = 2 pi i / n itself
    # (ulp 2^-51 for Theta in [4, 2 pi)): between 2^-55 .. 2^-53 and 2^-53 .. 2^-51
    _, seed = roundoff_seed(h, "float64")
    assert 2.0**-55 < seed["q_rms"] < 2.0**-53, seed
    assert 2.0**-53 < seed["sigma_rms"] < 2.0**-51, seed
    with pytest.raises(ValueError, match="precision"):
        roundoff_seed(h, "float16")


def _mutated_onset(alpha_factor=1.0, seed_factor=1.0):
    """The float32 round-off seed's predicted onset (periods) with the viscosity (so the
    growth rate, ~ g = 2 alpha c h / epsilon) or the seed scaled, and the fastest rate's
    ratio to the unscaled one."""
    from ringtheory.experiments.ring import paper_ring_h, roundoff_seed
    from ringtheory.spectrum import growth_rates, predict_onset

    h = paper_ring_h()
    _, seed = roundoff_seed(h, "float32")
    spec = growth_rates(N, A_RING, h, ALPHA * alpha_factor, C, model="full")
    ref = growth_rates(N, A_RING, h, ALPHA, C, model="full")
    pred = predict_onset(spec, seed["q_rms"] * seed_factor, 0.1 * h,
                         azimuthal_amplitude=seed["sigma_rms"] * seed_factor)
    return float(pred.periods), float(spec.growth_rate.max() / ref.growth_rate.max())


@pytest.mark.parametrize("alpha_factor, rate_factor, seed_factor, want", [
    (1.0, 1.0, 1.0, "confirmed"),          # the float32 set-up: 5.0 periods
    (0.75, 0.8, 1.0, "not reproduced"),    # fastest rate -20 %: 6.2 periods, the paper wrong
    (1.3, 1.2, 1.0, "confirmed"),          # +20 %: 4.2 periods, still the paper's
    (1.0, 1.0, 10.0, "confirmed"),         # 10x the seed: 4.0 periods
    (1.0, 1.0, 0.1, "not reproduced"),     # 10x less: 6.01 periods, just past the window
    (1.0, 1.0, 2.8e-9, "not reproduced"),  # the float64 set-up's seed: 13 periods
])
def test_onset_rule_mutations(alpha_factor, rate_factor, seed_factor, want):
    # mutation test of ring_onset's rule: the growth rate (through alpha: the fastest rate
    # is not proportional to alpha, so alpha is chosen for the rate) or the seed changed,
    # SPH taken to follow linear theory (measured = predicted, as it does within 6 %)
    from ringtheory.claims.ring import ONSET_RULE

    periods, rate_ratio = _mutated_onset(alpha_factor, seed_factor)
    assert abs(rate_ratio - rate_factor) < 0.01, rate_ratio
    row = {"precision": "float32", "measured_periods": periods, "predicted_periods": periods}
    assert ONSET_RULE([], [row]) == want, periods


def test_onset_window_edge_at_a_tenth_of_the_seed():
    # the window's width in seeds: a 10x smaller float32 seed lands on its upper edge
    # (6 periods), and 20 % slower growth just past it, so "about four" admits ~3.4
    # decades of seed, not the 11 of the former noise window; recorded here so that a
    # change of the window, the seed or the rate shows
    periods, _ = _mutated_onset(seed_factor=0.1)
    assert 5.9 < periods < 6.1, periods


def test_fig2_from_float32_roundoff_is_late():
    # fig2 is 'not reproduced': seeded by float32 round-off the ring reaches only ~0.14 of
    # the onset width at 4.1 periods (onset ~4.9), though it is broad and eccentric at 5.8
    from ringtheory.claims.ring import FIG2_RULE
    from ringtheory.experiments.ring import paper_ring_h, roundoff_seed

    h = paper_ring_h()
    state, _ = roundoff_seed(h, "float32")
    widths, ecc = [], []
    for x in (0.2, 4.1, 5.8):
        state = sph.run(state, x * PERIOD, progress=False)
        widths.append(sph.ring_width(state, 0))
        ecc.append(float(np.sqrt(np.mean(sph.eccentricities(state) ** 2))))
    assert widths[0] < 0.1 * h and 0.05 < widths[1] / (0.1 * h) < 0.3, widths
    assert widths[2] >= 3 * widths[1] and ecc[2] >= 3 * ecc[0], (widths, ecc)
    assert FIG2_RULE(widths, ecc, 0.1 * h, (0.2, 4.1, 5.8)) == "not reproduced"
    # the mutation under which the paper is right: the float32 round-off x 10 (the
    # displacement and velocity errors from the float64 lattice scaled) is at onset by 4.1
    exact, _ = roundoff_seed(h, "float64")
    rounded, _ = roundoff_seed(h, "float32")
    state = exact.with_(
        positions=exact.positions + 10 * (rounded.positions - exact.positions),
        velocities=exact.velocities + 10 * (rounded.velocities - exact.velocities))
    widths, ecc = [], []
    for x in (0.2, 4.1, 5.8):
        state = sph.run(state, x * PERIOD, progress=False)
        widths.append(sph.ring_width(state, 0))
        ecc.append(float(np.sqrt(np.mean(sph.eccentricities(state) ** 2))))
    assert FIG2_RULE(widths, ecc, 0.1 * h, (0.2, 4.1, 5.8)) == "confirmed", (widths, ecc)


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
    assert claim_fig2(config).verdict == "not reproduced"
