"""Progress bars (tqdm, optional) for long Python calls.

A bar is shown when ``progress`` is ``True``, or when it is ``None`` (the
default of every call that takes one) and standard error is a terminal and
the environment variable ``HYPERPLATE_PROGRESS`` is not ``0``. Without tqdm
installed there is no bar (``pip install tqdm`` or ``'hyperplate[progress]'``).
Set ``HYPERPLATE_PROGRESS=0`` to switch every bar off, ``1`` to force them on.
"""

from __future__ import annotations

import importlib
import os
import sys
from types import TracebackType
from typing import Any


def enabled(progress: bool | None) -> bool:
    """Whether a call given ``progress`` shows a bar."""
    env = os.environ.get("HYPERPLATE_PROGRESS")
    if progress is not None:
        on = bool(progress)
    elif env is not None:
        on = env.strip() not in ("", "0", "false", "no", "off")
    else:
        on = bool(getattr(sys.stderr, "isatty", lambda: False)())
    if not on:
        return False
    try:
        importlib.import_module("tqdm")
    except ImportError:
        return False
    return True


class Bar:
    """A tqdm bar, or nothing, with the same three methods."""

    def __init__(self, total: int, desc: str, unit: str, progress: bool | None, initial: int = 0) -> None:
        self._bar: Any = None
        if enabled(progress):
            tqdm = importlib.import_module("tqdm.auto").tqdm
            self._bar = tqdm(total=total, desc=desc, unit=unit, initial=initial, dynamic_ncols=True, leave=True)

    def update(self, n: int) -> None:
        if self._bar is not None:
            self._bar.update(n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()

    def __enter__(self) -> Bar:
        return self

    def __exit__(
        self, t: type[BaseException] | None, v: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
