"""Sphinx glue for the ringtheory site: API pages, the ledger's verdict tables, a PNG scraper.

Three jobs, each done at build time from the package itself so that nothing is typed twice:

* :func:`write_api_pages` writes one reST page per public module (``API_MODULES``) with an
  ``automodule`` of its ``__all__`` (autodoc + numpydoc) and a summary table; the
  top-level page lists the lazy exports of ``ringtheory/__init__.py`` (``_PUBLIC``) and
  links each to the module that defines it.
* The ``ledger-verdicts`` directive renders the claims of one paper section from a ledger
  document (:func:`load_ledger`): ``$RINGTHEORY_LEDGER`` (or ``ringtheory_ledger`` in
  ``conf.py``), a ``ledger.json`` written by ``ringtheory paper``.  Without one the build
  computes the fast claims (modules ``theory`` and ``numbers`` of
  :data:`ringtheory.claims.REGISTRY`, ~25 s) in process, and each page says which of its
  claims were not computed and how to include them.
* :func:`png_scraper` is a sphinx-gallery image scraper for the PNG files that a
  derivation script writes (the scripts save their charts and close the figures, so the
  matplotlib scraper would find nothing).
"""
from __future__ import annotations

import importlib
import json
import os
import pathlib
import re
import shutil
import tempfile
import time

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective

logger = logging.getLogger(__name__)

#: the public modules of the API reference, in the order of the layers (INTERFACES.md)
API_MODULES = (
    "ringtheory.model",
    "ringtheory.paper_setup",
    "ringtheory.criteria",
    "ringtheory.thresholds",
    "ringtheory.linear",
    "ringtheory.lattice",
    "ringtheory.dispersion",
    "ringtheory.spectrum",
    "ringtheory.spreading",
    "ringtheory.spreading_solver",
    "ringtheory.continuum_dedalus",
    "ringtheory.sph",
    "ringtheory.sph.kernel",
    "ringtheory.sph.neighbours",
    "ringtheory.sph.forces",
    "ringtheory.sph.smoothing",
    "ringtheory.sph.state",
    "ringtheory.sph.integrator",
    "ringtheory.sph.stability",
    "ringtheory.sph.snapshots",
    "ringtheory.sph.scenes",
    "ringtheory.sph.scenes.base",
    "ringtheory.sph.scenes.registry",
    "ringtheory.sph.scenes.ring_scene",
    "ringtheory.sph.scenes.double_ring_scene",
    "ringtheory.sph.scenes.annulus_scene",
    "ringtheory.sph.diagnostics",
    "ringtheory.sph.cli",
    "ringtheory.growth_measurement",
    "ringtheory.engine",
    "ringtheory.experiments",
    "ringtheory.experiments.config",
    "ringtheory.experiments.ring",
    "ringtheory.experiments.double_ring",
    "ringtheory.experiments.annulus",
    "ringtheory.experiments.annulus_setup",
    "ringtheory.experiments.annulus_cut",
    "ringtheory.experiments.annulus_reynolds",
    "ringtheory.checks",
    "ringtheory.checks.rules",
    "ringtheory.checks.section1",
    "ringtheory.checks.section2",
    "ringtheory.checks.section2_sums",
    "ringtheory.checks.section3",
    "ringtheory.checks.appendix",
    "ringtheory.claims",
    "ringtheory.claims.rules",
    "ringtheory.claims.theory",
    "ringtheory.claims.numbers",
    "ringtheory.claims.ring",
    "ringtheory.claims.double_ring",
    "ringtheory.claims.annulus",
    "ringtheory.claims.annulus_analysis",
    "ringtheory.claims.annulus_plots",
    "ringtheory.claims.annulus_cut",
    "ringtheory.claims.annulus_setup",
    "ringtheory.claims.reynolds",
    "ringtheory.sweep",
    "ringtheory.paper",
    "ringtheory.derive",
    "ringtheory.cli",
)

#: the paper's sections: key -> page title
SECTIONS = {
    "section1": "1 Introduction: the spreading annulus",
    "section2": "2 Stability analysis",
    "section3": "3 The simulations",
    "section4": "4 Conclusions",
    "appendix": "Appendix: the reduction of s",
}

