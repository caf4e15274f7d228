"""The reentry application's campaign hooks (entry-point group ``orchestration.campaign``).

What :mod:`orchestration.campaigns.application` reads: the noise seeds each run draws its own
of, the signals kept as histories for the envelope plots, the variants (``--laws``: a
registered control law with its paper gains, as ``reentry.compare`` flies it) and the GNC
report (:mod:`reentry.campaign.report`).
"""

from __future__ import annotations

from reentry.campaign.report import write_report
from reentry.flight_results import ANGLES, COMMAND_SOURCES
from reentry.flights import law_overrides

NOISE_SEEDS = ("vehicle.seed", "actuator.seed")
"""The sensor-noise and fin-measurement-noise seeds: each run gets its own."""

HISTORY = (
    "vehicle.alpha", "vehicle.beta", "vehicle.sigma",
    *(f"{source}.{angle}_c" for source in COMMAND_SOURCES for angle in ANGLES),
    "vehicle.qbar", "vehicle.load_factor", "vehicle.heat_flux", "vehicle.h", "vehicle.V",
    "vehicle.mach", "controller.residual_norm",
)  # fmt: skip
"""The signals of the envelope plots: attitude and commands (the errors; from the reference, or
the guidance in a guided scenario: a flight records those it has), the path-limited loads,
altitude, speed and Mach, the controller's residual."""


def variant(name: str) -> tuple[str, ...]:
    """``controller.law`` and the law's paper gains (ValueError for an unknown law)."""
    return law_overrides(name)


__all__ = ["HISTORY", "NOISE_SEEDS", "variant", "write_report"]
