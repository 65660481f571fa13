//! BVH queries against brute force on random triangle soups (proptest), plus watertightness of
//! closed meshes and robustness on degenerate input.

mod accel_support;

use accel_support::*;
use babinet::accel::{Bvh, Ray};
use glam::Vec3;
use proptest::prelude::*;

/// Case count: `default`, or PROPTEST_CASES when set (for longer stress runs).
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// One random triangle of a soup; kinds cover the degenerate cases the builder must survive.
fn triangle() -> impl Strategy<Value = [Vec3; 3]> {
    let v = || (-2.0f32..2.0, -2.0f32..2.0, -2.0f32..2.0).prop_map(|(x, y, z)| Vec3::new(x, y, z));
    let scale = prop_oneof![Just(1e-5f32), Just(1e-2), Just(0.3), Just(1.0), Just(4.0)];
    prop_oneof![
        // General triangles of varied size around a random centre.
        (v(), v(), v(), v(), scale.clone()).prop_map(|(c, a, b, d, s)| [
            c + a * s,
            c + b * s,
            c + d * s
        ]),
        // Axis-aligned (constant z, or constant x).
        (v(), v(), v(), 0usize..3).prop_map(|(a, b, c, axis)| {
            let mut t = [a, b, c];
            for p in &mut t {
                p[axis] = a[axis];
            }
            t
        }),
        // Zero area: collinear and point triangles.
        (v(), v(), 0.0f32..1.0).prop_map(|(a, b, s)| [a, b, a + (b - a) * s]),
        v().prop_map(|a| [a, a, a]),
        // Large triangles far away (|coordinates| up to ~10⁶): f32 rounding at large magnitudes.
        (v(), v(), v(), 0usize..3, -1e6f32..1e6).prop_map(|(a, b, c, axis, off)| {
            let mut t = [a * 1e5, b * 1e5, c * 1e5];
            for p in &mut t {
                p[axis] += off;
            }
            t
        }),
        // Huge triangles spanning the whole scene.
        (v(), v(), v()).prop_map(|(a, b, c)| [a * 1e4, b * 1e4, c * 1e4]),
    ]
}

/// Soups with exact duplicates appended (coincident triangles).
fn soup_strategy() -> impl Strategy<Value = Vec<[Vec3; 3]>> {
    (
        prop::collection::vec(triangle(), 1..120),
        prop::collection::vec(any::<prop::sample::Index>(), 0..10),
    )
        .prop_map(|(mut tris, dups)| {
            for d in dups {
                tris.push(tris[d.index(tris.len())]);
            }
            tris
        })
}

fn ray_strategy() -> impl Strategy<Value = Ray> {
    let o = (-3.0f32..3.0, -3.0f32..3.0, -3.0f32..3.0).prop_map(|(x, y, z)| Vec3::new(x, y, z));
    let d = prop_oneof![
        (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0).prop_map(|(x, y, z)| Vec3::new(x, y, z)),
        // Axis-aligned directions: exercises zero components (±∞ reciprocals).
        (0usize..3, prop::bool::ANY).prop_map(|(a, neg)| {
            let mut d = Vec3::ZERO;
            d[a] = if neg { -1.0 } else { 1.0 };
            d
        }),
    ];
    (o, d).prop_map(|(origin, dir)| Ray { origin, dir })
}

