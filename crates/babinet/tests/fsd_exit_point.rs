//! The FSD exit point (FSD §6 "Practical considerations": the diffracted ray leaves from a point
//! inside the aperture, found by rejection sampling; `FsdEvent::exit_point`):
//!
//! - its distribution over a slit is the beam intensity exp(−|q|²/σ²) restricted to the opening
//!   within the search radius, by a χ² test against a brute-force quadrature of that density;
//! - over a slit oblique to the screen's axes, the same, from a box along the slit;
//! - over two slits around a bar, the same (the far slit's share of the beam 4× weaker);
//! - at the real hits of the Fig. 8 double slit (2–3 % of the beam in the slits) it rarely falls
//!   back to the hit point (the sampler that cast a ray per proposal fell back half the time).

use babinet::geometry::TriangleMesh;
use babinet::integrators::{FsdEvent, FsdSettings};
use babinet::math::chi2::{chi2_survival, pearson_pooled};
use babinet::optics::bsdf::Bsdf;
use babinet::rng::SampleStream;
use babinet::scene::{
    fsd_last_opening, mitsuba, FsdBoxAxes, FsdRegionScratch, Scene, SceneBuilder,
};
use glam::{DVec3, Vec3};
use std::path::Path;

/// Scene units of λ: σ = 25, search radius 75.
const LAMBDA: f64 = 1.0;
/// The slit: x ∈ [SLIT_A, SLIT_B] on the sheet z = 0, which spans ±HALF (beyond the radius).
const SLIT_A: f64 = 2.0;
const SLIT_B: f64 = 6.0;
const HALF: f64 = 400.0;

fn rect(x0: f64, x1: f64) -> TriangleMesh {
    let p = |x: f64, y: f64| Vec3::new(x as f32, y as f32, 0.0);
    TriangleMesh {
        positions: vec![p(x0, -HALF), p(x1, -HALF), p(x1, HALF), p(x0, HALF)],
        indices: vec![[0, 1, 2], [0, 2, 3]],
        ..Default::default()
    }
}

fn slit_scene() -> Scene {
    let mut b = SceneBuilder::new();
    b.add_mesh("left", rect(-HALF, SLIT_A), Bsdf::default(), None);
    b.add_mesh("right", rect(SLIT_B, HALF), Bsdf::default(), None);
    Scene::new(b.build()).unwrap()
}

/// Never an exit point: marks the fallback.
const FALLBACK: DVec3 = DVec3::new(1e9, 1e9, 1e9);

/// A sheet z = 0 spanning ±HALF with the rectangular hole [x0, x1] × [y0, y1] (four strips).
fn holed_scene(x0: f64, x1: f64, y0: f64, y1: f64) -> Scene {
    let p = |x: f64, y: f64| Vec3::new(x as f32, y as f32, 0.0);
    let quad = |xa: f64, xb: f64, ya: f64, yb: f64| TriangleMesh {
        positions: vec![p(xa, ya), p(xb, ya), p(xb, yb), p(xa, yb)],
        indices: vec![[0, 1, 2], [0, 2, 3]],
        ..Default::default()
    };
    let mut b = SceneBuilder::new();
    b.add_mesh("left", quad(-HALF, x0, -HALF, HALF), Bsdf::default(), None);
    b.add_mesh("right", quad(x1, HALF, -HALF, HALF), Bsdf::default(), None);
    b.add_mesh("bottom", quad(x0, x1, -HALF, y0), Bsdf::default(), None);
    b.add_mesh("top", quad(x0, x1, y1, HALF), Bsdf::default(), None);
    Scene::new(b.build()).unwrap()
}

