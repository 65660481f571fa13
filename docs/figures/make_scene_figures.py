#!/usr/bin/env python3
"""Renders the FSD paper's scenes (scenes/fsd/*.xml) with the babinet CLI and assembles
docs/images/fsd_scenes.png: irradiance on the right wall of each box, shown as its square root
(the paper plots √intensity too), each panel scaled to its own 99.7th percentile.

    python3 docs/figures/make_scene_figures.py [--res 128] [--spp 32] [--out out/fsd-scenes]

The renders (.npy and .png per scene) stay in --out; only the montage goes to docs/images.
"""
import argparse
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENES = [
    "fig8-single-slit", "fig8-double-slit", "fig8-square", "fig8-triangle", "fig8-ring",
    "fig8-star", "fig6-single-slit", "fig6-ring", "fig6-triangle",
    "fig9-nonplanar-double-slit", "fig1a-collimated-rgb",
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--res", type=int, default=128)
    ap.add_argument("--spp", type=int, default=32)
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "fsd-scenes"))
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    subprocess.run(["cargo", "build", "--release", "-p", "babinet-cli"], cwd=ROOT, check=True)
    cli = os.path.join(ROOT, "target", "release", "babinet")
    os.makedirs(args.out, exist_ok=True)
    images = []
    for name in SCENES:
        subprocess.run([cli, "render", os.path.join(ROOT, "scenes", "fsd", name + ".xml"),
                        "-o", args.out, "-D", f"res={args.res}", "--spp", str(args.spp),
                        "--formats", "png,npy", "-q"], check=True)
        images.append(np.load(os.path.join(args.out, name + ".npy")))

    cols = 4
    rows = (len(SCENES) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.4 * rows))
    for ax in axes.ravel():
        ax.axis("off")
    for ax, name, im in zip(axes.ravel(), SCENES, images):
        if im.ndim == 3:  # RGB film (Fig. 1a): per-channel √, common scale
            v = np.sqrt(np.clip(im, 0, None))
            ax.imshow(np.clip(v / np.percentile(v, 99.7), 0, 1))
        else:
            v = np.sqrt(np.clip(im, 0, None))
            ax.imshow(v, cmap="inferno", vmin=0, vmax=np.percentile(v, 99.7))
        ax.set_title(name, fontsize=9)
    fig.suptitle(f"babinet: irradiance on the right wall (√), BDPT with free-space diffraction, "
                 f"{args.res}×{args.res}, {args.spp} spp", fontsize=10)
    fig.tight_layout()
    out = os.path.join(ROOT, "docs", "images", "fsd_scenes.png")
    fig.savefig(out, dpi=80)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
