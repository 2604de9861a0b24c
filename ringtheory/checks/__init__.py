"""The checks layer: every printed equation or number of the paper beside the toolkit's result.

One module per part of the paper, each a table of :class:`~ringtheory.checks.rules.Row`:

``section1``       the spreading annulus: the Green's-function solution, (2), Pringle's v_r;
``section2``       the linearised ring: (5)-(18), the viscous force, nu = alpha h c / 8;
``section2_sums``  the lattice sums: Phi, Psi, (19), (20), stability, epsilon, tau_nu;
``section3``       printed numbers of the simulations that follow by arithmetic;
``appendix``       the kinematics (A2)-(A4) and the reduction of s.

A row's verdict is what its rule returns (:mod:`ringtheory.checks.rules`).
:func:`rows` is the one registry, keyed by check id; ``ringtheory derive``
prints every row and the claims ledger (:mod:`ringtheory.claims.theory`)
names the rows each of its claims rests on.  The physics modules import
nothing from here.
"""
from __future__ import annotations

import functools
import importlib

__all__ = ["SECTIONS", "get", "result", "results", "rows"]

#: the check modules under ringtheory.checks, in the paper's order
SECTIONS = ("section1", "section2", "section2_sums", "section3", "appendix")


def section_rows(section):
    """The rows of one section module (imports it)."""
    if section not in SECTIONS:
        raise ValueError(f"section must be one of {SECTIONS}, got {section!r}")
    return importlib.import_module(f"ringtheory.checks.{section}").ROWS


@functools.cache
def rows():
    """``{check id: Row}`` over every section, in the paper's order (the registry).

    Examples
    --------
    >>> from ringtheory import checks
    >>> table = checks.rows()
    >>> list(table)[:3]
    ['greens_function_solution', 'eq2', 'pringle_vr']
    >>> "period_5.4" in table
    True
    """
    out = {}
    for section in SECTIONS:
        for row in section_rows(section):
            if row.id in out:
                raise RuntimeError(f"check id {row.id!r} is defined twice")
            out[row.id] = row
    return out


def get(check_id):
    """The :class:`~ringtheory.checks.rules.Row` with id ``check_id``.

    Examples
    --------
    >>> from ringtheory import checks
    >>> row = checks.get("period_5.4")
    >>> row.title
    'rotation period of the ring at radius 0.9'
    >>> row.evaluate(derived=6.0).verdict        # a different derived side is a correction
    'corrected'
    """
    table = rows()
    if check_id not in table:
        raise ValueError(f"check_id must be one of {list(table)}, got {check_id!r}")
    return table[check_id]


@functools.cache
def result(check_id):
    """The evaluated :class:`ringtheory._report.Check` of ``check_id`` (once per process).

    Examples
    --------
    >>> from ringtheory import checks
    >>> check = checks.result("period_5.4")
    >>> check.printed, check.derived, check.verdict
    ('5.4', '5.3647', 'confirmed')
    """
    return get(check_id).evaluate()


def results(ids=None):
    """Evaluated checks for ``ids`` (default: all, in the paper's order).

    Examples
    --------
    >>> from ringtheory import checks
    >>> [c.verdict for c in checks.results(["period_5.4"])]
    ['confirmed']
    """
    return [result(i) for i in (rows() if ids is None else ids)]
