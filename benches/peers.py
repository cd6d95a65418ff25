#!/usr/bin/env python3
"""Peer benchmark: plate-core, rapier (the plate-sim scene) and MuJoCo on the
same scenarios, against a converged plate-core reference.

    python benches/peers.py            # full run (a few minutes)
    python benches/peers.py --quick    # smoke test: short runs, fewer settings

Every simulator runs the same scenario: the same object (mass, inertia,
footprint, μ), the same start pose at rest on the plate and the same
analytic plate motion X(t), Θ(t). Each trace is sampled every 1 ms and the
scenario's figure (rotation rate, slide distance, drift) is computed from it
here, by the same code for everyone. The error of a figure is its distance
from the reference: plate-core at an eighth of its default step and a patch
four times as fine, whose own convergence is shown by two finer runs (half
the step; twice the patch again). The wall time is that of the simulation
(no process start, no MuJoCo model compile, no printing): plate-core's call
of ``hyperplate.simulate`` including its input and output arrays, rapier's
scene build and stepping timed inside the binary, MuJoCo's ``rollout``
call; per simulated second, the fastest of repeated runs until they total
at least 0.2 s.

Settings, stated and not tuned to the reference:

- plate-core: its defaults (h = 1 ms, 8 cells across the patch), through the
  Python package (one call into Rust per rollout).
- rapier: the plate-sim scene (about 150 ball colliders, 4 iterations,
  Coulomb friction, clustering and recycling off) at substeps of 0.5 ms,
  0.2 ms and its default 0.125 ms, through the ``peer`` binary of plate-sim.
- MuJoCo (optional, ``pip install '.[bench]'``): see ``mujoco_peer.py``;
  one geom or about 150 spheres, at time steps of 0.5 ms and 0.2 ms, with
  MuJoCo's default contact softness (solref 20 ms) and with stiffer
  contacts (2 ms).

Writes ``peers.md``, ``peers.csv`` and ``peers.png`` under ``--out``
(default ``target/bench``) and prints the table and, per scenario, how
plate-core compares with the best peer setting.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

import hyperplate as hp

sys.path.insert(0, str(Path(__file__).resolve().parent))
import mujoco_peer

ROOT = Path(__file__).resolve().parent.parent
SAMPLE = 1e-3
MU = 0.6
MASS = 0.048
G = hp.STANDARD_GRAVITY
MIN_TIMED = 0.2  # repeat a run until the repeats total this many seconds
MAX_REPEATS = 10

Trace = dict[str, Any]
Shape = tuple[str, tuple[float, ...]]


@dataclass(frozen=True)
class Motion:
    """An analytic plate motion, the same for every simulator.

    kind ``sinusoid`` (X = a sin 2πft, Θ = b sin 2πft; params a, b, f),
    ``asym`` (X = a1 sin ωt + a2 cos 2ωt, Θ = 0; params a1, a2, f) or
    ``tilt`` (Θ = b held, X = 0; param b)."""

    kind: str
    params: tuple[float, ...]

    def spec(self) -> str:
        """The ``--traj`` argument of the rapier binary."""
        return f"{self.kind}:" + ",".join(repr(p) for p in self.params)

    def states(self, t: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        """(X, Ẋ, Ẍ, Θ, Θ̇, Θ̈) at times ``t``."""
        z = np.zeros_like(t)
        if self.kind == "sinusoid":
            a, b, f = self.params
            w = 2 * np.pi * f
            s, c = np.sin(w * t), np.cos(w * t)
            return a * s, a * w * c, -a * w * w * s, b * s, b * w * c, -b * w * w * s
        if self.kind == "asym":
            a1, a2, f = self.params
            w = 2 * np.pi * f
            s1, c1 = np.sin(w * t), np.cos(w * t)
            s2, c2 = np.sin(2 * w * t), np.cos(2 * w * t)
            x = a1 * s1 + a2 * c2
            return (
                x,
                w * (a1 * c1 - 2 * a2 * s2),
                -w * w * (a1 * s1 + 4 * a2 * c2),
                z,
                z,
                z,
            )
        (b,) = self.params
        return z, z, z, z + b, z, z

    def mujoco(self, t: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        x, xd, _, th, thd, _ = self.states(t)
        return x, xd, th, thd

    def plate_core(self, duration: float, finest: float) -> Any:
        """The motion as a hyperplate trajectory. ``asym`` has no analytic
        type in the package: it is given as exact states every ``finest / 2``
        (every plate-core step ends on a sample, so nothing is interpolated)."""
        if self.kind == "sinusoid":
            a, b, f = self.params
            return hp.Sinusoid(x_amplitude=a, theta_amplitude=b, frequency=f)
        if self.kind == "tilt":
            return hp.ConstantPlate(theta=self.params[0])
        dt = finest / 2
        t = np.arange(round(duration / dt) + 2, dtype=np.float64) * dt
        return hp.SampledTrajectory.from_states(np.column_stack(self.states(t)), dt)


@dataclass(frozen=True)
class Scenario:
    """One benchmark case: the object, its start pose (at rest on the plate),
    the plate motion, the run's length (full and quick) and the figure
    computed from the 1 ms trace, with the paper's value or a closed form
    where one exists."""

    key: str
    title: str
    shape: Shape
    start: tuple[float, float, float]
    motion: Motion
    duration: float
    quick_duration: float
    figure: str  # "rate", "path_x", "dx", "dy"
    unit: str
    paper: float | Callable[[float], float] | None = None
    paper_note: str = ""

    def length(self, quick: bool) -> float:
        return self.quick_duration if quick else self.duration

    def paper_value(self, quick: bool) -> float | None:
        """The paper's figure or closed form (a function of the run's length)."""
        if callable(self.paper):
            return self.paper(self.length(quick))
        return self.paper

    def measure(self, tr: Trace) -> float:
        """The scenario's figure from a trace sampled every 1 ms."""
        t, x, y, th = (np.asarray(tr[k], dtype=float) for k in ("t", "x", "y", "theta"))
        if self.figure == "rate":
            m = t >= FIT_FROM - 1e-9
            return float(np.degrees(np.polyfit(t[m], th[m], 1)[0]))
        if self.figure == "path_x":
            return float(np.sum(np.abs(np.diff(x))) * 1e3)
        if self.figure == "dx":
            return float((x[-1] - x[0]) * 1e3)
        return float((y[-1] - y[0]) * 1e3)


