"""docs/architecture.md against the code: the core's module arrows, as the sources name them.

The page lists, for every top-level module of `crates/screwkit/src`, the modules it names outside
its tests, and a table of layers. These tests read the Rust sources and check that the list is
exactly what the code does (no missing arrow, none that the code lacks), that every arrow points
to a lower layer or an earlier module of the same layer, and that no source file is over 700 lines
outside its tests.
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "crates" / "screwkit" / "src"
DOC = ROOT / "docs" / "architecture.md"

# Names the crate root re-exports from `error`.
ROOT_REEXPORTS = {"ensure_finite": "error", "Error": "error", "Result": "error"}
TEST_MODULE = re.compile(r"\s*(pub(\([^)]*\))?\s+)?mod\s+\w+\s*\{")
TEST_MODULE_FILE = re.compile(r"#\[cfg\(test\)\]\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;")


def files_compiled_for_tests_only(root: Path) -> set[Path]:
    """Files compiled only for the tests: those declared as `#[cfg(test)] mod name;`."""
    out = set()
    for path in root.rglob("*.rs"):
        folder = path.parent if path.name in ("mod.rs", "lib.rs") else path.with_suffix("")
        for name in TEST_MODULE_FILE.findall(path.read_text(encoding="utf-8")):
            out.update(p for p in (folder / f"{name}.rs", folder / name / "mod.rs") if p.exists())
    return out


def production_lines(path: Path) -> list[str]:
    """The file's lines outside its `#[cfg(test)] mod … { … }` blocks, comments removed."""
    lines = path.read_text(encoding="utf-8").split("\n")
    out: list[str] = []
    i = 0
    while i < len(lines):
        if re.match(r"\s*#\[cfg\(test\)\]", lines[i]):
            j = i + 1
            while j < len(lines) and not lines[j].strip():
                j += 1
            if j < len(lines) and TEST_MODULE.match(lines[j]):
                indent = len(lines[j]) - len(lines[j].lstrip())
                k = j + 1
                while k < len(lines) and not (
                    lines[k].startswith(" " * indent + "}") and len(lines[k]) - len(lines[k].lstrip()) == indent
                ):
                    k += 1
                i = k + 1
                continue
        out.append(re.sub(r"//.*", "", lines[i]))
        i += 1
    return out


def code_edges() -> dict[str, set[str]]:
    edges: dict[str, set[str]] = {}
    tests = files_compiled_for_tests_only(SRC)
    for path in sorted(SRC.rglob("*.rs")):
        rel = path.relative_to(SRC).as_posix()
        if rel == "lib.rs" or path in tests:
            continue
        top = rel.split("/")[0].removesuffix(".rs")
        names = re.findall(r"\bcrate::([A-Za-z_]+)", "\n".join(production_lines(path)))
        uses = {ROOT_REEXPORTS.get(name, name) for name in names}
        edges.setdefault(top, set()).update(u for u in uses if u != top)
    return edges


def doc_edges() -> dict[str, set[str]]:
    text = DOC.read_text(encoding="utf-8")
    block = re.search(r"```text\n(.*?)```", text, re.S)
    assert block, "docs/architecture.md has no ```text block of arrows"
    edges: dict[str, set[str]] = {}
    for line in block.group(1).strip().split("\n"):
        name, _, targets = line.partition("->")
        edges[name.strip()] = {t.strip() for t in targets.split(",") if t.strip()}
    return edges


def doc_layers() -> list[tuple[int, str]]:
    """(layer, module) rows of the layer table, in the page's order."""
    rows = re.findall(r"^\| (\d) \| `(\w+)` \|", DOC.read_text(encoding="utf-8"), re.M)
    assert rows, "docs/architecture.md has no layer table"
    return [(int(layer), name) for layer, name in rows]


def test_the_documented_arrows_are_the_codes() -> None:
    code, doc = code_edges(), doc_edges()
    assert set(code) == set(doc), f"modules: code {sorted(code)}, doc {sorted(doc)}"
    for module in sorted(code):
        assert code[module] == doc[module], (
            f"{module}: the code uses {sorted(code[module])}, docs/architecture.md says {sorted(doc[module])}"
        )


def test_every_arrow_points_down_the_layers() -> None:
    rows = doc_layers()
    assert {name for _, name in rows} == set(code_edges())
    position = {name: (layer, k) for k, (layer, name) in enumerate(rows)}
    for module, targets in code_edges().items():
        for target in targets:
            assert position[target] < position[module], (
                f"{module} (layer {position[module][0]}) uses {target} (layer {position[target][0]}), "
                "which is not below it"
            )


def test_the_test_only_files_are_found() -> None:
    found = {p.relative_to(SRC).as_posix() for p in files_compiled_for_tests_only(SRC)}
    assert {"kernels/tests.rs", "model/urdf/tests.rs"} <= found, found


def test_the_checker_sees_a_use_and_skips_tests(tmp_path: Path) -> None:
    # The parser itself: a `crate::` path in code counts; in a comment or a test module it does not.
    source = tmp_path / "x.rs"
    source.write_text(
        "use crate::rigid::Se3;\n// crate::batch in a comment\n"
        "#[cfg(test)]\nmod tests {\n    use crate::dynamics;\n}\nfn f() { crate::fk::g() }\n",
        encoding="utf-8",
    )
    names = set(re.findall(r"\bcrate::([A-Za-z_]+)", "\n".join(production_lines(source))))
    assert names == {"rigid", "fk"}


def test_no_source_file_is_over_700_lines_outside_its_tests() -> None:
    long = {}
    tests = files_compiled_for_tests_only(ROOT / "crates")
    for path in (ROOT / "crates").rglob("*.rs"):
        if "target" in path.parts or path in tests:
            continue
        n = len(production_lines(path))
        if n > 700:
            long[path.relative_to(ROOT).as_posix()] = n
    assert not long, long