/// Closest hits agree: same t, and if the prims differ their t is tied.
fn check_closest(
    bvh: &Bvh,
    tris: &[[Vec3; 3]],
    ray: &Ray,
    t_max: f32,
) -> Result<(), TestCaseError> {
    let got = bvh.intersect(ray, t_max);
    let want = brute_intersect(tris, ray, t_max);
    match (got, want) {
        (None, None) => {}
        (Some(g), Some(w)) => {
            prop_assert_eq!(g.t, w.t, "t differs: bvh {:?} brute {:?}", g, w);
            if g.prim != w.prim {
                let alt = brute_intersect(&[tris[g.prim as usize]], ray, t_max).map(|h| h.t);
                prop_assert_eq!(alt, Some(g.t), "bvh prim {} is not a tied hit", g.prim);
            } else {
                prop_assert_eq!((g.u, g.v), (w.u, w.v));
            }
        }
        (g, w) => prop_assert!(false, "bvh {:?} vs brute {:?}", g, w),
    }
    prop_assert_eq!(bvh.occluded(ray, t_max), want.is_some());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(1024)))]

    #[test]
    fn closest_and_any_hit_match_brute_force(
        tris in soup_strategy(),
        rays in prop::collection::vec(ray_strategy(), 16),
        t_max in prop_oneof![Just(f32::INFINITY), 0.1f32..5.0],
        parallel in prop::bool::ANY,
    ) {
        let bvh = Bvh::build_with(&tris, parallel);
        for ray in &rays {
            check_closest(&bvh, &tris, ray, t_max)?;
        }
        // Rays aimed at triangle vertices and centroids: many hits, many ties on duplicates.
        for (i, t) in tris.iter().enumerate().take(16) {
            let target = if i % 2 == 0 { t[i % 3] } else { (t[0] + t[1] + t[2]) / 3.0 };
            let ray = Ray { origin: rays[i % rays.len()].origin, dir: target - rays[i % rays.len()].origin };
            check_closest(&bvh, &tris, &ray, t_max)?;
        }
    }

    #[test]
    fn ball_query_matches_brute_force(
        tris in soup_strategy(),
        centres in prop::collection::vec((-3.0f32..3.0, -3.0f32..3.0, -3.0f32..3.0), 8),
        radius in prop_oneof![Just(0.0f32), 1e-4f32..1e-2, 0.01f32..3.0],
    ) {
        let bvh = Bvh::build(&tris);
        let mut out = Vec::new();
        let mut centres: Vec<Vec3> = centres.into_iter().map(|(x, y, z)| Vec3::new(x, y, z)).collect();
        // Centres on triangle vertices: r = 0 must still find them.
        centres.extend(tris.iter().take(4).map(|t| t[1]));
        for c in centres {
            out.clear();
            bvh.ball_query(c, radius, &mut out);
            out.sort_unstable();
            let want = brute_ball(&tris, c, radius);
            prop_assert_eq!(&out, &want, "centre {:?} r {}", c, radius);
            prop_assert_eq!(bvh.ball_intersects_any(c, radius), !want.is_empty());
        }
    }
}

/// Every ray from inside a closed icosphere, aimed exactly at vertices and at points on shared
/// edges, must hit (Woop et al. 2013 watertightness).
#[test]
fn closed_icosphere_is_watertight() {
    let (pos, idx) = icosphere(4);
    let tris = soup(&pos, &idx);
    let bvh = Bvh::build(&tris);
    let mut rng = SplitMix(7);
    let mut rays = 0;
    for _ in 0..20 {
        let origin = rng.unit_vector() * rng.range(0.0, 0.9);
        for t in &idx {
            let (a, b) = (pos[t[0] as usize], pos[t[1] as usize]);
            for target in [a, a + (b - a) * rng.f32(), (a + b) * 0.5] {
                let ray = Ray {
                    origin,
                    dir: target - origin,
                };
                rays += 1;
                assert!(
                    bvh.intersect(&ray, f32::INFINITY).is_some(),
                    "ray {ray:?} slipped through"
                );
                assert!(
                    bvh.occluded(&ray, f32::INFINITY),
                    "ray {ray:?} not occluded"
                );
            }
        }
    }
    assert!(rays > 100_000);
}

