"""Annulus claims (Fig. 1, nu = alpha h c / 8, inner-edge onset): verdicts re-obtained independently.

Independent routes: the cumulative mass profile M(<r) (no surface-density
estimate at all) for Fig. 1; the growth of the radial mass variance, compared
with the same moment of the exact solution, for nu; the SPH module's own
``ring_width`` for the inner-edge break-up.  All on a 5-ring annulus (1271
particles), the cheapest that resolves the Gaussian (l = 0.025 = 1.25 dr).
"""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from ringtheory import sph
from ringtheory.claims import LedgerConfig
from ringtheory.spreading import surface_density

P = dict(r0=0.85, l=0.025, r1=0.80, r2=0.90)
NU = 2.5e-4
N_RINGS = 5
REV_R1 = 2 * math.pi * 0.8**1.5


@pytest.fixture(scope="module")
def annulus_run():
    scene = sph.annulus(N_RINGS, 1271, nu=NU, **P)
    states = {0.0: scene}
    state = scene
    for t in (0.5, 1.0, 2.0):
        state = sph.run(state, t, progress=False)
        states[t] = state
    return states


def _exact_mass_within(r, t):
    # mass of the exact solution inside r (2 pi r Sigma dr), quadrature
    if t == 0:
        f = lambda x: 2 * math.pi * x * math.exp(-((x - P["r0"]) / P["l"]) ** 2) * (P["r1"] < x < P["r2"])
        return quad(f, P["r1"], min(max(r, P["r1"]), P["r2"]), limit=200)[0]
    g = lambda x: 2 * math.pi * x * float(surface_density(np.array([x]), t, nu=NU, **P)[0])
    return quad(g, 0.5, r, limit=200, points=[P["r0"]])[0]


def _sph_radii_masses(state):
    x = np.asarray(state.positions)
    return np.hypot(x[:, 0], x[:, 1]), np.asarray(state.masses)


def _mass_fraction_error(state):
    # largest difference of the mass fraction inside r, SPH against the exact solution,
    # at the midpoints between the rings (between rings k and k+1 the SPH M(<r) is flat)
    r, m = _sph_radii_masses(state)
    idx = np.asarray(state.scene.ring_index)
    R = np.array([r[idx == k].mean() for k in range(N_RINGS)])
    mids = 0.5 * (R[1:] + R[:-1])
    sph_frac = np.array([m[r < x].sum() for x in mids]) / m.sum()
    exact_total = _exact_mass_within(1.2, state.time)
    exact_frac = np.array([_exact_mass_within(x, state.time) for x in mids]) / exact_total
    return float(np.max(np.abs(sph_frac - exact_frac)))


def test_fig1_not_reproduced_by_cumulative_mass(annulus_run):
    # Fig. 1 'not reproduced': the SPH mass inside r (no surface-density estimate) follows
    # the exact solution's at t = 0.5 and 1, but by t = 2 (0.44 revolutions at r1) it has
    # left it, while no ring has broken up yet (rms scatter far below 0.1 dr), i.e. well
    # before the paper's break-up after ten revolutions.  0.03: the ring discretisation of
    # a 5-ring Gaussian (midpoint against the true cell edge); measured 0.006, 0.009, 0.078.
    assert _mass_fraction_error(annulus_run[0.5]) < 0.03
    assert _mass_fraction_error(annulus_run[1.0]) < 0.03
    assert _mass_fraction_error(annulus_run[2.0]) > 0.03
    dr = 0.1 / N_RINGS
    assert max(sph.ring_width(annulus_run[2.0], k) for k in range(N_RINGS)) < 0.1 * dr


def test_nu_confirmed_by_variance_growth():
    # d var(r) / dt of the mass distribution, SPH against the exact solution (same moment,
    # so curvature terms cancel): the ratio is nu_eff / nu.  7 rings (2491 particles): at
    # 5 rings the rings' own discreteness (Sheppard's dr^2/12, changing as they spread)
    # still biases the variance by ~9 %; at 7 and 11 rings the ratio is 1.03 and 0.98.
    def var_sph(state):
        r, m = _sph_radii_masses(state)
        mean = np.sum(m * r) / m.sum()
        return np.sum(m * (r - mean) ** 2) / m.sum()

    def var_exact(t):
        rr = np.linspace(0.55, 1.15, 6001)
        s = surface_density(rr, t, nu=NU, **P) * 2 * np.pi * rr
        mean = np.trapezoid(s * rr, rr) / np.trapezoid(s, rr)
        return np.trapezoid(s * (rr - mean) ** 2, rr) / np.trapezoid(s, rr)

    scene = sph.annulus(7, 2491, nu=NU, **P)
    later = sph.run(scene, 0.5, progress=False)
    ratio = (var_sph(later) - var_sph(scene)) / (var_exact(0.5) - var_exact(1e-6))
    # 5 %: the claim's tolerance
    assert abs(ratio - 1) < 0.05, ratio


