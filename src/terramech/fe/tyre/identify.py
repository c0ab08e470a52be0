"""Identification of the tyre's structure from its natural frequencies (thesis §4.4, Eq 4.2, Tables 4.1–4.2).

Design variables (thesis Table 4.1): belt rebar area ∈ [1e-7, 1e-5] m², carcass rebar area ∈ [1e-8, 1e-5] m²,
Mooney-Rivlin C10 ∈ [1e5, 1e7] Pa.  Objective (Eq 4.2): sqrt(Σ (f_i − f_i,target)²) over the 16 frequencies of
Table 4.2, each target matched to the computed mode of the same label [c, m] and family (not by order).  SciPy's
SLSQP (the thesis used MATLAB fmincon's SQP) works on y = log10(x / x0) / 0.1 (tenth-of-a-decade units, bounds
mapped accordingly) and on the objective divided by its starting value, so that its first quasi-Newton step (the
negative gradient) changes a variable by tens of percent instead of jumping to a bound (with half-decade units
the first step took C10 from 1e6 to its bound 1e5, where the inflation diverged); the gradient is a forward
difference.  An evaluation whose ccx run fails (e.g. an inflation that diverges for a very soft rubber) is
logged as failed and returns 3 × the starting objective, so that SLSQP's line search steps back instead of the
identification stopping.  Every objective evaluation (one modal analysis, one ccx job per diameter) is logged
with its parameters, frequencies and objective.
"""

from __future__ import annotations

import csv
import json
import time
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Callable

import numpy as np
from scipy.optimize import minimize

from ...errors import ParameterError
from .ccx import CcxFailedError
from .modal import ModalResult, modal_analysis
from .model import TyreModel

#: thesis Table 4.1 bounds of (belt area [m²], carcass area [m²], C10 [Pa])
BOUNDS = ((1e-7, 1e-5), (1e-8, 1e-5), (1e5, 1e7))
#: thesis Table 4.2 initial model (belt area, carcass area, C10)
THESIS_INITIAL = (2.11868e-7, 4.20835e-7, 1e6)
#: thesis Table 4.2 optimised model
THESIS_OPTIMISED = (3.64826e-7, 8.01133e-8, 1e6 + 0.01489)
VARIABLES = ("belt_area", "carcass_area", "c10")
#: decades per unit of the optimiser's variables
DECADE_SCALE = 0.1
#: objective of a failed evaluation, in units of the starting objective
FAILED_OBJECTIVE_FACTOR = 3.0


@dataclass(frozen=True)
class Targets:
    """Thesis Table 4.2 target frequencies (Wheeler et al. 2005) with labels, read from the package data file."""

    c: np.ndarray
    m: np.ndarray
    family: tuple[str, ...]
    frequency: np.ndarray  #: [Hz]
    thesis_initial: np.ndarray  #: [Hz]
    thesis_optimised: np.ndarray  #: [Hz]

    @property
    def diameters(self) -> list[int]:
        """The nodal diameters the targets need."""
        return sorted(set(int(c) for c in self.c))


def table_4_2() -> Targets:
    """Load ``data/thesis_table_4_2.csv`` (16 rows, pairs listed twice as in the thesis)."""
    text = resources.files(__package__).joinpath("data/thesis_table_4_2.csv").read_text()
    rows = list(csv.DictReader(line for line in text.splitlines() if not line.startswith("#")))
    return Targets(c=np.array([int(r["c"]) for r in rows]), m=np.array([int(r["m"]) for r in rows]),
                   family=tuple(r["family"] for r in rows),
                   frequency=np.array([float(r["target_Hz"]) for r in rows]),
                   thesis_initial=np.array([float(r["thesis_initial_Hz"]) for r in rows]),
                   thesis_optimised=np.array([float(r["thesis_optimised_Hz"]) for r in rows]))


def matched_frequencies(result: ModalResult, targets: Targets) -> np.ndarray:
    """The computed frequency [Hz] for each target row, matched by [c, m] and family.

    When no mode carries the label (e.g. a mode left above the modes asked for), the lowest mode of the same c
    and family stands in; when there is none either, a ParameterError says so.
    """
    out = np.empty(len(targets.frequency))
    for k, (c, m, fam) in enumerate(zip(targets.c, targets.m, targets.family)):
        mode = result.find(int(c), int(m), fam)
        if mode is None:
            same = [md for md in result.modes if md.c == c and md.family == fam]
            if not same:
                raise ParameterError("modes", f"no {fam} mode with c = {c}",
                                     "more modes per diameter (n_modes) or the diameter in the analysis")
            mode = same[0]
        out[k] = mode.frequency
    return out


