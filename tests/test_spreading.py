"""Tests of ringtheory.spreading (issue 4): eq. (1), Pringle's v_r, the
Green's-function solution, the small-t form (2) and their failure maps."""
import math

import numpy as np
import pytest

from ringtheory import spreading as sp_mod
from ringtheory.spreading import (initial_radial_velocity, initial_surface_density)

# the paper's figure-1 annulus
FIG1 = dict(r0=0.85, l=0.025, r1=0.80, r2=0.90)
NU = 2.5e-4


# ---------------------------------------------------------------- eq. (1)
def test_initial_surface_density_eq1_peak_and_window():
    r = np.linspace(0.0, 1.2, 1201)
    got = initial_surface_density(r, **FIG1)
    inside = (r > 0.8) & (r < 0.9)
    # independent evaluation with math.exp, point by point
    want = np.array([math.exp(-((x - 0.85) / 0.025) ** 2) if a else 0.0
                     for x, a in zip(r, inside)])
    # libm and NumPy exp may differ in the last ulp
    np.testing.assert_allclose(got, want, rtol=4e-16, atol=0)
    np.testing.assert_array_equal(got == 0, ~inside)
    assert initial_surface_density(0.85, **FIG1) == 1.0
    # the edges belong to "elsewhere" in (1)
    assert initial_surface_density(0.8, **FIG1) == 0.0
    assert initial_surface_density(0.9, **FIG1) == 0.0


def test_initial_surface_density_keeps_shape():
    r = np.full((3, 4, 2), 0.84)
    assert initial_surface_density(r, **FIG1).shape == (3, 4, 2)


# ---------------------------------------------------------------- Pringle v_r
def test_pringle_vr_matches_finite_difference_of_definition():
    # v_r = -3/(Sigma R^1/2) d/dR [nu Sigma R^1/2] by a 4th-order central
    # difference of the definition itself (not the closed form); step 1e-4 l
    # gives truncation ~ (h/l)^4 ~ 1e-16 and rounding ~ eps/h*l ~ 1e-11 relative
    r = np.linspace(0.801, 0.899, 50)
    h = 1e-4 * FIG1["l"]

    def F(x):
        return NU * np.exp(-((x - 0.85) / 0.025) ** 2) * np.sqrt(x)

    dF = (-F(r + 2 * h) + 8 * F(r + h) - 8 * F(r - h) + F(r - 2 * h)) / (12 * h)
    want = -3 * dF / (np.exp(-((r - 0.85) / 0.025) ** 2) * np.sqrt(r))
    got = initial_radial_velocity(r, nu=NU, r0=0.85, l=0.025)
    np.testing.assert_allclose(got, want, rtol=1e-8, atol=1e-14)


def test_pringle_vr_closed_form_is_symbolically_the_definition():
    import sympy as sp

    s = sp_mod.symbols()
    r, nu, r0, l = s["r"], s["nu"], s["r0"], s["l"]
    expected = -3 * nu * (1 / (2 * r) - 2 * (r - r0) / l**2)
    assert sp.simplify(sp_mod.radial_velocity_expression() - expected) == 0


def test_pringle_vr_shape_and_scalar():
    assert np.shape(initial_radial_velocity(0.85, nu=NU, r0=0.85, l=0.025)) == ()
    assert initial_radial_velocity(np.ones((2, 3)), nu=NU, r0=0.85, l=0.025).shape == (2, 3)
