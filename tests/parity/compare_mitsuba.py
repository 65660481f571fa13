#!/usr/bin/env python3
"""Mitsuba 3 parity: render each scene of this folder with babinet and with Mitsuba 3
(`scalar_spectral`, the independent reference) from the *same unmodified XML file*, and compare.

Usage: compare_mitsuba.py BABINET_BINARY [SCENE.xml ...]

For each scene both renderers produce linear sRGB. The images are reduced to 8×8-pixel block
means; the test passes when every block brighter than 10 % of the image mean agrees within
BLOCK_TOL (relative) and the image means agree within MEAN_TOL per channel. Sample counts are
chosen so Monte-Carlo noise of a block mean is ≈1 %, well below the tolerances; conventions that
differ (a mirrored camera axis, a wrong rotation sense, a shape extent, colour uplift or
brightness normalisation) produce errors of tens of percent and fail.
"""
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

import mitsuba as mi

mi.set_variant("scalar_spectral")

HERE = Path(__file__).resolve().parent
RES = 32
BLOCK = 8
SPP = 1024
BLOCK_TOL = 0.06
MEAN_TOL = 0.02
BRIGHT_FRACTION = 0.10


def blocks(img):
    h, w, c = img.shape
    return img[: h - h % BLOCK, : w - w % BLOCK].reshape(h // BLOCK, BLOCK, w // BLOCK, BLOCK, c).mean(axis=(1, 3))


def compare(binary, scene):
    defines = {"resx": str(RES), "resy": str(RES), "spp": str(SPP)}
    ref = np.array(mi.render(mi.load_file(str(scene), **defines), seed=1), dtype=np.float64)[..., :3]
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [binary, "render", str(scene), "-o", tmp, "--quiet", "--seed", "1"]
        for k, v in defines.items():
            cmd += ["-D", f"{k}={v}"]
        subprocess.run(cmd, check=True)
        ours = np.load(os.path.join(tmp, scene.stem + ".npy"))
    if ours.ndim == 2:
        ours = np.repeat(ours[..., None], 3, axis=2)
    assert ours.shape == ref.shape, f"{scene.name}: shape {ours.shape} vs Mitsuba {ref.shape}"
    failures = []
    m_ref, m_ours = ref.mean(axis=(0, 1)), ours.mean(axis=(0, 1))
    for ch in range(3):
        if m_ref[ch] > 0 and abs(m_ours[ch] - m_ref[ch]) > MEAN_TOL * m_ref[ch]:
            failures.append(f"channel {ch} mean {m_ours[ch]:.5g} vs Mitsuba {m_ref[ch]:.5g}")
    b_ref, b_ours = blocks(ref), blocks(ours)
    lum_ref = b_ref.mean(axis=2)
    bright = lum_ref > BRIGHT_FRACTION * ref.mean()
    rel = np.abs(b_ours - b_ref).mean(axis=2) / np.maximum(lum_ref, 1e-12)
    worst = float(rel[bright].max()) if bright.any() else 0.0
    if worst > BLOCK_TOL:
        j, i = np.unravel_index(np.argmax(np.where(bright, rel, 0)), rel.shape)
        failures.append(f"block ({j},{i}) differs by {worst:.1%}")
    print(f"{scene.name}: mean babinet {np.round(m_ours, 5)} Mitsuba {np.round(m_ref, 5)}, worst bright block {worst:.2%}")
    return failures


def main():
    binary = sys.argv[1]
    scenes = [Path(s) for s in sys.argv[2:]] or sorted(HERE.glob("*.xml"))
    failed = 0
    for s in scenes:
        f = compare(binary, s)
        if f:
            failed += 1
            print(f"FAIL {s.name}: " + "; ".join(f))
    print(f"{len(scenes) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
