"""Speed-scheduled LQR gains of the entry guidance along a reference trajectory.

The deviation ``dz = z - z_ref(V)`` of the flight-path state (h, gamma, psi) from the reference at
the same speed obeys, to first order, ``d(dz)/dV = A(V) dz + B(V) du``
(:mod:`hvfmu.guidance.linearization`). With ``s = V_0 - V`` [m/s] (increasing along the flight)
and the reference's speed grid ``V_0 > V_1 > ... > V_N = V_f``, Euler steps of ``ds_k = V_k -
V_k+1`` give the discrete system

    dz_k+1 = (I - A_k ds_k) dz_k - B_k ds_k du_k,

and the gains minimise

    dz_N' Q_f dz_N + sum_k (dz_k' Q dz_k + du_k' R du_k) ds_k

(the running cost per m/s of speed lost, so it does not depend on the grid): the backward Riccati
recursion ``P_N = Q_f``, ``K_k = (R ds_k + G' P G)^-1 G' P F``, ``P_k = Q ds_k + F' P (F - G K_k)``
with ``F = I - A_k ds_k``, ``G = -B_k ds_k``, ``P = P_k+1``. The commands are then
``u = u_ref(V) - K(V) dz``. Weights are diagonal, ``Q = diag(1/scale^2) / span`` with ``span =
V_0 - V_f``, so a scale is the deviation the guidance trades against a command deviation of its
own scale over the whole flight.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hvfmu.guidance.linearization import SpeedIndexedModel, linearise


@dataclass(frozen=True)
class TrackingWeights:
    """Scales of the LQR weights (the module docstring): running deviations of altitude [m],
    flight-path angle and heading [rad], command deviations of alpha and sigma [rad]; the
    terminal deviations' scales are the running ones divided by ``terminal_factor`` [1]."""

    altitude: float
    gamma: float
    heading: float
    alpha: float
    sigma: float
    terminal_factor: float

    def running(self, span: float) -> tuple[np.ndarray, np.ndarray]:
        """(Q, R) per m/s of speed [1/(unit^2 m/s)] for a flight losing ``span`` [m/s]."""
        q = np.diag(1.0 / np.square([self.altitude, self.gamma, self.heading])) / span
        r = np.diag(1.0 / np.square([self.alpha, self.sigma])) / span
        return q, r

    def terminal(self) -> np.ndarray:
        """Q_f [1/unit^2]."""
        return np.diag(1.0 / np.square([self.altitude, self.gamma, self.heading])) * self.terminal_factor**2


def riccati_gains(a: np.ndarray, b: np.ndarray, speeds: np.ndarray,
                  weights: TrackingWeights) -> np.ndarray:
    """Gains K (n, 2, 3) [rad per unit of z] at the n speeds [m/s] (strictly decreasing) from the
    Jacobians A (n, 3, 3), B (n, 3, 2) there; the last point's gain is the one before it (the
    recursion defines none at V_f)."""
    steps = -np.diff(speeds)
    if np.any(steps <= 0.0):
        raise ValueError("the reference's speed must fall strictly along the trajectory")
    q, r = weights.running(float(speeds[0] - speeds[-1]))
    p = weights.terminal()
    gains = np.empty((len(speeds), 2, 3))
    identity = np.eye(3)
    for k in range(len(speeds) - 2, -1, -1):
        ds = steps[k]
        f, g = identity - a[k] * ds, -b[k] * ds
        gp = g.T @ p
        gains[k] = np.linalg.solve(r * ds + gp @ g, gp @ f)
        p = q * ds + f.T @ p @ (f - g @ gains[k])
        p = 0.5 * (p + p.T)
    gains[-1] = gains[-2]
    return gains


def design_gains(model: SpeedIndexedModel, z: np.ndarray, u: np.ndarray, speeds: np.ndarray,
                 lat: np.ndarray, weights: TrackingWeights) -> np.ndarray:
    """Gains along a reference given as z (n, 3), u (n, 2), speeds, lat (n,) (SI, rad)."""
    a, b = linearise(model, z, u, speeds, lat)
    return riccati_gains(a, b, np.asarray(speeds, dtype=float), weights)
