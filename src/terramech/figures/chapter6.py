"""The analytic figures of thesis chapter 6, each a function that computes one figure's curves.

Every function takes the model options that matter (``plate``, ``segments``) and returns a :class:`FigureData`
(curves with labelled, unit-named axes); :func:`draw` turns one into a matplotlib figure and :func:`write` writes
PNG + CSV.  The thesis's wheels and loads are read from the text around each figure (thesis §6.2–6.5):

- Wheel 1: b 0.315 m, d 0.8728 m; Wheel 2: b 0.317 m, d 0.9347 m; Wheel 3: b 0.267 m, d 0.7798 m;
- "wet clay" = Table 6.1 Wet Clay 1 (22 % moisture, as Fig 6.29 states), "moist loam" = Loam, "sand" = Sand 2,
  "frictional sand" (Figs 6.6, 6.7) = Sand 1; the virtual bevameter plate is 0.15 m × 0.3048 m (§6.2.2).
- Figs 6.15, 6.16 and 6.23/6.24 name no wheel: Wheel 1 (its diameter is the one of Fig 6.16).
- Pneumatic tyres (Figs 6.26, 6.27): "high" inflation Cz = 1e7 N/m, "moderate" 3e5 N/m, "low" 1e5 N/m (§6.4).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..laws.pressure import lsa_for_soil
from ..laws.shear import janosi_hanamoto
from ..soil import get_soil
from ..tables import write_csv
from ..wheel import PneumaticTyre, RigidWheel, TreadedWheel, VoidsNotFilledWarning, multipass, solve
from ._io import new_figure

WHEEL1 = RigidWheel.from_diameter(0.8728, 0.315, name="Wheel 1")
WHEEL2 = RigidWheel.from_diameter(0.9347, 0.317, name="Wheel 2")
WHEEL3 = RigidWheel.from_diameter(0.7798, 0.267, name="Wheel 3")
SLIPS = np.round(np.linspace(-0.5, 0.8, 27), 6)
ANGLES_DEG = np.arange(0.0, 30.01, 2.5)
BEVAMETER = (0.15, 0.3048)


@dataclass(frozen=True)
class Curve:
    """One labelled curve: x and y arrays in the units of the figure's axis names."""

    label: str
    x: np.ndarray
    y: np.ndarray


@dataclass(frozen=True)
class FigureData:
    """The curves of one thesis figure; ``x_name``/``y_name`` are CSV column names with units."""

    number: str
    title: str
    x_name: str
    y_name: str
    curves: list[Curve]
    notes: list[str] = field(default_factory=list)

    def columns(self) -> dict[str, list[Any]]:
        """Long-format table: one row per point, columns ``curve``, x, y."""
        cols: dict[str, list[Any]] = {"curve": [], self.x_name: [], self.y_name: []}
        for c in self.curves:
            cols["curve"] += [c.label] * len(c.x)
            cols[self.x_name] += np.asarray(c.x, dtype=float).tolist()
            cols[self.y_name] += np.asarray(c.y, dtype=float).tolist()
        return cols


def _dp_curves(number: str, title: str, cases: list[tuple[str, Any, Any, float, dict]], plate: str,
               segments: int, y: str = "drawbar_pull") -> FigureData:
    curves, notes = [], []
    for label, wheel, soil, load, extra in cases:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", VoidsNotFilledWarning)
            res = solve(wheel, get_soil(soil), load, SLIPS, plate=plate, segments=segments, **extra)
        curves.append(Curve(label, SLIPS, getattr(res, y)))
        if caught:
            filled = SLIPS[res.voids_filled]
            notes.append(f"{label}: voids not filled" + (f" below slip {filled.min():g}" if filled.size else ""))
    y_name = {"drawbar_pull": "drawbar_pull_N", "dynamic_sinkage": "sinkage_m"}[y]
    return FigureData(number, title + f" ({plate} plates)", "slip", y_name, curves, notes)


