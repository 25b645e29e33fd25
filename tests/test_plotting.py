"""The figures: they are written, they are images, and the region map they draw is consistent."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import antipodal as ap
from antipodal import plotting
from conftest import ellipse_points

matplotlib = pytest.importorskip("matplotlib")


def _image(path: Path) -> np.ndarray:
    import matplotlib.image as mpimg

    img = mpimg.imread(path)
    assert img.ndim == 3 and img.shape[0] > 300 and img.shape[1] > 300
    return img


def test_write_figures(example_curve: ap.BSplineCurve, example_result: ap.GraspResult, tmp_path: Path) -> None:
    paths = plotting.write_figures(example_curve, example_result, tmp_path / "out")
    assert [p.name for p in paths] == ["fig4_grasps.png", "fig5_regions.png", "fig6_energy.png"]
    for p in paths:
        img = _image(p)
        assert img[..., :3].std() > 0.05  # not a blank canvas


def test_object_figure_colours_the_kinds(example_curve: ap.BSplineCurve, example_result: ap.GraspResult,
                                         tmp_path: Path) -> None:
    import matplotlib.colors as mcolors

    img = _image(plotting.save_object_figure(example_curve, example_result, tmp_path / "o.png"))
    rgb = img[..., :3].reshape(-1, 3)
    for kind in ("max", "saddle", "min"):
        target = np.array(mcolors.to_rgb(plotting.KIND_COLORS[kind]))
        assert np.sum(np.all(np.abs(rgb - target) < 0.02, axis=1)) > 200, kind


def test_pieces_get_the_object_figure_only(tmp_path: Path) -> None:
    pts = ellipse_points()
    pieces = [ap.BSplineCurve(np.array([pts[(12 + k) % 16] for k in range(11)]), closed=False),
              ap.BSplineCurve(np.array([pts[(4 + k) % 16] for k in range(11)]), closed=False)]
    res = ap.find_grasps(pieces, mu=0.3)
    paths = plotting.write_figures(pieces, res, tmp_path)
    assert [p.name for p in paths] == ["fig4_grasps.png"]
    _image(paths[0])


def test_stadium_families_are_drawn(stadium: ap.BSplineCurve, tmp_path: Path) -> None:
    res = ap.find_grasps(stadium, mu=0.3)
    assert res.families
    for p in plotting.write_figures(stadium, res, tmp_path):
        _image(p)


def test_region_boxes_tile_the_contact_space(example_curve: ap.BSplineCurve) -> None:
    boxes = example_curve.region_boxes(0.3, 6)
    assert boxes.ndim == 2 and boxes.shape[1] == 6
    area = np.sum((boxes[:, 1] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 2]))
    assert np.isclose(area, 64.0)
    assert set(np.unique(boxes[:, 4:])) <= {0.0, 0.5, 1.0}
    assert not np.any((boxes[:, 4] == 1.0) & (boxes[:, 5] == 1.0))  # F- and F+ are disjoint


def test_region_boxes_agree_with_the_pointwise_test(example_curve: ap.BSplineCurve,
                                                     example_result: ap.GraspResult) -> None:
    boxes = example_curve.region_boxes(0.3, 6)
    rng = np.random.default_rng(1)
    for u1, u2 in rng.uniform(0, 8, size=(300, 2)):
        if abs(u1 - u2) < 1e-3:
            continue
        row = boxes[(boxes[:, 0] <= u1) & (u1 < boxes[:, 1]) & (boxes[:, 2] <= u2) & (u2 < boxes[:, 3])]
        assert len(row) == 1
        sense = example_curve.force_closure(u1, u2, 0.3)
        sq, ex = row[0, 4], row[0, 5]
        if sq == 1.0:
            assert sense == "squeezing"
        if ex == 1.0:
            assert sense == "expanding"
        if sq == 0.0:
            assert sense != "squeezing"
        if ex == 0.0:
            assert sense != "expanding"
    for c in example_result.critical_points:  # every (squeezing) critical point is inside F-
        u1, u2 = c.params
        row = boxes[(boxes[:, 0] <= u1) & (u1 < boxes[:, 1]) & (boxes[:, 2] <= u2) & (u2 < boxes[:, 3])]
        assert row[0, 4] > 0.0
