"""Writes the seed corpora of the URDF fuzz targets into fuzz/corpus/ (`make fuzz` runs it).

urdf_bytes gets every URDF that example-robot-data ships, as it is; urdf_mutate gets each of them
behind a prefix of mutation choices (see `urdf_mutate` in fuzz/src/lib.rs: a count n, then n
bytes): none, and three seeded random ones. Every target also starts from its inputs in
fuzz/regressions/.
"""

from __future__ import annotations

import random
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))
from helpers import example_robot_data_dir  # noqa: E402

TARGETS = ["urdf_bytes", "urdf_mutate", "constructors", "rigid_log", "ik"]


def main() -> None:
    corpus = HERE / "corpus"
    for t in TARGETS:
        (corpus / t).mkdir(parents=True, exist_ok=True)
        for f in (HERE / "regressions" / t).iterdir():
            shutil.copy(f, corpus / t / f"regression-{f.name}")
    urdfs = sorted(example_robot_data_dir().rglob("*.urdf"))
    rng = random.Random(22)
    for path in urdfs:
        text = path.read_bytes()
        stem = f"{path.parent.parent.name}-{path.stem}"
        (corpus / "urdf_bytes" / stem).write_bytes(text)
        (corpus / "urdf_mutate" / f"{stem}-0").write_bytes(b"\x00" + text)
        for k in range(1, 4):
            n = rng.randrange(4, 40)
            choices = bytes(rng.randrange(256) for _ in range(n))
            (corpus / "urdf_mutate" / f"{stem}-{k}").write_bytes(bytes([n]) + choices + text)
    print(f"seeded {len(urdfs)} URDFs of {example_robot_data_dir()} into {corpus}")


if __name__ == "__main__":
    main()
