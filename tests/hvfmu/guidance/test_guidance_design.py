"""The guidance's design: the speed-indexed linearisation against finite differences, the
Riccati recursion against the stationary discrete LQR, the schedule along the reference."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from hvfmu.aero.database import AeroDatabase
from hvfmu.guidance.entry_guidance import GuidanceParams, GuidanceSchedule
from hvfmu.guidance.linearization import linearise, load_sensitivities, speed_indexed_dynamics
from hvfmu.guidance.reference import read_table
from hvfmu.guidance.tracking_gains import TrackingWeights, riccati_gains
from hvfmu.parameters import ParameterError

STEPS = np.array([10.0, 1e-5, 1e-5])
"""Central-difference steps of h [m], gamma, psi [rad]; alpha, sigma take 1e-5 rad."""


@pytest.fixture(scope="module")
def database() -> AeroDatabase:
    return AeroDatabase.load()


@pytest.fixture(scope="module")
def model(database):
    return speed_indexed_dynamics(database)


@pytest.fixture(scope="module")
def reference() -> dict[str, np.ndarray]:
    return read_table(None, ("h", "V", "gamma", "psi", "lat", "alpha", "sigma"))


def _point(reference, i):
    z = np.array([reference["h"][i], reference["gamma"][i], reference["psi"][i]])
    u = np.array([reference["alpha"][i], reference["sigma"][i]])
    return z, u, reference["V"][i], reference["lat"][i]


@pytest.mark.parametrize("i", [150, 900, 1500, 2300])
def test_jacobians_match_central_differences_of_the_rates(model, reference, i):
    z, u, speed, lat = _point(reference, i)
    a, b = linearise(model, z[None], u[None], np.array([speed]), np.array([lat]))

    def rates(zz, uu):
        return np.asarray(model.rates(zz, uu, speed, lat)).ravel()

    fd_a = np.column_stack([(rates(z + s * e, u) - rates(z - s * e, u)) / (2 * s)
                            for s, e in zip(STEPS, np.eye(3), strict=True)])
    fd_b = np.column_stack([(rates(z, u + 1e-5 * e) - rates(z, u - 1e-5 * e)) / 2e-5
                            for e in np.eye(2)])
    # central differences err by (step^2 / 6) f''' (1e-8 of the entries at these steps) plus
    # roundoff (1e-16 / 1e-5 of the rates) and the trim's Newton tolerance (1e-13): 1e-5 of
    # each row's largest entry is far above both and far below a wrong derivative
    for exact, approximate in ((a[0], fd_a), (b[0], fd_b)):
        scale = np.max(np.abs(np.column_stack([a[0], b[0]])), axis=1, keepdims=True)
        assert np.max(np.abs(exact - approximate) / scale) < 1e-5


def test_rates_divided_by_the_speed_rate_reproduce_the_reference_table(model, reference):
    """dz/dV of the model at the table's states against the table's own differences: the
    optimizer's model is the same (the trim and the lifted coefficients converge to 1e-8), and
    central differences on the 0.1 s grid err by less than 1 % of the largest rate."""
    rows = np.arange(20, len(reference["V"]) - 20, 40)
    z = np.column_stack([reference[n] for n in ("h", "gamma", "psi")])
    u = np.column_stack([reference["alpha"], reference["sigma"]])
    model_rates = np.asarray(model.rates.map(len(rows))(
        z[rows].T, u[rows].T, reference["V"][rows][None], reference["lat"][rows][None])).T
    table = np.gradient(z, reference["V"], axis=0)[rows]
    assert np.all(np.max(np.abs(model_rates - table), axis=0)
                  < 0.01 * np.max(np.abs(table), axis=0))


def test_load_sensitivity_matches_a_difference_of_the_load_factor(model, reference):
    z, u, speed, lat = _point(reference, 1600)
    relative = load_sensitivities(model, z[None], u[None], np.array([speed]), np.array([lat]))[0]
    load = [float(model.load_sensitivity(z, u + d * np.array([1.0, 0.0]), speed, lat)[0])
            for d in (-1e-4, 1e-4)]
    assert relative == pytest.approx((load[1] - load[0]) / 2e-4 / np.mean(load), rel=1e-4)
    assert relative > 0.0  # more alpha, more load: what the load relief relies on


def test_riccati_gains_converge_backward_to_the_stationary_discrete_lqr():
    """A time-invariant system on a uniform speed grid: far from V_f the recursion's gain is
    the discrete algebraic Riccati equation's (the slowest closed-loop mode, 0.9974 per step,
    has decayed by 1e-3 over the 3400 steps: the leftover is about 5e-8 of the gain)."""
    rng = np.random.default_rng(3)
    a = rng.normal(scale=1e-2, size=(3, 3))
    b = rng.normal(scale=1e-2, size=(3, 2))
    speeds = np.linspace(4000.0, 2300.0, 3401)
    weights = TrackingWeights(0.01, 0.01, 0.01, 1.0, 1.0, 1.0)
    gains = riccati_gains(np.repeat(a[None], len(speeds), 0), np.repeat(b[None], len(speeds), 0),
                          speeds, weights)
    ds = speeds[0] - speeds[1]
    q, r = weights.running(speeds[0] - speeds[-1])
    f, g = np.eye(3) - a * ds, -b * ds
    p = scipy.linalg.solve_discrete_are(f, g, q * ds, r * ds)
    stationary = np.linalg.solve(r * ds + g.T @ p @ g, g.T @ p @ f)
    assert np.max(np.abs(gains[0] - stationary)) < 1e-6 * np.max(np.abs(stationary))
    # near V_f the terminal weight still shows: the gains differ there
    assert np.max(np.abs(gains[-2] - stationary)) > 1e-3 * np.max(np.abs(stationary))


def test_riccati_rejects_a_speed_that_does_not_fall():
    with pytest.raises(ValueError, match="fall strictly"):
        riccati_gains(np.zeros((3, 3, 3)), np.zeros((3, 3, 2)), np.array([3.0, 2.0, 2.0]),
                      TrackingWeights(1.0, 1.0, 1.0, 1.0, 1.0, 1.0))


def test_schedule_follows_the_reference_and_holds_at_its_ends(database, reference):
    schedule = GuidanceSchedule.load(None, database, GuidanceParams())
    i = 1000
    z, commands, _, _ = schedule.at(reference["V"][i])
    np.testing.assert_array_equal(z, [reference["h"][i], reference["gamma"][i], reference["psi"][i]])
    assert commands[:, 0] == pytest.approx([reference["alpha"][i], reference["sigma"][i]], abs=0)
    assert np.all(np.isfinite(schedule.gains))
    # flying low (dh < 0) asks for more lift upward, u = u_ref - K dz: below 3300 m/s (where
    # alpha is off its upper limit) alpha up on the whole (K[0, 0] > 0) and, banked right,
    # less bank (K[1, 0] < 0); the heading couples in elsewhere, so signs vary point to point
    late = reference["V"] < 3300.0
    assert np.mean(schedule.gains[late, 0, 0]) > 0.0 > np.mean(schedule.gains[late, 1, 0])
    first = schedule.at(5000.0)
    last = schedule.at(1000.0)
    assert first[1][1, 0] == reference["sigma"][0] and last[1][1, 0] == reference["sigma"][-1]
    assert math.isfinite(first[3]) and math.isfinite(last[3])


def test_a_table_whose_speed_rises_is_rejected(tmp_path, database):
    columns = read_table(None, ())
    columns["V"] = columns["V"][::-1].copy()
    path = tmp_path / "rising.csv"
    names = list(columns)
    rows = [",".join(names)] + [",".join(repr(float(columns[n][k])) for n in names)
                                for k in range(len(columns["V"]))]
    path.write_text("\n".join(rows) + "\n")
    with pytest.raises(ParameterError, match="speed must fall strictly"):
        GuidanceSchedule.load(path, database, GuidanceParams())