# The rotation rate is fitted from here to the end (the start-up transient before).
FIT_FROM = 0.2
DISK: Shape = ("disk", (0.034,))
RECT: Shape = ("rect", (0.06, 0.03))
ROTATION = Motion("sinusoid", (0.008, -math.radians(12), 5.0))
F_X = 5.0
A_BELOW = 0.9 * MU * G / (2 * np.pi * F_X) ** 2  # peak Ẍ = 0.9 μg
A_ABOVE = 1.1 * MU * G / (2 * np.pi * F_X) ** 2  # peak Ẍ = 1.1 μg
TILT_LIMIT = math.atan(MU)
TILT_T = 0.25


def _tilt_slide(theta: float, t: float) -> float:
    """Eq. (2) closed form: Δy [mm] of an object sliding from rest down a
    plate held at |Θ| > atan μ for t seconds (0 below the threshold)."""
    a = G * (math.sin(abs(theta)) - MU * math.cos(abs(theta)))
    return 0.5 * max(a, 0.0) * t * t * 1e3


SCENARIOS = [
    Scenario(
        "rotation_disk",
        "rotation, paper disk (48 g, r 34 mm), X = 8 sin 10πt mm, Θ = −12 sin 10πt deg",
        DISK,
        (0.05, 0.0, 0.0),
        ROTATION,
        1.0,
        0.4,
        "rate",
        "deg/s",
        27.0,
        "paper, measured",
    ),
    Scenario(
        "rotation_rect_0",
        "rotation, rectangle 60 × 30 mm (48 g), heading 0°, same motion",
        RECT,
        (0.05, 0.0, 0.0),
        ROTATION,
        1.0,
        0.4,
        "rate",
        "deg/s",
    ),
    Scenario(
        "rotation_rect_90",
        "rotation, rectangle 60 × 30 mm (48 g), heading 90°, same motion",
        RECT,
        (0.05, 0.0, math.pi / 2),
        ROTATION,
        1.0,
        0.4,
        "rate",
        "deg/s",
    ),
    Scenario(
        "x_threshold_below",
        f"eq. (1), X = {A_BELOW * 1e3:.2f} sin 10πt mm (peak |Ẍ| = 0.9 μg): sticks",
        DISK,
        (0.05, 0.0, 0.0),
        Motion("sinusoid", (A_BELOW, 0.0, F_X)),
        0.6,
        0.2,
        "path_x",
        "mm",
        0.0,
        "eq. (1): no slip",
    ),
    Scenario(
        "x_threshold_above",
        f"eq. (1), X = {A_ABOVE * 1e3:.2f} sin 10πt mm (peak |Ẍ| = 1.1 μg): slides",
        DISK,
        (0.05, 0.0, 0.0),
        Motion("sinusoid", (A_ABOVE, 0.0, F_X)),
        0.6,
        0.2,
        "path_x",
        "mm",
    ),
    Scenario(
        "tilt_threshold_below",
        f"eq. (2), Θ = −{math.degrees(TILT_LIMIT) - 2:.2f}° held (atan μ − 2°): sticks",
        DISK,
        (0.05, 0.0, 0.0),
        Motion("tilt", (-(TILT_LIMIT - math.radians(2)),)),
        TILT_T,
        0.1,
        "dy",
        "mm",
        0.0,
        "eq. (2): no slip",
    ),
    Scenario(
        "tilt_threshold_above",
        f"eq. (2), Θ = −{math.degrees(TILT_LIMIT) + 2:.2f}° held (atan μ + 2°): slides",
        DISK,
        (0.05, 0.0, 0.0),
        Motion("tilt", (-(TILT_LIMIT + math.radians(2)),)),
        TILT_T,
        0.1,
        "dy",
        "mm",
        lambda t: _tilt_slide(TILT_LIMIT + math.radians(2), t),
        "eq. (2) closed form, ½ g (sin Θ − μ cos Θ) t²",
    ),
    Scenario(
        "x_slide",
        "x-slide, asymmetric X = 5 sin 10πt + 0.8 cos 20πt mm, Θ = 0",
        DISK,
        (0.05, 0.0, 0.0),
        Motion("asym", (0.005, 0.0008, 5.0)),
        0.6,
        0.2,
        "dx",
        "mm",
    ),
]
FIGURE_NAMES = {
    "rate": "rotation rate [deg/s]",
    "path_x": "slide path along x [mm]",
    "dx": "drift Δx [mm]",
    "dy": "slide Δy [mm]",
}


