"""The wheel is manylinux: pyproject's [tool.maturin] sets the policy, so a plain ``maturin build``
makes a manylinux-tagged wheel, and ``scripts/wheel.sh`` builds it and checks its tags.

The build reuses the release artifacts ``maturin develop --release`` (scripts/test.sh) left in
``target/``, so it only links and packs (about ten seconds); it is skipped when maturin is not
installed."""

from __future__ import annotations

import os
import platform
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
POLICY = "manylinux_2_35"


def test_pyproject_sets_the_manylinux_policy() -> None:
    maturin = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["maturin"]
    assert maturin["compatibility"] == POLICY
    script = (ROOT / "scripts" / "wheel.sh").read_text()
    assert POLICY in script and '"$MATURIN" build --release' in script


def test_the_policy_fits_this_glibc() -> None:
    if platform.system() != "Linux":
        pytest.skip("glibc only")
    lib, version = platform.libc_ver()
    if lib != "glibc":
        pytest.skip(f"not glibc: {lib}")
    major, minor = (int(x) for x in version.split(".")[:2])
    want = tuple(int(x) for x in POLICY.split("_")[1:3])
    assert (major, minor) >= want, f"the build host's glibc {version} is older than the {POLICY} policy"


@pytest.mark.skipif(platform.system() != "Linux", reason="manylinux wheels are built on Linux")
def test_wheel_script_builds_a_manylinux_wheel(tmp_path: Path) -> None:
    bindir = Path(sys.executable).parent
    if shutil.which("maturin", path=str(bindir)) is None and shutil.which("maturin") is None:
        pytest.skip("maturin is not installed")
    env = dict(os.environ, PATH=f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}", PYTHON=sys.executable)
    proc = subprocess.run(
        ["bash", str(ROOT / "scripts" / "wheel.sh"), str(tmp_path)],
        capture_output=True, text=True, timeout=1800, env=env, cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    wheels = list(tmp_path.glob("antipodal-*.whl"))
    assert len(wheels) == 1
    assert wheels[0].name.endswith(f"-{POLICY}_{platform.machine()}.whl"), wheels[0].name
    with zipfile.ZipFile(wheels[0]) as z:
        names = z.namelist()
        meta = next(n for n in names if n.endswith(".dist-info/WHEEL"))
        wheel_meta = z.read(meta).decode()
        requires = z.read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    assert f"Tag: cp310-abi3-{POLICY}_{platform.machine()}" in wheel_meta
    assert any(n.startswith("antipodal/_native") for n in names)
    # matplotlib is an extra of the wheel, not a dependency
    assert "Requires-Dist: matplotlib>=3.7 ; extra == 'plot'" in requires
    assert "Requires-Dist: matplotlib>=3.7\n" not in requires
