"""Running CalculiX's ``ccx``: a timeout, a clear error when it is missing or fails, deck and logs kept.

Each run lives in its own folder (``<run_dir>/<job>.inp``, ``.dat``, ``.frd``, ``.sta``, ``ccx.log``), so that a
run can be inspected and repeated with ``ccx -i <job>`` in that folder.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

from ...errors import ConvergenceError, TerramechError


class CcxNotFoundError(TerramechError):
    """CalculiX's ``ccx`` is not installed (or not on PATH)."""


class CcxFailedError(ConvergenceError):
    """``ccx`` stopped with an error, did not converge, or ran past its time limit."""


#: what to tell a user who lacks ccx
INSTALL_HINT = ("CalculiX's solver `ccx` was not found on PATH; install it (Debian/Ubuntu: `sudo apt-get install "
                "calculix-ccx`; or run scripts/install_ccx.sh) or set TERRAMECH_CCX=/path/to/ccx")


def ccx_executable() -> str:
    """Path of the ``ccx`` executable (``$TERRAMECH_CCX`` or ``ccx`` on PATH); raises CcxNotFoundError."""
    exe = os.environ.get("TERRAMECH_CCX") or shutil.which("ccx")
    if not exe or not Path(exe).exists():
        raise CcxNotFoundError(INSTALL_HINT)
    return exe


def ccx_available() -> bool:
    """True when ``ccx`` can be run."""
    try:
        ccx_executable()
    except CcxNotFoundError:
        return False
    return True


@dataclass(frozen=True)
class CcxRun:
    """A finished ccx run: the folder, the job name and the wall time [s]."""

    folder: Path
    job: str
    wall_time: float

    def path(self, ext: str) -> Path:
        """Path of the run's file with extension ``ext`` (``"dat"``, ``"frd"``, ``"inp"``, ``"sta"``)."""
        return self.folder / f"{self.job}.{ext}"


def run_ccx(deck: str, folder: Path | str, job: str = "tyre", timeout: float = 600.0, threads: int = 1) -> CcxRun:
    """Write ``deck`` to ``folder/job.inp`` and run ``ccx -i job`` there.

    Parameters
    ----------
    deck : str
        The input deck.
    folder : path
        Run folder (created; files of a previous run of the same job are overwritten).
    timeout : float
        Wall-clock limit [s].
    threads : int
        Solver threads (``OMP_NUM_THREADS``; keep 1 when jobs run in a pool).

    Raises
    ------
    CcxNotFoundError
        ``ccx`` is not installed.
    CcxFailedError
        ccx returned an error, printed ``*ERROR``, did not finish the job, or ran past ``timeout``; the message
        names the run folder and quotes the end of the log.
    """
    exe = ccx_executable()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{job}.inp").write_text(deck)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), CCX_NPROC_EQUATION_SOLVER=str(threads))
    log = folder / "ccx.log"
    start = time.perf_counter()
    with open(log, "w") as fh:
        try:
            proc = subprocess.run([exe, "-i", job], cwd=folder, stdout=fh, stderr=subprocess.STDOUT, env=env,
                                  timeout=timeout)
        except subprocess.TimeoutExpired:
            raise CcxFailedError(f"ccx ran past its time limit of {timeout:g} s in {folder} (job {job}); "
                                 f"a coarser mesh or a longer timeout would help") from None
    wall = time.perf_counter() - start
    text = log.read_text(errors="replace")
    if proc.returncode != 0 or "*ERROR" in text or "Job finished" not in text:
        tail = "\n".join(line for line in text.splitlines()[-15:] if line.strip())
        raise CcxFailedError(f"ccx failed (exit code {proc.returncode}) in {folder}, job {job}; end of ccx.log:\n"
                             f"{tail}")
    return CcxRun(folder=folder, job=job, wall_time=wall)
