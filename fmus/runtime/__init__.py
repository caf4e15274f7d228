"""The FMI runtime every FMU carries: variable tables (:mod:`fmus.runtime.variables`, units in
:mod:`fmus.runtime.units`), the never-raising value store and guarded calls
(:mod:`fmus.runtime.slave_io`) with their FMI 2.0 and FMI 3.0 bindings
(:mod:`fmus.runtime.component_io`, :mod:`fmus.runtime.component_io_fmi3`), the delegation base of
the slaves (:mod:`fmus.runtime.slave`), the signal buffer shared with the FMU's binary
(:mod:`fmus.runtime.signals`), the resource file names (:mod:`fmus.runtime.resources`) and
the aerodynamic database loader (:mod:`fmus.runtime.aero`)."""
