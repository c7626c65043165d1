"""screwkit.studies on this machine: the orientations are spread evenly, the reach sphere holds the
arm, the reachability scores agree with the book library's own IK (`modern_robotics.IKinSpace`,
which nobody here wrote), the data sets' poses are the book's FK of their configurations, and the
results do not depend on how the work is cut. Bad input is one clear StudyError. The cluster runs
are in test_studies_cluster.py."""

from __future__ import annotations

import modern_robotics as mr
import numpy as np
import pytest
import screwkit
from screwkit import robots, so3, studies
from screwkit.studies import IkDataset, ReachabilityMap, StudyError, _reach


@pytest.fixture(scope="module")
def ur5():
    return robots.load("ur5")


@pytest.fixture(scope="module")
def coarse(ur5):
    return studies.reachability(ur5, voxel=0.2, orientations=12, progress=False)


def geodesic_separation(R: np.ndarray) -> float:
    rel = np.einsum("aji,bjk->abik", R, R)
    angle = np.arccos(np.clip((np.trace(rel, axis1=2, axis2=3) - 1.0) / 2.0, -1.0, 1.0))
    np.fill_diagonal(angle, np.inf)
    return float(angle.min())


def test_the_orientations_are_rotations_spread_evenly_on_so3():
    R = studies.orientation_set(64)
    assert R.shape == (64, 3, 3) and bool(np.all(so3.is_rotation(R)))
    np.testing.assert_array_equal(R, studies.orientation_set(64))  # deterministic
    # Under the uniform (Haar) measure E[R] = 0; the spiral's mean goes to 0 fast.
    assert np.abs(studies.orientation_set(4096).mean(axis=0)).max() < 1e-3
    # No two samples close together: the spiral's smallest separation is more than twice that of
    # any of 20 sets of 64 uniformly random rotations.
    rng = np.random.default_rng(0)
    random_best = 0.0
    for _ in range(20):
        q = rng.normal(size=(64, 4))
        random_best = max(random_best, geodesic_separation(so3.from_quaternion(q / np.linalg.norm(q, axis=1)[:, None])))
    assert geodesic_separation(R) > 2.0 * random_best


@pytest.mark.parametrize("name", ["ur5", "panda", "three_link", "planar_3r"])
def test_the_reach_sphere_holds_the_tool_at_every_configuration(name):
    robot = robots.load(name)
    center, radius = studies.reach_sphere(robot)
    rng = np.random.default_rng(1)
    lo, hi = np.maximum(robot.lower, -7.0), np.minimum(robot.upper, 7.0)
    q = rng.uniform(lo, hi, size=(20_000, robot.dof))
    T = np.array([mr.FKinSpace(robot.home, robot.screws_space, qi) for qi in q[:200]])
    np.testing.assert_allclose(T, robot.fk(q[:200]), atol=1e-12)
    distance = np.linalg.norm(robot.fk(q)[:, :3, 3] - center, axis=1)
    assert distance.max() <= radius + 1e-9
    assert distance.max() > 0.8 * radius  # and not a loose bound


def test_ur5_scores_agree_with_the_book_librarys_ik(ur5, coarse):
    # Single targets (voxel centre, orientation): reachable by the closed form if and only if the
    # book's Newton-Raphson converges from one of a few random starts. Its solutions are wrapped
    # to (−π, π], inside the UR5's limits (±2π, the elbow ±π), so there limits do not decide.
    rotations = studies.orientation_set(12)
    rng = np.random.default_rng(4)
    agree, n = 0, 24
    for _ in range(n):
        v, j = int(rng.integers(len(coarse))), int(rng.integers(12))
        ours = _reach._chunk(ur5, coarse.centers[v:v + 1], rotations[j:j + 1], "closed-form", 0, 0)[0][0] > 0
        T = _reach._targets(coarse.centers[v:v + 1], rotations[j:j + 1])[0]
        theirs = any(mr.IKinSpace(ur5.screws_space, ur5.home, T, rng.uniform(-np.pi, np.pi, 6), 1e-8, 1e-8)[1]
                     for _ in range(6))
        assert ours or not theirs, f"the book's IK reaches voxel {v}, orientation {j}; the map says not"
        agree += ours == theirs
    assert agree >= 0.8 * n


def test_the_map_counts_every_orientation_and_its_best_manipulability(ur5, coarse):
    assert coarse.centers.shape == (len(coarse), 3) and coarse.method == "closed-form"
    assert np.all(np.linalg.norm(coarse.centers - coarse.sphere_center, axis=1) <= coarse.sphere_radius)
    np.testing.assert_array_equal(coarse.score * 12, np.round(coarse.score * 12))
    assert 0.0 <= coarse.score.min() and coarse.score.max() == 1.0
    assert np.all((coarse.manipulability > 0) == coarse.reachable)
    # The best manipulability at one voxel, from the book's Jacobian: the largest √det(J Jᵀ) among
    # every closed-form solution of every orientation.
    v = int(np.argmax(coarse.score * (coarse.manipulability > 0)))
    T = _reach._targets(coarse.centers[v:v + 1], studies.orientation_set(12))
    best = max(np.sqrt(abs(np.linalg.det(J @ J.T)))
               for sols in ur5.ik_all(T) for q in sols for J in [mr.JacobianSpace(ur5.screws_space, q)])
    np.testing.assert_allclose(coarse.manipulability[v], best, rtol=1e-9)
    # On axis 1 nothing is reached: the wrist centre must stay d4 = 0.109 m off axis 1 (the
    # shoulder offset) and the flange is only d6 = 0.082 m from it.
    on_axis = np.linalg.norm(coarse.centers[:, :2], axis=1) < 1e-9
    assert on_axis.sum() >= 9 and not coarse.reachable[on_axis].any()
    # Beyond the arm's reach (0.95 m, sampled above) nothing is reached.
    far = np.linalg.norm(coarse.centers - coarse.sphere_center, axis=1) > 1.0
    assert far.any() and not coarse.reachable[far].any()


