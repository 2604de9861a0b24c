"""The run engine lives in :mod:`ringtheory.engine`: import from there (a re-export, for now).

:func:`checkpointed_series` (same call signature as before) integrates a scene through a
list of times with a checkpoint after each, in the same run folders
(``<report>/runs/<key>/records.json`` and ``state.npz``), on the executor that
``config.executor`` carries (None: this process).
"""
from ringtheory.engine import checkpointed_series, ended, load_json, save_json, spent

__all__ = ["checkpointed_series", "ended", "load_json", "save_json", "spent"]
