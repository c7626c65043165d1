"""Reading the command line's values: joint vectors, numbers, robots and files.

Every failure raises :class:`CliError`, whose message names the argument; the app prints it as
one line and exits with status 2.
"""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import numpy as np
import typer

if TYPE_CHECKING:
    from screwkit import Robot

#: The robot a command uses when ROBOT is left out.
DEFAULT_ROBOT = "ur5"
#: Where example-robot-data keeps its robots, inside its distribution.
EXAMPLES_SUBDIR = ("cmeel.prefix", "share", "example-robot-data", "robots")


class CliError(Exception):
    """Bad input on the command line: printed as one line, exit status ``code`` (2 by default)."""

    def __init__(self, message: str, code: int = 2) -> None:
        super().__init__(" ".join(message.split()))
        self.code = code


def numbers(text: str, name: str, count: int | None = None, what: str = "values", *,
            finite: bool = True) -> np.ndarray:
    """The comma-separated numbers in ``text`` (spaces allowed), checked to be ``count`` if given
    (and finite, unless ``finite`` is false)."""
    parts = [p.strip() for p in text.replace(";", ",").split(",")]
    if parts == [""]:
        raise CliError(f"{name}: expected comma-separated numbers, got nothing")
    values = []
    for k, p in enumerate(parts):
        try:
            values.append(float(p))
        except ValueError:
            raise CliError(f"{name}: {p!r} (item {k + 1}) is not a number") from None
    arr = np.array(values)
    if finite and not np.all(np.isfinite(arr)):
        raise CliError(f"{name}: every value must be finite, got {text!r}")
    if count is not None and len(arr) != count:
        raise CliError(f"{name}: expected {count} {what}, got {len(arr)}")
    return arr


def joints(text: str | None, name: str, robot: Robot, default: float | None = 0.0) -> np.ndarray:
    """A joint vector for ``robot`` (one value per joint); ``None`` gives ``default`` everywhere."""
    if text is None:
        if default is None:
            raise CliError(f"{name}: required ({robot.dof} comma-separated joint values)")
        return np.full(robot.dof, default)
    return numbers(text, name, robot.dof, f"joint values (one per joint of {robot.name})")


def gains(text: str | None, name: str, n: int, default: float) -> np.ndarray:
    """A gain: one number for every joint, or one per joint."""
    if text is None:
        return np.full(n, default)
    g = numbers(text, name)
    if len(g) == 1:
        return np.full(n, g[0])
    if len(g) != n:
        raise CliError(f"{name}: expected 1 or {n} gains (one per joint), got {len(g)}")
    return g


@dataclass(frozen=True)
class Example:
    """A URDF of example-robot-data: its name (the file's stem) and path."""

    name: str
    path: Path


def examples() -> list[Example] | None:
    """The URDFs of the installed example-robot-data, by name; None if it is not installed.
    Names are the files' stems, prefixed by their package folder where two files share one."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return None
    prefix = "/".join(EXAMPLES_SUBDIR) + "/"
    files = sorted(str(f) for f in dist.files or [] if str(f).startswith(prefix) and str(f).endswith(".urdf"))
    stems = [Path(f).stem for f in files]
    out = []
    for f, stem in zip(files, stems, strict=True):
        name = stem if stems.count(stem) == 1 else f"{f[len(prefix):].split('/')[0]}/{stem}"
        out.append(Example(name, Path(str(dist.locate_file(f)))))
    return out


def examples_root() -> Path:
    """The folder of example-robot-data's robots (which must be installed)."""
    return Path(str(importlib.metadata.distribution("example-robot-data").locate_file("/".join(EXAMPLES_SUBDIR))))


def robot(spec: str | None, base: str | None = None, tip: str | None = None) -> Robot:
    """ROBOT: a built-in name, a URDF file (with ``base``/``tip``), or an example URDF's name."""
    from screwkit import Robot, ScrewkitError, robots

    spec = DEFAULT_ROBOT if spec is None else spec
    if spec in robots.names():
        if base is not None or tip is not None:
            raise CliError(f"--base/--tip: only for a URDF, and {spec!r} is a built-in robot")
        return robots.load(spec)
    path = Path(spec)
    if not path.suffix.lower() == ".urdf" and not path.exists():
        found = {e.name: e.path for e in examples() or []}
        if spec not in found:
            raise CliError(f"ROBOT: unknown robot {spec!r}: not a built-in ({', '.join(robots.names())}), a URDF "
                           f"file or an example-robot-data URDF (`screwkit robots` lists them)")
        path = found[spec]
    if not path.is_file():
        raise CliError(f"ROBOT: no such URDF file: {spec}")
    try:
        return Robot.from_urdf(path, base=base, tip=tip)
    except ScrewkitError as e:
        raise CliError(f"ROBOT: {spec}: {e}") from e
    except OSError as e:
        raise CliError(f"ROBOT: cannot read {spec}: {e.strerror or e}") from e


def table_file(path: Path, name: str, columns: int | None = None) -> tuple[list[str] | None, np.ndarray]:
    """The header (None if there is none) and the rows of numbers (k, m) of a CSV file (``#``
    comments allowed; ``inf`` and ``nan`` read as such)."""
    if not path.is_file():
        raise CliError(f"{name}: no such file: {path}")
    try:
        with path.open() as f:
            lines = [ln.split("#", 1)[0].strip() for ln in f]
    except (OSError, UnicodeDecodeError) as e:
        raise CliError(f"{name}: cannot read {path}: {e}") from e
    lines = [ln for ln in lines if ln]
    header = None
    if lines and not _is_numeric_row(lines[0]):
        header, lines = [h.strip() for h in lines[0].split(",")], lines[1:]
    rows = [numbers(ln, f"{name} ({path.name}, row {k + 1})", finite=False) for k, ln in enumerate(lines)]
    if not rows:
        raise CliError(f"{name}: {path} holds no rows of numbers")
    widths = {len(r) for r in rows}
    if len(widths) != 1:
        raise CliError(f"{name}: {path}: rows of different lengths {sorted(widths)}")
    arr = np.array(rows)
    if columns is not None and arr.shape[1] != columns:
        raise CliError(f"{name}: {path}: expected rows of {columns} values, got {arr.shape[1]}")
    if header is not None and len(header) != arr.shape[1]:
        raise CliError(f"{name}: {path}: the header names {len(header)} columns, the rows hold {arr.shape[1]}")
    return header, arr


def _is_numeric_row(line: str) -> bool:
    try:
        [float(p) for p in line.split(",")]
    except ValueError:
        return False
    return True


# The options naming a robot, shared by the commands.
RobotArg = Annotated[str | None, typer.Argument(
    metavar="[ROBOT]", help=f"a built-in robot (`screwkit robots`), a URDF file or an example-robot-data URDF's "
                            f"name; default {DEFAULT_ROBOT}", show_default=False)]
BaseOpt = Annotated[str | None, typer.Option("--base", help="the URDF's base link (default: its root)")]
TipOpt = Annotated[str | None, typer.Option("--tip", help="the URDF's tip link (default: its only leaf)")]