def test_numerical_scores_are_a_lower_bound_of_the_closed_form(ur5):
    exact = studies.reachability(ur5, voxel=0.3, orientations=6, progress=False)
    numeric = studies.reachability(ur5, voxel=0.3, orientations=6, method="numerical", progress=False)
    assert numeric.method == "numerical" and np.all(numeric.score <= exact.score)
    assert numeric.score.sum() >= 0.8 * exact.score.sum()


def test_results_do_not_depend_on_the_chunk_size(ur5, coarse):
    for chunk in (1, 7, 100_000):
        assert studies.reachability(ur5, voxel=0.2, orientations=12, chunk_size=chunk, progress=False) == coarse
    data = studies.ik_dataset(ur5, 50, seed=9, progress=False)
    assert studies.ik_dataset(ur5, 50, seed=9, chunk_size=7, progress=False) == data
    assert studies.ik_dataset(ur5, 20, seed=9, progress=False) == IkDataset(
        *(getattr(data, f)[:20] for f in ("q_sampled", "T", "q", "converged", "error_omega", "error_v")), "ur5", 9)
    assert studies.ik_dataset(ur5, 50, seed=10, progress=False) != data


def test_the_ik_dataset_is_the_book_librarys_fk_of_in_limit_configurations():
    panda = robots.load("panda")
    data = studies.ik_dataset(panda, 200, seed=2, progress=False)
    assert data.T.shape == (200, 4, 4) and data.q.shape == (200, 7) and data.converged.dtype == bool
    assert np.all((data.q_sampled >= panda.lower) & (data.q_sampled <= panda.upper))
    T_book = np.array([mr.FKinSpace(panda.home, panda.screws_space, q) for q in data.q_sampled])
    np.testing.assert_allclose(data.T, T_book, atol=1e-12)
    ok = data.converged
    assert ok.mean() > 0.9
    assert np.all((data.q[ok] >= panda.lower - 1e-12) & (data.q[ok] <= panda.upper + 1e-12))
    T_found = np.array([mr.FKinSpace(panda.home, panda.screws_space, q) for q in data.q[ok]])
    np.testing.assert_allclose(T_found, data.T[ok], atol=1e-5)
    assert np.all(data.error_omega[ok] <= 1e-6) and np.all(data.error_v[ok] <= 1e-6)


def test_save_and_load_round_trip(tmp_path, coarse):
    coarse.save(tmp_path / "reach.npz")
    assert ReachabilityMap.load(tmp_path / "reach.npz") == coarse
    data = studies.ik_dataset(robots.load("ur5"), 10, progress=False)
    data.save(tmp_path / "ik.npz")
    assert IkDataset.load(tmp_path / "ik.npz") == data
    (tmp_path / "junk.npz").write_bytes(b"not a map")
    with pytest.raises(StudyError, match="not a screwkit reachability map"):
        ReachabilityMap.load(tmp_path / "junk.npz")
    with pytest.raises(StudyError, match="not a screwkit IK data set"):
        IkDataset.load(tmp_path / "reach.npz")
    with pytest.raises(StudyError):
        ReachabilityMap.load(tmp_path / "missing.npz")


def test_sweep_here_keeps_the_input_order():
    assert studies.sweep(lambda x: -x, range(5)) == [0, -1, -2, -3, -4]
    assert studies.sweep(str, []) == []


@pytest.mark.parametrize("voxel", [0.0, -0.1, float("nan"), float("inf"), "a", None])
def test_a_bad_voxel_is_a_study_error(ur5, voxel):
    with pytest.raises(StudyError, match="voxel"):
        studies.reachability(ur5, voxel=voxel)


def test_bad_input_is_a_study_error(ur5):
    cases = [
        (lambda: studies.ik_dataset(ur5, 0), "n"),
        (lambda: studies.ik_dataset(ur5, -3), "n"),
        (lambda: studies.ik_dataset(ur5, 2.5), "n"),
        (lambda: studies.ik_dataset(ur5, 10, seed=-1), "seed"),
        (lambda: studies.ik_dataset("ur5", 10), "screwkit.Robot"),
        (lambda: studies.reachability(ur5, orientations=0), "orientations"),
        (lambda: studies.reachability(ur5, chunk_size=0), "chunk_size"),
        (lambda: studies.reachability(ur5, method="guess"), "method"),
        (lambda: studies.reachability(robots.load("panda"), method="closed-form"), "no closed form"),
        (lambda: studies.sweep(42, [1]), "callable"),
    ]
    for call, match in cases:
        with pytest.raises(StudyError, match=match):
            call()
    assert issubclass(StudyError, screwkit.ScrewkitError)


def test_import_screwkit_does_not_import_dask():
    import subprocess
    import sys

    code = ("import sys, screwkit, screwkit.studies; from screwkit import robots; "
            "screwkit.studies.reachability(robots.load('ur5'), voxel=0.5, orientations=2); "
            "print(sorted(m for m in ('dask', 'distributed', 'typer') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
