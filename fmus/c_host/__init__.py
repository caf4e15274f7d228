"""A non-Python FMI host: ``fmi2_host.c``, a small C99 program that loads one FMU's shared library
through the FMI 2.0 C API, and :mod:`fmus.c_host.launch`, which compiles it and runs it in the
environment a pythonfmu FMU needs there (``python -m fmus.c_host``; docs/interop_chost.md).
"""