@dataclass
class Row:
    scenario: Scenario
    simulator: str
    setting: str
    figure: float
    wall_per_s: float
    role: (
        str  # "reference", "reference check", "plate-core", "plate-core study", "peer"
    )
    error: float = math.nan
    note: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


def timed(run: Callable[[], tuple[Trace, float]]) -> tuple[Trace, float]:
    """Runs until the runs total ``MIN_TIMED`` s (at most ``MAX_REPEATS``);
    returns the first trace and the fastest run's wall time."""
    trace, best = run()
    total, n = best, 1
    while total < MIN_TIMED and n < MAX_REPEATS:
        _, w = run()
        best, total, n = min(best, w), total + w, n + 1
    return trace, best


# ---------------------------------------------------------------- plate-core


def _hp_shape(shape: Shape) -> hp.Shape:
    kind, dims = shape
    return (
        hp.Disk(radius=dims[0])
        if kind == "disk"
        else hp.Rectangle(length=dims[0], width=dims[1])
    )


def run_plate_core(
    sc: Scenario, quick: bool, h: float, cells: int, finest: float
) -> tuple[Trace, float]:
    model = hp.Model(
        object=hp.Object(shape=_hp_shape(sc.shape), mass=MASS, mu=MU),
        cells_across=cells,
    )
    d = sc.length(quick)
    traj = sc.motion.plate_core(d, finest)
    every = round(SAMPLE / h)

    def once() -> tuple[Trace, float]:
        clock = time.perf_counter()
        r = hp.simulate(model, traj, sc.start, dt=h, duration=d)
        wall = time.perf_counter() - clock
        o = r.object[::every]
        fell = bool(r.fell)
        return {
            "t": r.t[::every],
            "x": o[:, 0],
            "y": o[:, 1],
            "theta": o[:, 2],
            "fell": fell,
        }, wall

    return timed(once)


