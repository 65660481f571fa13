//! Criterion benchmarks of the FSD BSDF (issue 3, deliverable 8; results in docs/performance.md):
//!
//! - `construct/hole_tris/N`: `Aperture::build` + `FsdLobe::new` (Alg. 1, tessellation, P_Ā,
//!   sampling mixture) for a screen with a regular n-gon hole made of N = 2n triangles;
//! - `construct/slit_tris/N`: the same for one slit whose two half-planes are tessellated into
//!   N triangles in total (the slit's geometry stays fixed, only the triangle count grows);
//! - `eval/hole_edges/n`: `FsdLobe::clamped_intensity` over 64 directions for the n-gon holes
//!   (time per edge = time / (64 · diffracting edges), printed by the bench for each case);
//! - `sample/*`: one `FsdLobe::sample`;
//! - `early_exit/*`: `Scene::fsd_lobe` at a hit in the middle of a tessellated wall (returns
//!   `None`), for quads of 4λ (≈2 000 triangles in the 3σ ball) and 25λ = σ (≈60 triangles);
//! - `scene_construct/slit`: `Scene::fsd_lobe` near a real slit (ball query + adjacency + build).
//!
//! Run: `cargo bench -p babinet --bench fsd` (add `-- --quick` for a fast pass).

use babinet::geometry::TriangleMesh;
use babinet::optics::bsdf::Bsdf;
use babinet::optics::fsd::{
    tables, Aperture, ApertureParams, CandidateTriangle, FsdLobe, ScreenFrame,
};
use babinet::scene::{FsdRegionScratch, Scene, SceneBuilder};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::{DVec2, DVec3, Vec3};
use std::f64::consts::PI;
use std::hint::black_box;

const LAMBDA: f64 = 1.0;
/// Outer half-size of every screen: 8σ (beam amplitude e⁻³² there).
const HALF: f64 = 200.0;

fn params() -> ApertureParams {
    ApertureParams::new(LAMBDA)
}

/// The hit frame: light along −z onto the z = 0 plane at the origin.
fn frame() -> ScreenFrame {
    ScreenFrame::new(DVec3::ZERO, DVec3::NEG_Z, DVec3::Y)
}

fn tri(a: DVec2, b: DVec2, c: DVec2) -> CandidateTriangle {
    CandidateTriangle::new([a, b, c].map(|p| DVec3::new(p.x, p.y, 0.0)), true)
}

/// A square screen of half-size `HALF` with a regular n-gon hole of radius 15λ centred 3λ from
/// the hit: one quad (2 triangles) per hole edge, from the hole out to the square. 2n triangles,
/// n hole edges within the beam.
fn polygon_hole(n: usize) -> Vec<CandidateTriangle> {
    let c = DVec2::new(3.0, -2.0);
    let inner: Vec<DVec2> = (0..n)
        .map(|i| c + 15.0 * DVec2::from_angle(2.0 * PI * (i as f64 + 0.5) / n as f64))
        .collect();
    let outer: Vec<DVec2> = inner
        .iter()
        .map(|p| {
            let d = (*p - c).normalize();
            c + d * (HALF / d.x.abs().max(d.y.abs()))
        })
        .collect();
    let mut out = Vec::with_capacity(2 * n);
    for i in 0..n {
        let j = (i + 1) % n;
        out.push(tri(inner[i], outer[i], outer[j]));
        out.push(tri(inner[i], outer[j], inner[j]));
    }
    out
}

/// A slit 10λ wide (x ∈ [−2, 8]λ) through a square screen: each half-plane is a column of
/// `rows` quads along y, so 4·rows triangles; the slit edges are split at the row boundaries.
fn slit(rows: usize) -> Vec<CandidateTriangle> {
    let mut out = Vec::with_capacity(4 * rows);
    for (x0, x1) in [(-HALF, -2.0), (8.0, HALF)] {
        for r in 0..rows {
            let y0 = -HALF + 2.0 * HALF * r as f64 / rows as f64;
            let y1 = -HALF + 2.0 * HALF * (r + 1) as f64 / rows as f64;
            let (a, b, c, d) = (
                DVec2::new(x0, y0),
                DVec2::new(x1, y0),
                DVec2::new(x1, y1),
                DVec2::new(x0, y1),
            );
            out.push(tri(a, b, c));
            out.push(tri(a, c, d));
        }
    }
    out
}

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

fn bench_construct(c: &mut Criterion) {
    let _ = tables::tables(); // built once per process on first use: keep it out of the timings
    let mut g = c.benchmark_group("construct");
    for n in [4usize, 8, 16, 32, 64, 128, 256] {
        let tris = polygon_hole(n);
        g.throughput(Throughput::Elements(tris.len() as u64));
        g.bench_with_input(BenchmarkId::new("hole_tris", tris.len()), &tris, |b, t| {
            b.iter(|| lobe_of(black_box(t)))
        });
    }
    for rows in [2usize, 4, 8, 16, 32, 64, 128] {
        let tris = slit(rows);
        g.throughput(Throughput::Elements(tris.len() as u64));
        g.bench_with_input(BenchmarkId::new("slit_tris", tris.len()), &tris, |b, t| {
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

fn bench_early_exit(c: &mut Criterion) {
    let p = params();
    let mut g = c.benchmark_group("early_exit");
    // 800λ walls: 4λ quads (the fsd_scene test's wall) and σ = 25λ quads.
    for (name, quads) in [("wall_quad4", 200u32), ("wall_quad25", 32u32)] {
        let scene = scene_of(vec![wall(quads, 400.0)]);
        let hits = hit_frames(50, 4.0);
        let mut scratch = FsdRegionScratch::new();
        for f in &hits {
            // Warm the scratch buffers and the lazily built adjacency; check the premise.
            assert!(scene
                .fsd_lobe(*f, p, p.search_radius(), &mut scratch)
                .is_none());
        }
        let mut k = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % hits.len();
                scene.fsd_lobe(black_box(hits[k]), p, p.search_radius(), &mut scratch)
            })
        });
    }
    g.finish();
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

criterion_group!(
    benches,
    bench_construct,
    bench_eval,
    bench_sample,
    bench_early_exit,
    bench_scene_construct
);
criterion_main!(benches);