def test_inner_edge_breaks_up_long_before_ten_revolutions():
    # inner_edge_onset is 'not reproduced': with the scene's h = 1.5 dr the rings separate
    # by more than 2h within ~0.4 revolutions and then break up as single rings, at 1-2
    # revolutions at r1, not 10
    scene = sph.annulus(N_RINGS, 1271, nu=NU, **P)
    dr = 0.1 / N_RINGS
    state, onset = scene, None
    for x in np.arange(0.25, 5.01, 0.25):
        state = sph.run(state, x * REV_R1, progress=False)
        if sph.ring_width(state, 0) > 0.1 * dr:
            onset = x
            break
    assert onset is not None and onset < 10 / 1.5, onset


def test_lagrangian_profile_of_uniform_rings():
    from ringtheory.claims.annulus import lagrangian_profile

    R = np.linspace(1.0, 2.0, 11)
    dR = R[1] - R[0]
    masses = 2 * np.pi * R * dR * 3.0  # Sigma = 3 everywhere
    assert np.allclose(lagrangian_profile(R, masses)[1:-1], 3.0)
    with pytest.raises(ValueError, match="R must"):
        lagrangian_profile([1.0], [1.0])


def _check_series_data(data):
    # the fields a reader needs to recheck the rules, for every run
    for x in data["series"]:
        assert {"n_rings", "smoothing", "h_over_dr"} <= set(x)
        assert (x["h_over_dr"] is None) == (x["smoothing"] == "adaptive")
        if x.get("skipped"):
            continue
        assert {"t", "l1", "breakup_revolutions", "first_above", "max_gap_over_h", "onsets",
                "cost"} <= set(x)
        assert len(x["t"]) == len(x["l1"]) >= 5
        assert set(x["first_above"]) == {"0.05", "0.1"}
        # the fig1 horizon is the INNER-edge break-up (ring 0), not the first ring of any
        from ringtheory.experiments.annulus import BREAKUP_SCATTER

        assert x["breakup_revolutions"] == x["onsets"][f"{BREAKUP_SCATTER:g}"][0]
        crossed = [v for v in x["onsets"][f"{BREAKUP_SCATTER:g}"] if v is not None]
        assert x["first_breakup_revolutions"] == (min(crossed) if crossed else None)
        assert {"wall_s", "cpu_s", "steps", "particle_steps",
                "cpu_us_per_particle_step"} <= set(x["cost"])
        # the positions were kept for the x-y snapshot: at the break-up, or at the end
        if x["breakup_revolutions"] is not None or not x["cost"]["stopped_early"]:
            assert x["snapshot_revolutions"]


def _recheck(tmp_path, config):
    # the verdicts recomputed by the rules from the saved JSON data alone
    import json

    from ringtheory import paper
    from ringtheory.claims.annulus import fig1_verdict, inner_edge_verdict

    paper.write_report(paper.run_ledger(config, ["fig1", "inner_edge_onset"]), config)
    ledger = {e["id"]: e for e in json.loads((tmp_path / "ledger.json").read_text())["claims"]}
    got = {}
    for cid, rule in (("fig1", lambda d: fig1_verdict(d["series"])[0]),
                      ("inner_edge_onset", lambda d: inner_edge_verdict(d["series"]))):
        saved = json.loads((tmp_path / "results" / f"{cid}.json").read_text())["claim"]
        assert ledger[cid]["data"] == saved["data"]
        _check_series_data(saved["data"])
        assert rule(saved["data"]) == saved["verdict"]
        got[cid] = saved["verdict"]
    return got


@pytest.mark.slow  # the quick ledger (tests/test_paper.py) covers this path
def test_tiny_annulus_claims_run(tmp_path):
    from ringtheory.claims.annulus import claim_fig1, claim_inner_edge_onset, claim_nu

    config = LedgerConfig(out=tmp_path, progress=False, tiny=True)
    for fn in (claim_fig1, claim_nu, claim_inner_edge_onset):
        got = fn(config)
        assert got.verdict in ("confirmed", "corrected", "not reproduced") and got.evidence
        for fig in got.figures:
            assert (tmp_path / fig).stat().st_size > 0
    _recheck(tmp_path, config)


@pytest.mark.slow
def test_ledger_annulus_verdicts_quick(tmp_path):
    # `python -m pytest -m slow tests/test_claims_annulus.py` (a few minutes: the 7-ring
    # runs to 12 revolutions)
    from ringtheory.claims.annulus import claim_nu

    config = LedgerConfig(out=tmp_path, progress=False)
    got = _recheck(tmp_path, config)
    # re-obtained independently above: the profile leaves the solution by 0.44 rev and the
    # inner edge breaks up within a few revolutions
    assert got == {"fig1": "not reproduced", "inner_edge_onset": "not reproduced"}
    assert claim_nu(config).verdict == "confirmed"


@pytest.mark.parametrize("crossing, first, want", [
    ([1.0, 1.2, 1.5, 1.9, 2.4], [0], "marches outward from the inner edge"),
    ([2.4, 1.9, 1.5, 1.2, 1.0], [4], "marches inward from the outer edge"),
    ([0.25, 0.5, 2.0, 2.2, 0.4, 0.25], [0, 5], "both edges before the middle"),
    ([2.0, 1.0, 2.1, 0.9, 2.2], [3], "no order across the rings"),
    ([1.0, None, 2.0], [0], "not every ring broke up"),
])
def test_breakup_pattern_is_read_from_the_crossing_times(crossing, first, want):
    from ringtheory.claims.annulus import breakup_pattern

    assert breakup_pattern(crossing, first) == want