#: claim module (ringtheory.claims.REGISTRY) -> paper section; the ids below override it.
#: The one place where a claim is given a section: a claim whose module is missing here
#: makes the build warn (and so fail under -W).
SECTION_OF_MODULE = {
    "theory": "section2",
    "numbers": "section2",
    "ring": "section3",
    "double_ring": "section3",
    "annulus": "section1",
    "annulus_cut": "section1",
    "reynolds": "section4",
    "annulus_setup": "section4",
}
SECTION_OF_ID = {
    # section 1: the annulus and its exact solution
    "greens_function_solution": "section1",
    "eq2": "section1",
    "pringle_vr": "section1",
    "fig1_reynolds": "section1",     # Fig. 1 across the Reynolds number the paper leaves open
    # section 3: the rotation period of the simulated ring
    "period_5.4": "section3",
    # appendix
    "A4": "appendix",
    "A4_reduction": "appendix",
}

#: the claim modules fast enough to compute during the build (seconds, no SPH)
FAST_MODULES = ("theory", "numbers")

VERDICT_CLASS = {"confirmed": "confirmed", "corrected": "corrected",
                 "not reproduced": "not-reproduced"}


def section_of(claim_id, module):
    """The paper section (a key of :data:`SECTIONS`) of a claim, or None if unmapped."""
    return SECTION_OF_ID.get(claim_id) or SECTION_OF_MODULE.get(module)


# ------------------------------------------------------------------------------ API pages

def _underline(text, char):
    return f"{text}\n{char * len(text)}\n"


def write_api_pages(app):
    """Write ``api/generated/<module>.rst`` for every module of :data:`API_MODULES`.

    Pages are rewritten only when their text changes, so an incremental build stays one.
    """
    out = pathlib.Path(app.srcdir) / "api" / "generated"
    out.mkdir(parents=True, exist_ok=True)
    pages = {"ringtheory": _top_level_page()}
    for name in API_MODULES:
        pages[name] = _module_page(name)
    for name, text in pages.items():
        path = out / f"{name}.rst"
        if not path.exists() or path.read_text() != text:
            path.write_text(text)
    for stale in out.glob("*.rst"):
        if stale.stem not in pages:
            stale.unlink()


def _top_level_page():
    import ringtheory

    lines = [_underline("ringtheory", "="), ".. automodule:: ringtheory", "   :no-members:", "",
             ".. currentmodule:: ringtheory", "",
             _underline("Top-level names", "-"),
             "Loaded from their modules on first access (``ringtheory/__init__.py``); each "
             "links to the module that defines it.", "",
             ".. autosummary::", ""]
    for name in sorted(ringtheory._PUBLIC):
        module = ringtheory._PUBLIC[name].removeprefix("ringtheory.")
        lines.append(f"   ~{module}.{name}")
    lines += ["", _underline("Modules", "-"), ".. autosummary::", ""]
    for name in API_MODULES:
        lines.append(f"   {name.removeprefix('ringtheory.')}")
    return "\n".join(lines) + "\n"


def _module_page(name):
    """The module's docstring, a summary table of its ``__all__``, then each name documented.

    One autodoc directive per name (not ``automodule :members:``, which would print the
    module docstring a second time), chosen by what the object is.
    """
    import inspect

    module = importlib.import_module(name)
    public = [x for x in getattr(module, "__all__", [])
              if not inspect.ismodule(getattr(module, x, None))]
    lines = [_underline(f"``{name}``", "="), f".. automodule:: {name}", "   :no-members:", "",
             f".. currentmodule:: {name}", ""]
    # a function or class re-exported from a module that has its own page is documented
    # there only (one target per object); the table links to it
    here, elsewhere = [], {}
    for x in public:
        home = getattr(getattr(module, x), "__module__", None)
        if (home != name and home in API_MODULES
                and (inspect.isclass(getattr(module, x)) or inspect.isroutine(getattr(module, x)))):
            elsewhere[x] = (f"~{home.removeprefix(name + '.')}.{x}" if home.startswith(name + ".")
                            else f"~{home}.{x}")
        else:
            here.append(x)
    if public:
        lines += [".. rubric:: Contents", "", ".. autosummary::", ""]
        lines += [f"   {elsewhere.get(x, x)}" for x in public]
        lines.append("")
    for x in here:
        obj = getattr(module, x)
        if inspect.isclass(obj) and issubclass(obj, BaseException):
            lines += [f".. autoexception:: {x}", ""]
        elif inspect.isclass(obj):
            lines += [f".. autoclass:: {x}", "   :members:", ""]
        elif inspect.isroutine(obj):
            lines += [f".. autofunction:: {x}", ""]
        else:
            lines += [f".. autodata:: {x}", ""]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------- markup of docstrings we do not own

