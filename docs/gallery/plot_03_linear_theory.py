r"""
Section 2 and appendix: the linear theory of the viscous ring
=============================================================

Appendix (A1)-(A4), the equations of motion (5)-(8), the SPH viscous force (11)-(12),
the mode equations (13)-(14), the dispersion relation (15), the perturbative roots
(16)-(18) and :math:`\nu = \alpha h c/8`, each step from :mod:`ringtheory.linear`.

This page runs ``derivations/linear_theory.py`` as it is (the script the test suite runs, so the
derivation is written once) and shows what it prints and the charts it writes.
"""

# %%
# Run the derivation script, with its charts written to a scratch directory.
from ringtheory_docs import run_derivation  # docs/_ext, on the path while the site builds

run_derivation("linear_theory")
