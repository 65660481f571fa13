//! FSD on real scene geometry: ball query + edge adjacency + Alg. 1. The middle of a tessellated
//! wall has no edge (the search region's cut is recognised, unlike Alg. 1 as printed), the early
//! exit allocates nothing, and a hit near a slit builds the same lobe as the aperture code fed
//! with every triangle of the screen.

use babinet::geometry::TriangleMesh;
use babinet::optics::bsdf::Bsdf;
use babinet::optics::fsd::{Aperture, ApertureParams, CandidateTriangle, FsdLobe, ScreenFrame};
use babinet::scene::{FsdEarlyExit, FsdRegionScratch, Scene, SceneBuilder};
use glam::{DVec2, DVec3, Vec3};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts heap allocations made by the current thread.
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations() -> u64 {
    ALLOCATIONS.with(|a| a.get())
}

/// A grid of n×n quads over [x0, x1] × [y0, y1] in the plane z = 0, normal +z.
fn grid(n: u32, (x0, x1): (f32, f32), (y0, y1): (f32, f32)) -> TriangleMesh {
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            positions.push(Vec3::new(x0 + (x1 - x0) * u, y0 + (y1 - y0) * v, 0.0));
        }
    }
    let mut indices = Vec::new();
    let id = |i: u32, j: u32| j * (n + 1) + i;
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
    Scene::new(b.build()).unwrap()
}

/// Light arriving along −z onto the z = 0 plane, at (x, y).
fn frame_at(x: f64, y: f64) -> ScreenFrame {
    ScreenFrame::new(DVec3::new(x, y, 0.0), DVec3::NEG_Z, DVec3::Y)
}

const LAMBDA: f64 = 1.0;

#[test]
fn middle_of_a_tessellated_wall_has_no_edge() {
    // 4λ quads over ±400λ (±16σ): the ball of 3σ cuts through hundreds of triangles.
    let scene = scene_of(vec![grid(200, (-400.0, 400.0), (-400.0, 400.0))]);
    let params = ApertureParams::new(LAMBDA);
    let mut scratch = FsdRegionScratch::new();
    assert!(scene
        .fsd_lobe(
            frame_at(3.0, -7.0),
            params,
            params.search_radius(),
            &mut scratch
        )
        .is_none());
    // Near the wall's real border the edge is found.
    let lobe = scene
        .fsd_lobe(
            frame_at(390.0, 0.0),
            params,
            params.search_radius(),
            &mut scratch,
        )
        .expect("border");
    assert!(lobe.aperture().diffracting_edge_count() > 0);
    // Every diffracting edge lies on the real border x = 400 (no ring of fake edges). Screen
    // x̂ = ŷ × ẑ = Y × (−Z) = −X, so the border is at screen x = −10.
    for e in lobe.aperture().edges.iter().filter(|e| !e.fold) {
        assert!(
            (e.mid.x + 10.0).abs() < 1e-9 && e.edge.x.abs() < 1e-9,
            "edge at {:?}",
            e.mid
        );
    }
}

