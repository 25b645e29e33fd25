"""matplotlib is optional (the ``plot`` extra): without it the package imports, searches, and the
command line tool works without a figure option; asking for a figure is a clear error naming
``pip install 'antipodal[plot]'``. Its absence is simulated in a fresh interpreter by an import
hook that refuses matplotlib."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import antipodal as ap

ROOT = Path(__file__).resolve().parent.parent

BLOCK = """
import importlib.abc, sys
class _NoMatplotlib(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return None
sys.meta_path.insert(0, _NoMatplotlib())
"""


def _run(code: str, tmp_path: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", BLOCK + code], capture_output=True, text=True, timeout=180, cwd=tmp_path
    )


def test_pyproject_makes_matplotlib_an_extra() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert not any(d.startswith("matplotlib") for d in project["dependencies"])
    assert any(d.startswith("matplotlib") for d in project["optional-dependencies"]["plot"])
    assert "matplotlib" in (ROOT / "scripts" / "_venv.sh").read_text()  # the tests still have it


def test_the_package_and_the_cli_work_without_matplotlib(tmp_path: Path) -> None:
    example = str(ap.example_path())
    code = f"""
import antipodal as ap
from antipodal.cli import main
res = ap.find_grasps(ap.load({example!r}), mu=0.3)
assert res.certified
assert main(["grasps", {example!r}]) == 0
assert main(["grasps", {example!r}, "--json"]) == 0
assert main(["grasps", {example!r}, "--finger-radius", "0.05"]) == 0
assert "matplotlib" not in sys.modules
print("OK")
"""
    proc = _run(code, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().endswith("OK")


def test_asking_for_a_figure_names_the_extra(tmp_path: Path) -> None:
    example = str(ap.example_path())
    code = f"""
import antipodal as ap
from antipodal import plotting
from antipodal._optional import MissingDependencyError
obj = ap.load({example!r})
res = ap.find_grasps(obj)
try:
    plotting.write_figures(obj, res, "figs")
except ImportError as e:
    assert isinstance(e, MissingDependencyError)
    print("API:", e)
from antipodal.cli import main
code = main(["grasps", {example!r}, "--plot", "out.png"])
print("CLI exit", code)
"""
    proc = _run(code, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "API: drawing a figure needs matplotlib, which is not installed: pip install 'antipodal[plot]'" in proc.stdout
    assert "CLI exit 1" in proc.stdout
    assert "antipodal: error: drawing a figure needs matplotlib" in proc.stderr
    assert "pip install 'antipodal[plot]'" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "out.png").exists()


@pytest.mark.parametrize(
    "call",
    [
        "from antipodal import plotting3d; plotting3d.save_surface_figure(ap.Superquadric(), ap.find_grasps(ap.Superquadric()), 'x.png')",
        "from antipodal import tactile as tt; a = tt.SensorArray(tt.FrequencyPlan.geometric(4, 10e3, 1.3, 10e-3)); r = a.simulate([(1, 0.5)]); tt.plot(a, r, [])",
    ],
    ids=["3-D figure", "tactile plot"],
)
def test_other_figures_name_the_extra(call: str, tmp_path: Path) -> None:
    code = f"""
import antipodal as ap
try:
    {call}
except ImportError as e:
    print("ERR:", e)
"""
    proc = _run(code, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "needs matplotlib, which is not installed: pip install 'antipodal[plot]'" in proc.stdout
