#!/usr/bin/env python3
"""Makes the FSD figures of docs/fsd.md ("Figures"):

  docs/images/fsd_fig4.png   babinet's lobe vs a brute-force Fraunhofer integral (cf. FSD Fig. 4)
  docs/images/fsd_fig10.png  central-lobe power vs slit width (cf. FSD Fig. 10)

babinet's side is the CLI `babinet fsd-lobe` (built here with `cargo build --release -p
babinet-cli`): lobe.npy = ŵ/P_Ā per unit ξ-area (ξ = direction sines, row = y) and the powers in
the JSON. The reference is independent of babinet's code: tensor Gauss-Legendre quadrature, in
NumPy, of the Fraunhofer obstacle integral (FSD Eq. 21 with the exact Gaussian beam, flat screen)

    ψ̄(ξ) = (k/2π) ∫_Ā exp(−|q|²/2σ²) exp(−ik ξ·q) d²q,

over the obstacle Ā (the screen minus the slits) inside [−5σ, 5σ]², normalised the same way,
|ψ̄|²/P_Ā with P_Ā = ∫_Ā φ² d²q, and multiplied by babinet's beam-scale central-lobe factor
1 − χ_B(ξ) = 1 − exp(−(kσ|ξ|)²/6) (docs/fsd.md §5) so both curves show the same quantity.

Usage: python3 docs/figures/make_fsd_figures.py [--data DIR] [--skip-build]
Meshes (OBJ, metres, λ = 1 µm) and CLI outputs go to DIR (default: a fresh temporary folder).
Prints the measured agreement numbers quoted in docs/fsd.md.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.path.join(ROOT, "target", "release", "babinet")
IMAGES = os.path.join(ROOT, "docs", "images")

LAMBDA_M = 1e-6  # the meshes are in metres; everything below is in wavelengths
K = 2.0 * np.pi
SIGMA = 25.0  # beam amplitude standard deviation (the CLI's default --beam-sigma)
SCREEN_HALF = 8.0 * SIGMA  # meshes extend to 8σ (amplitude e^-32: their border is invisible)
QUAD_HALF = 5.0 * SIGMA  # the quadrature stops at 5σ (amplitude 3.7e-6)
# Central lobe: where 1 − χ_B < 0.99, i.e. kσ|ξ| < sqrt(6 ln 100) (|θ| < 1.92°).
CENTRAL_XI = np.sqrt(6.0 * np.log(100.0)) / (K * SIGMA)

GL_X, GL_W = np.polynomial.legendre.leggauss(8)


def gl_nodes(a, b, panel):
    """8-point Gauss-Legendre nodes and weights on [a, b] in panels of at most `panel`."""
    if b <= a:
        return np.zeros(0), np.zeros(0)
    n = int(np.ceil((b - a) / panel))
    h = (b - a) / n
    c = a + h * (np.arange(n) + 0.5)
    x = (c[:, None] + 0.5 * h * GL_X[None, :]).ravel()
    w = np.broadcast_to(0.5 * h * GL_W, (n, 8)).ravel()
    return x, w.copy()


class Obstacle:
    """A screen in the plane z = 0 whose obstacle is a union of strips x ∈ [x0, x1], all y
    (slits along y), as seen by a beam centred at the origin travelling along +z."""

    def __init__(self, strips):
        self.strips = strips

    def opening(self):
        """The complement inside the quadrature square [−5σ, 5σ] (the slits): by Babinet,
        ψ̄_obstacle − φ̄ = −ψ_opening, with φ̄ the unobstructed beam's far field (FSD Eq. 6)."""
        cuts = sorted((max(a, -QUAD_HALF), min(b, QUAD_HALF)) for a, b in self.strips)
        out, x = [], -QUAD_HALF
        for a, b in cuts:
            if a > x:
                out.append((x, a))
            x = max(x, b)
        if x < QUAD_HALF:
            out.append((x, QUAD_HALF))
        return Obstacle(out)

    def write_obj(self, path):
        """Two triangles per strip, |y| ≤ SCREEN_HALF, coordinates in metres."""
        v, f = [], []
        for x0, x1 in self.strips:
            b = len(v)
            h = SCREEN_HALF
            v += [(x0, -h), (x1, -h), (x1, h), (x0, h)]
            f += [(b, b + 1, b + 2), (b, b + 2, b + 3)]
        with open(path, "w") as out:
            for x, y in v:
                out.write(f"v {x * LAMBDA_M:.9e} {y * LAMBDA_M:.9e} 0\n")
            for a, b, c in f:
                out.write(f"f {a + 1} {b + 1} {c + 1}\n")

    def quadrature(self, panel_x=0.5, panel_y=2.5):
        """Nodes of the 2-D tensor rule over Ā ∩ [−5σ, 5σ]²: x-panels ≤ 0.5λ (phase ≤ π per
        panel up to |ξ_x| = 1), y-panels ≤ 2.5λ (the cuts and integrals below stay at
        |ξ_y| ≤ 0.07). Returns x, wx, y, wy."""
        xs, wxs = [], []
        for x0, x1 in self.strips:
            x, w = gl_nodes(max(x0, -QUAD_HALF), min(x1, QUAD_HALF), panel_x)
            xs.append(x)
            wxs.append(w)
        y, wy = gl_nodes(-QUAD_HALF, QUAD_HALF, panel_y)
        return np.concatenate(xs), np.concatenate(wxs), y, wy

    def reference(self, xi_x, xi_y):
        """ψ̄ on the tensor grid xi_x × xi_y (shape len(xi_y) × len(xi_x), row = y) and P_Ā,
        by brute-force 2-D quadrature: ψ̄ = (k/2π) Σ_ij wx_i wy_j φ(x_i, y_j) e^{−ik(ξx x_i +
        ξy y_j)}, summed as two matrix products (no separability of φ or Ā is assumed)."""
        x, wx, y, wy = self.quadrature()
        phi = np.exp(-(x[:, None] ** 2 + y[None, :] ** 2) / (2 * SIGMA**2))
        a = (wx[:, None] * wy[None, :]) * phi  # Nx × Ny
        p_obstacle = float(np.sum(a * phi))
        ey = np.exp(-1j * K * np.outer(y, xi_y))  # Ny × My
        b = a @ ey  # Nx × My
        out = np.empty((len(xi_y), len(xi_x)), complex)
        for s in range(0, len(xi_x), 512):
            ex = np.exp(-1j * K * np.outer(xi_x[s : s + 512], x))  # mx × Nx
            out[:, s : s + 512] = (ex @ b).T
        return out * (K / (2 * np.pi)), p_obstacle


