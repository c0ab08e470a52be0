"""Tables as files: CSV with unit-carrying column names, and JSON-ready conversion of NumPy data."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np


def write_csv(path: str | Path, columns: Mapping[str, Sequence[float]]) -> None:
    """Write equal-length columns to ``path`` with their names (which carry units) as the header."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    rows = zip(*(np.asarray(columns[n]).tolist() for n in names))
    with open(path, "w", newline="") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(names)
        for row in rows:
            writer.writerow([f"{v:.10g}" if isinstance(v, float) else v for v in row])


def to_jsonable(obj: Any) -> Any:
    """NumPy arrays and scalars → lists and floats, recursively; NaN and ±inf → ``None``.

    JSON has no NaN or Infinity (``json.dumps`` would write the non-standard tokens ``NaN``/``Infinity``, which
    strict parsers refuse), so a value that is not a finite number, e.g. the infinite standard error of an
    unidentifiable parameter, becomes ``null``.
    """
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind == "f" and not np.isfinite(obj).all():
            return to_jsonable(obj.astype(object))
        return [to_jsonable(v) for v in obj] if obj.dtype == object else obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, Mapping):
        return {k: to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    return obj
