"""Integration of the constrained equations of motion, eqs. (1)-(3).

At every evaluation the augmented system of eq. (3)

    ``[M  C_q^T; C_q  0] [q''; lambda] = [Q - K q; Q_c]``

is solved for the accelerations and the Lagrange multipliers, and the
resulting ODE is advanced by the classical fourth-order Runge-Kutta method.
The constraints are kept satisfied by projecting the coordinates and
velocities back onto ``C = 0`` and ``C_q q' + C_t = 0`` after every step
(mass-weighted least-squares correction, Newton iterations for the positions);
the violation left is reported.  The stepper keeps no state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class State:
    """Time (s), system coordinates ``q`` (n,) and velocities ``v`` (n,)."""

    t: float
    q: np.ndarray
    v: np.ndarray


@dataclass(frozen=True)
class ConstrainedSystem:
    """What the integrator needs to know of a system, as functions of ``(q, v, t)``.

    Attributes
    ----------
    mass : callable (q) -> ndarray (n, n)
    forces : callable (q, v) -> ndarray (n,)
        ``Q - K q`` of eq. (1).
    constraints : object
        With ``C(q, t)``, ``C_q(q, t)``, ``C_t(q, t)`` and ``Q_c(q, v, t)``
        (:class:`gimb.constraints.ConstraintSet`).
    """

    mass: Callable
    forces: Callable
    constraints: object


def accelerations(M: np.ndarray, F: np.ndarray, C_q: np.ndarray, Q_c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Solve eq. (3) for ``q''`` (n,) and ``lambda`` (n_c,)."""
    n, n_c = M.shape[0], C_q.shape[0]
    A = np.empty((n + n_c, n + n_c))
    A[:n, :n] = M
    A[:n, n:] = C_q.T
    A[n:, :n] = C_q
    A[n:, n:] = 0.0
    x = np.linalg.solve(A, np.concatenate([F, Q_c]))
    return x[:n], x[n:]


def evaluate(sys: ConstrainedSystem, t: float, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Accelerations and multipliers at one state."""
    c = sys.constraints
    return accelerations(sys.mass(q), sys.forces(q, v), c.C_q(q, t), c.Q_c(q, v, t))


def project(sys: ConstrainedSystem, s: State, iterations: int = 3, tolerance: float = 1e-14) -> State:
    """Bring ``s`` back onto the position and velocity constraints (mass-weighted correction).

    Corrections are made only where a violation exceeds ``tolerance`` (m or
    rad, and per second): constraints linear in ``q``, as here, are kept by
    the Runge-Kutta stages themselves up to rounding.
    """
    c = sys.constraints
    q, v, t = s.q, s.v, s.t
    if c.rows == 0:
        return s
    M = None
    for _ in range(iterations):
        C = c.C(q, t)
        if not np.max(np.abs(C)) > tolerance:
            break
        M = sys.mass(q) if M is None else M
        G = c.C_q(q, t)
        MinvGt = np.linalg.solve(M, G.T)
        q = q - MinvGt @ np.linalg.solve(G @ MinvGt, C)
    G = c.C_q(q, t)
    r = G @ v + c.C_t(q, t)
    if np.max(np.abs(r)) > tolerance:
        M = sys.mass(q) if M is None else M
        MinvGt = np.linalg.solve(M, G.T)
        v = v - MinvGt @ np.linalg.solve(G @ MinvGt, r)
    return State(t, q, v)


def rk4_step(sys: ConstrainedSystem, s: State, dt: float, projection: bool = True) -> State:
    """One classical Runge-Kutta step of length ``dt`` (s), followed by the projection."""
    t, q, v = s.t, s.q, s.v
    a1, _ = evaluate(sys, t, q, v)
    h2 = 0.5 * dt
    q2, v2 = q + h2 * v, v + h2 * a1
    a2, _ = evaluate(sys, t + h2, q2, v2)
    q3, v3 = q + h2 * v2, v + h2 * a2
    a3, _ = evaluate(sys, t + h2, q3, v3)
    q4, v4 = q + dt * v3, v + dt * a3
    a4, _ = evaluate(sys, t + dt, q4, v4)
    new = State(t + dt, q + dt / 6.0 * (v + 2 * v2 + 2 * v3 + v4),
                v + dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4))
    return project(sys, new) if projection else new


def violation(sys: ConstrainedSystem, s: State) -> tuple[float, float]:
    """Largest ``|C|`` and ``|C_q q' + C_t|`` at ``s``."""
    c = sys.constraints
    if c.rows == 0:
        return 0.0, 0.0
    return (float(np.max(np.abs(c.C(s.q, s.t)))),
            float(np.max(np.abs(c.velocity_violation(s.q, s.v, s.t)))))
