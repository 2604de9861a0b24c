"""The growth of the inner-edge perturbation measured from the run records
(``experiments.edge_growth``), and the rules that read it: ``breakup_origin`` on growth
rates (each of its three answers reached, and what each physical input changes) and
``lyubarskij_spiral`` (the continuum through its one adapter)."""
import math
import sys
import types

import numpy as np
import pytest
from edge_growth_support import PLATEAU_DR, STEADY_DR, STEADY_K, synthetic_run

from ringtheory.claims.reynolds import (
    ARTIFACT,
    GENUINE,
    UNDETERMINED,
    BreakupOrigin,
    SpiralPresent,
    growth_measurement,
)
from ringtheory.experiments.edge_growth import (
    continuum_spectrum,
    edge_growth,
    exponential_phase,
    section2_rate,
)


# --- the exponential phase ----------------------------------------------------------------
def test_the_phase_recovers_a_rate_and_stops_at_the_floor_and_the_ceiling():
    t = np.linspace(0.0, 20.0, 81)
    a = np.maximum(1e-9, 1e-9 * np.exp(2.0 * (t - 5.0)))
    p = exponential_phase(t, a, ceiling=0.01)
    # the plateau's last point or two fit within the 10 % residual: <= 1 % on the rate
    assert p["rate"] == pytest.approx(2.0, rel=0.01)
    assert a[p["end"]] < 0.01 <= a[p["end"] + 1]
    assert 4.5 <= p["window"][0] <= 5.0
    # the seed (the fitted line at the phase start) is the plateau to within the growth
    # over one sample interval, exp(2 x 0.25): where in that interval growth began is unknown
    assert 1e-9 / math.exp(2.0 * 0.25) <= p["seed"] <= 1e-9 * 1.01


@pytest.mark.parametrize("factor", [0.8, 1.2])
def test_a_rate_changed_by_20_percent_is_measured_as_changed(factor):
    t = np.linspace(0.0, 20.0, 81)
    a = np.maximum(1e-9, 1e-9 * np.exp(2.0 * factor * (t - 5.0)))
    assert exponential_phase(t, a)["rate"] == pytest.approx(2.0 * factor, rel=0.01)


def test_a_zero_sample_before_the_phase_does_not_hide_it():
    t = np.linspace(0.0, 20.0, 81)
    a = np.maximum(1e-9, 1e-9 * np.exp(2.0 * (t - 5.0)))
    a[:3] = 0.0                                  # e.g. a mode absent from the set-up
    assert exponential_phase(t, a)["rate"] == pytest.approx(2.0, rel=0.01)


def test_noise_or_too_few_e_folds_is_no_phase():
    t = np.linspace(0.0, 10.0, 41)
    rng = np.random.default_rng(0)
    assert exponential_phase(t, 1e-6 * np.exp(rng.normal(0.0, 0.5, t.size))) is None
    assert exponential_phase(t, 1e-6 * np.exp(0.1 * t)) is None        # 1 e-fold in all


@pytest.mark.parametrize("bad, name", [([1.0, math.nan, 2.0, 3.0], "amplitude"),
                                       ([1.0, 2.0], "amplitude")])
def test_bad_amplitudes_are_refused_by_name(bad, name):
    with pytest.raises(ValueError, match=name):
        exponential_phase([0.0, 1.0, 2.0, 3.0], bad)


# --- one run's growing mode -------------------------------------------------------------
def test_edge_growth_finds_the_mode_its_rate_seed_and_the_steady_response_apart():
    x = synthetic_run()
    g = edge_growth(x)
    assert g["k"] == 90 and g["k_over_n"] == pytest.approx(0.45)
    assert g["wavelength_spacings"] == pytest.approx(200 / 90)
    assert g["rate"] == pytest.approx(x["synthetic_rate"], rel=0.01)
    # the seed is the growing mode's plateau (to within one 0.25-revolution sample
    # interval's growth), not the steady k = 6 response
    step = math.exp(x["synthetic_rate"] * 0.25 * x["t"][-1] / x["revolutions"][-1])
    assert PLATEAU_DR / step <= g["seed_dr"] <= PLATEAU_DR * 1.01
    assert g["steady"] == {"k": STEADY_K, "amplitude_dr": STEADY_DR}
    assert g["epsilon"] == pytest.approx(x["synthetic_epsilon"], rel=1e-12)
    assert g["section2"]["coupled_over_measured"] == pytest.approx(1.0, rel=0.01)
    assert g["section2"]["isolated"]["rate"] > 1.2 * g["section2"]["coupled"]["rate"]
    assert g["place"] == 0 and g["first_breakup_rings"] == [0]
    assert [w["fit"] for w in g["long_waves"]] == [None, None, None]     # nothing long grows


