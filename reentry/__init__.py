"""The reentry application: what this project adds to the generic master (:mod:`orchestration`)
and its FMUs (:mod:`fmus`) to fly the paper's scenarios.

- :mod:`reentry.scenarios`: the scenarios from one source (``ssp/scenarios.toml`` and the
  contract's wiring and the paper's numbers, written once) and the SSP sources generated from
  them; :mod:`reentry.assembly`: the master's prepare hook (entry point ``orchestration.hooks``),
  building the FMUs and packing ``ssp/<name>.ssp``;
- :mod:`reentry.flight_results` and :mod:`reentry.flight_plots`: the flight metrics and the
  paper-style plots; :mod:`reentry.products`: the master's post-processing hook (entry point
  ``orchestration.postprocess``);
- :mod:`reentry.compare`: ``python -m reentry.compare``, one scenario flown by several laws;
  :mod:`reentry.paper`: ``python -m reentry.paper``, every case of the paper, its figures and
  its claims judged from the flights; both fly through :mod:`reentry.flights`;
- :mod:`reentry.harness`: the plain-Python closed loop configured from a run's parameters.
"""
