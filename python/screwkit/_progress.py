"""Progress bars for long work, with tqdm: on by default when stderr is a terminal and the work is
long enough, forced on or off by ``progress=True`` / ``False``. tqdm is imported only when a bar is
shown, so ``import screwkit`` does not pay for it."""

from __future__ import annotations

import sys
from typing import Any


def wanted(progress: bool | None, work: int, threshold: int) -> bool:
    """Whether to show a bar: ``progress`` if given, else whether ``work`` ≥ ``threshold`` and
    stderr is a terminal."""
    if progress is not None:
        return bool(progress)
    isatty = getattr(sys.stderr, "isatty", None)
    return work >= threshold and bool(isatty and isatty())


class _Bar:
    """A tqdm bar that can also be set to an absolute count (the core reports steps done)."""

    def __init__(self, total: int, desc: str, unit: str) -> None:
        from tqdm import tqdm

        self._bar = tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True, leave=True)

    def update(self, k: int = 1) -> None:
        self._bar.update(k)

    def set(self, done: int) -> None:
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        self._bar.close()

    def __enter__(self) -> _Bar:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class _NoBar:
    def update(self, k: int = 1) -> None:
        pass

    def set(self, done: int) -> None:
        pass

    def close(self) -> None:
        pass

    def __enter__(self) -> _NoBar:
        return self

    def __exit__(self, *exc: Any) -> None:
        pass


def bar(show: bool, total: int, desc: str, unit: str = "it") -> _Bar | _NoBar:
    """A bar of ``total`` units if ``show``, else one that does nothing."""
    return _Bar(total, desc, unit) if show else _NoBar()
