"""The example scripts run and write what they say (PNG files that are real
images; the batch benchmark's thread-count check passes on a small batch).

Run: ``pytest tests/python/test_examples.py``.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "python" / "examples"
PNG = b"\x89PNG\r\n\x1a\n"


def test_paper_figures_writes_pngs(tmp_path: Path) -> None:
    p = subprocess.run(
        [sys.executable, str(EXAMPLES / "paper_figures.py"), "--out", str(tmp_path), "--dpi", "60"],
        capture_output=True, text=True, timeout=300,
    )
    assert p.returncode == 0, p.stderr
    names = ["fig13_x_motion.png", "fig15_y_motion.png", "fig17_rotation.png", "fig19_goal_set.png", "fig18_top_view.png"]
    for n in names:
        data = (tmp_path / n).read_bytes()
        assert data.startswith(PNG) and len(data) > 5000, n
    assert "counter-clockwise" in p.stdout


def test_bench_batch_small(tmp_path: Path) -> None:
    p = subprocess.run(
        [sys.executable, str(EXAMPLES / "bench_batch.py"), "-n", "40", "--duration", "0.2"],
        capture_output=True, text=True, timeout=300,
    )
    assert p.returncode == 0, p.stderr
    assert "identical with 1 thread: True" in p.stdout