def objective(frequencies: np.ndarray, targets: Targets) -> float:
    """Thesis Eq 4.2: sqrt(Σ (f_num − f_target)²) [Hz]."""
    return float(np.sqrt(np.sum((np.asarray(frequencies) - targets.frequency) ** 2)))


@dataclass(frozen=True)
class Evaluation:
    """One logged objective evaluation."""

    index: int
    belt_area: float  #: [m²]
    carcass_area: float  #: [m²]
    c10: float  #: [Pa]
    objective: float  #: [Hz]
    frequencies: tuple[float, ...]  #: matched to Table 4.2's rows [Hz]
    labels: tuple[str, ...]  #: computed labels of the first 16 roots, for the record
    wall_time: float  #: [s]
    failed: str = ""  #: the ccx error of a failed evaluation (its objective is then a penalty), else ""


@dataclass(frozen=True)
class IdentificationResult:
    """The SLSQP identification: best point, its frequencies, the history and the optimiser's message."""

    initial: Evaluation
    best: Evaluation
    history: tuple[Evaluation, ...]
    message: str
    wall_time: float  #: total [s]
    targets: Targets = field(repr=False)

    def table(self) -> dict[str, list]:
        """Columns laid out like thesis Table 4.2 (rows: design variables, f1…f16, objective, evaluations)."""
        names = ["A_belt (m^2)", "A_carcass (m^2)", "C10 (Pa)"]
        rows = names + [f"f{k + 1} [{c},{m}] {fam} (Hz)" for k, (c, m, fam) in
                        enumerate(zip(self.targets.c, self.targets.m, self.targets.family))]
        rows += ["Min. value of obj. function (Hz)", "Number of obj. function evaluations"]
        ini = [self.initial.belt_area, self.initial.carcass_area, self.initial.c10, *self.initial.frequencies]
        best = [self.best.belt_area, self.best.carcass_area, self.best.c10, *self.best.frequencies]
        target = [float("nan")] * 3 + list(self.targets.frequency)
        dev = [float("nan")] * 3 + list(100 * np.abs(np.array(self.best.frequencies) / self.targets.frequency - 1))
        ini += [self.initial.objective, float("nan")]
        best += [self.best.objective, float(len(self.history))]
        target += [float("nan"), float("nan")]
        dev += [float("nan"), float("nan")]
        return {"quantity": rows, "initial": ini, "optimised": best, "target_wheeler2005": target,
                "deviation_percent": dev}


class _BudgetExhausted(Exception):
    pass


