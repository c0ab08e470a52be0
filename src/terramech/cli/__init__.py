"""The ``terramech`` command line: thin commands over the functional core.

Commands are loaded lazily (``_COMMANDS`` maps a command name to ``module:function``) so that ``terramech --help``
stays fast and the finite-element engines are imported only by the commands that need them.  To add a command,
write ``cli/<name>.py`` with a click command and add one line here.
"""

from __future__ import annotations

import importlib

import click

_COMMANDS: dict[str, str] = {
    "soils": "terramech.cli.soils:soils",
    "fe": "terramech.cli.fe:fe",
    "mc2dp": "terramech.cli.matching:mc2dp",
    "dp2mc": "terramech.cli.matching:dp2mc",
}


class _LazyGroup(click.Group):
    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(set(super().list_commands(ctx)) | set(_COMMANDS))

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in _COMMANDS:
            module, attr = _COMMANDS[name].split(":")
            return getattr(importlib.import_module(module), attr)
        return super().get_command(ctx, name)


@click.group(cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="terramech")
def main() -> None:
    """Off-road tyres and wheels on deformable terrain (SI units; quantities may carry units: 15cm, 4kN, 30deg)."""
