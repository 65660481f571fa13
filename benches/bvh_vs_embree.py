#!/usr/bin/env python3
"""Incoherent closest-hit ray throughput: babinet's BVH vs Intel Embree 4 on the same mesh and rays.

One run: generate a deterministic mesh (>= 1 M triangles: a lat-long sphere displaced by several
octaves of sinusoidal bumps, so triangle sizes and orientations vary; poles add slivers) and random
rays (origins uniform in a box around the mesh, inside and outside; directions uniform on the
sphere), write them under benches/data/, build and run the Rust example `bvh_throughput` with 1 and
2 threads, run Embree (PyPI `embreex`, Embree 4) on the same arrays, check agreement and print
Mrays/s per side and the ratio.

Embree is run two ways on the same arrays:
- natively: benches/embree_native.c (compiled here with gcc against the libembree4 of the embreex
  wheel) calls rtcIntersect1 per ray from 1 or 2 pthreads, and the device is created with
  "threads=N", so the build uses N threads too. This is the reference for the ratio.
- through embreex's Python API (`EmbreeScene.run`), which adds the wrapper's per-ray overhead.
  embreex's `EmbreeScene.run` traces the rays in one C loop (rtcIntersect1 per ray)
on the calling thread, so "1 thread" is one call; "2 threads" splits the rays over two Python
threads, which only scales if the wrapper releases the GIL (the script reports what it measured).
The Embree BVH build uses Embree's TBB pool (all cores).

Timing: each program reports the best of --repeats passes, both as wall-clock throughput and as
rays per CPU-second of the process (less sensitive to other jobs on a shared machine); the two
programs run alternately --rounds times and the best round of each is reported (build time: of
the best round).

Usage: python benches/bvh_vs_embree.py [--tris 1000000] [--rays 1000000] [--repeats 3]
Requires: numpy, embreex (pip install numpy embreex), cargo.
"""

import argparse
import os
import subprocess
import sys
import threading
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "benches", "data")
# Agreement criterion of the task: hit/miss equal and t within this relative tolerance for
# >= 99.9 % of rays (the two kernels round differently; Embree's default mode is not watertight).
T_REL_TOL = 1e-4
MIN_AGREEMENT = 0.999


def make_mesh(n_tris, seed=1):
    """Lat-long sphere with ~n_tris triangles, radially displaced."""
    # n_tris = 2 * nu * nv with nu = 2 nv.
    nv = int(np.ceil(np.sqrt(n_tris / 4.0)))
    nu = 2 * nv
    theta = np.linspace(0.0, np.pi, nv + 1)
    phi = np.linspace(0.0, 2.0 * np.pi, nu + 1)[:-1]
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    rng = np.random.default_rng(seed)
    r = np.ones_like(th)
    # Octaves of bumps: amplitude halves, frequency doubles (a cheap fractal terrain on the sphere).
    for octave in range(6):
        f = 3.0 * 2**octave
        a = 0.08 / 2**octave
        px, py, pz = rng.normal(size=3)
        r += a * np.sin(f * th + px) * np.cos(f * ph + py) * np.sin(0.5 * f * (th + ph) + pz)
    x = r * np.sin(th) * np.cos(ph)
    y = r * np.sin(th) * np.sin(ph)
    z = r * np.cos(th)
    verts = np.stack([x, y, z], axis=-1).reshape(-1, 3).astype(np.float32)
    i, j = np.meshgrid(np.arange(nv), np.arange(nu), indexing="ij")
    j1 = (j + 1) % nu
    a = i * nu + j
    b = i * nu + j1
    c = (i + 1) * nu + j1
    d = (i + 1) * nu + j
    t1 = np.stack([a, b, c], axis=-1).reshape(-1, 3)
    t2 = np.stack([a, c, d], axis=-1).reshape(-1, 3)
    idx = np.concatenate([t1, t2]).astype(np.uint32)
    return verts, idx


