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
out = pathlib.Path(os.environ.get("RINGTHEORY_GALLERY_OUT") or tempfile.mkdtemp()) / "linear_theory"
script = root / "derivations" / "linear_theory.py"
sys.argv = [str(script), "--out", str(out)]
runpy.run_path(str(script), run_name="__main__")
