"""Rules of the measured claims as objects: each holds its constants and writes its own sentence.

A measured claim's verdict is what its rule returns, and the "Verdict rule:" sentence of
its evidence is the rule's :meth:`Rule.describe`, built from the same constants the test
reads, so the two cannot drift.  The rule classes (:class:`Rule`, :class:`Window`,
:class:`WithinUntil`, :class:`AnyRun`, :class:`RatioWithin`, :class:`AllOf`) are
described in ``docs/design/claims_rules.rst``.

Examples
--------
>>> from ringtheory.claims.rules import Window, WithinUntil
>>> rule = WithinUntil("L1", 0.05, until="the break-up")
>>> rule.statement()
'L1 <= 0.05 at every sample until the break-up, and the run reaches that time'
>>> rule.assess([0.0, 1.0, 2.0], [0.01, 0.02, 0.03], Window(2.0))["holds"]
True
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ringtheory.checks.rules import (
    CONFIRMED,
    CORRECTED,
    NOT_REPRODUCED,
    Mutation,
    criterion,
    falsification,
    measurement,
)

__all__ = ["AllOf", "AnyRun", "Mutation", "RatioWithin", "Rule", "Window", "WithinUntil",
           "cannot_fail_sentence", "flag_fields"]

#: relative slack when a sample time is compared with a horizon (t = k dt round-off)
_T_SLACK = 1e-12
#: relative slack of "the run reached its horizon" (a last checkpoint a hair short of it)
_REACH_SLACK = 1e-9


class Rule:
    """The base of a measured claim's rule: a callable with :meth:`describe`.

    A subclass holds its constants as (frozen dataclass) fields, returns a verdict from
    ``__call__`` and says the test in words in :meth:`describe`; :meth:`sentence` is what
    the claim's evidence prints.

    Examples
    --------
    >>> from ringtheory.claims.rules import Rule
    >>> class Positive(Rule):
    ...     def describe(self):
    ...         return "confirmed if the value is above 0, else not reproduced"
    ...     def __call__(self, x):
    ...         return "confirmed" if x > 0 else "not reproduced"
    >>> Positive()(2.0), Positive().sentence()
    ('confirmed', 'Verdict rule: confirmed if the value is above 0, else not reproduced.')

    A rule declares its mutations (a subclass overrides :meth:`mutations`, or a rule
    object is given them in its ``mutate`` field), and :meth:`falsification` applies them:

    >>> from ringtheory.claims.rules import Mutation
    >>> class Near1(Positive):
    ...     def __call__(self, x):
    ...         return "confirmed" if abs(x - 1) <= 0.1 else "not reproduced"
    ...     def mutations(self):
    ...         return (Mutation("x 0.8", lambda x: (0.8 * x,)),)
    >>> Near1().falsification(1.02)["falsifiable"], Positive().falsification(2.0)["falsifiable"]
    (True, None)
    """

    def describe(self):  # pragma: no cover - every rule overrides it
        raise NotImplementedError

    def sentence(self):
        """``"Verdict rule: <describe()>."``, the sentence of the claim's evidence."""
        return f"Verdict rule: {self.describe()}."

    def mutations(self):
        """The :class:`Mutation` s of the rule's input under which the paper would be wrong
        (default: those of a ``mutate`` field, else none)."""
        return tuple(getattr(self, "mutate", ()) or ())

    def reference(self):
        """Made-up input (a tuple of the verdict function's arguments) on which the paper's
        statement holds, to show what the mutations would flip when the claim's own
        evidence is not confirmed (default: a ``made_up`` field, else None)."""
        made_up = getattr(self, "made_up", None)
        return None if made_up is None else tuple(made_up)

    def falsification(self, *args, verdict=None):
        """:func:`ringtheory.checks.rules.falsification` of this rule on ``args``.

        ``verdict`` (default: the rule itself) is the function from ``args`` to the
        verdict, for a rule whose call reads digested input (an :class:`AnyRun` reads one
        bool per run, its claim a list of runs): the mutations change ``args``.
        """
        return falsification(verdict or self, args, self.mutations(), self.reference())


@dataclass(frozen=True)
class Window:
    """The stretch of a time series a rule reads: every sample up to ``horizon_t``.

    ``earliest_t`` (optional): the horizon counts only if it comes no earlier than this
    (a run whose break-up ends the window after 0.2 revolutions has not followed the
    solution "for ten revolutions").  Times in code units.

    Examples
    --------
    >>> from ringtheory.claims.rules import Window
    >>> w = Window(2.0, earliest_t=1.5)
    >>> w.samples([0.0, 1.0, 2.0, 3.0], "abcd"), w.reached([0.0, 1.0, 2.0]), w.late_enough
    ([(0.0, 'a'), (1.0, 'b'), (2.0, 'c')], True, True)
    >>> w.reached([0.0, 1.0]), Window(1.0, earliest_t=1.5).late_enough
    (False, False)
    """

    horizon_t: float
    earliest_t: float | None = None

    def samples(self, t, values):
        """``[(t, value)]`` of the samples at or before the horizon."""
        return [(a, b) for a, b in zip(t, values) if a <= self.horizon_t * (1 + _T_SLACK)]

    def reached(self, t):
        """True if the samples ``t`` reach the horizon (the run got there)."""
        t = list(t)
        return bool(t) and t[-1] >= self.horizon_t * (1 - _REACH_SLACK)

    @property
    def late_enough(self):
        """True if the horizon is no earlier than ``earliest_t`` (always, without one)."""
        return self.earliest_t is None or self.horizon_t >= self.earliest_t * (1 - _T_SLACK)


