"""A point light over a plane: the irradiance image on a dB scale and a 1-D cut through it
against the closed form E = I·cosθ/r² (log scale), saved as one PNG.

    python3 examples/irradiance_cut.py -o out/irradiance-cut.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import babinet
from babinet.plot import plot_cut, show_image

INTENSITY = 2.0  # W·sr⁻¹·nm⁻¹
HEIGHT = 0.5  # light above the plane, m
FOV = 60.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=96)
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("-o", "--output", type=Path, default=Path("out/irradiance-cut.png"))
    args = ap.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = args.size
    s = babinet.Scene()
    plane = np.array([[-50, -50, 0], [50, -50, 0], [50, 50, 0], [-50, 50, 0]], np.float32)
    s.add_mesh(plane, np.array([[0, 1, 2], [0, 2, 3]]), babinet.Bsdf.diffuse(0.0))
    s.add_point_light((0, 0, HEIGHT), INTENSITY)
    s.add_camera((0, 0, 1), (0, 0, 0), (0, 1, 0), FOV, n, n, wavelength_nm=550,
                 measure="irradiance", spp=args.spp)
    image = s.render().image

    # Pixel centres of the middle row, on the plane one metre below the camera.
    t = np.tan(np.radians(FOV / 2))
    x = (1 - 2 * (np.arange(n) + 0.5) / n) * t
    y = (1 - 2 * (n // 2 + 0.5) / n) * t
    reference = INTENSITY * HEIGHT / (HEIGHT**2 + x**2 + y**2) ** 1.5
    cut = image[n // 2]
    worst = np.max(np.abs(cut / reference - 1))
    print(f"largest relative deviation from I·cosθ/r² along the cut: {worst:.2e}")

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    show_image(image, "db", ax=a, title="irradiance at 550 nm", label="dB (W m⁻² nm⁻¹)")
    plot_cut(cut, reference, x, ax=b, labels=("babinet", "I cos θ / r²"),
             xlabel="x on the plane (m)", ylabel="E (W m⁻² nm⁻¹)", title="middle row")
    fig.tight_layout()
    args.output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.output, dpi=100)
    print(f"wrote {args.output}")
    if worst > 0.03:
        raise SystemExit(f"deviation {worst:.3f} exceeds 3 %")


if __name__ == "__main__":
    main()