#[test]
fn early_exit_allocates_nothing_once_warm() {
    let wall = scene_of(vec![grid(200, (-400.0, 400.0), (-400.0, 400.0))]);
    let params = ApertureParams::new(LAMBDA);
    let wall_hits: Vec<ScreenFrame> = (0..50)
        .map(|k| frame_at(-100.0 + 4.0 * k as f64 + 0.37, 11.0))
        .collect();
    // A closed 1000λ box, hit on its +x face 1σ from the crease with +y; both faces face the
    // light, so the crease is no silhouette (the index's crease test, not a far-away exit).
    let mut cube = babinet::geometry::shapes::cube();
    for p in &mut cube.positions {
        *p *= 500.0;
    }
    let cube = scene_of(vec![cube]);
    let crease_hits: Vec<ScreenFrame> = (0..20)
        .map(|k| {
            let p = DVec3::new(500.0, 475.0, -100.0 + 10.0 * k as f64);
            ScreenFrame::new(p, DVec3::new(-1.0, -0.7, -0.2), DVec3::Z)
        })
        .collect();
    for (scene, hits) in [(&wall, &wall_hits), (&cube, &crease_hits)] {
        for early_exit in [FsdEarlyExit::EdgeIndex, FsdEarlyExit::Adjacency] {
            let mut scratch = FsdRegionScratch::new();
            let run = |scratch: &mut FsdRegionScratch| {
                for f in hits {
                    assert!(scene
                        .fsd_lobe_with(*f, params, params.search_radius(), scratch, early_exit)
                        .is_none());
                }
            };
            // Warm the buffers (they grow to the largest region) and the lazily built
            // adjacency and diffracting-edge index.
            run(&mut scratch);
            let before = allocations();
            run(&mut scratch);
            assert_eq!(
                allocations() - before,
                0,
                "the no-FSD path ({early_exit:?}) must not allocate"
            );
        }
        // The index alone decides these hits (no ball query needed).
        for f in hits {
            assert!(!scene.fsd_edges_within_reach(f, &params, params.search_radius()));
        }
    }
}

#[test]
fn slit_lobe_equals_the_aperture_built_from_all_triangles() {
    // A screen with a 20λ-wide slit along y, made of two tessellated half-planes.
    let left = grid(40, (-200.0, -10.0), (-150.0, 150.0));
    let right = grid(40, (10.0, 200.0), (-150.0, 150.0));
    let all: Vec<CandidateTriangle> = [&left, &right]
        .iter()
        .flat_map(|m| (0..m.triangle_count()).map(|t| CandidateTriangle::new(m.vertices(t), true)))
        .collect();
    let scene = scene_of(vec![left, right]);
    let params = ApertureParams::new(LAMBDA);
    // Search radius large enough to contain the whole screen: then no cut exists and the
    // scene path must reproduce the aperture built from every triangle.
    let frame = frame_at(15.0, 3.0);
    let mut scratch = FsdRegionScratch::new();
    let from_scene = scene
        .fsd_lobe(frame, params, 400.0, &mut scratch)
        .expect("slit");
    let direct = FsdLobe::new(Aperture::build(frame, params, &all).unwrap());
    for xi in [
        DVec2::new(0.05, 0.0),
        DVec2::new(-0.2, 0.01),
        DVec2::new(0.1, 0.1),
    ] {
        let (a, b) = (
            from_scene.normalised_intensity(xi),
            direct.normalised_intensity(xi),
        );
        assert!(
            (a - b).abs() <= 1e-9 * b.abs().max(1e-300),
            "ξ={xi}: {a} vs {b}"
        );
    }
    // With the default 3σ region around a hit 5λ from the slit's edge, the far screen border is
    // cut away and only the slit edges diffract: the pattern agrees with the full aperture's
    // outside the central lobe within the beam's reach (amplitude at the cut ≤ e^{-4.5}).
    let local = scene
        .fsd_lobe(frame, params, params.search_radius(), &mut scratch)
        .expect("slit");
    let xi = DVec2::new(0.15, 0.0);
    let (a, b) = (
        local.normalised_intensity(xi),
        direct.normalised_intensity(xi),
    );
    assert!((a - b).abs() / b < 0.02, "{a} vs {b}");
}

