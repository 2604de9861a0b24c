"""The claims ledger: every quantitative statement of the paper, checked.

One module per group of claims:

``theory``       equations (2), (5)-(8), (11)-(20) and the appendix, each resting on
                 named rows of the checks registry (:mod:`ringtheory.checks`);
``numbers``      printed numbers checked by arithmetic: the rotation period 5.4
                 and the instability time scale tau_nu (also checks rows);
``ring``         the single ring: measured linear growth rates, the noise-seeded
                 break-up (onset) and Fig. 2;
``double_ring``  two rings closer and farther than 2h;
``annulus``      the spreading annulus: Fig. 1, nu = alpha h c / 8, the inner-edge
                 break-up;
``annulus_cut``  the inner-edge break-up time against the kernel cut;
``reynolds``     the annulus across its Reynolds number (G M): Fig. 1 for some G M, and
                 the paper's question, genuine instability or artifact of the method.

Design notes: ``docs/design/claims.rst``.
"""
from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Sequence
from dataclasses import dataclass, field

from ringtheory._report import ERROR, OUTCOMES
from ringtheory.experiments.config import LedgerConfig

__all__ = [
    "CLAIM_MODULES",
    "Claim",
    "ClaimRegistry",
    "LedgerConfig",
    "LEDGER_FIELDS",
    "LEDGER_FLAGS",
    "LEDGER_VERDICTS",
    "REGISTRY",
    "claim_from_check",
    "failed_claim",
    "get_claim_function",
    "jsonable",
]

#: the text fields of one ledger entry, in order (every JSON entry holds these; an entry
#: whose claim has numbers behind it holds ``data`` as well)
LEDGER_FIELDS = ("id", "claim", "paper_value", "toolkit_value", "verdict", "evidence")

#: the falsifiability fields of every ledger entry: ``falsifiable`` (true: some stated
#: mutation of the evidence, or the evidence itself, gives another verdict; false: the
#: rule is confirmed and survives every mutation, "cannot fail at this tolerance"; null:
#: no mutation declared, or the claim could not be computed) and ``mutation`` (what
#: would flip it, in words)
LEDGER_FLAGS = ("falsifiable", "mutation")

#: ``confirmed``: the toolkit's computation agrees with the printed statement;
#: ``corrected``: it disagrees and ``toolkit_value`` is the corrected form;
#: ``not reproduced``: the toolkit's simulation/computation does not show what is
#: claimed (``evidence`` says why).  The same three words as the checks', and
#: ``error``: the claim's computation raised, so it has no verdict (:func:`failed_claim`;
#: counted apart, and ``ringtheory paper`` then exits non-zero).
LEDGER_VERDICTS = OUTCOMES


