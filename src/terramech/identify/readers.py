"""Test data in: plate pressure–sinkage curves and shear stress–displacement curves from CSV files.

File format (one header line, then numbers; ``#`` starts a comment line, blank lines are skipped)::

    # any comment
    sinkage_mm,pressure_kPa,plate_width_m,plate_length_m
    0.0,0.0,0.15,0.3048
    5.0,41.2,0.15,0.3048
    ...

Each column is named ``<quantity>_<unit>``; the unit is any symbol of :data:`terramech.units.UNITS` of the
quantity's kind (``sinkage_m``, ``sinkage_cm``, ``pressure_Pa``, ``pressure_MPa``, ``pressure_psi`` ...).
Recognised quantities (aliases in brackets):

=================  ===========  =======================================================================
quantity           kind         meaning
=================  ===========  =======================================================================
sinkage (z)        length       plate sinkage (independent variable of a plate test)
pressure (p)       pressure     mean plate pressure; or give ``load`` [force] and the plate size
load (force)       force        plate load, converted to pressure = load / (width·length)
plate_width (b)    length       plate width (smaller side is taken as B whatever the order)
plate_length       length       plate length
plate_diameter     length       circular plate: Bekker's b is its radius (the LSA law needs a rectangle)
displacement (j)   length       shear displacement (independent variable of a shear test)
shear_stress (tau) pressure     shear stress
normal_pressure    pressure     normal pressure on the shear plate/ring (``normal_stress``, ``sigma``)
curve (test)       label        optional name that separates curves
=================  ===========  =======================================================================

Columns with other names (time, reaction force ...) are skipped; a missing required column is reported together
with the skipped names, so a misspelt header is easy to spot.  Several curves per file: rows are grouped into curves by the plate-size (or normal-pressure) columns and the
optional ``curve`` label, in order of first appearance.  Within a curve the independent variable (sinkage or
shear displacement) must increase strictly; no value may be negative or NaN.  Rows with zero sinkage or zero
displacement are kept in the curve (they are the origin) but carry no information for a fit.  Every error names
the file and the line.  The virtual bevameter of the finite-element workflow writes
``sinkage_m,pressure_Pa,plate_width_m,plate_length_m``, which this reader takes as it is, except a plane-strain
strip (``plate_length_m = inf``): the LSA law has no strip limit, so that is refused with the reason
(:data:`STRIP_REFUSED`).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from ..errors import TerramechError
from ..units import UNITS, known_units


class DataFileError(TerramechError):
    """A test-data file cannot be used.  ``path`` and ``line`` (1-based, 0 when not one line) say where."""

    def __init__(self, path: str | Path, line: int, message: str) -> None:
        self.path, self.line, self.reason = str(path), line, message
        where = f"{path}, line {line}" if line else f"{path}"
        super().__init__(f"{where}: {message}")


#: plate shapes a curve may have ("circle": width = length = diameter)
PLATE_SHAPES = ("rectangle", "circle")

#: Why a strip (plate length = inf, e.g. a plane-strain virtual bevameter) is refused.
STRIP_REFUSED = ("plate length inf (a plane-strain strip): the LSA law has no strip limit, since its rigid-plate "
                 "factor ω grows as ln(2L/B) without bound (design note §3), so a strip curve cannot be fitted; "
                 "run the virtual bevameter on the true rectangle (terramech fe plate --geometry 3d)")


@dataclass(frozen=True, eq=False)
class PlateCurve:
    """A plate pressure–sinkage curve (SI units).

    Parameters
    ----------
    sinkage : array
        Plate sinkage z [m], strictly increasing, ``z >= 0``.
    pressure : array
        Mean plate pressure p [Pa], ``p >= 0``.
    width, length : float
        Plate sides [m]; ``width <= length`` after construction (the sides are sorted).  A circular plate has
        ``shape = "circle"`` and ``width = length = diameter``.
    shape : str
        ``"rectangle"`` or ``"circle"``.
    label : str
        Name of the curve (file and plate size by default).
    lines : tuple of int
        File line of each point (for messages); empty for curves built in code.
    """

    sinkage: np.ndarray
    pressure: np.ndarray
    width: float
    length: float
    shape: str = "rectangle"
    label: str = ""
    lines: tuple[int, ...] = field(default=())

    def __post_init__(self) -> None:
        z = np.asarray(self.sinkage, dtype=float)
        p = np.asarray(self.pressure, dtype=float)
        object.__setattr__(self, "sinkage", z)
        object.__setattr__(self, "pressure", p)
        b, ell = sorted((float(self.width), float(self.length)))
        object.__setattr__(self, "width", b)
        object.__setattr__(self, "length", ell)
        if self.shape not in PLATE_SHAPES:
            raise DataFileError(self.label or "plate curve", 0, f"plate shape {self.shape!r}: expected one of "
                                f"{', '.join(repr(x) for x in PLATE_SHAPES)}")
        _check_curve(self.label or "plate curve", z, p, ("sinkage", "pressure"), self.lines)
        if not (b > 0 and math.isfinite(ell)):
            strip = f"; {STRIP_REFUSED}" if b > 0 and ell == math.inf else ""
            raise DataFileError(self.label or "plate curve", self.lines[0] if self.lines else 0,
                                f"plate size {b} x {ell} m: expected positive, finite sides{strip}")

    @property
    def bekker_width(self) -> float:
        """Bekker's b [m]: the smaller side of a rectangle, the radius of a circle (thesis Eq 2.6)."""
        return 0.5 * self.width if self.shape == "circle" else self.width


