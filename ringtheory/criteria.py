"""Every tolerance and threshold the measured claims' rules read, apart from the paper's numbers.

The paper's printed numbers (the ring, the double ring, the annulus, "ten revolutions",
"four periods", "eight orbits") are :mod:`ringtheory.paper_setup`'s.  What the paper does
not print -- how close is "good agreement", when a ring "breaks up", how far from "about
ten" an onset may lie -- is the toolkit's choice, stated here once with its reason, and
read by the rules (:mod:`ringtheory.claims.rules`) and the runs that time the same
events.  A rule's ``describe()`` writes these values into the ledger, so the printed
sentence cannot drift from the test.

This module imports nothing and sits with the foundations (beside ``paper_setup``), so
that the experiments, which time the events the rules read (a break-up at
:data:`BREAKUP_SCATTER` dr, say), take the same definition as the claims that judge them.

Examples
--------
>>> from ringtheory import criteria
>>> criteria.L1_TOLERANCE, criteria.ONSET_FACTOR, criteria.INNER_EDGE_THRESHOLDS
(0.05, 1.5, (0.1, 0.3))
"""
from __future__ import annotations

__all__ = [
    "ABOUT_FACTOR", "APSIS_COS", "BREAKUP_SCATTER", "CONTINUUM_RATE_RTOL",
    "CONTINUUM_SLOWER_FACTOR", "DECIDED_SCATTER", "DOUBLE_TOGETHER_RTOL",
    "DOUBLE_PHASE_RTOL", "EXPONENTIAL_MIN_EFOLDS", "EXPONENTIAL_RESIDUAL",
    "FIG2_BROADENED_FRACTION", "FIG2_GROWTH_FACTOR", "GROWTH_SATURATION_DR",
    "GROWTH_RTOL", "GROWTH_SIGNIFICANCE", "INNER_EDGE_THRESHOLDS",
    "ISOLATION_GAP", "L1_LEVELS", "L1_TOLERANCE", "LATTICE_K_OVER_N", "LINEAR_MARGIN",
    "NU_RTOL", "ONSET_FACTOR", "ONSET_RTOL", "ONSET_WIDTH_OVER_H",
    "SECTION2_COUPLED_RTOL", "SPIRAL_OVER_SPREADING", "TORQUE_RTOL",
]

