"""The stateful controller: parameters, the laws' wiring against the vehicle's equations, the
residual estimate and the measurement filter."""

import math

import casadi as ca
import numpy as np
import pytest

from hvfmu.control.controller import (
    MEASUREMENT_NAMES,
    REFERENCE_NAMES,
    AttitudeController,
    ControllerParams,
)
from hvfmu.control.twisting import attitude_errors, twisting_term
from hvfmu.dynamics.equations import rate_function
from hvfmu.dynamics.kinematics import attitude_kinematics_matrix, attitude_kinematics_matrix_rate
from hvfmu.dynamics.vehicle import OUTPUT_NAMES, STATE_NAMES, VehicleParams

D = math.radians
STATE = np.array([40e3, D(45), D(30), 3000.0, D(-1), D(10), D(8), D(1), D(-20), 0.01, -0.02, 0.005])
REFERENCE = np.array([D(8.5), 0.0, D(-18), D(0.2), 0.0, D(1), D(0.05), 0.0, D(-0.1)])
KINEMATICS = np.array(ca.DM(attitude_kinematics_matrix(STATE[6], STATE[7])))


class VehicleModel:
    """The vehicle's right-hand side at a fixed state: omega_dot, Mach and qbar for given fins."""

    def __init__(self, database):
        self.rate = rate_function(database.interpolants())
        self.params = VehicleParams().model_vector()
        fins = ca.MX.sym("fins", 4)
        omega_dot = self.rate(STATE, fins, 0.0, self.params)[1][0:3]
        self.jacobian = ca.Function("jacobian", [fins], [ca.jacobian(omega_dot, fins)])

    def derived(self, fins):
        _, derived = self.rate(STATE, fins, 0.0, self.params)
        return np.array(derived).ravel()

    def measurements(self, fins):
        d = self.derived(fins)
        values = dict(zip(STATE_NAMES, STATE, strict=True))
        values |= dict(zip(("p_dot", "q_dot", "r_dot", "mach", "qbar"), d[:5], strict=True))
        values |= {f"delta_{i + 1}": fins[i] for i in range(4)}
        return np.array([values[name] for name in MEASUREMENT_NAMES])

    def error_acceleration(self, fins, reference):
        """T omega_dot - Y_ddot_c, the vehicle's omega_dot at ``fins`` (T_dot omega left out)."""
        return KINEMATICS @ self.derived(fins)[:3] - reference[6:9]

    def linearisation_error(self, fins, about):
        """T (omega_dot(fins) - omega_dot(about) - J(about) (fins - about)) [rad/s^2]."""
        jacobian = np.array(self.jacobian(about))
        change = self.derived(fins)[:3] - self.derived(about)[:3] - jacobian @ (fins - about)
        return KINEMATICS @ change


def twisting(params, reference):
    e_y, e_w = attitude_errors(
        ca.DM(STATE[6:9]), ca.DM(STATE[9:12]), reference[0:3], reference[3:6]
    )
    return np.array(twisting_term(e_y, e_w, params.gains, params.varpi)).ravel()


@pytest.fixture(scope="module")
def vehicle(database):
    return VehicleModel(database)


def test_measurement_names_are_available_from_the_vehicle_outputs_and_the_fins():
    for name in MEASUREMENT_NAMES:
        assert name in OUTPUT_NAMES or name.startswith("delta_")
    assert len(REFERENCE_NAMES) == 9


def test_ndi_tw_command_leaves_only_the_fins_nonlinearity_about_zero_deflection(database, vehicle):
    # u = B+ (-A + Y_ddot_c + u_tw) with A = T omega_dot(0), B = T J(0), so
    # T omega_dot(u) - Y_ddot_c - u_tw = T (omega_dot(u) - omega_dot(0) - J(0) u) exactly
    params = ControllerParams.paper("NDI-TW")
    controller = AttitudeController(params, database)
    u = controller.step(vehicle.measurements(np.zeros(4)), REFERENCE)
    mismatch = vehicle.error_acceleration(u, REFERENCE) - twisting(params, REFERENCE)
    expected = vehicle.linearisation_error(u, np.zeros(4))
    np.testing.assert_allclose(mismatch, expected, rtol=1e-7, atol=1e-12)
    assert np.linalg.norm(u) > 0


@pytest.mark.parametrize("law", ["INDI-TW", "INDI"])
def test_incremental_command_leaves_only_the_fins_nonlinearity_about_u0(database, vehicle, law):
    # du = B0+ (Y_ddot_c - T omega_dot0 + u_tw) with B0 = T J(u0), so
    # T omega_dot(u0 + du) - Y_ddot_c - u_tw = T (omega_dot(u) - omega_dot(u0) - J(u0) du) exactly
    params = ControllerParams.paper(law)
    controller = AttitudeController(params, database)
    u0 = np.array([D(-3), D(1), D(-4), D(0.5)])
    u = controller.step(vehicle.measurements(u0), REFERENCE)
    mismatch = vehicle.error_acceleration(u, REFERENCE) - twisting(params, REFERENCE)
    expected = vehicle.linearisation_error(u, u0)
    np.testing.assert_allclose(mismatch, expected, rtol=1e-7, atol=1e-12)
    assert np.linalg.norm(u - u0) > 0


