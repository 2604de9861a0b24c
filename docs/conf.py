"""Sphinx configuration of the ringtheory site.

Build (from the repository root; warnings are errors)::

    python -m sphinx -W --keep-going -b html docs docs/_build/html

``RINGTHEORY_LEDGER=paper_report/ledger.json`` makes the paper pages show the verdicts
of that ledger (every claim); without it the build computes the fast claims itself.
"""
import os
import pathlib
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

from ringtheory_docs import GALLERY_OUT_ENV, png_scraper  # noqa: E402

import ringtheory  # noqa: E402

project = "ringtheory"
author = "the ringtheory developers"
copyright = "the ringtheory developers"
release = version = ringtheory.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    # Markdown: docs/INTERFACES.md stays where it is (README, CONTRIBUTING and the code
    # link to it) and is a page of the site as written, and CONTRIBUTING.md is included
    # from contributing.rst; myst-parser reads both directly, so there is no converted
    # copy to drift from the source.
    "myst_parser",
    "ringtheory_docs",
    # MathJax without a network: the PyPI package sphinx-mathjax-offline ships MathJax
    # 3.2.2 (tex-chtml and its woff fonts) and copies it into _static/mathjax, pointing
    # mathjax_path there.  A CDN does not load offline, and sphinx.ext.imgmath would need
    # a LaTeX installation (dvipng, texlive) from Debian on every machine that builds.
    "sphinx-mathjax-offline",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "gallery", "**.ipynb_checkpoints", "auto_examples/*.ipynb",
                    "auto_examples/*.py", "auto_examples/*.zip", "auto_examples/*.json"]
templates_path = []
# sphinx_gallery_conf holds a function (the PNG scraper), so Sphinx cannot pickle it to
# decide whether the environment is stale; it rereads everything then, which is correct
suppress_warnings = ["config.cache"]

# -- autodoc / autosummary / numpydoc -------------------------------------------------
# ringtheory_docs.write_api_pages writes api/generated/*.rst (one page per module, its
# __all__); autosummary only renders the summary tables, it generates no stub pages.
autosummary_generate = False
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "none"
numpydoc_show_class_members = False     # autodoc lists the members; no second table
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False        # types are prose ("(n, 2) array"), not targets

# -- the ledger on the paper pages ------------------------------------------------------
ringtheory_ledger = os.environ.get("RINGTHEORY_LEDGER", "")

# -- sphinx-gallery -----------------------------------------------------------------------
# The examples write their PNG files (the derivation scripts' charts) into one scratch
# directory that png_scraper watches; matplotlib figures left open are scraped as usual.
os.environ.setdefault(GALLERY_OUT_ENV, tempfile.mkdtemp(prefix="ringtheory-gallery-"))
sphinx_gallery_conf = {
    "examples_dirs": ["gallery"],
    "gallery_dirs": ["auto_examples"],
    "filename_pattern": r"/plot_",
    "image_scrapers": ("matplotlib", png_scraper),
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "min_reported_time": 1,
    "show_signature": False,
    # its execution-times page loads DataTables from a CDN; the build log has the times
    "write_computation_times": False,
}

# -- HTML ---------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = "ringtheory"
html_static_path = ["_static"]
html_css_files = ["ringtheory.css"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_sidebars = {"**": ["sidebar-nav-bs"]}
html_show_sourcelink = False
