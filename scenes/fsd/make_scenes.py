#!/usr/bin/env python3
"""Deterministic generator of the FSD paper's scenes (Figs. 1a, 6, 8, 9) for babinet.

    python3 scenes/fsd/make_scenes.py          # writes scenes/fsd/*.xml and scenes/fsd/meshes/*.ply

numpy only. Everything is in metres; wavelength-scale sizes are written as multiples of
LAMBDA = 550 nm. The outputs are committed; running this again reproduces them byte for byte.
After writing, every mesh is checked (welded vertices, no degenerate triangles, no T-junctions on
boundaries, the expected boundary loops and Euler characteristic) and a summary is printed.
See docs/scenes.md for the physics of each scene.
"""

import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
MESHES = HERE / "meshes"

LAMBDA = 550e-9  # Figs. 6, 8, 9
L = 2e4 * LAMBDA  # box side (11 mm)
H = L / 2
SCREEN_X = L / 4  # 5000 λ in front of the right wall
GAP = 5 * LAMBDA  # screen border to the walls (no coincident edges)
LIGHT_OFFSET = 10 * LAMBDA  # how far the lights sit off the left wall
SPOT_CUTOFF_DEG = 0.1  # footprint ≈ 26 λ ≈ σ at the screen: every light path meets the aperture with a strong beam weight
FIG6_INCIDENCE_DEG = 30.0

# Fig. 1a
L1 = 0.01  # 1 cm box
H1 = L1 / 2
SCREEN1_X = 0.0  # 5 mm in front of the right wall
GAP1 = 2.5e-6
BEAM_RADIUS = 80e-6
LINES_NM = (475, 535, 620)
BEAM_EXITANCE = 1.0e4  # W/m² in each line (equal weights)
BEAM_OFFSET = 5e-6  # off the left wall

# Dense walls of the early-exit benchmark: 4 walls of N_DENSE² quads.
N_DENSE = 158

CORNELL = {
    "white": "0.885809, 0.698859, 0.666422",
    "red": "0.570068, 0.0430135, 0.0443706",
    "green": "0.105421, 0.37798, 0.076425",
}


# ---------------------------------------------------------------------------------------------
# Planar aperture outlines, in the screen's (a, b) coordinates in units of λ: a = world z (the
# film's column direction on the right wall), b = world y (up). Each hole is star-shaped about
# the origin and listed counter-clockwise.


def circle(r, n, phase=0.0):
    t = phase + 2 * np.pi * np.arange(n) / n
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def rect(a0, a1, b0, b1):
    return np.array([[a0, b0], [a1, b0], [a1, b1], [a0, b1]], dtype=float)


def star(points, r_out, r_in):
    t = np.pi / 2 + np.pi * np.arange(2 * points) / points
    r = np.where(np.arange(2 * points) % 2 == 0, r_out, r_in)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


class Aperture:
    """A hole outline (star-shaped about 0) and extra 2-D meshes that fill parts of it (the bar
    between two slits, the central disk of a ring), sharing the outline's vertices exactly."""

    def __init__(self, name, outline, fills=(), holes=None, note=""):
        self.name = name
        self.outline = np.asarray(outline, dtype=float)
        self.fills = list(fills)  # (vertices (k, 2), triangles (m, 3)); may reuse outline points
        self.holes = holes  # expected boundary-loop sizes of the openings
        self.note = note


def single_slit(width, length):
    return Aperture("single-slit", rect(-width / 2, width / 2, -length / 2, length / 2), holes=[4])


def double_slit(width, pitch, length):
    """Outline around both slits (8 vertices, the bar's corners included, so no T-junctions);
    the bar between the slits is a 2-triangle fill on the same vertices."""
    lo, hi = pitch / 2 - width / 2, pitch / 2 + width / 2
    b = length / 2
    outline = np.array(
        [[hi, -b], [hi, b], [lo, b], [-lo, b], [-hi, b], [-hi, -b], [-lo, -b], [lo, -b]],
        dtype=float,
    )
    bar = (np.array([[-lo, -b], [lo, -b], [lo, b], [-lo, b]]), np.array([[0, 1, 2], [0, 2, 3]]))
    return Aperture("double-slit", outline, fills=[bar], holes=[4, 4])


