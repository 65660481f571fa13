"""A Cornell box built from NumPy arrays with the Python API, rendered and saved as a PNG.

    python3 examples/cornell_box.py --spp 64 --size 256 -o out/cornell-python.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import babinet
from babinet.plot import to_srgb8


def quad(corner, u, v):
    """Parallelogram corner, corner+u, corner+u+v, corner+v (normal u × v)."""
    c, u, v = (np.asarray(a, dtype=np.float32) for a in (corner, u, v))
    return np.stack([c, c + u, c + u + v, c + v]), np.array([[0, 1, 2], [0, 2, 3]], np.uint32)


def box(center, size, angle_deg):
    """An axis-aligned box of `size` rotated about y, as 6 outward quads."""
    s = np.asarray(size, np.float32) / 2
    a = np.radians(angle_deg)
    rot = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]], np.float32)
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], np.float32)
    pos = (corners * s) @ rot.T + np.asarray(center, np.float32)
    idx = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                    [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]], np.uint32)
    return pos, idx


def cornell_box(size: int, spp: int) -> babinet.Scene:
    white = babinet.Bsdf.diffuse((0.885809, 0.698859, 0.666422))
    red = babinet.Bsdf.diffuse((0.570068, 0.0430135, 0.0443706))
    green = babinet.Bsdf.diffuse((0.105421, 0.37798, 0.076425))
    s = babinet.Scene()
    s.add_mesh(*quad((-1, -1, 1), (2, 0, 0), (0, 0, -2)), white, id="floor")
    s.add_mesh(*quad((-1, 1, -1), (2, 0, 0), (0, 0, 2)), white, id="ceiling")
    s.add_mesh(*quad((-1, -1, -1), (2, 0, 0), (0, 2, 0)), white, id="back")
    s.add_mesh(*quad((-1, -1, 1), (0, 0, -2), (0, 2, 0)), red, id="left")
    s.add_mesh(*quad((1, -1, -1), (0, 0, 2), (0, 2, 0)), green, id="right")
    s.add_mesh(*box((0.33, -0.7, -0.1), (0.6, 0.6, 0.6), -18), white, id="short")
    s.add_mesh(*box((-0.33, -0.4, -0.45), (0.6, 1.2, 0.6), 20), white, id="tall")
    # The light faces down (winding normal −y), just below the ceiling.
    s.add_area_light(*quad((-0.25, 0.99, -0.25), (0.5, 0, 0), (0, 0, 0.5)),
                     radiance=(18.4, 15.6, 8.0), id="light")
    s.add_camera((0, 0, 3.9), (0, 0, 0), (0, 1, 0), 39.3077, size, size, spp=spp)
    s.set_integrator(max_depth=8)
    return s


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("-o", "--output", type=Path, default=Path("out/cornell-python.png"))
    args = ap.parse_args()

    import matplotlib.pyplot as plt

    result = cornell_box(args.size, args.spp).render(progress=True)
    s = result.stats
    print(f"{s.samples} samples, {s.rays} rays in {s.seconds:.2f} s on {s.threads} threads")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    plt.imsave(args.output, to_srgb8(result.image))
    np.save(args.output.with_suffix(".npy"), result.image)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
