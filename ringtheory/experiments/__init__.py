"""The SPH campaigns behind the measured claims: runs, series, profiles, fits and cost.

An experiment builds its scenes, runs them through the run engine (checkpointed under
``config.out/runs``, resumable) and returns JSON-ready numbers; it gives no verdict.
The claims (:mod:`ringtheory.claims`) read these results and apply their rules, so a
measured claim reads an experiment's result and never runs one.  The layer sits between
the particles (:mod:`ringtheory.sph`, run through :mod:`ringtheory.engine`) and the
claims: an experiment imports the SPH, the run engine, the numerics,
:mod:`ringtheory.paper_setup` and :mod:`ringtheory.criteria` (the definitions of the
events it times), never the claims (``tests/test_architecture.py``).

Every experiment takes one configuration, :class:`ringtheory.experiments.config.LedgerConfig`
(the mode, the report directory, the run budget, the cache), and each module opens with
its equations, what it measures and how to run it alone.

Design notes: ``docs/design/experiments.rst``.
"""
