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
out = pathlib.Path(os.environ.get("RINGTHEORY_GALLERY_OUT") or tempfile.mkdtemp()) / "growth_spectrum"
script = root / "derivations" / "growth_spectrum.py"
sys.argv = [str(script), "--out", str(out)]
runpy.run_path(str(script), run_name="__main__")
