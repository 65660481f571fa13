//! Criterion benchmarks of the FSD BSDF (issue 3, deliverable 8; results in docs/performance.md):
//!
//! - `construct/hole_tris/N`: `Aperture::build_with` + `FsdLobe::new` (Alg. 1, tessellation,
//!   P_Ā, sampling mixture) for a screen with a regular n-gon hole made of N = 2n triangles, with
//!   the per-thread scratch warm as in a render (`construct_cold/*`: `Aperture::build`, which
//!   allocates its intermediates afresh, as a one-off probe does);
//! - `construct/slit_tris/N`: the same for one slit whose two half-planes are tessellated into
//!   N triangles in total (the slit's geometry stays fixed, only the triangle count grows);
//! - `eval/hole_edges/n`: `FsdLobe::clamped_intensity` over 64 directions for the n-gon holes
//!   (time per edge = time / (64 · diffracting edges), printed by the bench for each case);
//! - `sample/*`: one `FsdLobe::sample`; `pdf/*`: `FsdLobe::pdf_sines` at the 64 eval directions;
//! - `early_exit/*`: `Scene::fsd_lobe` at a hit in the middle of a tessellated wall (returns
//!   `None`), for 800λ walls of quads of 4λ (≈2 300 triangles in the 3σ ball), 25λ = σ (≈76)
//!   and 2λ (≈9 300; 320 000 triangles in all), and on a face of a closed 800λ box of 8λ quads
//!   1σ from a crease whose two faces both face the light (not a silhouette: `None` too);
//!   `early_exit_unindexed/*`: the same hits without the diffracting-edge index (ball query and
//!   adjacency pre-check: the path before the index). The one-off index build time and size
//!   are printed per case;
//! - `scene_construct/slit`: `Scene::fsd_lobe` near a real slit (ball query + adjacency + build);
//!   `scene_construct/fig8_double_slit`: the same at the real hits of the Fig. 8 double slit.
//!
//! Run: `cargo bench -p babinet --bench fsd` (add `-- --quick` for a fast pass).

use babinet::geometry::TriangleMesh;
use babinet::optics::bsdf::Bsdf;
use babinet::optics::fsd::aperture::ApertureScratch;
use babinet::optics::fsd::{
    tables, Aperture, ApertureParams, CandidateTriangle, FsdLobe, ScreenFrame,
};
use babinet::scene::{DiffractingEdges, FsdEarlyExit, FsdRegionScratch, Scene, SceneBuilder};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::{DVec2, DVec3, Vec3};
use std::hint::black_box;
use std::time::{Duration, Instant};

const LAMBDA: f64 = 1.0;
fn params() -> ApertureParams {
    ApertureParams::new(LAMBDA)
}

/// The hit frame: light along −z onto the z = 0 plane at the origin.
fn frame() -> ScreenFrame {
    ScreenFrame::new(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y)
}

#[path = "common/screens.rs"]
mod screens;
use screens::{polygon_hole, slit, wall_border};

fn lobe_of(tris: &[CandidateTriangle]) -> FsdLobe {
    FsdLobe::new(Aperture::build(frame(), params(), tris).expect("aperture has edges"))
}

/// 64 directions between 2° and 25° off axis, all azimuths (golden-angle spiral).
fn directions() -> Vec<DVec2> {
    (0..64)
        .map(|i| {
            let t = (i as f64 + 0.5) / 64.0;
            let theta = (2.0 + 23.0 * t).to_radians();
            theta.sin() * DVec2::from_angle(2.399_963_229_728_653 * i as f64)
        })
        .collect()
}

/// The construction as a render runs it: one scratch per thread, warm after the first hit.
fn warm_lobe(tris: &[CandidateTriangle], scratch: &mut ApertureScratch) -> FsdLobe {
    FsdLobe::new(
        Aperture::build_with(frame(), params(), tris, scratch).expect("aperture has edges"),
    )
}