def test_edge_growth_of_records_without_a_spectrum_is_none():
    x = synthetic_run()
    for r in x["records"]:
        del r["spectrum0"]
    assert edge_growth(x) is None


def test_section2_rate_is_the_spectrums_cubic_and_its_one_k_path_the_same_root():
    from ringtheory.spectrum import growth_rates

    spec = growth_rates(338, 0.755, 0.0214, 0.07, 0.0747, gm=900.0)
    full = section2_rate(338, 0.755, 0.0214, 0.07, 0.0747, gm=900.0, epsilon=1.3)
    iso = section2_rate(338, 0.755, 0.0214, 0.07, 0.0747, gm=900.0)
    assert iso["fastest_k"] == spec.fastest_k
    assert iso["fastest_rate"] == pytest.approx(spec.growth_rate[spec.fastest_k], rel=1e-12)
    one = section2_rate(338, 0.755, 0.0214, 0.07, 0.0747, gm=900.0, epsilon=1.3, k=126,
                        fastest=False)
    at = section2_rate(338, 0.755, 0.0214, 0.07, 0.0747, gm=900.0, epsilon=1.3, k=126)
    assert one["rate"] == pytest.approx(at["rate"], rel=1e-12) and one["fastest_k"] is None
    assert full["fastest_rate"] < iso["fastest_rate"]


def test_section2_rate_with_a_denser_ring_is_slower_and_refuses_a_bad_epsilon():
    a = section2_rate(200, 0.9, 0.0283, 0.07, 0.05)
    b = section2_rate(200, 0.9, 0.0283, 0.07, 0.05, epsilon=1.5 * a["epsilon"])
    assert b["fastest_rate"] < a["fastest_rate"] and b["fastest_k"] == a["fastest_k"]
    with pytest.raises(ValueError, match="epsilon"):
        section2_rate(200, 0.9, 0.0283, 0.07, 0.05, epsilon=-1.0)


# --- breakup_origin on growth rates ------------------------------------------------------
def _lattice(rate=10.0, coupled=11.0, k_over_n=0.45):
    return {n: {"rate": rate, "k": int(k_over_n * 50 * n), "k_over_n": k_over_n,
                "coupled_rate": coupled} for n in (11, 21)}


def test_each_answer_of_the_origin_rule_is_reachable():
    rule = BreakupOrigin()
    quiet = [{"m": m, "rate": 0.05 * m} for m in range(1, 17)]     # fastest 0.8: 12x slower
    assert rule.answer(_lattice(), quiet)[0] == ARTIFACT
    assert rule(ARTIFACT) == "confirmed"
    low = {n: {"rate": 3.0, "k": 2, "k_over_n": 2 / (50 * n), "coupled_rate": 40.0}
           for n in (11, 21)}
    assert rule.answer(low, [{"m": 2, "rate": 2.6}, {"m": 1, "rate": 1.0}])[0] == GENUINE
    assert rule(GENUINE) == "not reproduced"
    assert rule.answer(_lattice(), None)[0] == UNDETERMINED
    assert rule(UNDETERMINED) == "not reproduced"


@pytest.mark.parametrize("mutation", [
    "continuum 5x slower only", "lattice k = 0.2 n", "rate 1.5x section 2",
    "one resolution", "a resolution unmeasured"])
def test_each_input_of_the_artifact_answer_can_take_it_away(mutation):
    rule = BreakupOrigin()
    sph, cont = _lattice(), [{"m": 1, "rate": 0.8}]
    assert rule.answer(sph, cont)[0] == ARTIFACT
    if mutation == "continuum 5x slower only":
        cont = [{"m": 1, "rate": 2.0}]
    elif mutation == "lattice k = 0.2 n":
        sph = _lattice(k_over_n=0.2)
    elif mutation == "rate 1.5x section 2":
        sph = _lattice(rate=16.5)
    elif mutation == "one resolution":
        sph = {11: sph[11]}
    else:
        sph[21] = None
    assert rule.answer(sph, cont)[0] == UNDETERMINED