/// Rays aimed from above at interior vertices and edges of a tilted grid must all hit (the outer
/// boundary is excluded: a ray aimed at it may rightly pass just outside after rounding).
#[test]
fn grid_edges_and_vertices_are_watertight() {
    let (pos, idx) = grid(32, 17);
    let mut tris = soup(&pos, &idx);
    // Tilt and shift so that the coordinates are not exactly representable sums.
    for t in &mut tris {
        for p in t.iter_mut() {
            *p = Vec3::new(
                p.x * 0.1 + 0.3,
                p.y * 0.07 - 1.1,
                p.x * 0.013 + p.y * 0.021 + 2.0,
            );
        }
    }
    let bvh = Bvh::build(&tris);
    let mut rng = SplitMix(11);
    let (n, m) = (32, 17);
    for (k, t) in tris.iter().enumerate() {
        let (i, j) = ((k / 2) % n, (k / 2) / n);
        if i == 0 || j == 0 || i == n - 1 || j == m - 1 {
            continue;
        }
        for target in [t[0], (t[0] + t[1]) * 0.5, t[1] + (t[2] - t[1]) * rng.f32()] {
            let origin = target
                + Vec3::new(
                    rng.range(-0.5, 0.5),
                    rng.range(-0.5, 0.5),
                    rng.range(0.5, 2.0),
                );
            let ray = Ray {
                origin,
                dir: target - origin,
            };
            assert!(
                bvh.intersect(&ray, f32::INFINITY).is_some(),
                "ray {ray:?} slipped through"
            );
        }
    }
}

#[test]
fn degenerate_inputs_build_and_query() {
    let tri = [Vec3::ZERO, Vec3::X, Vec3::Y];
    let cases: Vec<Vec<[Vec3; 3]>> = vec![
        vec![tri; 1000], // all identical
        (0..1000)
            .map(|i| [Vec3::ZERO, Vec3::X * i as f32, Vec3::X])
            .collect(), // all zero-area
        (0..500)
            .map(|i| tri.map(|p| p * (i as f32 + 1.0)))
            .collect(), // coplanar, nested
        (0..200)
            .map(|i| tri.map(|p| p + Vec3::splat(10f32.powi(i % 60 - 30))))
            .collect(), // 1e−30..1e29
        vec![
            [
                Vec3::splat(-3e38),
                Vec3::splat(3e38),
                Vec3::new(3e38, -3e38, 0.0),
            ],
            tri,
        ],
    ];
    for tris in cases {
        for parallel in [false, true] {
            let bvh = Bvh::build_with(&tris, parallel);
            let stats = bvh.stats();
            assert_eq!(stats.triangles, tris.len());
            let ray = Ray {
                origin: Vec3::new(0.25, 0.25, 1.0),
                dir: Vec3::NEG_Z,
            };
            let got = bvh.intersect(&ray, f32::INFINITY).map(|h| h.t);
            assert_eq!(
                got,
                brute_intersect(&tris, &ray, f32::INFINITY).map(|h| h.t)
            );
            let mut out = Vec::new();
            bvh.ball_query(Vec3::new(0.25, 0.25, 0.5), 0.6, &mut out);
            out.sort_unstable();
            assert_eq!(out, brute_ball(&tris, Vec3::new(0.25, 0.25, 0.5), 0.6));
            // Radii whose square overflows f32 (an FSD beam of 10³⁰ m, or +∞) select every
            // triangle of a bounded scene, without reaching the empty lanes' sentinels.
            for radius in [1e20f32, 1e30, f32::INFINITY] {
                out.clear();
                bvh.ball_query(Vec3::new(0.25, 0.25, 0.5), radius, &mut out);
                out.sort_unstable();
                let expect = brute_ball(&tris, Vec3::new(0.25, 0.25, 0.5), 1e18);
                assert_eq!(out, expect, "radius {radius}");
            }
        }
    }
}

#[test]
fn parallel_and_serial_builds_answer_alike_on_a_larger_mesh() {
    let (pos, idx) = icosphere(5);
    let tris = soup(&pos, &idx);
    let (a, b) = (Bvh::build_with(&tris, true), Bvh::build_with(&tris, false));
    let mut rng = SplitMix(3);
    for _ in 0..2000 {
        let ray = Ray {
            origin: rng.unit_vector() * 2.0 * rng.f32(),
            dir: rng.unit_vector(),
        };
        let (ha, hb) = (
            a.intersect(&ray, f32::INFINITY),
            b.intersect(&ray, f32::INFINITY),
        );
        assert_eq!(ha.map(|h| h.t), hb.map(|h| h.t));
        assert_eq!(
            ha.map(|h| h.t),
            brute_intersect(&tris, &ray, f32::INFINITY).map(|h| h.t)
        );
    }
    let s = a.stats();
    assert!(s.leaves > 0 && s.depth < 40 && s.sah_cost > 1.0, "{s:?}");
}
