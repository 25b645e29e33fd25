"""The figures: they are written, they are images, and the region map they draw is consistent."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import antipodal as ap
from antipodal import plotting
from conftest import ellipse_points, waist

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


# --- the figures' defects, one test each -------------------------------------------------------


def _square() -> ap.BSplineCurve:
    """A rounded square whose sides are straight (four collinear control points each): two families."""
    side = np.linspace(-1.0, 1.0, 4)[:-1]
    pts = [(1, y) for y in side] + [(-x, 1) for x in side] + [(-1, -y) for y in side] + [(x, -1) for x in side]
    return ap.BSplineCurve(np.array(pts, dtype=float), closed=True)


def _object_axes(curve: ap.BSplineCurve, res: ap.GraspResult) -> Any:
    plt = plotting._pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 7.0))
    plotting.draw_object(ax, curve, res)
    fig.canvas.draw()
    return fig, ax


@pytest.mark.parametrize("name", ["example", "ellipse", "square"])
def test_object_figure_keeps_its_labels_inside_the_axes_and_the_legend_outside(
    name: str, example_curve: ap.BSplineCurve, ellipse: ap.BSplineCurve
) -> None:
    curve = {"example": example_curve, "ellipse": ellipse, "square": _square()}[name]
    res = ap.find_grasps(curve, mu=0.3)
    if name == "square":
        assert res.families  # the legend must not cover them
    fig, ax = _object_axes(curve, res)
    box = ax.get_window_extent()
    labels = [t for t in ax.texts if t.get_text().startswith("global")]
    assert labels, "no global max / min label"
    for t in labels:
        e = t.get_window_extent()
        assert box.x0 <= e.x0 and e.x1 <= box.x1 and box.y0 <= e.y0 and e.y1 <= box.y1, (t.get_text(), e, box)
    legend = ax.get_legend().get_window_extent()
    assert legend.x0 >= box.x1  # beside the axes: it covers no family, chord or label
    plotting._pyplot().close(fig)


def test_object_legend_shows_the_kind_markers(example_curve: ap.BSplineCurve,
                                              example_result: ap.GraspResult) -> None:
    fig, ax = _object_axes(example_curve, example_result)
    handles = {h.get_label(): h for h in ax.get_legend().legend_handles}
    for kind in {c.kind for c in example_result.critical_points}:
        h = handles[kind]
        assert h.get_marker() == plotting.KIND_MARKERS[kind] and h.get_linestyle() == "-", kind
        assert h.get_color() == plotting.KIND_COLORS[kind]
    plotting._pyplot().close(fig)


def test_region_figure_shows_the_boundary_boxes(example_curve: ap.BSplineCurve,
                                                example_result: ap.GraspResult, tmp_path: Path) -> None:
    import matplotlib.colors as mcolors

    boxes = example_curve.region_boxes(0.3, 7)
    img = _image(plotting.save_regions_figure(example_curve, example_result, tmp_path / "r.png"))[..., :3]
    for col, sense in ((4, "squeezing"), (5, "expanding")):
        if not np.any(boxes[:, col] == 0.5):
            continue
        target = np.array(mcolors.to_rgb(plotting.REGION_COLORS[sense][1]))
        count = int(np.sum(np.all(np.abs(img - target) < 0.05, axis=-1)))
        assert count > 1500, f"{sense} boundary: {count} pixels"  # an outline, not a 1-px fringe


def _contact_axes_of(draw: str, curve: ap.BSplineCurve, res: ap.GraspResult) -> Any:
    plt = plotting._pyplot()
    fig, ax = plt.subplots(figsize=(8.0, 6.5))
    if draw == "regions":
        plotting.draw_regions(ax, curve, res, res.mu, depth=5)
    else:
        plotting.draw_energy(fig, ax, curve, res, res.kappa, resolution=61)
    return fig, ax


@pytest.mark.parametrize("draw", ["regions", "energy"])
def test_contact_space_marks_every_periodic_copy(draw: str, example_curve: ap.BSplineCurve,
                                                 example_result: ap.GraspResult) -> None:
    n = float(example_curve.n_segments)
    fig, ax = _contact_axes_of(draw, example_curve, example_result)
    lo, hi = ax.get_xlim()
    assert lo < 0.0 and hi > n and ax.get_ylim() == (lo, hi)  # the border's markers are whole
    marks = np.vstack([c.get_offsets() for c in ax.collections if str(c.get_gid()).startswith("critical-")])
    near = 0
    for c in example_result.critical_points:
        for a, b in (c.params, c.params[::-1]):
            expected = [(a, b)]
            # a point within the window's margin of an edge shows again across the opposite edge
            for da in (-n, 0.0, n):
                for db in (-n, 0.0, n):
                    if (da or db) and lo <= a + da <= hi and lo <= b + db <= hi:
                        expected.append((a + da, b + db))
            near += len(expected) - 1
            for p in expected:
                assert np.min(np.linalg.norm(marks - np.array(p), axis=1)) < 1e-9, (c.kind, p)
    assert len(marks) == 2 * len(example_result.critical_points) + near
    # Example 1's global max sits at u2 = 0.07: the peak shows four times, at (4, 0.07), (0.07, 4)
    # and across the border at (4, 8.07), (8.07, 4), and each is marked
    g = example_result.global_max
    assert g is not None and min(g.params) < 0.1
    u1, u2 = max(g.params), min(g.params)
    for p in ((u1, u2), (u2, u1), (u1, u2 + n), (u2 + n, u1)):
        assert np.min(np.linalg.norm(marks - np.array(p), axis=1)) < 1e-9, p
    plotting._pyplot().close(fig)


def test_status_text_says_what_was_proved(example_result: ap.GraspResult) -> None:
    assert plotting.status_text(example_result) == "certified (proved)"
    multistart = dataclasses.replace(example_result, certified=False, proof={**example_result.proof, "method": "multistart"})
    assert plotting.status_text(multistart).startswith("not certified (multistart")
    assert "True" not in plotting.status_text(multistart)


@pytest.fixture(scope="module")
def waist_multistart() -> ap.GraspResult:
    return ap.find_grasps(waist(), mu=0.3, method="multistart")


def test_3d_figure_title_and_ticks(waist_multistart: ap.GraspResult) -> None:
    from antipodal.plotting3d import surface_figure

    fig = surface_figure(waist(), waist_multistart)
    title = fig._suptitle.get_text()  # type: ignore[union-attr]
    assert "not certified (multistart" in title and "certified True" not in title
    fig.canvas.draw()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            boxes = [t.get_window_extent() for t in axis.get_ticklabels() if t.get_visible() and t.get_text()]
            assert len(boxes) >= 2
            for i, a in enumerate(boxes):  # no two tick labels of one axis overlap
                for b in boxes[i + 1 :]:
                    assert not a.overlaps(b), (axis.axis_name, a, b)
        handles = ax.get_legend().legend_handles
        assert all(h.get_marker() not in (None, "None", "") for h in handles)
    plotting._pyplot().close(fig)


def test_3d_figure_title_when_proved() -> None:
    from antipodal.plotting3d import surface_figure

    res = ap.find_grasps(waist(), mu=0.3, method="certified")
    assert res.certified
    fig = surface_figure(waist(), res)
    assert "certified (proved)" in fig._suptitle.get_text()  # type: ignore[union-attr]
    plotting._pyplot().close(fig)


def test_tables_print_no_negative_zero(waist_multistart: ap.GraspResult) -> None:
    from antipodal._report import fmt, format_table

    text = format_table(waist_multistart)
    assert not re.search(r"-0\.0+(?![0-9])", text), text
    assert fmt(-0.0004) == "0.000" and fmt(-0.0006) == "-0.001" and fmt(0.0) == "0.000" and fmt(-2.5, 1) == "-2.5"
