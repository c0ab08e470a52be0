"""The push-and-hold staircase of the 3D indentation (issue 6; docs/fe_roll_3d.md, "Push-and-hold staircase
(session 8)"): the wheel stops at each sinkage ratio of ``stops``, is held until the load levels off or for
``hold_time``, then pushed on.

Default tests (tiny grids, 4 cells/d, k = 1, 1 024 particles; a few seconds of CPU each once numba has compiled):
input checks, the level-off test on synthetic loads, the single stop at the maximum sinkage against the old
push-then-hold protocol (bit for bit), the physics of a held staircase on the thesis-match DP soil (held load at
or below the pushed one, held loads rising with the sinkage) and the ``indent3d --stops`` command.
"""

from __future__ import annotations

import json
import math
import numpy as np
import pytest

pytest.importorskip("numba")

from terramech.constants import GRAVITY  # noqa: E402
from terramech.errors import ParameterError  # noqa: E402
from terramech.fe.roll.cases3d import (HoldStop, IndentationCase3D, _LevelOff, check_staircase,  # noqa: E402
                                       run_indentation_3d)
from terramech.fe.soil.frictional import FrictionalIndentation3D, run_frictional_indentation_3d  # noqa: E402

_TINY = dict(model="drucker-prager", cells_per_diameter=4, lateral_refinement=1, records=8)


# ------------------------------------------------------------------------------------------------ input checks
@pytest.mark.parametrize("kwargs, name", [
    (dict(stops=(0.02, 0.01), hold_time=0.1), "stops"),           # not increasing
    (dict(stops=(0.02, 0.02), hold_time=0.1), "stops"),           # not strictly increasing
    (dict(stops=(0.0, 0.05), hold_time=0.1), "stops"),            # 0 is not a stop
    (dict(stops=(-0.01,), hold_time=0.1), "stops"),               # below 0
    (dict(stops=(0.05, 0.11), hold_time=0.1), "stops"),           # beyond max_sinkage_ratio 0.1
    (dict(stops=(math.nan,), hold_time=0.1), "stops"),
    (dict(stops=("a",), hold_time=0.1), "stops"),
    (dict(stops=(0.05,)), "hold_time"),                           # stops need a hold
    (dict(stops=(0.05,), hold_time=-0.1), "hold_time"),
    (dict(hold_time=-0.1), "hold_time"),
    (dict(stops=(0.05,), hold_time=0.1, level_window=-0.01), "level_window"),
    (dict(stops=(0.05,), hold_time=0.1, level_tolerance=-0.01), "level_tolerance"),
])
def test_staircase_inputs_are_refused_with_the_parameter_named(kwargs, name):
    """Stops that do not increase strictly, lie outside (0, max_sinkage_ratio], are not numbers, or come without
    a positive hold time, and negative times or tolerances are refused, naming the parameter, by both inputs."""
    for cls in (IndentationCase3D, FrictionalIndentation3D):
        with pytest.raises(ParameterError, match=name):
            cls(**kwargs)


def test_staircase_input_accepts_the_max_sinkage_and_stores_a_tuple():
    """The last stop may be the maximum sinkage; a list becomes a tuple (a frozen, hashable input); without
    stops, a hold is one stop at the maximum sinkage."""
    case = FrictionalIndentation3D(stops=[0.05, 0.1], hold_time=0.5)
    assert case.stops == (0.05, 0.1) and hash(case)
    assert check_staircase([0.1], 0.1, 0.5, 0.1, 0.0, "test") == (0.1,)
    assert IndentationCase3D(hold_time=0.5).schedule == (0.1,)
    assert IndentationCase3D().schedule == ()


# ----------------------------------------------------------------------------------------- the level-off test
def _feed(level, times, loads):
    for t, q in zip(times, loads):
        if level(t, q):
            return t
    return None


def test_level_off_waits_two_windows_and_measures_the_change_of_the_window_mean():
    """A constant load levels off at the first test, once two windows have passed; a load falling by 2 % of its
    value per window does not level off at a 1 % tolerance but does at 3 %; tolerance 0 never levels off.  The
    held load is the mean of the last window."""
    t = (np.arange(100) + 0.5) * 0.01  # records every 0.01 s (off the window edges) from a hold that starts at 0
    assert _feed(_LevelOff(0.1, 0.01, 0.0), t, np.ones_like(t)) == pytest.approx(0.205)
    falling = 1.0 - 0.2 * t  # -0.02 per 0.1 s window, 2-2.5 % of the load
    assert _feed(_LevelOff(0.1, 0.01, 0.0), t, falling) is None
    lev = _LevelOff(0.1, 0.03, 0.0)
    assert _feed(lev, t, falling) == pytest.approx(0.205) and lev.levelled
    assert lev.last_mean() == pytest.approx(np.mean(falling[11:21]))
    assert _feed(_LevelOff(0.1, 0.0, 0.0), t, np.ones_like(t)) is None


