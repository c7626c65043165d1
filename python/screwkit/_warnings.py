"""Warnings defined in Python (the native ones, such as ScrewkitWarning, live in ``_core``)."""

from screwkit._core import ScrewkitWarning


class NotARotationWarning(ScrewkitWarning):
    """:mod:`screwkit.mr` (and the capstone) took a matrix further than 1e-6 from a rotation or
    rigid transformation (or a vector further than 1e-6 from unit length) and computed what the
    book library's formula gives for it, as the book library does. A ``UserWarning``; the
    modern API refuses such input with :class:`screwkit.NotARotationError` instead."""
