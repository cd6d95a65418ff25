"""Matplotlib figures in the style of the paper's Fig. 13, 15, 17 and 19:
stacked panels of the plate's X [mm] and Θ [deg] and the object's x, y [mm]
and θ [deg] against time [s], sharing the time axis, labelled (a), (b), ...

Each function takes a *source*: a :class:`~hyperplate.Rollout`, a closed-loop
:class:`~hyperplate.Run`, a :class:`~hyperplate.LogData` from
:func:`~hyperplate.read_log`, or a mapping with the keys ``t``, ``plate_x``,
``plate_theta``, ``x``, ``y``, ``theta`` (SI units: s, m, rad). Figures are
returned, not shown; save them with ``fig.savefig("fig13.png", dpi=150)``.

Matplotlib is imported lazily, so ``import hyperplate`` does not need it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ._errors import PlateTypeError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["Series", "series", "motion_figure", "mode_phases", "fig13", "fig15", "fig17", "fig19", "top_view"]


@dataclass(frozen=True)
class Series:
    """The time series a figure draws (SI units).

    Attributes:
        t: time [s]; plate_x: X [m]; plate_theta: Θ [rad]; x, y: object
        position [m]; theta: object heading [rad]; mode: optional controller
        mode label per sample (used to shade the phases in :func:`fig19`).
    """

    t: NDArray[np.float64]
    plate_x: NDArray[np.float64]
    plate_theta: NDArray[np.float64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    theta: NDArray[np.float64]
    mode: NDArray[Any] | None = None


_KEYS = ("t", "plate_x", "plate_theta", "x", "y", "theta")


def series(source: Any) -> Series:
    """Extract a :class:`Series` from a rollout, run, log or mapping."""
    if isinstance(source, Series):
        return source
    if hasattr(source, "series") and callable(source.series):
        return series(source.series())

    def get(k: str) -> Any:
        return source[k] if isinstance(source, Mapping) else getattr(source, k)

    try:
        vals = {k: np.asarray(get(k), dtype=np.float64) for k in _KEYS}
    except (KeyError, AttributeError) as exc:
        raise PlateTypeError(
            f"cannot plot a {type(source).__name__}: expected a Rollout, Run, LogData or a mapping with keys "
            f"{', '.join(_KEYS)} (missing {exc})"
        ) from None
    n = len(vals["t"])
    for k, v in vals.items():
        if v.ndim != 1 or len(v) != n:
            raise PlateTypeError(f"plot source: {k} must be 1-D with {n} samples like t, got shape {v.shape}")
    mode = None
    try:
        mode = np.asarray(get("mode"))
        if mode.shape != (n,):
            mode = None
    except (KeyError, AttributeError):
        mode = None
    return Series(mode=mode, **vals)


# (key, axis label, scale from SI to the plotted unit)
_PANELS: dict[str, tuple[str, str, float]] = {
    "X": ("plate_x", "X [mm]", 1e3),
    "Theta": ("plate_theta", "Θ [deg]", 180.0 / np.pi),
    "x": ("x", "$^m x_B$ [mm]", 1e3),
    "y": ("y", "$^m y_B$ [mm]", 1e3),
    "theta": ("theta", "$^m θ_B$ [deg]", 180.0 / np.pi),
}


def motion_figure(
    source: Any,
    panels: Sequence[str] = ("X", "Theta", "x", "y", "theta"),
    *,
    goal: Mapping[str, float] | None = None,
    phases: Sequence[tuple[float, float, str]] | None = None,
    title: str | None = None,
    unwrap_theta: bool = True,
) -> Figure:
    """Stacked panels against time, one per name in ``panels``.

    Args:
        source: what to draw (see the module docstring).
        panels: any of ``"X"``, ``"Theta"`` (plate), ``"x"``, ``"y"``,
            ``"theta"`` (object), top to bottom.
        goal: goal values in SI units keyed by panel name (e.g.
            ``{"x": 0.07}``), drawn as broken lines like the paper's.
        phases: ``(t_start, t_end, label)`` spans shaded on every panel.
        title: figure title.
        unwrap_theta: unwrap the object's heading so that it does not jump at ±180°.
    """
    import matplotlib.pyplot as plt

    s = series(source)
    bad = [p for p in panels if p not in _PANELS]
    if bad or not panels:
        raise PlateTypeError(f"panels: expected names from {list(_PANELS)}, got {list(panels)}")
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(6.0, 1.55 * len(panels) + 0.7), squeeze=False)
    for k, (ax, name) in enumerate(zip(axes[:, 0], panels)):
        key, label, scale = _PANELS[name]
        v = getattr(s, key)
        if name == "theta" and unwrap_theta:
            v = np.unwrap(v)
        ax.plot(s.t, v * scale, color="black", linewidth=1.0)
        if goal and name in goal:
            ax.axhline(goal[name] * scale, color="black", linestyle="--", linewidth=0.8)
        for j, (a, b, lab) in enumerate(phases or ()):
            colour = _PHASE_COLOURS.get(lab, "0.92" if j % 2 == 0 else "0.85")
            ax.axvspan(a, b, color=colour, zorder=0, linewidth=0, label=lab if k == 0 else None)
        ax.set_ylabel(label)
        ax.text(-0.16, 0.5, f"({chr(ord('a') + k)})", transform=ax.transAxes, ha="right", va="center", fontsize=9)
        ax.grid(True, color="0.85", linewidth=0.5)
        ax.margins(x=0)
    if phases:
        handles, labels = axes[0, 0].get_legend_handles_labels()
        seen = dict(zip(labels, handles))
        shown = {k: v for k, v in seen.items() if k not in ("hold", "idle")}
        if shown:
            axes[0, 0].legend(
                shown.values(), shown.keys(), loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=len(shown),
                frameon=False, fontsize=8, handlelength=1.2,
            )
    axes[-1, 0].set_xlabel("Time [s]")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.align_ylabels(axes[:, 0])
    fig.tight_layout()
    return fig


def fig13(source: Any, *, goal_x: float | None = None, title: str | None = "x-directional motion") -> Figure:
    """Fig. 13: X, Θ and the object's x against time (x-directional motion);
    ``goal_x`` [m] is drawn as a broken line."""
    return motion_figure(source, ("X", "Theta", "x"), goal=None if goal_x is None else {"x": goal_x}, title=title)


def fig15(source: Any, *, goal_y: float | None = None, title: str | None = "y-directional motion") -> Figure:
    """Fig. 15: X, Θ and the object's y against time (y-directional motion);
    ``goal_y`` [m] is drawn as a broken line."""
    return motion_figure(source, ("X", "Theta", "y"), goal=None if goal_y is None else {"y": goal_y}, title=title)


def fig17(source: Any, *, title: str | None = "rotational motion") -> Figure:
    """Fig. 17: X, Θ and the object's x, y, θ against time (rotation)."""
    return motion_figure(source, ("X", "Theta", "x", "y", "theta"), title=title)


