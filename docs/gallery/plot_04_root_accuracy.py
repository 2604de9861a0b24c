r"""
Section 2: where the first-order roots (16)-(18) fail
=====================================================

The relative error of the first-order frequency shifts against the exact roots of the
cubic (15) (:func:`ringtheory.dispersion.dispersion_roots`,
:func:`ringtheory.dispersion.first_order_error`) on a grid of :math:`g\Phi` and
:math:`g\Psi`, with the paper's ring marked.

This page runs ``derivations/root_accuracy.py`` as it is (the script the test suite runs, so the
derivation is written once) and shows what it prints and the charts it writes.
"""

# %%
# Run the derivation script, with its charts written to a scratch directory.
from ringtheory_docs import run_derivation  # docs/_ext, on the path while the site builds

run_derivation("root_accuracy")
