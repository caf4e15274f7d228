"""The closed-loop harness: Gauss-Seidel timing, clean stops, metrics, and step tracking per law."""

import math

import numpy as np
import pytest

from hvfmu.actuators import ActuatorBank, ActuatorParams, FaultType
from hvfmu.aero.database import AeroDatabase
from hvfmu.closed_loop import FlightResult, fly
from hvfmu.control.controller import MEASUREMENT_NAMES, AttitudeController, ControllerParams
from hvfmu.dynamics.vehicle import STATE_NAMES, Vehicle, VehicleParams
from hvfmu.guidance.reference import ReferenceTrajectory

D = math.radians
DT = 0.005
CRUISE = VehicleParams(h0=40e3, V0=3000.0, alpha0=D(8), beta0=0.0, sigma0=0.0, p0=0, q0=0, r0=0)


@pytest.fixture(scope="module")
def database() -> AeroDatabase:
    return AeroDatabase.load()


def step_reference(t: float) -> tuple[float, ...]:
    """alpha_c 8 -> 10 deg and sigma_c 0 -> 20 deg at t = 1 s, beta_c = 0."""
    after = t >= 1.0
    return (D(10) if after else D(8), 0.0, D(20) if after else 0.0, 0, 0, 0, 0, 0, 0)


def components(database, law="INDI-TW", vehicle_params=CRUISE, **controller):
    return (
        Vehicle(vehicle_params, database),
        ActuatorBank(ActuatorParams()),
        AttitudeController(ControllerParams.paper(law, **controller), database),
    )


@pytest.mark.parametrize("law", ["NDI-TW", "INDI-TW", "INDI"])
def test_each_law_tracks_a_step_in_alpha_and_sigma_at_a_fixed_flight_condition(database, law):
    result = fly(*components(database, law), step_reference, duration=10.0)
    assert result.completed, result.message
    settled = result.time >= 7.0
    errors = np.abs(result.errors[settled])
    assert np.max(errors[:, 0]) < 0.1 * D(2)  # alpha within 10 % of its 2 deg step
    assert np.max(errors[:, 2]) < 0.1 * D(20)  # sigma within 10 % of its 20 deg step
    assert np.max(np.abs(result.errors[:, 1])) < D(1)  # beta held near zero throughout


class RecordingController:
    """A controller stand-in that records its inputs and commands a fixed small deflection."""

    def __init__(self):
        self.seen: list[tuple[np.ndarray, np.ndarray]] = []
        self.outputs = np.zeros(8)

    def step(self, measurements, reference):
        self.seen.append((np.array(measurements), np.array(reference)))
        return np.array([0.01, -0.005, 0.0, 0.002]) * math.sin(len(self.seen) * 0.1)


def test_components_step_in_gauss_seidel_order_with_the_documented_inputs(database):
    controller = RecordingController()
    vehicle, actuators = Vehicle(CRUISE, database), ActuatorBank(ActuatorParams())
    result = fly(vehicle, actuators, controller, step_reference, duration=1.5)
    alpha = MEASUREMENT_NAMES.index("alpha")
    for k, (measurements, reference) in enumerate(controller.seen):
        assert reference == pytest.approx(step_reference(result.time[k + 1]))  # already at t_k+1
        assert measurements[alpha] == result.state[k, 6]  # the vehicle at t_k
    # replaying the commands: the actuators hold row k+1's command over [t_k, t_k+1] ...
    replay = ActuatorBank(ActuatorParams())
    for k in range(len(result.time) - 1):
        replay.step(result.time[k], DT, result.fin_commands[k + 1])
        np.testing.assert_array_equal(replay.position, result.fin_positions[k + 1])
    # ... and the vehicle holds the actuators' effective deflections at t_k+1 over that step
    vehicle = Vehicle(CRUISE, database)
    for k in range(len(result.time) - 1):
        vehicle.step(result.time[k], DT, result.fin_effective[k + 1])
    np.testing.assert_array_equal(vehicle.state, result.state[-1])


def test_flight_stops_cleanly_when_the_vehicle_leaves_the_database(database):
    def pull_up(t):
        return (D(40), 0.0, 0.0, 0, 0, 0, 0, 0, 0)

    result = fly(*components(database, "NDI-TW"), pull_up, duration=20.0)
    assert not result.completed
    assert "alpha" in result.message and "range" in result.message
    assert result.time[-1] < 20.0
    assert np.degrees(result.state[-1, 6]) > np.degrees(database.alpha[-1])
    assert len(result.errors) == len(result.time) == len(result.residual_norm)


def test_flight_stops_cleanly_on_a_non_finite_command(database):
    def broken(t):
        return (math.nan if t > 0.5 else D(8), 0.0, 0.0, 0, 0, 0, 0, 0, 0)

    result = fly(*components(database), broken, duration=2.0)
    assert not result.completed and "not finite" in result.message
    assert result.time[-1] == pytest.approx(0.505)


