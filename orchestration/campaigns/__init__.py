"""Monte Carlo campaigns of a scenario on Dask: dispersion files, the plan of runs drawn up
front, flights in worker processes through the same master as ``run.py``, the tables and the
report (``docs/campaigns.md``). Generic like the master: the application plugs in through the
entry-point group ``orchestration.campaign`` (:mod:`orchestration.campaigns.application`)."""
