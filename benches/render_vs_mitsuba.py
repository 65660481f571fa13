#!/usr/bin/env python3
"""Path-tracing throughput: babinet vs Mitsuba 3 (scalar_spectral) on the same XML scenes, in one run.

Usage: python3 benches/render_vs_mitsuba.py [--res 128] [--spp 64] [--threads 2] [SCENE.xml ...]

Builds the babinet CLI (release), then for each scene renders it with both renderers at the same
resolution and samples per pixel on the same number of threads, alternating, best of --repeats.
Prints render time (scene loading excluded for Mitsuba, included for babinet: it is milliseconds
here), camera samples per second and the ratio. Note the work per sample differs: Mitsuba's
spectral variants carry 4 wavelengths per path, babinet one (with stratified wavelengths per
pixel); the parity test (tests/parity) checks that both converge to the same image.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenes", nargs="*")
    ap.add_argument("--res", type=int, default=128)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=2)
    a = ap.parse_args()
    scenes = [Path(s) for s in a.scenes] or [ROOT / "tests/parity/cornell.xml", ROOT / "tests/parity/lights.xml"]

    subprocess.run(["cargo", "build", "--release", "-q", "-p", "babinet-cli"], cwd=ROOT, check=True)
    binary = ROOT / "target/release/babinet"

    import drjit as dr
    import mitsuba as mi

    mi.set_variant("scalar_spectral")
    dr.set_thread_count(a.threads)

    defines = {"resx": str(a.res), "resy": str(a.res), "spp": str(a.spp)}
    samples = a.res * a.res * a.spp
    print(f"{a.res}x{a.res} pixels, {a.spp} spp, {a.threads} threads; best of {a.repeats}")
    print(f"{'scene':<16}{'babinet s':>10}{'Mitsuba s':>11}{'babinet Msamples/s':>20}{'Mitsuba Msamples/s':>20}{'ratio':>8}")
    for scene in scenes:
        best_b = best_m = float("inf")
        for _ in range(a.repeats):
            with tempfile.TemporaryDirectory() as tmp:
                cmd = [str(binary), "render", str(scene), "-o", tmp, "--quiet", "--threads", str(a.threads)]
                for k, v in defines.items():
                    cmd += ["-D", f"{k}={v}"]
                t = time.perf_counter()
                subprocess.run(cmd, check=True)
                best_b = min(best_b, time.perf_counter() - t)
            s = mi.load_file(str(scene), **defines)
            t = time.perf_counter()
            mi.render(s)
            best_m = min(best_m, time.perf_counter() - t)
        print(f"{scene.stem:<16}{best_b:>10.2f}{best_m:>11.2f}{samples / best_b / 1e6:>20.3f}{samples / best_m / 1e6:>20.3f}"
              f"{best_m / best_b:>8.2f}")
    print("ratio = Mitsuba time / babinet time (> 1: babinet faster)")


if __name__ == "__main__":
    sys.exit(main())
