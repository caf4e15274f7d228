"""The input and output Reals a slave shares with its FMU's binary (``fmus/signals.c``).

An FMU built with a C compiler on linux-x86_64 has, as its binary, a library that serves
``fmi2SetReal`` of inputs and ``fmi2GetReal`` of inputs and outputs from a buffer once the
instance has left Initialization Mode, without calling into Python, and calls the slave's
``do_step`` itself in ``fmi2DoStep``; pythonfmu's binary, beside it, does the rest. The slave
claims the buffer while it is constructed (:func:`claim`), handing over its ``do_step`` and log
queue, reads its inputs from the buffer in ``doStep`` and writes its outputs to it
(:mod:`fmus.runtime.slave_io`).

No buffer (the slave keeps every value itself, as with pythonfmu's binary alone): an FMU built
without a compiler or for another platform, a host that loaded the FMU's binary from elsewhere,
or the environment variable ``HVFMU_COMPILED`` set to ``0`` (the switch that also turns the
compiled functions off: the build without a compiler, for comparisons).
"""

from __future__ import annotations

import ctypes
import os
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

CLAIM = "hvfmu_signals_claim"
"""The binary's function that hands the buffer to the slave being constructed."""

PLATFORM = "linux64"
"""The FMU binaries folder the buffered binary is built for (linux-x86_64)."""


def binary_path(resources: str, model_identifier: str) -> Path:
    """The FMU's binary for this platform, beside its ``resources`` folder."""
    return Path(resources).parent / "binaries" / PLATFORM / f"{model_identifier}.so"


def claim(resources: str, model_identifier: str, inputs: range, outputs: range,
          step: Callable[[float, float], bool], log_queue: list) -> NDArray[np.float64] | None:
    """The buffer of the instance being constructed, inputs then outputs (value references
    ``inputs``, ``outputs``), or None (see the module docstring). Only during construction.

    ``step`` is what the binary calls in ``fmi2DoStep`` (the slave's ``do_step``) and
    ``log_queue`` pythonfmu's list of the slave's log messages (handed to the host after a step
    that logged); the caller keeps both alive as long as the slave lives."""
    if os.environ.get("HVFMU_COMPILED") == "0" or sys.platform != "linux":
        return None
    try:  # the binary the host loaded, never a second copy (RTLD_NOLOAD)
        library = ctypes.CDLL(str(binary_path(resources, model_identifier)),
                              mode=os.RTLD_NOLOAD | os.RTLD_NOW)
    except OSError:
        return None
    function = getattr(library, CLAIM, None)  # pythonfmu's own binary has none
    if function is None:
        return None
    function.restype = ctypes.POINTER(ctypes.c_double)
    function.argtypes = [ctypes.c_uint] * 4 + [ctypes.py_object] * 2
    pointer = function(inputs.start, inputs.stop, outputs.start, outputs.stop, step, log_queue)
    if not pointer:
        return None
    return np.ctypeslib.as_array(pointer, shape=(len(inputs) + len(outputs),))