def identify(model: TyreModel, run_dir: Path | str, pressure: float = 240e3, x0: tuple = THESIS_INITIAL,
             max_evaluations: int = 40, workers: int = 1, n_modes: int = 6, fd_step: float = 0.1,
             ftol: float = 1e-4, progress: Callable[[Evaluation], None] | None = None) -> IdentificationResult:
    """Identify (belt area, carcass area, C10) by SLSQP against thesis Table 4.2 (module docstring).

    Parameters
    ----------
    model : TyreModel
        Section, mesh and the fixed material data; its three design variables are replaced.
    run_dir : path
        Folder for the evaluations (``eval_000/c0`` …) and the log ``evaluations.csv``.
    pressure : float
        Inflation pressure [Pa] (thesis: 240 kPa).
    x0 : tuple
        Starting (belt area [m²], carcass area [m²], C10 [Pa]) (thesis Table 4.2 initial model).
    max_evaluations : int
        Objective evaluations allowed (each is one modal analysis; the gradient's count too).
    fd_step : float
        Forward-difference step in the scaled variables (tenth-of-a-decade units: 0.1 is a 2.3 % change).
    ftol : float
        SLSQP's tolerance on the change of the scaled objective (objective / starting objective).
    """
    targets = table_4_2()
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    for name, v, (a, b) in zip(VARIABLES, x0, BOUNDS):
        if not a <= v <= b:
            raise ParameterError(name, v, f"within the thesis Table 4.1 bounds [{a:g}, {b:g}]")
    log_x0 = np.log10(np.asarray(x0, dtype=float))
    y_bounds = [((np.log10(a) - lx) / DECADE_SCALE, (np.log10(b) - lx) / DECADE_SCALE)
                for (a, b), lx in zip(BOUNDS, log_x0)]
    y_lo, y_hi = np.array(y_bounds).T
    to_phys = lambda y: 10 ** (log_x0 + np.clip(y, y_lo, y_hi) * DECADE_SCALE)  # noqa: E731
    cache: dict[tuple, Evaluation] = {}
    history: list[Evaluation] = []
    log_path = run_dir / "evaluations.csv"
    start = time.perf_counter()

    def evaluate(y: np.ndarray) -> Evaluation:
        key = tuple(np.round(y, 12))
        if key in cache:
            return cache[key]
        if len(history) >= max_evaluations:
            raise _BudgetExhausted
        belt, carcass, c10 = to_phys(np.asarray(y))
        trial = model.with_materials(belt_area=float(belt), carcass_area=float(carcass), c10=float(c10))
        t0 = time.perf_counter()
        try:
            res = modal_analysis(trial, pressure, run_dir / f"eval_{len(history):03d}", diameters=targets.diameters,
                                 n_modes=n_modes, workers=workers)
        except CcxFailedError as exc:
            if not history:
                raise
            ev = Evaluation(index=len(history), belt_area=float(belt), carcass_area=float(carcass), c10=float(c10),
                            objective=FAILED_OBJECTIVE_FACTOR * history[0].objective,
                            frequencies=tuple([float("nan")] * len(targets.frequency)), labels=(),
                            wall_time=time.perf_counter() - t0, failed=str(exc).splitlines()[0])
        else:
            freqs = matched_frequencies(res, targets)
            ev = Evaluation(index=len(history), belt_area=float(belt), carcass_area=float(carcass), c10=float(c10),
                            objective=objective(freqs, targets), frequencies=tuple(float(f) for f in freqs),
                            labels=tuple(f"{md.label}{md.family[0]}" for md in res.first(16)),
                            wall_time=time.perf_counter() - t0)
        cache[key] = ev
        history.append(ev)
        _append_log(log_path, ev)
        if progress:
            progress(ev)
        return ev

    scale: list[float] = []

    def fun(y: np.ndarray) -> float:
        value = evaluate(y).objective
        if not scale:
            scale.append(max(value, 1e-9))
        return value / scale[0]

    def jac(y: np.ndarray) -> np.ndarray:
        f0 = fun(y)
        g = np.zeros_like(y)
        for k in range(len(y)):
            step = fd_step if y[k] + fd_step <= y_hi[k] else -fd_step
            yk = np.array(y, dtype=float)
            yk[k] += step
            g[k] = (fun(yk) - f0) / step
        return g

    y0 = np.zeros(3)
    message = ""
    try:
        res = minimize(fun, y0, jac=jac, method="SLSQP", bounds=y_bounds,
                       options={"maxiter": max_evaluations, "ftol": ftol})
        message = str(res.message)
    except _BudgetExhausted:
        message = f"stopped: the budget of {max_evaluations} objective evaluations was used"
    best = min((e for e in history if not e.failed), key=lambda e: e.objective)
    return IdentificationResult(initial=history[0], best=best, history=tuple(history), message=message,
                                wall_time=time.perf_counter() - start, targets=targets)


def _append_log(path: Path, ev: Evaluation) -> None:
    new = not path.exists()
    with open(path, "a", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        if new:
            w.writerow(["evaluation", "belt_area_m2", "carcass_area_m2", "c10_Pa", "objective_Hz", "wall_time_s"]
                       + [f"f{k + 1}_Hz" for k in range(len(ev.frequencies))] + ["first16_labels", "failed"])
        w.writerow([ev.index, f"{ev.belt_area:.6e}", f"{ev.carcass_area:.6e}", f"{ev.c10:.6e}",
                    f"{ev.objective:.4f}", f"{ev.wall_time:.2f}"] + [f"{f:.3f}" for f in ev.frequencies]
                   + [" ".join(ev.labels), ev.failed])


def result_json(result: IdentificationResult) -> str:
    """The identification as JSON (table, history, message, wall time)."""
    return json.dumps({"table": result.table(), "message": result.message, "wall_time_s": result.wall_time,
                       "evaluations": len(result.history),
                       "history": [ev.__dict__ for ev in result.history]}, default=float)
