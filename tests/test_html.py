"""The interactive HTML view: the page's content, the CLI option, the optional plotly dependency,
and the page loaded in a real headless Chromium (no JS error, the plot rendered, and a screenshot
that shows the object and the grasps in their colours)."""

from __future__ import annotations

import base64
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import antipodal as ap
from antipodal import interactive
from conftest import ellipse_points, run_cli, waist

pytest.importorskip("plotly")

WINDOW = (1280, 1000)


@pytest.fixture(scope="module")
def waist_result() -> ap.GraspResult:
    return ap.find_grasps(waist(), mu=0.3)


@pytest.fixture(scope="module")
def example_plan(example_curve: ap.BSplineCurve) -> ap.Plan:
    return ap.plan_grasps(example_curve, mu=0.3, gripper=ap.Gripper(max_opening=1.5, radius=0.04, finger_length=0.2))


def _result_json(page: str) -> dict[str, Any]:
    m = re.search(r'<script type="application/json" id="antipodal-result">(.*?)</script>', page, re.S)
    assert m is not None
    return json.loads(m.group(1).replace("<\\/", "</"))


def _figure_data(page: str) -> list[dict[str, Any]]:
    """The traces plotly was given (the first argument list of Plotly.newPlot)."""
    m = re.search(r'Plotly\.newPlot\(\s*"antipodal-plot",\s*(\[.*?\])\s*,\s*\{', page, re.S)
    assert m is not None
    return json.loads(m.group(1))


def _values(v: Any) -> np.ndarray:
    """A trace's coordinates: a list, or plotly's typed-array encoding {dtype, bdata}."""
    if isinstance(v, dict):
        return np.frombuffer(base64.b64decode(v["bdata"]), dtype=np.dtype(v["dtype"]))
    return np.asarray(v, dtype=float)


# --- the page itself ---------------------------------------------------------------------------


def test_page_is_self_contained_and_offline(example_result: ap.GraspResult) -> None:
    page = example_result.to_html()
    assert isinstance(page, str) and page.startswith("<!DOCTYPE html>")
    assert "<script src=" not in page and "<link " not in page  # nothing fetched
    assert "plotly.js v" in page or "plotly.js" in page  # the library is inlined
    assert len(page) > 1_000_000  # ... all of it (plotly.min.js is several MB)
    assert _result_json(page)["critical_points"] == example_result.to_dict()["critical_points"]


def test_page_has_one_hover_per_pair_with_its_numbers(example_result: ap.GraspResult) -> None:
    traces = _figure_data(example_result.to_html())
    pairs = [t for t in traces if t.get("meta", {}).get("pair") is not None and t.get("mode") == "lines+markers"]
    assert [t["meta"]["pair"] for t in pairs] == list(range(len(example_result.critical_points)))
    for t, c in zip(pairs, example_result.critical_points):
        assert t["meta"]["kind"] == c.kind and t["line"]["color"] == interactive.KIND_COLORS[c.kind]
        text = t["hovertext"][0]
        assert f"#{t['meta']['pair'] + 1} {c.kind}" in text
        assert f"width {c.width:.4f}" in text and f"Morse index {c.index}" in text and "min friction" in text
    # the object is drawn, in its colour, and the legend carries one entry per kind
    assert any(t.get("name") == "object" and t["line"]["color"] == interactive.CURVE_COLOR for t in traces)
    assert sorted(t["name"] for t in pairs if t.get("showlegend")) == sorted({c.kind for c in example_result.critical_points})


def test_plan_page_draws_fingers_and_margins(example_plan: ap.Plan) -> None:
    page = example_plan.to_html()
    traces = _figure_data(page)
    fingers = [t for t in traces if t.get("meta", {}).get("role") == "finger"]
    fc = [g for g in example_plan.grasps if g.force_closure]
    assert len(fingers) == 2 * 2 * len(fc)  # two fingers per grasp, a tip and a body each
    colors = {t["line"]["color"] for t in fingers}
    assert colors == {interactive.FINGER_COLORS[g.feasible] for g in fc}
    g = example_plan.grasps[0]
    pair = next(t for t in traces if t.get("meta", {}).get("pair") == g.index and t.get("mode") == "lines+markers")
    assert f"margin {g.margin:.4f}" in pair["hovertext"][0] and "feasible" in pair["hovertext"][0]
    assert "ranking" in _result_json(page)  # the plan's document