def ring(r_in, r_out, n):
    disk = circle(r_in, n)
    verts = np.vstack([[0.0, 0.0], disk])
    tris = np.array([[0, 1 + k, 1 + (k + 1) % n] for k in range(n)])
    return Aperture("ring", circle(r_out, n), fills=[(verts, tris)], holes=[n, n])


def polygon(name, outline):
    return Aperture(name, outline, holes=[len(outline)])


def fig8_apertures():
    s3 = math.sqrt(3.0)
    side = 6.0
    tri = circle(side / s3, 3, phase=np.pi / 2)  # equilateral, 6λ side, pointing up
    return [
        single_slit(2.0, 40.0),
        double_slit(1.0, 5.0, 40.0),
        ring(3.0, 5.0, 128),
        polygon("triangle", tri),
        polygon("square", rect(-2.0, 2.0, -2.0, 2.0)),
        polygon("star", star(5, 6.0, 2.5)),
    ]


# ---------------------------------------------------------------------------------------------
# Triangulation of a square sheet with a star-shaped hole: every hole vertex h_i is joined to the
# point o_i where the ray from the centre through it meets the border; between two consecutive
# rays the region (h_i, h_{i+1}, o_{i+1}, corners…, o_i) is convex (a wedge of < 180° of the
# convex square, cut by the line h_i h_{i+1}), so a fan from h_i triangulates it.


