"""HvVehicle's variables (``docs/contract.md``): parameters = the fields of
:class:`hvfmu.dynamics.vehicle.VehicleParams` (same names, the dataclass defaults as start values),
inputs = the effective fin deflections, outputs = :data:`hvfmu.dynamics.vehicle.OUTPUT_NAMES`."""

from __future__ import annotations

from fmus.runtime.variables import VariableTable, field_parameter, real_input, real_output
from hvfmu.actuators import FIN_NAMES
from hvfmu.dynamics.vehicle import OUTPUT_NAMES, VehicleParams

_D = VehicleParams()

_PARAMETERS = (
    field_parameter(_D, "mass", "Vehicle mass", "kg"),
    field_parameter(_D, "Ixx", "Roll moment of inertia about body x", "kg.m2"),
    field_parameter(_D, "Iyy", "Pitch moment of inertia about body y", "kg.m2"),
    field_parameter(_D, "Izz", "Yaw moment of inertia about body z", "kg.m2"),
    field_parameter(_D, "Ixy", "Product of inertia xy (tensor element -Ixy)", "kg.m2"),
    field_parameter(_D, "Ixz", "Product of inertia xz (tensor element -Ixz)", "kg.m2"),
    field_parameter(_D, "Iyz", "Product of inertia yz (tensor element -Iyz)", "kg.m2"),
    field_parameter(_D, "S_ref", "Aerodynamic reference area", "m2"),
    field_parameter(_D, "L_ref", "Aerodynamic reference length", "m"),
    field_parameter(_D, "cg_offset", "CG position aft of the database's moment reference "
                    "point", "m"),
    field_parameter(_D, "h0", "Initial altitude above the spherical Earth", "m", "km"),
    field_parameter(_D, "V0", "Initial Earth-relative speed", "m/s"),
    field_parameter(_D, "gamma0", "Initial flight-path angle", "rad"),
    field_parameter(_D, "psi0", "Initial heading, from north toward east", "rad"),
    field_parameter(_D, "lon0", "Initial longitude", "rad"),
    field_parameter(_D, "lat0", "Initial geocentric latitude", "rad"),
    field_parameter(_D, "alpha0", "Initial angle of attack (-5..25 deg)", "rad"),
    field_parameter(_D, "beta0", "Initial sideslip angle (|beta0| <= 10 deg)", "rad"),
    field_parameter(_D, "sigma0", "Initial bank angle, positive turning right", "rad"),
    field_parameter(_D, "p0", "Initial roll rate (body, inertial)", "rad/s"),
    field_parameter(_D, "q0", "Initial pitch rate (body, inertial)", "rad/s"),
    field_parameter(_D, "r0", "Initial yaw rate (body, inertial)", "rad/s"),
    field_parameter(_D, "aero_enabled", "Aerodynamic forces and moments on; false = "
                    "vacuum (physics checks)"),
    field_parameter(_D, "d_bar", "Magnitude of the paper's disturbance d(t) on the attitude-angle "
                    "accelerations (0, 0.01 or 0.1 in the paper)", "rad/s2"),
    field_parameter(_D, "k_CX", "Uncertainty factor on the axial-force coefficient CX", "1"),
    field_parameter(_D, "k_CY", "Uncertainty factor on the side-force coefficient CY", "1"),
    field_parameter(_D, "k_CZ", "Uncertainty factor on the normal-force coefficient CZ", "1"),
    field_parameter(_D, "k_Cl", "Uncertainty factor on the rolling-moment coefficient Cl", "1"),
    field_parameter(_D, "k_Cm", "Uncertainty factor on the pitching-moment coefficient Cm", "1"),
    field_parameter(_D, "k_Cn", "Uncertainty factor on the yawing-moment coefficient Cn", "1"),
    field_parameter(_D, "k_damping", "Uncertainty factor on the rate-damping derivatives "
                    "Clp, Cmq, Cnr", "1"),
    field_parameter(_D, "k_rho", "Atmosphere uncertainty: factor on the US76 density (loads, "
                    "dynamic pressure, heat flux; not the speed of sound)", "1"),
    field_parameter(_D, "noise_enabled", "Gaussian sensor noise on p, q, r and p_dot, "
                    "q_dot, r_dot"),
    field_parameter(_D, "noise_rate_std", "Noise standard deviation on p, q, r",
                    "rad/s"),
    field_parameter(_D, "noise_accel_std", "Noise standard deviation on p_dot, q_dot, "
                    "r_dot", "rad/s2"),
    field_parameter(_D, "seed", "Seed of the sensor-noise generator (same seed, same noise)"),
    field_parameter(_D, "substeps", "RK4 sub-steps per communication step (1..100)"),
)

_FINS = tuple(
    real_input(f"delta_{i}", "rad", f"Effective deflection of fin {i} ({name}) on the airframe")
    for i, name in enumerate(FIN_NAMES, start=1)
)

_OUTPUT_DESCRIPTIONS = {
    "h": ("m", "Altitude", "km"),
    "V": ("m/s", "Earth-relative speed", None),
    "gamma": ("rad", "Flight-path angle", None),
    "psi": ("rad", "Heading, from north toward east", None),
    "lon": ("rad", "Longitude", None),
    "lat": ("rad", "Geocentric latitude", None),
    "alpha": ("rad", "Angle of attack", None),
    "beta": ("rad", "Sideslip angle", None),
    "sigma": ("rad", "Bank angle", None),
    "p": ("rad/s", "Sensed roll rate (noise optional)", None),
    "q": ("rad/s", "Sensed pitch rate (noise optional)", None),
    "r": ("rad/s", "Sensed yaw rate (noise optional)", None),
    "p_dot": ("rad/s2", "Sensed roll angular acceleration (noise optional)", None),
    "q_dot": ("rad/s2", "Sensed pitch angular acceleration (noise optional)", None),
    "r_dot": ("rad/s2", "Sensed yaw angular acceleration (noise optional)", None),
    "mach": ("1", "Mach number", None),
    "qbar": ("Pa", "Dynamic pressure", "kPa"),
    "load_factor": ("1", "Aerodynamic load factor |F_aero| / (m g0)", None),
    "heat_flux": ("W/m2", "Stagnation-point heat flux 9.4369e-5 sqrt(rho) V^3.15", "kW/m2"),
}

_OUTPUTS = tuple(
    real_output(name, *_OUTPUT_DESCRIPTIONS[name][:2], _OUTPUT_DESCRIPTIONS[name][2])
    for name in OUTPUT_NAMES
)

TABLE = VariableTable(
    "HvVehicle",
    "Hypersonic reentry vehicle: 6-DOF rigid body over a spherical rotating Earth, US76 "
    "atmosphere, tabulated aerodynamics; inputs: effective fin deflections",
    _PARAMETERS + _FINS + _OUTPUTS,
)
