"""Rendering: results and statistics, partial renders of sample ranges, and merging them."""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Iterable, List, Optional, Tuple

import numpy as np

from . import _babinet as _native
from ._film import Film
from ._progress import Progress, ProgressLike

if TYPE_CHECKING:
    from ._scene import Scene

__all__ = [
    "RenderInterrupted",
    "RenderResult",
    "RenderStats",
    "merge",
    "plan_chunks",
    "render_chunked",
    "render_partial",
]


class RenderInterrupted(UserWarning):
    """Warned when Ctrl-C stopped a render; the result holds every sample completed."""


@dataclass(frozen=True)
class RenderStats:
    """Statistics of a render (of the sum of merged renders)."""

    seconds: float
    samples: int
    rays: int
    invalid_samples: int
    threads: int
    #: Free-space-diffraction lobes built (ptracer and bdpt with FSD; 0 otherwise).
    fsd_lobes: int = 0
    #: One-off preparation before the first sample (FSD tables and edge index), not in seconds.
    setup_seconds: float = 0.0

    @staticmethod
    def summed(stats: Iterable["RenderStats"]) -> "RenderStats":
        """Totals (seconds add up as compute time; threads is the largest)."""
        s = list(stats)
        return RenderStats(
            seconds=sum(x.seconds for x in s),
            samples=sum(x.samples for x in s),
            rays=sum(x.rays for x in s),
            invalid_samples=sum(x.invalid_samples for x in s),
            threads=max((x.threads for x in s), default=0),
            fsd_lobes=sum(x.fsd_lobes for x in s),
            setup_seconds=sum(x.setup_seconds for x in s),
        )


@dataclass
class RenderResult:
    """One sensor's render: the raw ``film``, ``stats``, and whether Ctrl-C cut it short."""

    film: Film
    stats: RenderStats
    interrupted: bool
    sensor: int = 0
    _image: Optional[np.ndarray] = field(default=None, repr=False, compare=False)

    @property
    def image(self) -> np.ndarray:
        """Linear sRGB [H, W, 3] or monochrome [H, W], float64 (computed once)."""
        if self._image is None:
            self._image = self.film.image()
        return self._image


def render_partial(
    scene: "Scene",
    sensor: int = 0,
    spp: Optional[int] = None,
    seed: Optional[int] = None,
    first_sample: int = 0,
    *,
    threads: int = 0,
    progress: ProgressLike = False,
) -> RenderResult:
    """Renders samples ``[first_sample, first_sample + spp)`` of ``sensor`` (``spp``/``seed``
    default to the scene's sampler). Partial renders of disjoint ranges :func:`merge` into the
    render of their union. Ctrl-C stops early (``interrupted``) and warns."""
    if spp is not None and (int(spp) != spp or spp < 1):
        raise ValueError(f"spp must be a positive integer, got {spp!r}")
    if first_sample < 0:
        raise ValueError(f"first_sample must be ≥ 0, got {first_sample}")
    if threads < 0:
        raise ValueError(f"threads must be ≥ 0 (0 = all cores), got {threads}")
    if seed is not None and seed < 0:
        raise ValueError(f"seed must be ≥ 0, got {seed}")
    bar = Progress(progress, f"sensor {sensor}")
    try:
        sums, counts, stats, interrupted = _native.render(
            scene._native_scene(),
            sensor,
            None if spp is None else int(spp),
            seed,
            threads,
            first_sample,
            bar.update if bar.active else None,
        )
    finally:
        bar.close()
    if interrupted:
        warnings.warn(
            f"render interrupted: {int(counts.min())} to {int(counts.max())} samples per pixel",
            RenderInterrupted,
            stacklevel=2,
        )
    return RenderResult(Film(sums, counts), RenderStats(**stats), interrupted, sensor)


def merge(parts: Iterable[RenderResult]) -> RenderResult:
    """Adds partial renders of one sensor, left to right (the order fixes the bits)."""
    parts = list(parts)
    if not parts:
        raise ValueError("merge needs at least one render")
    if len({p.sensor for p in parts}) != 1:
        raise ValueError("merge: the renders are of different sensors")
    return RenderResult(
        Film.merged(p.film for p in parts),
        RenderStats.summed(p.stats for p in parts),
        any(p.interrupted for p in parts),
        parts[0].sensor,
    )


def plan_chunks(spp: int, chunk_spp: int) -> List[Tuple[int, int]]:
    """Sample ranges ``(first_sample, count)`` covering ``[0, spp)`` in chunks of ``chunk_spp``
    (the last one shorter): a pure function of its arguments, so every cluster sums alike."""
    if spp < 1 or chunk_spp < 1:
        raise ValueError(f"spp ({spp}) and chunk_spp ({chunk_spp}) must be ≥ 1")
    return [(s, min(chunk_spp, spp - s)) for s in range(0, spp, chunk_spp)]


def default_chunk_spp(spp: int, light_reuse: int = 1) -> int:
    """16 chunks (fewer when spp < 16), rounded up to a multiple of the scene's ``light_reuse``
    (so no chunk boundary cuts a group of samples sharing a light subpath, which would trace it
    once per chunk): independent of the cluster, so the bits are too."""
    chunk = max(1, -(-spp // 16))
    return -(-chunk // light_reuse) * light_reuse


def render_chunked(
    scene: "Scene",
    spp: Optional[int] = None,
    chunk_spp: Optional[int] = None,
    *,
    sensor: int = 0,
    seed: Optional[int] = None,
    threads: int = 0,
) -> RenderResult:
    """Renders ``spp`` samples as :func:`plan_chunks` and merges them in chunk order: bitwise what
    :func:`babinet.distributed.render` returns for the same arguments."""
    spp = scene.sensors[sensor]["spp"] if spp is None else spp
    chunk_spp = default_chunk_spp(spp, scene.light_reuse) if chunk_spp is None else chunk_spp
    return merge(
        render_partial(scene, sensor, count, seed, first, threads=threads)
        for first, count in plan_chunks(spp, chunk_spp)
    )
