"""Progress reporting: a tqdm bar when available, else a line on stderr, or a user callable."""

from __future__ import annotations

import sys
from typing import Callable, Optional, Union

__all__ = ["Progress", "ProgressLike"]

ProgressLike = Union[bool, None, Callable[[int, int], None]]
"""False/None: silent; True: a bar; a callable: called as ``progress(done, total)``."""


class Progress:
    """Adapts :data:`ProgressLike` to ``update(done, total)`` calls; ``close()`` when done."""

    def __init__(
        self, progress: ProgressLike, description: str = "render", unit: str = "sample"
    ) -> None:
        self._callback: Optional[Callable[[int, int], None]] = None
        self._bar = None
        self._description = description
        self._text = False
        if callable(progress):
            self._callback = progress
        elif progress:
            try:
                from tqdm.auto import tqdm

                self._bar = tqdm(total=0, desc=description, unit=unit, unit_scale=unit == "sample")
            except ImportError:
                self._text = True

    def update(self, done: int, total: int) -> None:
        if self._callback is not None:
            self._callback(done, total)
        elif self._bar is not None:
            if self._bar.total != total:
                self._bar.total = total
            self._bar.update(done - self._bar.n)
        elif self._text and total:
            sys.stderr.write(f"\r{self._description}: {100.0 * done / total:5.1f} %")
            sys.stderr.flush()

    @property
    def active(self) -> bool:
        return self._callback is not None or self._bar is not None or self._text

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
        elif self._text:
            sys.stderr.write("\n")
