r"""
Section 1: eq. (2), Pringle's v_r, and where the methods fail
=============================================================

The Green's-function solution of the spreading annulus re-derived with SymPy from
:mod:`ringtheory.spreading`: the large-argument form of :math:`I_{1/4}`, the small-t form
(2) (the square root covers :math:`12\nu t`), Pringle's :math:`v_r`, and charts of where
each way of evaluating the solution fails for the Fig. 1 annulus.

This page runs ``derivations/spreading_solution.py`` as it is (the script the test suite runs, so the
derivation is written once) and shows what it prints and the charts it writes.
"""

# %%
# Run the derivation script, with its charts written to a scratch directory.
from ringtheory_docs import run_derivation  # docs/_ext, on the path while the site builds

run_derivation("spreading_solution")
