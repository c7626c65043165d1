"""The ``screwkit`` app: its commands, grouped by chapter, and one error policy for all of them.

Bad input raises :class:`~screwkit.cli._args.CliError` (or a :class:`screwkit.ScrewkitError`
from the library, or a usage error from Click); :class:`_Group` turns each into one line on
stderr, ``screwkit COMMAND: error: ...``, and exit status 2, with the traceback only under
``--debug`` (accepted anywhere on the line).
"""

from __future__ import annotations

import importlib
import os
import sys
import traceback
from collections.abc import Sequence
from typing import Annotated, Any

import typer
from typer.core import TyperGroup

from screwkit.cli._args import CliError

#: Sub-apps registered under a name: (name, module exposing ``app: typer.Typer``, help panel).
#: Adding a group of commands is one line here, e.g. ``("study", "screwkit.studies._cli", "Studies"),``.
SUB_APPS: tuple[tuple[str, str, str], ...] = (
    ("study", "screwkit.studies._cli", "Studies"),
)


class _Group(TyperGroup):
    """The top-level group: runs Click without its own error printing, and prints ours."""

    def main(self, args: Sequence[str] | None = None, prog_name: str | None = None,
             complete_var: str | None = None, standalone_mode: bool = True, windows_expand_args: bool = True,
             **extra: Any) -> Any:
        argv = list(sys.argv[1:] if args is None else args)
        debug = "--debug" in argv or os.environ.get("SCREWKIT_DEBUG", "") not in ("", "0")
        argv = [a for a in argv if a != "--debug"]
        code = _run(self, argv, prog_name or "screwkit", complete_var, debug, **extra)
        if standalone_mode:
            sys.exit(code)
        return code


def _where(group: Any, argv: list[str]) -> str:
    """``screwkit`` and the (sub)command names that lead the command line."""
    words, node = ["screwkit"], group
    for a in argv:
        if a.startswith("-"):
            continue
        commands = getattr(node, "commands", None)
        if not commands or a not in commands:
            break
        words.append(a)
        node = commands[a]
    return " ".join(words)


def _fail(where: str, message: str, debug: bool) -> None:
    sys.stdout.flush()
    if debug:
        traceback.print_exc()
    sys.stderr.write(f"{where}: error: {' '.join(str(message).split())}\n")
    sys.stderr.flush()


def _run(group: _Group, argv: list[str], prog_name: str, complete_var: str | None, debug: bool, **extra: Any) -> int:
    from screwkit import ScrewkitError

    try:
        rv = TyperGroup.main(group, argv, prog_name, complete_var, standalone_mode=False, **extra)
    except CliError as e:
        _fail(_where(group, argv), str(e), debug)
        return e.code
    except typer.TyperException as e:  # Click's usage errors (typer vendors Click)
        if type(e).__name__ == "NoArgsIsHelpError":  # `screwkit` or `screwkit GROUP` alone: the help
            sys.stdout.write(e.format_message())
            return 0
        ctx = getattr(e, "ctx", None)
        path = getattr(ctx, "command_path", "") or ""
        hint = f" (see {'screwkit ' + path.split(' ', 1)[1] if ' ' in path else 'screwkit'} --help)" if ctx else ""
        _fail(_where(group, argv), e.format_message() + hint, debug)
        return e.exit_code
    except ScrewkitError as e:
        _fail(_where(group, argv), str(e), debug)
        return 2
    except typer.Abort:
        _fail(_where(group, argv), "interrupted", debug)
        return 130
    except Exception as e:  # a bug of ours: still one line, the traceback with --debug
        bug = f"internal error: {type(e).__name__}: {e} (run again with --debug for the traceback)"
        _fail(_where(group, argv), bug, debug)
        return 1
    return rv if isinstance(rv, int) else 0


app = typer.Typer(
    cls=_Group,
    name="screwkit",
    help="Robot mechanics in the screw-theory formulation of Modern Robotics (Lynch & Park), on the command "
         "line. Joint vectors are comma-separated (--q 0,-1.57,1.57 or --q=-1,2,3); every command prints "
         "tables, or --json / --csv for scripts.",
    add_completion=False,
    no_args_is_help=True,
    rich_markup_mode="rich",
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        from screwkit import __version__

        typer.echo(f"screwkit {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="print the version and exit")] = False,
    debug: Annotated[bool, typer.Option("--debug", help="on an error, print the traceback too (anywhere on "
                                                        "the line; or SCREWKIT_DEBUG=1)")] = False,
) -> None:
    pass


def add_sub_apps(target: typer.Typer, entries: Sequence[tuple[str, str, str]]) -> None:
    """Registers each (name, module, panel): the module's ``app`` as ``screwkit NAME ...``."""
    for name, module_name, panel in entries:
        target.add_typer(importlib.import_module(module_name).app, name=name, rich_help_panel=panel)


def _register() -> None:
    from screwkit.cli import _course, _dynamics, _kinematics, _motion, _robots

    for module in (_robots, _kinematics, _dynamics, _motion, _course):
        module.register(app)
    add_sub_apps(app, SUB_APPS)


_register()


def main(argv: Sequence[str] | None = None) -> int:
    """The console script ``screwkit``: runs the app on ``argv`` (default ``sys.argv[1:]``) and
    returns the exit status."""
    return int(app(args=list(sys.argv[1:] if argv is None else argv), prog_name="screwkit", standalone_mode=False))
