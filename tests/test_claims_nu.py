"""``nu_alpha_h_c_over_8`` on real measurements: the verdict follows the SPH viscosity.

The mutation test: alpha scaled by 0.8 and 1.25 in every SPH evaluation (patch, decay,
annulus torque) while the rule compares with the printed, unscaled alpha h c / 8 must give
"not reproduced"; the unscaled force "confirmed".  Each of the three measurements alone
sees the scaling.
"""
import pytest

from ringtheory.claims import LedgerConfig, annulus
from ringtheory.criteria import NU_RTOL
from ringtheory.experiments import viscosity


@pytest.fixture(scope="module")
def measured():
    # tiny mode: the torque at TORQUE_MIN_RINGS = 7 rings; ~2 s CPU per scale
    return {s: viscosity.nu_measurements(viscosity.TORQUE_MIN_RINGS, alpha_scale=s)
            for s in (0.8, 1.0, 1.25)}


@pytest.mark.parametrize("scale, want", [(0.8, "not reproduced"), (1.0, "confirmed"),
                                         (1.25, "not reproduced")])
def test_mutation_flips_the_verdict(monkeypatch, tmp_path, measured, scale, want):
    config = LedgerConfig(out=tmp_path, progress=False, tiny=True)
    monkeypatch.setattr(annulus, "nu_evidence", lambda cfg: measured[scale])
    got = annulus.claim_nu(config)
    assert got.verdict == want
    assert annulus.nu_verdict(got.data["ratios"]) == want      # recomputed from its data
    assert "not reproduced if any ratio is further off" in got.evidence
    if scale != 1.0:
        assert f"alpha x {scale:g}" in got.evidence


@pytest.mark.parametrize("name", ["patch_ratio", "decay_ratio", "torque_ratio"])
def test_each_measurement_sees_the_scaling(measured, name):
    for scale in (0.8, 1.25):
        assert abs(measured[scale][name] - 1) > NU_RTOL, (name, scale)
        # the SPH viscosity is linear in alpha: the ratio scales with it
        assert measured[scale][name] == pytest.approx(scale * measured[1.0][name], rel=1e-6)
    assert abs(measured[1.0][name] - 1) <= NU_RTOL


def test_the_patch_is_the_derived_operator(measured):
    m = measured[1.0]
    # the hexagonal lattice is isotropic to rank 4: nu within 0.2 % of the continuum
    # (viscous_stress) and zeta = 2 nu within 1e-3; the annulus's staggered lattice at
    # h = 1.5 dr carries a 1.3 % anisotropy (tests/test_sph_periodic.py)
    assert m["hexagonal"]["ratio"] / m["viscosity_factor"] == pytest.approx(1.0, abs=2e-3)
    assert m["hexagonal"]["zeta_over_nu"] == pytest.approx(2.0, abs=1e-3)
    assert 0.98 < m["patch"]["ratio"] / m["viscosity_factor"] < 0.995
    # decay and force projection measure the same nu (the decay after the continuum's own
    # finite-k factor, the projection after a k -> 0 extrapolation)
    assert m["decay_ratio"] == pytest.approx(m["patch_ratio"], rel=1e-3)


def test_tiny_claim_runs(tmp_path):
    config = LedgerConfig(out=tmp_path, progress=False, tiny=True)
    got = annulus.claim_nu(config)
    assert got.verdict == "confirmed"
    assert set(got.data["ratios"]) == {"patch", "decay", "torque"}
    assert got.data["measurements"]["torque"]["n_rings"] == viscosity.TORQUE_MIN_RINGS