@dataclass(frozen=True, eq=False)
class ShearCurve:
    """A shear stress – shear displacement curve at one normal pressure (SI units).

    Parameters
    ----------
    displacement : array
        Shear displacement j [m], strictly increasing, ``j >= 0``.
    shear_stress : array
        Shear stress τ [Pa], ``τ >= 0``.
    normal_pressure : float
        Normal pressure p on the shear plate [Pa], ``p >= 0``.
    label, lines
        As :class:`PlateCurve`.
    """

    displacement: np.ndarray
    shear_stress: np.ndarray
    normal_pressure: float
    label: str = ""
    lines: tuple[int, ...] = field(default=())

    def __post_init__(self) -> None:
        j = np.asarray(self.displacement, dtype=float)
        t = np.asarray(self.shear_stress, dtype=float)
        object.__setattr__(self, "displacement", j)
        object.__setattr__(self, "shear_stress", t)
        object.__setattr__(self, "normal_pressure", float(self.normal_pressure))
        _check_curve(self.label or "shear curve", j, t, ("displacement", "shear_stress"), self.lines)
        if not (self.normal_pressure >= 0 and math.isfinite(self.normal_pressure)):
            raise DataFileError(self.label or "shear curve", self.lines[0] if self.lines else 0,
                                f"normal pressure {self.normal_pressure} Pa: expected a finite value >= 0")


def _check_curve(label: str, x: np.ndarray, y: np.ndarray, names: tuple[str, str], lines: Sequence[int]) -> None:
    def line(i: int) -> int:
        return lines[i] if i < len(lines) else 0

    if x.ndim != 1 or x.shape != y.shape:
        raise DataFileError(label, 0, f"{names[0]} and {names[1]} must be 1-D arrays of equal length, got "
                                      f"shapes {x.shape} and {y.shape}")
    if x.size < 2:
        raise DataFileError(label, line(0), f"a curve needs at least 2 points, got {x.size}")
    for arr, name in ((x, names[0]), (y, names[1])):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise DataFileError(label, line(bad[0]), f"{name} is {arr[bad[0]]}: expected a finite number")
        bad = np.flatnonzero(arr < 0)
        if bad.size:
            raise DataFileError(label, line(bad[0]), f"{name} is {arr[bad[0]]:g} (SI): expected a value >= 0")
    bad = np.flatnonzero(np.diff(x) <= 0)
    if bad.size:
        i = bad[0] + 1
        raise DataFileError(label, line(i), f"{names[0]} {x[i]:g} does not increase (previous point "
                                            f"{x[i - 1]:g}, SI): a curve's {names[0]} must increase strictly; "
                                            "start a new curve with a different plate size or 'curve' label")


