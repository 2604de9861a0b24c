r"""
Section 2: the growth-rate spectrum of the paper's ring, (20) and tau_nu
========================================================================

The exact growth rates of the ring of section 3 (:func:`ringtheory.growth_rates`)
against the first-order (18) and long-wavelength (20) forms, the fastest mode over the
smoothing length, and the printed :math:`\tau_\nu = 1.178`.

This page runs ``derivations/growth_spectrum.py`` as it is (the script the test suite runs, so the
derivation is written once) and shows what it prints and the charts it writes.
"""

# %%
# Run the derivation script, with its charts written to a scratch directory.
from ringtheory_docs import run_derivation  # docs/_ext, on the path while the site builds

run_derivation("growth_spectrum")
