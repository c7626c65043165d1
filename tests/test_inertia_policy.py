"""What screwkit does with a doubtful inertia: refuse, or load and warn (`ScrewkitWarning`).

The policy (`SpatialInertia` and `Robot::new` in the core): a G that is not of rigid-body form is
refused by `Robot.from_screws`, while `screwkit.mr` takes any symmetric positive semi-definite
Glist as the book library does; a rotational inertia that misses positive semi-definiteness or the
triangle inequality by a relative 1e-6 loads with a warning; a link that never moves on the chosen
chain (the base, links fixed to it) cannot change the dynamics, so a bad inertia there is a
warning, not an error. The real cases are TIAGo's antennas and Romeo's root link, both fixed to
the base, which Pinocchio loads too (TIAGo's arm is cross-checked against Pinocchio with the other
arms, `pinocchio_helpers.ARM_CHAINS`).
"""

from __future__ import annotations

import warnings

import modern_robotics as mr_ref
import numpy as np
import pytest
import screwkit
from helpers import urdf_path
from screwkit import mr

TIAGO = "tiago_description/robots/tiago.urdf"
ROMEO_LAAS = "romeo_description/urdf/romeo_laas_small.urdf"


def loaded_warnings(path: str, **chain) -> tuple[screwkit.Robot, list[str]]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = screwkit.Robot.from_urdf(path, **chain)
    assert all(issubclass(w.category, screwkit.ScrewkitWarning) for w in caught), [str(w) for w in caught]
    return robot, [str(w.message) for w in caught]


def test_screwkit_warning_is_a_user_warning() -> None:
    assert issubclass(screwkit.ScrewkitWarning, UserWarning)


def test_tiago_loads_and_warns_about_its_antennas_only() -> None:
    # base_antenna_{left,right}_link: principal moments (-3.5e-8, 3.5e-8, 9.1e-8), fixed to the base.
    robot, messages = loaded_warnings(urdf_path(TIAGO), base="torso_lift_link", tip="arm_7_link")
    assert robot.dof == 7
    assert len(messages) == 2, messages
    assert any("base_antenna_left_link" in m for m in messages), messages
    assert any("base_antenna_right_link" in m for m in messages), messages
    assert all("-3.5" in m for m in messages), messages


def test_romeo_arm_loads_although_its_root_link_is_not_positive_semi_definite() -> None:
    # romeo_laas_small.urdf's root `body` has a smallest principal moment of -2.1e-2 kg·m².
    robot, messages = loaded_warnings(urdf_path(ROMEO_LAAS), tip="LArm_effector")
    assert robot.dof > 0
    assert any("body" in m for m in messages), messages
    assert any("-2.1" in m for m in messages), messages


def test_a_moving_link_with_a_bad_inertia_is_still_refused() -> None:
    # Romeo's hip-pitch links (smallest moment -2.7e-3, 7 % of their scale) move with the legs.
    with pytest.raises(screwkit.UrdfError, match="HipPitch"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", screwkit.ScrewkitWarning)
            screwkit.Robot.from_urdf(urdf_path(ROMEO_LAAS), tip="l_ankle")


def general_g() -> np.ndarray:
    """Symmetric positive definite, but not of rigid-body form (the linear block is not m·1)."""
    g = np.diag([0.1, 0.2, 0.3, 2.0, 3.0, 4.0])
    g[0, 4] = g[4, 0] = 0.05
    return g


def test_from_screws_refuses_a_g_not_of_rigid_body_form() -> None:
    m_home = np.eye(4)
    m_home[0, 3] = 1.0
    frames = np.stack([np.eye(4), m_home])
    with pytest.raises(screwkit.ScrewkitError, match="rigid"):
        screwkit.Robot.from_screws(
            m_home, np.array([[0, 0, 1, 0, 0, 0]]).T, link_frames=frames, inertias=general_g()[None], frame="space"
        )


def test_mr_takes_any_glist_as_the_book_library_does() -> None:
    # The book library's InverseDynamics on a one-link chain with a general G.
    m01 = np.eye(4)
    m12 = np.eye(4)
    m12[0, 3] = 1.0
    mlist = np.array([m01, m12])
    glist = np.array([general_g()])
    slist = np.array([[0, 0, 1, 0, 0, 0]]).T
    args = ([0.4], [0.3], [0.2], [0, 0, -9.81], [0.1, 0, 0, 0, 0.2, 0], mlist, glist, slist)
    expected = mr_ref.InverseDynamics(*args)
    np.testing.assert_allclose(mr.InverseDynamics(*args), expected, rtol=1e-12, atol=1e-12)
