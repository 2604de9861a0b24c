"""How much work an experiment (and a ledger claim) may do, and where it writes.

:class:`LedgerConfig` is the one configuration of every SPH campaign in
:mod:`ringtheory.experiments` and of every claim in :mod:`ringtheory.claims`
(re-exported there as ``ringtheory.claims.LedgerConfig``): the mode (quick, ``full``,
``tiny``), the report directory (runs checkpointed under ``out/runs``), the run budget,
the progress stream, the switch of the annulus's ``"claims"`` stop rule
(``claims_stop``) and the in-process cache that claims reading the same runs share.
It lives below the claims so that an experiment can be run alone, without the ledger.

Run alone: ``LedgerConfig(tiny=True, out="some_dir", progress=False)`` and pass it to
any experiment function (e.g. :func:`ringtheory.experiments.annulus.annulus_series`).
"""
from __future__ import annotations

import os
import pathlib
import sys
from dataclasses import dataclass, field

__all__ = ["CLAIMS_STOP_ENV", "LedgerConfig", "claims_stop_from_environment"]

#: environment variable that gives :attr:`LedgerConfig.claims_stop` its default: ``"0"``
#: turns the ``"claims"`` stop rule of the long annulus runs off (the old rules, None and
#: ``"broken"``, and their run folders); any other value, or none, leaves it on.  Read
#: once, when a configuration is made (``ringtheory paper`` makes one per call)
CLAIMS_STOP_ENV = "RINGTHEORY_CLAIMS_STOP"


def claims_stop_from_environment():
    """The default of :attr:`LedgerConfig.claims_stop`: False when :data:`CLAIMS_STOP_ENV`
    is ``"0"`` (spaces ignored), True otherwise (unset included).

    Examples
    --------
    >>> import os
    >>> from ringtheory.experiments.config import CLAIMS_STOP_ENV, claims_stop_from_environment
    >>> claims_stop_from_environment() == (os.environ.get(CLAIMS_STOP_ENV, "1").strip() != "0")
    True
    """
    return os.environ.get(CLAIMS_STOP_ENV, "1").strip() != "0"


@dataclass
class LedgerConfig:
    """How much work each claim may do, and where it writes.

    Attributes
    ----------
    full : bool
        ``False`` (quick default): reduced resolution / duration, stated in
        each claim's evidence.  ``True``: the paper's resolution.
    out : pathlib.Path
        Report directory (PNGs are written here; SPH runs cached in ``out/runs``).
    progress : bool
        Progress on ``stream`` (stderr by default): the one progress line, the notes that
        matter (a run paused by its budget, ended by its step) and the closing line.
    verbose : bool
        Also a line per claim and per run checkpoint (:meth:`detail`), and every
        progress line the ledger asks for, unthrottled (``--verbose``).
    tiny : bool
        A framework-test configuration: the smallest runs that exercise every
        code path (verdicts from it are not meant to be read).
    run_budget_s : float, optional
        Cap, in seconds of integration wall time (cumulative over resumed sessions), on
        each long annulus run of ``fig1`` and ``inner_edge_onset``.  A run past it
        pauses at a checkpoint and the claims read it as far as it went: the
        run's entry says ``"paused": true``, the claim lists it in
        ``data["incomplete_runs"]`` and says whether the rest of the run could change
        its verdict (``data["undecided_runs"]``), and the claim is recomputed on the
        next call, which resumes the run if the budget allows.  Default: no cap.
    claims_stop : bool
        The long annulus runs of ``fig1`` and ``inner_edge_onset``
        (:func:`ringtheory.experiments.annulus.annulus_settings`) stop by the ``"claims"``
        rule, once every reader of the run is decided (True), or by the old rules, to the
        end or until every ring has broken up (False).  The verdicts and the numbers the
        rules read are the same either way (``tests/test_stop_rule.py``); the runs' folders
        differ.  Default: :func:`claims_stop_from_environment` at construction
        (``RINGTHEORY_CLAIMS_STOP=0`` gives False), so ``ringtheory paper`` keeps the
        environment variable as its switch.
    cache : dict
        In-process results that several claims share (the annulus analysis);
        :meth:`clear_cache` empties it.
    executor : object, optional
        Where the SPH runs go (:func:`ringtheory.engine.checkpointed_series` reads it): a
        :class:`ringtheory.engine.SerialExecutor`, or on a dask worker a
        :class:`ringtheory.engine.WorkerExecutor` (each run a cluster task of its own).
        None: in this process.  ``ringtheory paper`` sets it for the length of a ledger.

    Examples
    --------
    >>> import tempfile
    >>> from ringtheory.experiments.config import LedgerConfig
    >>> config = LedgerConfig(tiny=True, out=tempfile.mkdtemp(), progress=False)
    >>> config.tiny, config.full, config.out.is_dir()
    (True, False, True)
    >>> LedgerConfig(tiny=True, claims_stop=False).claims_stop     # whatever the environment
    False
    """

    full: bool = False
    out: pathlib.Path = pathlib.Path("paper_report")
    progress: bool = True
    tiny: bool = False
    stream: object = None
    verbose: bool = False
    run_budget_s: float | None = None
    claims_stop: bool = field(default_factory=claims_stop_from_environment)
    cache: dict = field(default_factory=dict, repr=False, compare=False)
    executor: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        self.out = pathlib.Path(self.out)
        if self.run_budget_s is not None:
            from ringtheory._validation import positive_scalar

            self.run_budget_s = positive_scalar(self.run_budget_s, "run_budget_s")
        if not isinstance(self.claims_stop, bool):   # a "0" or 0 would read as a switch
            raise ValueError(f"claims_stop must be True or False, got {self.claims_stop!r}")

    def clear_cache(self):
        """Forget the in-process analysis shared between claims (the runs on disk stay)."""
        self.cache.clear()

    @property
    def mode(self):
        return "tiny" if self.tiny else ("full" if self.full else "quick")

    def log(self, msg):
        """Print ``msg`` to ``stream`` (stderr) unless ``progress`` is off."""
        if self.progress:
            from ringtheory._progress import emit

            emit(msg, self.stream or sys.stderr)

    def detail(self, msg):
        """Print ``msg`` only with ``verbose`` (and ``progress``): a checkpoint's line."""
        if self.verbose:
            self.log(msg)

    def warn(self, msg):
        """Print ``msg`` to ``stream`` (stderr) even with ``progress`` off: a damaged
        checkpoint, for one, is named whatever the progress setting."""
        from ringtheory._progress import emit

        emit(msg, self.stream or sys.stderr)

    @property
    def run_dir(self):
        path = self.out / "runs"
        path.mkdir(parents=True, exist_ok=True)
        return path
