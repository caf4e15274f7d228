"""The project's co-simulation FMUs, built with pythonfmu (FMI 2.0) and pythonfmu3 (FMI 3.0)
(design.md section 4).

- ``HvVehicle`` (:mod:`fmus.hv_vehicle_slave`), ``HvActuator`` (:mod:`fmus.hv_actuator_slave`),
  ``HvReference`` (:mod:`fmus.hv_reference_slave`), ``HvController``
  (:mod:`fmus.hv_controller_slave`): thin FMI 2.0 slaves over hvfmu; ``HvActuatorFmi3``
  (:mod:`fmus.hv_actuator_fmi3_slave`): the actuator bank as an FMI 3.0 slave;
- their variables, one table per FMU (:mod:`fmus.vehicle_variables` ...), served at run time by
  :mod:`fmus.slave_io` under :mod:`fmus.component_io` (FMI 2.0) and
  :mod:`fmus.component_io_fmi3` (FMI 3.0);
- the build, ``python -m fmus.build [--force]`` (:mod:`fmus.build`), writing
  ``fmus/dist/<ModelIdentifier>.fmu``; the host-tool notes and variable lists: ``docs/fmus.md``.
"""