fn bench_construct(c: &mut Criterion) {
    let _ = tables::tables(); // built once per process on first use: keep it out of the timings
    let mut g = c.benchmark_group("construct");
    let mut scratch = ApertureScratch::default();
    for n in [4usize, 8, 16, 32, 64, 128, 256] {
        let tris = polygon_hole(n);
        g.throughput(Throughput::Elements(tris.len() as u64));
        g.bench_with_input(BenchmarkId::new("hole_tris", tris.len()), &tris, |b, t| {
            b.iter(|| warm_lobe(black_box(t), &mut scratch))
        });
    }
    for rows in [2usize, 4, 8, 16, 32, 64, 128] {
        let tris = slit(rows);
        g.throughput(Throughput::Elements(tris.len() as u64));
        g.bench_with_input(BenchmarkId::new("slit_tris", tris.len()), &tris, |b, t| {
            b.iter(|| warm_lobe(black_box(t), &mut scratch))
        });
    }
    let tris = wall_border();
    g.throughput(Throughput::Elements(tris.len() as u64));
    g.bench_with_input(BenchmarkId::new("wall_border", 2), &tris, |b, t| {
        b.iter(|| warm_lobe(black_box(t), &mut scratch))
    });
    g.finish();
    // The same from a fresh scratch (every intermediate allocated): a one-off probe.
    let mut g = c.benchmark_group("construct_cold");
    for (name, tris) in [("hole_tris", polygon_hole(32)), ("slit_tris", slit(16))] {
        g.bench_with_input(BenchmarkId::new(name, tris.len()), &tris, |b, t| {
            b.iter(|| lobe_of(black_box(t)))
        });
    }
    g.finish();
}

fn bench_eval(c: &mut Criterion) {
    let dirs = directions();
    let mut g = c.benchmark_group("eval");
    for n in [4usize, 8, 16, 32, 64, 128, 256] {
        let lobe = lobe_of(&polygon_hole(n));
        let edges = lobe.aperture().diffracting_edge_count();
        eprintln!("eval/hole_edges/{n}: {edges} diffracting edges (after tessellation)");
        // Throughput = edge evaluations, so criterion's "elem/s" is edges per second.
        g.throughput(Throughput::Elements((edges * dirs.len()) as u64));
        g.bench_with_input(BenchmarkId::new("hole_edges", n), &lobe, |b, l| {
            b.iter(|| {
                let mut s = 0.0;
                for &xi in &dirs {
                    s += l.clamped_intensity(black_box(xi));
                }
                s
            })
        });
    }
    g.finish();
}

fn bench_sample(c: &mut Criterion) {
    let mut g = c.benchmark_group("sample");
    for (name, tris) in [("slit", slit(2)), ("hole64", polygon_hole(64))] {
        let lobe = lobe_of(&tris);
        let mut i = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| {
                // R₃ low-discrepancy points: every iteration draws a different sample.
                i += 1;
                let f = i as f64;
                let u = [
                    (0.5 + f * 0.819_172_513_396_164_4) % 1.0,
                    (0.5 + f * 0.671_043_606_703_789_2) % 1.0,
                    (0.5 + f * 0.549_700_477_901_970_4) % 1.0,
                ];
                lobe.sample(black_box(u))
            })
        });
    }
    g.finish();
    // `FsdLobe::pdf_sines` (the MIS density of every connection) at the 64 eval directions.
    let dirs = directions();
    let mut g = c.benchmark_group("pdf");
    for (name, tris) in [("slit", slit(2)), ("hole64", polygon_hole(64))] {
        let lobe = lobe_of(&tris);
        g.throughput(Throughput::Elements(dirs.len() as u64));
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut s = 0.0;
                for &xi in &dirs {
                    s += lobe.pdf_sines(black_box(xi));
                }
                s
            })
        });
    }
    g.finish();
}