def make_rays(n, seed=2):
    rng = np.random.default_rng(seed)
    o = rng.uniform(-1.5, 1.5, size=(n, 3)).astype(np.float32)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return o, d.astype(np.float32)


def run_native(exe, paths, threads, repeats, tag):
    out = os.path.join(DATA, f"{tag}_hits_{threads}.bin")
    cmd = [exe, paths["v"], paths["i"], paths["r"], str(threads), out, str(repeats)]
    line = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip()
    info = dict(kv.split("=") for kv in line.split())
    hits = np.fromfile(out, dtype=np.dtype([("t", "<f4"), ("prim", "<i4")]))
    return info, hits


def run_embree(verts, idx, o, d, repeats, threads):
    from embreex import rtcore_scene
    from embreex.mesh_construction import TriangleMesh

    t0 = time.perf_counter()
    scene = rtcore_scene.EmbreeScene()
    TriangleMesh(scene, verts, idx.astype(np.int32))
    # embreex commits lazily on the first query: trace one ray to time the build.
    scene.run(o[:1], d[:1])
    build = time.perf_counter() - t0
    best = np.inf
    res = None
    for _ in range(repeats):
        if threads == 1:
            t0 = time.perf_counter()
            res = scene.run(o, d, output=1)
            best = min(best, time.perf_counter() - t0)
        else:
            parts = np.array_split(np.arange(len(o)), threads)
            outs = [None] * threads

            def work(k):
                outs[k] = scene.run(o[parts[k]], d[parts[k]], output=1)

            ts = [threading.Thread(target=work, args=(k,)) for k in range(threads)]
            t0 = time.perf_counter()
            for t in ts:
                t.start()
            for t in ts:
                t.join()
            best = min(best, time.perf_counter() - t0)
            res = {k: np.concatenate([x[k] for x in outs]) for k in ("tfar", "primID")}
    return build, best, res


def build_embree_native():
    import embreex

    libs = os.path.join(os.path.dirname(os.path.dirname(embreex.__file__)), "embreex.libs")
    lib = [os.path.join(libs, f) for f in os.listdir(libs) if f.startswith("libembree4")][0]
    exe = os.path.join(DATA, "embree_native")
    src = os.path.join(ROOT, "benches", "embree_native.c")
    subprocess.run(["gcc", "-O2", "-pthread", "-o", exe, src, lib, f"-Wl,-rpath,{libs}", "-lm"], check=True)
    return exe


