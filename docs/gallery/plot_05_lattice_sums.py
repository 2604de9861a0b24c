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
out = pathlib.Path(os.environ.get("RINGTHEORY_GALLERY_OUT") or tempfile.mkdtemp()) / "lattice_sums"
script = root / "derivations" / "lattice_sums.py"
sys.argv = [str(script), "--out", str(out)]
runpy.run_path(str(script), run_name="__main__")
