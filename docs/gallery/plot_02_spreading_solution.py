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
out = pathlib.Path(os.environ.get("RINGTHEORY_GALLERY_OUT") or tempfile.mkdtemp()) / "spreading_solution"
script = root / "derivations" / "spreading_solution.py"
sys.argv = [str(script), "--out", str(out)]
runpy.run_path(str(script), run_name="__main__")