#[test]
fn closed_box_diffracts_only_near_its_edges() {
    // Mitsuba's cube scaled to ±500λ (20σ): a hit in the middle of a face sees only that face's
    // two triangles, whose border is far beyond the beam; near an edge the side face is edge-on
    // to the beam (a silhouette) and the box diffracts.
    let mut cube = babinet::geometry::shapes::cube();
    for p in &mut cube.positions {
        *p *= 500.0;
    }
    let scene = scene_of(vec![cube]);
    let params = ApertureParams::new(LAMBDA);
    let mut scratch = FsdRegionScratch::new();
    // Light travelling −z onto the +z face (z = 500).
    let at = |x: f64, y: f64| ScreenFrame::new(DVec3::new(x, y, 500.0), DVec3::NEG_Z, DVec3::Y);
    assert!(scene
        .fsd_lobe(
            at(10.0, -20.0),
            params,
            params.search_radius(),
            &mut scratch
        )
        .is_none());
    let near_edge = scene
        .fsd_lobe(at(480.0, 0.0), params, params.search_radius(), &mut scratch)
        .expect("edge");
    assert!(near_edge.aperture().diffracting_edge_count() > 0);
}

/// Sidedness is decided per connected component, not per mesh: a closed cube and an open plate
/// in one mesh file diffract exactly as two meshes do — the cube culls its back faces, the plate
/// stays two-sided. (Per mesh, the plate's border made the whole file "open" and the cube
/// two-sided: at the oblique hit below its silhouette edge is then shared by a front and a
/// kept back face, and no lobe is built at all — checked by substituting the per-mesh rule.)
#[test]
fn closed_solid_and_open_sheet_in_one_mesh_diffract_as_separate_meshes() {
    let mut cube = babinet::geometry::shapes::cube();
    for p in &mut cube.positions {
        *p *= 500.0;
    }
    // The plate 4000λ away along x: beyond every search region near the cube.
    let plate = grid(4, (3500.0, 4500.0), (-500.0, 500.0));
    let mut merged = TriangleMesh {
        positions: cube.positions.clone(),
        indices: cube.indices.clone(),
        ..Default::default()
    };
    let base = merged.positions.len() as u32;
    merged.positions.extend(&plate.positions);
    merged
        .indices
        .extend(plate.indices.iter().map(|t| t.map(|i| i + base)));
    let (one_mesh, cube_alone) = (scene_of(vec![merged]), scene_of(vec![cube.clone()]));
    let n_cube = cube.indices.len() as u32;
    assert!((0..n_cube).all(|t| !one_mesh.is_two_sided(0, t)));
    assert!((n_cube..n_cube + plate.indices.len() as u32).all(|t| one_mesh.is_two_sided(0, t)));
    let params = ApertureParams::new(LAMBDA);
    // Near the cube's +x edge from +z: straight down (the side face edge-on), and 20° toward +x
    // (the side face turned away: a silhouette).
    let oblique = DVec3::new(20f64.to_radians().sin(), 0.0, -20f64.to_radians().cos());
    for (origin, z) in [
        (DVec3::new(480.0, 0.0, 500.0), DVec3::NEG_Z),
        (DVec3::new(470.0, 30.0, 500.0), oblique),
    ] {
        let frame = ScreenFrame::new(origin, z, DVec3::Y);
        let lobe = |scene: &Scene| {
            scene
                .fsd_lobe(
                    frame,
                    params,
                    params.search_radius(),
                    &mut FsdRegionScratch::new(),
                )
                .expect("the cube's edge diffracts")
        };
        let (a, b) = (lobe(&one_mesh), lobe(&cube_alone));
        let (pa, pb) = (a.aperture().obstacle_power, b.aperture().obstacle_power);
        assert!((pa - pb).abs() <= 1e-12 * pb, "{origin}: P_Ā {pa} vs {pb}");
        assert_eq!(
            a.aperture().diffracting_edge_count(),
            b.aperture().diffracting_edge_count()
        );
        for xi in [
            DVec2::new(0.1, 0.0),
            DVec2::new(-0.2, 0.05),
            DVec2::new(0.03, 0.3),
        ] {
            let (u, v) = (a.normalised_intensity(xi), b.normalised_intensity(xi));
            assert!(
                (u - v).abs() <= 1e-12 * v.abs().max(1e-300),
                "{origin} {xi}: {u} vs {v}"
            );
        }
    }
}
