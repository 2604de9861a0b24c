"""Rules that turn evidence into a verdict, and the table row that applies them.

A check is a row ``Row(id, title, derived, printed, rule, describe)``:
``derived()`` computes the toolkit's result, ``printed()`` returns the paper's
form, and ``rule(derived, printed)`` returns the verdict.  Nothing else sets a
verdict.  Two kinds of rule:

* comparisons (:class:`SymbolicEqual`, :class:`Equal`, :class:`Close`):
  ``confirmed`` when derived equals printed, ``corrected`` when it does not
  (the derived form is then the correction);
* criteria (:class:`Holds`): a measured or computed statement passes its
  stated test (``confirmed``) or fails it (``not reproduced``).

Passing ``derived=`` or ``printed=`` to :meth:`Row.evaluate` replaces the
computed or printed side, which is how the tests show that each rule can give
either answer.  Falsifiability as data: a :class:`Mutation` is a named change of a
rule's input that would make the paper wrong, and :func:`falsification` applies a
rule's mutations to its evidence (falsifiable: some mutation changes the verdict).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from ringtheory._report import VERDICTS, Check

__all__ = [
    "CONFIRMED", "CORRECTED", "NOT_REPRODUCED",
    "Close", "Equal", "Holds", "Mutation", "Row", "SymbolicEqual",
    "comparison", "count_verdicts", "criterion", "falsification", "least_favourable",
    "measurement", "printed_changed", "symbolic_equal",
]

CONFIRMED, CORRECTED, NOT_REPRODUCED = VERDICTS


def comparison(equal):
    """The verdict of a comparison: ``confirmed`` if ``equal``, else ``corrected``.

    Examples
    --------
    >>> from ringtheory.checks.rules import comparison
    >>> comparison(2 + 2 == 4), comparison(2 + 2 == 5)
    ('confirmed', 'corrected')
    """
    return CONFIRMED if bool(equal) else CORRECTED


def criterion(passes):
    """The verdict of a criterion: ``confirmed`` if it ``passes``, else ``not reproduced``.

    Examples
    --------
    >>> from ringtheory.checks.rules import criterion
    >>> criterion(True), criterion(False)
    ('confirmed', 'not reproduced')
    """
    return CONFIRMED if bool(passes) else NOT_REPRODUCED


def measurement(agrees_with_printed, agrees_with_correction=False):
    """The verdict of a measurement set beside a printed prediction and a corrected one.

    ``confirmed`` if the measurement agrees with the printed prediction;
    ``corrected`` if it agrees only with the toolkit's corrected prediction;
    ``not reproduced`` if it agrees with neither.

    Examples
    --------
    >>> from ringtheory.checks.rules import measurement
    >>> measurement(True), measurement(False, True), measurement(False, False)
    ('confirmed', 'corrected', 'not reproduced')
    """
    if bool(agrees_with_printed):
        return CONFIRMED
    return CORRECTED if bool(agrees_with_correction) else NOT_REPRODUCED


def least_favourable(verdicts):
    """The worst of several verdicts (confirmed < corrected < not reproduced).

    Examples
    --------
    >>> from ringtheory.checks.rules import least_favourable
    >>> least_favourable(["confirmed", "corrected", "confirmed"])
    'corrected'
    """
    verdicts = list(verdicts)
    if not verdicts:
        raise ValueError("verdicts must not be empty")
    return max(verdicts, key=VERDICTS.index)


def count_verdicts(items):
    """``{verdict: count}`` over objects with a ``verdict`` attribute, in first-seen order.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> from ringtheory.checks.rules import count_verdicts
    >>> items = [SimpleNamespace(verdict=v) for v in ("confirmed", "corrected", "confirmed")]
    >>> count_verdicts(items)
    {'confirmed': 2, 'corrected': 1}
    """
    counts = {}
    for item in items:
        counts[item.verdict] = counts.get(item.verdict, 0) + 1
    return counts


def _pairs(derived, printed):
    if isinstance(derived, dict) and isinstance(printed, dict):
        if derived.keys() != printed.keys():
            return None
        return [(derived[k], printed[k]) for k in derived]
    if isinstance(derived, (tuple, list)) and isinstance(printed, (tuple, list)):
        if len(derived) != len(printed):
            return None
        return list(zip(derived, printed))
    return [(derived, printed)]


def symbolic_equal(derived, printed):
    """Exact equality of SymPy expressions (elementwise for tuples, lists, dicts).

    ``simplify(expand_trig(expand(derived - printed))) == 0``.

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.checks.rules import symbolic_equal
    >>> x = sp.Symbol("x")
    >>> symbolic_equal(sp.sin(2 * x), 2 * sp.sin(x) * sp.cos(x))
    True
    >>> symbolic_equal([(x + 1)**2, x], [x**2 + 1, x])     # elementwise; the first differs
    False
    """
    import sympy as sp

    pairs = _pairs(derived, printed)
    if pairs is None:
        return False
    for a, b in pairs:
        if isinstance(a, (tuple, list, dict)):
            if not symbolic_equal(a, b):
                return False
            continue
        diff = sp.sympify(a) - sp.sympify(b)
        if sp.expand(diff) != 0 and sp.simplify(sp.expand_trig(sp.expand(diff))) != 0:
            return False
    return True


@dataclass(frozen=True)
class SymbolicEqual:
    """Comparison: derived and printed are the same SymPy expression(s).

    Examples
    --------
    >>> import sympy as sp
    >>> from ringtheory.checks.rules import SymbolicEqual
    >>> x = sp.Symbol("x")
    >>> SymbolicEqual()(sp.cos(x)**2 + sp.sin(x)**2, 1), SymbolicEqual()(x**2, x)
    ('confirmed', 'corrected')
    """

    def __call__(self, derived, printed):
        return comparison(symbolic_equal(derived, printed))

    def describe(self):
        return "confirmed if derived - printed simplifies to 0 (SymPy), else corrected"


@dataclass(frozen=True)
class Equal:
    """Comparison: ``derived == printed`` (exact: integers, root multiplicities).

    Examples
    --------
    >>> from ringtheory.checks.rules import Equal
    >>> Equal()(3, 3), Equal()((1, 2), (1, 3))
    ('confirmed', 'corrected')
    """

    def __call__(self, derived, printed):
        return comparison(derived == printed)

    def describe(self):
        return "confirmed if derived == printed exactly, else corrected"


@dataclass(frozen=True)
class Close:
    """Comparison of numbers (or arrays) to a stated tolerance.

    ``max|derived - printed| <= atol + rtol * max|printed|``; ``why`` says
    where the tolerance comes from.

    Examples
    --------
    >>> from ringtheory.checks.rules import Close
    >>> rule = Close(atol=0.05, why="two significant figures")
    >>> rule(5.3647, 5.4), rule(5.3, 5.4)
    ('confirmed', 'corrected')
    """

    rtol: float = 0.0
    atol: float = 0.0
    why: str = ""

    def __call__(self, derived, printed):
        import numpy as np

        d = np.asarray(derived, dtype=complex)
        p = np.asarray(printed, dtype=complex)
        if d.shape != p.shape:
            return comparison(False)
        err = float(np.max(np.abs(d - p))) if d.size else 0.0
        scale = float(np.max(np.abs(p))) if p.size else 0.0
        return comparison(err <= self.atol + self.rtol * scale)

    def describe(self):
        return (f"confirmed if max|derived - printed| <= {self.atol:g} + {self.rtol:g} max|printed|"
                + (f" ({self.why})" if self.why else "") + ", else corrected")


@dataclass(frozen=True)
class Holds:
    """Criterion: ``test(derived, printed)`` is true.

    ``statement`` says the test in words (it goes into the evidence).

    Examples
    --------
    >>> from ringtheory.checks.rules import Holds
    >>> rule = Holds(lambda d, p: d < p, "derived < printed")
    >>> rule(1, 2), rule(3, 2)
    ('confirmed', 'not reproduced')
    >>> rule.describe()
    'confirmed if derived < printed, else not reproduced'
    """

    test: Callable[[Any, Any], bool]
    statement: str

    def __call__(self, derived, printed):
        return criterion(self.test(derived, printed))

    def describe(self):
        return f"confirmed if {self.statement}, else not reproduced"


@dataclass(frozen=True)
class Mutation:
    """A named change of a rule's input under which the paper would be wrong.

    ``apply(*args)`` returns the changed arguments of the verdict function, as a tuple
    (a one-argument rule returns a 1-tuple).  ``name`` says the change in a few words
    ("growth rates x 0.8"); it is what the ledger's ``mutation`` column quotes.

    Examples
    --------
    >>> from ringtheory.checks.rules import Mutation
    >>> m = Mutation("x 0.8", lambda x: (0.8 * x,))
    >>> m(2.0), m.name
    ((1.6,), 'x 0.8')
    """

    name: str
    apply: Callable

    def __call__(self, *args):
        out = self.apply(*args)
        if not isinstance(out, tuple):
            raise TypeError(f"mutation {self.name!r} must return the arguments as a tuple")
        return out


def _mutation_text(tested_on, results, falsifiable):
    flips = [f"{r['name']} (-> {r['verdict']})" for r in results if r["flips"]]
    keeps = [r["name"] for r in results if not r["flips"]]
    if falsifiable is None:
        return "no mutation declared"
    parts = []
    if flips:
        parts.append("flips it: " + "; ".join(flips))
    if keeps:
        parts.append("does not flip it: " + "; ".join(keeps))
    text = ", ".join(parts)
    if tested_on:
        text += f" (on {tested_on})"
    if not falsifiable:
        text = "cannot fail at this tolerance: " + text
    return text


def falsification(verdict, args, mutations, reference=None):
    """Whether a rule can fail: its verdict under each stated mutation of its input.

    ``verdict(*args)`` is the rule on the claim's own evidence ``args``; ``mutations``
    (:class:`Mutation`) change that input the way the paper would be wrong.  If the
    verdict is ``confirmed`` they are applied to ``args`` (the claim's own evidence);
    otherwise to ``reference`` (made-up input of the same shape on which the paper's
    statement holds), if given, to record what would flip it there.  ``falsifiable``:
    True if the verdict on the own evidence is not ``confirmed`` (the rule failed, so it
    can fail) or if some mutation of the own evidence changes it; False if it is
    confirmed and survives every mutation ("cannot fail at this tolerance"); None if it
    is confirmed and no mutation is declared.

    Returns
    -------
    dict
        ``falsifiable``, ``verdict`` (on the own evidence), ``tested_on`` ("its own
        evidence", "made-up input where the paper's statement holds" or None),
        ``mutations`` (``[{"name", "verdict", "flips"}]``) and ``mutation`` (the text of
        the ledger's column).

    Examples
    --------
    >>> from ringtheory.checks.rules import Mutation, criterion, falsification
    >>> rule = lambda x: criterion(abs(x - 1) <= 0.1)
    >>> scale = [Mutation("x 0.8", lambda x: (0.8 * x,)), Mutation("x 1.05", lambda x: (1.05 * x,))]
    >>> f = falsification(rule, (1.0,), scale)
    >>> f["falsifiable"], f["mutation"]
    (True, 'flips it: x 0.8 (-> not reproduced), does not flip it: x 1.05 (on its own evidence)')
    >>> falsification(rule, (1.0,), scale[1:])["falsifiable"]     # survives every mutation
    False
    >>> falsification(rule, (2.0,), scale, reference=(1.0,))["tested_on"]
    "made-up input where the paper's statement holds"
    """
    base = verdict(*args)
    if not mutations:
        failed = base != CONFIRMED
        return {"falsifiable": True if failed else None, "verdict": base, "tested_on": None,
                "mutations": [],
                "mutation": ("its verdict on its own evidence is not confirmed; no mutation "
                             "declared" if failed else _mutation_text(None, [], None))}
    if base == CONFIRMED:
        on, tested_on = args, "its own evidence"
    elif reference is not None:
        on, tested_on = tuple(reference), "made-up input where the paper's statement holds"
    else:
        on, tested_on = None, None
    results = []
    if on is not None:
        start = verdict(*on)
        for m in mutations:
            v = verdict(*m(*on))
            results.append({"name": m.name, "verdict": v, "flips": v != start})
    falsifiable = base != CONFIRMED or any(r["flips"] for r in results)
    text = _mutation_text(tested_on, results, falsifiable)
    if on is None:
        text = ("its verdict on its own evidence is not confirmed; mutations not applied: "
                + ", ".join(m.name for m in mutations))
    return {"falsifiable": bool(falsifiable), "verdict": base, "tested_on": tested_on,
            "mutations": results, "mutation": text}


def _perturbed(value, rule):
    """A printed form that differs from ``value`` by more than ``rule`` allows."""
    import numpy as np

    if isinstance(rule, Close):
        v = np.asarray(value, dtype=complex)
        return v + 10 * (rule.atol + rule.rtol * float(np.max(np.abs(v)))) + 1e-3 * (1 + np.abs(v))
    if isinstance(rule, Equal):
        return ("not", value)
    if isinstance(value, dict):
        first = next(iter(value))
        return {**value, first: _perturbed(value[first], rule)}
    if isinstance(value, (tuple, list)):
        return (_perturbed(value[0], rule),) + tuple(value[1:])
    import sympy as sp

    return sp.sympify(value) + sp.Symbol("mutation")


def printed_changed(rule):
    """The comparisons' one mutation: the printed form changed beyond ``rule``'s tolerance
    (a fresh symbol added to a SymPy form, ``("not", x)`` for an exact one, a shift of ten
    tolerances for a number): the paper would then print something the derivation does not
    give.

    Examples
    --------
    >>> from ringtheory.checks.rules import Close, falsification, printed_changed
    >>> rule = Close(atol=0.05)
    >>> falsification(rule, (5.36, 5.4), (printed_changed(rule),))["falsifiable"]
    True
    """
    return Mutation("the printed form changed beyond the tolerance",
                    lambda d, p: (d, _perturbed(p, rule)))


def _no_data(derived, printed):
    return {}


@dataclass(frozen=True)
class Row:
    """One check: the paper's printed form beside the toolkit's, and the rule between them.

    Attributes
    ----------
    id, title : str
    derived : callable () -> object
        The toolkit's result, computed (SymPy expression, number, or a dict of evidence).
    printed : callable () -> object
        The paper's form, in the same shape as ``derived`` for a comparison.
    rule : callable (derived, printed) -> verdict
        :class:`SymbolicEqual`, :class:`Equal`, :class:`Close` or :class:`Holds`.
    describe : callable (derived, printed) -> (printed_text, derived_text, note)
        The words of the report, built from the same objects the rule saw.
    data : callable (derived, printed) -> dict
        Numbers behind the evidence (JSON-serialisable).
    mutations : tuple of Mutation
        Changes of ``(derived, printed)`` under which the paper would be wrong; a
        comparison without any has :func:`printed_changed`.  :meth:`evaluate` applies
        them (:func:`falsification`) and the check carries ``falsifiable`` and
        ``mutation``.

    Examples
    --------
    >>> from ringtheory.checks.rules import Equal, Row
    >>> row = Row("demo", "two plus two", derived=lambda: 2 + 2, printed=lambda: 4,
    ...           rule=Equal(), describe=lambda d, p: (str(p), str(d), ""))
    >>> check = row.evaluate()
    >>> check.verdict, check.note
    ('confirmed', 'Rule: confirmed if derived == printed exactly, else corrected.')
    >>> row.evaluate(derived=5).verdict            # replacing a side changes the verdict
    'corrected'
    """

    id: str
    title: str
    derived: Callable[[], Any]
    printed: Callable[[], Any]
    rule: Callable[[Any, Any], str]
    describe: Callable[[Any, Any], tuple]
    data: Callable[[Any, Any], dict] = field(default=_no_data)
    mutations: tuple = ()

    def row_mutations(self):
        """The declared mutations, or :func:`printed_changed` for a comparison."""
        if self.mutations:
            return tuple(self.mutations)
        if isinstance(self.rule, (SymbolicEqual, Equal, Close)):
            return (printed_changed(self.rule),)
        return ()

    def evaluate(self, *, derived=None, printed=None):
        """Apply the rule; ``derived=`` / ``printed=`` replace either side (tests use this).

        Returns
        -------
        ringtheory._report.Check
        """
        d = self.derived() if derived is None else derived
        p = self.printed() if printed is None else printed
        verdict = self.rule(d, p)
        printed_text, derived_text, note = self.describe(d, p)
        rule_text = self.rule.describe() if hasattr(self.rule, "describe") else ""
        if rule_text:
            note = (note + " " if note else "") + f"Rule: {rule_text}."
        f = falsification(self.rule, (d, p), self.row_mutations())
        return Check(id=self.id, title=self.title, printed=str(printed_text),
                     derived=str(derived_text), verdict=verdict, note=note,
                     data=dict(self.data(d, p)), falsifiable=f["falsifiable"],
                     mutation=f["mutation"])
