"""Any picklable function over a list of parameter sets."""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable
from typing import Any

from screwkit.studies import _dask
from screwkit.studies._common import StudyError, positive_int

#: Items per task when the sweep runs here (the progress bar advances by one).
LOCAL_CHUNK = 1


def _apply(fn: Callable[[Any], Any], items: list[Any]) -> list[Any]:
    return [fn(x) for x in items]


def sweep(fn: Callable[[Any], Any], items: Iterable[Any], *, client: Any = None, chunk_size: int | None = None,
          progress: bool | None = None) -> list[Any]:
    """``[fn(x) for x in items]``, in input order: a thousand perturbed models under
    :func:`screwkit.simulate`, a grid of base placements, any parameter sets.

    Without ``client`` it runs here, one item after the other. With a ``dask.distributed.Client``
    (or a scheduler address), ``fn`` and the items travel pickled (cloudpickle: lambdas and closures
    too) in tasks of ``chunk_size`` items, or of about a second each, sized by a timed first task of
    a few items. An exception that ``fn`` raises comes back as itself; a task lost with its worker
    is rerun by Dask. Give ``fn`` its randomness through its items (a seed per item), so the result
    does not depend on where or in what order the items run.

    # Errors
    StudyError (a ScrewkitError) if fn or an item does not pickle, for a closed or unreachable
    client, or a task that failed on every worker it was given.

    >>> from screwkit import studies
    >>> studies.sweep(lambda x: x * x, range(5))
    [0, 1, 4, 9, 16]
    """
    if not callable(fn):
        raise StudyError(f"fn: expected a callable, got {type(fn).__name__}")
    seq = list(items)
    if chunk_size is not None:
        chunk_size = positive_int(chunk_size, "chunk_size")
    if not seq:
        dask_client, owned = _dask.connect(client)  # a closed client is still an error
        if owned:
            dask_client.close()
        return []
    if client is not None:
        _dask.check_pickles(fn, "fn")
        for i, x in enumerate(seq):
            _dask.check_pickles(x, f"items[{i}]")

    def make_task(a: int, b: int) -> Any:
        return functools.partial(_apply, fn, seq[a:b])

    parts = _dask.run(make_task, len(seq), client=client, chunk_size=chunk_size, progress=progress,
                      desc="sweep", what="fn", local_chunk=LOCAL_CHUNK)
    return [y for part in parts for y in part]
