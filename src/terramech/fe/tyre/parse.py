"""Reading CalculiX results: eigenvalue tables of ``.dat`` files and nodal blocks of ``.frd`` files.

Formats (CalculiX 2.20): a cyclic-symmetry eigenvalue line has 6 columns, ``diameter, mode, eigenvalue,
omega [rad/s], frequency [Hz], imaginary part``, and each frequency of a pair of repeated roots is listed twice.
An ``.frd`` nodal block starts ``-4  NAME``, its records are ``-1`` + node number (10 characters) + values of
12 characters each, and ``-3`` ends it; a frequency step's ``DISP`` (real part) and ``DISPI`` (imaginary part)
blocks follow a ``100CL`` header whose fourth field is the frequency.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import TerramechError

_FLOAT = r"[-+]?\d*\.\d+(?:[EeDd][-+]?\d+)?"
_EIG_CYCLIC = re.compile(rf"^\s*(\d+)\s+(\d+)\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s*$")
_EIG_PLAIN = re.compile(rf"^\s*(\d+)\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s*$")


class ResultFormatError(TerramechError):
    """A CalculiX result file lacks what was expected (wrong analysis, truncated file)."""


@dataclass(frozen=True)
class EigenTable:
    """Eigenvalues of one run: nodal diameter, mode number and frequency [Hz] per line."""

    diameter: np.ndarray
    mode: np.ndarray
    frequency: np.ndarray


def read_eigenvalues(dat: Path | str) -> EigenTable:
    """Parse the ``E I G E N V A L U E   O U T P U T`` table of a ``.dat`` file (cyclic or plain)."""
    text = Path(dat).read_text(errors="replace")
    start = text.find("E I G E N V A L U E   O U T P U T")
    if start < 0:
        raise ResultFormatError(f"{dat}: no eigenvalue output (was it a *FREQUENCY step?)")
    diam, mode, freq = [], [], []
    for line in text[start:].splitlines()[1:]:
        m = _EIG_CYCLIC.match(line)
        if m:
            diam.append(int(m.group(1)))
            mode.append(int(m.group(2)))
            freq.append(float(m.group(5)))
            continue
        m = _EIG_PLAIN.match(line)
        if m:
            diam.append(0)
            mode.append(int(m.group(1)))
            freq.append(float(m.group(4)))
            continue
        if diam and ("P A R T I C I P" in line or "E F F E C T" in line):
            break
    if not freq:
        raise ResultFormatError(f"{dat}: the eigenvalue table is empty")
    return EigenTable(np.array(diam), np.array(mode), np.array(freq))


@dataclass(frozen=True)
class NodalBlock:
    """One ``.frd`` nodal result block: name (``DISP``, ``DISPI``, ``FORC``…), step header values and data."""

    name: str
    step: int
    value: float  #: frequency [Hz] of a modal block, time of a static one
    nodes: np.ndarray  #: (n,) node numbers
    data: np.ndarray  #: (n, n_components)


def read_frd_blocks(frd: Path | str, names: tuple[str, ...] | None = None) -> list[NodalBlock]:
    """All nodal result blocks of an ``.frd`` file (optionally only those named in ``names``)."""
    blocks: list[NodalBlock] = []
    step, value = 0, float("nan")
    lines = Path(frd).read_text(errors="replace").splitlines()
    k = 0
    while k < len(lines):
        line = lines[k]
        if line.startswith("  100C"):
            parts = line[5:].split()
            value = float(parts[2]) if len(parts) > 2 else float("nan")
            step += 1
        elif line.startswith(" -4"):
            name = line[3:].split()[0]
            k += 1
            while k < len(lines) and lines[k].startswith(" -5"):
                k += 1
            ids, rows = [], []
            while k < len(lines) and lines[k].startswith(" -1"):
                rec = lines[k]
                ids.append(int(rec[3:13]))
                body = rec[13:]
                rows.append([float(body[p:p + 12]) for p in range(0, len(body.rstrip()), 12)])
                k += 1
            if names is None or name in names:
                width = min(len(r) for r in rows) if rows else 0
                blocks.append(NodalBlock(name, step, value, np.array(ids, dtype=int),
                                         np.array([r[:width] for r in rows])))
            continue
        k += 1
    return blocks


def nodal_array(block: NodalBlock, n_nodes: int) -> np.ndarray:
    """Scatter a block's data into an (n_nodes, n_components) array indexed by node number − 1 (0 where absent)."""
    out = np.zeros((n_nodes, block.data.shape[1]))
    out[block.nodes - 1] = block.data
    return out
