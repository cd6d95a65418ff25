"""Reading the control binary's MCAP logs into numpy arrays.

The parsing is plate-log's Rust reader (``crates/plate-log``); this module
only wraps its columns. Times are in seconds (the log time of each message:
tick × 1 ms of simulated time). See ``crates/plate-log/CHANNELS.md`` for the
channels and their fields; field names carry their unit (``x_m``,
``theta_rad``).

::

    log = hyperplate.read_log("runs/paper.mcap")
    truth = log["/object/true"]
    truth.time            # (n,) float64 [s]
    truth["x_m"]          # (n,) float64
    truth.to_structured() # one structured array with a "time_s" field
    hyperplate.plot.fig19(log)
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import NDArray

from . import _native
from ._errors import PlateTypeError

__all__ = ["Channel", "LogData", "Transforms", "read_log"]


@dataclass(frozen=True, repr=False, eq=False)
class Channel:
    """All messages of one channel, as columns.

    Attributes:
        topic: the MCAP topic (e.g. ``"/object/true"``).
        schema_name: its schema (e.g. ``"hyperplate.ObjectTruth"``).
        message_encoding: ``"json"`` or ``"protobuf"``.
        time: log time of each message [s], shape ``(n,)``.
        log_time_ns: the same in integer nanoseconds, ``uint64``.
        columns: one array per field, shape ``(n,)``: ``float64`` for floats,
            ``uint64`` for integers, ``str`` for text. Empty for the
            protobuf channels (``/tf``, ``/scene``), which carry only times.
    """

    topic: str
    schema_name: str
    message_encoding: str
    time: NDArray[np.float64]
    log_time_ns: NDArray[np.uint64]
    columns: Mapping[str, NDArray[Any]]

    def __len__(self) -> int:
        return len(self.time)

    def __getitem__(self, field: str) -> NDArray[Any]:
        try:
            return self.columns[field]
        except KeyError:
            raise KeyError(
                f"channel {self.topic} has no field {field!r}; its fields are {sorted(self.columns)}"
            ) from None

    def __contains__(self, field: object) -> bool:
        return field in self.columns

    @property
    def fields(self) -> list[str]:
        """The field names (sorted)."""
        return sorted(self.columns)

    def to_structured(self) -> NDArray[np.void]:
        """The channel as one structured array with a ``time_s`` field first."""
        dtypes = [("time_s", np.float64)] + [(k, self.columns[k].dtype) for k in self.fields]
        out = np.empty(len(self), dtype=dtypes)
        out["time_s"] = self.time
        for k in self.fields:
            out[k] = self.columns[k]
        return out

    def __repr__(self) -> str:
        return f"Channel({self.topic!r}, {self.schema_name}, n={len(self)}, fields={self.fields})"


@dataclass(frozen=True, repr=False, eq=False)
class Transforms:
    """The transforms of one parent → child pair from a ``foxglove.FrameTransforms``
    channel, one row per message that carried the pair.

    Attributes:
        parent, child: the frame names (e.g. ``"world"``, ``"plate"``).
        time: log time of each message [s]; log_time_ns: the same in ns.
        stamp: the transform's own timestamp [s].
        translation: ``(n, 3)`` [m], the child's origin in the parent frame.
        rotation: ``(n, 4)`` unit quaternions ``(x, y, z, w)``.
    """

    parent: str
    child: str
    time: NDArray[np.float64]
    log_time_ns: NDArray[np.uint64]
    stamp: NDArray[np.float64]
    translation: NDArray[np.float64]
    rotation: NDArray[np.float64]

    def __len__(self) -> int:
        return len(self.time)

    def angle_about(self, axis: str) -> NDArray[np.float64]:
        """The rotation angle [rad] for quaternions about one axis (``"x"``,
        ``"y"`` or ``"z"``): Θ for ``world → plate`` (about x), θ for
        ``plate → object`` (about z), wrapped to (−π, π]."""
        k = {"x": 0, "y": 1, "z": 2}.get(axis)
        if k is None:
            raise PlateTypeError(f"axis: expected 'x', 'y' or 'z', got {axis!r}")
        a: NDArray[np.float64] = 2.0 * np.arctan2(self.rotation[:, k], self.rotation[:, 3])
        wrapped: NDArray[np.float64] = np.angle(np.exp(1j * a))
        return wrapped

    def __repr__(self) -> str:
        return f"Transforms({self.parent!r} -> {self.child!r}, n={len(self)})"


@dataclass(frozen=True, repr=False, eq=False)
class LogData:
    """A whole log.

    Attributes:
        path: the file read.
        channels: every registered channel by topic (even those without messages).
        metadata: MCAP metadata records by name (``"hyperplate.run"`` holds
            the run's config text and version).
        complete: whether the file ended with its footer (a clean finish).
        stopped_early: why reading stopped, for a log cut short (a killed run).
        messages: number of messages read.
    """

    path: str
    channels: Mapping[str, Channel]
    metadata: Mapping[str, Mapping[str, str]]
    complete: bool
    stopped_early: str | None
    messages: int

    def __getitem__(self, topic: str) -> Channel:
        try:
            return self.channels[topic]
        except KeyError:
            raise KeyError(f"the log has no channel {topic!r}; it has {sorted(self.channels)}") from None

    def __contains__(self, topic: object) -> bool:
        return topic in self.channels

    def __iter__(self) -> Iterator[str]:
        return iter(self.channels)

    def __repr__(self) -> str:
        counts = ", ".join(f"{k}: {len(v)}" for k, v in self.channels.items())
        state = "complete" if self.complete else f"incomplete ({self.stopped_early})"
        return f"LogData({self.path!r}, {state}, {{{counts}}})"

    def transforms(self, topic: str = "/tf") -> dict[str, Transforms]:
        """Decode a ``foxglove.FrameTransforms`` channel (default ``/tf``)
        into one :class:`Transforms` per ``"parent->child"`` pair, e.g.
        ``log.transforms()["world->plate"].translation[:, 0]`` is X [m].

        The payloads come from plate-log's reader and are decoded with the
        ``foxglove`` crate's protobuf types (no second MCAP parser)."""
        ch = self[topic]
        if ch.schema_name != "foxglove.FrameTransforms":
            raise PlateTypeError(f"{topic} has schema {ch.schema_name}, not foxglove.FrameTransforms")
        raw = _native.read_transforms(self.path, topic)
        parent = np.asarray(raw["parent"], dtype=str) if raw["parent"] else np.zeros(0, dtype="<U1")
        child = np.asarray(raw["child"], dtype=str) if raw["child"] else np.zeros(0, dtype="<U1")
        out: dict[str, Transforms] = {}
        pairs = sorted(set(zip(parent.tolist(), child.tolist())))
        for p, c in pairs:
            sel = (parent == p) & (child == c)
            ns = raw["log_time_ns"][sel]
            out[f"{p}->{c}"] = Transforms(
                parent=p,
                child=c,
                time=ns.astype(np.float64) / 1e9,
                log_time_ns=ns,
                stamp=raw["stamp_ns"][sel].astype(np.float64) / 1e9,
                translation=raw["translation"][sel],
                rotation=raw["rotation"][sel],
            )
        return out

    def series(self) -> Any:
        """The plate and object time series for :mod:`hyperplate.plot`.

        Uses ``/plate/measured`` for X and Θ, ``/object/true`` for the
        object when the plant logged it (simulation), else
        ``/object/observation``, and ``/controller/status`` for the mode,
        aligned on the ticks present in all of them."""
        from .plot import Series

        plate = self["/plate/measured"]
        obj = self["/object/true"] if len(self.channels.get("/object/true", ())) else self["/object/observation"]
        status = self.channels.get("/controller/status")
        ticks = np.intersect1d(plate["tick"], obj["tick"])
        if status is not None and len(status):
            ticks = np.intersect1d(ticks, status["tick"])

        def pick(ch: Channel, name: str) -> NDArray[Any]:
            idx = np.searchsorted(ch["tick"], ticks)
            out: NDArray[Any] = ch[name][idx]
            return out

        mode = pick(status, "mode_name") if status is not None and len(status) else None
        return Series(
            t=ticks.astype(np.float64) * 1e-3,
            plate_x=pick(plate, "x_m"),
            plate_theta=pick(plate, "theta_rad"),
            x=pick(obj, "x_m"),
            y=pick(obj, "y_m"),
            theta=pick(obj, "theta_rad"),
            mode=mode,
        )


@overload
def read_log(path: str | os.PathLike[str], *, as_pandas: Literal[False] = False) -> LogData: ...
@overload
def read_log(path: str | os.PathLike[str], *, as_pandas: Literal[True]) -> dict[str, Any]: ...
def read_log(path: str | os.PathLike[str], *, as_pandas: bool = False) -> LogData | dict[str, Any]:
    """Read an MCAP log of the control binary into numpy arrays per channel.

    A log cut short by a crash is read up to its last complete chunk
    (``complete`` is then ``False`` and ``stopped_early`` says why).

    Args:
        path: the ``.mcap`` file.
        as_pandas: return a dict of :class:`pandas.DataFrame` by topic
            instead (columns ``time_s``, ``log_time_ns`` and the fields;
            needs pandas: ``pip install 'hyperplate[tidy]'``).

    Raises:
        LogNotFoundError: the file does not exist.
        LogError: it cannot be read, is not MCAP, or a message does not match
            its channel's schema.
        PlateTypeError: ``path`` is not a string or path.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise PlateTypeError(f"path: expected a str or os.PathLike, got {type(path).__name__}")
    p = os.fspath(path)
    if not isinstance(p, str):
        raise PlateTypeError(f"path: expected a text path, got {type(p).__name__}")
    raw = _native.read_log(p)
    channels = {}
    for topic, c in raw["channels"].items():
        cols = {k: (v if isinstance(v, np.ndarray) else np.asarray(v, dtype=str)) for k, v in c["columns"].items()}
        channels[topic] = Channel(
            topic=topic,
            schema_name=c["schema_name"],
            message_encoding=c["message_encoding"],
            time=c["time_s"],
            log_time_ns=c["log_time_ns"],
            columns=cols,
        )
    log = LogData(
        path=p,
        channels=channels,
        metadata=raw["metadata"],
        complete=bool(raw["complete"]),
        stopped_early=raw["stopped_early"],
        messages=int(raw["messages"]),
    )
    if as_pandas:
        from .tidy import to_pandas

        return {topic: to_pandas(ch) for topic, ch in log.channels.items()}
    return log
