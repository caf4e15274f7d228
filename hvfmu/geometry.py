"""The vehicle's geometry and mass model: every dimension in one place.

A spherically blunted cone + cylinder with four trapezoidal all-moving tail fins in a "+" layout
(two elevons, two larger rudders), sized to the paper's mass properties (m = 1200 kg,
S_ref = 0.446 m^2, L_ref = 0.98 m, Ixx = 100, Iyy = 5600, Izz = 5700 kg m^2; design.md
section 5). docs/aerodynamics.md tabulates the default vehicle and explains the sizing.

Stations xi are measured aft from the nose tip [m]. In body axes (x forward, y right, z down)
with the origin at the nose tip a station is x = -xi. Fins, in the paper's order: 1 left elevon
(span along -y), 2 upper rudder (-z), 3 right elevon (+y), 4 lower rudder (+z).

Where the centre of gravity is: a body whose mass is spread evenly along its length L has
Iyy = m L^2 / 12 = 5625 kg m^2 for L = 7.5 m, within 0.5 % of the paper's 5600, and its centre of
gravity at mid-length. The mass model below makes that concrete and fixes the small aft shift:
a skin of uniform areal density (structure plus thermal protection), four built-up fins, and
the internal equipment spread with uniform mass per unit length, each slice a uniform disk of a
fixed fraction of the local body radius. The skin's areal density and that fraction are fitted
to Iyy = 5600 and Ixx = 100; the model then puts the centre of gravity at 4.015 m (53.5 % of
the length; the skin and fins sit aft), which is the aerodynamic moment reference point. An
axisymmetric body has Izz = Iyy; the paper's Izz - Iyy = Ixx would need all mass in the x-y
plane, so the dynamics keep the paper's 5700 as given.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from hvfmu import paper

FIN_SPAN_DIRECTIONS = ((0.0, -1.0, 0.0), (0.0, 0.0, -1.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
"""Unit vector from the body axis along each fin's span (body axes), paper's fin order."""

FIN_HINGE_AXES = ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
"""Axis about which a positive deflection rotates each fin (right-hand rule, body axes).

Rotating about +y by delta > 0 moves the elevons' trailing edges down (+z); about +z moves the
rudders' trailing edges left (-y): the sign convention of design.md section 3.
"""


@dataclass(frozen=True)
class FinGeometry:
    """One trapezoidal all-moving fin with a diamond (double-wedge) section.

    The trailing edge is unswept (perpendicular to the body axis); the leading edge is swept.
    The hinge line is perpendicular to the body axis and passes through the body axis.
    """

    root_chord: float
    """Chord at the body surface [m]."""
    tip_chord: float
    """Chord at the tip [m]."""
    span: float
    """Exposed span from the body surface to the tip [m]."""
    trailing_edge_station: float
    """Station of the trailing edge [m aft of the nose tip]."""
    thickness_ratio: float
    """Maximum thickness over chord [1] of the diamond section (ridge at half chord)."""
    density: float
    """Material density of the solid fin [kg/m^3] (mass model)."""

    @property
    def planform_area(self) -> float:
        """Exposed planform area of one fin [m^2]."""
        return 0.5 * (self.root_chord + self.tip_chord) * self.span

    @property
    def leading_edge_sweep(self) -> float:
        """Leading-edge sweep angle [rad]."""
        return math.atan2(self.root_chord - self.tip_chord, self.span)

    @property
    def mean_chord(self) -> float:
        """Area-weighted mean chord [m], the friction reference length."""
        return self.planform_area / self.span

    @property
    def centroid(self) -> tuple[float, float]:
        """Planform area centroid: (station [m aft of nose], distance from the root [m])."""
        c_r, c_t, b = self.root_chord, self.tip_chord, self.span
        spanwise = b * (c_r + 2.0 * c_t) / (3.0 * (c_r + c_t))
        chord_there = c_r + (c_t - c_r) * spanwise / b
        return self.trailing_edge_station - 0.5 * chord_there, spanwise

    @property
    def hinge_station(self) -> float:
        """Hinge-line station [m aft of nose]: at the planform centroid (small hinge moments)."""
        return self.centroid[0]

    @property
    def mass(self) -> float:
        """Mass of one solid fin [kg]: diamond section area = thickness ratio x chord^2 / 2."""
        c_r, c_t, b = self.root_chord, self.tip_chord, self.span
        mean_square_chord = (c_r**2 + c_r * c_t + c_t**2) / 3.0
        return self.density * 0.5 * self.thickness_ratio * mean_square_chord * b


@dataclass(frozen=True)
class MassModel:
    """Mass breakdown reproducing the paper's mass properties (module docstring)."""

    total_mass: float
    """Vehicle mass m [kg]."""
    skin_areal_density: float
    """Skin (structure + thermal protection) mass per wetted body area [kg/m^2]."""
    equipment_radius_fraction: float
    """Radius of the equipment's disks as a fraction of the local body radius [1]."""


