"""Raw films: per-pixel sums of weighted samples and sample counts, mergeable across renders."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np

from . import _babinet as _native

__all__ = ["Film"]


@dataclass
class Film:
    """Per-pixel float64 sums (CIE XYZ [H, W, 3] for RGB films, [H, W] for monochrome ones) and
    uint32 sample counts [H, W]. Films of disjoint sample ranges of the same render add up to
    the film of all of them (:meth:`merged`)."""

    sums: np.ndarray
    counts: np.ndarray

    @property
    def monochrome(self) -> bool:
        """True for a monochrome film (one channel)."""
        return self.sums.ndim == 2

    @property
    def shape(self) -> tuple:
        """(height, width)."""
        return tuple(self.counts.shape)

    def image(self) -> np.ndarray:
        """Per-pixel means: linear sRGB [H, W, 3] (RGB films) or [H, W] (monochrome), float64,
        0 where no sample landed. Same arithmetic as the CLI's ``.npy``."""
        if self.monochrome:
            return _native.resolve_mono(self.sums, self.counts)
        return _native.resolve_rgb(self.sums, self.counts)

    def copy(self) -> "Film":
        return Film(self.sums.copy(), self.counts.copy())

    def add(self, other: "Film") -> None:
        """Adds ``other``'s sums and counts in place (the engine's ``Film::merge``)."""
        if self.sums.shape != other.sums.shape:
            raise ValueError(
                f"cannot merge films of shapes {self.sums.shape} and {other.sums.shape}"
            )
        np.add(self.sums, other.sums, out=self.sums)
        np.add(self.counts, other.counts, out=self.counts)

    @staticmethod
    def merged(films: Iterable["Film"]) -> "Film":
        """The sum of ``films``, added left to right (so the order fixes the bits)."""
        it = iter(films)
        try:
            acc = next(it).copy()
        except StopIteration:
            raise ValueError("merge needs at least one film") from None
        for f in it:
            acc.add(f)
        return acc