#: Docstrings in files that other work owns (ringtheory/sph/, claims/, sweep.py, paper.py)
#: whose plain-text markup docutils misreads.  They are not edited here: the fix is
#: applied to the rendered text only, object by object, so that no other warning is
#: hidden.  "bars": ``|x|`` outside literals read as a substitution, escaped;
#: "columns": a two-column ```name``   text`` layout, made a definition list;
#: "stars": ``**params`` read as the start of bold text, escaped.
DOCSTRING_FIXES = {
    "ringtheory.sph.neighbours": ("bars",),
    "ringtheory.sph.diagnostics.RingEccentricity": ("bars",),
    "ringtheory.claims.annulus_setup.mechanism_verdict": ("bars",),
    "ringtheory.experiments.annulus_reynolds.power_law": ("bars",),
    "ringtheory.claims": ("columns",),
    "ringtheory.paper": ("columns",),
    "ringtheory.sweep.OBSERVABLES": ("stars",),
}

_LITERAL = re.compile(r"(``.+?``)")
_COLUMN_ROW = re.compile(r"^(``[^`]+``)(\s{2,})(\S.*)$")


def _outside_literals(line, fix):
    return "".join(part if part.startswith("``") else fix(part)
                   for part in _LITERAL.split(line))


def _columns_to_definitions(lines):
    out, i = [], 0
    while i < len(lines):
        m = _COLUMN_ROW.match(lines[i])
        if not m:
            out.append(lines[i])
            i += 1
            continue
        indent = len(m.group(1)) + len(m.group(2))
        out += [m.group(1), "    " + m.group(3)]
        i += 1
        while i < len(lines) and lines[i].strip() and lines[i].startswith(" " * indent):
            out.append("    " + lines[i].strip())
            i += 1
        out.append("")
    return out


def fix_docstring(app, what, name, obj, options, lines):
    """``autodoc-process-docstring``: apply :data:`DOCSTRING_FIXES` to the named objects."""
    fixes = DOCSTRING_FIXES.get(name, ())
    if "columns" in fixes:
        lines[:] = _columns_to_definitions(lines)
    if "bars" in fixes:
        lines[:] = [_outside_literals(x, lambda t: t.replace("|", "\\|")) for x in lines]
    if "stars" in fixes:
        lines[:] = [_outside_literals(x, lambda t: t.replace("*", "\\*")) for x in lines]


# ------------------------------------------------------------------------------ the ledger

def ledger_claims(document):
    """The claim entries of a ledger document: a plain list, or ``{"meta", "claims"}``."""
    if isinstance(document, dict):
        return list(document.get("claims", [])), dict(document.get("meta", {}))
    return list(document), {}


def load_ledger(app):
    """The build's ledger: ``{"source", "meta", "claims": {id: entry}, "computed": set}``.

    From ``$RINGTHEORY_LEDGER`` or ``conf.ringtheory_ledger`` when it names a file; else
    the fast claims computed in process.  Computed once per build.
    """
    cached = getattr(app, "ringtheory_ledger", None)     # once per build process
    if cached is not None:
        return cached
    path = os.environ.get("RINGTHEORY_LEDGER") or app.config.ringtheory_ledger
    if path:
        path = pathlib.Path(path)
        if not path.is_absolute():
            path = pathlib.Path(app.confdir).parent / path
        if not path.is_file():
            logger.warning(f"ringtheory ledger {path} not found; computing the fast claims")
            path = None
    if path:
        entries, meta = ledger_claims(json.loads(path.read_text()))
        ledger = {"source": str(path), "meta": meta,
                  "claims": {e["id"]: e for e in entries}, "computed": False,
                  "figures_dir": path.parent}
    else:
        ledger = _compute_fast_claims()
    app.ringtheory_ledger = ledger
    return ledger


def _compute_fast_claims():
    from ringtheory.claims import REGISTRY, LedgerConfig, get_claim_function

    t0 = time.perf_counter()
    out = pathlib.Path(tempfile.mkdtemp(prefix="ringtheory-docs-ledger-"))
    config = LedgerConfig(out=out, progress=False)
    claims = {}
    for claim_id, module, _ in REGISTRY:
        if module in FAST_MODULES:
            claims[claim_id] = get_claim_function(claim_id)(config).ledger_entry()
    logger.info(f"ringtheory: computed {len(claims)} fast claims in "
                f"{time.perf_counter() - t0:.0f} s")
    shutil.rmtree(out, ignore_errors=True)
    return {"source": None, "meta": {}, "claims": claims, "computed": True, "figures_dir": None}