def test_page_for_pieces_and_families(stadium: ap.BSplineCurve) -> None:
    pts = ellipse_points()
    pieces = [ap.BSplineCurve(np.array([pts[(12 + k) % 16] for k in range(11)]), closed=False),
              ap.BSplineCurve(np.array([pts[(4 + k) % 16] for k in range(11)]), closed=False)]
    res = ap.find_grasps(pieces, mu=0.3)
    traces = _figure_data(res.to_html())
    assert [t["name"] for t in traces if t.get("legendgroup") == "object"] == ["object piece 0", "object piece 1"]
    res = ap.find_grasps(stadium, mu=0.3)
    assert res.families
    traces = _figure_data(res.to_html())
    bands = [t for t in traces if t.get("meta", {}).get("role") == "family"]
    assert len(bands) == len(res.families) and all(t["fill"] == "toself" for t in bands)


def test_to_html_writes_the_file_and_checks_its_plan(example_result: ap.GraspResult, example_plan: ap.Plan,
                                                     tmp_path: Path) -> None:
    out = example_result.to_html(tmp_path / "sub" / "r.html")
    assert out == tmp_path / "sub" / "r.html" and out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    with pytest.raises(ValueError, match="plan of another result"):
        example_result.to_html(plan=example_plan)


def test_result_in_the_data_frame_draws_the_object_there(example_curve: ap.BSplineCurve) -> None:
    a = 0.5
    pose = ap.Pose([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]], (10.0, -3.0))
    res = ap.find_grasps(example_curve, mu=0.3, pose=pose)
    traces = _figure_data(res.to_html())
    obj = next(t for t in traces if t.get("name") == "object")
    curve = np.c_[_values(obj["x"]), _values(obj["y"])]
    for c in res.critical_points:  # every contact lies on the drawn (moved) curve
        for p in c.points:
            assert np.min(np.linalg.norm(curve - p, axis=1)) < 0.02


def test_missing_plotly_is_a_clear_import_error(example_result: ap.GraspResult, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "plotly", None)
    monkeypatch.setitem(sys.modules, "plotly.graph_objects", None)
    with pytest.raises(ImportError, match=r"pip install 'antipodal\[html\]'"):
        example_result.to_html()


def test_importing_antipodal_does_not_import_plotly() -> None:
    code = "import sys, antipodal; r = antipodal.find_grasps(antipodal.load(antipodal.example_path())); " \
           "print('plotly' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    assert out.stdout.strip() == "False"


def test_cli_html(tmp_path: Path, example_path: Path) -> None:
    out = tmp_path / "report.html"
    proc = run_cli(["grasps", str(example_path), "--html", str(out)])
    assert proc.returncode == 0, proc.stderr
    assert f"wrote {out}" in proc.stdout and out.stat().st_size > 1_000_000
    plan = tmp_path / "plan.html"
    proc = run_cli(["grasps", str(example_path), "--finger-radius", "0.04", "--gripper-width", "0", "1.5",
                    "--json", "--html", str(plan)])
    assert proc.returncode == 0, proc.stderr
    json.loads(proc.stdout)  # the JSON document stays clean: the note goes to stderr
    assert f"wrote {plan}" in proc.stderr
    assert any(t.get("meta", {}).get("role") == "finger" for t in _figure_data(plan.read_text()))


