"""Tests of ringtheory.spreading_solver: the independent method-of-lines
solver of the diffusion equation, its order of convergence against the
Green's-function solution, its zero-torque boundary and checkpointing."""
import math

import numpy as np
import pytest

from ringtheory import surface_density
from ringtheory.spreading_solver import convergence_order, solve_spreading

FIG1 = dict(nu=2.5e-4, r0=0.85, l=0.025, r1=0.80, r2=0.90)


def _rel_max_error(sol, P):
    exact = surface_density(sol.r[None, :], sol.t[:, None], **P)
    return np.max(np.abs(sol.sigma - exact), axis=1) / np.max(exact, axis=1)


def test_second_order_convergence_to_the_greens_function_solution():
    # central differences in x = sqrt(r) with cell-averaged initial data:
    # the observed order between successive doublings must be 2 within the
    # noise of the asymptotic regime (measured 1.998-2.09 for n = 200..800)
    t = np.array([20.0, 200.0])
    ns = [100, 200, 400, 800]
    errs = np.array([_rel_max_error(solve_spreading(t, n=n, **FIG1), FIG1) for n in ns])
    for j, tj in enumerate(t):
        orders = convergence_order(errs[:, j], ns)
        assert np.all((orders[1:] > 1.8) & (orders[1:] < 2.3)), (tj, errs[:, j], orders)
    assert np.all(errs[-1] < 2e-4)


def test_angular_momentum_conserved_exactly_with_zero_torque_at_r0():
    # with F = 0 at x = 0 the discrete sum of x^3 F is an exact invariant of
    # the scheme (x D2 F sums to boundary terms that vanish): J to rounding,
    # while the mass drains through r = 0
    sol = solve_spreading(np.array([1.0, 1e3, 3e3]), n=600, **FIG1)
    assert np.all(np.abs(sol.angular_momentum / sol.angular_momentum[0] - 1) < 1e-12)
    assert sol.mass[0] - sol.mass[-1] > 1e-3 * sol.mass[0]
    # the initial J and M of the cell averages equal the exact integrals of
    # (1) to O(h^2) (h = 0.011 here, 0.8 of the Gaussian's width in x)
    import scipy.integrate as si

    J0 = si.quad(lambda r: 2 * np.pi * r ** 1.5 * math.exp(-((r - 0.85) / 0.025) ** 2),
                 0.8, 0.9, epsrel=1e-13, points=[0.85])[0]
    assert abs(sol.angular_momentum[0] / J0 - 1) < 1e-3, sol.angular_momentum[0] / J0 - 1


def test_zero_torque_boundary_at_r_in_removes_only_the_accreted_angular_momentum():
    # zero torque at r_in > 0: angular momentum leaves only with the mass that
    # crosses r_in, carrying the Keplerian specific value sqrt(r_in):
    # J0 - J(t) = sqrt(r_in) (M0 - M(t)) (exact for the scheme, linear x)
    r_in = 0.7
    sol = solve_spreading(np.array([1e-6, 300.0, 3000.0]), n=300, r_in=r_in, **FIG1)
    dM = sol.mass[0] - sol.mass
    dJ = sol.angular_momentum[0] - sol.angular_momentum
    assert dM[-1] > 0.1 * sol.mass[0]
    np.testing.assert_allclose(dJ[1:], math.sqrt(r_in) * dM[1:], rtol=1e-12)
    assert np.all(sol.sigma[:, 0] == 0)                 # Sigma r^(1/2) = 0 at r_in
    # and it is a different problem from LBP's (boundary at 0): Sigma near r_in
    # falls below the analytic solution
    exact = surface_density(0.75, 3000.0, **FIG1)
    j = np.argmin(np.abs(sol.r - 0.75))
    assert sol.sigma[-1, j] < 0.9 * surface_density(sol.r[j], 3000.0, **FIG1) or exact == 0


def test_sigma_at_origin_tracks_the_analytic_value():
    t = np.array([3e3])
    sol = solve_spreading(t, n=800, **FIG1)
    assert abs(sol.sigma[0, 0] / surface_density(0.0, 3e3, **FIG1) - 1) < 1e-3


def test_checkpoint_resume_matches_a_fresh_run(tmp_path):
    # r_out fixed: its default grows with the last output time, and a
    # different grid is a different problem
    ck = tmp_path / "spread.npz"
    kw = dict(FIG1, n=150, r_out=3.0)
    first = solve_spreading(np.array([5.0, 10.0]), checkpoint=str(ck), **kw)
    assert first.resumed_from is None and ck.exists()
    resumed = solve_spreading(np.array([5.0, 10.0, 20.0]), checkpoint=str(ck), **kw)
    assert resumed.resumed_from == 10.0
    fresh = solve_spreading(np.array([5.0, 10.0, 20.0]), **kw)
    np.testing.assert_array_equal(resumed.sigma[:2], first.sigma)
    # the resumed last step starts from the same state: equal to solver tolerance
    np.testing.assert_allclose(resumed.sigma[2], fresh.sigma[2], rtol=1e-8, atol=1e-12)
    # a checkpoint of a different problem is ignored
    other = solve_spreading(np.array([5.0]), checkpoint=str(ck), **dict(kw, n=160))
    assert other.resumed_from is None


def test_progress_lines(capsys):
    solve_spreading(np.array([1.0, 2.0]), n=50, progress=True, **FIG1)
    err = capsys.readouterr().err
    assert "t = 1" in err and "(2/2)" in err


@pytest.mark.parametrize("kw,name", [
    (dict(nu=0.0), "nu"), (dict(nu=np.nan), "nu"), (dict(l=-1.0), "l"),
    (dict(r1=0.95), "r1"), (dict(n=4), "n"), (dict(n=100.5), "n"),
    (dict(r_in=-0.1), "r_in"), (dict(r_in=0.95), "r_in"), (dict(r_out=0.85), "r_out"),
    (dict(method="Euler"), "method"), (dict(rtol=0.0), "rtol"),
])
def test_bad_input_raises_naming_the_argument(kw, name):
    with pytest.raises(ValueError, match=name):
        solve_spreading(np.array([1.0]), **dict(FIG1, **kw))


@pytest.mark.parametrize("t_eval", [[], [-1.0], [2.0, 1.0], [np.nan], [[1.0]]])
def test_bad_times_raise(t_eval):
    with pytest.raises(ValueError, match="t_eval"):
        solve_spreading(np.array(t_eval), **FIG1)


def test_convergence_order_helper():
    np.testing.assert_allclose(convergence_order([1.0, 0.25, 0.0625], [10, 20, 40]), [2.0, 2.0])
    with pytest.raises(ValueError, match="errors"):
        convergence_order([1.0, -1.0], [1, 2])
