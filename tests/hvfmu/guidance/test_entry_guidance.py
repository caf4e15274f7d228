"""The entry guidance law: on the reference it plays the reference, from offset initial states it
converges (point mass, then the full plain-Python harness), it holds the limits, it ends at V_f."""

from __future__ import annotations

import math
from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from hvfmu.actuators import ActuatorBank, ActuatorParams
from hvfmu.aero.database import AeroDatabase
from hvfmu.closed_loop import fly
from hvfmu.control.controller import AttitudeController, ControllerParams
from hvfmu.dynamics.vehicle import Vehicle, VehicleParams
from hvfmu.guidance.entry_guidance import EntryGuidance, GuidanceParams, GuidanceSchedule
from hvfmu.guidance.problem import STATE_NAMES, ReentryProblem, build_model, trim_elevator
from hvfmu.guidance.reference import ReferenceTrajectory, read_table
from hvfmu.parameters import ParameterError

D = math.radians
DT = 0.1
"""The point-mass flights' step [s] (the guidance is exact at any step; RK4 at 0.1 s errs by
less than a metre over the flight)."""


@pytest.fixture(scope="module")
def database() -> AeroDatabase:
    return AeroDatabase.load()


@pytest.fixture(scope="module")
def schedule(database) -> GuidanceSchedule:
    return GuidanceSchedule.load(None, database, GuidanceParams())


@pytest.fixture(scope="module")
def point_mass(database) -> ca.Function:
    """(x6 = h, lon, lat, V, gamma, psi; alpha, sigma) -> (rates (6), load factor): the
    optimizer's trimmed model, the attitude commands flown exactly."""
    model = build_model(ReentryProblem(), database)
    trim = trim_elevator(model)
    x, u = ca.MX.sym("x", 6), ca.MX.sym("u", 2)
    full = ca.vertcat(x, u, 0.0, 0.0)
    delta_e = trim(0.0, full)
    controls = ca.vertcat(0.0, 0.0, delta_e, model.force_coefficients(full, delta_e))
    return ca.Function("point_mass", [x, u], [model.dynamics(full, controls)[:6],
                                              model.outputs(full, controls)[3]])


def fly_point_mass(point_mass, commands, x0, t_end=300.0):
    """RK4 with the attitude held over each step; ``commands(t, x, n) -> (alpha, sigma)`` or
    None to stop. Returns the state and load-factor history."""
    x, t, states, loads = np.array(x0, dtype=float), 0.0, [], []
    while t < t_end:
        n = float(point_mass(x, [0.1, 0.0])[1]) if not loads else loads[-1]
        u = commands(t, x, n)
        if u is None:
            break
        k1 = np.asarray(point_mass(x, u)[0]).ravel()
        k2 = np.asarray(point_mass(x + DT / 2 * k1, u)[0]).ravel()
        k3 = np.asarray(point_mass(x + DT / 2 * k2, u)[0]).ravel()
        k4 = np.asarray(point_mass(x + DT * k3, u)[0]).ravel()
        x, t = x + DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + DT
        states.append(x.copy())
        loads.append(float(point_mass(x, u)[1]))
    return np.array(states), np.array(loads)


def terminal_errors(states: np.ndarray, final_speed: float = 2300.0) -> np.ndarray:
    """(dh [m], dgamma [deg], dpsi [deg]) where V first falls to final_speed."""
    reference = read_table(None, ())
    k = int(np.flatnonzero(states[:, 3] <= final_speed)[0])
    w = (states[k - 1, 3] - final_speed) / (states[k - 1, 3] - states[k, 3])
    at = states[k - 1] + w * (states[k] - states[k - 1])
    return np.array([at[0] - reference["h"][-1], math.degrees(at[4] - reference["gamma"][-1]),
                     math.degrees(at[5] - reference["psi"][-1])])


def guided(schedule, params=None):
    guidance = EntryGuidance(params or GuidanceParams(), schedule)

    def commands(_t, x, n):
        if guidance.complete:
            return None
        out = guidance.step(DT, [x[0], x[3], x[4], x[5], n])
        return [out[0], out[2]]

    return commands, guidance


def table_i(offsets: dict[str, float] | None = None) -> list[float]:
    p = ReentryProblem()
    state = {"h": p.h0, "lon": p.lon0, "lat": p.lat0, "V": p.V0, "gamma": p.gamma0, "psi": p.psi0}
    state.update(offsets or {})
    return [state[n] for n in STATE_NAMES[:6]]


def test_on_the_reference_the_first_commands_are_the_references(schedule):
    guidance = EntryGuidance(GuidanceParams(), schedule)
    reference = ReferenceTrajectory.load()
    assert guidance.commands()[0] == pytest.approx(reference.evaluate(0.0)[0], abs=1e-12)
    assert guidance.commands()[2] == pytest.approx(reference.evaluate(0.0)[2], abs=1e-12)
    assert guidance.commands()[5] == pytest.approx(reference.evaluate(0.0)[5], abs=1e-12)


