"""HvGuidance's FMI cross-check experiment: the navigation of a recorded faulty flight (files
beside this module, written by ``python -m fmus.cross_check``).

The window is the recorded flight's first 3 s, as for HvVehicle and HvController: a guided
scenario starts so, the guidance engaged from the reference's start, and there the four
navigation inputs h, V, gamma and psi each move the commands (through the speed index and the
LQR correction). The load factor moves none: the load relief needs a predicted load factor near
its 4.8 g (the 5 g limit less the 4 % margin) and the flight has 0.06-0.07 g. A later window
does not help: the FMU starts from the reference's first commands whatever StartTime, so at
the flight's load peak (4.7 g at 159 s) a fresh guidance has its alpha command under the relief
and its sigma target beyond the 60 deg bank limit (the reference rides it; clamped there), the
command slewing toward it at the rate limit from -13.4 deg; h, gamma and psi then move no
output (measured over 157-160 s and 150-160 s: a change of each input by 1e-6 of its value
moves no output there; in the first 3 s it moves them by 2e-8 (gamma) to 2e-3 (V) of a unit,
the load factor by 0). A late window thus trades h, gamma and psi for the load factor; this
one, where every guided flight starts, exercises four inputs. The shaping's rate and
acceleration limits are tested on the plain filter (tests/hvfmu/guidance/test_command_shaping.py);
the relief only in the plain law's point-mass flights through the load peak
(test_entry_guidance.py: load factor within 3 % of its limit), in no FMU test.
"""

from __future__ import annotations

from fmus.cross_check_experiments import (
    FAULT_TIME,
    FLIGHT_STEPS,
    Experiment,
    Inputs,
    Outputs,
    Recording,
    communication_points,
    drive,
    input_names,
    output_names,
)
from fmus.guidance.variables import TABLE as GUIDANCE_TABLE
from hvfmu.aero.database import AeroDatabase
from hvfmu.guidance.entry_guidance import EntryGuidance, GuidanceParams, GuidanceSchedule

_GUIDANCE_STORY = f"""\
Navigation `h`, `V`, `gamma`, `psi`, `load_factor`, 3 s, recorded from a plain-Python
closed-loop flight (hvfmu.closed_loop, INDI-TW, the packaged reference trajectory played
against time from its start: 60 km, 4000 m/s) with the left elevon at 50 % effectiveness from
{FAULT_TIME:g} s. The row at t_k holds the vehicle's outputs at t_k (the guidance comes first in
a guided scenario's Gauss-Seidel order: guidance, controller, actuator, vehicle). Exercised:
the start on the reference's first commands (alpha 5 deg, sigma -13.4 deg), the speed index
(4000 to 3998.75 m/s) and its interpolation of the reference and the gains designed at
initialization, the LQR correction from the altitude, flight-path angle and heading deviations
(up to 0.49 deg in alpha, 0.87 deg in sigma), the alpha target clamped to its 5 deg bound (13
steps, 0.185 to 0.245 s), the command shaping with the reference's rates and accelerations as
feed-forward (sigma_c from -13.4 to +13.9 deg at up to 9.4 deg/s). Not exercised: the load
relief (the load factor is 0.06-0.07 g against the relief's 4.8 g, so `load_factor` moves no
output), the shaping's rate and acceleration limits (sigma 10 deg/s and 5 deg/s^2, alpha
5 deg/s and 2 deg/s^2: not reached), the mission's end (V_f = 2300 m/s). Constant outputs:
`beta_c`, `beta_dot_c`, `beta_ddot_c` (0, bank-to-turn) and `mission_complete` (0).
Parameters: the start values (the packaged reference, the default weights)."""


def guidance(database: AeroDatabase, recording: Recording) -> Experiment:
    """HvGuidance's experiment: the recorded navigation on a fresh EntryGuidance (its gains
    designed on ``database``, as the FMU's at initialization)."""
    times = communication_points(0.0, FLIGHT_STEPS)
    names = input_names(GUIDANCE_TABLE)

    def respond(inputs: Inputs) -> Outputs:
        params = GuidanceParams()
        model = EntryGuidance(params, GuidanceSchedule.load(None, database, params))

        def outputs() -> list[float]:  # the slave's _outputs
            return [*model.commands(), float(model.complete)]

        def advance(_t: float, dt: float, values: list[float]) -> list[float]:
            model.step(dt, values)
            return outputs()

        return drive(times, inputs, names, outputs(), advance)

    inputs = {name: recording.guidance[name] for name in names}
    return Experiment("HvGuidance", 0.0, FLIGHT_STEPS, inputs, output_names(GUIDANCE_TABLE),
                      _GUIDANCE_STORY, respond)
