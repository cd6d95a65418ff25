"""The control binary's MCAP logs read by the official Python ``mcap``
reader (and ``mcap-protobuf-support`` for the Foxglove channels): a complete
run's log matches what the binary printed, and a run killed with SIGKILL
is readable up to its last complete chunk, losing at most about a second.

Needs the release binary (``cargo build --release -p plate-ctl``); the path
comes from ``$HYPERPLATE_CTL`` or defaults to ``target/release/plate-ctl``.
Skipped only when that binary does not exist.

Run: ``pytest tests/python/test_ctl_log.py``.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from collections import Counter
from pathlib import Path
from typing import Any

import pytest
from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, make_reader
from mcap_protobuf.decoder import DecoderFactory

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(os.environ.get("HYPERPLATE_CTL", ROOT / "target" / "release" / "plate-ctl"))
CONFIG = ROOT / "configs" / "paper.toml"

pytestmark = pytest.mark.skipif(not BIN.exists(), reason=f"control binary not built: {BIN}")

PER_TICK = ["/plate/setpoint", "/plate/measured", "/object/observation", "/object/true", "/controller/status", "/timing"]


def test_complete_log_matches_the_printout(tmp_path: Path) -> None:
    log = tmp_path / "paper.mcap"
    p = subprocess.run(
        [str(BIN), "run", "--config", str(CONFIG), "--log", str(log), "--fast", "--quiet"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    counts: Counter[str] = Counter()
    summary: dict[str, Any] | None = None
    last_truth: dict[str, Any] | None = None
    with open(log, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        assert header.profile == "hyperplate"
        for schema, channel, message in reader.iter_messages():
            counts[channel.topic] += 1
            if channel.message_encoding == "json":
                assert schema is not None and schema.encoding == "jsonschema"
                body = json.loads(message.data)
                # The time base: log time = tick x 1 ms.
                assert message.log_time == body["tick"] * 1_000_000
                if channel.topic == "/summary":
                    summary = body
                elif channel.topic == "/object/true":
                    last_truth = body
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert summary is not None and last_truth is not None
    ticks = summary["tick"] + 1
    for topic in PER_TICK:
        assert counts[topic] == ticks, topic
    # What the binary printed is what the log says.
    assert "goal REACHED" in p.stdout and summary["reached"] == 1
    assert f"{ticks} ticks" in p.stdout
    ex, ey = summary["final_err_x_m"], summary["final_err_y_m"]
    assert f"final error: x {ex * 1e3:+.2f} mm, y {ey * 1e3:+.2f} mm" in p.stdout
    # Exactly: the printed final error is goal minus the last logged true pose.
    assert ex == 0.070 - last_truth["x_m"] and ey == 0.020 - last_truth["y_m"]
    assert "radius_mm = 34.0" in meta["hyperplate.run"]["config_toml"]

    # The Foxglove channels decode with the descriptors stored in the log.
    with open(log, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        tf = [d for _, _, _, d in reader.iter_decoded_messages(topics=["/tf"])]
    with open(log, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        scenes = [d for _, _, _, d in reader.iter_decoded_messages(topics=["/scene"])]
    assert len(tf) >= ticks // 10
    frames = [(t.parent_frame_id, t.child_frame_id) for t in tf[-1].transforms]
    assert ("world", "plate") in frames and ("plate", "object") in frames
    obj = next(t for t in tf[-1].transforms if t.child_frame_id == "object")
    # The last transform sits at the final pose (written every 10 ticks; the object is at rest by then).
    assert abs(obj.translation.x - last_truth["x_m"]) < 1e-6
    assert [e.id for e in scenes[0].entities] == ["plate", "object", "goal"]
    with open(log, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        lines = [d.message for _, _, _, d in reader.iter_decoded_messages(topics=["/log"])]
    assert any(line.startswith("goal_reached:") for line in lines)
    assert lines[-1] == "end: run ended: goal_reached"


def test_killed_run_reads_up_to_the_last_chunk(tmp_path: Path) -> None:
    log = tmp_path / "killed.mcap"
    child = subprocess.Popen(
        [str(BIN), "run", "--config", str(CONFIG), "--log", str(log), "--quiet", "--duration-s", "30"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    t0 = time.monotonic()
    time.sleep(3.3)
    child.send_signal(signal.SIGKILL)
    elapsed = time.monotonic() - t0
    child.wait()
    ticks: list[int] = []
    # A killed run has no summary or footer, so read it linearly:
    # make_reader() on a seekable file looks for the footer first and fails.
    # The chunk that was being written when the process died has a
    # placeholder length; the linear reader stops there with an McapError,
    # after yielding every message of the complete chunks.
    with open(log, "rb") as f:
        reader = NonSeekingReader(f)
        with pytest.raises(McapError):
            for _, _, message in reader.iter_messages(topics=["/plate/setpoint"], log_time_order=False):
                ticks.append(json.loads(message.data)["tick"])
    # Every tick from 0, in order; at most ~1 s (one chunk of 1000 ticks)
    # lost, plus up to 0.3 s of process start-up before tick 0.
    assert ticks == list(range(len(ticks)))
    lost = elapsed * 1000 - len(ticks)
    assert lost <= 1300, f"lost {lost:.0f} ticks of {elapsed:.2f} s"
    assert len(ticks) >= 1000