# --- the annulus (section 1) -------------------------------------------------------------
#: "good agreement": L1 <= 5 % at every sampled time (the ring profile's own
#: discretisation error, (dr/l)^2/12 ~ 1-3 % at 7-11 rings, leaves room for the dynamics)
L1_TOLERANCE = 0.05
#: L1 levels whose first crossing is reported (the fig1 tolerance, and twice it)
L1_LEVELS = (L1_TOLERANCE, 2 * L1_TOLERANCE)
#: a ring "breaks up" when its rms radial scatter exceeds this fraction of the initial ring
#: spacing dr (the rings are then visibly no longer circles: a tenth of the distance to the
#: neighbouring ring)
BREAKUP_SCATTER = 0.1
#: the largest scatter (dr) at which a rule reads a ring's crossing (``inner_edge_onset``'s
#: upper threshold, a visibly broken ring): once every ring has crossed it no later sample
#: changes those rules
DECIDED_SCATTER = 0.3
#: the scatter thresholds (dr) at which the inner-edge rule must hold: 0.1 dr is the
#: break-up criterion, 0.3 dr a visibly broken ring; 0.03 dr is not used because the
#: steady m = 6 lattice response of the ring set-up crosses it without any break-up
INNER_EDGE_THRESHOLDS = (BREAKUP_SCATTER, DECIDED_SCATTER)
#: "after ten revolutions": a break-up counts as the paper's when it lies within this
#: factor of the paper's figure, 6.7 to 15 revolutions (the paper gives one significant
#: figure and no threshold).  The same factor bounds the agreement window from below:
#: agreement up to a break-up at 0.3 revolutions is not agreement "for ten revolutions"
ONSET_FACTOR = 1.5
#: the fitted nu agrees with alpha h c / 8 within 5 % (a fit through 11 ring points of a
#: profile whose L1 error is ~1-4 %)
NU_RTOL = 0.05
#: the SPH "reproduces the viscous torque" at a sample when the interior rings' torque
#: fraction (mass-weighted slope of SPH on continuum ring torques) is within 10 % of 1:
#: at t = 0 it is 1.000 / 1.033 / 1.007 at 7 / 11 / 21 rings (h = 1.5 dr) and single
#: interior rings scatter by up to 9 % at 7 rings (the few-ring Gaussian), so 10 % is
#: what the method reaches where it works; h = dr (0.88-0.90) falls outside
TORQUE_RTOL = 0.10
#: particles "near apastron" / "near periastron": cos(true anomaly) below -0.5 / above
#: 0.5 (within 60 degrees of either apsis)
APSIS_COS = 0.5
#: ring 0 is "separated from the remaining rings" once its gap to ring 1 exceeds this many
#: h: the kernel's radius of influence (the paper's 2h), where the SPH viscous coupling of
#: two rings has fallen to ~0.1 (tests/test_sph_annulus_setup.py)
ISOLATION_GAP = 2.0
#: the eccentricity "grows" only if its fitted rise over the window exceeds this many
#: times the rms scatter of the samples about the fitted line (a two-sigma rise)
GROWTH_SIGNIFICANCE = 2.0
#: the section-2 prediction stands for a measured break-up that lies between 0.8 times its
#: earliest time (the fastest mode seeded with ring 0's whole scatter) and 1.25 times its
#: latest (seeded with its share over the ring's modes): the margins are the 0.25-revolution
#: sampling of the break-up over the 1-5 revolutions where it falls (``breakup_origin``)
LINEAR_MARGIN = (0.8, 1.25)
#: a mode of ring 0 has left its linear phase once its radial amplitude reaches this many
#: dr (a tenth of the break-up scatter; its azimuthal displacement, ~3 times the radial
#: for the fast section-2 modes, is then ~3 % of the particle spacing)
GROWTH_SATURATION_DR = 0.01
#: an exponential phase: one exponential fits every sample of it with an rms residual of
#: ln(amplitude) at most 0.2 (20 % in amplitude).  The radial amplitude of the growing
#: mode beats with the epicyclic branches seeded with it, and the records are 0.25
#: revolutions apart after the first revolution: at 41 rings and Re 1.07e5 ring 0's mode
#: grows two e-folds per sample, and no four samples fit within 10 % (at 7-21 rings both
#: 0.1 and 0.2 find a phase, their rates 4-9 % apart); over the >= 4 e-folds the phases
#: span, 0.2 leaves the rate a few % of standard error (reported with each fit)
EXPONENTIAL_RESIDUAL = 0.2
#: ... spanning at least this many e-folds (fewer cannot tell growth from a transient)
EXPONENTIAL_MIN_EFOLDS = 2.0
#: the SPH mode "follows the particle lattice" (``breakup_origin``) when its wavenumber on
#: its ring is at least this fraction of the ring's particle number n (k near n/2: a
#: wavelength of at most 3.3 particle spacings), the band where section 2's rate is within
#: 12 % of its fastest (k = n/2) for ring 0 of the annulus at h = 1.5 dr
LATTICE_K_OVER_N = 0.3
#: the measured growth rate is "section 2's with the measured coupling" when within 30 %
#: of the cubic (15) at ring 0's measured epsilon: the single-ring model takes the
#: neighbours in only through the density (epsilon with them is ~1.7 times the isolated
#: ring's), not their own displacements, which carry the same k at comparable amplitude;
#: 30 % is below half the isolated-to-coupled change of the rate (1.5-1.4 times), so the
#: test tells the coupled ring from the isolated one
SECTION2_COUPLED_RTOL = 0.3
#: the continuum's rate agrees with the SPH measurement (``breakup_origin``, "genuine")
#: within 25 %: the continuum mode is that of the frozen initial Gaussian while the SPH
#: mode grows on the profile spread by then (ring 0 some 0.03-0.05 r1 further in), and
#: the fitted SPH rates carry 1-2 % errors and move ~10 % between resolutions
CONTINUUM_RATE_RTOL = 0.25
#: "artifact": the continuum with the SPH's stress is stable, or its fastest
#: non-axisymmetric mode grows at least this many times slower than the SPH mode (issue 29)
CONTINUUM_SLOWER_FACTOR = 10.0
#: a continuum spiral (m >= 1) mode counts as present (``lyubarskij_spiral``) when it grows
#: faster than this many times the rate at which its frozen background changes, 3 nu / l^2
#: (Sigma diffuses with coefficient 3 nu in the thin-disc equation; the Gaussian's width
#: is l): slower growth is not a mode of the spreading annulus
SPIRAL_OVER_SPREADING = 1.0

# --- the single ring and the double ring (section 3) ---------------------------------------
#: onset = the ring's rms radial width reaches this fraction of h (the fastest modes are
#: mostly azimuthal, ``|sigma| ~ 3 |q|``, so at 0.1 h the azimuthal displacements are ~1/4
#: of the particle spacing: still close to linear, already visible as a broadened ring)
ONSET_WIDTH_OVER_H = 0.1
#: measured growth rates agree with a prediction when within this relative deviation (the
#: measurement itself reaches ~0.2 % at the default dt: 200 steps per orbit; halving dt
#: brings k = 5 from -0.19 % to -0.03 %)
GROWTH_RTOL = 0.01
#: a measured onset agrees with its prediction within this relative deviation: the onset is
#: a threshold crossing of a noisy, finite-n sum over modes (seed-to-seed scatter of a few
#: %), of which the prediction gives the expectation
ONSET_RTOL = 0.10
#: Fig. 2's "broadened" at 4.1 periods: the ring's rms width is at least this fraction of
#: the onset width (the onset, 4 periods, falls just before the snapshot)
FIG2_BROADENED_FRACTION = 0.5
#: Fig. 2's "broadened significantly ... eccentric orbits" at 5.8 periods: the width grows by
#: this factor from 4.1 periods, and the rms eccentricity by it from 0.2 periods (against
#: the leapfrog's shadow-orbit floor, ~3e-4, which the 0.2-period value measures)
FIG2_GROWTH_FACTOR = 3.0
#: "after four rotation periods": an inner-ring onset counts as the paper's when it lies
#: within this factor of the printed figure, either side -- the annulus's window for its
#: "after ten revolutions" (the paper gives one significant figure and no threshold)
ABOUT_FACTOR = ONSET_FACTOR
#: below 2h the rings "acted as one": their two onsets agree within 10 %
DOUBLE_TOGETHER_RTOL = 0.10
#: above 2h the outer ring breaks up "at its equivalent rotational phase": both onsets, in
#: their own rotation periods, agree within 15 %
DOUBLE_PHASE_RTOL = 0.15
