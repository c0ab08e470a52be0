"""The stepping interface (terramech.wheel.stepping) and the single-wheel testbed example (issue 5)."""

from __future__ import annotations

import importlib.util
import pathlib
import sys
import tracemalloc

import numpy as np
import pytest
from scipy.optimize import brentq

from terramech.errors import ParameterError, SoilFailureError
from terramech.soil.database import get_soil
from terramech.wheel import PneumaticTyre, RigidWheel
from terramech.wheel import kernel as K
from terramech.wheel.stepping import WheelStepper

WHEEL = RigidWheel(0.4364, 0.215)
SOIL = get_soil("Loam")
BACKENDS = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    importlib.util.find_spec("numba") is None, reason="numba not installed"))]


@pytest.mark.parametrize("backend", BACKENDS)
def test_stepper_forces_equal_the_kernel_at_the_same_operating_points(backend):
    stepper = WheelStepper(WHEEL, SOIL, backend=backend)
    for load, slip, alpha in ((3000.0, 0.2, 0.0), (3100.0, -0.3, 0.1), (3100.0, 0.6, -0.2)):
        ref = K.solve(WHEEL, SOIL, load, slip, alpha)
        f = stepper.step(load, slip, alpha)
        for name in ("drawbar_pull", "torque", "vertical_force", "lateral_force", "dynamic_sinkage",
                     "static_sinkage", "static_vertical_force", "entry_angle"):
            assert abs(f[name] - float(getattr(ref, name))) <= 1e-10 * abs(float(getattr(ref, name))), name


@pytest.mark.parametrize("backend", BACKENDS)
def test_load_table_gives_the_root_searched_forces_inside_and_outside_its_range(backend):
    """The stepper's static-sinkage table (kernel.static_table, 1e-12 in ln z) against a stepper that searches
    the root at every new load: the same forces to the root search's own tolerance; a load below the table's
    range (1 N) is root-searched by the table stepper too."""
    tab = WheelStepper(WHEEL, SOIL, backend=backend)
    root = WheelStepper(WHEEL, SOIL, backend=backend, load_table=False)
    assert tab.static_table.size > 0 and root.static_table is None
    below = 0.5 * np.exp(tab.static_table[2])
    for load, slip, alpha in ((3000.0, 0.2, 0.0), (3217.5, -0.3, 0.1), (812.0, 0.6, -0.2), (below, 0.1, 0.0)):
        a, b = tab.step(load, slip, alpha).as_dict(), root.step(load, slip, alpha).as_dict()
        for name in ("drawbar_pull", "torque", "vertical_force", "dynamic_sinkage", "static_sinkage"):
            assert abs(a[name] - b[name]) <= 2e-10 * abs(b[name]), (name, load)
        assert abs(a["static_vertical_force"] - load) <= 1e-9 * load  # the table's sinkage balances the load


def test_load_table_stepper_is_the_same_on_both_back_ends():
    pytest.importorskip("numba")
    a, b = WheelStepper(WHEEL, SOIL, backend="numpy"), WheelStepper(WHEEL, SOIL, backend="numba")
    for load in (2500.0, 3333.3, 4100.0):
        fa, fb = a.step(load, 0.25, 0.05).as_dict(), b.step(load, 0.25, 0.05).as_dict()
        for name, value in fa.items():
            assert abs(fb[name] - value) <= 1e-12 * max(abs(value), 1e-300) + 1e-15, name


@pytest.mark.parametrize("backend", BACKENDS)
def test_derivatives_match_finite_differences_of_the_kernel(backend):
    stepper = WheelStepper(WHEEL, SOIL, backend=backend)
    f = stepper.step(3000.0, 0.25, 0.1, derivatives=True)
    h = 1e-3
    up, down = K.solve(WHEEL, SOIL, 3000.0, 0.25 + h, 0.1), K.solve(WHEEL, SOIL, 3000.0, 0.25 - h, 0.1)
    for name in ("drawbar_pull", "torque", "lateral_force"):
        fd = (float(getattr(up, name)) - float(getattr(down, name))) / (2 * h)
        assert abs(f.d_slip(name) - fd) < 1e-3 * abs(fd), name  # O(h²) of the reference difference
    up, down = K.solve(WHEEL, SOIL, 3030.0, 0.25, 0.1), K.solve(WHEEL, SOIL, 2970.0, 0.25, 0.1)
    for name in ("drawbar_pull", "torque", "dynamic_sinkage"):
        fd = (float(getattr(up, name)) - float(getattr(down, name))) / 60.0
        assert abs(f.d_load(name) - fd) < 1e-3 * abs(fd), name
    assert f.d_load("dynamic_sinkage") > 0  # a heavier wheel sinks deeper
    with pytest.raises(ParameterError):
        f.d_sinkage("torque")


