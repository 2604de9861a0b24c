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

* :mod:`~ringtheory.experiments.config`: the configuration (re-exported as
  ``ringtheory.claims.LedgerConfig``);
* :mod:`~ringtheory.experiments.annulus`: the spreading annulus -- the one scene factory,
  the long runs, the Lagrangian profile, the nu fit, the departure scaling and the cost;
* :mod:`~ringtheory.experiments.annulus_setup`: the annulus's set-up variants and the
  torque / mechanism run;
* :mod:`~ringtheory.experiments.annulus_cut`: the inner-edge break-up against the kernel
  cut;
* :mod:`~ringtheory.experiments.annulus_reynolds`: the annulus across its Reynolds number
  (the scan, its laws, the two explanations, the convergence runs; the sweep's task);
* :mod:`~ringtheory.experiments.ring`: the single ring -- the growth measurement grid, the
  noisy-ring series and the Fig. 2 run;
* :mod:`~ringtheory.experiments.double_ring`: two rings closer and farther than 2h;
* :mod:`~ringtheory.experiments.viscosity`: nu measured by a periodic patch and a torque.

Nothing is imported at ``import ringtheory.experiments``; import the module you need.
"""
