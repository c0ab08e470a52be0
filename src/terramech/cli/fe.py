"""``terramech fe …``: the finite-element workflows (need the ``fe`` extra; the tyre needs CalculiX's ``ccx``).

Sub-commands load lazily, like the top-level commands; add one line to ``_FE_COMMANDS`` per sub-command.
"""

from __future__ import annotations

import click

from . import LazyGroup

_FE_COMMANDS: dict[str, str] = {
    "footing": "terramech.cli.fe_soil:footing",
    "plate": "terramech.cli.fe_soil:plate",
    "indent": "terramech.cli.fe_soil:indent",
    "roll": "terramech.cli.fe_roll:roll",
    "tyre": "terramech.cli.fe_tyre:tyre",
}


@click.group(cls=LazyGroup, lazy_commands=_FE_COMMANDS)
def fe() -> None:
    """Finite-element workflows: soil plate/footing/indentation, rolling wheel, tyre modal/footprint."""