/// χ² test of the exit points of the event for light along −z at `origin` (on the sheet)
/// against exp(−|q − origin|²/σ²) over the opening [x0, x1] × [y0, y1] within the search radius
/// (`nx` × `ny` cells and one for everything else, where nothing is expected), in the sheet's
/// axes turned by `angle` about the world origin (u = x cos + y sin, v = −x sin + y cos), less
/// the covered band u ∈ `bar` (cells there expect nothing).
fn exit_points_follow_the_beam(
    scene: &Scene,
    origin: DVec3,
    [x0, x1, y0, y1]: [f64; 4],
    (nx, ny): (usize, usize),
    angle: f64,
    bar: (f64, f64),
) {
    let (sin, cos) = angle.sin_cos();
    let turn = |x: f64, y: f64| (x * cos + y * sin, y * cos - x * sin);
    let settings = FsdSettings::default();
    let sigma = settings.beam_sigma_wavelengths * LAMBDA;
    let radius = settings.search_radius_sigmas * sigma;
    let mut scratch = FsdRegionScratch::new();
    let mut rng = SampleStream::new(7, 0, 0);
    let event = FsdEvent::at(
        scene,
        &settings,
        LAMBDA,
        origin,
        DVec3::NEG_Z,
        &mut scratch,
        &mut rng,
    )
    .expect("the opening is within reach");
    let cell = |p: DVec3| -> usize {
        let (pu, pv) = turn(p.x, p.y);
        let (u, v) = ((pu - x0) / (x1 - x0), (pv - y0) / (y1 - y0));
        if p.z.abs() > 1e-9 || !(0.0..1.0).contains(&u) || !(0.0..1.0).contains(&v) {
            return nx * ny;
        }
        (v * ny as f64) as usize * nx + (u * nx as f64) as usize
    };
    let n = 40_000u64;
    let mut observed = vec![0.0; nx * ny + 1];
    let mut rays = 0;
    for i in 0..n {
        let mut r = SampleStream::new(11, 1, i);
        let c = event.exit_point(scene, &mut scratch, &mut r, FALLBACK, &mut rays);
        observed[cell(c)] += 1.0;
    }
    // Reference: the density over each cell ∩ {|q| ≤ radius}, midpoint rule on a 40 × 40 grid
    // per cell (the density is smooth: error ≪ the χ² resolution).
    let sub = 40;
    let mut expected = vec![0.0; nx * ny + 1];
    for j in 0..ny {
        for i in 0..nx {
            let mut acc = 0.0;
            for b in 0..sub {
                for a in 0..sub {
                    let x = x0 + (x1 - x0) * (i as f64 + (a as f64 + 0.5) / sub as f64) / nx as f64;
                    let y = y0 + (y1 - y0) * (j as f64 + (b as f64 + 0.5) / sub as f64) / ny as f64;
                    let (ou, ov) = turn(origin.x, origin.y);
                    let r2 = (x - ou).powi(2) + (y - ov).powi(2);
                    if r2 <= radius * radius && !(bar.0..bar.1).contains(&x) {
                        acc += (-r2 / (sigma * sigma)).exp();
                    }
                }
            }
            expected[j * nx + i] = acc;
        }
    }
    let total: f64 = expected.iter().sum();
    for e in expected.iter_mut() {
        *e *= n as f64 / total;
    }
    // Nothing expected off the opening: the sampler proposes from its box here, so a fallback
    // (all 256 proposals rejected) is astronomically rare.
    expected[nx * ny] = 0.0;
    let (stat, dof, zero_hits) = pearson_pooled(&observed, &expected, 5.0);
    let p = chi2_survival(dof as f64, stat);
    assert_eq!(zero_hits, 0.0, "exit points off the opening (fallbacks)");
    assert!(p > 1e-3, "χ² = {stat:.1} on {dof} dof (p = {p:.2e})");
    // Each accepted point costs one ray: rejections on the sheet are decided without one.
    assert_eq!(rays, n);
}

#[test]
fn exit_points_follow_the_beam_over_the_opening() {
    // A slit 2λ from the hit: its box is narrow across (uniform, thinned) and spans the whole
    // search disc along it (normal, restricted).
    let radius = FsdSettings::default().search_radius_sigmas
        * FsdSettings::default().beam_sigma_wavelengths
        * LAMBDA;
    exit_points_follow_the_beam(
        &slit_scene(),
        DVec3::ZERO,
        [SLIT_A, SLIT_B, -radius, radius],
        (8, 12),
        0.0,
        (0.0, 0.0),
    );
}

#[test]
fn exit_points_follow_the_beam_over_a_wide_opening() {
    // A square hole 80λ wide, 5λ from the hit: its box is long in both axes (normal, restricted,
    // in both), the corners of the box beyond the search disc.
    exit_points_follow_the_beam(
        &holed_scene(-30.0, 50.0, -40.0, 40.0),
        DVec3::new(-35.0, 0.0, 0.0),
        [-30.0, 50.0, -40.0, 40.0],
        (10, 10),
        0.0,
        (0.0, 0.0),
    );
}

/// The slit scene turned by `angle` about the z axis (the sheet's own u, v axes).
fn turned_slit_scene(angle: f64) -> Scene {
    let (sin, cos) = angle.sin_cos();
    let mesh = |x0: f64, x1: f64| {
        let mut m = rect(x0, x1);
        for p in &mut m.positions {
            let (u, v) = (p.x as f64, p.y as f64);
            *p = Vec3::new((u * cos - v * sin) as f32, (u * sin + v * cos) as f32, 0.0);
        }
        m
    };
    let mut b = SceneBuilder::new();
    b.add_mesh("left", mesh(-HALF, SLIT_A), Bsdf::default(), None);
    b.add_mesh("right", mesh(SLIT_B, HALF), Bsdf::default(), None);
    Scene::new(b.build()).unwrap()
}

