"""The built-in `panda` carries the inertias of example-robot-data's Panda URDF: its dynamics against
Pinocchio's RNEA and CRBA on that URDF (the arm without the hand: the built-in's end effector is the
flange, `panda_link8`).

The tolerance is relative, per state: ‖got − expected‖∞ ≤ 1e-9 · max(1, ‖expected‖∞).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from helpers import urdf_path
from screwkit import robots

TOL = 1e-9
HAND = ("panda_hand", "panda_hand_tcp", "panda_leftfinger", "panda_rightfinger")


@pytest.fixture(scope="module")
def arm():
    """Pinocchio's model of the URDF with the hand's links and joints taken out."""
    root = ET.parse(urdf_path("panda_description/urdf/panda.urdf")).getroot()
    for element in list(root):
        if element.tag == "link" and element.get("name") in HAND:
            root.remove(element)
        if element.tag == "joint" and element.find("child").get("link") in HAND:
            root.remove(element)
    model = pin.buildModelFromXML(ET.tostring(root, encoding="unicode"))
    assert [model.names[j] for j in range(1, model.njoints)] == [f"panda_joint{i}" for i in range(1, 8)]
    return model, model.createData()


def close(got, expected):
    assert np.abs(got - expected).max() <= TOL * max(1.0, float(np.abs(expected).max()))


def test_the_builtin_panda_has_the_urdfs_inertias_and_dynamics(arm):
    model, data = arm
    panda = robots.load("panda")
    assert panda.inertias is not None and panda.inertias.shape == (7, 6, 6)
    masses = panda.inertias[:, 3, 3]
    np.testing.assert_allclose(masses, [model.inertias[j].mass for j in range(1, 8)], rtol=1e-15)
    rng = np.random.default_rng(2023)
    g = np.array([0.0, 0.0, -9.81])
    model.gravity = pin.Motion(g, np.zeros(3))
    lower, upper = panda.lower, panda.upper
    for _ in range(100):
        q = rng.uniform(lower, upper)
        dq, ddq = rng.normal(size=7), rng.normal(size=7)
        close(panda.inverse_dynamics(q, dq, ddq, gravity=g), pin.rnea(model, data, q, dq, ddq))
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        close(panda.mass_matrix(q), M)
        close(panda.forward_dynamics(q, dq, np.zeros(7), gravity=g), pin.aba(model, data, q, dq, np.zeros(7)))
    # ... and its end effector is Pinocchio's panda_link8
    q = rng.uniform(lower, upper)
    pin.framesForwardKinematics(model, data, q)
    np.testing.assert_allclose(panda.fk(q), data.oMf[model.getFrameId("panda_link8")].homogeneous, atol=1e-12)
