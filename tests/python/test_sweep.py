"""Sweeps: the study is planned deterministically from its seed; results do
not depend on the chunking or the backend, bit for bit; an interrupted sweep
resumes from its finished chunks; the Parquet output carries every input,
every outcome, the spec and the version; and on a local Ray with 2 CPUs a
study of 20,000 closed-loop runs survives a killed worker with the same
result as the in-process run.

Run: ``pytest tests/python/test_sweep.py`` (the Ray test skips without Ray).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pa = pytest.importorskip("pyarrow", reason="pyarrow not installed (pip install 'hyperplate[sweep]')")

import hyperplate as hp  # noqa: E402
from hyperplate import sweep  # noqa: E402

SPEC: dict[str, Any] = {
    "study": {"seed": 3, "duration": 0.2, "chunk_size": 40},
    "groups": {"mode": "grid", "goal_x": [0.05, 0.06], "sensor_rate_hz": {"low": 100.0, "high": 1000.0, "num": 2}},
    "runs": {"mode": "random", "count": 50, "start_x": {"low": 0.03, "high": 0.07}, "mu": {"low": 0.5, "high": 0.7},
             "start_theta": [0.0, 0.5]},
}


def same(a: Any, b: Any, skip: tuple[str, ...] = ("chunk",)) -> bool:
    cols = [c for c in a.column_names if c not in skip]
    if cols != [c for c in b.column_names if c not in skip] or a.num_rows != b.num_rows:
        return False
    for c in cols:
        x, y = a.column(c).to_numpy(zero_copy_only=False), b.column(c).to_numpy(zero_copy_only=False)
        if x.dtype.kind == "f":
            if not np.array_equal(x.view(np.uint64), y.view(np.uint64)):
                return False
        elif not np.array_equal(x, y):
            return False
    return True


def test_plan_is_deterministic_and_covers_every_run() -> None:
    a, b = sweep.plan_study(SPEC), sweep.plan_study(SPEC)
    assert len(a) == 4 * 50 and len(a.groups) == 4
    assert np.array_equal(a.start, b.start) and np.array_equal(a.seed, b.seed) and a.chunks == b.chunks
    covered = np.concatenate([np.arange(lo, hi) for _, lo, hi in a.chunks])
    assert np.array_equal(covered, np.arange(len(a)))
    assert all(np.all(a.group[lo:hi] == g) for g, lo, hi in a.chunks)
    assert set(np.unique(a.start[:, 2])) == {0.0, 0.5}
    other = sweep.plan_study({**SPEC, "study": {**SPEC["study"], "seed": 4}})
    assert not np.array_equal(a.start, other.start)


def test_result_does_not_depend_on_chunking_and_matches_run(tmp_path: Path) -> None:
    t1 = sweep.run_sweep(SPEC, tmp_path / "a.parquet", backend="threads", progress=False)
    spec2 = {**SPEC, "study": {**SPEC["study"], "chunk_size": 7}}
    # chunk_size is part of the spec; a different chunking, the same runs
    t2 = sweep.run_sweep(spec2, tmp_path / "b.parquet", backend="threads", threads=1, progress=False)
    assert same(t1, t2)
    assert set(sweep.INPUT_COLUMNS + sweep.OUTCOME_COLUMNS) <= set(t1.column_names)
    # one row against a single hp.run with the same inputs
    row = {c: t1.column(c)[17].as_py() for c in t1.column_names}
    r = hp.run(hp.Model.paper_disk().with_mu(row["mu"]), hp.Goal(row["goal_x"], row["goal_y"], row["goal_theta"]),
               (row["start_x"], row["start_y"], row["start_theta"]), controller_mu=0.6,
               sensor=hp.SensorModel(rate_hz=row["sensor_rate_hz"], seed=row["sensor_seed"]), duration=0.2)
    assert r.final.tolist() == [row[f"final_{k}"] for k in ("x", "y", "theta", "vx", "vy", "omega")]
    assert r.reached == row["success"]
    md = pa.parquet.read_schema(tmp_path / "a.parquet").metadata
    assert json.loads(md[b"hyperplate.spec"])["groups"] == SPEC["groups"]
    assert md[b"hyperplate.version"] == hp.__version__.encode()
    assert sweep.read_spec(tmp_path / "a.parquet")["study"]["seed"] == 3
    assert not (tmp_path / "a.parquet.parts").exists()


def test_interrupted_sweep_resumes_from_finished_chunks(tmp_path: Path) -> None:
    out = tmp_path / "r.parquet"
    seen: list[int] = []

    def crash(c: int) -> None:
        seen.append(c)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(SPEC, out, backend="threads", progress=False, on_chunk=crash)
    assert not out.exists() and len(list((tmp_path / "r.parquet.parts").glob("chunk-*.parquet"))) == 2
    redone: list[int] = []
    t = sweep.run_sweep(SPEC, out, backend="threads", progress=False, on_chunk=redone.append)
    assert set(redone).isdisjoint(seen[:2]) and len(redone) == len(sweep.plan_study(SPEC).chunks) - 2
    fresh = sweep.run_sweep(SPEC, tmp_path / "f.parquet", backend="threads", progress=False)
    assert same(t, fresh)


def test_cli(tmp_path: Path) -> None:
    spec = tmp_path / "s.toml"
    spec.write_text(
        '[study]\nseed = 3\nduration = 0.2\nchunk_size = 40\n\n[groups]\nmode = "grid"\ngoal_x = [0.05, 0.06]\n'
        'sensor_rate_hz = {low = 100.0, high = 1000.0, num = 2}\n\n[runs]\nmode = "random"\ncount = 50\n'
        'start_x = {low = 0.03, high = 0.07}\nmu = {low = 0.5, high = 0.7}\nstart_theta = [0.0, 0.5]\n'
    )
    p = subprocess.run([sys.executable, "-m", "hyperplate.sweep", str(spec), "--out", str(tmp_path / "c.parquet"),
                        "--backend", "threads", "--no-progress"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "200 runs" in p.stderr
    ref = sweep.run_sweep(SPEC, tmp_path / "ref.parquet", backend="threads", progress=False)
    assert same(pa.parquet.read_table(tmp_path / "c.parquet"), ref)


def test_bad_specs_are_refused() -> None:
    with pytest.raises(hp.PlateTypeError, match="unknown parameters"):
        sweep.plan_study({"groups": {"goal_z": 1.0}})
    with pytest.raises(hp.PlateTypeError, match="grid axis"):
        sweep.plan_study({"runs": {"mode": "random", "mu": {"low": 0.5, "high": 0.7, "num": 3}}})
    with pytest.raises(hp.PlateTypeError, match="unknown tables"):
        sweep.plan_study({"model": {}})


def _chunk_workers() -> list[int]:
    """PIDs of Ray workers running a sweep chunk (their process title)."""
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                cmd = (d / "cmdline").read_bytes()
            except OSError:
                continue
            if cmd.startswith(b"ray::_remote_chunk"):
                pids.append(int(d.name))
    return pids


def test_ray_sweep_survives_a_killed_worker(tmp_path: Path) -> None:
    ray = pytest.importorskip("ray", reason="Ray not installed (pip install 'hyperplate[ray]')")
    if not Path("/proc").is_dir():
        pytest.skip("needs /proc to find the Ray worker to kill")
    spec = {
        "study": {"seed": 11, "duration": 0.3, "stop_after_done": 0.1, "chunk_size": 500},
        "groups": {"mode": "grid", "goal_x": [0.05, 0.06], "sensor_rate_hz": [100.0, 1000.0]},
        "runs": {"mode": "random", "count": 5000, "start_x": {"low": 0.03, "high": 0.07},
                 "start_y": {"low": -0.01, "high": 0.01}, "mu": {"low": 0.5, "high": 0.7}},
    }
    local = sweep.run_sweep(spec, tmp_path / "local.parquet", backend="threads", progress=False)
    assert local.num_rows == 20_000
    killed: list[int] = []
    done: list[int] = []

    def killer() -> None:
        t_end = time.monotonic() + 120
        while time.monotonic() < t_end and not killed:
            pids = _chunk_workers() if done else []
            if pids:
                os.kill(pids[0], signal.SIGKILL)
                killed.append(pids[0])
                return
            time.sleep(0.05)

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        th = threading.Thread(target=killer, daemon=True)
        th.start()
        remote = sweep.run_sweep(spec, tmp_path / "ray.parquet", backend="ray", progress=False, on_chunk=done.append)
        th.join(timeout=5)
    finally:
        ray.shutdown()
    assert killed, "no Ray worker was found running a chunk"
    assert sorted(done) == list(range(len(sweep.plan_study(spec).chunks)))
    assert same(local, remote, skip=())


def test_camera_study_example_small(tmp_path: Path) -> None:
    pytest.importorskip("pandas", reason="the example needs pandas (pip install 'hyperplate[tidy]')")
    script = Path(__file__).resolve().parents[2] / "python" / "examples" / "camera_study.py"
    png = tmp_path / "c.png"
    p = subprocess.run([sys.executable, str(script), "--runs", "2", "--parquet", str(tmp_path / "c.parquet"),
                        "--out", str(png)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert png.read_bytes().startswith(b"\x89PNG") and "12 runs" in p.stdout


def test_open_loop_study_matches_simulate_batch(tmp_path: Path) -> None:
    spec = {
        "study": {"kind": "simulate", "seed": 5, "duration": 0.3, "chunk_size": 9},
        "groups": {"mode": "grid", "frequency": [4.0, 5.0]},
        "runs": {"mode": "random", "count": 20, "start_x": {"low": 0.04, "high": 0.06}, "mu": {"low": 0.5, "high": 0.7}},
    }
    t = sweep.run_sweep(spec, tmp_path / "o.parquet", backend="threads", progress=False)
    assert t.num_rows == 40 and set(sweep.OPEN_LOOP_OUTCOME_COLUMNS) <= set(t.column_names)
    st = sweep.plan_study(spec)
    sel = st.group == 1
    motion = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-np.deg2rad(12.0), frequency=5.0)
    b = hp.simulate_batch(hp.Model.paper_disk(), motion, st.start[sel], mu=st.mu[sel], duration=0.3,
                          keep_trajectories=False)
    got = np.column_stack([t.column(f"final_{k}").to_numpy()[sel] for k in ("x", "y", "theta", "vx", "vy", "omega")])
    assert np.array_equal(got.view(np.uint64), b.final.view(np.uint64))
    t2 = sweep.run_sweep({**spec, "study": {**spec["study"], "chunk_size": 40}}, tmp_path / "p.parquet",
                         backend="threads", progress=False)
    assert same(t, t2)
