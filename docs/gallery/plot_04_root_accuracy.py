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
import os
import pathlib
import runpy
import sys
import tempfile

try:
    here = pathlib.Path(__file__).resolve().parent
except NameError:  # sphinx-gallery runs an example in its own directory, without __file__
    here = pathlib.Path.cwd()
root = here.parents[1]  # the repository checkout
out = pathlib.Path(os.environ.get("RINGTHEORY_GALLERY_OUT") or tempfile.mkdtemp()) / "root_accuracy"
script = root / "derivations" / "root_accuracy.py"
sys.argv = [str(script), "--out", str(out)]
runpy.run_path(str(script), run_name="__main__")
