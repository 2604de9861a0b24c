"""The kernel's one home: the helpers of ringtheory.sph.kernel (and the lattice's any-h form)
give, bit for bit, what the hot paths wrote by hand before they used them.

Each reference below is the expression the caller had (forces._pair_geometry and
_sph_accelerations, stability's rate bound and Jacobian, the ring scene's epsilon, the
Scene's and smoothing's lone-particle term, lattice._kernel and ring_epsilon); equality
is exact (``np.array_equal`` / ``==``), not a tolerance: the helpers perform the same
floating-point operations in the same order.
"""
import importlib
import math

import numpy as np
import pytest

from ringtheory import lattice, sph

K = importlib.import_module("ringtheory.sph.kernel")     # (sph.kernel is the kernel function)

H = [0.02217, 0.1, 0.2827, 1.0, 3.7]


@pytest.fixture
def r2():
    rng = np.random.default_rng(22)
    return (rng.uniform(0.0, 5.0, 4000) * 0.3) ** 2


@pytest.mark.parametrize("h", H)
def test_gaussian_is_the_hot_paths_exp(r2, h):
    r2 = r2 * h * h * 30 / 1.5**2          # separations out to ~5.5 h: inside and beyond the cut
    cut2 = (4.0 * h) ** 2
    # forces._pair_geometry
    ref = np.exp(r2 * (-1.0 / (h * h)))
    ref *= r2 < cut2
    assert np.array_equal(K._gaussian(r2, h, cut2), ref)
    # forces._sph_accelerations (c1 = -1/(h*h); exp in place; then the cut)
    we = r2 * (-1.0 / (h * h))
    np.exp(we, out=we)
    we *= r2 < cut2
    assert np.array_equal(K._gaussian(r2, h, cut2), we)
    # stability._viscous_rate_bound: |slope| e (r2 < cut2) m_i m_j, then 2/(pi h^4)
    slope = np.cos(r2)
    mm = np.sin(r2) + 2.0
    kp = np.abs(slope) * np.exp(r2 * (-1.0 / (h * h))) * (r2 < cut2) * mm
    kp *= 2.0 / (math.pi * h ** 4)
    new = np.abs(slope) * K._gaussian(r2, h, cut2) * mm
    new *= -K._gradient_norm(h)
    assert np.array_equal(new, kp)
    # uncut, and into a caller's buffer
    out = np.empty_like(r2)
    assert np.array_equal(K._gaussian(r2, h, out=out), np.exp(r2 * (-1.0 / (h * h))))
    assert np.shares_memory(K._gaussian(r2, h, out=out), out)


@pytest.mark.parametrize("h", H)
def test_norms_are_the_hot_paths_constants(h):
    assert K._norm(h) == 1.0 / (math.pi * h * h)
    assert K._gradient_norm(h) == -2.0 / (math.pi * h ** 4)
    # and they are the kernel's: W(0) and the gradient factor times W(0)
    assert K._norm(h) == pytest.approx(float(sph.kernel(np.array(0.0), h)), rel=1e-15)
    assert K._gradient_norm(h) == pytest.approx(K.kernel_gradient_factor(h) * K._norm(h),
                                                rel=1e-15)


@pytest.mark.parametrize("n, radius, h", [(200, 0.9, None), (60, 1.3, 0.05), (20, 0.5, 0.4)])
def test_ring_epsilon_is_the_scenes_sum(n, radius, h):
    h = 2.0 * math.pi * radius / n if h is None else h
    d = 2.0 * radius * np.sin(math.pi * np.arange(1, n) / n)
    ref = (1.0 + np.sum(np.exp(-(d / h) ** 2)[d < 4.0 * h])) / math.pi
    assert K._ring_epsilon(d, h, 4.0) == ref
    assert sph.ring(n, radius, h=h).params["epsilon"] == float(ref)
    # the untruncated lattice form (h in ring units) agrees up to what the 4h cut drops,
    # e^-16 = 1.1e-7 of W(0) per neighbour beyond it at most
    assert lattice.ring_epsilon(n, h / radius) == pytest.approx(float(ref), rel=1e-9)


@pytest.mark.parametrize("support", [1.0, 2.5, 3.5, 4.0])
def test_lone_particle_term(support):
    ref_scene = (1.0 - math.exp(-support ** 2)) / math.pi          # the Scene's eta_h check
    ref_smoothing = (1.0 - math.exp(-support * support)) / math.pi  # smoothing.py's
    assert K.lone_particle_term(support) == ref_smoothing
    assert K.lone_particle_term(support) == pytest.approx(ref_scene, rel=2e-16, abs=0)
    with pytest.raises(ValueError, match="support must be"):
        K.lone_particle_term(-1.0)
    with pytest.raises(ValueError, match="support=1e.* is out of range"):
        K.lone_particle_term(1e200)
    # the Scene refuses an eta_h at or below it, and says it
    scene = sph.ring(20, support=support)
    lone = K.lone_particle_term(support)
    with pytest.raises(ValueError, match=f"eta_h must be > {math.sqrt(lone):.6g}"):
        scene.with_(smoothing="adaptive", eta_h=math.sqrt(lone) * (1 - 1e-12))


@pytest.mark.parametrize("h", [1e-200, 1e-3, 0.0245, 1.0, 1e160])
def test_lattice_kernel_any_h(h):
    r2 = 4.0 * np.sin(np.pi * np.arange(1, 200) / 200) ** 2
    h2 = h * h
    if 0.0 < h2 < math.inf and h2 >= np.finfo(float).tiny:         # the former _kernel
        ref = np.exp(-r2 / h2) / (np.pi * h2)
        eps = (1.0 + np.sum(np.exp(-(r2 / h2)))) / np.pi
    else:
        with np.errstate(over="ignore", under="ignore"):
            ref = np.exp(-(r2 / h) / h) / (np.pi * h) / h
            eps = (1.0 + np.sum(np.exp(-((r2 / h) / h)))) / np.pi
    assert np.array_equal(lattice._kernel(r2, h), ref)
    assert lattice.ring_epsilon(200, h) == float(eps)