@dataclass(frozen=True)
class WithinUntil(Rule):
    """Criterion on one time series: ``quantity`` within ``tolerance`` at every sample of a
    :class:`Window`, which the run reaches and which comes late enough.

    ``target=None``: the test is ``value <= tolerance``; else ``|value - target| <=
    tolerance`` (``percent`` writes the tolerance as a percentage of the target).
    ``until`` names the horizon in words, ``late`` the lower bound on it (or "").  A
    NaN never passes.

    Examples
    --------
    >>> from ringtheory.claims.rules import Window, WithinUntil
    >>> rule = WithinUntil("the torque fraction", 0.1, target=1.0, percent=True,
    ...                    until="its horizon")
    >>> rule.statement()
    'the torque fraction within 10% of 1 at every sample until its horizon, and the run reaches that time'
    >>> a = rule.assess([0.0, 1.0, 2.0], [1.0, 1.5, 1.0], Window(2.0))
    >>> a["holds"], a["first_off_t"], rule(a)
    (False, 1.0, 'not reproduced')
    """

    quantity: str
    tolerance: float
    target: float | None = None
    percent: bool = False
    until: str = "its horizon"
    late: str = ""
    mutate: tuple = field(default=(), compare=False)
    made_up: tuple | None = field(default=None, compare=False)

    def passes(self, value):
        if self.target is None:
            return value <= self.tolerance
        return abs(value - self.target) <= self.tolerance

    def describe(self):
        return f"confirmed if {self.statement()}, else not reproduced"

    def statement(self):
        """The test on one series, in words (what :class:`AnyRun` quotes)."""
        if self.target is None:
            test = f"{self.quantity} <= {self.tolerance:g}"
        elif self.percent:
            test = f"{self.quantity} within {self.tolerance:.0%} of {self.target:g}"
        else:
            test = f"{self.quantity} within {self.tolerance:g} of {self.target:g}"
        return (f"{test} at every sample until {self.until}, and the run reaches that time"
                + (f", which is no earlier than {self.late}" if self.late else ""))

    def assess(self, t, values, window, paused=False):
        """The rule on one series.

        Returns
        -------
        dict
            ``horizon_t``, ``reached`` (the samples reach the horizon), ``late_enough``,
            ``holds`` (reached, late enough, some sample and none off), ``worst`` (the
            largest value up to the horizon, None without samples), ``held_until_t`` (the
            last sample before the first one off; None if the first is off),
            ``first_off_t`` (None if none), ``undecided`` (``paused`` before the horizon
            with no sample off: the rest of the run could still make it hold).
        """
        t = list(t)
        within = window.samples(t, values)
        off = [a for a, b in within if not self.passes(b)]
        first = off[0] if off else None
        held = [a for a, _ in within if first is None or a < first]
        reached = window.reached(t)
        late = window.late_enough
        return {"horizon_t": window.horizon_t, "reached": reached, "late_enough": bool(late),
                "holds": bool(reached and late and within and first is None),
                "worst": max((b for _, b in within), default=None),
                "held_until_t": held[-1] if held else None, "first_off_t": first,
                "undecided": bool(paused and not reached and first is None)}

    def __call__(self, assessment):
        """The verdict of one :meth:`assess` result."""
        return criterion(assessment["holds"])


@dataclass(frozen=True)
class AnyRun(Rule):
    """A best-of-N rule: confirmed if some run meets ``per_run``, else not reproduced.

    ``runs`` names what is run (e.g. "run of the series"), ``per_run`` says the test on one
    run (a string or an object with ``statement()``), ``why`` why any one run stands for the
    paper's statement: the runs differ only in what the paper does not state, so a run
    that meets it is the paper's method in one reading of its unstated set-up.
    :meth:`passing` names the runs that meet it, for the evidence.

    Examples
    --------
    >>> from ringtheory.claims.rules import AnyRun
    >>> rule = AnyRun("run", "L1 stays within 5 %", why="the paper states no h")
    >>> rule([False, True]), rule([False, False]), rule([])
    ('confirmed', 'not reproduced', 'not reproduced')
    >>> rule.passing(["h = 1 dr", "h = 2 dr"], [False, True])
    ['h = 2 dr']
    >>> print(rule.describe())           # doctest: +NORMALIZE_WHITESPACE
    confirmed if, for some run, L1 stays within 5 %, else not reproduced; any one run
    stands for the statement: the paper states no h
    """

    runs: str
    per_run: object
    why: str
    mutate: tuple = field(default=(), compare=False)
    made_up: tuple | None = field(default=None, compare=False)

    def describe(self):
        test = self.per_run if isinstance(self.per_run, str) else self.per_run.statement()
        return (f"confirmed if, for some {self.runs}, {test}, else not reproduced; any one run "
                f"stands for the statement: {self.why}")

    def __call__(self, holds):
        return criterion(any(bool(h) for h in holds))

    @staticmethod
    def passing(names, holds):
        """The names of the runs that meet the per-run rule."""
        return [n for n, h in zip(names, holds) if h]

    def evidence(self, names, holds):
        """The sentence naming the runs that meet the rule (or that none does)."""
        got = self.passing(names, holds)
        if got:
            return f"Runs that meet the rule: {', '.join(got)}."
        return "No run meets the rule."