def sheet_with_hole(outline, half):
    n = len(outline)
    ang = np.arctan2(outline[:, 1], outline[:, 0])
    # Counter-clockwise and star-shaped: angles strictly increase (mod 2π), gaps < π.
    gaps = np.mod(np.roll(ang, -1) - ang, 2 * np.pi)
    assert np.all(gaps > 1e-12) and np.all(gaps < np.pi) and abs(gaps.sum() - 2 * np.pi) < 1e-9, (
        "outline must be counter-clockwise and star-shaped about the centre"
    )

    def on_border(d):
        return d * (half / np.max(np.abs(d)))

    border = [on_border(p) for p in outline]
    corners = [np.array(c) * half for c in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    corner_ang = [math.atan2(c[1], c[0]) for c in corners]

    verts = [p for p in outline] + border
    tris = []
    extra = {}  # corner index → vertex index
    for i in range(n):
        j = (i + 1) % n
        a0, span = ang[i], gaps[i]
        chain = []
        # corners strictly inside the wedge (a corner on a ray is already that ray's o_i)
        inside = []
        for ci, ca in enumerate(corner_ang):
            d = np.mod(ca - a0, 2 * np.pi)
            if 1e-12 < d < span - 1e-12:
                inside.append((d, ci))
        for _, ci in sorted(inside):
            if ci not in extra:
                extra[ci] = len(verts)
                verts.append(corners[ci])
            chain.append(extra[ci])
        # convex polygon h_i → h_j → o_j → corners (descending angle) → o_i, fan from h_i
        poly = [j, n + j] + chain[::-1] + [n + i]
        for k in range(len(poly) - 1):
            tris.append([i, poly[k], poly[k + 1]])
    return np.array(verts), np.array(tris, dtype=np.int64)


def screen_mesh(ap, half, x, scale):
    """World-space screen at x = `x`: the sheet [−half, half]² with `ap` cut in (ap in units of
    `scale`), plus the fills. Triangles face −x (toward the light); the BSDF is two-sided."""
    v2, t = sheet_with_hole(ap.outline * scale, half)
    verts2 = [v2]
    tris = [t]
    offset = len(v2)
    for fv, ft in ap.fills:
        fv = np.asarray(fv, dtype=float) * scale
        # reuse the outline's vertices where a fill vertex coincides with one (exact welding)
        index = []
        new = []
        for p in fv:
            hit = np.where(np.all(ap.outline * scale == p, axis=1))[0]
            if len(hit):
                index.append(int(hit[0]))
            else:
                index.append(offset + len(new))
                new.append(p)
        index = np.array(index)
        verts2.append(np.array(new).reshape(-1, 2))
        tris.append(index[np.asarray(ft)])
        offset += len(new)
    v2 = np.vstack(verts2)
    t = np.vstack(tris)
    world = np.stack([np.full(len(v2), x), v2[:, 1], v2[:, 0]], axis=1)
    return orient(world, t, np.array([-1.0, 0.0, 0.0]))


def orient(v, t, n):
    """Winds every triangle so that its normal has a positive component along n."""
    t = t.copy()
    e = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    flip = e @ n < 0
    t[flip] = t[flip][:, [0, 2, 1]]
    return v, t


# ---------------------------------------------------------------------------------------------
# Fig. 9: the non-planar double slit of crates/babinet/tests/fsd_nonplanar.rs, in that test's
# profile coordinates (x_t, z_t) in λ, light along +z_t, extruded along y_t. World: z_t → +x
# (from the screen plane), y_t → +y, x_t → −z (a proper rotation, 90° about y).


def fig9_profile():
    width = 8.0
    t60 = math.tan(math.radians(60.0))
    w_end = np.array([8.0 - 45.0 / t60, 45.0])
    slant = np.array([-math.cos(math.radians(30.0)), math.sin(math.radians(30.0))])
    left_slit_end = w_end + slant * width
    # The slanted left screen runs to x_t = −400 λ (beyond the beam's reach from the slits), then
    # folds into a plane parallel to the right screen, out to the box walls.
    s_fold = (400.0 + w_end[0]) / -slant[0]
    fold = w_end + slant * s_fold
    return {
        "w_end": w_end,
        "left_slit_end": left_slit_end,
        "fold": fold,
        # polylines (x_t, z_t); the extent to the walls is filled in by the caller
        "right": [np.array([16.0, 0.0])],
        "middle": [np.array([8.0, 0.0]), w_end],
        "left": [left_slit_end, fold],
    }


def extrude(polyline, y_half, rows=1):
    """Quad strip over y ∈ [−y_half, y_half] along a polyline (world points)."""
    p = np.asarray(polyline)
    ys = np.linspace(-y_half, y_half, rows + 1)
    verts = np.array([[q[0], y, q[2]] for y in ys for q in p])
    m = len(p)
    tris = []
    for r in range(rows):
        for k in range(m - 1):
            a, b = r * m + k, r * m + k + 1
            c, d = a + m, b + m
            tris += [[a, b, d], [a, d, c]]
    return verts, np.array(tris)


def fig9_screen():
    prof = fig9_profile()
    edge = (H - GAP) / LAMBDA  # |x_t| of the box walls (minus the gap)

    def world(q):
        xt, zt = q
        return np.array([SCREEN_X + zt * LAMBDA, 0.0, -xt * LAMBDA])

    pieces = [
        prof["right"] + [np.array([edge, 0.0])],
        prof["middle"],
        prof["left"] + [np.array([-edge, prof["fold"][1]])],
    ]
    verts, tris = [], []
    for pl in pieces:
        v, t = extrude([world(q) for q in pl], H - GAP)
        tris.append(t + sum(len(x) for x in verts))
        verts.append(v)
    v, t = np.vstack(verts), np.vstack(tris)
    # Light along +x: wind every sheet to face it (the slanted wall is tilted but still lit).
    return orient(v, t, np.array([-1.0, 0.0, 0.0])), prof


# ---------------------------------------------------------------------------------------------
# Dense walls for the early-exit benchmark.


def grid_wall(origin, du, dv, n):
    """n × n quads over origin + [0,1]² (du, dv); quad faces (fan-triangulated on load)."""
    s = np.linspace(0.0, 1.0, n + 1)
    verts = np.array([origin + a * du + b * dv for b in s for a in s])
    quads = []
    for j in range(n):
        for i in range(n):
            k = j * (n + 1) + i
            quads.append([k, k + 1, k + n + 2, k + n + 1])
    return verts, np.array(quads)


# ---------------------------------------------------------------------------------------------
# PLY output (binary little endian, float32 positions).


def write_ply(path, verts, faces, comment):
    verts = np.ascontiguousarray(verts, dtype="<f4")
    faces = np.asarray(faces)
    k = faces.shape[1]
    index_type, dtype = ("ushort", "<u2") if len(verts) < 65536 else ("uint", "<u4")
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"comment {comment}\n"
        f"element vertex {len(verts)}\n"
        "property float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\n"
        f"property list uchar {index_type} vertex_indices\n"
        "end_header\n"
    )
    rec = np.zeros(len(faces), dtype=[("n", "u1"), ("i", dtype, (k,))])
    rec["n"] = k
    rec["i"] = faces
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(verts.tobytes())
        f.write(rec.tobytes())
    return path


