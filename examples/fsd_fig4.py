#!/usr/bin/env python3
"""FSD Fig. 4 from Python: babinet's diffraction lobe of a double slit (babinet.fsd.lobe) against
the Fraunhofer pattern of the two openings integrated numerically here, as a 1-D cut on a log scale.

Usage: python3 examples/fsd_fig4.py [-o fig4.png]
Exits with status 1 if the two differ by more than 3 % (relative L1) between 5° and 25°.
"""
import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

import babinet
import babinet.plot

LAMBDA = 500e-9
SIGMA = 25 * LAMBDA
SLITS = [(-16 * LAMBDA, -8 * LAMBDA), (8 * LAMBDA, 16 * LAMBDA)]  # openings in x, along y


def screen(path: Path) -> None:
    """Three blocks (normals +z) leaving the two slits open, ±200λ."""
    lines, n = [], 0
    edges = [-200 * LAMBDA, SLITS[0][0], SLITS[0][1], SLITS[1][0], SLITS[1][1], 200 * LAMBDA]
    for x0, x1 in zip(edges[0::2], edges[1::2]):
        for x, y in [(x0, -200 * LAMBDA), (x1, -200 * LAMBDA), (x1, 200 * LAMBDA), (x0, 200 * LAMBDA)]:
            lines.append(f"v {x:e} {y:e} 0")
        lines += [f"f {n + 1} {n + 2} {n + 3}", f"f {n + 1} {n + 3} {n + 4}"]
        n += 4
    path.write_text("\n".join(lines) + "\n")


def reference(xi_x: np.ndarray, xi_y: float, p_obstacle: float) -> np.ndarray:
    """(k/2π)² |∫_openings φ e^{−ikξ·q} d²q|² / P_Ā: outside the central lobe the
    obstacle's field is minus the openings' (Babinet). Gauss–Legendre in x, exact in y."""
    k = 2 * np.pi / LAMBDA
    nodes, weights = np.polynomial.legendre.leggauss(64)
    field = np.zeros_like(xi_x, dtype=complex)
    for a, b in SLITS:
        x = 0.5 * (b - a) * nodes + 0.5 * (a + b)
        w = 0.5 * (b - a) * weights
        field += (w * np.exp(-x**2 / (2 * SIGMA**2)) * np.exp(-1j * k * np.outer(xi_x, x))).sum(axis=1)
    y_factor = SIGMA * np.sqrt(2 * np.pi) * np.exp(-((k * SIGMA * xi_y) ** 2) / 2)
    return (k / (2 * np.pi)) ** 2 * np.abs(field * y_factor) ** 2 / p_obstacle


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("-o", "--output", default="fsd_fig4.png")
    ap.add_argument("--resolution", type=int, default=512)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        mesh = Path(tmp) / "double_slit.obj"
        screen(mesh)
        lobe = babinet.fsd.lobe(mesh, (0, 0, 0), (0, 0, -1), (0, 1, 0), "500nm", extent=0.5, resolution=a.resolution)
    n = a.resolution
    row = n // 2  # the row just above ξ_y = 0, at ξ_y = T/N
    cut = lobe.lobe[row]
    xi = lobe.xi
    ref = reference(xi, xi[row], lobe.p_obstacle)
    angles = np.degrees(np.arcsin(xi))
    window = (np.abs(angles) > 5) & (np.abs(angles) < 25)
    err = np.abs(cut - ref)[window].sum() / ref[window].sum()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4))
    babinet.plot.plot_cut(cut, ref, angles, ax=ax, log=True, labels=("babinet fsd.lobe", "Fraunhofer (numerical)"),
                          xlabel="θ_x (degrees)", ylabel="ŵ/P_Ā per unit ξ-area")
    ax.set_ylim(1e-4, None)
    ax.set_title(f"double slit, λ = 500 nm, σ = 25λ: relative L1 (5°–25°) = {err:.2%}")
    fig.savefig(a.output, dpi=100)
    print(f"wrote {a.output}; relative L1 5°–25°: {err:.4f}")
    return 0 if err < 0.03 else 1


if __name__ == "__main__":
    sys.exit(main())