# quantity name -> (kind, aliases)
_QUANTITIES: dict[str, tuple[str, tuple[str, ...]]] = {
    "sinkage": ("length", ("sinkage", "z")),
    "pressure": ("pressure", ("pressure", "p")),
    "load": ("force", ("load", "force")),
    "plate_width": ("length", ("plate_width", "width", "b")),
    "plate_length": ("length", ("plate_length", "length")),
    "plate_diameter": ("length", ("plate_diameter", "diameter")),
    "displacement": ("length", ("displacement", "shear_displacement", "j")),
    "shear_stress": ("pressure", ("shear_stress", "tau")),
    "normal_pressure": ("pressure", ("normal_pressure", "normal_stress", "sigma")),
}
_LABELS = ("curve", "test", "label")


@dataclass(frozen=True)
class _Column:
    quantity: str
    factor: float  # to SI
    index: int
    header: str  # the column name as written in the file


def _parse_header(path: Path, line_no: int, header: list[str]
                  ) -> tuple[dict[str, _Column], int | None, list[str]]:
    columns: dict[str, _Column] = {}
    label_index = None
    ignored: list[str] = []
    alias = {a: q for q, (_, aliases) in _QUANTITIES.items() for a in aliases}
    for index, raw in enumerate(header):
        name = raw.strip()
        if name.lower() in _LABELS:
            label_index = index
            continue
        quantity = unit = None
        # the unit is what follows the last underscore that leaves a known quantity in front
        for cut in [i for i, ch in enumerate(name) if ch == "_"][::-1]:
            head, tail = name[:cut].lower(), name[cut + 1:]
            if head in alias:
                quantity, unit = alias[head], tail
                break
        if quantity is None:
            if name.lower() in alias:
                kind = _QUANTITIES[alias[name.lower()]][0]
                raise DataFileError(path, line_no, f"column {name!r} has no unit: name it {name}_<unit>, e.g. "
                                                   f"{name}_{known_units(kind)[0]}")
            ignored.append(name)  # extra columns (time, reaction force ...) are allowed and skipped
            continue
        kind = _QUANTITIES[quantity][0]
        if unit not in UNITS or UNITS[unit][0] != kind:
            raise DataFileError(path, line_no, f"column {name!r}: unknown {kind} unit {unit!r}; known units: "
                                               f"{', '.join(known_units(kind))}")
        if quantity in columns:
            raise DataFileError(path, line_no, f"column {name!r}: {quantity} is given twice")
        columns[quantity] = _Column(quantity, UNITS[unit][1], index, name)
    return columns, label_index, ignored


def _read_rows(path: str | Path) -> tuple[Path, int, dict[str, _Column], int | None, list[tuple[int, list[str]]],
                                         str]:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise DataFileError(path, 0, f"cannot be read ({exc.strerror or exc})") from None
    header = None
    header_line = 0
    rows: list[tuple[int, list[str]]] = []
    for line_no, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        cells = next(csv.reader([line]))
        if header is None:
            header, header_line = cells, line_no
            continue
        if len(cells) != len(header):
            raise DataFileError(path, line_no, f"{len(cells)} values, but the header (line {header_line}) names "
                                               f"{len(header)} columns")
        rows.append((line_no, cells))
    if header is None:
        raise DataFileError(path, 0, "is empty: expected a header line naming the columns with units, e.g. "
                                     "sinkage_mm,pressure_kPa")
    columns, label_index, ignored = _parse_header(path, header_line, header)
    if not rows:
        raise DataFileError(path, header_line, "has a header but no data rows")
    known = ", ".join(f"{q}_<unit>" for q in _QUANTITIES)
    hint = (f" (columns not understood and skipped: {', '.join(repr(n) for n in ignored)}; known: {known})"
            if ignored else "")
    return path, header_line, columns, label_index, rows, hint