/// A grid of n×n quads over [−h, h]² in the plane z = 0 (an open, two-sided wall).
fn wall(n: u32, h: f32) -> TriangleMesh {
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            positions.push(Vec3::new(-h + 2.0 * h * u, -h + 2.0 * h * v, 0.0));
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut indices = Vec::new();
    for j in 0..n {
        for i in 0..n {
            indices.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            indices.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriangleMesh {
        positions,
        indices,
        ..Default::default()
    }
}

fn scene_of(meshes: Vec<TriangleMesh>) -> Scene {
    let mut b = SceneBuilder::new();
    for (i, m) in meshes.into_iter().enumerate() {
        b.add_mesh(&format!("m{i}"), m, Bsdf::default(), None);
    }
    Scene::new(b.build()).expect("valid scene")
}

fn hit_frames(n: usize, spacing: f64) -> Vec<ScreenFrame> {
    (0..n)
        .map(|k| {
            let p = DVec3::new(
                -100.0 + spacing * k as f64 + 0.37,
                11.3 - 0.7 * k as f64,
                0.0,
            );
            ScreenFrame::new(p, DVec3::NEG_Z, DVec3::Y)
        })
        .collect()
}

/// A closed box of half-size `s` (outward winding), `n` (even) quads per face edge; vertices on
/// shared face borders are computed identically, so they weld: a closed, one-sided mesh.
fn tessellated_box(n: u32, s: f64) -> TriangleMesh {
    let half = n as i64 / 2;
    let coord = |k: f64| (k * s / half as f64) as f32;
    let faces = [
        (DVec3::X, DVec3::Y, DVec3::Z),
        (DVec3::NEG_X, DVec3::Z, DVec3::Y),
        (DVec3::Y, DVec3::Z, DVec3::X),
        (DVec3::NEG_Y, DVec3::X, DVec3::Z),
        (DVec3::Z, DVec3::X, DVec3::Y),
        (DVec3::NEG_Z, DVec3::Y, DVec3::X),
    ];
    let mut mesh = TriangleMesh::default();
    for (nrm, a, b) in faces {
        let base = mesh.positions.len() as u32;
        for v in 0..=half * 2 {
            for u in 0..=half * 2 {
                let k = nrm * half as f64 + a * (u - half) as f64 + b * (v - half) as f64;
                mesh.positions
                    .push(Vec3::new(coord(k.x), coord(k.y), coord(k.z)));
            }
        }
        let id = |u: u32, v: u32| base + v * (n + 1) + u;
        for v in 0..n {
            for u in 0..n {
                mesh.indices
                    .push([id(u, v), id(u + 1, v), id(u + 1, v + 1)]);
                mesh.indices
                    .push([id(u, v), id(u + 1, v + 1), id(u, v + 1)]);
            }
        }
    }
    mesh
}

/// Hits on the +x face of a box of half-size 400λ, 1σ from its crease with the +y face, light
/// along (−1, −0.7, −0.2): both faces face it, so the crease is no silhouette.
fn crease_frames(n: usize) -> Vec<ScreenFrame> {
    (0..n)
        .map(|k| {
            let p = DVec3::new(400.0, 375.0, -100.0 + 4.0 * k as f64 + 0.37);
            ScreenFrame::new(p, DVec3::new(-1.0, -0.7, -0.2), DVec3::Z)
        })
        .collect()
}

/// Median wall time of `f` over `n` runs (one-off costs: index build).
fn median_time(n: usize, mut f: impl FnMut()) -> Duration {
    let mut t: Vec<Duration> = (0..n)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed()
        })
        .collect();
    t.sort();
    t[n / 2]
}

/// A bench case's scene and hits.
type MeshFn = fn() -> TriangleMesh;
type FramesFn = fn(usize) -> Vec<ScreenFrame>;

fn bench_early_exit(c: &mut Criterion) {
    let p = params();
    // 800λ walls: 4λ quads (the fsd_scene test's wall), σ = 25λ quads, 2λ quads; an 800λ box.
    let cases: [(&str, MeshFn, FramesFn); 4] = [
        ("wall_quad4", || wall(200, 400.0), |n| hit_frames(n, 4.0)),
        ("wall_quad25", || wall(32, 400.0), |n| hit_frames(n, 4.0)),
        ("wall_quad2", || wall(400, 400.0), |n| hit_frames(n, 4.0)),
        ("box_crease", || tessellated_box(100, 400.0), crease_frames),
    ];
    for (name, mesh, frames) in cases {
        let scene = scene_of(vec![mesh()]);
        let hits = frames(50);
        // One-off costs: the adjacency (needed by the full path anyway), then the index.
        let t0 = Instant::now();
        scene.adjacency(0);
        let t_adjacency = t0.elapsed();
        let (adjacency, sides) = (scene.adjacency(0), scene.two_sided_triangles(0));
        let mesh = &scene.shapes[0].mesh;
        let t_index = median_time(5, || {
            black_box(DiffractingEdges::build(&[(mesh, adjacency, sides)]));
        });
        let s = scene.diffracting_edges().stats();
        eprintln!(
            "early_exit/{name}: {} triangles, {} edges; adjacency {t_adjacency:.2?}, edge index \
             build {t_index:.2?} (median of 5), {} bytes = {:.1} B/triangle; {s:?}",
            scene.triangle_count(),
            adjacency.edge_count(),
            s.bytes,
            s.bytes as f64 / scene.triangle_count() as f64,
        );
        for (group, mode) in [
            ("early_exit", FsdEarlyExit::EdgeIndex),
            ("early_exit_unindexed", FsdEarlyExit::Adjacency),
        ] {
            let mut scratch = FsdRegionScratch::new();
            for f in &hits {
                // Warm the scratch buffers and the lazy structures; check the premise.
                assert!(scene
                    .fsd_lobe_with(*f, p, p.search_radius(), &mut scratch, mode)
                    .is_none());
            }
            let mut g = c.benchmark_group(group);
            let mut k = 0usize;
            g.bench_function(name, |b| {
                b.iter(|| {
                    k = (k + 1) % hits.len();
                    scene.fsd_lobe_with(
                        black_box(hits[k]),
                        p,
                        p.search_radius(),
                        &mut scratch,
                        mode,
                    )
                })
            });
            g.finish();
        }
    }
}

