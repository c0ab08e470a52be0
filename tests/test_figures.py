"""``terramech figures`` regenerates every analytic figure of thesis chapter 6 (issue 3, item 5)."""

import csv

from click.testing import CliRunner

from terramech.cli import main
from terramech.figures import FIGURES

LISTED = ["6.5", "6.6", "6.7", "6.9", "6.15", "6.16", "6.17", "6.18", "6.19", "6.20", "6.21", "6.23", "6.24",
          "6.26", "6.27", "6.29"]


def test_figures_command_writes_every_listed_figure_as_png_with_csv(tmp_path):
    assert sorted(FIGURES) == sorted(LISTED)
    out = CliRunner().invoke(main, ["figures", "--out", str(tmp_path), "--segments", "60"])
    assert out.exit_code == 0, out.output
    for number in LISTED:
        stem = "fig_" + number.replace(".", "_")
        assert (tmp_path / f"{stem}.png").stat().st_size > 5000
        rows = list(csv.reader(open(tmp_path / f"{stem}.csv")))
        header, body = rows[0], rows[1:]
        assert header[0] == "curve" and all("_" in h or h == "slip" for h in header[1:])  # unit-named columns
        assert len({r[0] for r in body}) >= 1 and len(body) >= 10


def test_figures_command_rejects_an_unknown_figure(tmp_path):
    out = CliRunner().invoke(main, ["figures", "--out", str(tmp_path), "--only", "6.99"])
    assert out.exit_code == 2 and "6.99" in out.output
