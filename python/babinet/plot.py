"""Plotting helpers (matplotlib, imported on first use): images on linear or dB scales with
colour bars, and 1-D cuts against a reference."""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

__all__ = ["db", "show_image", "plot_cut", "to_srgb8"]


def db(values: np.ndarray, reference: float = 1.0, floor_db: float = -120.0) -> np.ndarray:
    """10·log10(values / reference), clipped below at ``floor_db`` (zeros included)."""
    v = np.asarray(values, dtype=np.float64) / reference
    with np.errstate(divide="ignore", invalid="ignore"):
        out = 10.0 * np.log10(v)
    return np.where(np.isfinite(out), np.maximum(out, floor_db), floor_db)


def to_srgb8(rgb: np.ndarray, exposure: float = 0.0) -> np.ndarray:
    """Linear sRGB → 8-bit sRGB (×2^exposure, clipped to [0, 1], IEC 61966-2-1 encoding)."""
    c = np.clip(np.nan_to_num(np.asarray(rgb, dtype=np.float64)) * 2.0**exposure, 0.0, 1.0)
    e = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1.0 / 2.4) - 0.055)
    return (e * 255.0 + 0.5).astype(np.uint8)


def _luminance(image: np.ndarray) -> np.ndarray:
    """Y of linear sRGB, or the image itself when monochrome."""
    if image.ndim == 3:
        return image @ np.array([0.2126729, 0.7151522, 0.0721750])
    return image


def show_image(
    image: np.ndarray,
    scale: str = "linear",
    *,
    ax: Any = None,
    title: Optional[str] = None,
    colorbar: bool = True,
    exposure: float = 0.0,
    dynamic_range_db: float = 60.0,
    label: Optional[str] = None,
    cmap: str = "inferno",
) -> Any:
    """Shows a render. ``scale="linear"``: RGB images as sRGB (× 2^exposure), monochrome ones
    with a colour map and bar; ``scale="db"``: 10·log10 of the luminance, the top
    ``dynamic_range_db`` decibels, with a bar. Returns the matplotlib ``AxesImage``."""
    import matplotlib.pyplot as plt

    if scale not in ("linear", "db"):
        raise ValueError(f"scale must be 'linear' or 'db', got {scale!r}")
    image = np.asarray(image)
    if image.ndim not in (2, 3) or (image.ndim == 3 and image.shape[2] != 3):
        raise ValueError(f"expected an [H, W] or [H, W, 3] image, got shape {image.shape}")
    ax = plt.gca() if ax is None else ax
    if scale == "linear" and image.ndim == 3:
        im = ax.imshow(to_srgb8(image, exposure), interpolation="nearest")
    else:
        values = _luminance(image)
        if scale == "db":
            values = db(values)
            top = float(values.max())
            im = ax.imshow(
                values, cmap=cmap, vmin=top - dynamic_range_db, vmax=top, interpolation="nearest"
            )
            label = label or "dB"
        else:
            im = ax.imshow(values, cmap=cmap, interpolation="nearest")
        if colorbar:
            ax.figure.colorbar(im, ax=ax, label=label)
    ax.set_axis_off()
    if title:
        ax.set_title(title)
    return im


def plot_cut(
    ours: np.ndarray,
    reference: Optional[np.ndarray] = None,
    x: Optional[Sequence[float]] = None,
    *,
    ax: Any = None,
    log: bool = True,
    labels: Sequence[str] = ("babinet", "reference"),
    xlabel: str = "",
    ylabel: str = "",
    title: Optional[str] = None,
) -> Any:
    """A 1-D cut of ours against a reference (the paper's Fig. 4 style): lines over ``x``
    (default: indices), a log y axis when ``log``. Returns the axes."""
    import matplotlib.pyplot as plt

    ours = np.asarray(ours, dtype=np.float64).ravel()
    x = np.arange(ours.size) if x is None else np.asarray(x, dtype=np.float64)
    if x.shape != ours.shape:
        raise ValueError(f"x has {x.size} values, the cut {ours.size}")
    ax = plt.gca() if ax is None else ax
    ax.plot(x, ours, label=labels[0], lw=1.5)
    if reference is not None:
        ref = np.asarray(reference, dtype=np.float64).ravel()
        if ref.shape != ours.shape:
            raise ValueError(f"reference has {ref.size} values, the cut {ours.size}")
        ax.plot(x, ref, "--", label=labels[1], lw=1.2, color="k")
    if log:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    return ax