@dataclass(frozen=True)
class RatioWithin(Rule):
    """A measured ratio (measured / printed law) against 1.

    ``confirmed`` if it is a measured ratio (finite, > 0) within ``rtol`` of 1;
    ``corrected`` if measured but further off (the measurement is then the correction);
    ``not reproduced`` if nothing was measured (None, NaN, infinite or non-positive).

    Examples
    --------
    >>> from ringtheory.claims.rules import RatioWithin
    >>> rule = RatioWithin("the mean ratio", 0.05)
    >>> rule(1.02), rule(1.3), rule(float("nan")), rule(None)
    ('confirmed', 'corrected', 'not reproduced', 'not reproduced')
    """

    quantity: str
    rtol: float
    correction: str = "the measurement is the correction"
    mutate: tuple = field(default=(), compare=False)
    made_up: tuple | None = field(default=None, compare=False)

    @staticmethod
    def measured(ratio):
        """True if ``ratio`` is a finite number above zero."""
        import math

        try:
            x = float(ratio)
        except (TypeError, ValueError):
            return False
        return math.isfinite(x) and x > 0.0

    def describe(self):
        return (f"{CONFIRMED} if {self.quantity} is measured (finite, > 0) and within "
                f"{self.rtol:g} of 1; {CORRECTED} if it is measured but "
                f"further off ({self.correction}); {NOT_REPRODUCED} if no ratio was measured "
                f"(no fit, NaN or infinite)")

    def __call__(self, ratio):
        fitted = self.measured(ratio)
        return measurement(fitted and abs(float(ratio) - 1.0) <= self.rtol, fitted)


@dataclass(frozen=True)
class AllOf(Rule):
    """Criterion: every named test holds.  ``tests`` is ``((name, words), ...)``; the rule
    reads a ``{name: bool}`` dict, a missing name counts as failing.

    Examples
    --------
    >>> from ringtheory.claims.rules import AllOf
    >>> rule = AllOf((("grows", "e_rms rises"), ("drag", "the drag is largest at apastron")))
    >>> rule({"grows": True, "drag": True}), rule({"grows": True})
    ('confirmed', 'not reproduced')
    >>> rule.describe()
    'confirmed if e_rms rises and the drag is largest at apastron, else not reproduced'
    """

    tests: tuple
    preamble: str = ""
    mutate: tuple = field(default=(), compare=False)
    made_up: tuple | None = field(default=None, compare=False)

    def describe(self):
        words = [w for _, w in self.tests]
        joined = ", ".join(words[:-1]) + (" and " if len(words) > 1 else "") + words[-1]
        return (f"confirmed if {self.preamble + ' ' if self.preamble else ''}{joined}, "
                "else not reproduced")

    def __call__(self, results):
        return criterion(all(bool(results.get(name)) for name, _ in self.tests))


def flag_fields(f):
    """``{"falsifiable", "mutation"}`` of a :meth:`Rule.falsification` result ``f``, the
    keyword arguments a claim passes to :class:`~ringtheory.claims.Claim`.

    Examples
    --------
    >>> from ringtheory.claims.rules import flag_fields
    >>> flag_fields({"falsifiable": False, "mutation": "cannot fail at this tolerance: ..."})
    {'falsifiable': False, 'mutation': 'cannot fail at this tolerance: ...'}
    """
    return {"falsifiable": f["falsifiable"], "mutation": f["mutation"]}


def cannot_fail_sentence(f):
    """The evidence's sentence on a falsification result ``f``: "" if the rule can fail,
    else that it cannot at this tolerance, with the mutations it survives.

    Examples
    --------
    >>> from ringtheory.claims.rules import cannot_fail_sentence
    >>> cannot_fail_sentence({"falsifiable": True, "mutation": "flips it: x 0.8"})
    ''
    >>> cannot_fail_sentence({"falsifiable": False, "mutation": "cannot fail at this "
    ...                       "tolerance: does not flip it: x 10"})[:47]
    ' This rule cannot fail at this tolerance (it is'
    """
    if f["falsifiable"] is not False:
        return ""
    return (" This rule cannot fail at this tolerance (it is not counted among the "
            "confirmations): " + f["mutation"].removeprefix("cannot fail at this tolerance: ")
            + ".")