@dataclass(frozen=True)
class Claim:
    """One claim of the paper beside the toolkit's result.

    Compatible with :class:`ringtheory._report.Check` (``id``; ``claim`` ~
    ``title``; ``paper_value`` ~ ``printed``; ``toolkit_value`` ~ ``derived``;
    ``evidence`` ~ ``note``) with the three verdicts and ``error``.

    Attributes
    ----------
    id : str
        ``"eq15"``, ``"period_5.4"``, ...
    claim : str
        The statement, in words.
    paper_value : str
        What the paper prints.
    toolkit_value : str
        What the toolkit computed, in this run.
    verdict : str
        One of :data:`LEDGER_VERDICTS`.
    evidence : str
        How the toolkit value was obtained and why the verdict follows.
    data : dict
        Numbers behind the evidence (JSON-serialisable); part of the ledger entry when
        not empty (:meth:`ledger_entry`).
    falsifiable : bool or None
        True if some stated mutation of the evidence would change the verdict (or the
        verdict is not confirmed), False if the rule survives every one ("cannot fail at
        this tolerance": not counted among the confirmations), None if none is declared.
    mutation : str
        What would flip the verdict, in words.
    figures : tuple of str
        PNG file names (relative to the report directory).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig, get_claim_function
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> claim = get_claim_function("eq7")(config)
    >>> claim.id, claim.verdict
    ('eq7', 'confirmed')
    >>> list(claim.ledger_entry())[:6]
    ['id', 'claim', 'paper_value', 'toolkit_value', 'verdict', 'evidence']
    """

    id: str
    claim: str
    paper_value: str
    toolkit_value: str
    verdict: str
    evidence: str
    data: dict = field(default_factory=dict, compare=False)
    figures: tuple = field(default=(), compare=False)
    falsifiable: bool | None = field(default=None, compare=False)
    mutation: str = field(default="", compare=False)

    def __post_init__(self):
        if self.verdict not in LEDGER_VERDICTS:
            raise ValueError(f"verdict must be one of {LEDGER_VERDICTS}, got {self.verdict!r}")
        if self.falsifiable not in (True, False, None):
            raise ValueError(f"falsifiable must be True, False or None, got {self.falsifiable!r}")

    @property
    def cannot_fail(self):
        """True for a confirmation by a rule that survives every stated mutation."""
        return self.verdict == LEDGER_VERDICTS[0] and self.falsifiable is False

    # Check-compatible aliases
    @property
    def title(self):
        return self.claim

    @property
    def printed(self):
        return self.paper_value

    @property
    def derived(self):
        return self.toolkit_value

    @property
    def note(self):
        return self.evidence

    def ledger_entry(self):
        """The JSON report's entry: the six text fields, ``falsifiable`` and ``mutation``,
        and ``data`` when it is not empty.

        ``data`` goes through :func:`jsonable` (NaN and infinities become null), so the
        entry is strict JSON.
        """
        entry = {name: getattr(self, name) for name in LEDGER_FIELDS + LEDGER_FLAGS}
        if self.data:
            entry["data"] = jsonable(self.data)
        return entry

    def as_dict(self):
        """Every field, for the resumable per-claim result file."""
        out = dataclasses.asdict(self)
        out["figures"] = list(self.figures)
        return out

    @classmethod
    def from_dict(cls, d):
        d = dict(d)
        d["figures"] = tuple(d.get("figures", ()))
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})


def jsonable(obj):
    """``obj`` with JSON types only: dicts with string keys, lists, str, int, float, bool, None.

    NumPy scalars and arrays become Python numbers and lists, tuples become lists,
    integer dict keys become strings (as ``json.dumps`` writes them), NaN and infinities
    become None (strict JSON has no NaN); any other value (a SymPy expression, say)
    becomes its ``str``, as the result files always stored it.

    Raises
    ------
    ValueError
        For a dict key that is neither a str nor an int.

    Examples
    --------
    >>> import numpy as np
    >>> from ringtheory.claims import jsonable
    >>> jsonable({"rate": np.float64(1.5), "k": np.arange(3), 1: (float("nan"), 2)})
    {'rate': 1.5, 'k': [0, 1, 2], '1': [None, 2]}
    """
    import math

    import numpy as np

    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (list, tuple)):
        return [jsonable(x) for x in obj]
    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():
            if isinstance(k, (int, np.integer)) and not isinstance(k, bool):
                k = str(int(k))
            elif not isinstance(k, str):
                raise ValueError(f"data keys must be str or int, got {k!r} "
                                 f"({type(k).__name__})")
            out[k] = jsonable(v)
        return out
    return str(obj)


def failed_claim(claim_id, evidence):
    """The ledger entry of a claim whose computation could not finish (``evidence`` says why).

    Its verdict is ``error``: a crash says nothing about the paper, so it is never
    recorded as one of the three findings.

    Examples
    --------
    >>> from ringtheory.claims import failed_claim
    >>> claim = failed_claim("fig1", "the run was killed")
    >>> claim.verdict, claim.evidence
    ('error', 'the run was killed')
    """
    return Claim(id=claim_id, claim=f"(claim {claim_id})", paper_value="", toolkit_value="",
                 verdict=ERROR, evidence=evidence, falsifiable=None,
                 mutation="not assessed: the claim could not be computed")


