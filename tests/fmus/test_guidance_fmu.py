"""HvGuidance through fmpy's simulate_fmu against the plain EntryGuidance."""

from __future__ import annotations

import numpy as np

from fmus.guidance.variables import COMPLETE
from fmus.reference.variables import OUTPUT_NAMES
from hvfmu.guidance.entry_guidance import INPUT_NAMES, EntryGuidance, GuidanceParams, GuidanceSchedule
from tests.fmus.fmi_support import DT, simulate

STEPS = 400
"""2 s."""


def navigation(final: float, steps: int = STEPS) -> dict[str, np.ndarray]:
    """Inputs at the communication points: a flight off the reference (200 m low, heading
    0.5 deg right) whose speed falls from 4000 m/s to ``final``."""
    k = np.arange(steps + 1)
    return {"h": 59.8e3 - 2.0 * k * DT, "V": np.linspace(4000.0, final, steps + 1),
            "gamma": -0.001 * k * DT, "psi": np.full(steps + 1, 0.0087), "load_factor":
            0.05 + 0.01 * k * DT}


def expected(inputs: dict[str, np.ndarray], params: GuidanceParams, database) -> np.ndarray:
    """The plain law driven as the FMU is: outputs after initialization, then after each step
    from t_k with the inputs at t_k."""
    guidance = EntryGuidance(params, GuidanceSchedule.load(None, database, params))
    rows = [[*guidance.commands(), float(guidance.complete)]]
    for k in range(STEPS):
        guidance.step(DT, [float(inputs[n][k]) for n in INPUT_NAMES])
        rows.append([*guidance.commands(), float(guidance.complete)])
    return np.array(rows)


def test_commands_and_completion_match_the_plain_law(fmu_dir, database):
    inputs = navigation(3990.0)
    params = GuidanceParams(final_speed=3992.0)
    run = simulate(fmu_dir("HvGuidance"), STEPS, inputs=inputs,
                   start_values={"final_speed": 3992.0})
    assert run.errors() == []
    outputs = run.outputs((*OUTPUT_NAMES, COMPLETE))
    plain = expected(inputs, params, database)
    # fmpy interpolates the input table at its own times, which perturbs an input by its last
    # bits (measured: outputs within 1.1e-16 rad); 1e-12 rad is far below any wrong wiring
    assert np.max(np.abs(outputs - plain)) < 1e-12
    assert np.array_equal(outputs[:, -1], plain[:, -1])
    complete = outputs[:, -1]
    assert complete[0] == 0.0 and complete[-1] == 1.0 and np.all(np.diff(complete) >= 0.0)


def test_the_load_factor_input_reaches_the_load_relief(fmu_dir, database):
    """The same flight with the sensed load factor above the relief's target: the FMU's alpha_c
    is the plain law's, and below the low-load flight's (the relief acted, so the input is
    wired)."""
    low = navigation(3990.0)
    high = dict(low, load_factor=np.full(STEPS + 1, 6.0))  # above (1 - margin) x 5 g
    params = GuidanceParams()
    run = simulate(fmu_dir("HvGuidance"), STEPS, inputs=high)
    assert run.errors() == []
    outputs = run.outputs((*OUTPUT_NAMES, COMPLETE))
    relieved, free = expected(high, params, database), expected(low, params, database)
    assert np.max(np.abs(outputs - relieved)) < 1e-12  # as above
    alpha = OUTPUT_NAMES.index("alpha_c")
    assert np.all(outputs[1:, alpha] < free[1:, alpha])


def test_a_missing_trajectory_is_rejected_with_its_name(fmu_dir, tmp_path):
    missing = tmp_path / "nowhere.csv"
    run = simulate(fmu_dir("HvGuidance"), 2, inputs=navigation(3999.0, 2),
                   start_values={"trajectory": str(missing)})
    assert any(f"rejected parameter trajectory = '{missing}': not a trajectory table: No such "
               "file or directory" in e for e in run.errors())
