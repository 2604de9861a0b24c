"""A made-up annulus run whose ring 0 carries one growing lattice mode, for the tests of
``experiments.edge_growth`` and the explanations (no SPH: the records are written here)."""
import math

import numpy as np

from ringtheory.experiments.edge_growth import section2_rate
from ringtheory.model import rotation_period

#: ring 0 of the made-up run: the paper's single ring (200 particles at 0.9), h = spacing
N0, RADIUS, ALPHA, C = 200, 0.9, 0.07, 0.05
H = 2 * math.pi * RADIUS / N0
#: the particle mass of ring 0 and its measured epsilon (1.5 times the isolated ring's)
M0, EPS_FACTOR = 1e-5, 1.5
#: the steady lattice response (k = 6) and the growing mode's plateau
STEADY_K, STEADY_DR, PLATEAU_DR = 6, 2e-4, 1e-8


def synthetic_run(breakup_rev=5.0, gap_rev=None, k=90, rate_factor=1.0, start_rev=1.0):
    """The run: ring 0's mode k sits at PLATEAU_DR until ``start_rev`` revolutions, then
    grows at ``rate_factor`` times section 2's rate at k with the measured epsilon."""
    iso = section2_rate(N0, RADIUS, H, ALPHA, C)
    eps = EPS_FACTOR * iso["epsilon"]
    rate = rate_factor * section2_rate(N0, RADIUS, H, ALPHA, C, epsilon=eps, k=k)["rate"]
    rev = rotation_period(0.8)
    revs = [0.05 * i for i in range(1, 21)] + [1.0 + 0.25 * i for i in range(1, 57)]
    t = [r * rev for r in revs]
    rho = eps * M0 / H ** 2
    records = []
    for tt in t:
        a = min(1.0, max(PLATEAU_DR, PLATEAU_DR * math.exp(rate * (tt - start_rev * rev))))
        spec = np.full(N0 // 2 + 1, 1e-9)
        spec[STEADY_K] = STEADY_DR
        spec[k] = a
        modes = [[STEADY_DR if m == STEADY_K else 1e-7 for m in range(1, 33)] for _ in range(3)]
        records.append({"t": tt, "spectrum0": [float(v) for v in spec], "modes": modes,
                        "lattice_peak": [[k, a], [k, a / 2], [k, a / 4]],
                        "rho": [rho, rho, rho], "R": [RADIUS, RADIUS + 0.01, RADIUS + 0.02]})
    onsets = [breakup_rev, None if breakup_rev is None else breakup_rev + 1, None]
    return {"t": t, "revolutions": revs, "records": records, "onsets": {"0.1": onsets},
            "ring0_particles": N0, "ring0_radius": RADIUS, "ring_masses": [N0 * M0] * 3,
            "h": H, "alpha": ALPHA, "c": C, "gm": 1.0, "nu": 2.5e-4,
            "ring_index": [0] * N0 + [1] * N0 + [2] * N0,
            "ring0_scatter_dr": [STEADY_DR / math.sqrt(2)] * len(t),
            "gap01_over_2h_revolutions": gap_rev, "modes": [r["modes"] for r in records],
            "synthetic_rate": rate, "synthetic_epsilon": eps}