def chi_b(xi2):
    return np.exp(-((K * SIGMA) ** 2) * xi2 / 6.0)


def run_cli(obstacle, name, data, extent, resolution):
    mesh = os.path.join(data, name + ".obj")
    obstacle.write_obj(mesh)
    prefix = os.path.join(data, name)
    cmd = [
        CLI, "fsd-lobe", mesh,
        "--origin", "0,0,0", "--direction", "0,0,1", "--up", "0,1,0",
        "--wavelength", "1um", "--extent", repr(extent), "--resolution", str(resolution),
        "--out", prefix,
    ]  # fmt: skip
    subprocess.run(cmd, check=True)
    with open(prefix + ".json") as f:
        meta = json.load(f)
    assert meta["fsd"] and meta["direction_map"] == "sine", meta
    x = meta["frame"]["x"]
    assert abs(x[0] - 1.0) < 1e-12, "screen x̂ must be world +x for these cuts"
    return np.load(prefix + ".lobe.npy"), meta


def rel_l1(a, b):
    return float(np.sum(np.abs(a - b)) / np.sum(np.abs(b)))


def fig4(data):
    """1-D cuts at ξ_y = 0 across a single and a double slit."""
    cases = [
        ("single slit: 10λ wide, 5–15λ from the hit", "fig4_single", [(-SCREEN_HALF, 5.0), (15.0, SCREEN_HALF)]),
        ("double slit: 8λ slits, wall ±4λ around the hit", "fig4_double",
         [(-SCREEN_HALF, -12.0), (-4.0, 4.0), (12.0, SCREEN_HALF)]),
    ]  # fmt: skip
    extent, n = 0.5, 1001  # odd N: the middle row is ξ_y = 0 exactly
    xi = -extent + (np.arange(n) + 0.5) * 2 * extent / n
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True,
                             gridspec_kw={"height_ratios": [3, 1]})  # fmt: skip
    stats = []
    for col, (title, name, strips) in enumerate(cases):
        ob = Obstacle(strips)
        t0 = time.time()
        lobe, meta = run_cli(ob, name, data, extent, n)
        t_cli = time.time() - t0
        ours = lobe[n // 2]
        t0 = time.time()
        psi, p_ref = ob.reference(xi, np.array([0.0]))
        psi_open, _ = ob.opening().reference(xi, np.array([0.0]))
        t_ref = time.time() - t0
        # Outside the central lobe |ψ̄_obstacle| = |ψ_opening| (Babinet, φ̄ ≈ 0 there); inside,
        # the obstacle integral also holds the direct beam φ̄, which babinet's edge waves
        # (and the opening's field) do not: both are drawn.
        ref = (1 - chi_b(xi**2)) * np.abs(psi_open[0]) ** 2 / p_ref
        ref_obstacle = (1 - chi_b(xi**2)) * np.abs(psi[0]) ** 2 / p_ref
        far = np.abs(xi) > 2 * CENTRAL_XI
        babinet_gap = float(np.max(np.abs(ref_obstacle[far] / ref[far] - 1)))
        theta = np.degrees(np.arcsin(xi))
        band = (np.abs(theta) >= 4) & (np.abs(theta) <= 25)
        err = rel_l1(ours[band], ref[band])
        outside = np.abs(xi) > CENTRAL_XI
        err_all = rel_l1(ours[outside], ref[outside])
        p_cli = meta["P_obstacle"] / LAMBDA_M**2
        stats.append((name, meta["edge_count"], err, err_all, p_cli, p_ref))
        print(f"[fig4] {name}: obstacle vs opening integral beyond 3.84°: max rel. diff "
              f"{babinet_gap:.1e} (Babinet)")  # fmt: skip
        print(f"[fig4] {name}: {meta['edge_count']} edges; rel. L1 4°–25°: {err:.4f}, "
              f"all |θ| > 1.92°: {err_all:.4f}; P_Ā babinet {p_cli:.2f} λ², quadrature "
              f"{p_ref:.2f} λ² ({p_cli / p_ref - 1:+.2e}); CLI {t_cli:.1f} s, NumPy {t_ref:.1f} s")  # fmt: skip
        ax = axes[0, col]
        ax.axvspan(-np.degrees(np.arcsin(CENTRAL_XI)), np.degrees(np.arcsin(CENTRAL_XI)),
                   color="0.85", label="central lobe (1 − χ_B < 0.99)")  # fmt: skip
        floor = 1e-12
        ax.semilogy(theta, np.maximum(ref_obstacle, floor), ":", color="0.45", lw=1.0,
                    label="same, obstacle integral ψ̄ (holds the direct beam φ̄)")  # fmt: skip
        ax.semilogy(theta, np.maximum(ref, floor), "r--", lw=1.6,
                    label="Fraunhofer over the opening, brute-force quadrature (NumPy)")  # fmt: skip
        ax.semilogy(theta, np.maximum(ours, floor), "b-", lw=0.9, label="babinet fsd-lobe")
        ax.set_title(f"{title}\n{meta['edge_count']} edges; rel. L1 (4°–25°) = {100 * err:.2f} %",
                     fontsize=10)  # fmt: skip
        ax.set_ylim(1e-4, 1e4)
        ax.set_ylabel("(1 − χ_B) |ψ̄|² / P_Ā  per unit ξ-area")
        ax.grid(alpha=0.3, which="both", lw=0.3)
        if col == 0:
            ax.legend(fontsize=7, loc="upper right")
        ax2 = axes[1, col]
        ax2.axvspan(-np.degrees(np.arcsin(CENTRAL_XI)), np.degrees(np.arcsin(CENTRAL_XI)),
                    color="0.85")  # fmt: skip
        rel = (ours - ref) / np.maximum(ref, 1e-300)
        ax2.plot(theta, 100 * rel, "k-", lw=0.6)
        ax2.set_ylim(-10, 10)
        ax2.set_xlabel("θ_x = arcsin ξ_x (degrees), cut at ξ_y = 0")
        ax2.set_ylabel("babinet / ref − 1 (%)")
        ax2.grid(alpha=0.3, lw=0.3)
    axes[1, 0].set_xlim(-30, 30)
    fig.suptitle("FSD Fig. 4 reproduction: λ = 1 µm, beam σ = 25λ, slits along y "
                 "(ratio spikes are fringe zeros)", fontsize=11)  # fmt: skip
    fig.tight_layout()
    out = os.path.join(IMAGES, "fsd_fig4.png")
    fig.savefig(out, dpi=130)
    print(f"wrote {out}")
    return stats


def disc_fraction(xi_x, xi_y, hx, hy, r_lo, r_hi, sub=4):
    """Fraction of each grid cell (centres xi_x × xi_y, row = y) inside r_lo ≤ |ξ| < r_hi, by
    sub × sub supersampling of the mask (the integrands are smooth across a cell)."""
    frac = np.zeros((len(xi_y), len(xi_x)))
    o = (np.arange(sub) + 0.5) / sub - 0.5
    for dx in o:
        for dy in o:
            r2 = (xi_x[None, :] + dx * hx) ** 2 + (xi_y[:, None] + dy * hy) ** 2
            frac += (r2 >= r_lo**2) & (r2 < r_hi**2)
    return frac / sub**2


def fig10(data):
    """Central-lobe power against slit width.

    babinet: P_central = P_Ā − ∫_{|ξ|<1} ŵ d²ξ (the JSON). Numerical reference: the central
    lobe is the disc |ξ| < ξ_c = CENTRAL_XI (1.92°; beyond it the direct beam |φ̄|² is below
    e^{-27.7} of its peak and 1 − χ_B > 0.99), so P_central^num = P_Ā − ∫_{ξ_c<|ξ|<1} (1 − χ_B)
    |ψ̄|² d²ξ with ψ̄ the brute-force obstacle integral. Inside the disc the exact field holds
    the direct beam and no "diffracted" part can be told apart, so babinet's ŵ there (its edge
    waves; integrated from a fine CLI grid) is reported separately: babinet's P_Ā − ∫_{ξ_c<|ξ|<1}
    ŵ is the like-for-like value."""
    # ξ grid of the reference power integral: the slits run along y, so |ψ̄|² is confined to
    # |ξ_y| ≲ 5/(kσ) = 0.03 (Gaussian in ξ_y); the grid covers |ξ_y| ≤ 0.07 (e^{-190} beyond).
    hx, hy = 5e-4, 1e-3
    xi_x = -1 + (np.arange(int(round(2 / hx))) + 0.5) * hx
    xi_y = -0.07 + (np.arange(int(round(0.14 / hy))) + 0.5) * hy
    weight = (1 - chi_b(xi_x[None, :] ** 2 + xi_y[:, None] ** 2)) * disc_fraction(
        xi_x, xi_y, hx, hy, CENTRAL_XI, 1.0) * hx * hy  # fmt: skip
    # babinet's ŵ inside the central-lobe disc, from a CLI grid of step 8·10⁻⁴.
    t_in, n_in = 0.0364, 91
    g = -t_in + (np.arange(n_in) + 0.5) * 2 * t_in / n_in
    h_in = 2 * t_in / n_in
    inner_w = disc_fraction(g, g, h_in, h_in, 0.0, CENTRAL_XI) * h_in * h_in
    series = {
        "single": ([2, 4, 8, 12, 16, 24, 32, 48, 64],
                   lambda w: [(-SCREEN_HALF, -w / 2), (w / 2, SCREEN_HALF)]),
        "double": ([2, 4, 8, 12, 16, 24, 32, 48],
                   lambda w: [(-SCREEN_HALF, -4 - w), (-4, 4), (4 + w, SCREEN_HALF)]),
    }  # fmt: skip
    rows = []
    for kind, (widths, strips) in series.items():
        for w in widths:
            ob = Obstacle(strips(w))
            lobe_in, meta = run_cli(ob, f"fig10_{kind}_{w}", data, t_in, n_in)
            psi, p_ref = ob.reference(xi_x, xi_y)
            psi0_ref, _ = ob.reference(np.zeros(1), np.zeros(1))
            p_out_ref = float(np.sum(weight * np.abs(psi) ** 2))
            p_ob = meta["P_obstacle"] / LAMBDA_M**2
            p_in = float(np.sum(inner_w * lobe_in)) * p_ob  # ∫_{|ξ|<ξ_c} ŵ
            p_diff = meta["P_diffracted"] / LAMBDA_M**2
            r = {
                "kind": kind, "width": w, "edges": meta["edge_count"],
                "P_obstacle_ref": p_ref, "P_obstacle": p_ob,
                "P_central_ref": p_ref - p_out_ref,
                "P_diffracted_outside_ref": p_out_ref,
                "P_central": meta["P_central"] / LAMBDA_M**2,
                "P_diffracted": p_diff,
                "P_diffracted_inside": p_in,
                "P_central_outside": p_ob - (p_diff - p_in),
                "P_eq35": meta["P_central_paper_eq35"] / LAMBDA_M**2,
                "psi0_ref": float(np.real(psi0_ref[0, 0])),
                "psi0": meta["field_at_zero"] / LAMBDA_M,
            }  # fmt: skip
            rows.append(r)
            c = r["P_central_ref"]
            print(f"[fig10] {kind} w={w:2d}λ: P_Ā {p_ob:7.1f} (ref {p_ref:7.1f}) | P_central: "
                  f"num {c:7.1f}, babinet {r['P_central']:7.1f} ({r['P_central'] / c - 1:+.2%}), "
                  f"babinet outside ξ_c {r['P_central_outside']:7.1f} "
                  f"({r['P_central_outside'] / c - 1:+.2%}), Eq.35 {r['P_eq35']:8.1f} "
                  f"({r['P_eq35'] / c:.2f}x) | ∫ŵ inside ξ_c {p_in:6.1f} | ψ̄(0) "
                  f"{r['psi0']:.1f} (ref {r['psi0_ref']:.1f})")  # fmt: skip
    fig, axes = plt.subplots(1, 2, figsize=(11, 6.6))
    for kind, ls, mk in [("double", "-", "o"), ("single", "--", "s")]:
        rr = [r for r in rows if r["kind"] == kind]
        w = [r["width"] for r in rr]
        norm = np.array([r["P_obstacle_ref"] for r in rr])
        col = lambda key: np.array([r[key] for r in rr])  # noqa: E731
        ax = axes[0]
        ax.semilogy(w, col("P_eq35") / norm, "b" + ls, marker=mk, ms=4,
                    label=f"paper Eq. 35 ({kind})")  # fmt: skip
        ax.semilogy(w, col("P_central_ref") / norm, "r" + ls, marker=mk, ms=4,
                    label=f"numerical integration ({kind})")  # fmt: skip
        ax.semilogy(w, col("P_central") / norm, "k" + ls, marker="x", ms=6, lw=0.8,
                    label=f"babinet P_central, JSON ({kind})")  # fmt: skip
        ax.semilogy(w, col("P_central_outside") / norm, "g" + ls, marker="+", ms=7, lw=0.6,
                    label=f"babinet P_Ā − ∫ŵ over |ξ| > ξc ({kind})")  # fmt: skip
        ax.semilogy(w, col("P_diffracted_outside_ref") / norm, color="0.55", ls=ls, lw=0.8,
                    label=f"diffracted beyond ξ_c, numerical ({kind})")  # fmt: skip
        axes[1].plot(w, 100 * (col("P_central") / col("P_central_ref") - 1), "k" + ls, marker=mk,
                     ms=4, label=f"babinet P_central, JSON ({kind})")  # fmt: skip
        axes[1].plot(w, 100 * (col("P_central_outside") / col("P_central_ref") - 1), "g" + ls,
                     marker=mk, ms=4, label=f"babinet P_Ā − ∫ŵ over |ξ| > ξc ({kind})")  # fmt: skip
    axes[0].set_xlabel("slit width (λ)")
    axes[0].set_ylabel("power / P_Ā")
    axes[0].set_title("central-lobe power, σ = 25λ, ξ_c = sin 1.92°", fontsize=10)
    axes[0].legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.14))
    axes[0].grid(alpha=0.3, which="both", lw=0.3)
    axes[1].axhline(0, color="0.6", lw=0.5)
    axes[1].set_xlabel("slit width (λ)")
    axes[1].set_ylabel("babinet / numerical − 1 (%)")
    axes[1].set_title("babinet's error (Eq. 35 is ×2.7–10.4 high: see left)", fontsize=10)
    axes[1].legend(fontsize=7)
    axes[1].grid(alpha=0.3, lw=0.3)
    fig.suptitle("FSD Fig. 10: central-lobe power vs slit width (single slit centred on the "
                 "beam; double slit with an 8λ wall);\nnumerical: P_Ā − ∫ (1 − χ_B)|ψ̄|² d²ξ "
                 "over ξc < |ξ| < 1, brute-force quadrature", fontsize=10)  # fmt: skip
    fig.tight_layout()
    out = os.path.join(IMAGES, "fsd_fig10.png")
    fig.savefig(out, dpi=130)
    print(f"wrote {out}")
    ref = np.array([r["P_central_ref"] for r in rows])
    for key in ["P_central", "P_central_outside", "P_eq35"]:
        e = np.array([r[key] for r in rows]) / ref - 1
        print(f"[fig10] {key} / numerical − 1: min {e.min():+.2%}, max {e.max():+.2%}, "
              f"mean |.| {np.mean(np.abs(e)):.2%}")  # fmt: skip
    with open(os.path.join(data, "fig10.json"), "w") as f:
        json.dump(rows, f, indent=1)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", help="folder for meshes and CLI outputs (default: temporary)")
    ap.add_argument("--skip-build", action="store_true", help="use the existing CLI binary")
    ap.add_argument("--only", choices=["fig4", "fig10"], help="make one figure")
    args = ap.parse_args()
    if not args.skip_build:
        subprocess.run(["cargo", "build", "--release", "-p", "babinet-cli"], cwd=ROOT, check=True)
    data = args.data or tempfile.mkdtemp(prefix="babinet_fsd_figures_")
    os.makedirs(data, exist_ok=True)
    os.makedirs(IMAGES, exist_ok=True)
    print(f"data in {data}")
    if args.only != "fig10":
        fig4(data)
    if args.only != "fig4":
        fig10(data)
    return 0


if __name__ == "__main__":
    sys.exit(main())
