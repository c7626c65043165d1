"""Every per-item function of `se3`, `so3` and `inertia` gives one item the same answer in every form.

A single item given as a float64 array (C or Fortran order, or a strided view), a list, a tuple
of tuples, a list of numpy float64 scalars or of ints is read straight from the object; other
forms (float32, bools, a batch) go through numpy's conversion. Each is checked here against the
same item in a batch of one, bit for bit, and a non-finite value or a wrong shape gets the same
error whichever form carries it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from screwkit import ScrewkitError, inertia, se3, so3

RNG = np.random.default_rng(11)
W = np.array([0.3, -0.7, 0.4])
R = so3.exp(W)
T = se3.exp(np.array([0.3, -0.7, 0.4, 1.0, -2.0, 0.5]))
V6 = np.array([0.2, -0.1, 0.5, 1.5, 0.3, -0.8])
G = inertia.spatial(2.0, np.diag([0.1, 0.2, 0.3]))
I3 = np.diag([0.1, 0.2, 0.3])

# name -> (the function, its item arguments, other arguments)
CASES: dict[str, tuple[Callable[..., Any], tuple[np.ndarray, ...], tuple[Any, ...]]] = {
    "so3.skew": (so3.skew, (W,), ()),
    "so3.unskew": (so3.unskew, (so3.skew(W),), ()),
    "so3.exp": (so3.exp, (W,), ()),
    "so3.log": (so3.log, (R,), ()),
    "so3.inverse": (so3.inverse, (R,), ()),
    "so3.axis_angle": (so3.axis_angle, (W,), ()),
    "so3.project": (so3.project, (R + 0.01,), ()),
    "so3.distance_to_so3": (so3.distance_to_so3, (R + 0.01,), ()),
    "so3.is_rotation": (so3.is_rotation, (R,), ()),
    "so3.from_rpy": (so3.from_rpy, (W,), ()),
    "so3.to_rpy": (so3.to_rpy, (R,), ()),
    "so3.from_zxz": (so3.from_zxz, (W,), ()),
    "so3.to_zxz": (so3.to_zxz, (R,), ()),
    "so3.from_quaternion": (so3.from_quaternion, (np.array([0.5, 0.5, -0.5, 0.5]),), ()),
    "so3.to_quaternion": (so3.to_quaternion, (R,), ()),
    "so3.distance": (so3.distance, (R, so3.exp(-W)), ()),
    "se3.from_rp": (se3.from_rp, (R, W), ()),
    "se3.to_rp": (se3.to_rp, (T,), ()),
    "se3.inverse": (se3.inverse, (T,), ()),
    "se3.hat": (se3.hat, (V6,), ()),
    "se3.vee": (se3.vee, (se3.hat(V6),), ()),
    "se3.exp": (se3.exp, (V6,), ()),
    "se3.log": (se3.log, (T,), ()),
    "se3.adjoint": (se3.adjoint, (T,), ()),
    "se3.ad": (se3.ad, (V6,), ()),
    "se3.screw_axis": (se3.screw_axis, (W, np.array([0.0, 0.6, 0.8])), (0.2,)),
    "se3.screw_axis_translation": (se3.screw_axis_translation, (W,), ()),
    "se3.axis_angle": (se3.axis_angle, (V6,), ()),
    "se3.transform_twist": (se3.transform_twist, (T, V6), ()),
    "se3.transform_wrench": (se3.transform_wrench, (T, V6), ()),
    "se3.project": (se3.project, (T + 0.01,), ()),
    "se3.distance_to_se3": (se3.distance_to_se3, (T + 0.01,), ()),
    "se3.is_transform": (se3.is_transform, (T,), ()),
    "inertia.rotate": (inertia.rotate, (I3, R), ()),
    "inertia.transform": (inertia.transform, (G, T), ()),
    "inertia.kinetic_energy": (inertia.kinetic_energy, (G, V6), ()),
}


def call(name: str, items: tuple[Any, ...]) -> Any:
    f, _, rest = CASES[name]
    if name == "se3.screw_axis":
        return f(items[0], items[1], *rest)
    return f(*items, *rest)


def same(a: Any, b: Any) -> None:
    """Equal bit for bit (a pair element by element), of the same type and shape."""
    if isinstance(a, tuple):
        assert isinstance(b, tuple) and len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            same(x, y)
        return
    assert type(a) is type(b), (type(a), type(b))
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape and a.dtype == b.dtype
    assert a.tobytes() == b.tobytes()


def row_of(batch: Any) -> Any:
    """Row 0 of a batch result, as a single call gives it (a float or bool for a scalar)."""
    if isinstance(batch, tuple):
        return tuple(row_of(x) for x in batch)
    x = np.asarray(batch)[0]
    if x.ndim == 0:
        return bool(x) if x.dtype == bool else float(x)
    return np.array(x)


def forms(x: np.ndarray) -> dict[str, Any]:
    wide = np.zeros((*x.shape[:-1], 2 * x.shape[-1]))
    wide[..., ::2] = x
    out = {
        "list": x.tolist(),
        "tuple": tuple(map(tuple, x)) if x.ndim == 2 else tuple(x.tolist()),
        "strided view": wide[..., ::2],
        "numpy scalars": [list(map(np.float64, r)) for r in x] if x.ndim == 2 else list(map(np.float64, x)),
    }
    if x.ndim == 2:
        out["Fortran order"] = np.asfortranarray(x)
    if np.all(x == np.round(x)):
        out["ints"] = x.astype(int).tolist()
    return out


@pytest.mark.parametrize("name", sorted(CASES))
def test_every_form_of_a_single_item_is_its_row_in_a_batch(name: str) -> None:
    _, items, _ = CASES[name]
    want = call(name, items)
    # The same item as row 0 of a batch of one (the first argument batched, the rest single).
    same(want, row_of(call(name, (items[0][None], *items[1:]))))
    for k, x in enumerate(items):
        for form, y in forms(x).items():
            given = tuple(y if i == k else v for i, v in enumerate(items))
            same(want, call(name, given)), (name, k, form)
        # float32 goes through numpy's conversion: the same values widened.
        narrow = x.astype(np.float32)
        given = tuple(narrow.astype(np.float64) if i == k else v for i, v in enumerate(items))
        same(call(name, given), call(name, tuple(narrow if i == k else v for i, v in enumerate(items))))


@pytest.mark.parametrize("name", sorted(CASES))
def test_a_bad_value_or_shape_gets_the_same_error_in_every_form(name: str) -> None:
    _, items, _ = CASES[name]
    for k, x in enumerate(items):
        bad = x.copy()
        bad.flat[1] = np.nan
        messages = set()
        for y in (bad, bad.tolist(), bad.astype(np.float32)):
            with pytest.raises(ScrewkitError) as e:
                call(name, tuple(y if i == k else v for i, v in enumerate(items)))
            messages.add(str(e.value))
        assert len(messages) == 1, messages
        short = x.reshape(-1)[:-1]
        messages = set()
        for y in (short, short.tolist()):
            with pytest.raises(ScrewkitError) as e:
                call(name, tuple(y if i == k else v for i, v in enumerate(items)))
            messages.add(str(e.value))
        assert len(messages) == 1, messages


def test_a_kept_result_is_not_written_by_the_next_call() -> None:
    first = se3.exp(V6)
    copy = first.copy()
    for _ in range(20):
        se3.exp(-V6)
        so3.exp(W)
    assert np.array_equal(first, copy)
    again = se3.exp(V6)
    assert again is not first and np.array_equal(again, copy)
