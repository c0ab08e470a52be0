"""The worked example of the README runs and writes every figure it promises (PNG with its CSV)."""

import runpy
import sys
from pathlib import Path

DEMO = Path(__file__).resolve().parents[1] / "examples" / "demo.py"


def test_demo_prints_results_and_writes_figures(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["demo.py", "--out", str(tmp_path)])
    runpy.run_path(str(DEMO), run_name="__main__")
    out = capsys.readouterr().out
    assert "Multi-pass" in out and "Lateral force" in out
    module = runpy.run_path(str(DEMO))
    for number in module["DEMO_FIGURES"]:
        stem = "fig_" + number.replace(".", "_")
        assert (tmp_path / f"{stem}.png").stat().st_size > 5000
        assert len((tmp_path / f"{stem}.csv").read_text().splitlines()) > 10