# ------------------------------------------------------------------------------------- the old single hold
def _old_push_then_hold(case: IndentationCase3D):
    """The protocol ``run_indentation_3d`` had before the staircase (one push, then one hold of ``hold_time``),
    written out from the public pieces: the reference the staircase's stop at the maximum sinkage must equal."""
    from terramech.fe.roll.cases import press
    from terramech.fe.roll.cases3d import _grid3d
    from terramech.fe.roll.contact import ContactLaw
    from terramech.fe.roll.kernels import SHAPE_CIRCLE
    from terramech.fe.roll.mpm3d import MpmModel3D
    from terramech.fe.roll.wheel import RigidBody

    w, d = case.wheel, case.wheel.diameter
    grid = _grid3d(case.half_length, case.depth, case.half_width, d, case.cells_per_diameter,
                   case.lateral_refinement)
    stop = [math.inf]
    body = RigidBody(SHAPE_CIRCLE, np.array([w.radius, 0.0, 0.0, 0.0]), np.array([0.0, grid.depth + w.radius]),
                     mass=1.0, inertia=1.0, vx=lambda t: 0.0, vy=lambda t: -case.speed if t <= stop[0] else 0.0,
                     omega=lambda t: 0.0)
    model = MpmModel3D(grid, case.soil, case.controls, body=body, wheel=w.shape_params(),
                       contact=ContactLaw(case.friction), initial_stress="geostatic", dp_match=case.dp_match)
    extra = {"time": [], "kinetic_energy": []}
    s, q, n = press(model, body, case.max_sinkage_ratio * d, case.speed, case.records, 4.0, extra=extra)
    push_time = model.time
    stop[0] = push_time + 0.5 * model.dt
    n_hold = max(1, round(case.records * case.hold_time / push_time))
    s_h, q_h, n_h = press(model, body, case.speed * case.hold_time, case.speed, n_hold, 4.0, extra=extra)
    scale = case.soil.density * GRAVITY * w.width * d * d
    return (np.concatenate([s, s[-1] + s_h]) / d, np.concatenate([q, q_h]) / scale, np.array(extra["time"]),
            np.array(extra["kinetic_energy"]), n + n_h, push_time)


def _tiny_case(**kw) -> IndentationCase3D:
    from terramech.fe.roll.cases import INDENTATION_CONTROLS

    fr = FrictionalIndentation3D(max_sinkage_ratio=0.02, **_TINY)
    return IndentationCase3D(wheel=fr.wheel, soil=fr.soil, dp_match=fr.match, cells_per_diameter=4,
                             lateral_refinement=1, max_sinkage_ratio=0.02, records=8, controls=INDENTATION_CONTROLS,
                             **kw)


def test_a_stop_at_the_max_sinkage_is_the_old_push_then_hold_bit_for_bit():
    """``hold_time`` without stops, and one stop at ``max_sinkage_ratio`` held the full time (tolerance 0), give
    the old protocol's records (sinkage, load, time, kinetic energy), step count and push time bit for bit
    (tiny DP case, push to s/d 0.02, hold 0.05 s); the records after the push are those of the stop."""
    old = _old_push_then_hold(_tiny_case(hold_time=0.05))
    for case in (_tiny_case(hold_time=0.05), _tiny_case(hold_time=0.05, stops=(0.02,), level_tolerance=0.0)):
        new = run_indentation_3d(case)
        for a, b in zip((new.sinkage_ratio, new.load_ratio, new.time, new.kinetic_energy), old[:4]):
            np.testing.assert_array_equal(a, b)
        assert new.n_steps == old[4] and new.push_time == old[5]
        np.testing.assert_array_equal(new.stop_index, np.where(new.time > old[5], 0, -1))
        (st,) = new.stops
        assert isinstance(st, HoldStop) and not st.levelled
        assert st.start_time == old[5] and st.hold_time == pytest.approx(0.05, abs=new.time[1] - new.time[0])
        assert st.arrival_load_ratio == old[1][new.stop_index < 0][-1]


# ------------------------------------------------------------------------------------------------- physics
@pytest.fixture(scope="module")
def staircase():
    """Tiny DP (thesis match) staircase: stops s/d 0.01 … 0.04, each held 0.1 s (no level-off test; 8 records
    per push segment, the held load the mean over the last 0.02 s)."""
    return run_frictional_indentation_3d(FrictionalIndentation3D(max_sinkage_ratio=0.04, stops=(0.01, 0.02, 0.03,
                                                                                                 0.04),
                                                                 hold_time=0.1, level_window=0.02,
                                                                 **{**_TINY, "records": 32}))


