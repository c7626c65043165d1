"""screwkit.plot.reachability_slice: the image is the map's layer, voxel by voxel, with its labels,
and bad input is a ScrewkitError."""

from __future__ import annotations

import io

import numpy as np
import pytest
import screwkit
from screwkit import plot, robots, studies


@pytest.fixture(scope="module")
def reach_map():
    return studies.reachability(robots.load("ur5"), voxel=0.15, orientations=8, progress=False)


def png(fig) -> bytes:
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=60)
    data = out.getvalue()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    return data


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_the_slice_is_the_maps_layer_voxel_by_voxel(reach_map, axis):
    fig = plot.reachability_slice(reach_map, axis=axis)
    png(fig)
    ax = fig.axes[0]
    image = np.asarray(ax.get_images()[0].get_array().filled(np.nan))
    a = "xyz".index(axis)
    layer = np.abs(reach_map.centers[:, a] - reach_map.sphere_center[a]) < 1e-9
    # Every voxel of the layer sits in the image at its place, with its score; the rest is blank.
    assert np.count_nonzero(np.isfinite(image)) == layer.sum()
    u, v = [i for i in range(3) if i != a]
    n = image.shape[0] // 2
    iu = np.round((reach_map.centers[layer, u] - reach_map.sphere_center[u]) / reach_map.voxel).astype(int)
    iv = np.round((reach_map.centers[layer, v] - reach_map.sphere_center[v]) / reach_map.voxel).astype(int)
    np.testing.assert_array_equal(image[iv + n, iu + n], reach_map.score[layer])
    assert ax.get_xlabel() == f"{'xyz'[u]} (m)" and ax.get_ylabel() == f"{'xyz'[v]} (m)"
    assert fig.axes[1].get_ylabel() == "fraction of orientations reached"
    assert "ur5" in ax.get_title()


def test_a_slice_off_centre_and_of_manipulability(reach_map):
    at = reach_map.sphere_center[2] + 0.31  # the nearest layer: two voxels up
    fig = plot.reachability_slice(reach_map, "z", at, value="manipulability")
    png(fig)
    image = fig.axes[0].get_images()[0].get_array().filled(np.nan)
    layer = np.abs(reach_map.centers[:, 2] - reach_map.sphere_center[2] - 0.30) < 1e-9
    assert np.nanmax(image) == reach_map.manipulability[layer].max() > 0
    assert "z = 0.389 m" in fig.axes[0].get_title()


def test_bad_input_is_a_screwkit_error(reach_map):
    for kwargs, match in [({"axis": "w"}, "axis"), ({"at": 5.0}, "outside the reach sphere"),
                          ({"at": float("nan")}, "outside"), ({"value": "volume"}, "value")]:
        with pytest.raises(screwkit.ScrewkitError, match=match):
            plot.reachability_slice(reach_map, **kwargs)
