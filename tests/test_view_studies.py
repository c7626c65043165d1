"""The reachability overlay of screwkit.view as a person sees it, in a real headless Chromium (the
pattern and helpers of test_view.py): the voxels are drawn where the map is, in the ramp's colours
from low to high score, the cut shows the inside, and its screenshot is taken (into docs/images/reach_ur5_view.png with
`make screenshots`). A missing browser is a failure, not a skip."""

from __future__ import annotations

import numpy as np
import pytest
import screwkit
from screwkit import robots, studies
from test_view import FAST, changed, open_viewer, page, save_docs_screenshot, settled  # noqa: F401 - page: a fixture


@pytest.fixture(scope="module")
def reach_map():
    return studies.reachability(robots.load("ur5"), voxel=0.08, orientations=16, progress=False)


def near(shot: np.ndarray, rgb, tol: int = 40) -> int:
    return int((np.abs(shot - np.asarray(rgb, dtype=np.int16)).max(axis=2) <= tol).sum())


def test_the_reachability_voxels_are_drawn_in_the_ramps_colours(page, reach_map):  # noqa: F811
    from screwkit.view import Viewer
    from screwkit.view._reach import RAMP, score_colors, visible_voxels

    np.testing.assert_array_equal(score_colors([0.0, 1.0]), RAMP[[0, -1]].astype(np.uint8))
    assert len(visible_voxels(reach_map, 0.0, "y")) < len(visible_voxels(reach_map, 0.0, None)) \
        == int(reach_map.reachable.sum())
    q = np.array([0.0, -1.2, 1.4, -1.6, -1.57, 0.0])
    with Viewer(robots.load("ur5"), **FAST) as v:
        v.show(q)
        empty = open_viewer(page, v)
        v.show_reachability(reach_map, cut="-y")
        drawn = settled(page, unlike=empty)
        voxels = changed(drawn, empty)
        assert voxels.sum() > 20_000, f"the voxels cover only {voxels.sum()} pixels"
        # The well-reached inside (yellow-green) and the fringe (purple-blue) both show.
        assert near(drawn, RAMP[-1]) + near(drawn, RAMP[-2]) > 500
        assert near(drawn, RAMP[0]) + near(drawn, RAMP[1]) > 200
        save_docs_screenshot(page, "reach_ur5_view")
        with pytest.raises(screwkit.ScrewkitError, match="cut"):
            v.show_reachability(reach_map, cut="w")
        with pytest.raises(screwkit.ScrewkitError, match="ReachabilityMap"):
            v.show_reachability(np.zeros(3))
        with pytest.raises(screwkit.ScrewkitError, match="no voxel"):
            v.show_reachability(reach_map, min_score=1.5)
