"""screwkit.mr Chapters 4-5 (FKinBody, FKinSpace, JacobianBody, JacobianSpace): the book library's
docstring examples, and parity with the `modern_robotics` package on seeded random inputs."""

import modern_robotics as mr
import numpy as np
import pytest
import screwkit
from screwkit import mr as smr

# The examples from the docstrings of modern_robotics 1.1.1 (core.py), inputs and printed outputs.
FK_M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])
FK_BLIST = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]]).T
FK_SLIST = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]).T
FK_THETA = np.array([np.pi / 2.0, 3, np.pi])
FK_OUT = np.array([[0, 1, 0, -5], [1, 0, 0, 4], [0, 0, -1, 1.68584073], [0, 0, 0, 1]])
J_LIST = np.array([[0, 0, 1, 0, 0.2, 0.2], [1, 0, 0, 2, 0, 3], [0, 1, 0, 0, 2, 1], [1, 0, 0, 0.2, 0.3, 0.4]]).T
J_THETA = np.array([0.2, 1.1, 0.1, 1.2])
JB_OUT = np.array([
    [-0.04528405, 0.99500417, 0, 1],
    [0.74359313, 0.09304865, 0.36235775, 0],
    [-0.66709716, 0.03617541, -0.93203909, 0],
    [2.32586047, 1.66809, 0.56410831, 0.2],
    [-1.44321167, 2.94561275, 1.43306521, 0.3],
    [-2.06639565, 1.82881722, -1.58868628, 0.4],
])
JS_OUT = np.array([
    [0, 0.98006658, -0.09011564, 0.95749426],
    [0, 0.19866933, 0.4445544, 0.28487557],
    [1, 0, 0.89120736, -0.04528405],
    [0, 1.95218638, -2.21635216, -0.51161537],
    [0.2, 0.43654132, -2.43712573, 2.77535713],
    [0.2, 2.96026613, 3.23573065, 2.22512443],
])


def test_documented_examples():
    assert np.allclose(smr.FKinBody(FK_M, FK_BLIST, FK_THETA), FK_OUT, atol=1e-8)
    assert np.allclose(smr.FKinSpace(FK_M, FK_SLIST, FK_THETA), FK_OUT, atol=1e-8)
    assert np.allclose(smr.JacobianBody(J_LIST, J_THETA), JB_OUT, atol=1e-8)
    assert np.allclose(smr.JacobianSpace(J_LIST, J_THETA), JS_OUT, atol=1e-8)


def test_documented_examples_match_the_package():
    assert np.allclose(smr.FKinBody(FK_M, FK_BLIST, FK_THETA), mr.FKinBody(FK_M, FK_BLIST, FK_THETA), atol=1e-13)
    assert np.allclose(smr.FKinSpace(FK_M, FK_SLIST, FK_THETA), mr.FKinSpace(FK_M, FK_SLIST, FK_THETA), atol=1e-13)
    assert np.allclose(smr.JacobianBody(J_LIST, J_THETA), mr.JacobianBody(J_LIST, J_THETA), atol=1e-13)
    assert np.allclose(smr.JacobianSpace(J_LIST, J_THETA), mr.JacobianSpace(J_LIST, J_THETA), atol=1e-13)


@pytest.mark.parametrize("n", [1, 3, 6, 7])
def test_random_parity_with_the_package(n):
    rng = np.random.default_rng(100 + n)
    for _ in range(300):
        w = rng.normal(size=(n, 3))
        w /= np.linalg.norm(w, axis=1, keepdims=True)
        q = rng.normal(size=(n, 3))
        S = np.hstack([w, -np.cross(w, q) + rng.normal(size=(n, 1)) * w]).T  # screws with random pitch
        M = np.eye(4)
        M[:3, :3] = mr.MatrixExp3(mr.VecToso3(rng.normal(size=3)))
        M[:3, 3] = rng.normal(size=3)
        theta = rng.uniform(-np.pi, np.pi, n)
        assert np.allclose(smr.FKinSpace(M, S, theta), mr.FKinSpace(M, S, theta), atol=1e-12)
        assert np.allclose(smr.FKinBody(M, S, theta), mr.FKinBody(M, S, theta), atol=1e-12)
        assert np.allclose(smr.JacobianSpace(S, theta), mr.JacobianSpace(S, theta), atol=1e-12)
        assert np.allclose(smr.JacobianBody(S, theta), mr.JacobianBody(S, theta), atol=1e-12)


def test_plain_lists_and_one_joint():
    S = [0, 0, 1, 0, 0, 0]
    assert np.allclose(smr.FKinSpace(np.eye(4).tolist(), np.array([S]).T.tolist(), [0.5])[:2, :2],
                       [[np.cos(0.5), -np.sin(0.5)], [np.sin(0.5), np.cos(0.5)]])
    assert smr.JacobianSpace(S, [0.5]).shape == (6, 1)


def test_bad_input_is_refused():
    with pytest.raises(screwkit.ShapeError):
        smr.FKinSpace(FK_M, FK_SLIST, [0.1, 0.2])  # three screws, two angles
    with pytest.raises(screwkit.ShapeError, match=r"\(6, n\)"):
        smr.JacobianSpace(FK_SLIST.T, FK_THETA)  # rows instead of columns
    # not a refusal: an M that is not a transformation gets the book's product, with a warning
    with pytest.warns(screwkit.NotARotationWarning, match="FKinSpace: M is not a rigid transformation"):
        T = smr.FKinSpace(np.diag([2.0, 2.0, 2.0, 1.0]), FK_SLIST, FK_THETA)
    np.testing.assert_allclose(T, mr.FKinSpace(np.diag([2.0, 2.0, 2.0, 1.0]), FK_SLIST, FK_THETA), rtol=1e-12,
                               atol=1e-14)
    with pytest.raises(screwkit.NonFiniteError):
        smr.JacobianBody(J_LIST, [0.2, np.nan, 0.1, 1.2])