def _rule_of(evidence):
    """The rule sentence of an evidence text (from ``Rule:`` on), or ''."""
    m = re.search(r"\bRule:\s*(.*)", evidence or "", flags=re.S)
    return m.group(1).strip() if m else ""


class LedgerVerdicts(SphinxDirective):
    """``.. ledger-verdicts:: section2``: the ledger's claims of one paper section.

    A summary table (id, claim, verdict, falsifiable), then each claim's paper value,
    toolkit value, whether its rule can fail and the mutation that would flip it, and the
    evidence (with the rule that decided the verdict).
    """

    required_arguments = 1

    def run(self):
        from ringtheory.claims import REGISTRY

        section = self.arguments[0]
        if section not in SECTIONS:
            raise self.error(f"section must be one of {list(SECTIONS)}, got {section!r}")
        ledger = load_ledger(self.env.app)
        if ledger["source"]:
            self.env.note_dependency(ledger["source"])     # a new ledger rereads the page
        ids = []
        for claim_id, module, _ in REGISTRY:
            where = section_of(claim_id, module)
            if where is None:
                logger.warning(f"claim {claim_id!r} (module {module!r}) has no paper section "
                               "in docs/_ext/ringtheory_docs.py", location=self.get_location())
            elif where == section:
                ids.append((claim_id, module))
        present = [(c, m) for c, m in ids if c in ledger["claims"]]
        missing = [(c, m) for c, m in ids if c not in ledger["claims"]]

        rst = []
        if ledger["source"]:
            meta = ledger["meta"]
            said = ", ".join(f"{k} {meta[k]}" for k in ("mode", "date", "commit") if meta.get(k))
            rst += [f"Verdicts read from the ledger ``{pathlib.Path(ledger['source']).name}``"
                    + (f" ({said})" if said else "") + ".", ""]
        else:
            rst += ["Verdicts computed while this site was built (the claims of "
                    + ", ".join(f"``ringtheory.claims.{m}``" for m in FAST_MODULES)
                    + ", which need no SPH run).", ""]
        if present:
            rst += [".. list-table::", "   :header-rows: 1", "   :widths: 18 52 16 14",
                    "   :class: ledger-table", "", "   * - id", "     - claim", "     - verdict",
                    "     - falsifiable"]
            for claim_id, _ in present:
                e = ledger["claims"][claim_id]
                verdict = e.get("verdict", "")
                rst += [f"   * - :ref:`{claim_id} <claim-{_slug(claim_id)}>`",
                        f"     - {_inline(e.get('claim', ''))}",
                        f"     - :verdict-{VERDICT_CLASS.get(verdict, 'not-reproduced')}:"
                        f"`{verdict}`", f"     - {_falsifiable_word(e)}"]
            rst.append("")
        if missing:
            names = ", ".join(f"``{c}``" for c, _ in missing)
            why = (f"not in the ledger ``{ledger['source']}``" if ledger["source"] else
                   "SPH claims, too slow for the site's build")
            rst += [".. admonition:: Not computed in this build", "   :class: warning", "",
                    f"   {names}: {why}.  To include them, run the ledger "
                    "(``ringtheory paper``, quick mode, ~10 minutes; or "
                    "``ringtheory paper --only ID`` for one claim) and build the site with "
                    "``RINGTHEORY_LEDGER=paper_report/ledger.json``.", ""]
        for claim_id, module in present:
            e = ledger["claims"][claim_id]
            rule = _rule_of(e.get("evidence", ""))
            rst += [f".. _claim-{_slug(claim_id)}:", "", f".. rubric:: {claim_id}", "",
                    f"*{_inline(e.get('claim', ''))}*  "
                    f"(``{_function_of(claim_id)}`` in :mod:`ringtheory.claims.{module}`)", "",
                    f":Verdict: **{e.get('verdict', '')}**",
                    f":Paper: {_inline(e.get('paper_value', ''))}",
                    f":Toolkit: {_inline(e.get('toolkit_value', ''))}",
                    f":Falsifiable: {_falsifiable_word(e)}",
                    f":Mutation: {_inline(e.get('mutation', '')) or 'not recorded'}"]
            if rule:
                rst.append(f":Rule: {_inline(rule)}")
            rst += [f":Evidence: {_inline(e.get('evidence', ''))}", ""]
        node = nodes.section()
        node.document = self.state.document
        self.state.nested_parse(StringList(rst, source="ledger"), self.content_offset, node)
        return node.children