_STEP_OF_MODE = {"rotate": "rotate", "translate_x": "x", "translate_y": "y"}
_PHASE_COLOURS = {
    "rotate": "#dbe8f6",
    "x": "#fbe3cf",
    "y": "#dcefd9",
    "done": "#eeeeee",
    "fault": "#f6d5d5",
    "idle": "#ffffff",
    "hold": "#ffffff",
}


def mode_phases(mode: Any, t: Any) -> list[tuple[float, float, str]]:
    """Fig. 9 steps as spans ``(t_start, t_end, label)`` from the controller's
    mode per sample: ``"rotate"``, ``"x"``, ``"y"`` (a hold between two cycles
    belongs to the step before it), ``"done"``, ``"fault"``."""
    m = np.asarray(mode).astype(str)
    tt = np.asarray(t, dtype=np.float64)
    if len(m) == 0:
        return []
    mapped = np.array([_STEP_OF_MODE.get(name, name) for name in np.unique(m)], dtype=object)
    lab_of = dict(zip(np.unique(m), mapped))
    own = np.vectorize(lab_of.get, otypes=[object])(m)
    # forward-fill holds with the last non-hold label (vectorised)
    idx = np.where(m != "hold", np.arange(len(m)), -1)
    idx = np.maximum.accumulate(idx)
    lab = np.where(idx >= 0, own[np.maximum(idx, 0)], "hold").astype(str)
    cut = np.flatnonzero(lab[1:] != lab[:-1]) + 1
    starts = np.concatenate([[0], cut])
    ends = np.concatenate([cut, [len(lab) - 1]])
    return [(float(tt[a]), float(tt[b]), str(lab[a])) for a, b in zip(starts, ends)]


