"""Single-wheel testbed: a driven wheel accelerates from rest on soft soil to a steady slip (issue 5).

A carriage of mass M carries the vertical load W on one rigid wheel (radius R, inertia J) rolling on loam.  A
motor applies the torque T_m (ramped up over the first 0.5 s); the carriage tows an implement with a viscous
drawbar resistance c·v.  The soil forces come from :class:`terramech.wheel.stepping.WheelStepper` at every step:

    J·dω/dt = T_m − T_soil(i),      M·dv/dt = DP(i) − c·v,      i = 1 − v/(ω·R)

(slip regularised near rest: i = (ωR − v)/max(ωR, v, v_eps)).  The slip is stiff at low speed, so the
integration is linearly implicit Euler with the stepper's derivatives ∂T/∂i and ∂DP/∂i.  The steady state is
T_soil(i*) = T_m and v* = DP(i*)/c.

Run: PYTHONPATH=src python examples/quarter_car.py
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from terramech.soil.database import get_soil
from terramech.wheel import RigidWheel
from terramech.wheel.stepping import WheelStepper


@dataclass(frozen=True)
class Testbed:
    """Parameters of the single-wheel testbed (SI units)."""

    radius: float = 0.4364  # m (thesis wheel, d = 0.8728 m)
    width: float = 0.215  # m
    load: float = 3000.0  # N, vertical load on the wheel
    mass: float = 3000.0 / 9.81  # kg, carriage mass (carries the load)
    inertia: float = 2.0  # kg·m², wheel and drive line
    motor_torque: float = 600.0  # N·m, after the ramp
    ramp_time: float = 0.5  # s
    drawbar_damping: float = 400.0  # N·s/m, towed implement c
    soil: str = "Loam"
    v_eps: float = 0.05  # m/s, slip regularisation near rest
    slip_limits: tuple[float, float] = (-0.9, 0.95)


def slip_and_gradient(omega: float, v: float, tb: Testbed) -> tuple[float, float, float]:
    """Regularised slip i and its derivatives ∂i/∂ω, ∂i/∂v."""
    wr = omega * tb.radius
    ref = max(wr, v, tb.v_eps)
    i = (wr - v) / ref
    if ref == wr:  # i = 1 − v/(ωR)
        di_dw, di_dv = v / (omega * omega * tb.radius), -1.0 / wr
    elif ref == v:  # i = ωR/v − 1
        di_dw, di_dv = tb.radius / v, -wr / (v * v)
    else:
        di_dw, di_dv = tb.radius / tb.v_eps, -1.0 / tb.v_eps
    lo, hi = tb.slip_limits
    if not lo < i < hi:
        return min(max(i, lo), hi), 0.0, 0.0
    return i, di_dw, di_dv


def simulate(tb: Testbed = Testbed(), duration: float = 6.0, dt: float = 1e-3) -> dict[str, np.ndarray]:
    """Run the testbed from rest; return the time histories (t, ω, v, slip, drawbar pull, soil torque)."""
    stepper = WheelStepper(RigidWheel(tb.radius, tb.width), get_soil(tb.soil))
    n = int(round(duration / dt))
    hist = {k: np.zeros(n + 1) for k in ("t", "omega", "v", "slip", "drawbar_pull", "torque", "sinkage")}
    omega, v = 0.0, 0.0
    for k in range(n + 1):
        t = k * dt
        i, di_dw, di_dv = slip_and_gradient(omega, v, tb)
        f = stepper.step(tb.load, i, 0.0, derivatives=True)
        dp, torque = f.drawbar_pull, f.torque
        hist["t"][k], hist["omega"][k], hist["v"][k], hist["slip"][k] = t, omega, v, i
        hist["drawbar_pull"][k], hist["torque"][k], hist["sinkage"][k] = dp, torque, f.dynamic_sinkage
        if k == n:
            break
        t_m = tb.motor_torque * min(1.0, t / tb.ramp_time)
        rhs = np.array([(t_m - torque) / tb.inertia, (dp - tb.drawbar_damping * v) / tb.mass])
        dT, dDP = f.d_slip("torque"), f.d_slip("drawbar_pull")
        jac = np.array([[-dT * di_dw / tb.inertia, -dT * di_dv / tb.inertia],
                        [dDP * di_dw / tb.mass, (dDP * di_dv - tb.drawbar_damping) / tb.mass]])
        delta = np.linalg.solve(np.eye(2) - dt * jac, dt * rhs)
        omega, v = max(omega + delta[0], 0.0), max(v + delta[1], 0.0)
    return hist


def main() -> None:
    tb = Testbed()
    h = simulate(tb)
    for t in (0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 6.0):
        k = int(round(t / (h["t"][1] - h["t"][0])))
        print(f"t = {h['t'][k]:4.2f} s  ω = {h['omega'][k]:6.3f} rad/s  v = {h['v'][k]:6.3f} m/s  "
              f"slip = {h['slip'][k]:6.3f}  DP = {h['drawbar_pull'][k]:8.1f} N  T = {h['torque'][k]:7.1f} N·m  "
              f"z = {h['sinkage'][k] * 1e3:6.2f} mm")


if __name__ == "__main__":
    main()