@pytest.mark.parametrize("backend", BACKENDS)
def test_forces_at_the_dynamic_sinkage_reproduce_the_load_flow(backend):
    stepper = WheelStepper(WHEEL, SOIL, backend=backend, vertical_balance="enforce")
    f = stepper.step(3000.0, 0.3)
    z, dp = f.dynamic_sinkage, f.drawbar_pull
    g = stepper.at_sinkage(z, 0.3, derivatives=True)
    assert abs(g.vertical_force - 3000.0) < 1e-8 * 3000.0  # enforce: Fz = W at that sinkage
    assert abs(g.drawbar_pull - dp) < 1e-9 * abs(dp)
    assert g.d_sinkage("vertical_force") > 0  # the soil stiffens the deeper the wheel sinks


def test_tyre_needs_its_load_in_sinkage_mode():
    stepper = WheelStepper(PneumaticTyre(0.4364, 0.215, vertical_stiffness=2e5), SOIL, backend="numpy")
    with pytest.raises(ParameterError, match="load"):
        stepper.at_sinkage(0.01, 0.2)
    assert stepper.at_sinkage(0.01, 0.2, load=3000.0).vertical_force > 0


@pytest.mark.parametrize("backend", BACKENDS)
def test_stepper_refuses_impossible_points(backend):
    stepper = WheelStepper(WHEEL, get_soil("Wet Clay 1"), backend=backend)
    with pytest.raises(SoilFailureError):
        stepper.step(1e6, 0.2)
    with pytest.raises(ParameterError):
        stepper.step(3000.0, 1.5)


def test_compiled_stepper_allocates_no_arrays_per_call():
    pytest.importorskip("numba")
    stepper = WheelStepper(WHEEL, SOIL, backend="numba")
    loads = 3000.0 + 50.0 * np.sin(np.arange(200))
    for load in loads[:5]:
        stepper.step(load, 0.2, derivatives=True)
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    for load in loads:
        stepper.step(load, 0.2, 0.05, derivatives=True)
        stepper.at_sinkage(0.015, 0.2)
    grown = tracemalloc.get_traced_memory()[0] - before
    peak = tracemalloc.get_traced_memory()[1] - before
    tracemalloc.stop()
    assert grown < 2048 and peak < 8192  # 400 calls: a buffer per call would be ≥ 400 × 112 bytes


def test_single_wheel_testbed_accelerates_from_rest_to_the_steady_slip():
    path = pathlib.Path(__file__).parents[1] / "examples" / "quarter_car.py"
    spec = importlib.util.spec_from_file_location("quarter_car", path)
    example = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = example  # the example's dataclass looks its module up
    spec.loader.exec_module(example)
    tb = example.Testbed()
    h = example.simulate(tb, duration=3.0, dt=2e-3)
    assert h["v"][0] == 0.0 and h["omega"][0] == 0.0  # from rest
    assert h["v"][-1] > 1.0  # it moves off
    # steady slip: T_soil(i*) = T_m (torque balance of the wheel)
    i_star = brentq(lambda i: float(K.solve(WHEEL, SOIL, tb.load, i).torque) - tb.motor_torque, 0.0, 0.9)
    last = h["t"] > 2.5
    assert np.ptp(h["slip"][last]) < 2e-3
    assert abs(h["slip"][-1] - i_star) < 2e-3
    assert abs(h["torque"][-1] - tb.motor_torque) < 0.01 * tb.motor_torque
