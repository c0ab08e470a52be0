"""Rigid bodies of the MPM (wheel, strip footing) and their Newton–Euler equations in the plane.

Each of the three planar degrees of freedom (x, y, rotation θ about the out-of-plane axis, counter-clockwise
positive) is either **velocity-controlled** (a prescribed velocity; the reaction needed to keep it is recorded) or
**force-controlled** (``m·dv/dt = F_contact + F_applied − c·v``, integrated with symplectic Euler).  The thesis's
cases (§3.4): a towed wheel has prescribed forward velocity, a constant vertical load and free rotation; a driven
wheel has, in addition, a prescribed angular velocity; the indentation wheel and the footing move down at a
prescribed velocity without rotating.  Per unit width (plane strain): forces [N/m], torques [N·m/m], mass [kg/m],
rotary inertia [kg·m²/m].
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ...errors import ParameterError, check_range
from .kernels import SHAPE_BOX, SHAPE_CIRCLE


@dataclass
class RigidBody:
    """A planar rigid body in contact with the soil (mutable state, advanced by :meth:`advance`).

    Parameters
    ----------
    shape : int
        ``SHAPE_CIRCLE`` or ``SHAPE_BOX`` (see :func:`kernels.body_sdf`).
    shape_params : ndarray
        Shape parameters [m] (circle: radius, lug count, lug height, lug width; box: half-width, half-height).
    centre : ndarray
        Position (x, y) of the centre [m].
    mass, inertia : float
        Inertial mass [kg/m] and rotary inertia [kg·m²/m] (already multiplied by any mass scaling).
    vx, vy, omega : callable or None
        Prescribed velocity [m/s] / angular velocity [rad/s] as a function of time [s]; ``None`` makes the
        degree of freedom force-controlled.
    fx, fy, torque : callable
        Applied force [N/m] / torque [N·m/m] on force-controlled degrees of freedom, functions of time [s].
    damping_y : float
        Viscous damping coefficient on the vertical velocity [N·s/m per m] (0: none); it vanishes at steady
        sinkage and only shortens the transient.
    """

    shape: int
    shape_params: np.ndarray
    centre: np.ndarray
    mass: float
    inertia: float
    vx: Callable[[float], float] | None = None
    vy: Callable[[float], float] | None = None
    omega: Callable[[float], float] | None = None
    fx: Callable[[float], float] = lambda t: 0.0
    fy: Callable[[float], float] = lambda t: 0.0
    torque: Callable[[float], float] = lambda t: 0.0
    damping_y: float = 0.0
    theta: float = 0.0
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(2))
    angular_velocity: float = 0.0
    #: Reaction of the controls [N/m, N/m, N·m/m]: the force / torque the drive applies to keep the prescribed
    #: velocities (for a force-controlled dof, the applied load).
    drive: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        if self.shape not in (SHAPE_CIRCLE, SHAPE_BOX):
            raise ParameterError("shape", self.shape, "SHAPE_CIRCLE or SHAPE_BOX", "RigidBody")
        check_range("mass", self.mass, 0.0, None, low_inclusive=False, unit="kg/m", context="RigidBody")
        check_range("inertia", self.inertia, 0.0, None, low_inclusive=False, unit="kg m2/m", context="RigidBody")
        self.centre = np.asarray(self.centre, dtype=float).copy()
        self.shape_params = np.asarray(self.shape_params, dtype=float)
        self.set_prescribed(0.0)

    def set_prescribed(self, time: float) -> None:
        """Impose the prescribed velocities at ``time`` [s]."""
        if self.vx is not None:
            self.velocity[0] = self.vx(time)
        if self.vy is not None:
            self.velocity[1] = self.vy(time)
        if self.omega is not None:
            self.angular_velocity = self.omega(time)

    def state_vector(self) -> np.ndarray:
        """(cx, cy, θ, Vx, Vy, ω), the body layout the contact kernel reads."""
        return np.array([self.centre[0], self.centre[1], self.theta, self.velocity[0], self.velocity[1],
                         self.angular_velocity])

    def advance(self, contact: np.ndarray, time: float, dt: float) -> None:
        """Advance from ``time`` to ``time + dt`` under the contact resultant ``contact`` = (Fx, Fy, T).

        Force-controlled dofs: symplectic Euler ``v += dt (F_c + F_a − c v)/m``, then the position with the new
        velocity.  Velocity-controlled dofs: the velocity is set at ``time + dt`` and the drive reaction is
        ``m·Δv/Δt − F_c`` (what the axle must supply).
        """
        applied = (self.fx(time), self.fy(time), self.torque(time))
        old = (self.velocity[0], self.velocity[1], self.angular_velocity)
        self.set_prescribed(time + dt)
        new = [self.velocity[0], self.velocity[1], self.angular_velocity]
        inert = (self.mass, self.mass, self.inertia)
        controlled = (self.vx, self.vy, self.omega)
        for k in range(3):
            if controlled[k] is None:
                damp = self.damping_y * old[1] if k == 1 else 0.0
                new[k] = old[k] + dt * (contact[k] + applied[k] - damp) / inert[k]
                self.drive[k] = applied[k]
            else:
                self.drive[k] = inert[k] * (new[k] - old[k]) / dt - contact[k]
        self.velocity[0], self.velocity[1], self.angular_velocity = new
        self.centre += dt * self.velocity
        self.theta += dt * self.angular_velocity


def ramp(value: float, start: float, duration: float) -> Callable[[float], float]:
    """A linear ramp from 0 at ``start`` [s] to ``value`` at ``start + duration`` [s], then constant."""

    def f(t: float) -> float:
        if t <= start:
            return 0.0
        if duration <= 0.0 or t >= start + duration:
            return value
        return value * (t - start) / duration

    return f


def step_on(value: float, start: float) -> Callable[[float], float]:
    """0 before ``start`` [s], ``value`` from then on ("set to act instantaneously", thesis §3.4)."""
    return lambda t: value if t >= start else 0.0
