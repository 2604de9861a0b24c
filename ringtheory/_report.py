"""Records that compare a derived result with what the paper prints.

A :class:`Check` is what one row of :mod:`ringtheory.checks` produces: its
verdict comes from the row's rule (:mod:`ringtheory.checks.rules`), never from
the caller.  ``ringtheory derive`` prints them and the claims ledger
(``ringtheory paper``) reuses them.
"""
from __future__ import annotations

import textwrap
from dataclasses import asdict, dataclass, field

__all__ = ["Check", "ERROR", "OUTCOMES", "VERDICTS", "format_checks"]

#: ``confirmed``: the derivation or measurement agrees with the printed form;
#: ``corrected``: it disagrees and ``derived`` holds the corrected form;
#: ``not reproduced``: a stated criterion that the toolkit's computation fails.
#: The order is from most to least favourable.
VERDICTS = ("confirmed", "corrected", "not reproduced")
#: ``error``: the computation raised, so no verdict was reached (the record says why);
#: not a finding about the paper, and never counted as one of :data:`VERDICTS`.
ERROR = "error"
#: what a record may hold: a verdict, or :data:`ERROR`
OUTCOMES = VERDICTS + (ERROR,)


@dataclass(frozen=True)
class Check:
    """One printed equation or number, set beside the toolkit's result.

    Attributes
    ----------
    id : str
        ``"eq15"``, ``"A4"``, ``"tau_nu"``, ...
    title : str
        A few words naming the result.
    printed : str
        The paper's printed form (plain text or SymPy ``str``).
    derived : str
        The toolkit's form / value, obtained by computation in this run.
    verdict : str
        One of :data:`VERDICTS`, or :data:`ERROR` when the row's computation raised.
    note : str
        Why: the evidence, the size of a dropped term, the corrected factor.
    falsifiable : bool or None
        Whether some stated mutation of the evidence would change the verdict
        (:func:`ringtheory.checks.rules.falsification`); None: none declared.
    mutation : str
        What would flip it, in words.
    """

    id: str
    title: str
    printed: str
    derived: str
    verdict: str
    note: str = ""
    data: dict = field(default_factory=dict, compare=False)
    falsifiable: bool | None = field(default=None, compare=False)
    mutation: str = field(default="", compare=False)

    def __post_init__(self):
        if self.verdict not in OUTCOMES:
            raise ValueError(f"verdict must be one of {OUTCOMES}, got {self.verdict!r}")

    def as_dict(self):
        return asdict(self)


def format_checks(checks, width=100):
    """Plain-text block: one entry per check, printed beside derived, verdict."""
    lines = []
    for c in checks:
        lines.append(f"[{c.id}] {c.title}")
        lines.append(f"    printed : {c.printed}")
        lines.append(f"    derived : {c.derived}")
        lines.append(f"    verdict : {c.verdict.upper()}")
        if c.note:
            lines.extend(
                textwrap.wrap(c.note, width=width, initial_indent="    why     : ",
                              subsequent_indent="              ")
            )
        lines.append("")
    return "\n".join(lines)
