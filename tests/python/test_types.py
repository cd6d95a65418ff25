"""The installed package type-checks under ``mypy --strict`` (with its
``_native.pyi`` stub and ``py.typed``), so the stub cannot drift from the
pure-Python code that calls it. Skipped when mypy is not installed.

Run: ``pytest tests/python/test_types.py``.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import hyperplate

pytest.importorskip("mypy")


def test_mypy_strict_on_the_installed_package(tmp_path: Path) -> None:
    pkg_parent = Path(hyperplate.__file__).resolve().parents[1]
    env = dict(os.environ)
    if pkg_parent.name != "site-packages":
        # a source checkout on PYTHONPATH (development); an installed
        # package is found through the interpreter's site-packages.
        env["MYPYPATH"] = str(pkg_parent)
    p = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(tmp_path / "cache"), "-p", "hyperplate"],
        capture_output=True, text=True, timeout=600, cwd=tmp_path, env=env,
    )
    assert p.returncode == 0, p.stdout + p.stderr