#[test]
fn exit_points_follow_the_beam_over_an_oblique_slit() {
    // The slit of the first test turned by 30° on the sheet: the screen-aligned box of its
    // sides is nearly the whole search square, where most proposals land on the sheet; the box
    // along the slit is as tight as the aligned slit's, and the law must not change with it.
    let angle = 30f64.to_radians();
    let scene = turned_slit_scene(angle);
    let settings = FsdSettings::default();
    let radius = settings.search_radius_sigmas * settings.beam_sigma_wavelengths * LAMBDA;
    let mut scratch = FsdRegionScratch::new();
    let mut rng = SampleStream::new(7, 0, 0);
    FsdEvent::at(
        &scene,
        &settings,
        LAMBDA,
        DVec3::ZERO,
        DVec3::NEG_Z,
        &mut scratch,
        &mut rng,
    )
    .expect("the slit is within reach");
    let (_, boxed, axes) = fsd_last_opening(&mut scratch, radius);
    let (lo, hi) = boxed.expect("a box");
    assert_ne!(axes, FsdBoxAxes::SCREEN, "the box along the slit");
    let across = (hi - lo).min_element();
    assert!(
        (across - (SLIT_B - SLIT_A)).abs() < 1e-3,
        "box {lo} {hi} (axes {axes:?}) is not the slit's width across"
    );
    exit_points_follow_the_beam(
        &scene,
        DVec3::ZERO,
        [SLIT_A, SLIT_B, -radius, radius],
        (8, 12),
        angle,
        (0.0, 0.0),
    );
}

#[test]
fn exit_points_follow_the_beam_over_two_slits() {
    // Slits x ∈ [−10, −6] and [30, 34] around a bar the light hits: one box holds both, and
    // the far slit's beam is 4× weaker than the near one's; cells on the bar expect nothing.
    let mut b = SceneBuilder::new();
    b.add_mesh("left", rect(-HALF, -10.0), Bsdf::default(), None);
    b.add_mesh("bar", rect(-6.0, 30.0), Bsdf::default(), None);
    b.add_mesh("right", rect(34.0, HALF), Bsdf::default(), None);
    let scene = Scene::new(b.build()).unwrap();
    let radius = FsdSettings::default().search_radius_sigmas
        * FsdSettings::default().beam_sigma_wavelengths
        * LAMBDA;
    // Cells of 1λ across x ∈ [−10, 34]: the slits' sides fall on cell borders.
    exit_points_follow_the_beam(
        &scene,
        DVec3::ZERO,
        [-10.0, 34.0, -radius, radius],
        (44, 12),
        0.0,
        (-6.0, 30.0),
    );
}

#[test]
fn fig8_double_slit_exit_points_rarely_fall_back() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/fsd/fig8-double-slit.xml");
    let scene = Scene::new(mitsuba::load_scene(&root, &[]).unwrap()).unwrap();
    let settings = FsdSettings::default();
    let lambda = 550e-9;
    // The 0.1° spot's footprint on the screen plane (scenes/fsd/make_scenes.py): 14 µm around
    // the slits, light along +x.
    let (screen_x, footprint) = (0.00275, 14e-6);
    let mut scratch = FsdRegionScratch::new();
    let (mut events, mut fallbacks) = (0, 0);
    for i in 0..2000u64 {
        let mut rng = SampleStream::new(3, 2, i);
        let (r, a) = (
            footprint * rng.next_f64().sqrt(),
            std::f64::consts::TAU * rng.next_f64(),
        );
        let p = DVec3::new(screen_x, r * a.cos(), r * a.sin());
        let Some(event) = FsdEvent::at(
            &scene,
            &settings,
            lambda,
            p,
            DVec3::X,
            &mut scratch,
            &mut rng,
        ) else {
            continue;
        };
        events += 1;
        let c = event.exit_point(&scene, &mut scratch, &mut rng, FALLBACK, &mut 0);
        if c == FALLBACK {
            fallbacks += 1;
        } else {
            assert!(
                (c.x - screen_x).abs() < 1e-12,
                "exit point off the screen plane: {c}"
            );
        }
    }
    // Hits on the screen's bar or beside the slits all build a lobe (hits in a slit are not
    // hits: those rays pass).
    assert!(events > 1500, "{events} events");
    let rate = fallbacks as f64 / events as f64;
    eprintln!("{events} events, {fallbacks} fallbacks");
    assert!(
        rate < 0.1,
        "{:.1} % of the exit points fell back",
        100.0 * rate
    );
}