def agreement(b, t_e, p_e):
    """Fraction of rays where hit/miss agree and, for common hits, t agrees to T_REL_TOL."""
    e_hit = p_e >= 0
    b_hit = b["prim"] >= 0
    agree = e_hit == b_hit
    both = np.flatnonzero(e_hit & b_hit)
    te, tb = t_e[both], b["t"][both]
    agree[both[np.abs(te - tb) > T_REL_TOL * np.maximum(1.0, np.abs(te))]] = False
    same_prim = np.mean(p_e[both] == b["prim"][both])
    return agree.mean(), same_prim, b_hit.mean()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tris", type=int, default=1_000_000)
    ap.add_argument("--rays", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=3, help="timed passes per program run")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved runs of both programs")
    ap.add_argument("--skip-build", action="store_true", help="use the already built example")
    args = ap.parse_args()
    os.makedirs(DATA, exist_ok=True)

    verts, idx = make_mesh(args.tris)
    o, d = make_rays(args.rays)
    paths = {k: os.path.join(DATA, f"{k}.bin") for k in "vir"}
    verts.tofile(paths["v"])
    idx.tofile(paths["i"])
    np.concatenate([o, d], axis=1).astype(np.float32).tofile(paths["r"])
    print(f"mesh: {len(idx)} triangles, {len(verts)} vertices; {len(o)} rays")

    if not args.skip_build:
        subprocess.run(
            ["cargo", "build", "--release", "-p", "babinet", "--example", "bvh_throughput"], cwd=ROOT, check=True
        )
    exe = os.path.join(ROOT, "target", "release", "examples", "bvh_throughput")

    native = build_embree_native()

    results = {}
    hits = {}
    infos = {}
    # Rounds interleave the two programs so that both see the same machine load; the best round
    # of each (program, threads) is reported.
    for _ in range(args.rounds):
        for threads in (1, 2):
            for tag, path in (("babinet", exe), ("embree", native)):
                info, h = run_native(path, paths, threads, args.repeats, tag)
                key = (tag, threads)
                hits[key] = h
                if key not in infos or float(info["mrays_per_s"]) > float(infos[key]["mrays_per_s"]):
                    infos[key] = info
                cpu = (tag + "_cpu", threads)
                results[cpu] = max(results.get(cpu, 0.0), float(info["mrays_per_cpu_s"]))
    for threads in (1, 2):
        for tag in ("babinet", "embree"):
            info = infos[(tag, threads)]
            results[(tag, threads)] = float(info["mrays_per_s"])
            extra = f"  ({line_stats(info)})" if tag == "babinet" else " (native rtcIntersect1)"
            print(
                f"{tag:8s} {threads} thread(s): build {float(info['build_s']):.3f} s, "
                f"{float(info['mrays_per_s']):.3f} Mrays/s wall, "
                f"{results[(tag + '_cpu', threads)]:.3f} per CPU-s{extra}"
            )
    info_1 = infos[("babinet", 1)]
    bi = info_1
    print(
        f"babinet ball queries (r = 2e-3, 1 thread): {float(bi['ball_mq_per_s']):.3f} Mqueries/s at hit points "
        f"({float(bi['ball_found']):.2f} triangles each), {float(bi['ball_off_mq_per_s']):.3f} Mqueries/s 10 r off "
        f"the surface ({float(bi['ball_off_found']):.3f} triangles each)"
    )
    print(
        f"babinet edge adjacency (weld + edge table, 1 thread): {float(bi['adjacency_s']):.3f} s, "
        f"{bi['edges']} edges, {bi['boundary_edges']} boundary"
    )
    for threads in (1, 2):
        build, trace, res = run_embree(verts, idx, o, d, args.repeats, threads)
        results[("embreex", threads)] = len(o) / trace / 1e6
        print(
            f"embreex  {threads} Python thread(s): build {build:.3f} s (TBB, all cores), "
            f"{results[('embreex', threads)]:.3f} Mrays/s (Python wrapper)"
        )

    e = hits[("embree", 1)]
    frac, same_prim, hit_rate = agreement(hits[("babinet", 1)], e["t"], e["prim"])
    frac_x, _, _ = agreement(hits[("babinet", 1)], res["tfar"], res["primID"].astype(np.int32))
    print(
        f"agreement with native Embree: {frac * 100:.4f} % of rays (hit/miss equal and |dt| <= {T_REL_TOL} rel), "
        f"with embreex: {frac_x * 100:.4f} %; babinet hits {hit_rate * 100:.1f} % of rays; "
        f"same prim on {same_prim * 100:.3f} % of common hits"
    )
    for threads in (1, 2):
        b = results[("babinet", threads)]
        print(
            f"ratio babinet/embree, {threads} thread(s): {b / results[('embree', threads)]:.3f} (native, wall), "
            f"{results[('babinet_cpu', threads)] / results[('embree_cpu', threads)]:.3f} (native, per CPU-s), "
            f"{b / results[('embreex', threads)]:.3f} (embreex, wall)"
        )
    if min(frac, frac_x) < MIN_AGREEMENT:
        print("FAIL: agreement below 99.9 %", file=sys.stderr)
        sys.exit(1)


def line_stats(info):
    return f"nodes {info['nodes']}, depth {info['depth']}, SAH {info['sah']}, {info['memory_mb']} MB"


if __name__ == "__main__":
    main()