# ------------------------------------------------------------------------------------------ plate and shear laws
def fig_6_5(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Pressure–sinkage of the 0.15 × 0.3048 m plate on the Table 6.1 soils (LSA, thesis Eq 2.25)."""
    curves = []
    for name in ("Sand 1", "Sand 2", "Sand 3", "Sand 4", "Loam", "Sandy Loam", "Wet Loam", "Wet Clay 1",
                 "Wet Clay 2", "Wet Clay 3"):
        soil = get_soil(name)
        z = np.linspace(0.0, soil.max_plate_sinkage, 60)
        curves.append(Curve(name, z, lsa_for_soil(z, *BEVAMETER, soil) / 1e3))
    return FigureData("6.5", "LSA pressure-sinkage, plate 0.15 m x 0.3048 m", "sinkage_m", "pressure_kPa", curves)


def fig_6_6(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Janosi–Hanamoto shear stress against shear displacement on frictional sand for several pressures."""
    soil = get_soil("Sand 1")
    j = np.linspace(0.0, 0.15, 80)
    curves = [Curve(f"p = {p:g} kPa", j, janosi_hanamoto(j, p * 1e3, soil.cohesion, soil.friction_angle,
                                                         soil.shear_modulus) / 1e3) for p in (10, 20, 40, 60, 80)]
    return FigureData("6.6", "Janosi-Hanamoto shear, Sand 1", "shear_displacement_m", "shear_stress_kPa", curves)


def fig_6_7(plate: str = "segment", segments: int = 1000) -> FigureData:
    """LSA pressure–sinkage of plates of several lengths on frictional sand (width 0.15 m)."""
    soil = get_soil("Sand 1")
    z = np.linspace(0.0, soil.max_plate_sinkage, 60)
    curves = [Curve(f"0.15 m x {length:g} m", z, lsa_for_soil(z, 0.15, length, soil) / 1e3)
              for length in (0.15, 0.3048, 0.6, 1.2)]
    return FigureData("6.7", "LSA pressure-sinkage of plates of several sizes, Sand 1", "sinkage_m",
                      "pressure_kPa", curves)


# ------------------------------------------------------------------------------------------------ rigid wheels
def fig_6_9(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Dynamic sinkage against slip (Lyasko, thesis Eq 6.6), Wheel 1 on wet clay, 4 kN."""
    return _dp_curves("6.9", "Dynamic sinkage, Wheel 1, Wet Clay 1, 4 kN",
                      [("Wheel 1, 4 kN", WHEEL1, "Wet Clay 1", 4e3, {})], plate, segments, "dynamic_sinkage")


def fig_6_15(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Drawbar pull against slip of Wheel 1 on wet clay for several loads."""
    return _dp_curves("6.15", "Rigid wheel on wet clay, several loads",
                      [(f"{w / 1e3:g} kN", WHEEL1, "Wet Clay 1", w, {}) for w in (2e3, 4e3, 6e3)], plate, segments)


def fig_6_16(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Drawbar pull of two widths (d 0.8728 m; b 0.315 and 0.215 m) on wet clay, 4 kN."""
    narrow = RigidWheel.from_diameter(0.8728, 0.215)
    return _dp_curves("6.16", "Two widths on wet clay, 4 kN",
                      [("b = 0.315 m", WHEEL1, "Wet Clay 1", 4e3, {}), ("b = 0.215 m", narrow, "Wet Clay 1", 4e3, {})],
                      plate, segments)


def fig_6_17(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Drawbar pull of Wheels 1–3 (as rigid wheels) on wet clay, 4 kN."""
    return _dp_curves("6.17", "Three tyres as rigid wheels on wet clay, 4 kN",
                      [(w.name, w, "Wet Clay 1", 4e3, {}) for w in (WHEEL1, WHEEL2, WHEEL3)], plate, segments)


def fig_6_18(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Drawbar pull of Wheel 3 on loam, clay and sand, 2 kN."""
    return _dp_curves("6.18", "Wheel 3 on three soils, 2 kN",
                      [(s, WHEEL3, s, 2e3, {}) for s in ("Loam", "Wet Clay 1", "Sand 2")], plate, segments)


def fig_6_19(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Total sinkage against slip, b 0.215 m, d 0.8728 m, 4 kN, on moist loam and wet clay."""
    wheel = RigidWheel.from_diameter(0.8728, 0.215)
    return _dp_curves("6.19", "Sinkage, b 0.215 m, d 0.8728 m, 4 kN",
                      [(s, wheel, s, 4e3, {}) for s in ("Loam", "Wet Clay 1")], plate, segments, "dynamic_sinkage")


def _lateral(number: str, title: str, cases: list[tuple[str, str, float]], plate: str, segments: int) -> FigureData:
    curves = []
    for label, soil, load in cases:
        res = solve(WHEEL3, get_soil(soil), load, 0.2, np.radians(ANGLES_DEG), plate=plate, segments=segments)
        curves.append(Curve(label, ANGLES_DEG, res.lateral_force))
    return FigureData(number, title + f" ({plate} plates)", "slip_angle_deg", "lateral_force_N", curves)


def fig_6_20(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Lateral force against slip angle, Wheel 3 on three soils, slip 0.2, 2 kN."""
    return _lateral("6.20", "Lateral force, Wheel 3, slip 0.2, 2 kN",
                    [(s, s, 2e3) for s in ("Loam", "Wet Clay 1", "Sand 2")], plate, segments)


def fig_6_21(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Lateral force against slip angle, Wheel 3 on clay, slip 0.2, several loads."""
    return _lateral("6.21", "Lateral force, Wheel 3 on wet clay, slip 0.2",
                    [(f"{w / 1e3:g} kN", "Wet Clay 1", w) for w in (1e3, 2e3, 3e3)], plate, segments)


def fig_6_23(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Treadless and treaded (h 0.03 m, v 0.3) Wheel 1 on moist loam, 10 kN."""
    treaded = TreadedWheel(WHEEL1.radius, WHEEL1.width, 0.03, 0.3)
    return _dp_curves("6.23", "Slick and treaded wheel on moist loam, 10 kN",
                      [("slick", WHEEL1, "Loam", 1e4, {}), ("treaded h 0.03 m, v 0.3", treaded, "Loam", 1e4, {})],
                      plate, segments)


def fig_6_24(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Treaded Wheel 1 (h 0.03 m) with void ratios 0.1 … 0.5 on moist loam, 10 kN."""
    return _dp_curves("6.24", "Void ratio on moist loam, 10 kN",
                      [(f"v = {v:g}", TreadedWheel(WHEEL1.radius, WHEEL1.width, 0.03, v), "Loam", 1e4, {})
                       for v in (0.1, 0.2, 0.3, 0.4, 0.5)], plate, segments)


# ------------------------------------------------------------------------------------------- pneumatic, multi-pass
def _tyre(wheel: RigidWheel, stiffness: float) -> PneumaticTyre:
    return PneumaticTyre(wheel.radius, wheel.width, stiffness, name=wheel.name)


def fig_6_26(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Pneumatic Wheel 3 at high, moderate and low inflation (Cz 1e7, 3e5, 1e5 N/m) on moist loam, 4 kN."""
    return _dp_curves("6.26", "Pneumatic Wheel 3 on moist loam, 4 kN",
                      [(f"Cz = {cz:.0e} N/m", _tyre(WHEEL3, cz), "Loam", 4e3, {}) for cz in (1e7, 3e5, 1e5)],
                      plate, segments)


def fig_6_27(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Wheel 1 at high inflation (Cz 1e7 N/m) and Wheel 3 at low inflation (1e5 N/m) on moist loam, 4 kN."""
    return _dp_curves("6.27", "Two pneumatic tyres on moist loam, 4 kN",
                      [("Wheel 1, Cz 1e7 N/m", _tyre(WHEEL1, 1e7), "Loam", 4e3, {}),
                       ("Wheel 3, Cz 1e5 N/m", _tyre(WHEEL3, 1e5), "Loam", 4e3, {})], plate, segments)


def fig_6_29(plate: str = "segment", segments: int = 1000) -> FigureData:
    """Front and rear Wheel 1 in one rut on wet clay (22 % moisture), 4 kN (multi-pass, thesis §6.5)."""
    slips = SLIPS[SLIPS >= 0.0]
    front, rear = multipass(WHEEL1, get_soil("Wet Clay 1"), 4e3, slips, passes=2, plate=plate, segments=segments)
    k = int(np.argmin(np.abs(slips - 0.2)))
    note = f"slip 0.2: front {front.drawbar_pull[k]:.0f} N, rear {rear.drawbar_pull[k]:.0f} N"
    return FigureData("6.29", f"Front and rear wheel on wet clay, 4 kN ({plate} plates)", "slip", "drawbar_pull_N",
                      [Curve("front", slips, front.drawbar_pull), Curve("rear", slips, rear.drawbar_pull)], [note])


#: Every analytic figure of thesis chapter 6, by number.
FIGURES: dict[str, Callable[..., FigureData]] = {
    "6.5": fig_6_5, "6.6": fig_6_6, "6.7": fig_6_7, "6.9": fig_6_9, "6.15": fig_6_15, "6.16": fig_6_16,
    "6.17": fig_6_17, "6.18": fig_6_18, "6.19": fig_6_19, "6.20": fig_6_20, "6.21": fig_6_21, "6.23": fig_6_23,
    "6.24": fig_6_24, "6.26": fig_6_26, "6.27": fig_6_27, "6.29": fig_6_29,
}


def draw(data: FigureData) -> Any:
    """A matplotlib figure of ``data`` (Agg backend)."""
    fig, ax = new_figure(f"Fig {data.number}: {data.title}", data.x_name.replace("_", " "),
                         data.y_name.replace("_", " "))
    for c in data.curves:
        ax.plot(c.x, c.y, label=c.label)
    ax.legend(fontsize=8)
    if data.notes:
        ax.text(0.02, 0.02, "\n".join(data.notes), transform=ax.transAxes, fontsize=7)
    fig.tight_layout()
    return fig


def write(data: FigureData, out_dir: Path) -> tuple[Path, Path]:
    """Write ``fig_<number>.png`` and ``fig_<number>.csv`` into ``out_dir``; returns both paths."""
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    stem = "fig_" + data.number.replace(".", "_")
    png, table = out_dir / f"{stem}.png", out_dir / f"{stem}.csv"
    fig = draw(data)
    fig.savefig(png, dpi=110, bbox_inches="tight")
    plt.close(fig)
    write_csv(table, data.columns())
    return png, table


def generate(out_dir: Path, numbers: list[str] | None = None, *, plate: str = "segment",
             segments: int = 1000) -> list[Path]:
    """Compute and write the chosen figures (all by default); returns the written paths."""
    from ..errors import ParameterError

    numbers = list(FIGURES) if numbers is None else numbers
    unknown = [n for n in numbers if n not in FIGURES]
    if unknown:
        raise ParameterError("figure", unknown, f"figure numbers among {', '.join(FIGURES)}")
    paths: list[Path] = []
    for number in numbers:
        paths += write(FIGURES[number](plate=plate, segments=segments), Path(out_dir))
    return paths
