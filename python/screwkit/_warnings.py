"""Warnings defined in Python (the native ones, such as ScrewkitWarning, live in ``_core``)."""

from screwkit._core import ScrewkitWarning


class NotARotationWarning(ScrewkitWarning):
    """A matrix further than 1e-6 from a rotation or rigid transformation (or a vector further
    than 1e-6 from unit length) was taken anyway: :mod:`screwkit.mr` computes what the book
    library's formula gives for it, as the book library does; :mod:`screwkit.mobile.capstone`
    uses the nearest transformation (a matrix printed with a few decimals). A ``UserWarning``,
    shown once per line of the caller's code; the modern API refuses such input with
    :class:`screwkit.NotARotationError` instead."""

    __module__ = "screwkit"  # where it is exported, as the native errors and warnings