def read_ply(path):
    data = Path(path).read_bytes()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").split("\n")
    nv = int(next(l for l in header if l.startswith("element vertex")).split()[2])
    nf = int(next(l for l in header if l.startswith("element face")).split()[2])
    it = next(l for l in header if l.startswith("property list")).split()[3]
    dtype = {"ushort": "<u2", "uint": "<u4"}[it]
    verts = np.frombuffer(data, dtype="<f4", count=3 * nv, offset=end).reshape(nv, 3)
    off = end + 12 * nv
    k = data[off]
    rec = np.frombuffer(data, dtype=[("n", "u1"), ("i", dtype, (k,))], count=nf, offset=off)
    assert np.all(rec["n"] == k) and off + rec.nbytes == len(data)
    faces = rec["i"].astype(np.int64)
    tris = np.vstack([faces[:, [0, i, i + 1]] for i in range(1, k - 1)])
    return verts.astype(np.float64), tris


# ---------------------------------------------------------------------------------------------
# Mesh checks.


def check_mesh(path, expect_holes=None, planar_x=None):
    """Welded, no degenerate triangles, no non-manifold edges, no T-junctions on boundary edges;
    returns the boundary loops' vertex counts (largest first) and the Euler characteristic."""
    v, t = read_ply(path)
    uniq = np.unique(v, axis=0)
    assert len(uniq) == len(v), f"{path.name}: {len(v) - len(uniq)} duplicate vertices (unwelded)"
    e = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    area2 = np.linalg.norm(e, axis=1)
    edge_len = np.max(
        [np.linalg.norm(v[t[:, a]] - v[t[:, b]], axis=1) for a, b in ((0, 1), (1, 2), (2, 0))],
        axis=0,
    )
    # height over the longest edge, relative to the wavelength: no sliver below 1e-3 λ
    height = area2 / edge_len
    assert np.all(height > 1e-3 * LAMBDA * 0.5), f"{path.name}: degenerate triangle"
    if planar_x is not None:
        assert np.allclose(v[:, 0], planar_x, atol=1e-12), f"{path.name}: not planar"
    edges = {}
    for tri in t:
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            key = (min(a, b), max(a, b))
            edges[key] = edges.get(key, 0) + 1
    assert max(edges.values()) <= 2, f"{path.name}: non-manifold edge"
    boundary = [k for k, c in edges.items() if c == 1]
    # T-junctions: no vertex strictly inside a boundary edge
    for a, b in boundary:
        pa, pb = v[a], v[b]
        d = pb - pa
        ll = d @ d
        s = (v - pa) @ d / ll
        mask = (s > 1e-9) & (s < 1 - 1e-9)
        if np.any(mask):
            off = np.linalg.norm(v[mask] - (pa + np.outer(s[mask], d)), axis=1)
            assert np.all(off > 1e-6 * LAMBDA), f"{path.name}: T-junction on edge {a}-{b}"
    # boundary loops
    nbr = {}
    for a, b in boundary:
        nbr.setdefault(a, []).append(b)
        nbr.setdefault(b, []).append(a)
    assert all(len(x) == 2 for x in nbr.values()), f"{path.name}: pinched boundary"
    seen, loops = set(), []
    for start in nbr:
        if start in seen:
            continue
        loop, prev, cur = 0, None, start
        while True:
            seen.add(cur)
            loop += 1
            nxt = nbr[cur][0] if nbr[cur][0] != prev else nbr[cur][1]
            prev, cur = cur, nxt
            if cur == start:
                break
        loops.append(loop)
    loops.sort(reverse=True)
    euler = len(v) - len(edges) + len(t)
    if expect_holes is not None:
        got = sorted(loops[1:], reverse=True)
        assert got == sorted(expect_holes, reverse=True), f"{path.name}: hole loops {got}"
    return {
        "vertices": len(v),
        "triangles": len(t),
        "boundary_loops": loops,
        "euler": euler,
        "bytes": path.stat().st_size,
    }


# ---------------------------------------------------------------------------------------------
# XML.


def f(x):
    return f"{x:.9g}"