# ---------------------------------------------------------------- rapier


def rapier_binary(explicit: str | None) -> Path | None:
    """The plate-sim ``peer`` binary: ``explicit``, or built with cargo."""
    if explicit:
        p = Path(explicit)
        return p if p.exists() else None
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    print(
        "building the rapier runner: cargo build --release -p plate-sim --bin peer",
        flush=True,
    )
    r = subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "plate-sim", "--bin", "peer"],
        cwd=ROOT,
        check=False,
    )
    p = target / "release" / "peer"
    return p if r.returncode == 0 and p.exists() else None


def run_rapier(
    binary: Path, sc: Scenario, quick: bool, dt: float
) -> tuple[Trace, float]:
    kind, dims = sc.shape
    shape = f"disk:{dims[0]!r}" if kind == "disk" else f"rect:{dims[0]!r},{dims[1]!r}"
    args = [
        str(binary),
        f"--shape={shape}",
        f"--mass={MASS!r}",
        f"--mu={MU!r}",
        "--start=" + ",".join(repr(v) for v in sc.start),
        f"--traj={sc.motion.spec()}",
        f"--duration={sc.length(quick)!r}",
        f"--dt-us={dt * 1e6!r}",
    ]

    def once() -> tuple[Trace, float]:
        out = subprocess.run(args, capture_output=True, text=True, check=True)
        tr: Trace = json.loads(out.stdout)
        return tr, float(tr["wall_s"])

    return timed(once)


# ---------------------------------------------------------------- MuJoCo


def run_mujoco(
    sc: Scenario, quick: bool, setting: mujoco_peer.Setting
) -> tuple[Trace, float]:
    def once() -> tuple[Trace, float]:
        tr = mujoco_peer.run(
            sc.shape, MASS, MU, sc.start, sc.motion.mujoco, sc.length(quick), setting
        )
        return tr, float(tr["wall_s"])

    return timed(once)


# ---------------------------------------------------------------- the run

H = 1e-3
CELLS = 8
REFERENCE = (H / 8, 4 * CELLS)


def core_settings(quick: bool) -> list[tuple[str, float, int]]:
    """(role, h, cells across) of the plate-core runs."""
    rows = [("plate-core", H, CELLS), ("reference", *REFERENCE)]
    if not quick:
        rows[1:1] = [("plate-core study", H / 4, 2 * CELLS)]
        rows += [
            ("reference check", H / 16, 4 * CELLS),
            ("reference check", H / 8, 8 * CELLS),
        ]
    return rows


def core_label(h: float, cells: int) -> str:
    tag = " (defaults)" if (h, cells) == (H, CELLS) else ""
    tag = " (reference)" if (h, cells) == REFERENCE else tag
    return f"h {h * 1e3:g} ms, {cells} cells across{tag}"


