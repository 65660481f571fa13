#!/usr/bin/env python3
"""Expected Fraunhofer fringes of the scenes in docs/scenes.md, on the 256 × 256 right-wall film.

    python3 scenes/fsd/fringes.py

numpy only. For each aperture of make_scenes.py the scalar Fraunhofer intensity along the
horizontal row through the pattern (|F(ξ_a, 0)|² with F the aperture's 2-D Fourier transform,
computed from its chord function on a fine grid) is scanned for its minima and maxima; the
direction sine ξ is mapped to the wall (a = D ξ / √(1 − ξ²), D = 5000 λ) and to pixels
(2e4 λ / 256 = 78.125 λ per pixel). Closed forms are printed next to the numbers where they exist.
"""

import math
import sys

import numpy as np

sys.dont_write_bytecode = True
from make_scenes import fig8_apertures  # noqa: E402

D = 5000.0  # λ, screen to right wall
PIXEL = 2e4 / 256  # λ per pixel


def inside(poly, pts):
    """Even-odd point-in-polygon for many points."""
    x, y = pts[:, 0], pts[:, 1]
    res = np.zeros(len(pts), dtype=bool)
    n = len(poly)
    for i in range(n):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % n]
        cross = ((y0 > y) != (y1 > y)) & (x < (x1 - x0) * (y - y0) / (y1 - y0 + 1e-300) + x0)
        res ^= cross
    return res


def chord(ap, axis, h=0.01, extent=6.5):
    """Chord function w(s) = ∫ 1_A dt along `axis` (0: a, 1: b) of the opening."""
    s = np.arange(-extent, extent, h) + h / 2
    g = np.stack(np.meshgrid(s, s, indexing="ij"), axis=-1).reshape(-1, 2)
    if axis == 1:
        g = g[:, ::-1]
    mask = inside(ap.outline, g)
    for fv, ft in ap.fills:  # filled parts (bar, central disk) are opaque
        fv = np.asarray(fv)
        for tri in np.asarray(ft):
            mask &= ~inside(fv[tri], g)
    return s, mask.reshape(len(s), len(s)).sum(axis=1) * h


def cut(ap, axis, xi):
    s, w = chord(ap, axis)
    f = (w[None, :] * np.exp(-2j * np.pi * xi[:, None] * s[None, :])).sum(axis=1)
    return np.abs(f) ** 2


def extrema(i, merge=20):
    """Local minima and maxima; minima closer than `merge` samples (a flat double zero) count
    once, maxima below 1e-4 of the centre (between such zeros) are dropped."""
    d = np.diff(i)
    mins = np.where((d[:-1] < 0) & (d[1:] >= 0))[0] + 1
    maxs = np.where((d[:-1] > 0) & (d[1:] <= 0))[0] + 1
    kept = []
    for m in mins:
        if kept and m - kept[-1] < merge:
            continue
        kept.append(m)
    maxs = [m for m in maxs if i[m] > 1e-4 * i[0]]
    return kept, maxs


def px(xi):
    return D * xi / math.sqrt(1 - xi * xi) / PIXEL


def main():
    xi = np.linspace(0.0, 0.95, 9501)
    print(f"{'aperture':14s} {'cut':3s}  first minima ξ (pixels from the centre)        first side maxima ξ (px)")
    for ap in fig8_apertures():
        for axis in (0, 1):
            if ap.name in ("single-slit", "double-slit") and axis == 1:
                continue
            i = cut(ap, axis, xi)
            mins, maxs = extrema(i)
            ms = ", ".join(f"{xi[m]:.3f} ({px(xi[m]):.1f})" for m in mins[:3])
            xs = ", ".join(f"{xi[m]:.3f} ({px(xi[m]):.1f}, {i[m] / i[0]:.3f})" for m in maxs[:3])
            print(f"{ap.name:14s} {'ab'[axis]:3s}  {ms:46s} {xs}")
    print()
    print("closed forms: single slit a = 2λ: zeros ξ = mλ/a = 0.5 m (30°: %.1f px)" % px(0.5))
    print("  double slit d = 5λ, a = 1λ: maxima ξ = m/5:", ", ".join(f"{px(m / 5):.1f}" for m in (1, 2, 3, 4)),
          "px; zeros ξ = (m + ½)/5:", ", ".join(f"{px((m + .5) / 5):.1f}" for m in (0, 1, 2)), "px")
    print("  square 4λ: zeros ξ = m/4:", ", ".join(f"{px(m / 4):.1f}" for m in (1, 2, 3)), "px")
    print("  full disk R = 5λ: first Airy zero ξ = 0.6098/5 = 0.1220:", f"{px(0.6098 / 5):.1f} px")
    # Fig. 1a: double slit d = 4 µm, a = 1 µm, 5 mm to the wall, 10 mm / 256 px.
    print()
    print("Fig. 1a (d = 4 µm, a = 1 µm, D = 5 mm, 39.06 µm per pixel): m-th maximum at ξ = mλ/d")
    for nm in (475, 535, 620):
        lam = nm * 1e-3
        pos = [5e3 * (m * lam / 4) / math.sqrt(1 - (m * lam / 4) ** 2) / 39.0625 for m in (1, 2, 3)]
        print(f"  {nm} nm: " + ", ".join(f"m={m}: {p:.1f} px" for m, p in zip((1, 2, 3), pos)))


if __name__ == "__main__":
    main()
