"""A griffe extension for screwkit's API reference (mkdocs.yml loads it).

The native module's signatures come from its typed stubs (`python/screwkit/_core.pyi`), but its
docstrings live in the compiled binary. This extension copies each native object's runtime
docstring onto the stub's object, and turns the Sphinx roles the docstrings use
(:func:`x`, :class:`x`, :mod:`x`, :meth:`x`) into code text, which Markdown renders.
"""

from __future__ import annotations

import importlib
import re
from typing import Any

import griffe

_ROLE = re.compile(r":(?:func|class|mod|meth|attr|data|exc|obj):`~?([^`]+)`")


def _runtime(path: str) -> Any:
    module, _, rest = path.partition(".")
    obj: Any = importlib.import_module(module)
    for part in rest.split(".") if rest else []:
        try:
            obj = getattr(obj, part)
        except AttributeError:
            try:
                obj = importlib.import_module(f"{obj.__name__}.{part}")
            except (ImportError, AttributeError):
                return None
    return obj


class ScrewkitDocstrings(griffe.Extension):
    """Native docstrings onto the stubs, and Sphinx roles into code text."""

    def on_package(self, *, pkg: griffe.Module, loader: griffe.GriffeLoader, **kwargs: Any) -> None:
        self._visit(pkg, set())

    def _visit(self, obj: griffe.Object, seen: set[str]) -> None:
        if obj.path in seen:
            return
        seen.add(obj.path)
        if obj.docstring is None and obj.path.startswith("screwkit._core"):
            runtime = _runtime(obj.path)
            doc = getattr(runtime, "__doc__", None) if runtime is not None else None
            if isinstance(doc, str) and doc.strip() and not isinstance(runtime, (int, float, str)):
                obj.docstring = griffe.Docstring(_dedent(doc), parent=obj)
        if obj.docstring is not None:
            obj.docstring.value = _fence_doctests(_ROLE.sub(r"`\1`", obj.docstring.value))
        for member in obj.members.values():
            if not member.is_alias:
                self._visit(member, seen)  # type: ignore[arg-type]


def _fence_doctests(text: str) -> str:
    """Each run of `>>>` lines and their output (up to a blank line) in a ```pycon fence, so that
    printed arrays are not read as Markdown links."""
    out: list[str] = []
    inside = False
    for line in text.splitlines():
        stripped = line.strip()
        if not inside and stripped.startswith(">>>"):
            indent = line[: len(line) - len(line.lstrip())]
            out.append(f"{indent}```pycon")
            inside = True
        elif inside and not stripped:
            out.append(f"{indent}```")
            inside = False
        out.append(line)
    if inside:
        out.append(f"{indent}```")
    return "\n".join(out)


def _dedent(doc: str) -> str:
    import inspect

    return inspect.cleandoc(doc)