def synthetic(errors: np.ndarray, commands: np.ndarray) -> FlightResult:
    n = len(errors)
    zeros = np.zeros((n, 4))
    return FlightResult(
        time=DT * np.arange(n), state=np.zeros((n, 12)), outputs=np.zeros((n, 19)),
        reference=np.zeros((n, 9)), errors=errors, fin_commands=commands, fin_positions=zeros,
        fin_effective=zeros, controller_errors=np.zeros((n, 3)), residual_norm=np.zeros(n),
        completed=True, message="",
    )  # fmt: skip


def test_metrics_have_their_closed_forms():
    n = 2001  # 10 s
    t = DT * np.arange(n)
    errors = np.column_stack([0.1 * np.sin(2 * np.pi * t), np.full(n, -0.02), np.zeros(n)])
    commands = np.outer((-1.0) ** np.arange(n), [0.01, 0.01, 0.0, 0.0])
    result = synthetic(errors, commands)
    np.testing.assert_allclose(result.rms_errors(), [0.1 / math.sqrt(2), 0.02, 0.0], rtol=1e-3)
    np.testing.assert_allclose(result.peak_errors(), [0.1, 0.02, 0.0], rtol=1e-6)
    # two fins flip by 0.02 rad every step: 2 * 0.02 / DT per second, over four fins
    assert result.chattering() == pytest.approx(2 * 0.02 / DT / 4)


# --- Case D's noise: the filter earns its place ---------------------------------------------------
# The paper's findings over the whole reentry are tested through the FMUs
# (tests/e2e/test_paper_findings.py); the co-simulation equals this harness
# (tests/e2e/test_fault_cosim_matches_harness.py).

NOISY_VEHICLE = {"d_bar": 0.1, "noise_enabled": True, "seed": 1}
NOISY_ACTUATOR = {"fault_fin": 1, "fault_time": 10.0, "fault_type": FaultType.LOSS_OF_EFFECTIVENESS,
                  "fault_eta": 0.5, "noise_enabled": True, "seed": 2}  # fmt: skip
NOISE_HORIZON = 30.0
"""[s]: the initial transient, the fault at 10 s and 20 s after it."""


@pytest.mark.slow
def test_noise_indi_tw_with_the_filter_still_tracks_and_moves_the_fins_far_less(database):
    """The filter's job is the fin activity: it cuts it by more than ten, and tracking stays
    within a degree RMS on every angle. (Its lag costs a little tracking on the lifting body:
    summed RMS over 10-30 s 0.83 deg against 0.71 deg without it, where the first vehicle
    tracked better with it.)"""
    reference = ReferenceTrajectory.load()

    def noisy(lpf_cutoff: float) -> FlightResult:
        return fly(Vehicle(VehicleParams(**NOISY_VEHICLE), database),
                   ActuatorBank(ActuatorParams(**NOISY_ACTUATOR)),
                   AttitudeController(ControllerParams.paper("INDI-TW", lpf_cutoff=lpf_cutoff),
                                      database),
                   reference.evaluate, NOISE_HORIZON)  # fmt: skip

    filtered, raw = noisy(10.0), noisy(0.0)
    assert filtered.completed, filtered.message
    assert filtered.chattering(10.0) < raw.chattering(10.0) / 10
    assert np.all(filtered.rms_errors(10.0) < D(1))


def test_nullspace_washout_bleeds_the_fins_moment_free_part_and_leaves_tracking_alone(database):
    """From the entry state on the packaged reference, INDI-TW's initial transient leaves about
    9 deg along the fins' null direction, which (46) keeps (measured 8.9 deg at 2 and at 20 s)
    and which only adds drag; lambda = 1/s bleeds it (measured 0.02 deg at 20 s) with the attitude
    tracking unchanged (RMS within 1e-3 deg) and the vehicle slowed less."""
    reference = ReferenceTrajectory.load()
    null = np.array([1.0, -1.0, -1.0, 1.0]) / 2  # both elevons against both rudders

    def flight(washout: float) -> FlightResult:
        result = fly(Vehicle(VehicleParams(), database), ActuatorBank(ActuatorParams()),
                     AttitudeController(ControllerParams.paper(
                         "INDI-TW", nullspace_washout=washout), database),
                     reference.evaluate, 20.0)
        assert result.completed, result.message
        return result

    paper, washed = flight(0.0), flight(1.0)
    at_2s = np.searchsorted(paper.time, 2.0)
    kept, bled = paper.fin_positions @ null, washed.fin_positions @ null
    assert abs(kept[at_2s]) > D(5) and abs(kept[-1]) > 0.9 * abs(kept[at_2s])  # (46) keeps it
    assert abs(bled[-1]) < 0.01 * abs(kept[-1])  # 1 s time constant, 20 s: measured 0.0025
    np.testing.assert_allclose(washed.rms_errors(), paper.rms_errors(), atol=D(1e-3))
    speed = STATE_NAMES.index("V")
    assert washed.state[-1, speed] > paper.state[-1, speed]  # less drag
