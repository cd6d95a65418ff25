"""``hyperplate.read_log`` on a log the control binary wrote, cross-checked
against the official ``mcap`` Python reader (and ``mcap-protobuf-support``
for the Foxglove protobuf channels): every channel, every message, every
field, and the times in seconds; a truncated log too.

Needs the release binary (``cargo build --workspace --release``); the path
comes from ``$HYPERPLATE_CTL``, else ``$CARGO_TARGET_DIR/release/plate-ctl``,
else ``target/release/plate-ctl``. Skipped only when it does not exist.

Run: ``pytest tests/python/test_read_log.py``.
"""

from __future__ import annotations

import json
import os
import struct
import subprocess
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from mcap.exceptions import McapError
from mcap.reader import NonSeekingReader, make_reader
from mcap_protobuf.decoder import DecoderFactory

import hyperplate as hp

ROOT = Path(__file__).resolve().parents[2]
_TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
BIN = Path(os.environ.get("HYPERPLATE_CTL", _TARGET / "release" / "plate-ctl"))
CONFIG = ROOT / "configs" / "paper.toml"

pytestmark = pytest.mark.skipif(not BIN.exists(), reason=f"control binary not built: {BIN}")


@pytest.fixture(scope="module")
def log_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("log") / "paper.mcap"
    p = subprocess.run(
        [str(BIN), "run", "--config", str(CONFIG), "--log", str(path), "--fast", "--quiet"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stderr
    return path


def official(path: Path) -> dict[str, dict[str, list]]:
    """Per topic: log times [ns] and the JSON bodies, via the mcap package."""
    out: dict[str, dict[str, list]] = defaultdict(lambda: {"log_time": [], "body": [], "schema": [], "encoding": []})
    with open(path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(log_time_order=False):
            d = out[channel.topic]
            d["log_time"].append(message.log_time)
            d["schema"].append(schema.name if schema else "")
            d["encoding"].append(channel.message_encoding)
            d["body"].append(json.loads(message.data) if channel.message_encoding == "json" else message.data)
    return out


def test_every_json_field_matches_the_official_reader(log_path: Path) -> None:
    log = hp.read_log(log_path)
    ref = official(log_path)
    assert log.complete and log.stopped_early is None
    assert log.messages == sum(len(v["log_time"]) for v in ref.values())
    assert {k for k, v in log.channels.items() if len(v)} == set(ref)
    for topic, r in ref.items():
        ch = log[topic]
        assert ch.schema_name == r["schema"][0] and ch.message_encoding == r["encoding"][0]
        ns = np.array(r["log_time"], dtype=np.uint64)
        assert np.array_equal(ch.log_time_ns, ns), topic
        # Time in seconds: the correctly rounded ns / 1e9 (tick k -> k/1000 s).
        assert np.array_equal(ch.time, ns.astype(np.float64) / 1e9), topic
        if r["encoding"][0] != "json":
            assert ch.columns == {}
            continue
        assert set(ch.columns) == set(r["body"][0]), topic
        for field, col in ch.columns.items():
            want = [b[field] for b in r["body"]]
            if col.dtype == np.float64:
                # Bitwise: the writer prints the shortest round-trip text, and
                # both parsers round correctly.
                assert np.array_equal(col.view(np.uint64), np.array(want, dtype=np.float64).view(np.uint64)), (topic, field)
            elif col.dtype == np.uint64:
                assert np.array_equal(col, np.array(want, dtype=np.uint64)), (topic, field)
            else:
                assert list(col) == want, (topic, field)


def test_protobuf_channels_times_match_decoded_messages(log_path: Path) -> None:
    log = hp.read_log(log_path)
    with open(log_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        tf = [(m.log_time, d) for _, _, m, d in reader.iter_decoded_messages(topics=["/tf"], log_time_order=False)]
    assert np.array_equal(log["/tf"].log_time_ns, np.array([t for t, _ in tf], dtype=np.uint64))
    # The decoded world -> plate transform carries X: it equals the logged
    # plate X at that tick (measured or commanded; the builtin plant has
    # ideal actuators) to the float precision of a double.
    meas = log["/plate/measured"]
    tick_of = {int(k): i for i, k in enumerate(meas["tick"])}
    checked = 0
    for t_ns, msg in tf:
        plate = next(tr for tr in msg.transforms if tr.child_frame_id == "plate")
        i = tick_of[t_ns // 1_000_000]
        assert abs(plate.translation.x - meas["x_m"][i]) < 1e-12 or abs(
            plate.translation.x - log["/plate/setpoint"]["x_m"][i]
        ) < 1e-12
        checked += 1
    assert checked == len(log["/tf"]) > 0


def test_decoded_transforms_match_mcap_protobuf_support(log_path: Path) -> None:
    log = hp.read_log(log_path)
    mine = log.transforms()
    ref: dict[str, dict[str, list]] = defaultdict(lambda: {"t": [], "tr": [], "q": [], "stamp": []})
    with open(log_path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _, _, m, d in reader.iter_decoded_messages(topics=["/tf"], log_time_order=False):
            for tr in d.transforms:
                r = ref[f"{tr.parent_frame_id}->{tr.child_frame_id}"]
                r["t"].append(m.log_time)
                r["tr"].append([tr.translation.x, tr.translation.y, tr.translation.z])
                r["q"].append([tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w])
                r["stamp"].append(tr.timestamp.seconds * 10**9 + tr.timestamp.nanos)
    assert set(mine) == set(ref) and "world->plate" in mine and "plate->object" in mine
    for pair, r in ref.items():
        t = mine[pair]
        assert np.array_equal(t.log_time_ns, np.array(r["t"], dtype=np.uint64)), pair
        # Bitwise: both decode the same protobuf doubles.
        assert np.array_equal(t.translation.view(np.uint64), np.array(r["tr"]).view(np.uint64)), pair
        assert np.array_equal(t.rotation.view(np.uint64), np.array(r["q"]).view(np.uint64)), pair
        assert np.array_equal(np.round(t.stamp * 1e9).astype(np.int64), np.array(r["stamp"], dtype=np.int64)), pair
    # Θ about x from world -> plate equals the logged plate angle at the
    # same tick (to 1e-9 rad: quaternion round trip).
    wp = mine["world->plate"]
    meas = log["/plate/measured"]
    idx = np.searchsorted(meas["tick"], wp.log_time_ns // 1_000_000)
    th = meas["theta_rad"][idx]
    sp = log["/plate/setpoint"]["theta_rad"][idx]
    err = np.minimum(np.abs(wp.angle_about("x") - th), np.abs(wp.angle_about("x") - sp))
    assert np.max(err) < 1e-9
    with pytest.raises(hp.PlateTypeError):
        log.transforms("/plate/measured")


def test_structured_arrays_and_series(log_path: Path) -> None:
    log = hp.read_log(log_path)
    truth = log["/object/true"]
    s = truth.to_structured()
    assert s.dtype.names[0] == "time_s" and len(s) == len(truth)
    assert np.array_equal(s["x_m"], truth["x_m"])
    ser = log.series()
    assert len(ser.t) == len(truth)
    assert np.array_equal(ser.x, truth["x_m"])
    assert ser.mode is not None and "rotate" in set(ser.mode)
    meta = log.metadata["hyperplate.run"]
    assert "config_toml" in meta
    with pytest.raises(KeyError, match="no channel"):
        log["/nope"]
    with pytest.raises(KeyError, match="no field"):
        truth["nope"]


def test_truncated_log_reads_to_the_last_complete_chunk(log_path: Path, tmp_path: Path) -> None:
    data = log_path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    log = hp.read_log(cut)
    assert not log.complete and log.stopped_early
    # The official linear reader stops with an error at the cut chunk, after
    # yielding every message of the complete chunks before it (an McapError,
    # or struct.error when the cut falls inside a record's length field).
    times: dict[str, list[int]] = defaultdict(list)
    with open(cut, "rb") as f:
        with pytest.raises((McapError, struct.error)):
            for _, channel, message in NonSeekingReader(f).iter_messages(log_time_order=False):
                times[channel.topic].append(message.log_time)
    full = hp.read_log(log_path)
    for topic, want in times.items():
        got = log[topic].log_time_ns
        # plate-log's streaming reader also recovers the decodable start of
        # the cut chunk (at most one chunk = 1000 ticks more); what both
        # readers return is identical, and so is the extra part to the
        # complete log's.
        assert np.array_equal(got[: len(want)], np.array(want, dtype=np.uint64)), topic
        assert len(want) <= len(got) <= len(want) + 1000, topic
        assert np.array_equal(got, full[topic].log_time_ns[: len(got)]), topic
        for field, col in log[topic].columns.items():
            ref = full[topic].columns[field][: len(col)]
            assert np.array_equal(col, ref), (topic, field)
    assert 0 < log.messages < full.messages
