"""Running an SSP archive, unchanged, under an independent co-simulation engine.

One module per engine, each a command line writing ``results.csv`` in the master's format and
``summary.json`` (engine, version, wall time, steps):

- :mod:`orchestration.engines.libcosim_run`: the Open Simulation Platform's libcosim through
  ``libcosimpy``: ``python -m orchestration.engines.libcosim_run SCENARIO.ssp --out DIR``;
- :mod:`orchestration.engines.ecos_run`: Ecos through ``ecospy``:
  ``python -m orchestration.engines.ecos_run SCENARIO.ssp --out DIR``;
- :mod:`orchestration.engines.oms_run`: OpenModelica's OMSimulator through its Python API:
  ``python -m orchestration.engines.oms_run SCENARIO.ssp --out DIR`` (``OMSIMULATOR_HOME``).

:mod:`orchestration.engines.engine_cli` holds what they share: the command line, the output
list read from the archive's FMUs, the result files and the ``os._exit`` ending. Nothing here
knows what the FMUs simulate.
"""