def test_the_genuine_answer_needs_the_continuums_m_and_rate_at_every_resolution():
    rule = BreakupOrigin()
    low = {n: {"rate": 3.0, "k": 2, "k_over_n": 0.001, "coupled_rate": 40.0} for n in (11, 21)}
    assert rule.answer(low, [{"m": 2, "rate": 3.6}])[0] == GENUINE       # 20 % off
    assert rule.answer(low, [{"m": 2, "rate": 4.2}])[0] == UNDETERMINED  # 40 % off
    assert rule.answer(low, [{"m": 3, "rate": 3.0}])[0] == UNDETERMINED  # another m
    low[21] = dict(low[21], rate=5.0)
    assert rule.answer(low, [{"m": 2, "rate": 3.0}])[0] == UNDETERMINED  # not at 21 rings


def test_the_rule_reads_the_measurement_of_a_run():
    m = growth_measurement(edge_growth(synthetic_run()))
    assert m["k"] == 90 and m["coupled_rate"] == pytest.approx(m["rate"], rel=0.01)
    sph = {7: m, 11: m}
    assert BreakupOrigin().answer(sph, [{"m": 1, "rate": m["rate"] / 20}])[0] == ARTIFACT


# --- the continuum's one door and the spiral claim ------------------------------------------
class _Mode:
    def __init__(self, m, rate):
        self.m, self.rate, self.rate_per_rev_r1, self.r_peak = m, rate, rate * 4.5, 0.82


def _fake_global_modes(monkeypatch, rates):
    """``ringtheory.global_modes`` with growth_spectrum returning ``rates(zeta, gm)`` for
    every m, recording its calls."""
    calls = []
    mod = types.ModuleType("ringtheory.global_modes")

    def growth_spectrum(m_values, *, profile, nu, gm, zeta_over_nu=2.0, beta=0.0, n_r=None):
        calls.append({"m": tuple(m_values), "nu": nu, "gm": gm, "zeta": zeta_over_nu})
        return [_Mode(m, rates(zeta_over_nu, gm)) for m in m_values]

    mod.growth_spectrum = growth_spectrum
    monkeypatch.setitem(sys.modules, "ringtheory.global_modes", mod)
    return calls


def test_the_continuum_door_is_none_without_the_solver_and_passes_the_run(monkeypatch):
    monkeypatch.setitem(sys.modules, "ringtheory.global_modes", None)
    assert continuum_spectrum({"nu": 2.5e-4, "gm": 4.0}, 2.0) is None
    calls = _fake_global_modes(monkeypatch, lambda zeta, gm: -1.0)
    spec = continuum_spectrum({"nu": 2.5e-4, "gm": 4.0}, 1 / 3, m_values=(1, 2))
    assert [g.m for g in spec] == [1, 2]
    assert calls == [{"m": (1, 2), "nu": 2.5e-4, "gm": 4.0, "zeta": 1 / 3}]


def test_the_spiral_rule_needs_growth_faster_than_the_background_spreads():
    rule = SpiralPresent()
    assert rule.present([{"m": 1, "rate": 1.3}], 1.2) is True
    assert rule.present([{"m": 1, "rate": 1.1}], 1.2) is False
    assert rule.present([{"m": 0, "rate": 9.0}], 1.2) is False          # axisymmetric
    assert rule.present(None, 1.2) is None


def test_the_spiral_claim_reads_each_stress_from_the_continuum(monkeypatch, tmp_path):
    from ringtheory.claims import LedgerConfig
    from ringtheory.claims.reynolds import claim_lyubarskij_spiral

    # the Navier-Stokes stress grows (10/time, above 3 nu / l^2 = 1.2), the SPH one decays
    _fake_global_modes(monkeypatch, lambda zeta, gm: 10.0 if zeta < 1 else -0.5)
    claim = claim_lyubarskij_spiral(LedgerConfig(tiny=True, out=tmp_path, progress=False))
    assert claim.data["present"] == {"SPH (zeta = 2 nu)": False,
                                     "Navier-Stokes (zeta = nu/3)": True}
    assert claim.verdict == "not reproduced"
    _fake_global_modes(monkeypatch, lambda zeta, gm: 10.0)
    claim = claim_lyubarskij_spiral(LedgerConfig(tiny=True, out=tmp_path, progress=False))
    assert claim.verdict == "confirmed"
