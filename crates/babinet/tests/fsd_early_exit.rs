//! The diffracting-edge index early exit (scene/diffracting_edges.rs) is exactly conservative:
//! wherever it says "no edge near" (`Scene::fsd_edges_within_reach` false), the full
//! construction without any early exit (`FsdEarlyExit::Off`) finds no FSD either, and
//! `Scene::fsd_lobe` agrees with it everywhere. Random hits, on and off the surface, random and
//! grazing directions, over sheets with holes (borders), folded sheets (creases of any angle),
//! faceted cylinders (gentle creases), closed tessellated boxes (one-sided creases), rotated
//! walls (f32-noisy near-flat edges), in-plane jittered flat walls (edge-on thresholds at grazing
//! incidence), two sheets sharing a border and an open box of separate 2-triangle walls (seams
//! between meshes, `scene::border_partners`).

use babinet::geometry::TriangleMesh;
use babinet::optics::bsdf::Bsdf;
use babinet::optics::fsd::{ApertureParams, ScreenFrame};
use babinet::scene::{FsdEarlyExit, FsdRegionScratch, Scene, SceneBuilder};
use glam::{DQuat, DVec3, Vec3};
use proptest::prelude::*;

/// λ such that σ = 25λ = 1 scene unit: search radius 3, edge reach 5.26.
const LAMBDA: f64 = 0.04;

/// SplitMix64: the cases' own randomness (proptest supplies the seed).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn f(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f()
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            if let Some(u) = v.try_normalize().filter(|_| v.length_squared() <= 1.0) {
                return u;
            }
        }
    }
}

/// An (nx × ny)-quad sheet, vertex (i, j) at `at(i, j)`, quads with `keep(i, j)` false left
/// out (holes).
fn sheet(
    nx: u32,
    ny: u32,
    at: impl Fn(u32, u32) -> DVec3,
    keep: impl Fn(u32, u32) -> bool,
) -> TriangleMesh {
    let mut positions = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            positions.push(at(i, j).as_vec3());
        }
    }
    let id = |i: u32, j: u32| j * (nx + 1) + i;
    let mut indices = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            if keep(i, j) {
                indices.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                indices.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
    TriangleMesh {
        positions,
        indices,
        ..Default::default()
    }
}