def _mode_phases(s: Series) -> list[tuple[float, float, str]]:
    return [] if s.mode is None else mode_phases(s.mode, s.t)


def fig19(
    source: Any,
    *,
    goal: tuple[float, float, float] | None = None,
    phases: Sequence[tuple[float, float, str]] | None = None,
    title: str | None = "goal set of position and orientation",
) -> Figure:
    """Fig. 19: X, Θ and x, y, θ during a goal-set manipulation.

    Args:
        goal: ``(x_G, y_G, θ_G)`` [m, m, rad], drawn as broken lines.
        phases: shaded ``(t_start, t_end, label)`` spans; by default the
            Fig. 9 steps from the source's controller mode per sample
            (:func:`mode_phases`), if it has one.
    """
    s = series(source)
    g = None if goal is None else {"x": goal[0], "y": goal[1], "theta": goal[2]}
    return motion_figure(
        s, ("X", "Theta", "x", "y", "theta"), goal=g, phases=_mode_phases(s) if phases is None else phases, title=title
    )


def top_view(
    source: Any,
    shape: Any,
    plate: Any,
    *,
    count: int = 6,
    goal: tuple[float, float, float] | None = None,
    title: str | None = None,
) -> Figure:
    """The plate seen from +z_m with the object's outline at ``count`` evenly
    spaced times (like the paper's photo series, Fig. 12, 14, 16, 18) and
    its centre's path. ``shape`` is a :class:`~hyperplate.Shape`, ``plate``
    a :class:`~hyperplate.Plate`; ``goal`` an ``(x, y, θ)`` drawn dashed."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    s = series(source)
    outline = np.asarray(shape.outline())
    fig, ax = plt.subplots(figsize=(5.0, 5.0 * (plate.y_max - plate.y_min) / (plate.x_max - plate.x_min) + 0.6))
    ax.add_patch(
        Rectangle(
            (plate.x_min * 1e3, plate.y_min * 1e3),
            (plate.x_max - plate.x_min) * 1e3,
            (plate.y_max - plate.y_min) * 1e3,
            facecolor="0.95",
            edgecolor="black",
        )
    )
    ax.plot(s.x * 1e3, s.y * 1e3, color="0.5", linewidth=0.8)

    def draw(x: float, y: float, th: float, **kw: Any) -> None:
        c, sn = np.cos(th), np.sin(th)
        pts = outline @ np.array([[c, sn], [-sn, c]]) + [x, y]
        closed = np.vstack([pts, pts[:1]]) * 1e3
        ax.plot(closed[:, 0], closed[:, 1], **kw)
        head = np.array([[x, y], [x + c * 0.6 * np.max(np.abs(outline)), y + sn * 0.6 * np.max(np.abs(outline))]]) * 1e3
        ax.plot(head[:, 0], head[:, 1], **kw)

    idx = np.unique(np.linspace(0, len(s.t) - 1, max(count, 1)).round().astype(int))
    for j, i in enumerate(idx):
        shade = 0.75 - 0.75 * j / max(len(idx) - 1, 1)
        draw(s.x[i], s.y[i], s.theta[i], color=str(shade), linewidth=1.0)
    if goal is not None:
        draw(*goal, color="black", linestyle="--", linewidth=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("$x_m$ [mm]")
    ax.set_ylabel("$y_m$ [mm]")
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    return fig