def run_all(args: argparse.Namespace, skipped: list[str]) -> list[Row]:
    """Runs every wanted scenario; appends to ``skipped`` why a simulator's
    rows are missing."""
    quick = args.quick
    rows: list[Row] = []
    binary = None if args.no_rapier else rapier_binary(args.rapier_bin)
    if binary is None and not args.no_rapier:
        skipped.append(
            "rapier runner (plate-sim's peer binary) not available: rapier rows skipped"
        )
    use_mujoco = mujoco_peer.AVAILABLE and not args.no_mujoco
    if not mujoco_peer.AVAILABLE:
        skipped.append(
            "MuJoCo is not installed (pip install '.[bench]'): MuJoCo rows skipped"
        )
    for line in skipped:
        print(line, flush=True)
    rapier_dts = [5e-4] if quick else [5e-4, 2e-4, 1.25e-4]
    # MuJoCo's default contact softness (solref 20 ms), and stiffer contacts
    # (2 ms, MuJoCo's advice: at least twice the time step).
    mj_settings = [
        mujoco_peer.Setting(c, dt, tc)
        for c in ("geom", "spheres")
        for tc in ([None] if quick else [None, 2e-3])
        for dt in ([5e-4] if quick else [5e-4, 2e-4])
    ]
    cs = core_settings(quick)
    finest = min(h for _, h, _ in cs)
    wanted = [s for s in SCENARIOS if args.only is None or args.only in s.key]
    for sc in wanted:
        clock = time.perf_counter()
        d = sc.length(quick)
        here: list[Row] = []
        for role, h, cells in cs:
            tr, wall = run_plate_core(sc, quick, h, cells, finest)
            here.append(
                Row(
                    sc,
                    "plate-core",
                    core_label(h, cells),
                    sc.measure(tr),
                    wall / d,
                    role,
                    note="fell" if tr["fell"] else "",
                )
            )
        if binary is not None:
            for dt in rapier_dts:
                tr, wall = run_rapier(binary, sc, quick, dt)
                note = ", ".join(
                    n
                    for n, on in (
                        ("fell", tr["fell"]),
                        (f"lifted {tr['lifted']} ms", tr["lifted"]),
                    )
                    if on
                )
                here.append(
                    Row(
                        sc,
                        "rapier",
                        tr["setting"],
                        sc.measure(tr),
                        wall / d,
                        "peer",
                        note=note,
                    )
                )
        if use_mujoco:
            for st in mj_settings:
                tr, wall = run_mujoco(sc, quick, st)
                here.append(
                    Row(
                        sc,
                        f"MuJoCo {mujoco_peer.VERSION}",
                        st.label,
                        sc.measure(tr),
                        wall / d,
                        "peer",
                        note="fell" if tr["fell"] else "",
                    )
                )
        ref = next(r for r in here if r.role == "reference").figure
        for r in here:
            r.error = abs(r.figure - ref)
        rows += here
        for r in here:
            print(
                f"  {sc.key:<22} {r.simulator:<14} {r.setting:<42} {r.figure:>10.4f} {sc.unit:<5} "
                f"err {r.error:>9.2e}  {r.wall_per_s:>9.2e} s/s {r.note}",
                flush=True,
            )
        print(f"{sc.key}: {time.perf_counter() - clock:.1f} s wall", flush=True)
    return rows


# ---------------------------------------------------------------- output


def _fmt(v: float, digits: int = 4) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    if v == 0:
        return "0"
    if abs(v) >= 1e-3 and abs(v) < 1e5:
        return (
            f"{v:.{digits}g}"
            if abs(v) < 1
            else f"{v:.{max(digits - int(math.log10(abs(v))) - 1, 0)}f}"
        )
    return f"{v:.2e}"


def own_uncertainty(here: list[Row]) -> float:
    """The reference's own uncertainty: twice the larger of its changes when
    the step or the cell size is halved (a first-order error estimate, as
    plate-core's error in h is first order where it can be checked against a
    closed form). 0 without the check runs (quick mode)."""
    checks = [r.error for r in here if r.role == "reference check"]
    return 2 * max(checks) if checks else 0.0


