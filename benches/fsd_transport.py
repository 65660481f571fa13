#!/usr/bin/env python3
"""Free-space diffraction in light transport: convergence and cost (issue 4 §6, §7).

Convergence (FSD paper Fig. 5's claim: fringes appear at few spp): renders the Fig. 8 double
slit (scenes/fsd/fig8-double-slit.xml) at a reduced film with BDPT at 1 … 256 spp (seeds
independent of the reference) and a 1024-spp reference, and reports the relative RMSE
‖I_n − I_ref‖₂ / ‖I_ref‖₂ over the pattern (the direct-term strip through the slits is
excluded: it is ray optics; so is the dark rest of the wall) and the spp where it first falls
below 5 %. The reference's own noise bounds what can be seen: at n spp the RMSE tends to
√(1 + n/1024) times the image's own noise.

Cost: render µs per sample (as the CLI reports them: scene loading and the one-off FSD set-up —
lobe tables, edge index — excluded) of the double slit with FSD on and off (`-D fsd=false`), and
of the same box with ≈ 200 k-triangle walls (fig8-double-slit-dense.xml: many triangles, few
diffracting edges: the early exit). FSD off renders 4× the samples so both runs of a pair take
about as long; pairs alternate on the same machine; the ratio is the median of the pairs' own
ratios (robust to the host's drift), with the ratio of the medians beside it.

    python3 benches/fsd_transport.py [--res 64] [--ref-spp 1024] [--threads 2]

Instructions (`--instructions`, needs valgrind): the same ratio counted instead of timed, by
callgrind inside `BidirIntegrator::estimate` (16 spp, one thread), for hosts too noisy to time a
few-per-cent change: the counts are deterministic. They are not times: under valgrind the
AVX-512 paths of the early exit and the field sum run as their four-lane and AVX2 twins, and
memory stalls count nothing — the 200 k-triangle box's FSD-off run executes 10 % more
instructions than the plain box's but takes twice its time, so its counted ratio (≈ 3.6) is far
above its timed one (≈ 2.5).

The double-slit scenes share each light subpath among four consecutive samples of a pixel
(`light_reuse` 4, docs/transport.md §3): every cost is measured with the scenes' setting and
with one light subpath per sample (`-D light_reuse=1`), FSD on and off alike; the convergence
table compares both against a light_reuse 1 reference.

Error of shared light subpaths (`--reuse-error`): the pattern's MSE with light_reuse 4 and 1,
each averaged over `--seeds` seeds (16; ≈ 3 min at res 48), against a light_reuse 1 reference.

Prints a Markdown table; docs/performance.md records a run.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLI = os.path.join(ROOT, "target", "release", "babinet")


def render(scene, spp, seed, res, threads, extra=()):
    with tempfile.TemporaryDirectory() as out:
        cmd = [CLI, "render", os.path.join(ROOT, scene), "-o", out, "--spp", str(spp),
               "--seed", str(seed), "--threads", str(threads), "--formats", "npy",
               "-D", f"res={res}", *extra]
        # The CLI reports the render time without loading and BVH/index builds:
        # "<stem>: N samples in X s on T threads".
        run = subprocess.run(cmd, check=True, capture_output=True, text=True)
        text = run.stderr + run.stdout
        m = re.search(r"(\d+) samples in ([0-9.]+) s", text)
        samples, seconds = int(m.group(1)), float(m.group(2))
        rays = re.search(r"([0-9.]+) M rays/s", text)
        lobes = re.search(r"([0-9.]+) FSD lobes per sample", text)
        render.last = {
            "rays_per_sample": float(rays.group(1)) * 1e6 * seconds / samples if rays else 0.0,
            "lobes_per_sample": float(lobes.group(1)) if lobes else 0.0,
            "us_per_sample": seconds / samples * 1e6,
        }
        npy = [f for f in os.listdir(out) if f.endswith(".npy")][0]
        return np.load(os.path.join(out, npy)), seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--res", type=int, default=64)
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--cost-spp", type=int, default=16)
    ap.add_argument("--cost-rounds", type=int, default=5, help="alternated on/off pairs")
    ap.add_argument("--cost-only", action="store_true", help="skip the convergence study")
    ap.add_argument("--instructions", action="store_true",
                    help="count instructions per sample with callgrind (valgrind) instead")
    ap.add_argument("--reuse-error", action="store_true",
                    help="the pattern's MSE with light_reuse 4 against 1, over --seeds seeds")
    ap.add_argument("--seeds", type=int, default=16)
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-p", "babinet-cli"], cwd=ROOT, check=True)
    if args.instructions:
        return instructions(args)
    if args.reuse_error:
        return reuse_error(args)
    if not args.cost_only:
        convergence(args)
    cost(args)
    return 0


def convergence(args):

    scene = "scenes/fsd/fig8-double-slit.xml"
    # The reference traces one light subpath per sample (light_reuse 1): independent of the
    # scene's shared subpaths (light_reuse 4), which the table compares with it.
    ref, ref_s = render(scene, args.ref_spp, 1_000_003, args.res, args.threads,
                        ["-D", "light_reuse=1"])
    # Exclude the central columns: the direct term (rays through the slits) and the beam's
    # central lobe are ray optics, not the FSD pattern.
    # The pattern: pixels where the reference exceeds 1 % of its largest off-centre value (the
    # dark rest of the wall only holds faint indirect light).
    mask = pattern_mask(ref, args.res)
    r = ref[mask]
    print(f"pattern: {mask.sum()} of {mask.size} pixels")
    print(f"reference: {args.ref_spp} spp at {args.res}x{args.res} in {ref_s:.1f} s")
    print()
    print("| spp | relative RMSE (scene: light_reuse 4) | seconds | relative RMSE (light_reuse 1) "
          "| seconds |")
    print("|---|---|---|---|---|")
    reached = {}
    spp = 1
    while spp <= min(256, args.ref_spp // 4):
        row = []
        for reuse in ("4", "1"):
            img, s = render(scene, spp, 7 + spp, args.res, args.threads,
                            ["-D", f"light_reuse={reuse}"])
            rmse = np.sqrt(np.mean((img[mask] - r) ** 2)) / np.sqrt(np.mean(r ** 2))
            row += [f"{rmse:.4f}", f"{s:.2f}"]
            if reuse not in reached and rmse < 0.05:
                reached[reuse] = spp
        print(f"| {spp} | " + " | ".join(row) + " |")
        spp *= 2
    print()
    for reuse in ("4", "1"):
        print(f"light_reuse {reuse}: spp to reach 5 % relative RMSE: "
              f"{reached.get(reuse, '> 256')}")
    print()


def pattern_mask(ref, res):
    """The bench's pattern: pixels above 1 % of the reference's largest off-centre value, the
    central columns (the direct term through the slits) excluded."""
    cols = np.arange(res)
    off_centre = np.broadcast_to(np.abs(cols - (res - 1) / 2) > res / 32, ref.shape)
    return off_centre & (ref > 0.01 * ref[off_centre].max())


def reuse_error(args):
    """Whether a sample that shares its light subpath is as good a sample: the double slit's
    pattern MSE (relative to the reference's mean square) with light_reuse 4 and 1, each the
    mean over --seeds seeds, against a light_reuse 1 reference. One seed's error scatters
    widely, so single renders cannot compare them."""
    scene = "scenes/fsd/fig8-double-slit.xml"
    ref, _ = render(scene, args.ref_spp, 1_000_003, args.res, args.threads,
                    ["-D", "light_reuse=1"])
    mask = pattern_mask(ref, args.res)
    r = ref[mask]
    print(f"pattern: {mask.sum()} pixels; reference {args.ref_spp} spp (light_reuse 1); "
          f"{args.seeds} seeds per cell, res {args.res}")
    print()
    print("| spp | MSE, light_reuse 1 | MSE, light_reuse 4 | ratio |")
    print("|---|---|---|---|")
    for spp in (8, 32, 128, 256):
        mse = {}
        for reuse in ("1", "4"):
            errors = []
            for seed in range(args.seeds):
                img, _ = render(scene, spp, 100 + seed, args.res, args.threads,
                                ["-D", f"light_reuse={reuse}"])
                errors.append(np.mean((img[mask] - r) ** 2) / np.mean(r ** 2))
            mse[reuse] = float(np.mean(errors))
        print(f"| {spp} | {mse['1']:.4g} | {mse['4']:.4g} | {mse['4'] / mse['1']:.2f} |")
    return 0


def host():
    """The CPU model and whether it has AVX-512F (the early exit's and the field's widest
    lanes): the ratio depends on the host (FSD off gains more from a faster core than FSD on)."""
    try:
        with open("/proc/cpuinfo") as f:
            text = f.read()
    except OSError:
        return "unknown host"
    model = re.search(r"model name\s*:\s*(.*)", text)
    flags = re.search(r"flags\s*:\s*(.*)", text)
    wide = flags is not None and "avx512f" in flags.group(1).split()
    return f"{model.group(1) if model else 'unknown CPU'}, {os.cpu_count()} CPUs, " \
           f"AVX-512F {'yes' if wide else 'no'}"


def instructions_per_sample(scene, res, fsd, extra=()):
    """Instructions callgrind counts inside BidirIntegrator::estimate per sample (16 spp, one
    thread, fixed seed: deterministic)."""
    spp = 16
    with tempfile.TemporaryDirectory() as out:
        log = os.path.join(out, "callgrind.out")
        cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={log}",
               "--toggle-collect=*BidirIntegrator*estimate*", CLI, "render",
               os.path.join(ROOT, scene), "-o", out, "--spp", str(spp), "--seed", "3",
               "--threads", "1", "--formats", "npy", "-D", f"res={res}", "-D", f"fsd={fsd}",
               *extra]
        subprocess.run(cmd, check=True, capture_output=True)
        # callgrind's header line "summary: N" is the total of the collected events.
        with open(log) as f:
            total = next(int(line.split()[1]) for line in f if line.startswith("summary:"))
    return total / (spp * res * res)


def instructions(args):
    res = min(args.res, 32)
    print(f"host: {host()}; callgrind, 16 spp, res {res}, one thread, inside "
          "BidirIntegrator::estimate")
    print()
    print("| scene | light_reuse | FSD on, instructions/sample | FSD off | on / off |")
    print("|---|---|---|---|---|")
    for name in ["scenes/fsd/fig8-double-slit.xml", "scenes/fsd/fig8-double-slit-dense.xml"]:
        for label, extra in LIGHT_REUSE_RUNS:
            on = instructions_per_sample(name, res, "true", extra)
            off = instructions_per_sample(name, res, "false", extra)
            print(f"| {os.path.basename(name)} | {label} | {on / 1e3:.1f} k | {off / 1e3:.1f} k | "
                  f"{on / off:.2f} |")


# The scene's own light_reuse (4: four samples of a pixel share a light subpath), and one light
# subpath per sample.
LIGHT_REUSE_RUNS = [("4 (scene)", []), ("1", ["-D", "light_reuse=1"])]


def cost(args):
    # FSD off runs 4× the samples, so both runs of a pair last about as long (≈ 1 s at res 48)
    # and see the same load; each pair alternates. The ratio is the median over the pairs of
    # each pair's own ratio (two adjacent runs share the host's state, which on a shared VM
    # drifts by ±20 % within minutes: the per-pair ratio cancels that drift, the ratio of the
    # medians does not); the times' medians and minima are printed too.
    print(f"host: {host()}; {args.cost_rounds} alternated pairs, {args.threads} thread(s), "
          f"res {args.res}")
    print()
    print("| scene | light_reuse | FSD on µs/sample (median, min) | FSD off µs/sample (median, min) "
          "| on / off (median of pairs; of medians) | rays/sample on, off | FSD lobes/sample |")
    print("|---|---|---|---|---|---|---|")
    for name in ["scenes/fsd/fig8-double-slit.xml", "scenes/fsd/fig8-double-slit-dense.xml"]:
        for label, extra in LIGHT_REUSE_RUNS:
            times = {"true": [], "false": []}
            info = {}
            for _ in range(args.cost_rounds):
                for fsd, spp in [("true", args.cost_spp), ("false", 4 * args.cost_spp)]:
                    render(name, spp, 1, args.res, args.threads, ["-D", f"fsd={fsd}", *extra])
                    times[fsd].append(render.last["us_per_sample"])
                    info[fsd] = render.last
            on, off = info["true"], info["false"]
            med = {k: float(np.median(v)) for k, v in times.items()}
            pairs = float(np.median(np.array(times["true"]) / np.array(times["false"])))
            print(f"| {os.path.basename(name)} | {label} | {med['true']:.1f}, "
                  f"{min(times['true']):.1f} | {med['false']:.1f}, {min(times['false']):.1f} | "
                  f"{pairs:.2f}; {med['true'] / med['false']:.2f} | "
                  f"{on['rays_per_sample']:.1f}, {off['rays_per_sample']:.1f} | "
                  f"{on['lobes_per_sample']:.3f} |")


if __name__ == "__main__":
    sys.exit(main())
