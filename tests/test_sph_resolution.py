"""The annulus against Lynden-Bell & Pringle (ringtheory.spreading), and how the
agreement converges with resolution (rings at fixed h / dr = 1.5)."""
import numpy as np
import pytest

from ringtheory import sph, spreading

PAPER = dict(nu=2.5e-4, r0=0.85, l=0.025, r1=0.8, r2=0.9)
GRID = np.linspace(0.5, 1.2, 3001)


def _theory(t):
    """Cumulative mass fraction and mass-weighted RMS width of Sigma(r, t)."""
    dm = spreading.surface_density(GRID, t, **PAPER) * 2 * np.pi * GRID
    M = np.concatenate([[0.0], np.cumsum(0.5 * (dm[1:] + dm[:-1]) * np.diff(GRID))])
    mean = np.trapezoid(dm * GRID, GRID) / np.trapezoid(dm, GRID)
    width = np.sqrt(np.trapezoid(dm * (GRID - mean) ** 2, GRID) / np.trapezoid(dm, GRID))
    return M / M[-1], width


def _compare(state, t):
    """(Kolmogorov distance of the mass distributions, SPH width, LBP width)."""
    M_th, w_th = _theory(t)
    r = np.hypot(*state.positions.T)
    order = np.argsort(r)
    r, m = r[order], state.masses[order]
    M = np.cumsum(m) / m.sum()
    ks = np.abs(M - np.interp(r, GRID, M_th)).max()
    mean = np.sum(m * r) / m.sum()
    return ks, float(np.sqrt(np.sum(m * (r - mean) ** 2) / m.sum())), w_th


def _annulus(n_rings):
    # uniform number density at the paper's 22,420 particles for 21 rings
    return sph.annulus(n_rings, int(round(22420 * (n_rings / 21) ** 2)))


def test_small_annulus_spreads_like_lbp_early_on():
    """7 rings (2,491 particles) to t = 1 (0.22 orbits at r1): the mass-weighted
    width is within 3 % of LBP (measured 0.0421 vs 0.0424) and the viscous run is
    closer to LBP than the same run without viscosity (which only breathes
    epicyclically with Pringle's initial v_r)."""
    sc = _annulus(7)
    st = sph.run(sc, 1.0, progress=False)
    inviscid = sph.run(sc.with_(alpha=0.0), 1.0, dt=st.dt, progress=False)
    ks, w, w_th = _compare(st, 1.0)
    ks0, w0, _ = _compare(inviscid, 1.0)
    assert abs(w / w_th - 1) < 0.03, (w, w_th)
    assert abs(w0 / w_th - 1) > 0.1, (w0, w_th)
    assert ks < ks0


@pytest.mark.slow
def test_annulus_converges_towards_lbp_with_resolution():
    """7, 14, 21 rings to t = 2.5 (0.56 orbits at r1).  Measured Kolmogorov
    distances 0.175, 0.121, 0.105 (inviscid: 0.44): the agreement improves with
    resolution but slowly, and the SPH mass-weighted width (0.044, 0.046, 0.047)
    stays ~27 % below LBP's 0.064 -- reported, not explained here (edge rings
    and Pringle's v_r of the untruncated Gaussian are the suspects)."""
    results = []
    for n_rings in (7, 14, 21):
        st = sph.run(_annulus(n_rings), 2.5, progress=False)
        results.append(_compare(st, 2.5))
    ks = [r[0] for r in results]
    assert ks[0] > ks[1] > ks[2], ks
    assert ks[2] < 0.12, ks
