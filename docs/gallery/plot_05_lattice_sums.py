r"""
Section 2: the lattice sums Phi, Psi and eq. (19)
=================================================

The sums printed after (14), exact and in closed form (:func:`ringtheory.lattice.lattice_sums`),
their continuum limit, the long-wavelength form (19) (derived coefficient 1/4 of the
printed one) and the stability conditions :math:`2\Phi \mp \Psi \ge 0`.

This page runs ``derivations/lattice_sums.py`` as it is (the script the test suite runs, so the
derivation is written once) and shows what it prints and the charts it writes.
"""

# %%
# Run the derivation script, with its charts written to a scratch directory.
from ringtheory_docs import run_derivation  # docs/_ext, on the path while the site builds

run_derivation("lattice_sums")