def bsdfs(extra=""):
    out = []
    for name, rgb in CORNELL.items():
        out.append(
            f'    <bsdf type="twosided" id="{name}">\n'
            f'        <bsdf type="diffuse"><rgb name="reflectance" value="{rgb}"/></bsdf>\n'
            "    </bsdf>"
        )
    out.append(extra)
    return "\n".join(x for x in out if x)


def rect_shape(shape_id, bsdf, ops, half):
    body = "".join(f"\n            {o}" for o in ops)
    return (
        f'    <shape type="rectangle" id="{shape_id}">\n'
        f'        <transform name="to_world">\n'
        f'            <scale value="{f(half)}"/>{body}\n'
        "        </transform>\n"
        f'        <ref id="{bsdf}"/>\n'
        "    </shape>"
    )


def walls(half, dense=None):
    """Cornell walls of the centred box [−half, half]³, open at +z (like the Cornell box, so a
    camera can look in). Normals point into the box; `dense` maps wall ids to PLY files."""
    specs = [
        ("left-wall", "red", [f'<rotate y="1" angle="90"/>', f'<translate x="{f(-half)}"/>']),
        ("right-wall", "green", [f'<rotate y="1" angle="-90"/>', f'<translate x="{f(half)}"/>']),
        ("floor", "white", [f'<rotate x="1" angle="-90"/>', f'<translate y="{f(-half)}"/>']),
        ("ceiling", "white", [f'<rotate x="1" angle="90"/>', f'<translate y="{f(half)}"/>']),
        ("back-wall", "white", [f'<translate z="{f(-half)}"/>']),
    ]
    out = []
    for sid, bsdf, ops in specs:
        if dense and sid in dense:
            out.append(ply_shape(sid, dense[sid], bsdf))
        else:
            out.append(rect_shape(sid, bsdf, ops, half))
    return "\n".join(out)


def ply_shape(sid, filename, bsdf):
    return (
        f'    <shape type="ply" id="{sid}">\n'
        f'        <string name="filename" value="meshes/{filename}"/>\n'
        f'        <ref id="{bsdf}"/>\n'
        "    </shape>"
    )


# Consecutive samples of a pixel sharing one light subpath (bdpt `light_reuse`), set in the
# double-slit boxes only: there nearly every light subpath builds the slits' FSD lobe and the
# pattern's noise comes from the sensor point in the pixel, so 4 sensor points per lobe kept the
# pattern's error (×0.93–1.08 in MSE at 8–128 spp) for 0.59× the instructions. On the ring and
# the 30° single slit the MSE grew ×1.5 and ×1.9, no gain: they keep 1 (docs/transport.md §3,
# docs/performance.md "Seventeenth pass").
LIGHT_REUSE = 4


def header(comment, film_wavelength=True, spp=64, light_reuse=None):
    film_wl = (
        '\n            <string name="wavelength" value="550nm"/>' if film_wavelength else ""
    )
    reuse_default = (
        "\n    <!-- light_reuse: consecutive samples of a pixel sharing one light subpath (and its\n"
        "         FSD lobe at the slits); 1 = one each. docs/transport.md §3. -->\n"
        f'    <default name="light_reuse" value="{light_reuse}"/>'
        if light_reuse
        else ""
    )
    reuse_param = (
        '\n        <integer name="light_reuse" value="$light_reuse"/>' if light_reuse else ""
    )
    return f"""<?xml version="1.0" encoding="utf-8"?>
<!-- {comment}
     Generated by scenes/fsd/make_scenes.py (do not edit by hand); see docs/scenes.md. -->
<scene version="3.0.0">
    <default name="fsd" value="true"/>
    <default name="spp" value="{spp}"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="6"/>{reuse_default}

    <integrator type="bdpt">
        <integer name="max_depth" value="$max_depth"/>
        <boolean name="fsd" value="$fsd"/>{reuse_param}
    </integrator>

    <!-- Irradiance on the right wall: column = wall local x (world +z), row = local y, top = +y. -->
    <sensor type="irradiancemeter">
        <string name="shape" value="right-wall"/>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>{film_wl}
        </film>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
    </sensor>
"""


