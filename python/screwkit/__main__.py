"""``python -m screwkit`` and the ``screwkit`` console script: the command line of
:mod:`screwkit.cli` (``screwkit --help`` lists its commands)."""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    """Runs the command line on ``argv`` (default ``sys.argv[1:]``) and returns its exit status."""
    from screwkit.cli import main as run

    return run(argv)


if __name__ == "__main__":
    sys.exit(main())