def claim_from_check(check, *, id=None, claim=None, extra_evidence=""):
    """Turn an evaluated check (:class:`ringtheory._report.Check`) into a ledger :class:`Claim`.

    The verdict carries over unchanged: a check's rule already speaks the
    ledger's vocabulary (:data:`LEDGER_VERDICTS`), so a failed criterion stays
    ``not reproduced`` and only a comparison can be ``corrected``.

    Examples
    --------
    >>> from ringtheory import checks
    >>> from ringtheory.claims import claim_from_check
    >>> claim = claim_from_check(checks.result("period_5.4"), claim="the rotation period at 0.9")
    >>> claim.id, claim.claim, claim.verdict in ("confirmed", "corrected")
    ('period_5.4', 'the rotation period at 0.9', True)
    """
    evidence = check.note or ""
    if extra_evidence:
        evidence = (evidence + " " + extra_evidence).strip()
    return Claim(
        id=id or check.id,
        claim=claim or check.title,
        paper_value=str(check.printed),
        toolkit_value=str(check.derived),
        verdict=check.verdict,
        evidence=evidence.strip(),
        data=dict(getattr(check, "data", {}) or {}),
        falsifiable=getattr(check, "falsifiable", None),
        mutation=getattr(check, "mutation", ""),
    )


#: the claims modules under ringtheory.claims, in the paper's order; each lists its own
#: claims, in order, as ``CLAIMS = ((claim_id, claim_fn), ...)`` beside their functions, so
#: that adding a claim to a module is one edit there (a new module adds its name here)
CLAIM_MODULES = ("theory", "numbers", "ring", "double_ring", "annulus", "reynolds",
                 "annulus_cut", "annulus_setup")


def _module_claims(module):
    """``CLAIMS`` of ``ringtheory.claims.<module>`` (imports it)."""
    return importlib.import_module(f"ringtheory.claims.{module}").CLAIMS


class ClaimRegistry(Sequence):
    """Every claim as ``(claim id, module under ringtheory.claims, function name)``, in the
    paper's order: the ``CLAIMS`` rows of the :data:`CLAIM_MODULES`, collected on first use.

    Importing :mod:`ringtheory.claims` imports no claims module; reading the registry
    imports them all (the ledger runs them all anyway), while :func:`get_claim_function`
    imports only the modules up to the one that holds the claim.

    Examples
    --------
    >>> from ringtheory.claims import REGISTRY
    >>> REGISTRY[0], len(REGISTRY) > 30
    (('greens_function_solution', 'theory', 'claim_greens_function_solution'), True)
    >>> [cid for cid, module, _ in REGISTRY if module == "annulus"]
    ['fig1', 'nu_alpha_h_c_over_8', 'inner_edge_onset']
    """

    def __init__(self, modules):
        self._modules = tuple(modules)
        self._rows = None

    def _all(self):
        if self._rows is None:
            rows = [(cid, module, fn.__name__) for module in self._modules
                    for cid, fn in _module_claims(module)]
            ids = [r[0] for r in rows]
            repeated = sorted({c for c in ids if ids.count(c) > 1})
            if repeated:
                raise ValueError(f"claim ids must be unique, repeated: {repeated}")
            self._rows = tuple(rows)
        return self._rows

    def __getitem__(self, index):
        return self._all()[index]

    def __len__(self):
        return len(self._all())

    def __repr__(self):
        return f"ClaimRegistry({list(self._modules)})"

    def function(self, claim_id):
        """The function of claim ``claim_id``, importing the modules in order up to its own
        (read as the module's attribute of the row's function name, so that replacing
        the module's function, as the tests do, replaces the claim)."""
        for module in self._modules:
            for cid, fn in _module_claims(module):
                if cid == claim_id:
                    mod = importlib.import_module(f"ringtheory.claims.{module}")
                    return getattr(mod, fn.__name__, fn)
        raise ValueError(f"claim_id must be one of {[c for c, _, _ in self]}, "
                         f"got {claim_id!r}")


#: (claim id, module under ringtheory.claims, function name), in the paper's order
REGISTRY = ClaimRegistry(CLAIM_MODULES)


def get_claim_function(claim_id):
    """The function ``config -> Claim`` computing claim ``claim_id`` (imports its module).

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.claims import LedgerConfig, get_claim_function
    >>> claim_fn = get_claim_function("eq7")
    >>> claim_fn(LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)).verdict
    'confirmed'
    """
    return REGISTRY.function(claim_id)