@pytest.mark.parametrize("offsets", [
    {"h": 60e3 + 1000.0, "gamma": D(-0.3)},
    {"h": 60e3 - 1000.0, "psi": D(1.5)},
    {"V": 3990.0, "gamma": D(0.2), "psi": D(-1.0)},
], ids=["high-steep", "low-off-heading", "slow-shallow"])
def test_point_mass_converges_from_offset_initial_states(point_mass, schedule, offsets):
    """The law on its own model, attitude flown exactly: from offsets the guided flight ends at
    V_f within the issue's goals, and better than the reference's commands played by time. (A
    speed offset is an altitude offset on the speed-indexed reference: 10 m/s less at 60 km is
    the reference at 58.7 km, 1.3 km below.)"""
    commands, guidance = guided(schedule)
    states, loads = fly_point_mass(point_mass, commands, table_i(offsets))
    assert guidance.complete
    errors = terminal_errors(states)
    assert abs(errors[0]) <= 500.0 and abs(errors[1]) <= 0.3 and abs(errors[2]) <= 0.5, errors
    assert np.max(loads) <= 5.0 * 1.03
    reference = ReferenceTrajectory.load()
    open_loop, _ = fly_point_mass(point_mass, lambda t, _x, _n: [reference.evaluate(t)[0],
                                                                 reference.evaluate(t)[2]]
                                  if t < reference.duration + 30 else None, table_i(offsets))
    scale = np.array([500.0, 0.3, 0.5])
    assert np.max(np.abs(errors) / scale) < np.max(np.abs(terminal_errors(open_loop)) / scale)


def test_commands_respect_the_problems_limits(point_mass, schedule):
    commands, guidance = guided(schedule)
    seen = []

    def recording(t, x, n):
        u = commands(t, x, n)
        seen.append(guidance.commands())
        return u

    fly_point_mass(point_mass, recording, table_i({"h": 60e3 - 1500.0, "psi": D(3.0)}))
    seen = np.array(seen)
    p = ReentryProblem()
    assert p.alpha_min <= seen[:, 0].min() and seen[:, 0].max() <= p.alpha_max
    assert np.max(np.abs(seen[:, 2])) <= p.sigma_max
    assert np.max(np.abs(seen[:, 3])) <= p.alpha_rate_max * (1 + 1e-12)
    assert np.max(np.abs(seen[:, 5])) <= p.sigma_rate_max * (1 + 1e-12)
    assert np.max(np.abs(seen[:, 6])) <= p.alpha_accel_max * (1 + 1e-12)
    assert np.max(np.abs(seen[:, 8])) <= p.sigma_accel_max * (1 + 1e-12)
    assert np.all(seen[:, [1, 4, 7]] == 0.0)  # beta_c


def test_completion_holds_the_commands(schedule):
    guidance = EntryGuidance(GuidanceParams(final_speed=3990.0), schedule)
    guidance.step(0.005, [60e3, 3995.0, 0.0, 0.0, 0.1])
    assert not guidance.complete
    guidance.step(0.005, [60e3, 3989.0, 0.0, 0.0, 0.1])
    assert guidance.complete
    seen = [guidance.commands()]
    for _ in range(4000):  # 20 s: the critically damped filter at 1 rad/s settles to 1e-6 of a jump
        seen.append(guidance.step(0.005, [59e3, 3900.0, -0.1, 0.3, 0.1]))
    after = seen[-1]
    held = guidance.schedule.at(guidance.progress)[1][:, 0]  # the reference where it ended
    assert after[0] == pytest.approx(held[0], abs=1e-5)
    assert after[2] == pytest.approx(held[1], abs=1e-5)
    assert abs(after[3]) < 1e-5 and abs(after[5]) < 1e-5
    # the way there (the speed index maps V = 3989 m/s to the end of the first alpha ramp, so
    # the held target is up to 10 deg from the command at completion) keeps the rate limits
    p = ReentryProblem()
    steps = np.diff(np.array(seen)[:, [0, 2]], axis=0)
    assert np.max(np.abs(steps[:, 0])) <= p.alpha_rate_max * 0.005 * (1 + 1e-9)
    assert np.max(np.abs(steps[:, 1])) <= p.sigma_rate_max * 0.005 * (1 + 1e-9)
    # the navigation moved on (V 3900 m/s, 1 km lower, off heading), the commands did not follow
    assert guidance.progress == 3989.0 and seen[0] != after


@pytest.mark.parametrize(("name", "value"), [("altitude_scale", 0.0), ("final_speed", -1.0),
                                             ("alpha_min", D(20))])
def test_bad_parameters_are_rejected_by_name(name, value):
    with pytest.raises(ParameterError, match=name):
        GuidanceParams(**{name: value})


@pytest.mark.slow
def test_harness_flight_from_an_offset_state_converges(database, schedule):
    """The plain-Python harness (6-DOF vehicle, actuators, INDI, the guidance at 5 ms) from an
    altitude and heading offset: ends, complete, at V_f; its terminal heading error is smaller
    than the reference's commands give from the same state, and the inner loop still tracks."""
    offsets = replace(VehicleParams(), h0=60e3 - 1000.0, psi0=D(1.0))

    def flight(reference):
        return fly(Vehicle(offsets, database), ActuatorBank(ActuatorParams()),
                   AttitudeController(ControllerParams.paper("INDI"), database), reference, 300.0)

    guided_flight = flight(EntryGuidance(GuidanceParams(), schedule))
    assert guided_flight.completed and "mission complete" in guided_flight.message
    speed = guided_flight.state[:, 3]
    assert 2299.0 < speed[-1] <= 2300.0
    states = guided_flight.state[:, :6]
    errors = terminal_errors(states)
    assert abs(errors[0]) < 1500.0 and abs(errors[1]) < 0.5 and abs(errors[2]) < 0.5, errors
    assert np.all(np.degrees(guided_flight.rms_errors()) < 0.5)
    open_loop = flight(ReferenceTrajectory.load().evaluate)
    assert abs(errors[2]) < abs(terminal_errors(open_loop.state[:, :6])[2])