def comparison(rows: list[Row], sc: Scenario) -> str:
    """'plate-core is N× faster at M× smaller error than the best peer setting'."""
    here = [r for r in rows if r.scenario is sc]
    core = next(r for r in here if r.role == "plate-core")
    peers = [r for r in here if r.role == "peer"]
    if not peers:
        return f"{sc.key}: no peer ran"
    best = min(peers, key=lambda r: (r.error, r.wall_per_s))
    speed = best.wall_per_s / core.wall_per_s
    faster = f"{speed:.3g}× faster" if speed >= 1 else f"{1 / speed:.3g}× slower"
    peer = f"the best peer setting ({best.simulator}, {best.setting})"
    u = own_uncertainty(here)
    if core.error == 0 and u == 0:
        return (
            f"{sc.key}: plate-core is {faster} than {peer}, at zero error "
            f"against the peer's {_fmt(best.error, 3)} {sc.unit}"
        )
    if core.error <= u:
        return (
            f"{sc.key}: plate-core is {faster} at ≥ {best.error / u:.3g}× smaller error than {peer} "
            f"(plate-core's error is within the reference's own {_fmt(u, 2)} {sc.unit})"
        )
    if best.error >= core.error:
        err = f"{best.error / core.error:.3g}× smaller error"
    else:
        err = f"{core.error / best.error:.3g}× larger error"
    return f"{sc.key}: plate-core is {faster} at {err} than {peer}"


def markdown(rows: list[Row], scenarios: list[Scenario], quick: bool) -> str:
    out = io.StringIO()
    out.write(
        "| scenario | simulator | setting | figure | error vs reference | wall s per simulated s | note |\n"
    )
    out.write("|---|---|---|---|---|---|---|\n")
    for sc in scenarios:
        here = [r for r in rows if r.scenario is sc]
        name = f"{sc.title}: {FIGURE_NAMES[sc.figure]}"
        paper = sc.paper_value(quick)
        if paper is not None:
            ref = next(r for r in here if r.role == "reference").figure
            out.write(
                f"| {name} | {sc.paper_note} | | {_fmt(paper)} | "
                f"reference − this: {_fmt(ref - paper, 3)} | | |\n"
            )
            name = "〃"
        for r in here:
            role = {
                "reference": "reference",
                "reference check": "reference check",
                "plate-core study": "study",
            }.get(r.role, "")
            sim = f"{r.simulator} ({role})" if role else r.simulator
            err = "–" if r.role == "reference" else _fmt(r.error, 3)
            out.write(
                f"| {name} | {sim} | {r.setting} | {_fmt(r.figure)} | {err} | {_fmt(r.wall_per_s, 3)} | {r.note} |\n"
            )
            name = "〃"
    out.write("\n")
    for sc in scenarios:
        out.write(f"- {comparison(rows, sc)}\n")
    return out.getvalue()


def summary(rows: list[Row], scenarios: list[Scenario], quick: bool) -> str:
    """One line per scenario: the reference (and the paper), plate-core at its
    defaults, and each peer simulator's setting of smallest error."""
    sims = list(dict.fromkeys(r.simulator for r in rows if r.role == "peer"))
    out = io.StringIO()
    out.write("| scenario | paper | reference (± own) | plate-core defaults |")
    out.write("".join(f" best {s} |" for s in sims) + "\n")
    out.write("|---|---|---|---|" + "---|" * len(sims) + "\n")

    def cell(r: Row) -> str:
        return f"{_fmt(r.figure)}, err {_fmt(r.error, 2)}, {_fmt(r.wall_per_s, 2)} s/s"

    for sc in scenarios:
        here = [r for r in rows if r.scenario is sc]
        ref = next(r for r in here if r.role == "reference")
        checks = [r for r in here if r.role == "reference check"]
        own = f" ± {_fmt(own_uncertainty(here), 2)}" if checks else ""
        core = next(r for r in here if r.role == "plate-core")
        paper = sc.paper_value(quick)
        out.write(
            f"| {sc.key} [{sc.unit}] | {'–' if paper is None else _fmt(paper)} | {_fmt(ref.figure)}{own} | {cell(core)} |"
        )
        for sim in sims:
            mine = [r for r in here if r.simulator == sim and r.role == "peer"]
            if mine:
                b = min(mine, key=lambda r: (r.error, r.wall_per_s))
                out.write(f" {cell(b)} ({b.setting}) |")
            else:
                out.write(" – |")
        out.write("\n")
    return out.getvalue()


