"""The SPH viscous force on a periodic lattice (ringtheory.sph.periodic) against the continuum
limit derived in ringtheory.viscous_stress: nu, zeta, the finite-k rates, the decay test."""
import numpy as np
import pytest

from ringtheory import sph
from ringtheory.sph import periodic as P
from ringtheory.viscous_stress import sph_viscosity, wave_damping_rates

SUPPORT = 3.5


def _closed(h):
    return sph_viscosity(1.0, 1.0, h, support=SUPPORT)


#: from which h/dr each lattice's measured nu and zeta are within 1 % of the closed form
#: (measured: hexagonal 0.21 % at h = dr, its rank-4 moments being isotropic; the
#: square and staggered lattices carry a rank-4 anisotropy that falls as ~(dr/h)^4:
#: nu 0.81 / 0.96 / 0.989 / 0.996 of it at h/dr = 1 / 1.5 / 2 / 2.5 on the square lattice,
#: 0.929 / 0.987 / 0.996 / 0.9986 on the staggered one (the annulus's))
RESOLVED = {"hexagonal": 1.0, "staggered": 2.0, "square": 2.5}


@pytest.mark.parametrize("lattice", P.LATTICES)
def test_nu_and_zeta_within_one_percent_once_resolved(lattice):
    errors = []
    for hd in (1.0, 1.5, 2.0, 2.5):
        out = P.measure_viscosity(hd, lattice=lattice)
        e_nu = abs(out["nu"] / _closed(hd) - 1)
        e_zeta = abs(out["zeta_over_nu"] / 2 - 1)
        errors.append(max(e_nu, e_zeta))
        if hd >= RESOLVED[lattice]:
            assert e_nu < 0.01 and e_zeta < 0.01, (lattice, hd, e_nu, e_zeta)
    if lattice != "hexagonal":      # the anisotropy falls with h/dr; hexagonal is at 1e-3
        assert all(b < a for a, b in zip(errors, errors[1:])), errors
        assert errors[0] > 0.05                 # and is not small at h = dr: the test sees it
    else:
        assert max(errors) < 3e-3


def test_finite_k_follows_the_continuum():
    # at fixed h/dr the lattice's Gamma(k) is the continuum Gamma(k) times a constant (its
    # rank-4 anisotropy), to 1e-3 over kh = 0.15 ... 0.6: the k-dependence is the
    # continuum's, and the continuum departs from nu k^2 by 3 % at kh = 0.6
    h = 1.5
    for wave in P.WAVES:
        ratios = []
        for mode in (1, 2, 4):
            d = P.wave_damping(wave, h, mode=mode, n_wave=64, n_across=4, lattice="hexagonal")
            gt, gl = wave_damping_rates(d.k, 1.0, 1.0, h, support=SUPPORT)
            ratios.append(d.gamma / (gt if wave == "shear" else gl))
            assert d.leak < 1e-10                # the wave is an eigenvector of the force
        assert np.ptp(ratios) < 1e-3 and abs(ratios[0] - 1) < 3e-3, (wave, ratios)


def test_a_linear_flow_gives_no_interior_force():
    # an open (not periodic) staggered patch with a general linear flow v = G x: the
    # particles farther than 2 R from the edge feel no force (the lattice is point
    # symmetric, so the pair terms cancel up to round-off; the edge ones do not)
    x, box = P.periodic_lattice(40, 40, kind="staggered")
    G = np.array([[0.3, -1.1], [0.7, 0.2]])
    v = x @ G.T
    h = 1.5
    pairs = sph.build_pairs(x, SUPPORT * h, 0.0)
    acc, _ = sph.sph_accelerations(x, v, np.ones(len(x)), pairs, h=h, alpha=1.0, c=1.0,
                                   eta2=0.01 * h * h, support=SUPPORT, gravity=False)
    margin = 2 * SUPPORT * h
    inner = np.all((x > margin) & (x < box - margin), axis=1)
    assert inner.sum() > 50
    scale = np.abs(acc[~inner]).max()
    assert scale > 1e-2                                    # the edges feel it
    assert np.abs(acc[inner]).max() < 1e-9 * scale      # round-off of ~1e3 pair terms


def test_shear_wave_decay_measures_the_projected_nu():
    # the decay in time is exp(-Gamma t) with the t = 0 projection's Gamma (the particles
    # move by 1e-7 dr, so the lattice is the same): agreement to the RK4 error, < 1e-6
    for hd in (1.0, 1.5):
        out = P.shear_wave_decay(hd, n_wave=32, n_across=4, efolds=0.05)
        d = P.wave_damping("shear", hd, n_wave=32, n_across=4)
        assert out["nu_measured"] / d.nu_measured == pytest.approx(1.0, abs=1e-6)
        assert out["fit_rms"] < 1e-8
        gt, _ = wave_damping_rates(d.k, 1.0, 1.0, hd, support=SUPPORT)
        # staggered lattice at h = dr / 1.5 dr: 0.93 / 0.987 of the continuum rate
        assert 0.9 < out["gamma"] / gt < 1.0


def test_alpha_scales_the_measured_viscosity():
    base = P.measure_viscosity(1.5, n_wave=32)["nu"]
    assert P.measure_viscosity(1.5, n_wave=32, alpha=0.8)["nu"] == pytest.approx(0.8 * base,
                                                                                  rel=1e-12)


@pytest.mark.parametrize("call", [
    lambda: P.periodic_lattice(0, 4), lambda: P.periodic_lattice(4, 3, kind="staggered"),
    lambda: P.periodic_lattice(4, 4, kind="cubic"), lambda: P.periodic_lattice(4, 4, dr=-1),
    lambda: P.wave_damping("sound", 1.5), lambda: P.wave_damping("shear", 0.0),
    lambda: P.wave_damping("shear", 1.5, mode=16, n_wave=32),
    lambda: P.wave_damping("shear", 1.5, alpha=float("nan")),
    lambda: P.periodic_accelerations(np.zeros((4, 3)), np.zeros((4, 3)), [1, 1], h=1,
                                     alpha=1, c=1),
    lambda: P.periodic_accelerations(np.zeros((4, 2)), np.zeros((4, 2)), [1, 0], h=1,
                                     alpha=1, c=1),
    lambda: P.shear_wave_decay(1.5, efolds=0.0),
])
def test_bad_input(call):
    with pytest.raises(ValueError):
        call()


def test_single_k_error_falls_with_kh():
    # without the k -> 0 extrapolation Gamma / k^2 carries the continuum's finite-k error,
    # ~(kh)^2/12 (shear) and 5 (kh)^2/36 (compression): on the hexagonal lattice at
    # h = 1.5 dr it is within 1 % of nu (3 nu) for kh <= 0.3 (shear) and kh <= 0.25
    # (compression), and grows with kh
    h = 1.5
    nu = _closed(h)
    for wave, target, kh_max in (("shear", 1.0, 0.3), ("compression", 3.0, 0.25)):
        errs = []
        for mode in (1, 2, 4):
            d = P.wave_damping(wave, h, mode=mode, n_wave=64, n_across=4, lattice="hexagonal")
            errs.append((d.kh, abs(d.nu_measured / (target * nu) - 1)))
        assert all(b[1] > a[1] for a, b in zip(errs, errs[1:])), errs
        assert all(e < 0.01 for kh, e in errs if kh <= kh_max), errs
        assert errs[-1][1] > 0.02, errs                    # kh = 0.63: visibly off