def _falsifiable_word(entry):
    """The ledger entry's ``falsifiable`` flag in words (a ledger written before the flag
    was recorded has none)."""
    if entry.get("verdict") == "error":
        return "null: not assessed, the computation raised"
    if "falsifiable" not in entry:
        return "not recorded"
    return {True: "true", False: "**false**: cannot fail at this tolerance",
            None: "null: no mutation declared"}.get(entry["falsifiable"], "not recorded")


def _function_of(claim_id):
    from ringtheory.claims import REGISTRY

    return next(fn for c, _, fn in REGISTRY if c == claim_id)


def _slug(text):
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")


def _inline(text):
    """Plain ledger text as one line of reST: no markup, no line breaks."""
    text = " ".join(str(text).split())
    return re.sub(r"([\\`*_|<>\[\]])", r"\\\1", text) if text else "--"


def _verdict_role(cls):
    def role(name, rawtext, text, lineno, inliner, options=None, content=None):
        return [nodes.inline(rawtext, text, classes=["verdict", cls])], []
    return role


# ------------------------------------------------------------------------------ references

def _import_dotted(path):
    """The object a dotted path names (module attributes followed), or None."""
    parts = path.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        try:
            for attr in parts[i:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return None
        return obj
    return None


def resolve_reexport(app, env, node, contnode):
    """``missing-reference``: a name re-exported elsewhere (``ringtheory.growth_rates``,
    ``ringtheory.sph.annulus``) links to where it is documented, the module that
    defines it (``ringtheory.spectrum.growth_rates``); functions and classes only, whose
    ``__module__`` and ``__qualname__`` say where that is."""
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"]
    candidates = [target] if target.startswith("ringtheory") else []
    if node.get("py:module"):
        candidates.insert(0, f"{node['py:module']}.{target}")
    for candidate in candidates:
        obj = _import_dotted(candidate)
        home, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
        if not (isinstance(home, str) and isinstance(qualname, str)):
            continue
        canonical = f"{home}.{qualname}"
        if canonical in (target, candidate):
            continue
        return env.get_domain("py").resolve_xref(env, node["refdoc"], app.builder,
                                                 node["reftype"], canonical, node, contnode)
    return None


# ------------------------------------------------------------------------------ gallery

#: where the gallery examples write their PNG files (read by png_scraper)
GALLERY_OUT_ENV = "RINGTHEORY_GALLERY_OUT"


def run_derivation(name):
    """Run ``derivations/<name>.py`` as it is (the script the test suite runs, so a
    derivation is written once), its charts written under the gallery's scratch directory
    (:data:`GALLERY_OUT_ENV`, or a new temporary one) for :func:`png_scraper`.  The
    gallery pages of the derivation scripts call this; the build puts this module on
    ``sys.path`` (docs/conf.py)."""
    import runpy
    import sys
    import tempfile

    root = pathlib.Path(__file__).resolve().parents[2]  # docs/_ext -> the repository
    out = pathlib.Path(os.environ.get(GALLERY_OUT_ENV) or tempfile.mkdtemp()) / name
    script = root / "derivations" / f"{name}.py"
    argv = sys.argv
    sys.argv = [str(script), "--out", str(out)]
    try:
        runpy.run_path(str(script), run_name="__main__")
    finally:
        sys.argv = argv


def png_scraper(block, block_vars, gallery_conf):
    """sphinx-gallery scraper: the PNG files written under ``$RINGTHEORY_GALLERY_OUT``
    since the last block, copied to the gallery's image paths and shown in the page."""
    from sphinx_gallery.scrapers import figure_rst

    root = pathlib.Path(os.environ[GALLERY_OUT_ENV])
    seen = gallery_conf.setdefault("_ringtheory_seen_png", set())
    images = []
    for png in sorted(root.rglob("*.png")):
        if png in seen:
            continue
        seen.add(png)
        target = next(block_vars["image_path_iterator"])
        shutil.copyfile(png, target)
        images.append(target)
    return figure_rst(images, gallery_conf["src_dir"])


def setup(app):
    app.add_config_value("ringtheory_ledger", "", "env")
    app.connect("builder-inited", write_api_pages)
    app.connect("autodoc-process-docstring", fix_docstring)
    app.connect("missing-reference", resolve_reexport)
    app.add_directive("ledger-verdicts", LedgerVerdicts)
    for cls in VERDICT_CLASS.values():
        app.add_role(f"verdict-{cls}", _verdict_role(cls))
    return {"parallel_read_safe": False, "parallel_write_safe": True}
