"""What the commands print: a readable table (Rich), one JSON object (``--json``) or CSV (``--csv``).

A command builds a :class:`Report` (the JSON object, the blocks of the table view and the CSV
rows) and hands it to :func:`emit`. Tables round to a fixed number of decimals (−0 shown as 0),
so their text is the same on every machine; JSON and CSV carry every digit (``repr`` of the
float, which reads back to the same number), and a non-finite number is ``null`` in JSON.
"""

from __future__ import annotations

import csv
import io
import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum
from typing import Annotated, Any

import numpy as np
import typer

from screwkit.cli._args import CliError

#: Decimals shown in tables.
DIGITS = 4
#: The width tables are laid out for when stdout is not a terminal (pipes, files, tests, docs).
PLAIN_WIDTH = 120


class Mode(Enum):
    TABLE = "table"
    JSON = "json"
    CSV = "csv"


def mode(as_json: bool, as_csv: bool) -> Mode:
    if as_json and as_csv:
        raise CliError("--json, --csv: choose one")
    return Mode.JSON if as_json else Mode.CSV if as_csv else Mode.TABLE


def fmt(x: Any, digits: int = DIGITS) -> str:
    """A number for a table: fixed decimals, −0 as 0, ``inf``/``-inf``/``nan`` spelled so."""
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, str):
        return x
    v = float(x)
    if not np.isfinite(v):
        return "nan" if np.isnan(v) else ("inf" if v > 0 else "-inf")
    text = f"{v:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def fmt_vector(v: Any, digits: int = DIGITS) -> str:
    return "[" + ", ".join(fmt(x, digits) for x in np.ravel(v)) + "]"


@dataclass
class Pairs:
    """Lines of ``key  value``."""

    title: str | None
    items: list[tuple[str, str]]


@dataclass
class Grid:
    """A table: column headers, then rows of cells (already text)."""

    title: str | None
    columns: list[str]
    rows: list[list[str]]


@dataclass
class Text:
    line: str


Block = Pairs | Grid | Text


def matrix(title: str | None, A: Any, rows: Sequence[str] | None = None, columns: Sequence[str] | None = None,
           corner: str = "", digits: int = DIGITS) -> Grid:
    """A matrix as a :class:`Grid`, with row labels (default 1, 2, ...) and column headers."""
    A = np.atleast_2d(np.asarray(A, dtype=float))
    rows = list(rows) if rows is not None else [str(i + 1) for i in range(A.shape[0])]
    columns = list(columns) if columns is not None else [str(j + 1) for j in range(A.shape[1])]
    cells = [[r, *(fmt(x, digits) for x in row)] for r, row in zip(rows, A, strict=True)]
    return Grid(title, [corner, *columns], cells)


@dataclass
class Report:
    """What a command prints, in each of the three forms."""

    data: dict[str, Any]
    blocks: Sequence[Block] = field(default_factory=list)
    csv_header: Sequence[str] | None = None
    csv_rows: Sequence[Sequence[Any]] | None = None


def jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) + 0.0 if np.isfinite(x) else None  # + 0.0: −0 as 0
    return x


def _csv_cell(x: Any) -> str:
    if isinstance(x, (bool, np.bool_)):
        return "true" if x else "false"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, (float, np.floating)):
        return repr(float(x) + 0.0)
    return "" if x is None else str(x)


def csv_text(header: Sequence[str] | None, rows: Sequence[Sequence[Any]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    if header is not None:
        w.writerow(header)
    for row in rows:
        w.writerow([_csv_cell(x) for x in row])
    return buf.getvalue()


def write_csv(path: Any, header: Sequence[str] | None, rows: Sequence[Sequence[Any]], name: str = "--out") -> None:
    try:
        with open(path, "w") as f:
            f.write(csv_text(header, rows))
    except OSError as e:
        raise CliError(f"{name}: cannot write {path}: {e.strerror or e}") from e


def _render(blocks: Sequence[Block], console: Any) -> None:
    from rich import box
    from rich.table import Table

    for k, b in enumerate(blocks):
        if k:
            console.print()
        if isinstance(b, Text):
            console.print(b.line, markup=False, highlight=False, soft_wrap=True)
            continue
        if b.title:
            console.print(b.title, markup=False, highlight=False, style="bold", soft_wrap=True)
        if isinstance(b, Pairs):
            t = Table(box=None, show_header=False, pad_edge=False, padding=(0, 2, 0, 2))
            t.add_column(style="cyan", no_wrap=True)
            t.add_column(overflow="fold")
            for key, value in b.items:
                t.add_row(key, value)
        else:
            header = any(b.columns)
            t = Table(box=box.SIMPLE_HEAD if header else None, show_header=header, pad_edge=header, show_edge=False)
            for j, c in enumerate(b.columns):
                numeric = j > 0 and _numeric_column(b, j)  # numbers never wrap; text folds, never cut
                t.add_column(c, justify="right" if numeric else "left", style="cyan" if j == 0 else None,
                             no_wrap=numeric, overflow="ellipsis" if numeric else "fold")
            for row in b.rows:
                t.add_row(*row)
        console.print(t)


def _numeric_column(g: Grid, j: int) -> bool:
    try:
        for row in g.rows:
            if row[j] not in ("inf", "-inf", "nan", ""):
                float(row[j])
    except ValueError:
        return False
    return True


def print_blocks(blocks: Sequence[Block], err: bool = False) -> None:
    """The blocks as Rich tables: styled on a terminal; plain, at a fixed width and without
    trailing blanks everywhere else (so the text is the same in a pipe, a test or the docs)."""
    from rich.console import Console

    out = sys.stderr if err else sys.stdout
    if out.isatty():
        _render(blocks, Console(file=out, highlight=False))
        return
    buf = io.StringIO()
    _render(blocks, Console(file=buf, width=PLAIN_WIDTH, color_system=None, highlight=False, force_terminal=False))
    out.write("\n".join(line.rstrip() for line in buf.getvalue().splitlines()) + "\n")
    out.flush()


def emit(report: Report, how: Mode) -> None:
    """Prints the report in the chosen form."""
    if how is Mode.JSON:
        sys.stdout.write(json.dumps(jsonable(report.data), ensure_ascii=False, allow_nan=False) + "\n")
    elif how is Mode.CSV:
        if report.csv_rows is None:
            raise CliError("--csv: this command has no CSV form; use --json")
        sys.stdout.write(csv_text(report.csv_header, report.csv_rows))
    else:
        print_blocks(report.blocks)


# The output options every command takes.
JsonOpt = Annotated[bool, typer.Option("--json", help="print one JSON object (every digit) instead of tables")]
CsvOpt = Annotated[bool, typer.Option("--csv", help="print CSV (every digit) instead of tables")]
