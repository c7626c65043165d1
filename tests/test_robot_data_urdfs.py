"""Every URDF that example-robot-data ships: each chain from its root to a leaf link loads, or is
refused with a UrdfError naming the element and the reason; the counts of each are asserted, so
a change in the importer (or in example-robot-data) shows up here. Pinocchio loads the same files;
the models with chains it loads and we refuse are listed, with the reason, in docs/reliability.md.

The importer takes the root of the kinematic tree as the base by default and needs the tip named
when the tree has several leaves, so each leaf is asked for by name (`Robot.from_urdf(path,
tip=leaf)`); a file without any leaf is loaded with the defaults.
"""

from __future__ import annotations

import re
import warnings
import xml.etree.ElementTree as ET
from collections import Counter
from functools import cache
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import screwkit
from helpers import example_robot_data_dir

# What the chains of example-robot-data 4.x give today (720 chains in 69 files).
EXPECTED_FILES = 69
EXPECTED = {"loaded": 473, "loaded with warnings": 78, "refused": 171}
# The refusals by reason (the message with the quoted names replaced by "…").
EXPECTED_REASONS = {
    'link "…": the chain from "…" to "…" has no moving joint': 136,
    'link "…" <inertia>: the inertia matrix is not positive semi-definite': 26,
    'joint "…" <mimic>: the joint it follows, "…", does not exist': 8,
    "robot: the robot has no links": 1,
}
# Files Pinocchio loads of which we refuse at least one chain for a reason other than "no moving
# joint" (a leaf fixed to the root: a frame, not a chain), with that reason.
EXPECTED_PIN_DIFFERENCES = {
    # a finger's <mimic> names "index_q1", which the file does not have (it has "Left_index_q1")
    "alex_description/urdf/alex_psyonic_hands.urdf": "mimic",
    # moving links whose <inertia> has a negative principal moment (down to -0.07 of the largest)
    "romeo_description/urdf/romeo_laas_small.urdf": "inertia",
}


def _reason(message: str) -> str:
    body = message.removeprefix("URDF ")
    body = re.sub(r'"[^"]*"', '"…"', body)
    for known in EXPECTED_REASONS:
        if body.startswith(known):
            return known
    return body[:100]


def _leaves(path: Path) -> list[str]:
    root = ET.parse(path).getroot()
    links = [link.get("name") for link in root.findall("link")]
    parents = {j.find("parent").get("link") for j in root.findall("joint") if j.find("parent") is not None}
    children = {j.find("child").get("link") for j in root.findall("joint") if j.find("child") is not None}
    return [name for name in links if name is not None and name not in parents and name in children]


@cache
def survey() -> dict[str, list[tuple[str | None, str, str]]]:
    """Per file (relative to robots/): (tip, outcome, message) for each chain."""
    robots = example_robot_data_dir()
    out: dict[str, list[tuple[str | None, str, str]]] = {}
    for path in sorted(robots.rglob("*.urdf")):
        rows: list[tuple[str | None, str, str]] = []
        for tip in _leaves(path) or [None]:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", screwkit.ScrewkitWarning)
                try:
                    robot = screwkit.Robot.from_urdf(path, tip=tip)
                except screwkit.UrdfError as e:
                    rows.append((tip, "refused", str(e)))
                    continue
            # a loaded chain: fk at q = 0 is its home pose
            assert robot.dof >= 1 and np.allclose(robot.fk(np.zeros(robot.dof)), robot.home), (path, tip)
            ours = [w for w in caught if issubclass(w.category, screwkit.ScrewkitWarning)]
            rows.append((tip, "loaded with warnings" if ours else "loaded", ""))
        out[str(path.relative_to(robots))] = rows
    return out


def test_every_chain_of_example_robot_data_loads_or_is_refused_with_a_urdf_error() -> None:
    # Anything but a UrdfError (a ModelError, a panic, a crash) would have escaped survey().
    s = survey()
    assert len(s) == EXPECTED_FILES
    outcomes = Counter(outcome for rows in s.values() for _tip, outcome, _m in rows)
    assert {k: outcomes.get(k, 0) for k in EXPECTED} == EXPECTED, outcomes


def test_each_refusal_names_the_element_and_the_reason() -> None:
    robots = example_robot_data_dir()
    reasons: Counter[str] = Counter()
    for rel, rows in survey().items():
        text = (robots / rel).read_text()
        for _tip, outcome, message in rows:
            if outcome != "refused":
                continue
            m = re.match(r'URDF (robot|document|(link|joint) "([^"]+)"( <\w+>)?): (.+)', message)
            assert m, message
            if m.group(3):
                assert f'name="{m.group(3)}"' in text, f"{rel}: {message} names an element the file lacks"
            assert len(m.group(5)) > 20, message  # a reason, not a word
            reasons[_reason(message)] += 1
    assert dict(reasons) == EXPECTED_REASONS


@pytest.mark.filterwarnings("ignore")
def test_the_models_pinocchio_loads_and_we_refuse_are_the_listed_ones() -> None:
    robots = example_robot_data_dir()
    differences: dict[str, str] = {}
    pin_refuses = []
    for rel, rows in survey().items():
        try:
            pin.buildModelFromUrdf(str(robots / rel))
        except (RuntimeError, ValueError):
            pin_refuses.append(rel)
            continue
        ours = {_reason(m) for _t, outcome, m in rows if outcome == "refused"}
        ours.discard('link "…": the chain from "…" to "…" has no moving joint')
        if ours:
            differences[rel] = "mimic" if all("mimic" in r for r in ours) else "inertia"
    # ur3.urdf is a stub without links (Pinocchio refuses it too)
    assert pin_refuses == ["ur_description/urdf/ur3.urdf"]
    assert differences == EXPECTED_PIN_DIFFERENCES


def test_a_mimic_on_its_masters_chain_loads_as_independent_joints_and_says_so() -> None:
    # The PR2's gripper finger tips and Romeo's fingers: one ScrewkitWarning per such <mimic>,
    # naming the joint, the joint it follows, the multiplier and the offset (Pinocchio loads them
    # as independent joints by default; tests/test_*_pin.py compare the chains with it).
    robots = example_robot_data_dir()
    expected = {
        ("pr2_description/urdf/pr2.urdf", "r_gripper_l_finger_tip_link"): [
            ("r_gripper_l_finger_tip_joint", "r_gripper_l_finger_joint", "1")
        ],
        ("pr2_description/urdf/pr2.urdf", "l_gripper_l_finger_tip_link"): [
            ("l_gripper_l_finger_tip_joint", "l_gripper_l_finger_joint", "1")
        ],
        ("romeo_description/urdf/romeo.urdf", "LFinger13Link"): [
            ("LFinger12", "LHand", "1"),
            ("LFinger13", "LHand", "1"),
        ],
        ("romeo_description/urdf/romeo.urdf", "RFinger13Link"): [
            ("RFinger12", "RHand", "1"),
            ("RFinger13", "RHand", "1"),
        ],
    }
    for (rel, tip), mimics in expected.items():
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", screwkit.ScrewkitWarning)
            robot = screwkit.Robot.from_urdf(robots / rel, tip=tip)
        texts = [str(w.message) for w in caught if "URDF <mimic>" in str(w.message)]
        assert len(texts) == len(mimics), texts
        for text, (joint, master, multiplier) in zip(texts, mimics, strict=True):
            assert f'joint "{joint}" mimics joint "{master}" (multiplier {multiplier}, offset 0)' in text, text
            assert "independent joints" in text and "mimic=False" in text, text
        assert {j for j, _m, _k in mimics} | {m for _j, m, _k in mimics} <= set(robot.joint_names)