def _number(path: Path, line_no: int, text: str, column: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise DataFileError(path, line_no, f"{column} = {text.strip()!r} is not a number") from None
    if not math.isfinite(value):
        raise DataFileError(path, line_no, f"{column} is {text.strip()!r}: expected a finite number")
    if value < 0:
        raise DataFileError(path, line_no, f"{column} = {value:g} is negative: expected a value >= 0")
    return value


def _require(path: Path, line: int, columns: dict[str, _Column], needed: Iterable[str], example: str,
             hint: str) -> None:
    missing = [q for q in needed if q not in columns]
    if missing:
        raise DataFileError(path, line, f"missing column(s) {', '.join(m + '_<unit>' for m in missing)}; "
                                        f"a valid header is e.g. {example}{hint}")


def _group(path: Path, columns: dict[str, _Column], label_index: int | None, rows: list[tuple[int, list[str]]],
           x_name: str, key_names: Sequence[str]) -> list[tuple[tuple, list[int], dict[str, list[float]]]]:
    """Rows → curves keyed by the values of ``key_names`` and the label, in order of first appearance."""
    groups: dict[tuple, tuple[list[int], dict[str, list[float]]]] = {}
    for line_no, cells in rows:
        if "plate_length" in columns and cells[columns["plate_length"].index].strip().lower() in ("inf", "+inf"):
            raise DataFileError(path, line_no, f"{columns['plate_length'].header} = inf: {STRIP_REFUSED}")
        values = {q: _number(path, line_no, cells[c.index], c.header) * c.factor for q, c in columns.items()}
        key = tuple(values[k] for k in key_names if k in values)
        if label_index is not None:
            key = key + (cells[label_index].strip(),)
        lines, data = groups.setdefault(key, ([], {q: [] for q in columns}))
        if data[x_name] and values[x_name] <= data[x_name][-1]:
            raise DataFileError(path, line_no, f"{columns[x_name].header} = {cells[columns[x_name].index].strip()} "
                                               f"does not increase (line {lines[-1]} has {data[x_name][-1]:g} SI): a curve's "
                                               f"{x_name} must increase strictly; start a new curve with a "
                                               "different plate size / normal pressure or a 'curve' label")
        lines.append(line_no)
        for q, v in values.items():
            data[q].append(v)
    return [(key, lines, data) for key, (lines, data) in groups.items()]


def read_plate_curves(path: str | Path, *, width: float | None = None, length: float | None = None,
                      ) -> list[PlateCurve]:
    """Read the pressure–sinkage curves of a plate-load (bevameter) test file.

    Parameters
    ----------
    path : str or Path
        CSV file in the format of this module's docstring.
    width, length : float, optional
        Plate sides [m] for files without plate-size columns (both needed then; a file column wins).

    Returns
    -------
    list of PlateCurve
        One per plate size (and ``curve`` label), in the order they first appear.

    Raises
    ------
    DataFileError
        Missing columns, unknown units, non-numeric, NaN, negative or non-increasing values, naming the line.
    """
    path, header_line, columns, label_index, rows, hint = _read_rows(path)
    example = "sinkage_mm,pressure_kPa,plate_width_m,plate_length_m"
    _require(path, header_line, columns, ["sinkage"], example, hint)
    if "pressure" not in columns and "load" not in columns:
        raise DataFileError(path, header_line, f"missing column pressure_<unit> (or load_<unit>); a valid header "
                                               f"is e.g. {example}{hint}")
    circle = "plate_diameter" in columns
    if not circle and ("plate_width" in columns) != ("plate_length" in columns):
        raise DataFileError(path, header_line, "give both plate_width_<unit> and plate_length_<unit> (or "
                                               "plate_diameter_<unit>)")
    if not circle and "plate_width" not in columns and (width is None or length is None):
        raise DataFileError(path, header_line, "no plate size: add plate_width_<unit>,plate_length_<unit> columns "
                                               "or give the plate size (--width/--length)")
    curves = []
    for key, lines, data in _group(path, columns, label_index, rows, "sinkage",
                                   ("plate_width", "plate_length", "plate_diameter")):
        if circle:
            b = ell = data["plate_diameter"][0]
        elif "plate_width" in data:
            b, ell = data["plate_width"][0], data["plate_length"][0]
        else:
            b, ell = float(width), float(length)
        if not b > 0 or not ell > 0:
            raise DataFileError(path, lines[0], f"plate size {b:g} x {ell:g} m: expected positive sides")
        z = np.array(data["sinkage"])
        if "pressure" in data:
            p = np.array(data["pressure"])
        else:
            area = math.pi * b * b / 4 if circle else b * ell
            p = np.array(data["load"]) / area
        size = f"d = {b:g} m" if circle else f"{min(b, ell):g} x {max(b, ell):g} m"
        label = f"{path.name} [{size}{', ' + key[-1] if label_index is not None else ''}]"
        try:
            curves.append(PlateCurve(z, p, b, ell, "circle" if circle else "rectangle", label, tuple(lines)))
        except DataFileError as exc:
            raise DataFileError(path, exc.line, f"{exc.reason} (curve {size})") from None
    return curves


def read_shear_curves(path: str | Path, *, normal_pressure: float | None = None) -> list[ShearCurve]:
    """Read the shear stress–displacement curves of a shear (shear-box, shear-ring, bevameter) test file.

    Parameters
    ----------
    path : str or Path
        CSV with ``displacement_<unit>``, ``shear_stress_<unit>`` and ``normal_pressure_<unit>`` columns (format
        of this module's docstring).
    normal_pressure : float, optional
        Normal pressure [Pa] for a file with one curve and no normal-pressure column.

    Returns
    -------
    list of ShearCurve
        One per normal pressure (and ``curve`` label), in order of first appearance.
    """
    path, header_line, columns, label_index, rows, hint = _read_rows(path)
    example = "displacement_mm,shear_stress_kPa,normal_pressure_kPa"
    _require(path, header_line, columns, ["displacement", "shear_stress"], example, hint)
    if "normal_pressure" not in columns and normal_pressure is None:
        raise DataFileError(path, header_line, f"missing column normal_pressure_<unit> (or give the normal "
                                               f"pressure); a valid header is e.g. {example}{hint}")
    curves = []
    for key, lines, data in _group(path, columns, label_index, rows, "displacement", ("normal_pressure",)):
        sigma = data["normal_pressure"][0] if "normal_pressure" in data else float(normal_pressure)
        label = f"{path.name} [p = {sigma / 1e3:g} kPa{', ' + key[-1] if label_index is not None else ''}]"
        try:
            curves.append(ShearCurve(np.array(data["displacement"]), np.array(data["shear_stress"]), sigma, label,
                                     tuple(lines)))
        except DataFileError as exc:
            raise DataFileError(path, exc.line, f"{exc.reason} (curve at {sigma:g} Pa)") from None
    return curves


def write_plate_curves(path: str | Path, curves: Sequence[PlateCurve]) -> None:
    """Write curves in the reader's format, SI columns ``sinkage_m,pressure_Pa,plate_width_m,plate_length_m``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(["sinkage_m", "pressure_Pa", "plate_width_m", "plate_length_m"])
        for c in curves:
            for z, p in zip(c.sinkage, c.pressure):
                writer.writerow([f"{z:.10g}", f"{p:.10g}", f"{c.width:.10g}", f"{c.length:.10g}"])


def write_shear_curves(path: str | Path, curves: Sequence[ShearCurve]) -> None:
    """Write curves in the reader's format, SI columns ``displacement_m,shear_stress_Pa,normal_pressure_Pa``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(["displacement_m", "shear_stress_Pa", "normal_pressure_Pa"])
        for c in curves:
            for j, t in zip(c.displacement, c.shear_stress):
                writer.writerow([f"{j:.10g}", f"{t:.10g}", f"{c.normal_pressure:.10g}"])
