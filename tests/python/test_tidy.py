"""Tidy results and progress bars: ``.to_pandas()``/``.to_arrow()`` on runs,
rollouts and batches hold the same numbers as the arrays; ``read_log`` gives
one DataFrame per channel with ``as_pandas=True``; a batch with a progress
bar is the same batch bit for bit.

Run: ``pytest tests/python/test_tidy.py`` (skips without pandas/pyarrow).
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

pd = pytest.importorskip("pandas", reason="pandas not installed (pip install 'hyperplate[tidy]')")
pa = pytest.importorskip("pyarrow", reason="pyarrow not installed (pip install 'hyperplate[tidy]')")

import hyperplate as hp  # noqa: E402

MODEL = hp.Model.paper_disk()
ROOT = Path(__file__).resolve().parents[2]
_TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
BIN = Path(os.environ.get("HYPERPLATE_CTL", _TARGET / "release" / "plate-ctl"))


def starts(n: int) -> np.ndarray:
    rng = np.random.default_rng(1)
    return np.column_stack([rng.uniform(0.035, 0.06, n), rng.uniform(-0.01, 0.01, n), rng.uniform(-1, 1, n)])


def test_run_tables() -> None:
    r = hp.run(MODEL, hp.Goal(0.05, 0.0, 0.0), (0.04, 0.0, 0.0), duration=0.3)
    df = r.to_pandas()  # type: ignore[attr-defined]
    assert len(df) == len(r.t) and list(df.columns[:2]) == ["t", "tick"]
    assert np.array_equal(df["x"].to_numpy(), r.x) and np.array_equal(df["X"].to_numpy(), r.plate_x)
    assert set(df["mode"]) <= set(hp.Mode.__members__.keys()) | {m.name.lower() for m in hp.Mode}
    tab = r.to_arrow()  # type: ignore[attr-defined]
    assert tab.num_rows == len(df) and tab.column_names == list(df.columns)


def test_batch_run_and_rollout_tables() -> None:
    b = hp.run_batch(MODEL, hp.Goal(0.05, 0.0, 0.0), starts(6), duration=0.2)
    df = b.to_pandas()  # type: ignore[attr-defined]
    assert len(df) == 6 and np.array_equal(df["final_x"].to_numpy(), b.final[:, 0])
    assert np.array_equal(df["success"].to_numpy(), b.reached) and np.array_equal(df["seed"].to_numpy(), b.seed)
    assert b.to_arrow().num_rows == 6  # type: ignore[attr-defined]
    motion = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-0.2, frequency=5.0)
    s = hp.simulate_batch(MODEL, motion, starts(3), duration=0.01)
    long = s.to_pandas()  # type: ignore[attr-defined]
    assert len(long) == 3 * len(s.t)
    assert np.array_equal(long["theta"].to_numpy(), s.object[:, :, 2].reshape(-1))
    fin = hp.simulate_batch(MODEL, motion, starts(3), duration=0.01, keep_trajectories=False)
    assert len(fin.to_pandas()) == 3  # type: ignore[attr-defined]
    one = hp.simulate(MODEL, motion, (0.05, 0.0, 0.0), duration=0.01)
    assert len(one.to_pandas()) == len(one.t)  # type: ignore[attr-defined]


def test_progress_bar_gives_the_same_batch(capsys: pytest.CaptureFixture[str]) -> None:
    x0 = starts(60)
    mu = np.linspace(0.5, 0.7, 60)
    a = hp.run_batch(MODEL, hp.Goal(0.05, 0.0, 0.0), x0, mu=mu, duration=0.2, progress=False)
    b = hp.run_batch(MODEL, hp.Goal(0.05, 0.0, 0.0), x0, mu=mu, duration=0.2, progress=True)
    for f in ("final", "settled_tick", "ticks", "seed", "mu", "cycles", "fell"):
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
    assert np.array_equal(a.final.view(np.uint64), b.final.view(np.uint64))
    motion = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-0.2, frequency=5.0)
    c = hp.simulate_batch(MODEL, motion, x0, mu=mu, duration=0.05, progress=True)
    d = hp.simulate_batch(MODEL, motion, x0, mu=mu, duration=0.05)
    assert np.array_equal(c.object.view(np.uint64), d.object.view(np.uint64)) and np.array_equal(c.mu, d.mu)
    err = capsys.readouterr().err
    assert "run_batch" in err and "simulate_batch" in err  # the bars were drawn (tqdm writes to stderr)


def test_progress_can_be_switched_off(monkeypatch: pytest.MonkeyPatch) -> None:
    from hyperplate import _progress

    monkeypatch.setenv("HYPERPLATE_PROGRESS", "0")
    assert not _progress.enabled(None)
    monkeypatch.setenv("HYPERPLATE_PROGRESS", "1")
    assert _progress.enabled(None)
    assert not _progress.enabled(False)


@pytest.mark.skipif(not BIN.exists(), reason=f"control binary not built: {BIN}")
def test_read_log_as_pandas(tmp_path: Path) -> None:
    path = tmp_path / "paper.mcap"
    p = subprocess.run([str(BIN), "run", "--config", str(ROOT / "configs" / "paper.toml"), "--log", str(path),
                        "--fast", "--quiet"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    log = hp.read_log(path)
    frames = hp.read_log(path, as_pandas=True)
    assert set(frames) == set(log.channels)
    truth = frames["/object/true"]
    assert list(truth.columns[:2]) == ["time_s", "log_time_ns"]
    assert np.array_equal(truth["x_m"].to_numpy(), log["/object/true"]["x_m"])
    assert len(log["/object/true"].to_pandas()) == len(log["/object/true"])  # type: ignore[attr-defined]