def spot(origin, target):
    return f"""    <!-- Spot {f(SPOT_CUTOFF_DEG)}° cone, hard-edged (beam_width = cutoff): the aperture is lit
         uniformly. The paper's cone is much wider and converges slowly (FSD §6). -->
    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="{f(origin[0])}, {f(origin[1])}, {f(origin[2])}" target="{f(target[0])}, {f(target[1])}, {f(target[2])}" up="0, 1, 0"/>
        </transform>
        <float name="cutoff_angle" value="{f(SPOT_CUTOFF_DEG)}"/>
        <float name="beam_width" value="{f(SPOT_CUTOFF_DEG)}"/>
        <spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum>
    </emitter>
"""


SCREEN_BSDF = (
    '    <bsdf type="twosided" id="screen-bsdf">\n'
    '        <bsdf type="diffuse"><float name="reflectance" value="0.1"/></bsdf>\n'
    "    </bsdf>"
)


def box_scene(comment, screen_ply, light_origin, light_target, dense=None, light_reuse=None):
    return (
        header(comment, light_reuse=light_reuse)
        + "\n"
        + spot(light_origin, light_target)
        + "\n"
        + bsdfs(SCREEN_BSDF)
        + "\n\n"
        + walls(H, dense)
        + "\n\n    <!-- The screen: a thin open sheet, two-sided, albedo 0.1, aperture at its centre. -->\n"
        + ply_shape("screen", screen_ply, "screen-bsdf")
        + "\n</scene>\n"
    )


def fig1a_scene(screen_ply):
    light_x = -H1 + BEAM_OFFSET
    lines = ", ".join(f"{nm}nm:{f(BEAM_EXITANCE)}" for nm in LINES_NM)
    return (
        header(
            "FSD Fig. 1a: 1 cm³ Cornell box, collimated beam of three Dirac lines (475/535/620 nm)\n"
            "     through a double slit in an aluminium screen (no participating medium).",
            film_wavelength=False,
        )
        + f"""
    <!-- The beam: a disk of radius {f(BEAM_RADIUS * 1e6)} µm just off the left wall, emitting along +x
         (directionalarea: the radiance is the exitance, W/m² per line). -->
    <shape type="disk" id="beam">
        <integer name="segments" value="256"/>
        <transform name="to_world">
            <scale value="{f(BEAM_RADIUS)}"/>
            <rotate y="1" angle="90"/>
            <translate x="{f(light_x)}"/>
        </transform>
        <bsdf type="diffuse"><float name="reflectance" value="0"/></bsdf>
        <emitter type="directionalarea">
            <spectrum name="radiance" type="lines" value="{lines}"/>
        </emitter>
    </shape>

"""
        + bsdfs(
            '    <bsdf type="twosided" id="screen-bsdf">\n'
            '        <bsdf type="conductor"><string name="material" value="Al"/></bsdf>\n'
            "    </bsdf>"
        )
        + "\n\n"
        + walls(H1)
        + "\n\n    <!-- Aluminium screen at x = 0 with a double slit (1 µm slits, 4 µm apart, 40 µm long). -->\n"
        + ply_shape("screen", screen_ply, "screen-bsdf")
        + "\n</scene>\n"
    )


# ---------------------------------------------------------------------------------------------