/// A closed box of half-size `s`, `n` (even) quads per face edge, wound outward; vertices on
/// shared face borders are computed identically, so they weld.
fn tessellated_box(n: u32, s: f64, rotation: DQuat) -> TriangleMesh {
    let half = n as i64 / 2;
    let coord = |k: i64| (k as f64 * s / half as f64) as f32;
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
        for v in 0..=n as i64 {
            for u in 0..=n as i64 {
                let k = nrm * half as f64 + a * (u - half) as f64 + b * (v - half) as f64;
                let p = Vec3::new(
                    coord(k.x.round() as i64),
                    coord(k.y.round() as i64),
                    coord(k.z.round() as i64),
                );
                // Rotate after snapping to f32, then round again: welded copies stay equal.
                mesh.positions.push((rotation * p.as_dvec3()).as_vec3());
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

fn scene_of(meshes: Vec<TriangleMesh>) -> Scene {
    let mut b = SceneBuilder::new();
    for (i, m) in meshes.into_iter().enumerate() {
        b.add_mesh(&format!("m{i}"), m, Bsdf::default(), None);
    }
    Scene::new(b.build()).unwrap()
}

const KINDS: usize = 9;

/// Scene `kind` with random parameters.
fn random_scene(kind: usize, rng: &mut Rng) -> Scene {
    let rot = DQuat::from_axis_angle(rng.unit(), rng.range(0.0, 3.0));
    let h = rng.range(0.5, 1.5);
    let n = 16;
    let lattice = move |i: u32, j: u32| {
        DVec3::new(
            (i as f64 - n as f64 / 2.0) * h,
            (j as f64 - n as f64 / 2.0) * h,
            0.0,
        )
    };
    let meshes = match kind {
        // A rotated sheet with random holes (borders inside, f32-noisy flat edges).
        0 => {
            // Holes only in the left third, so the right part has hits far from any border.
            let holes: Vec<bool> = (0..n * n)
                .map(|q| q % n < n / 3 && rng.f() < 0.15)
                .collect();
            vec![sheet(
                n,
                n,
                |i, j| rot * lattice(i, j),
                |i, j| !holes[(j * n + i) as usize],
            )]
        }
        // A sheet folded along x = 0 by a random angle (tiny to large).
        1 => {
            let angle = [1e-7, 1e-5, 1e-3, 0.05, 0.5, 1.5][rng.below(6)];
            let t = f64::tan(angle);
            vec![sheet(
                n,
                n,
                |i, j| {
                    let p = lattice(i, j);
                    rot * DVec3::new(p.x, p.y, t * p.x.max(0.0))
                },
                |_, _| true,
            )]
        }
        // A faceted half-cylinder sheet (gentle creases).
        2 => {
            let radius = rng.range(3.0, 20.0);
            let step = h / radius;
            vec![sheet(
                n,
                n,
                |i, j| {
                    let a = (i as f64 - n as f64 / 2.0) * step;
                    DVec3::new(
                        radius * a.sin(),
                        (j as f64 - n as f64 / 2.0) * h,
                        radius * a.cos(),
                    )
                },
                |_, _| true,
            )]
        }
        // A closed tessellated box (creases at its 12 edges, one-sided).
        3 => vec![tessellated_box(
            2 * (1 + rng.below(6) as u32),
            rng.range(2.0, 10.0),
            if rng.f() < 0.5 { DQuat::IDENTITY } else { rot },
        )],
        // Two sheets sharing the border x = 0 (the second possibly tilted about it).
        4 => {
            let tilt = [0.0, 0.0, 1e-4, 0.3][rng.below(4)];
            let b_rot = DQuat::from_rotation_y(tilt);
            let left = sheet(n / 2, n, lattice, |_, _| true);
            let right = sheet(
                n / 2,
                n,
                move |i, j| b_rot * lattice(i + n / 2, j),
                |_, _| true,
            );
            vec![left, right]
        }
        // An exactly flat wall with in-plane jitter: triangle shapes vary, so at grazing
        // incidence some triangles are edge-on and their neighbours not.
        5 => {
            let jitter: Vec<(f64, f64)> = (0..(n + 1) * (n + 1))
                .map(|_| (rng.range(-0.3, 0.3) * h, rng.range(-0.3, 0.3) * h))
                .collect();
            vec![sheet(
                n,
                n,
                |i, j| {
                    let (dx, dy) = jitter[(j * (n + 1) + i) as usize];
                    lattice(i, j) + DVec3::new(dx, dy, 0.0)
                },
                |_, _| true,
            )]
        }
        // An open box of separate 2-triangle walls (a Cornell box of `rectangle`s): seams
        // between meshes, with triangles far larger than the search region, sometimes with a
        // screen standing on a split floor (a T-junction).
        6 => {
            let s = rng.range(4.0, 12.0);
            let quad = |c: [DVec3; 4]| TriangleMesh {
                positions: c.iter().map(|p| (rot * p).as_vec3()).collect(),
                indices: vec![[0, 1, 2], [0, 2, 3]],
                ..Default::default()
            };
            let v = |x: f64, y: f64, z: f64| DVec3::new(x, y, z) * s;
            // Half the time the floor is split at x = c with a screen standing on the split:
            // a T-junction of three meshes' borders.
            let c = if rng.f() < 0.5 { 0.25 } else { 2.0 };
            let floor = if c < 1.0 {
                vec![
                    quad([
                        v(-1., -1., -1.),
                        v(c, -1., -1.),
                        v(c, -1., 1.),
                        v(-1., -1., 1.),
                    ]),
                    quad([
                        v(c, -1., -1.),
                        v(1., -1., -1.),
                        v(1., -1., 1.),
                        v(c, -1., 1.),
                    ]),
                    quad([v(c, -1., -1.), v(c, 1., -1.), v(c, 1., 1.), v(c, -1., 1.)]),
                ]
            } else {
                vec![quad([
                    v(-1., -1., -1.),
                    v(1., -1., -1.),
                    v(1., -1., 1.),
                    v(-1., -1., 1.),
                ])]
            };
            floor
                .into_iter()
                .chain([
                    quad([
                        v(-1., 1., -1.),
                        v(-1., 1., 1.),
                        v(1., 1., 1.),
                        v(1., 1., -1.),
                    ]),
                    quad([
                        v(-1., -1., -1.),
                        v(-1., 1., -1.),
                        v(1., 1., -1.),
                        v(1., -1., -1.),
                    ]),
                    quad([
                        v(-1., -1., -1.),
                        v(-1., -1., 1.),
                        v(-1., 1., 1.),
                        v(-1., 1., -1.),
                    ]),
                    quad([
                        v(1., -1., -1.),
                        v(1., 1., -1.),
                        v(1., 1., 1.),
                        v(1., -1., 1.),
                    ]),
                ])
                .collect()
        }
        // Contacts (`scene::border_partners`): on a rotated 2-triangle floor, a screen standing
        // with its foot inside the floor's triangles, a tessellated decal lying on the floor
        // (its borders inside them too) and a screen lifted just off it (a real gap).
        8 => {
            let w = 30.0 * h;
            let on_floor = |p: DVec3| rot * p;
            let floor = quad([
                on_floor(DVec3::new(-w, 0.0, -w)),
                on_floor(DVec3::new(w, 0.0, -w)),
                on_floor(DVec3::new(w, 0.0, w)),
                on_floor(DVec3::new(-w, 0.0, w)),
            ]);
            let x0 = rng.range(-0.5, 0.5) * w;
            let standing = |y0: f64, x: f64| {
                quad([
                    on_floor(DVec3::new(x, y0, -0.6 * w)),
                    on_floor(DVec3::new(x, 12.0 * h, -0.6 * w)),
                    on_floor(DVec3::new(x, 12.0 * h, 0.6 * w)),
                    on_floor(DVec3::new(x, y0, 0.6 * w)),
                ])
            };
            let decal = sheet(
                4,
                4,
                |i, j| on_floor(DVec3::new(x0 + i as f64 * h, 0.0, j as f64 * h)),
                |_, _| true,
            );
            vec![
                floor,
                standing(0.0, x0),
                decal,
                standing(0.05 * h, x0 - 3.0 * h),
            ]
        }
        // A box and a holed sheet together.
        _ => vec![
            tessellated_box(4, 3.0, rot),
            sheet(
                n,
                n,
                |i, j| lattice(i, j) + DVec3::new(0.0, 0.0, 5.0),
                |i, j| (i + 3 * j) % 11 != 0,
            ),
        ],
    };
    scene_of(meshes)
}

/// A random hit: on a random triangle (or near it), looking along a random, grazing or
/// near-normal direction.
fn random_hit(scene: &Scene, rng: &mut Rng) -> ScreenFrame {
    let shape = rng.below(scene.shapes.len());
    let mesh = &scene.shapes[shape].mesh;
    let [a, b, c] = mesh.vertices(rng.below(mesh.triangle_count()));
    let (mut u, mut v) = (rng.f(), rng.f());
    if u + v > 1.0 {
        (u, v) = (1.0 - u, 1.0 - v);
    }
    let mut origin = a + (b - a) * u + (c - a) * v;
    let normal = (b - a).cross(c - a).normalize();
    if rng.f() < 0.15 {
        origin += rng.unit() * rng.range(0.0, 2.0);
    }
    let dir = match rng.below(10) {
        0..=4 => rng.unit(),
        5..=7 => {
            let t = rng.unit();
            let t = (t - normal * t.dot(normal)).normalize();
            let eps = [
                0.0, 3e-10, -3e-10, 1.5e-9, -1.5e-9, 1e-7, -1e-7, 1e-4, -1e-3,
            ][rng.below(9)];
            (t + normal * eps).normalize()
        }
        _ => (-normal + rng.unit() * 0.3).normalize(),
    };
    ScreenFrame::new(origin, dir, rng.unit())
}

#[derive(Debug, Default)]
struct Counts {
    hits: usize,
    index_none: usize,
    full_some: usize,
}

/// Checks the hits of one random scene; returns what happened.
fn check(kind: usize, seed: u64, hits: usize) -> Result<Counts, TestCaseError> {
    let mut rng = Rng(seed);
    let scene = random_scene(kind, &mut rng);
    let params = ApertureParams::new(LAMBDA);
    let radius = params.search_radius();
    let mut scratch = FsdRegionScratch::new();
    let mut counts = Counts::default();
    for _ in 0..hits {
        let frame = random_hit(&scene, &mut rng);
        let near = scene.fsd_edges_within_reach(&frame, &params, radius);
        let full = scene
            .fsd_lobe_with(frame, params, radius, &mut scratch, FsdEarlyExit::Off)
            .is_some();
        prop_assert!(
            near || !full,
            "index says no edge, full construction finds one: kind {kind}, seed {seed}, {frame:?}"
        );
        // A fresh scratch: with the one above, the region's kept candidates would skip the
        // adjacency pre-check this test is about.
        let fast = scene
            .fsd_lobe(frame, params, radius, &mut FsdRegionScratch::new())
            .is_some();
        prop_assert_eq!(fast, full, "kind {}, seed {}, {:?}", kind, seed, frame);
        counts.hits += 1;
        counts.index_none += usize::from(!near);
        counts.full_some += usize::from(full);
    }
    Ok(counts)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]
    #[test]
    fn index_early_exit_is_conservative(kind in 0..KINDS, seed in any::<u64>()) {
        check(kind, seed, 12)?;
    }
}

/// A lobe's aperture and powers, for bitwise comparisons of two constructions.
fn show(l: &Option<babinet::optics::fsd::FsdLobe>) -> Option<String> {
    l.as_ref()
        .map(|l| format!("{:?} {:?}", l.aperture(), l.powers(8)))
}

/// Consecutive hits near one another (one region, directions turning, grazing included) with
/// one scratch — the region's candidates and topology kept across hits while nothing they
/// depend on changed — give bitwise the lobe a fresh scratch gives, in every scene kind (seams,
/// overlaps, closed boxes, creases, holes).
#[test]
fn kept_candidates_and_topology_give_the_fresh_lobe() {
    let params = ApertureParams::new(LAMBDA);
    let radius = params.search_radius();
    let (mut runs, mut built) = (0, 0);
    for kind in 0..KINDS {
        for seed in 0..4u64 {
            let mut rng = Rng(77 + 1000 * kind as u64 + seed);
            let scene = random_scene(kind, &mut rng);
            let mut kept = FsdRegionScratch::new();
            for _ in 0..10 {
                let first = random_hit(&scene, &mut rng);
                runs += 1;
                for k in 0..6 {
                    let frame = if k == 0 {
                        first
                    } else {
                        let o = first.origin + rng.unit() * rng.range(0.0, 0.3);
                        let z = if k % 3 == 0 {
                            -first.z // the other side of a sheet
                        } else {
                            (first.z + rng.unit() * 0.2).normalize()
                        };
                        ScreenFrame::new(o, z, rng.unit())
                    };
                    let a = scene.fsd_lobe(frame, params, radius, &mut kept);
                    let b = scene.fsd_lobe(frame, params, radius, &mut FsdRegionScratch::new());
                    assert_eq!(show(&a), show(&b), "kind {kind}, seed {seed}, {frame:?}");
                    built += usize::from(a.is_some());
                }
            }
        }
    }
    assert!(built > runs, "{built} lobes over {runs} runs of hits");
}

#[test]
fn every_scene_kind_exercises_both_outcomes() {
    // Not vacuous: per kind, the index exits early on some hits and Alg. 1 finds edges on others.
    for kind in 0..KINDS {
        let mut total = Counts::default();
        for seed in 0..6u64 {
            let c = check(kind, 1000 * kind as u64 + seed, 16).unwrap();
            total.hits += c.hits;
            total.index_none += c.index_none;
            total.full_some += c.full_some;
        }
        assert!(
            total.index_none > 0 && total.full_some > 0,
            "kind {kind}: {total:?}"
        );
    }
}

#[test]
fn box_crease_facing_the_beam_exits_silhouette_does_not() {
    // A box of half-size 16σ with σ-sized quads; a hit on the +x face 1σ from its crease with +y.
    let scene = scene_of(vec![tessellated_box(32, 16.0, DQuat::IDENTITY)]);
    let params = ApertureParams::new(LAMBDA);
    let r = params.search_radius();
    let mut scratch = FsdRegionScratch::new();
    let p = DVec3::new(16.0, 15.0, 0.3);
    // Both faces face the light: the crease is not a silhouette.
    let both = ScreenFrame::new(p, DVec3::new(-1.0, -0.7, -0.2), DVec3::Z);
    assert!(!scene.fsd_edges_within_reach(&both, &params, r));
    assert!(scene
        .fsd_lobe_with(both, params, r, &mut scratch, FsdEarlyExit::Off)
        .is_none());
    // Light along −x onto the +x face, +y face slightly behind: the crease is a silhouette.
    let sil = ScreenFrame::new(p, DVec3::new(-1.0, 0.05, 0.0), DVec3::Z);
    assert!(scene.fsd_edges_within_reach(&sil, &params, r));
    assert!(scene.fsd_lobe(sil, params, r, &mut scratch).is_some());
}

#[test]
fn seam_between_two_sheets_is_a_flat_edge_not_a_border() {
    let params = ApertureParams::new(LAMBDA);
    let r = params.search_radius();
    let lattice = |i: u32, j: u32| DVec3::new(i as f64 - 8.0, j as f64 - 8.0, 0.0);
    let scene = scene_of(vec![
        sheet(8, 16, lattice, |_, _| true),
        sheet(8, 16, |i, j| lattice(i + 8, j), |_, _| true),
    ]);
    let stats = scene.diffracting_edges().stats();
    // Each sheet has 4 borders (8 + 16 + 8 + 16 edges); the 16 they share are one seam, indexed
    // once as flat edges between the two meshes.
    assert_eq!(scene.border_partners().len(), 2 * 16);
    assert_eq!(stats.always_edges, 2 * 48 - 2 * 16, "{stats:?}");
    let at = |x: f64| ScreenFrame::new(DVec3::new(x, 0.5, 0.0), DVec3::NEG_Z, DVec3::Y);
    // 7.5σ from every true border: the seam alone is near, and it does not diffract.
    assert!(!scene.fsd_edges_within_reach(&at(0.5), &params, r));
    let mut scratch = FsdRegionScratch::new();
    assert!(scene
        .fsd_lobe_with(at(0.5), params, r, &mut scratch, FsdEarlyExit::Off)
        .is_none());
    // Grazing the plane, the seam is a silhouette of edge-on triangles: the index defers.
    let grazing = ScreenFrame::new(DVec3::new(0.5, 0.5, 0.0), DVec3::X, DVec3::Z);
    assert!(scene.fsd_edges_within_reach(&grazing, &params, r));
}

/// No FSD lobe at `hit`, whichever early exit runs first (all three must agree).
fn assert_no_lobe_with_any_early_exit(
    scene: &Scene,
    hit: ScreenFrame,
    params: ApertureParams,
    scratch: &mut FsdRegionScratch,
) {
    for mode in [
        FsdEarlyExit::Off,
        FsdEarlyExit::Adjacency,
        FsdEarlyExit::EdgeIndex,
    ] {
        // Each mode on a fresh scratch too: the shared one keeps the region's candidates after
        // the first mode, and the others would then skip their pre-checks.
        for s in [&mut *scratch, &mut FsdRegionScratch::new()] {
            assert!(
                scene
                    .fsd_lobe_with(hit, params, params.search_radius(), s, mode)
                    .is_none(),
                "{mode:?} {hit:?}"
            );
        }
    }
}

/// The floor y = 0 of the corner tests, x, z ∈ [0, 2h], one 2-triangle quad.
fn corner_floor(h: f64) -> TriangleMesh {
    quad([
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 2.0 * h),
        DVec3::new(2.0 * h, 0.0, 2.0 * h),
        DVec3::new(2.0 * h, 0.0, 0.0),
    ])
}

/// A 2-triangle quad mesh over corners c₀ c₁ c₂ c₃ (winding c₀ → c₁ → c₂).
fn quad(c: [DVec3; 4]) -> TriangleMesh {
    TriangleMesh {
        positions: c.iter().map(|p| p.as_vec3()).collect(),
        indices: vec![[0, 1, 2], [0, 2, 3]],
        ..Default::default()
    }
}

/// Two 2-triangle walls of a box (separate meshes) meeting at a right-angle corner, like the
/// `rectangle`s of a Cornell box: a hit on one wall 4σ from the corner (beyond the 3σ search
/// radius, so the other wall is not in the region, but within the 5.26σ reach on the screen).
#[test]
fn box_corner_of_separate_walls_is_not_an_edge() {
    let params = ApertureParams::new(LAMBDA);
    let r = params.search_radius();
    let h = 40.0;
    // Floor y = 0 (x, z ∈ [0, 2h]) and wall x = 0 (y, z ∈ [0, 2h]), sharing the line x = y = 0.
    let floor = corner_floor(h);
    let wall = quad([
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(0.0, 2.0 * h, 0.0),
        DVec3::new(0.0, 2.0 * h, 2.0 * h),
        DVec3::new(0.0, 0.0, 2.0 * h),
    ]);
    let scene = scene_of(vec![floor, wall]);
    let mut scratch = FsdRegionScratch::new();
    let p = DVec3::new(4.0, 0.0, h);
    // Light from inside the box toward the corner: both walls face it, the corner is concave.
    let inward = ScreenFrame::new(p, DVec3::new(-1.0, -1.0, 0.2).normalize(), DVec3::Z);
    assert_no_lobe_with_any_early_exit(&scene, inward, params, &mut scratch);
    // Light grazing the wall x = 0 (edge-on): the floor's border is a real silhouette.
    let grazing = ScreenFrame::new(p, DVec3::new(0.0, -1.0, 0.3).normalize(), DVec3::X);
    assert!(scene.fsd_lobe(grazing, params, r, &mut scratch).is_some());
}

/// A screen standing on a floor: the foot is no edge — light on the floor next to it, or on
/// the screen just above it, sees a concave corner — whether the floor is split along it (three
/// meshes' borders on one line: a seam) or not (the foot inside a floor triangle: a contact,
/// `scene::border_partners`; before contacts it diffracted there, ≈ 12 % more irradiance
/// behind such a screen). Lifted 2.5λ off the floor, the foot is an edge again: there is a gap.
#[test]
fn screen_foot_on_a_floor_is_not_an_edge() {
    let params = ApertureParams::new(LAMBDA);
    let r = params.search_radius();
    let h = 40.0;
    let v = DVec3::new;
    let screen = |y0: f64| quad([v(0., y0, -h), v(0., h, -h), v(0., h, h), v(0., y0, h)]);
    let split = vec![
        quad([v(-h, 0., -h), v(0., 0., -h), v(0., 0., h), v(-h, 0., h)]),
        quad([v(0., 0., -h), v(h, 0., -h), v(h, 0., h), v(0., 0., h)]),
        screen(0.0),
    ];
    let floor = quad([v(-h, 0., -h), v(h, 0., -h), v(h, 0., h), v(-h, 0., h)]);
    let whole = vec![floor.clone(), screen(0.0)];
    let lifted = vec![floor, screen(2.5 * LAMBDA)];
    let mut scratch = FsdRegionScratch::new();
    // On the floor 2σ from the foot (the screen in the search region), and on the screen 4σ
    // above it (the floor outside the region, the foot within reach), light from the −x side.
    let hits = [
        ScreenFrame::new(v(-2.0, 0.0, 1.0), v(1.0, -1.0, 0.1).normalize(), DVec3::Z),
        ScreenFrame::new(v(0.0, 4.0, 1.0), v(1.0, -0.5, 0.1).normalize(), DVec3::Z),
    ];
    let (split, whole, lifted) = (scene_of(split), scene_of(whole), scene_of(lifted));
    for hit in hits {
        assert_no_lobe_with_any_early_exit(&split, hit, params, &mut scratch);
        assert_no_lobe_with_any_early_exit(&whole, hit, params, &mut scratch);
        assert!(lifted.fsd_lobe(hit, params, r, &mut scratch).is_some());
    }
    // Light parallel to the floor (edge-on, so not part of the obstacle): the foot is the
    // screen's free edge again, for Alg. 1 and for the edge index (which stores the contact as
    // a crease with the floor, diffracting where the two disagree on facing the beam).
    let level = ScreenFrame::new(v(0.0, 4.0, 1.0), v(1.0, 0.0, 0.1).normalize(), DVec3::Y);
    for scene in [&split, &whole] {
        let off = scene.fsd_lobe_with(level, params, r, &mut scratch, FsdEarlyExit::Off);
        assert!(off.is_some());
        assert!(scene
            .fsd_lobe(level, params, r, &mut FsdRegionScratch::new())
            .is_some());
    }
}

/// A contact's tolerance follows the f32 rounding of the coordinates, not the size of the
/// triangles: the 2.5λ gap under a lifted screen stays a gap on a floor 10⁵ σ across (a
/// tolerance of 10⁻⁶ of the floor triangle's side closed it: 7λ), and a sliver in the floor
/// (edge-on for every beam, so never part of the obstacle) is no partner — as one, it would
/// never face the beam and keep the foot an edge — nor a gap in the cover.
#[test]
fn contacts_follow_the_coordinates_and_skip_slivers() {
    let params = ApertureParams::new(LAMBDA);
    let r = params.search_radius();
    let h = 40.0;
    let v = DVec3::new;
    let screen = |y0: f64| quad([v(0., y0, -h), v(0., h, -h), v(0., h, h), v(0., y0, h)]);
    let f = 1e5;
    let big = quad([v(-f, 0., -f), v(f, 0., -f), v(f, 0., f), v(-f, 0., f)]);
    let hits = [
        ScreenFrame::new(v(-2.0, 0.0, 1.0), v(1.0, -1.0, 0.1).normalize(), DVec3::Z),
        ScreenFrame::new(v(0.0, 4.0, 1.0), v(1.0, -0.5, 0.1).normalize(), DVec3::Z),
    ];
    let lifted = scene_of(vec![big.clone(), screen(2.5 * LAMBDA)]);
    let standing = scene_of(vec![big, screen(0.0)]);
    // A floor whose diagonal holds a sliver (corner sine ≈ 10⁻¹⁰) under the foot.
    let (a, b, c, d, e) = (
        v(-h, 0., -h),
        v(h, 0., -h),
        v(h, 0., h),
        v(-h, 0., h),
        v(-1e-8, 0., 1e-8),
    );
    let slivered = TriangleMesh {
        positions: [a, b, c, d, e].iter().map(|p| p.as_vec3()).collect(),
        indices: vec![[0, 1, 2], [0, 2, 4], [0, 4, 3], [4, 2, 3]],
        ..Default::default()
    };
    let slivered = scene_of(vec![slivered, screen(0.0)]);
    let mut scratch = FsdRegionScratch::new();
    for hit in hits {
        assert!(lifted.fsd_lobe(hit, params, r, &mut scratch).is_some());
        assert_no_lobe_with_any_early_exit(&standing, hit, params, &mut scratch);
    }
    // The foot's partners: the floor triangles either side of the sliver, not the sliver
    // (triangle 1). (The floor's own diagonal next to the culled sliver is an edge of Alg. 1.)
    let p = slivered.border_partners();
    let feet: Vec<_> = slivered
        .adjacency(1)
        .boundary_edges()
        .map(|e| p.overlapping(1, e))
        .filter(|o| !o.is_empty())
        .collect();
    assert_eq!(feet.len(), 1, "one foot in contact");
    assert!(
        feet[0].iter().all(|m| m.shape == 0 && m.triangle != 1),
        "{:?}",
        feet[0]
    );
}

/// A partner in the edge's own plane must continue beyond it: sheet A lying flush on sheet
/// B's border (both on the same side of that line, tessellated differently and turned 30°, so
/// no axis line) leaves the line the obstacle's outer edge — each border lies on the other's
/// triangles, and both were cut. An underlying sheet that does continue beyond A's border
/// (A as a decal in the middle of B) removes it.
#[test]
fn flush_coplanar_border_stays_an_edge() {
    let params = ApertureParams::new(LAMBDA);
    let r = params.search_radius();
    let h = 40.0;
    let turn = DQuat::from_rotation_y(30f64.to_radians());
    let b = quad([
        turn * DVec3::new(-h, 0., -h),
        turn * DVec3::new(h, 0., -h),
        turn * DVec3::new(h, 0., h),
        turn * DVec3::new(-h, 0., h),
    ]);
    let strip = |x0: f64| {
        sheet(
            8,
            8,
            move |i, j| turn * DVec3::new(x0 + i as f64 * h / 8.0, 0.0, -h + j as f64 * h / 4.0),
            |_, _| true,
        )
    };
    // Light on B 2σ inside its border x = −h (A covers x ∈ [−h, 0] flush with it).
    let hit = ScreenFrame::new(
        turn * DVec3::new(-h + 2.0, 0.0, 0.3),
        (turn * DVec3::new(0.1, -1.0, 0.2)).normalize(),
        turn * DVec3::X,
    );
    let flush = scene_of(vec![b.clone(), strip(-h)]);
    let off = |scene: &Scene| {
        scene
            .fsd_lobe_with(
                hit,
                params,
                r,
                &mut FsdRegionScratch::new(),
                FsdEarlyExit::Off,
            )
            .is_some()
    };
    assert!(off(&flush), "the outer border of B ∪ A was cut");
    assert!(flush
        .fsd_lobe(hit, params, r, &mut FsdRegionScratch::new())
        .is_some());
    // A decal in B's middle (x ∈ [−h/2, h/2]): light on it 2σ inside its border sees none.
    let decal = scene_of(vec![b, strip(-0.5 * h)]);
    let on_decal = ScreenFrame::new(
        turn * DVec3::new(-0.5 * h + 2.0, 0.0, 0.3),
        (turn * DVec3::new(0.1, -1.0, 0.2)).normalize(),
        turn * DVec3::X,
    );
    assert_no_lobe_with_any_early_exit(&decal, on_decal, params, &mut FsdRegionScratch::new());
}

/// How many border edges of shape `s` are contacts or overlaps.
fn contacts_of(scene: &Scene, s: usize) -> usize {
    let p = scene.border_partners();
    scene
        .adjacency(s)
        .boundary_edges()
        .filter(|&e| !p.overlapping(s, e).is_empty())
        .count()
}

/// A real aperture of one mesh is never closed by its own triangles: a slot 1λ wide and 4σ long
/// cut from a sheet whose 8 triangles reach from the slot's corners to far corners at ±f. At
/// f = 10⁵ a tolerance taken from the far corners (0.048 > 1λ = 0.04) made all four slot
/// borders contacts of the triangles across the slot, and the slot vanished; the rounding
/// scale at the slot is its own corners'.
#[test]
fn a_slot_is_no_contact_of_its_own_sheet() {
    let (l, w) = (4.0, LAMBDA);
    for f in [10.0f64, 1e5] {
        let p = [
            (-f, -f),
            (f, -f),
            (f, f),
            (-f, f),
            (-l / 2.0, 0.0),
            (l / 2.0, 0.0),
            (l / 2.0, w),
            (-l / 2.0, w),
        ];
        let slotted = TriangleMesh {
            positions: p
                .iter()
                .map(|&(x, y)| Vec3::new(x as f32, y as f32, 0.0))
                .collect(),
            indices: vec![
                [0, 1, 5],
                [0, 5, 4],
                [1, 2, 6],
                [1, 6, 5],
                [2, 3, 7],
                [2, 7, 6],
                [3, 0, 4],
                [3, 4, 7],
            ],
            ..Default::default()
        };
        let scene = scene_of(vec![slotted]);
        assert_eq!(contacts_of(&scene, 0), 0, "f = {f}");
        let params = ApertureParams::new(LAMBDA);
        let hit = ScreenFrame::new(
            DVec3::new(0.3, -0.5, 0.0),
            DVec3::new(0.1, 0.2, -1.0).normalize(),
            DVec3::X,
        );
        let r = params.search_radius();
        assert!(scene
            .fsd_lobe(hit, params, r, &mut FsdRegionScratch::new())
            .is_some());
    }
}

/// A long screen foot on a finely tessellated turned floor (80 × 80 quads): the foot lies within
/// each small floor triangle's plane where it crosses it, though their f32 rounding tilt,
/// extrapolated to the foot's far ends, exceeds the tolerance — so the plane is clipped as a
/// slab along the edge, like the sides (the whole-segment test found no contact at 80 × 80).
#[test]
fn a_long_foot_on_a_fine_turned_floor_is_a_contact() {
    let h = 40.0;
    let turn = DQuat::from_rotation_y(30f64.to_radians()) * DQuat::from_rotation_x(0.3);
    for n in [8u32, 80] {
        let step = 2.0 * h / n as f64;
        let floor = sheet(
            n,
            n,
            |i, j| turn * DVec3::new(-h + step * i as f64, 0.0, -h + step * j as f64),
            |_, _| true,
        );
        let c = [
            DVec3::new(0.37, 0.0, -0.9 * h),
            DVec3::new(0.37, h, -0.9 * h),
            DVec3::new(0.37, h, 0.9 * h),
            DVec3::new(0.37, 0.0, 0.9 * h),
        ];
        let screen = quad(c.map(|p| turn * p));
        let scene = scene_of(vec![floor, screen]);
        assert_eq!(contacts_of(&scene, 1), 1, "n = {n}: the foot");
    }
}

/// The flush sheets of `flush_coplanar_border_stays_an_edge`, finely and differently tessellated
/// (80 × 80 against 31 × 54 quads), tilted and moved 10³ σ off the origin, where the f32
/// rounding of the small triangles' normals (≈ 2⁻²⁴·M / their size) exceeded the first
/// coplanarity threshold (10⁻⁶): every border on the shared line became a contact. Only A's
/// inner border (inside B) is one.
#[test]
fn fine_flush_sheets_off_the_origin_keep_their_border() {
    let h = 40.0;
    let turn = DQuat::from_rotation_y(30f64.to_radians()) * DQuat::from_rotation_x(0.3);
    let offset = DVec3::new(1000.0, 500.0, 700.0);
    let place = move |x: f64, z: f64| offset + turn * DVec3::new(x, 0.0, z);
    let n = 80;
    let b = sheet(
        n,
        n,
        |i, j| {
            place(
                -h + 2.0 * h * i as f64 / n as f64,
                -h + 2.0 * h * j as f64 / n as f64,
            )
        },
        |_, _| true,
    );
    let (ax, az) = (31, 54);
    let a = sheet(
        ax,
        az,
        |i, j| {
            place(
                -h + h * i as f64 / ax as f64,
                -h + 2.0 * h * j as f64 / az as f64,
            )
        },
        |_, _| true,
    );
    let scene = scene_of(vec![b, a]);
    assert_eq!(contacts_of(&scene, 0), 0, "B's borders");
    assert_eq!(contacts_of(&scene, 1), az as usize, "A's inner border only");
    let params = ApertureParams::new(LAMBDA);
    let hit = ScreenFrame::new(
        place(-h + 2.0, 0.3),
        (turn * DVec3::new(0.1, -1.0, 0.2)).normalize(),
        turn * DVec3::X,
    );
    let lobe = scene.fsd_lobe_with(
        hit,
        params,
        params.search_radius(),
        &mut FsdRegionScratch::new(),
        FsdEarlyExit::Off,
    );
    assert!(lobe.is_some(), "the shared outer border diffracts");
}

/// The contacts of `scene::border_partners` need no axis line: a box corner whose walls are
/// turned 30° about the vertical and tessellated differently (a 2-triangle floor against a
/// wall of 8 × 8 quads, whose borders share the corner line but no vertices, on a line that is
/// no coordinate axis, so the collinear overlaps do not apply) is no edge for light from
/// inside the box; grazing the wall, the floor's border is a real silhouette.
#[test]
fn corner_of_turned_walls_tessellated_differently_is_not_an_edge() {
    let params = ApertureParams::new(LAMBDA);
    let r = params.search_radius();
    let h = 40.0;
    let turn = DQuat::from_rotation_y(30f64.to_radians());
    let floor = corner_floor(h);
    let floor = TriangleMesh {
        positions: floor
            .positions
            .iter()
            .map(|p| (turn * p.as_dvec3()).as_vec3())
            .collect(),
        ..floor
    };
    let n = 8;
    let step = 2.0 * h / n as f64;
    let wall = sheet(
        n,
        n,
        |i, j| turn * DVec3::new(0.0, step * i as f64, step * j as f64),
        |_, _| true,
    );
    let turned_floor = floor.clone();
    let scene = scene_of(vec![floor, wall]);
    let mut scratch = FsdRegionScratch::new();
    let inward = turn * DVec3::new(-1.0, -1.0, 0.2).normalize();
    let hits = [
        ScreenFrame::new(turn * DVec3::new(4.0, 0.0, h + 0.3), inward, DVec3::Y),
        ScreenFrame::new(
            turn * DVec3::new(0.0, 4.0, h + 0.3),
            inward,
            turn * DVec3::Z,
        ),
    ];
    for hit in hits {
        assert_no_lobe_with_any_early_exit(&scene, hit, params, &mut scratch);
    }
    // The floor alone: its border is an edge there (the contact with the wall removes it).
    // (The untilted corner's grazing check, where the wall is exactly edge-on, has no turned
    // counterpart: turned f32 vertices leave the wall ≈ 10⁻⁷ off edge-on, facing the beam.)
    let alone = scene_of(vec![turned_floor]);
    assert!(alone.fsd_lobe(hits[0], params, r, &mut scratch).is_some());
}

/// The box corner of `box_corner_of_separate_walls_is_not_an_edge` with the wall tessellated
/// into 16 × 16 quads against the 2-triangle floor (like fig8-double-slit-dense.xml): the
/// borders share the corner line but not their vertices, so Alg. 1 cannot weld them
/// (`scene::border_partners` overlaps). Hits on either side 4σ from the corner.
#[test]
fn corner_of_differently_tessellated_walls_is_not_an_edge() {
    let params = ApertureParams::new(LAMBDA);
    let r = params.search_radius();
    let h = 40.0;
    let floor = corner_floor(h);
    let n = 16;
    let step = 2.0 * h / n as f64;
    let wall = sheet(
        n,
        n,
        |i, j| DVec3::new(0.0, step * i as f64, step * j as f64),
        |_, _| true,
    );
    let scene = scene_of(vec![floor, wall]);
    let mut scratch = FsdRegionScratch::new();
    let hits = [
        // On the floor, light from inside the box toward the (concave) corner.
        ScreenFrame::new(
            DVec3::new(4.0, 0.0, h + 0.3),
            DVec3::new(-1.0, -1.0, 0.2).normalize(),
            DVec3::Z,
        ),
        // On the wall, likewise.
        ScreenFrame::new(
            DVec3::new(0.0, 4.0, h + 0.3),
            DVec3::new(-1.0, -1.0, 0.2).normalize(),
            DVec3::Z,
        ),
    ];
    for hit in hits {
        assert_no_lobe_with_any_early_exit(&scene, hit, params, &mut scratch);
    }
    // Light grazing the wall x = 0 (edge-on): the floor's border is a real silhouette — also
    // right after a hit on the same region (the kept candidates must see the partners turn).
    let grazing = ScreenFrame::new(
        hits[0].origin,
        DVec3::new(0.0, -1.0, 0.3).normalize(),
        DVec3::X,
    );
    assert!(scene
        .fsd_lobe_with(hits[0], params, r, &mut scratch, FsdEarlyExit::Off)
        .is_none());
    assert!(scene.fsd_lobe(grazing, params, r, &mut scratch).is_some());
}

/// A kept region's stability radius (the ball query is skipped while the hit stays within it)
/// never changes a lobe: hits marching in small steps across a sheet with a hole — triangles
/// entering and leaving the ball, the hole's edges coming into reach one by one — give bitwise
/// the lobe a fresh scratch gives; on the coarse sheet most of them skip the query.
#[test]
fn stable_regions_skip_the_ball_query_exactly() {
    let params = ApertureParams::new(LAMBDA);
    let radius = params.search_radius();
    // 24 × 24 unit quads (σ = 1) over [−12, 12]², a 4 × 4 hole at the centre; and the same
    // sheet as two big triangles around the hole's quads (the Fig. 8 screen's kind of region).
    let fine = sheet(
        24,
        24,
        |i, j| DVec3::new(i as f64 - 12.0, j as f64 - 12.0, 0.0),
        |i, j| !(10..14).contains(&i) || !(10..14).contains(&j),
    );
    let coarse = sheet(
        3,
        3,
        |i, j| {
            let c = [-12.0, -2.0, 2.0, 12.0];
            DVec3::new(c[i as usize], c[j as usize], 0.0)
        },
        |i, j| i != 1 || j != 1,
    );
    // (name, mesh, step, least fraction of hits that skip the query): on unit quads the region
    // changes every few tenths of σ, so the stability radius is small.
    for (name, mesh, step, least) in [("fine", fine, 0.01, 0.1), ("coarse", coarse, 0.02, 0.3)] {
        let scene = scene_of(vec![mesh]);
        let mut kept = FsdRegionScratch::new();
        let (mut hits, mut built) = (0u64, 0);
        let mut x = -9.0;
        while x < 9.0 {
            let o = DVec3::new(x, 0.3 + 0.1 * (x * 0.7).sin(), 0.0);
            let z = DVec3::new(0.05 * (x * 1.3).cos(), 0.1, -1.0).normalize();
            let frame = ScreenFrame::new(o, z, DVec3::Y);
            let a = scene.fsd_lobe(frame, params, radius, &mut kept);
            let b = scene.fsd_lobe(frame, params, radius, &mut FsdRegionScratch::new());
            assert_eq!(show(&a), show(&b), "{name}: hit at {o:?}");
            hits += 1;
            built += usize::from(a.is_some());
            x += step;
        }
        let skipped = kept.skipped_ball_queries();
        assert!(built > 100, "{name}: {built} lobes");
        assert!(
            skipped as f64 > least * hits as f64,
            "{name}: {skipped} of {hits} hits skipped the query"
        );
        eprintln!("{name}: {skipped} of {hits} hits skipped the query");
    }
}

/// Regression (fuzzing): a mesh whose coordinates are denormal in f32 (a sheet scaled by 10⁻⁴⁰)
/// used to hang the index build, allocating without bound — its first edge has no direction in
/// f32, so it failed its own patch's line test and the grouping loop never advanced. The build
/// now terminates and the index stays conservative there (a hole's border is found).
#[test]
fn index_of_a_denormal_mesh_is_built() {
    let tiny = sheet(
        4,
        4,
        |i, j| DVec3::new(i as f64 * 1e-40, j as f64 * 1e-40, 0.0),
        |i, j| i != 1 || j != 1,
    );
    let scene = scene_of(vec![tiny]);
    let params = ApertureParams::new(1e-41);
    let frame = ScreenFrame::new(DVec3::new(1.5e-40, 1.5e-40, 0.0), -DVec3::Z, DVec3::Y);
    assert!(scene.fsd_edges_within_reach(&frame, &params, params.search_radius()));
}

/// Regression (fuzzing): a query far beyond f32's squared range (centre 10³⁰ out) kept the
/// index's padding lanes — whose box is empty, so their gap is +∞, which an overflowed +∞
/// radius² no longer rejects — and read entry u32::MAX. It now answers, conservatively.
#[test]
fn far_queries_do_not_read_padding_lanes() {
    // An open box of five walls: an index with a count of entries that leaves padding lanes.
    let walls: Vec<TriangleMesh> = [
        (DVec3::X, DVec3::Y, DVec3::Z),
        (DVec3::NEG_X, DVec3::Y, DVec3::Z),
        (DVec3::Y, DVec3::X, DVec3::Z),
        (DVec3::NEG_Y, DVec3::X, DVec3::Z),
        (DVec3::NEG_Z, DVec3::X, DVec3::Y),
    ]
    .iter()
    .map(|&(n, a, b)| quad([n - a - b, n + a - b, n + a + b, n - a + b].map(|p| p * 10.0)))
    .collect();
    let scene = scene_of(walls);
    let params = ApertureParams::new(LAMBDA);
    for far in [1e26, 1e30, 3e38] {
        let o = DVec3::new(far, 0.0, 0.0);
        // Looking back at the box, its walls project around O: "maybe" (the ball query then
        // finds nothing there); looking past it obliquely (no wall grazed), they are 10²⁶ away
        // on the screen: "no".
        let back = ScreenFrame::new(o, DVec3::NEG_X, DVec3::Y);
        let _ = scene.fsd_edges_within_reach(&back, &params, params.search_radius());
        let past = ScreenFrame::new(o, DVec3::ONE.normalize(), DVec3::Y);
        assert!(!scene.fsd_edges_within_reach(&past, &params, params.search_radius()));
        assert!(scene
            .fsd_lobe(
                back,
                params,
                params.search_radius(),
                &mut FsdRegionScratch::new()
            )
            .is_none());
    }
}