@dataclass(frozen=True)
class VehicleGeometry:
    """Spherically blunted cone + cylinder with four tail fins, and its mass model."""

    length: float
    """Overall length, nose tip to base [m]."""
    body_radius: float
    """Cylinder radius [m]; S_ref = pi r^2."""
    nose_radius: float
    """Spherical nose-cap radius [m] (0 for a sharp cone)."""
    cone_half_angle: float
    """Cone half-angle [rad]."""
    reference_length: float
    """L_ref of all three moment coefficients [m] (the paper's 0.98 m)."""
    fins: tuple[FinGeometry, ...]
    """The four fins in the paper's order (two elevons, two rudders), or () for the body alone."""
    mass_model: MassModel = field(default_factory=lambda: MassModel(paper.MASS, 0.0, 1.0))

    @property
    def reference_area(self) -> float:
        """S_ref = pi r^2 [m^2], the cylinder cross-section."""
        return math.pi * self.body_radius**2

    @property
    def nose_tangency(self) -> tuple[float, float]:
        """(station [m], radius [m]) where the cone meets the spherical nose cap."""
        r_n, theta = self.nose_radius, self.cone_half_angle
        return r_n * (1.0 - math.sin(theta)), r_n * math.cos(theta)

    @property
    def cone_end_station(self) -> float:
        """Station [m] where the cone reaches the body radius (start of the cylinder)."""
        station, radius = self.nose_tangency
        return station + (self.body_radius - radius) / math.tan(self.cone_half_angle)

    def radius_at(self, station):
        """Body radius [m] at stations [m aft of the nose tip] (numpy-vectorised)."""
        xi = np.asarray(station, dtype=float)
        tangency, tangency_radius = self.nose_tangency
        cap = np.sqrt(np.clip(self.nose_radius**2 - (self.nose_radius - xi) ** 2, 0.0, None))
        cone = tangency_radius + (xi - tangency) * math.tan(self.cone_half_angle)
        return np.where(xi < tangency, cap, np.minimum(cone, self.body_radius))

    @cached_property
    def mass_properties(self) -> tuple[float, float, np.ndarray]:
        """Mass model: (mass [kg], CG station [m aft of nose], inertia about the CG [kg m^2]).

        The inertia tensor is diagonal in body axes. Skin: a shell of areal density sigma;
        fins: point masses at their planform centroids; equipment: the remaining mass with
        uniform mass per unit length over the whole length, each slice a uniform disk of the
        local radius.
        """
        stations = np.linspace(0.0, self.length, 4001)
        centres = 0.5 * (stations[1:] + stations[:-1])
        radius = self.radius_at(centres)
        slant = np.hypot(np.diff(stations), np.diff(self.radius_at(stations)))
        skin = self.mass_model.skin_areal_density * 2.0 * math.pi * radius * slant
        equipment_mass = self.mass_model.total_mass - skin.sum() - sum(f.mass for f in self.fins)
        equipment = np.full_like(centres, equipment_mass / centres.size)
        # Axisymmetric slices: sum(m y^2) = sum(m z^2) = m r^2 / 2 (ring), m r^2 / 4 (disk).
        equipment_radius = self.mass_model.equipment_radius_fraction * radius
        lateral = float((skin * radius**2 / 2.0 + equipment * equipment_radius**2 / 4.0).sum())
        second_moment_y = second_moment_z = lateral
        masses = [skin, equipment, np.array([f.mass for f in self.fins])]
        positions = [centres, centres, np.array([f.centroid[0] for f in self.fins])]
        for fin, span_direction in zip(self.fins, FIN_SPAN_DIRECTIONS, strict=False):
            distance = self.body_radius + fin.centroid[1]
            second_moment_y += fin.mass * (span_direction[1] * distance) ** 2
            second_moment_z += fin.mass * (span_direction[2] * distance) ** 2
        mass = sum(float(m.sum()) for m in masses)
        cg = sum(float((m * p).sum()) for m, p in zip(masses, positions, strict=True)) / mass
        axial = sum(
            float((m * (p - cg) ** 2).sum()) for m, p in zip(masses, positions, strict=True)
        )
        inertia = np.diag([
            second_moment_y + second_moment_z, axial + second_moment_z, axial + second_moment_y
        ])
        return mass, cg, inertia

    @property
    def center_of_gravity(self) -> float:
        """Centre-of-gravity station [m aft of the nose tip]: the moment reference point."""
        return self.mass_properties[1]


ELEVON = FinGeometry(
    root_chord=1.0,
    tip_chord=0.5,
    span=0.6,
    trailing_edge_station=7.5,
    thickness_ratio=0.05,
    density=600.0,
)
"""The two elevons (fins 1 and 3): 0.45 m^2 each; built-up (skins over a core), 600 kg/m^3."""

RUDDER = FinGeometry(
    root_chord=1.2,
    tip_chord=0.6,
    span=0.8,
    trailing_edge_station=7.5,
    thickness_ratio=0.08,
    density=600.0,
)
"""The two rudders (fins 2 and 4): 0.72 m^2 each, thicker for directional stability."""

DEFAULT_VEHICLE = VehicleGeometry(
    length=7.5,
    body_radius=0.377,
    nose_radius=0.05,
    cone_half_angle=math.radians(8.0),
    reference_length=paper.L_REF,
    fins=(ELEVON, RUDDER, ELEVON, RUDDER),
    mass_model=MassModel(
        total_mass=paper.MASS, skin_areal_density=24.2, equipment_radius_fraction=0.83
    ),
)
"""The project's vehicle: 7.5 m long, 0.754 m diameter."""
