"""The ``screwkit`` command line (Typer, with Rich tables): ``screwkit --help`` lists the commands.

:data:`app` is the Typer app and :func:`main` the console script's entry. Only the command line
imports Typer and Rich: ``import screwkit`` does not load this package.
"""

from screwkit.cli._app import app, main

__all__ = ["app", "main"]