fn bench_scene_construct(c: &mut Criterion) {
    let p = params();
    // A 20λ slit (x ∈ [−10, 10]λ) between two walls of 4λ quads; hits 0–5λ from the slit centre.
    let mk = |x0: f32, x1: f32| {
        let mut m = wall(40, 1.0);
        for v in &mut m.positions {
            v.x = x0 + (x1 - x0) * 0.5 * (v.x + 1.0);
            v.y *= 150.0;
        }
        m
    };
    let scene = scene_of(vec![mk(-200.0, -10.0), mk(10.0, 200.0)]);
    let hits: Vec<ScreenFrame> = (0..16)
        .map(|k| {
            let q = DVec3::new(0.3 * k as f64, 1.1 * k as f64 - 8.0, 0.0);
            ScreenFrame::new(q, DVec3::NEG_Z, DVec3::Y)
        })
        .collect();
    let mut scratch = FsdRegionScratch::new();
    let n_tris = {
        let lobe = scene
            .fsd_lobe(hits[0], p, p.search_radius(), &mut scratch)
            .expect("slit");
        lobe.aperture().diffracting_edge_count()
    };
    eprintln!("scene_construct/slit: {n_tris} diffracting edges at the first hit");
    let mut k = 0usize;
    c.bench_function("scene_construct/slit", |b| {
        b.iter(|| {
            k = (k + 1) % hits.len();
            scene.fsd_lobe(black_box(hits[k]), p, p.search_radius(), &mut scratch)
        })
    });
}

/// `Scene::fsd_lobe` at the real hits of the Fig. 8 double slit (scenes/fsd/fig8-double-slit.xml,
/// λ = 550 nm, σ = 25λ): 64 fixed points of the 0.1° spot's footprint (radius 14 µm) on the
/// screen plane, light along +x — the hits examples/fsd_scene_hits profiles (22 triangles in the
/// region, ≈ 35 evaluation edges).
fn bench_scene_fig8(c: &mut Criterion) {
    use babinet::scene::mitsuba;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/fsd/fig8-double-slit.xml"
    );
    let scene = mitsuba::load_scene(path.as_ref(), &[])
        .and_then(Scene::new)
        .expect("Fig. 8 scene");
    let p = ApertureParams::new(550e-9);
    // The screen plane and the spot footprint on it (scenes/fsd/make_scenes.py).
    let (screen_x, footprint) = (0.00275, 14e-6);
    let hits: Vec<ScreenFrame> = (0..64)
        .map(|i| {
            // A golden-angle spiral: uniform over the disc.
            let r = footprint * ((i as f64 + 0.5) / 64.0).sqrt();
            let a = 2.399_963_229_728_653 * i as f64;
            let o = DVec3::new(screen_x, r * a.cos(), r * a.sin());
            ScreenFrame::new(o, DVec3::X, DVec3::Y)
        })
        .collect();
    let mut scratch = FsdRegionScratch::new();
    let edges: usize = hits
        .iter()
        .map(|&f| {
            let lobe = scene.fsd_lobe(f, p, p.search_radius(), &mut scratch);
            lobe.expect("double slit in reach").aperture().edges.len()
        })
        .sum();
    eprintln!(
        "scene_construct/fig8_double_slit: {:.1} evaluation edges per hit",
        edges as f64 / hits.len() as f64
    );
    let mut k = 0usize;
    c.bench_function("scene_construct/fig8_double_slit", |b| {
        b.iter(|| {
            k = (k + 1) % hits.len();
            scene.fsd_lobe(black_box(hits[k]), p, p.search_radius(), &mut scratch)
        })
    });
}

criterion_group!(
    benches,
    bench_construct,
    bench_eval,
    bench_sample,
    bench_early_exit,
    bench_scene_construct,
    bench_scene_fig8
);
criterion_main!(benches);