def write_csv(rows: list[Row], path: Path, quick: bool) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(
            [
                "scenario",
                "figure",
                "unit",
                "paper",
                "simulator",
                "role",
                "setting",
                "value",
                "error_vs_reference",
                "wall_s_per_simulated_s",
                "note",
            ]
        )
        for r in rows:
            sc = r.scenario
            paper = sc.paper_value(quick)
            w.writerow(
                [
                    sc.key,
                    FIGURE_NAMES[sc.figure],
                    sc.unit,
                    "" if paper is None else repr(paper),
                    r.simulator,
                    r.role,
                    r.setting,
                    repr(r.figure),
                    repr(r.error),
                    repr(r.wall_per_s),
                    r.note,
                ]
            )


ERROR_FLOOR = 1e-6  # errors of 0 are drawn here on the log axis


def plot(rows: list[Row], scenarios: list[Scenario], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(scenarios)
    cols = min(4, n)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(
        nrows, cols, figsize=(4.2 * cols, 3.6 * nrows), squeeze=False
    )
    style: dict[str, tuple[str, str]] = {}
    markers = iter("sD^v<>ph*XP")
    colors = {"plate-core": "tab:blue", "rapier": "tab:orange"}
    for ax, sc in zip(axes.flat, scenarios):
        for r in (r for r in rows if r.scenario is sc and r.role != "reference"):
            key = f"{r.simulator}: {r.setting}"
            if key not in style:
                m = (
                    "o"
                    if r.role == "plate-core"
                    else "."
                    if r.simulator == "plate-core"
                    else next(markers, "o")
                )
                c = colors.get(
                    r.simulator, "tab:green" if "geom" in r.setting else "tab:red"
                )
                style[key] = (m, c)
            m, c = style[key]
            ax.loglog(
                [r.wall_per_s],
                [max(r.error, ERROR_FLOOR)],
                m,
                color=c,
                ms=9 if m != "." else 12,
                label=key,
            )
        ax.set_title(f"{sc.key}\n{FIGURE_NAMES[sc.figure]}", fontsize=9)
        ax.set_xlabel("wall time per simulated second [s]", fontsize=8)
        ax.set_ylabel(f"|error| vs reference [{sc.unit}]", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    handles, labels = [], []
    for ax in axes.flat:
        for hd, lb in zip(*ax.get_legend_handles_labels()):
            if lb not in labels:
                handles.append(hd)
                labels.append(lb)
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7, frameon=False)
    fig.suptitle(
        f"Peer benchmark: error vs cost (errors of 0 drawn at {ERROR_FLOOR:g})",
        fontsize=11,
    )
    fig.tight_layout(rect=(0, 0.04 + 0.018 * math.ceil(len(labels) / 3), 1, 0.97))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--quick",
        action="store_true",
        help="smoke test: short runs and one setting per peer",
    )
    p.add_argument(
        "--out", default=str(ROOT / "target" / "bench"), help="output directory"
    )
    p.add_argument("--only", help="run only the scenarios whose key contains this")
    p.add_argument(
        "--rapier-bin",
        help="path of plate-sim's peer binary (default: build it with cargo)",
    )
    p.add_argument("--no-rapier", action="store_true", help="skip the rapier rows")
    p.add_argument("--no-mujoco", action="store_true", help="skip the MuJoCo rows")
    args = p.parse_args(argv)
    clock = time.perf_counter()
    skipped: list[str] = []
    rows = run_all(args, skipped)
    scenarios = [s for s in SCENARIOS if any(r.scenario is s for r in rows)]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    md = "".join(f"> {line}\n\n" for line in skipped) + markdown(
        rows, scenarios, args.quick
    )
    short = summary(rows, scenarios, args.quick)
    print()
    print(md)
    print(short)
    (out / "peers.md").write_text(md + "\n" + short)
    write_csv(rows, out / "peers.csv", args.quick)
    plot(rows, scenarios, out / "peers.png")
    print(f"wrote {out / 'peers.md'}, {out / 'peers.csv'}, {out / 'peers.png'}")
    print(
        f"peer benchmark{' (quick)' if args.quick else ''}: {time.perf_counter() - clock:.1f} s wall"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