def test_held_staircase_loads_stay_at_or_below_the_pushed_ones_and_rise_with_sinkage(staircase):
    """The physics of a quasi-static curve from a rate-borne push: at each stop the held load is at most the
    pushed (arrival) load (+2 %: the record noise of a tiny grid) and positive, and the held loads rise with the
    sinkage (a quasi-static load-sinkage curve is monotonic).  Each stop sits where it was asked (within one
    step's travel, 1e-4 s/d here) and the held points' linearity is reported with Q(0) = 0."""
    st = staircase.stops
    assert [round(s.sinkage_ratio, 4) for s in st] == [0.01, 0.02, 0.03, 0.04]
    for s in st:
        assert 0.0 < s.held_load_ratio <= 1.02 * s.arrival_load_ratio
        assert s.kept == pytest.approx(s.held_load_ratio / s.arrival_load_ratio)
        assert s.hold_time == pytest.approx(0.1, rel=0.02) and not s.levelled
    held = np.array([s.held_load_ratio for s in st])
    assert np.all(np.diff(held) > 0.0)
    lin = staircase.held_linearity()
    assert lin is not None and 0.0 <= lin.r_squared <= 1.0


def test_staircase_history_holds_the_wheel_still_and_then_pushes_on(staircase):
    """Records are in time order; while held (stop index ≥ 0) the wheel does not move (the sinkage of every hold
    record is its stop's, exactly) and the hold's time runs from 0 to its length; the pushed curve has every
    record while the wheel moves, ending at the maximum sinkage; ``to_dict`` carries the stops and the history."""
    h = staircase.history
    assert np.all(np.diff(h["time_s"]) > 0.0)
    for i, st in enumerate(staircase.stops):
        sel = h["stop"] == i
        assert np.all(h["sinkage_ratio"][sel] == st.sinkage_ratio)
        assert np.all((h["time_s"][sel] > st.start_time) & (h["time_s"][sel] <= st.end_time))
    assert staircase.sinkage_ratio.size == np.sum(h["stop"] < 0)
    assert staircase.sinkage_ratio[-1] == pytest.approx(0.04, abs=1e-4)
    assert np.all(np.diff(staircase.sinkage_ratio) > 0.0)
    out = json.loads(json.dumps(staircase.to_dict()))
    assert [s["kept"] for s in out["stops"]] == [round(s.kept, 5) for s in staircase.stops]
    assert len(out["history"]["time_s"]) == h["time_s"].size and "held_slope_ratio" in out


# ------------------------------------------------------------------------------------------------------- CLI
def test_cli_indent3d_stops_prints_the_stop_table_and_writes_history_and_plot(tmp_path):
    """``indent3d --stops 0.01,0.02 --records 16 --hold-time 0.1s --level-window 30ms --level-tolerance 0.5`` (a
    tolerance so loose that each hold levels off soon after its first test): the JSON table has one row per stop,
    levelled, held at least two windows (0.06 s) and less than 0.1 s, held load ≤ pushed (+2 %); it
    equals the library's result for the same input; the CSV has every record; the plot is written.  A falling
    stop list is a usage error."""
    from click.testing import CliRunner

    from terramech.cli import main

    base = ["fe", "roll", "indent3d", "--model", "drucker-prager", "--cells-per-diameter", "4",
            "--lateral-refinement", "1", "--sinkage", "0.02", "--records", "16"]
    csv, png = tmp_path / "history.csv", tmp_path / "stairs.png"
    res = CliRunner().invoke(main, [*base, "--stops", "0.01,0.02", "--hold-time", "0.1s", "--level-window",
                                    "30ms", "--level-tolerance", "0.5", "--json", "--csv", str(csv), "--plot",
                                    str(png)])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout.strip().splitlines()[-1])
    assert out["levelled"] == [True, True]
    assert all(0.06 * (1 - 1e-9) <= h < 0.1 for h in out["hold [s]"])  # two windows at least, less than the max
    assert np.all(np.array(out["Q held [-]"]) <= 1.02 * np.array(out["Q pushed [-]"]))
    lib = run_frictional_indentation_3d(FrictionalIndentation3D(max_sinkage_ratio=0.02, stops=(0.01, 0.02),
                                                                hold_time=0.1, level_window=0.03,
                                                                level_tolerance=0.5, **{**_TINY, "records": 16}))
    np.testing.assert_allclose(out["Q held [-]"], [s.held_load_ratio for s in lib.stops], rtol=1e-12)
    table = np.genfromtxt(csv, delimiter=",", names=True)
    assert table.size == lib.history["time_s"].size
    assert png.exists()
    bad = CliRunner().invoke(main, [*base, "--stops", "0.02,0.01", "--hold-time", "0.1s"])
    assert bad.exit_code != 0 and "stops" in bad.output
