"""Argument checking shared by the public classes (types only; the *values*
are checked by the Rust core, which owns the rules and the messages)."""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._errors import PlateTypeError


def real(name: str, value: Any) -> float:
    """Return ``value`` as a float, or raise :class:`PlateTypeError`.

    Accepts Python and numpy reals (not ``bool``, not strings)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise PlateTypeError(f"{name}: expected a real number, got {type(value).__name__} ({value!r})")
    return float(value)


def integer(name: str, value: Any) -> int:
    """Return ``value`` as an int, or raise :class:`PlateTypeError`."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise PlateTypeError(f"{name}: expected an integer, got {type(value).__name__} ({value!r})")
    return int(value)


def i64(name: str, value: Any) -> int:
    """An integer that also fits the native layer's 64-bit signed integers
    (larger ones are out of range for every count the core takes)."""
    v = integer(name, value)
    if not -(2**63) <= v < 2**63:
        from ._errors import OutOfRangeError

        err = OutOfRangeError(f"{name} = {v} is out of range: expected a 64-bit integer")
        err.name, err.value, err.expected = name, float(v), "a 64-bit integer"
        raise err
    return v


def float_nd(name: str, value: Any) -> NDArray[np.float64]:
    """Convert ``value`` (a real number or an array of them, any shape) to a
    float64 array, or raise :class:`PlateTypeError`."""
    if isinstance(value, (str, bytes)):
        raise PlateTypeError(f"{name}: expected real numbers, got {type(value).__name__}")
    try:
        arr = np.asarray(value)
    except Exception as exc:
        raise PlateTypeError(f"{name}: expected real numbers, could not convert: {exc}") from None
    if arr.dtype == np.bool_ or not (np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer)):
        raise PlateTypeError(f"{name}: expected real numbers, got dtype {arr.dtype}")
    return np.ascontiguousarray(arr, dtype=np.float64)


def float_array(name: str, value: Any, ndim: int, last: int | None = None) -> NDArray[np.float64]:
    """Convert ``value`` to a C-contiguous float64 array with ``ndim`` dimensions
    (and ``last`` entries along the last one, if given), or raise
    :class:`PlateTypeError` saying what was expected."""
    if isinstance(value, (str, bytes)):
        raise PlateTypeError(f"{name}: expected an array of floats, got {type(value).__name__}")
    try:
        arr = np.asarray(value)
    except Exception as exc:  # ragged lists and the like
        raise PlateTypeError(f"{name}: expected an array of floats, could not convert: {exc}") from None
    if arr.dtype == np.bool_ or not (np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer)):
        raise PlateTypeError(f"{name}: expected an array of real numbers, got dtype {arr.dtype}")
    if arr.ndim != ndim:
        want = f"({'n, ' * (ndim - 1)}{last if last is not None else 'n'})" if ndim > 1 else "(n,)"
        raise PlateTypeError(f"{name}: expected an array of shape {want}, got shape {arr.shape}")
    if last is not None and arr.shape[-1] != last:
        raise PlateTypeError(
            f"{name}: expected {last} entries along the last axis, got shape {arr.shape}"
        )
    return np.ascontiguousarray(arr, dtype=np.float64)


def fmt(value: float) -> str:
    """Short, exact-enough float text for ``repr`` (``0.034``, ``9.80665``)."""
    return repr(float(value))
