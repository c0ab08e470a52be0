"""``terramech fe …``: the finite-element workflows (need the ``fe`` extra; the tyre needs CalculiX's ``ccx``).

Sub-commands load lazily, like the top-level commands; add one line to ``_FE_COMMANDS`` per sub-command.
"""

from __future__ import annotations

import importlib

import click

_FE_COMMANDS: dict[str, str] = {
    "tyre": "terramech.cli.fe_tyre:tyre",
}


class _LazyFeGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(set(super().list_commands(ctx)) | set(_FE_COMMANDS))

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in _FE_COMMANDS:
            module, attr = _FE_COMMANDS[name].split(":")
            return getattr(importlib.import_module(module), attr)
        return super().get_command(ctx, name)


@click.group(cls=_LazyFeGroup)
def fe() -> None:
    """Finite-element workflows: soil plate/footing/indentation, rolling wheel, tyre modal/footprint."""