@pytest.mark.parametrize("law", ["INDI-TW", "INDI"])
def test_nullspace_washout_bleeds_the_moment_free_fins_and_changes_no_nominal_moment(
    database, vehicle, law
):
    # with lambda: the command's component along the null vector n of B0 = T J(u0) is
    # (1 - lambda dt) that of u0 (the paper's law keeps it whole), B0 (u - u_paper) = 0
    washout = 2.0
    params = ControllerParams.paper(law, nullspace_washout=washout)
    u0 = np.array([D(-3), D(1), D(-4), D(0.5)]) + D(3) * np.array([1, -1, -1, 1]) / 2
    null = np.linalg.svd(KINEMATICS @ np.array(vehicle.jacobian(u0)))[2][-1]
    plain = AttitudeController(ControllerParams.paper(law), database).step(
        vehicle.measurements(u0), REFERENCE)
    washed = AttitudeController(params, database).step(vehicle.measurements(u0), REFERENCE)
    # the nominal model's B0 is the vehicle's (same database and parameters) to its own
    # roundoff; 1e-12 rad of a 0.1 rad deflection is a thousand times the pseudo-inverse's
    assert null @ plain == pytest.approx(null @ u0, abs=1e-12)
    assert null @ washed == pytest.approx((1 - washout * params.dt) * (null @ u0), abs=1e-12)
    np.testing.assert_allclose(KINEMATICS @ np.array(vehicle.jacobian(u0)) @ (washed - plain),
                               0.0, atol=1e-12)
    assert np.linalg.norm(washed - plain) == pytest.approx(washout * params.dt * abs(null @ u0),
                                                           rel=1e-9)


def test_residual_norm_is_the_measured_error_acceleration_minus_the_previous_twisting_term(
    database, vehicle
):
    params = ControllerParams.paper("INDI-TW")
    controller = AttitudeController(params, database)
    measurements = vehicle.measurements(np.zeros(4))
    controller.step(measurements, REFERENCE)
    assert controller.residual_norm == 0.0  # no earlier command on the first step
    u_tw = twisting(params, REFERENCE)
    alpha, beta = STATE[6], STATE[7]
    t = np.array(ca.DM(attitude_kinematics_matrix(alpha, beta)))
    rates = t @ STATE[9:12]
    t_dot = np.array(ca.DM(attitude_kinematics_matrix_rate(alpha, beta, rates[0], rates[1])))
    offset = np.array([0.01, -0.02, 0.005])
    # an angular acceleration that realises u_tw + offset exactly
    omega_dot = np.linalg.solve(t, u_tw + offset + REFERENCE[6:9] - t_dot @ STATE[9:12])
    second = measurements.copy()
    second[6:9] = omega_dot
    controller.step(second, REFERENCE)
    assert controller.residual_norm == pytest.approx(np.linalg.norm(offset), rel=1e-9)


def test_diagnostics_are_the_errors_the_law_saw(database, vehicle):
    controller = AttitudeController(ControllerParams.paper("NDI-TW"), database)
    controller.step(vehicle.measurements(np.zeros(4)), REFERENCE)
    errors = (controller.e_alpha, controller.e_beta, controller.e_sigma)
    np.testing.assert_allclose(errors, STATE[6:9] - REFERENCE[0:3], rtol=1e-14)


def test_filter_passes_a_constant_measurement_and_attenuates_fin_noise(database, vehicle):
    measurements = vehicle.measurements(np.array([D(-3), D(1), D(-4), D(0.5)]))
    plain = AttitudeController(ControllerParams.paper("INDI-TW"), database)
    filtered = AttitudeController(ControllerParams.paper("INDI-TW", lpf_cutoff=5.0), database)
    np.testing.assert_allclose(
        filtered.step(measurements, REFERENCE), plain.step(measurements, REFERENCE), atol=1e-12
    )
    rng = np.random.default_rng(3)
    spread = {}
    for name, controller in (("plain", plain), ("filtered", filtered)):
        commands = []
        for _ in range(400):
            noisy = measurements.copy()
            noisy[9:13] += 0.01 * rng.standard_normal(4)
            commands.append(controller.step(noisy, REFERENCE))
        spread[name] = np.std(np.array(commands)[100:], axis=0).mean()
    # white noise through a 2nd-order Butterworth at 5 Hz of a 100 Hz band keeps ~sqrt(0.055) of it
    assert spread["filtered"] < 0.4 * spread["plain"]


def test_reset_forgets_the_previous_step(database, vehicle):
    controller = AttitudeController(ControllerParams.paper("INDI-TW"), database)
    measurements = vehicle.measurements(np.zeros(4))
    first = controller.step(measurements, REFERENCE)
    controller.step(measurements, REFERENCE)
    controller.reset()
    np.testing.assert_array_equal(controller.step(measurements, REFERENCE), first)
    assert controller.residual_norm == 0.0


def test_paper_settings_per_law():
    assert ControllerParams.paper("INDI").gains == (0.0, 0.0, 2.2, 2.0)
    assert ControllerParams.paper("NDI-TW").gains == (0.8, 0.7, 2.0, 2.0)
    assert ControllerParams.paper("INDI-TW", lpf_cutoff=10.0).lpf_cutoff == 10.0


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"law": "PID"}, "must be one of"),
        ({"law": "INDI"}, "k1, k2 = 0.8, 0.7: law INDI is INDI-TW with k1 = k2 = 0"),
        ({"k3": -1.0}, "must not be negative"),
        ({"dt": 0.0}, "must be positive"),
        ({"lpf_cutoff": 150.0}, "Nyquist"),
        ({"nullspace_washout": 200.0}, "nullspace_washout = 200.0: must lie below 1 / dt = 200"),
        ({"varpi": math.nan}, "finite"),
    ],
)
def test_invalid_parameters_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ControllerParams(**kwargs)
