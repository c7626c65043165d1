"""An MkDocs hook (mkdocs.yml `hooks:`): the pages' TeX becomes MathML when the site is built.

`pymdownx.arithmatex` (generic mode) marks each formula; this hook converts it with `latex2mathml`,
so the formulas render in the browser with no script, no font and no network. A formula the
converter cannot read fails the build.
"""

from __future__ import annotations

import html
import re
from typing import Any

from latex2mathml.converter import convert

_MATH = re.compile(r'<(span|div) class="arithmatex">(.*?)</\1>', re.DOTALL)
_DELIMITERS = {"span": (r"\(", r"\)", "inline"), "div": (r"\[", r"\]", "block")}


def _to_mathml(match: re.Match[str]) -> str:
    tag, body = match.group(1), html.unescape(match.group(2)).strip()
    opening, closing, display = _DELIMITERS[tag]
    if not (body.startswith(opening) and body.endswith(closing)):
        raise ValueError(f"unexpected arithmatex output: {match.group(0)[:80]}")
    tex = body[len(opening) : -len(closing)].strip()
    try:
        mathml = convert(tex, display=display)
    except Exception as err:  # the converter raises several kinds; any of them is a broken formula
        raise ValueError(f"cannot convert the formula {tex!r}: {err!r}") from err
    return f'<{tag} class="arithmatex">{_stretch_brackets(mathml)}</{tag}>'


def _stretch_brackets(mathml: str) -> str:
    """A bmatrix's brackets as stretchy fences around their table: latex2mathml writes plain `<mo>`s,
    which browsers draw at text height."""
    for opening, closing in (("&#x0005B;", "&#x0005D;"), ("&#x00028;", "&#x00029;")):
        mathml = mathml.replace(f"<mo>{opening}</mo><mtable",
                                f'<mrow><mo stretchy="true" fence="true" form="prefix">{opening}</mo><mtable')
        mathml = mathml.replace(f"</mtable><mo>{closing}</mo>",
                                f'</mtable><mo stretchy="true" fence="true" form="postfix">{closing}</mo></mrow>')
    return mathml


def on_page_content(html_text: str, **kwargs: Any) -> str:
    return _MATH.sub(_to_mathml, html_text)