def main():
    MESHES.mkdir(parents=True, exist_ok=True)
    report = []
    light = np.array([-H + LIGHT_OFFSET, 0.0, 0.0])
    centre = np.array([SCREEN_X, 0.0, 0.0])
    written = []

    def screen(ap, half=H - GAP, x=SCREEN_X, scale=LAMBDA, prefix="screen"):
        v, t = screen_mesh(ap, half, x, scale)
        name = f"{prefix}-{ap.name}.ply"
        write_ply(MESHES / name, v, t, f"babinet FSD screen with a {ap.name} aperture, metres")
        report.append((name, check_mesh(MESHES / name, ap.holes, planar_x=x)))
        return name

    # Fig. 8 (and the early-exit benchmark) ------------------------------------------------
    aps = {ap.name: ap for ap in fig8_apertures()}
    for name, ap in aps.items():
        ply = screen(ap)
        xml = HERE / f"fig8-{name}.xml"
        xml.write_text(
            box_scene(
                f"FSD Fig. 8: Cornell box of side 2e4 λ (λ = 550 nm), spot light at the centre of\n"
                f"     the left wall, screen 5000 λ before the right wall with a {name} aperture.",
                ply,
                light,
                centre,
                light_reuse=LIGHT_REUSE if name == "double-slit" else None,
            )
        )
        written.append(xml)

    # Fig. 6: the light moved so that the beam meets the screen at 30° ---------------------
    dx = SCREEN_X - light[0]
    # moved down the left wall (the incidence plane is vertical), so that the pattern lies in the
    # upper half of the right wall as in the paper's Fig. 6
    light6 = np.array([light[0], -dx * math.tan(math.radians(FIG6_INCIDENCE_DEG)), 0.0])
    for name in ("single-slit", "ring", "triangle"):
        xml = HERE / f"fig6-{name}.xml"
        xml.write_text(
            box_scene(
                f"FSD Fig. 6: the Fig. 8 box, the spot moved down the left wall so that the beam\n"
                f"     meets the screen at 30° to its normal (vertical plane); {name} aperture.",
                f"screen-{name}.ply",
                light6,
                centre,
            )
        )
        written.append(xml)

    # Fig. 9: non-planar double slit -------------------------------------------------------
    (v, t), _ = fig9_screen()
    name = "screen-nonplanar-double-slit.ply"
    write_ply(MESHES / name, v, t, "babinet FSD Fig. 9 non-planar double slit, metres")
    report.append((name, check_mesh(MESHES / name)))
    xml = HERE / "fig9-nonplanar-double-slit.xml"
    xml.write_text(
        box_scene(
            "FSD Fig. 9: the Fig. 8 box with the non-planar double slit of\n"
            "     crates/babinet/tests/fsd_nonplanar.rs (left slit slanted by −30° and moved 45 λ\n"
            "     along the beam, middle wall at 60°), extruded over the box height.",
            name,
            light,
            centre,
        )
    )
    written.append(xml)

    # Early-exit benchmark: dense walls + the double slit ----------------------------------
    n = N_DENSE
    dense_specs = {
        # origin, du, dv chosen so that du × dv points into the box
        "left-wall": (np.array([-H, -H, -H]), np.array([0, 2 * H, 0]), np.array([0, 0, 2 * H])),
        "floor": (np.array([-H, -H, -H]), np.array([0, 0, 2 * H]), np.array([2 * H, 0, 0])),
        "ceiling": (np.array([-H, H, -H]), np.array([2 * H, 0, 0]), np.array([0, 0, 2 * H])),
        "back-wall": (np.array([-H, -H, -H]), np.array([2 * H, 0, 0]), np.array([0, 2 * H, 0])),
    }
    dense = {}
    for sid, (o, du, dv) in dense_specs.items():
        v, q = grid_wall(o, du, dv, n)
        fname = f"dense-{sid}.ply"
        write_ply(MESHES / fname, v, q, f"babinet {n}x{n}-quad {sid} of the 11 mm box, metres")
        report.append((fname, check_mesh(MESHES / fname)))
        dense[sid] = fname
    xml = HERE / "fig8-double-slit-dense.xml"
    xml.write_text(
        box_scene(
            f"Early-exit benchmark: the Fig. 8 double-slit box with the left wall, floor, ceiling\n"
            f"     and back wall tessellated into {n}x{n} quads each ({8 * n * n} triangles), few\n"
            f"     diffracting edges (the slits).",
            "screen-double-slit.ply",
            light,
            centre,
            dense,
            light_reuse=LIGHT_REUSE,
        )
    )
    written.append(xml)

    # Fig. 1a -----------------------------------------------------------------------------
    ap1 = double_slit(1.0, 4.0, 40.0)  # in µm
    ply1 = screen(ap1, half=H1 - GAP1, x=SCREEN1_X, scale=1e-6, prefix="fig1a-screen")
    xml = HERE / "fig1a-collimated-rgb.xml"
    xml.write_text(fig1a_scene(ply1))
    written.append(xml)

    print(f"{'mesh':42s} {'verts':>7s} {'tris':>7s} {'euler':>5s} {'bytes':>8s}  boundary loops")
    for name, r in report:
        loops = r["boundary_loops"]
        shown = loops if len(loops) <= 6 else f"{loops[:3]}… ({len(loops)} loops)"
        print(
            f"{name:42s} {r['vertices']:7d} {r['triangles']:7d} {r['euler']:5d} {r['bytes']:8d}  {shown}"
        )
    for x in written:
        print("wrote", x.relative_to(HERE.parent.parent))
    return 0


if __name__ == "__main__":
    sys.exit(main())