def test_cli_html_write_failure_exits_1(tmp_path: Path, example_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    proc = run_cli(["grasps", str(example_path), "--html", str(blocker / "r.html")])
    assert proc.returncode == 1 and "cannot write the HTML view" in proc.stderr and "Traceback" not in proc.stderr


def test_cli_html_without_plotly_fails_before_the_search(tmp_path: Path, example_path: Path) -> None:
    shadow = tmp_path / "shadow"
    (shadow / "plotly").mkdir(parents=True)
    (shadow / "plotly" / "__init__.py").write_text("raise ImportError('no plotly here')\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(shadow), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run([sys.executable, "-m", "antipodal", "grasps", str(example_path), "--html",
                           str(tmp_path / "r.html")], capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 1, proc.stderr
    assert "pip install 'antipodal[html]'" in proc.stderr and proc.stdout == ""  # no table: it stopped first


# --- in a real browser -------------------------------------------------------------------------


def _chromium() -> str:
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        msg = "chromium is not installed (scripts/_venv.sh installs Debian's package: apt-get install chromium)"
        if os.environ.get("CI"):
            pytest.fail(msg)  # CI installs it: a missing browser there is a failure, not a skip
        pytest.skip(msg)
    return exe


def _browse(page: Path, tmp: Path, *extra: str, fragment: str = "") -> subprocess.CompletedProcess[str]:
    args = [
        _chromium(), "--headless", "--no-sandbox", "--disable-dev-shm-usage", "--no-first-run", "--hide-scrollbars",
        "--enable-unsafe-swiftshader", f"--user-data-dir={tmp / 'profile'}", f"--window-size={WINDOW[0]},{WINDOW[1]}",
        "--virtual-time-budget=15000", *extra, page.resolve().as_uri() + fragment,
    ]
    return subprocess.run(args, capture_output=True, text=True, timeout=180, check=False)


def _load(page: Path, tmp: Path, fragment: str = "") -> str:
    """The page's DOM after it ran, checked for a clean render; returns the DOM."""
    proc = _browse(page, tmp, "--dump-dom", fragment=fragment)
    dom = proc.stdout
    assert proc.returncode == 0 and "</html>" in dom, proc.stderr[-2000:]
    status = re.search(r'<div id="antipodal-status"([^>]*)>', dom)
    errors = re.search(r'<div id="antipodal-errors" data-count="(\d+)">([^<]*)<', dom)
    assert errors is not None and errors.group(1) == "0", f"JS errors: {errors.group(2) if errors else dom[:500]}"
    assert "data-antipodal-errors" not in dom[:400]
    assert status is not None and 'data-rendered="true"' in status.group(1), "plotly did not render"
    assert "<p>WebGL is not supported" not in dom  # plotly's message when the browser has no WebGL
    return dom


def _plot_rect(dom: str) -> tuple[int, int, int, int]:
    m = re.search(r'data-plot-rect="(\d+),(\d+),(\d+),(\d+)"', dom)
    assert m is not None
    x, y, w, h = (int(v) for v in m.groups())
    return x, y, w, h


def _screenshot(page: Path, tmp: Path, dom: str, fragment: str = "") -> np.ndarray:
    """The plot's part of a screenshot of the page (at ``fragment``), RGB in [0, 1]."""
    import matplotlib.image as mpimg

    png = tmp / f"{page.stem}{'-filtered' if fragment else ''}.png"
    proc = _browse(page, tmp, f"--screenshot={png}", fragment=fragment)
    assert proc.returncode == 0 and png.exists(), proc.stderr[-2000:]
    img = mpimg.imread(png)[..., :3]
    assert img.shape[:2] == (WINDOW[1], WINDOW[0])
    x, y, w, h = _plot_rect(dom)
    return img[y : y + h, x : x + w]


def _count(img: np.ndarray, color: str, tol: float = 0.08) -> int:
    import matplotlib.colors as mcolors

    target = np.array(mcolors.to_rgb(color))
    return int(np.sum(np.all(np.abs(img - target) < tol, axis=-1)))


def test_browser_2d_report(example_result: ap.GraspResult, tmp_path: Path) -> None:
    page = example_result.to_html(tmp_path / "r2d.html")
    assert isinstance(page, Path)
    dom = _load(page, tmp_path)
    assert 'class="main-svg"' in dom  # plotly drew its SVG
    assert f'<span id="antipodal-shown">{len(example_result.critical_points)}</span>' in dom
    plot = _screenshot(page, tmp_path, dom)
    assert _count(plot, interactive.CURVE_COLOR, 0.1) > 1500, "the curve is not in the screenshot"
    for kind in {c.kind for c in example_result.critical_points}:
        assert _count(plot, interactive.KIND_COLORS[kind]) > 400, f"no {kind} chord in the screenshot"


def test_browser_filters_follow_the_link(example_result: ap.GraspResult, tmp_path: Path) -> None:
    page = example_result.to_html(tmp_path / "r2d.html")
    assert isinstance(page, Path)
    dom = _load(page, tmp_path, fragment="#kinds=max&fc=yes")
    maxima = sum(1 for c in example_result.grasps if c.kind == "max")
    assert f'<span id="antipodal-shown">{maxima}</span>' in dom
    rows = re.findall(r'<tr data-kind="(\w+)"[^>]*style="([^"]*)"', dom)
    shown = [k for k, style in rows if "display: none" not in style]
    assert shown == ["max"] * maxima
    plot = _screenshot(page, tmp_path, dom, "#kinds=max&fc=yes")
    assert _count(plot, interactive.KIND_COLORS["max"]) > 200
    assert _count(plot, interactive.KIND_COLORS["saddle"]) < 20 and _count(plot, interactive.KIND_COLORS["min"]) < 20


def _hue_count(img: np.ndarray, color: str, dh: float, min_saturation: float) -> int:
    """Pixels of ``color``'s hue (within ``dh``) and at least ``min_saturation``: a colour that is
    lit, translucent or seen through the surface keeps its hue while its shade changes."""
    import matplotlib.colors as mcolors

    hsv = mcolors.rgb_to_hsv(np.clip(img, 0.0, 1.0)).reshape(-1, 3)
    h = mcolors.rgb_to_hsv(np.array(mcolors.to_rgb(color)))[0]
    d = np.abs((hsv[:, 0] - h + 0.5) % 1.0 - 0.5)
    return int(np.sum((d < dh) & (hsv[:, 1] >= min_saturation)))


def _check_3d_screenshot(plot: np.ndarray, res: ap.GraspResult) -> None:
    assert _hue_count(plot, interactive.SURFACE_COLOR, 0.05, 0.15) > 20_000, "the surface is not in the screenshot"
    for kind in {c.kind for c in res.critical_points}:
        assert _hue_count(plot, interactive.KIND_COLORS[kind], 0.06, 0.25) > 500, f"no {kind} pair in the screenshot"


def test_browser_3d_report(waist_result: ap.GraspResult, tmp_path: Path) -> None:
    page = waist_result.to_html(tmp_path / "r3d.html")
    assert isinstance(page, Path)
    dom = _load(page, tmp_path)
    assert "<canvas" in dom  # the WebGL scene
    _check_3d_screenshot(_screenshot(page, tmp_path, dom), waist_result)


def test_browser_3d_plan_report(tmp_path: Path) -> None:
    plan = ap.plan_grasps(waist(), mu=0.3, gripper=ap.Gripper(max_opening=1.5, radius=0.05, finger_length=0.2))
    assert plan.feasible and len(plan.feasible) < len(plan.grasps)  # both finger colours are drawn
    page = plan.to_html(tmp_path / "p3d.html")
    assert isinstance(page, Path)
    dom = _load(page, tmp_path)
    plot = _screenshot(page, tmp_path, dom)
    _check_3d_screenshot(plot, plan.result)
    for ok in (True, False):
        assert _hue_count(plot, interactive.FINGER_COLORS[ok], 0.025, 0.2) > 1000, f"fingers feasible={ok} not shown"


def test_browser_reports_js_errors(example_result: ap.GraspResult, tmp_path: Path) -> None:
    """The checks above can fail: a page with a script error is caught by the same load."""
    page = tmp_path / "broken.html"
    text = str(example_result.to_html())
    page.write_text(text.replace("</body>", "<script>antipodalNoSuchFunction();</script></body>"), encoding="utf-8")
    with pytest.raises(AssertionError, match="antipodalNoSuchFunction"):
        _load(page, tmp_path)
