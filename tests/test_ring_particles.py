"""A ring's n is checked by one validator, ``_validation.ring_particles``, with one stated
minimum per meaning (RING_MINIMUM), and once per layer on the seeded ring's path.

Before (issue 22) ``sph.ring(n, mode=k)`` checked n six times -- the scene (>= 2),
spectrum._params twice, lattice._ring_args twice (>= 3), linear._ring_args (>= 2) -- and
the growth measurement once more (>= 4)."""
import collections
import sys

import numpy as np
import pytest

from ringtheory import _validation as V
from ringtheory import lattice, linear, spectrum, sph
from ringtheory.growth_measurement import measure_growth

LINEAR = r"n must be >= 3 \(a ring of the linear theory: at n = 2 its sums Phi, Psi vanish\), got 2"


def test_minimums_and_their_reasons():
    assert V.RING_MINIMUM == {"particles": 2, "linear": 3}
    # the reason for 3: at n = 2 the sums after (14) vanish (the neighbour at zeta = pi)
    for h in (0.1, 0.5, 2.0):
        phi, psi = lattice._lattice_sums(np.arange(2, dtype=np.int64), 2, h, 0.0)
        w = float(lattice._kernel(np.array(4.0), h))          # the one pair's W
        assert np.all(np.abs(phi) <= 1e-15 * w) and np.all(np.abs(psi) <= 1e-15 * w)
    # n = 3 already has them
    assert lattice.lattice_sums(1, 3, 0.5)[0] > 0


@pytest.mark.parametrize("call, message", [
    (lambda: sph.ring(1), r"n must be >= 2 \(a ring of SPH particles\), got 1"),
    (lambda: sph.double_ring(3.0, n=1), r"n must be >= 2 \(a ring of SPH particles\), got 1"),
    (lambda: sph.ring(2, mode=1), LINEAR),                    # the seeded mode needs the theory
    (lambda: lattice.lattice_sums(1, 2, 0.1), LINEAR),
    (lambda: lattice.ring_epsilon(2, 0.1), LINEAR),
    (lambda: lattice.h_for_epsilon(2), LINEAR),
    (lambda: linear.mode_matrix(1, 2, 0.1, 0.01), LINEAR),
    (lambda: spectrum.growth_rates(2, 0.9, 0.1, 0.07, 0.05), LINEAR),
    (lambda: spectrum.eigenmode(2, 0.9, 0.1, 0.07, 0.05, 1), LINEAR),
    (lambda: spectrum.ring_units(2, 0.9, 0.1, 0.07, 0.05), LINEAR),
    (lambda: measure_growth(2, 0.9, 0.1, 0.07, 0.05, 1), LINEAR),
    (lambda: lattice.stability_scan((2, 6)), LINEAR.replace("n must", "n_values must")),
    (lambda: sph.ring(2.5), "n must be an integer"),
])
def test_one_message_per_meaning(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def _n_checks(fn):
    """(caller module, caller function) of every check of an argument named n during fn()."""
    seen = collections.Counter()
    codes = {V.integer_scalar.__code__, V.ring_particles.__code__}

    def profile(frame, event, arg):
        if event == "call" and frame.f_code in codes and frame.f_locals.get("name") == "n":
            up = frame.f_back
            if up.f_code is V.ring_particles.__code__:
                return                                   # ring_particles' own integer check
            seen[(up.f_globals["__name__"], up.f_code.co_name)] += 1

    sys.setprofile(profile)
    try:
        fn()
    finally:
        sys.setprofile(None)
    return seen


def test_seeded_ring_checks_n_once_per_layer():
    seen = _n_checks(lambda: sph.ring(200, h=0.02217, mode=100))
    assert seen == {("ringtheory.sph.scenes.ring_scene", "ring"): 1,      # the scene
                    ("ringtheory.spectrum", "_params"): 1,                # the spectrum
                    ("ringtheory.linear", "_ring_args"): 1}, seen         # the mode matrix
