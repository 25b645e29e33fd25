"""One version number: the workspace's, in Cargo.toml; maturin gives it to the Python package."""

from __future__ import annotations

import re
from importlib import metadata
from pathlib import Path

import antipodal as ap

ROOT = Path(__file__).resolve().parent.parent


def _section(text: str, name: str) -> str:
    m = re.search(rf"^\[{re.escape(name)}\]\s*$(.*?)(?=^\[|\Z)", text, re.M | re.S)
    assert m is not None, f"no [{name}] table"
    return m.group(1)


def test_the_version_comes_from_cargo() -> None:
    workspace = _section((ROOT / "Cargo.toml").read_text(encoding="utf-8"), "workspace.package")
    m = re.search(r'^version\s*=\s*"([^"]+)"', workspace, re.M)
    assert m is not None
    cargo_version = m.group(1)
    assert ap.__version__ == cargo_version  # compiled into the native module from CARGO_PKG_VERSION
    assert metadata.version("antipodal") == cargo_version  # the installed distribution's metadata


def test_pyproject_declares_the_version_dynamic() -> None:
    project = _section((ROOT / "pyproject.toml").read_text(encoding="utf-8"), "project")
    assert re.search(r'^dynamic\s*=\s*\[\s*"version"\s*\]', project, re.M)
    assert not re.search(r"^version\s*=", project, re.M)


def test_no_placeholder_repository_url() -> None:
    for path in [ROOT / "Cargo.toml", *ROOT.glob("crates/*/Cargo.toml"), ROOT / "pyproject.toml"]:
        assert "example" + ".invalid" not in path.read_text(encoding="utf-8"), path
