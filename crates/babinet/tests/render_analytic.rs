//! Renderer against closed forms: the furnace (a closed diffuse emitter of albedo ρ and radiance
//! Le has radiance Le/(1−ρ) everywhere inside), a point light's irradiance I·cosθ/r² on a plane,
//! a disk light's on-axis irradiance π·L·a²/(h²+a²), and thread-count independence.

mod common;

use babinet::emitters::Emitter;
use babinet::optics::bsdf::Bsdf;
use babinet::render::{render, RenderOptions};
use babinet::scene::{IntegratorDesc, Scene, SceneBuilder};
use babinet::sensors::{Measure, SamplerDesc};
use babinet::spectrum::{SensorResponse, Spectrum};
use glam::DVec3;
use std::sync::atomic::AtomicBool;

const MONO_500NM: SensorResponse = SensorResponse::Monochrome { wavelength: 500e-9 };

fn run(scene: &Scene, spp: u32, threads: usize, seed: u64) -> babinet::render::RenderOutput {
    let opts = RenderOptions {
        spp: Some(spp),
        seed: Some(seed),
        threads,
        first_sample: 0,
    };
    render(scene, 0, &opts, &AtomicBool::new(false), &|_, _| {}).expect("render")
}

fn furnace(albedo: f64, le: f64, response: SensorResponse) -> Scene {
    let mut b = SceneBuilder::new();
    let mut sphere = common::sphere(1.0, 32);
    sphere.flip(); // normals inward: the inside is the emitting, reflecting side
    b.add_mesh(
        "enclosure",
        sphere,
        Bsdf::Diffuse {
            reflectance: Spectrum::uniform(albedo).unwrap(),
        },
        Some(Spectrum::uniform(le).unwrap()),
    );
    b.add_perspective(
        DVec3::new(0.1, -0.2, 0.05),
        DVec3::new(0.5, 0.3, -0.2),
        DVec3::Z,
        90.0,
        (16, 16),
        response,
        Measure::Radiance,
        SamplerDesc {
            sample_count: 64,
            seed: 0,
        },
    );
    b.integrator(IntegratorDesc {
        max_depth: -1,
        rr_depth: 5,
        hide_emitters: false,
        ..IntegratorDesc::default()
    });
    Scene::new(b.build()).unwrap()
}

/// Mean and standard error of the per-pixel means of channel `c`.
fn mean_and_sem(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let m = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

#[test]
fn furnace_closed_diffuse_sphere() {
    for albedo in [0.5, 0.8] {
        let le = 0.7;
        let scene = furnace(albedo, le, MONO_500NM);
        let out = run(&scene, 128, 0, 1);
        let (m, sem) = mean_and_sem(&out.film.means());
        let expected = le / (1.0 - albedo);
        let rel = (m - expected).abs() / expected;
        assert!(
            rel < 0.01 && (m - expected).abs() < 4.0 * sem + 1e-12,
            "ρ={albedo}: {m} ± {sem} vs {expected}"
        );
    }
}

#[test]
fn furnace_rgb_film_luminance() {
    // A uniform spectrum's luminance is its value (Y = ∫ L ȳ / ∫ ȳ), however λ was sampled.
    let (albedo, le) = (0.6, 1.0);
    let scene = furnace(albedo, le, SensorResponse::Rgb);
    let out = run(&scene, 128, 0, 2);
    let y: Vec<f64> = out.film.means().chunks(3).map(|c| c[1]).collect();
    let (m, sem) = mean_and_sem(&y);
    let expected = le / (1.0 - albedo);
    assert!(
        (m - expected).abs() / expected < 0.01,
        "Y = {m} ± {sem}, expected {expected}"
    );
}

#[test]
fn point_light_irradiance_on_plane() {
    let (intensity, h) = (3.0, 1.5);
    let light = DVec3::new(0.3, -0.2, h);
    let mut b = SceneBuilder::new();
    b.add_mesh("floor", common::rectangle(50.0, 0.0), Bsdf::default(), None);
    b.add_emitter(Emitter::Point {
        position: light,
        intensity: Spectrum::uniform(intensity).unwrap(),
    });
    let cam = DVec3::new(0.0, 0.0, 1.0);
    let fov = 60.0;
    let res = 48u32;
    b.add_perspective(
        cam,
        DVec3::ZERO,
        DVec3::Y,
        fov,
        (res, res),
        MONO_500NM,
        Measure::Irradiance,
        SamplerDesc {
            sample_count: 4,
            seed: 0,
        },
    );
    let scene = Scene::new(b.build()).unwrap();
    let out = run(&scene, 32, 0, 3);
    let img = out.film.means();
    // Pixel centres, from Mitsuba's camera conventions written out independently: looking down
    // −z with up +y, image x runs toward −x world... lookat gives left = up × dir = y × (−z) = −x,
    // and image column 0 looks toward camera +x (= world −x).
    let t = (0.5 * f64::to_radians(fov)).tan();
    let mut worst: f64 = 0.0;
    for j in 0..res {
        for i in 0..res {
            let sx = (1.0 - 2.0 * (i as f64 + 0.5) / res as f64) * t;
            let sy = (1.0 - 2.0 * (j as f64 + 0.5) / res as f64) * t;
            let p = DVec3::new(-sx * cam.z, sy * cam.z, 0.0);
            let d = light - p;
            let expected = intensity * (d.z / d.length()) / d.length_squared();
            let got = img[(j * res + i) as usize];
            worst = worst.max((got - expected).abs() / expected);
        }
    }
    // The pixel-footprint average differs from the centre value by O((Δx/h)²) ≈ 1e-4; the
    // jitter noise of 32 samples across a 2.4 cm pixel is ≈ 0.2 %.
    assert!(worst < 0.01, "worst relative error {worst}");
}

#[test]
fn disk_light_on_axis_irradiance() {
    // E = π L a² / (h² + a²) for a uniform Lambertian disk of radius a at height h (on axis).
    let (radiance, a, h) = (2.0, 0.5, 1.0);
    let mut b = SceneBuilder::new();
    b.add_mesh("floor", common::rectangle(0.05, 0.0), Bsdf::default(), None);
    let n = 256;
    b.add_mesh(
        "light",
        common::disk_facing_down(a, h, n),
        Bsdf::default(),
        Some(Spectrum::uniform(radiance).unwrap()),
    );
    b.add_perspective(
        DVec3::new(0.0, 0.0, 0.5),
        DVec3::ZERO,
        DVec3::Y,
        2.0,
        (4, 4),
        MONO_500NM,
        Measure::Irradiance,
        SamplerDesc {
            sample_count: 1,
            seed: 0,
        },
    );
    let scene = Scene::new(b.build()).unwrap();
    let out = run(&scene, 4096, 0, 4);
    let (m, sem) = mean_and_sem(&out.film.means());
    // The inscribed n-gon has area (n/2)·a²·sin(2π/n) instead of π a².
    let polygon_area = 0.5 * n as f64 * a * a * (std::f64::consts::TAU / n as f64).sin();
    let a_eff2 = polygon_area / std::f64::consts::PI;
    let expected = std::f64::consts::PI * radiance * a_eff2 / (h * h + a_eff2);
    assert!(
        (m - expected).abs() / expected < 0.01,
        "E = {m} ± {sem}, expected {expected}"
    );
}

#[test]
fn identical_for_one_and_two_threads() {
    let scene = furnace(0.7, 1.0, SensorResponse::Rgb);
    let a = run(&scene, 8, 1, 11);
    let b = run(&scene, 8, 2, 11);
    assert_eq!(
        a.film
            .sums()
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>(),
        b.film
            .sums()
            .iter()
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    );
    let c = run(&scene, 8, 2, 12);
    assert_ne!(
        a.film.sums(),
        c.film.sums(),
        "a different seed must change the image"
    );
}

#[test]
fn sample_ranges_merge_to_the_full_render() {
    let scene = furnace(0.5, 1.0, MONO_500NM);
    let full = run(&scene, 8, 2, 5);
    let opts = |first| RenderOptions {
        spp: Some(4),
        seed: Some(5),
        threads: 2,
        first_sample: first,
    };
    let mut a = render(&scene, 0, &opts(0), &AtomicBool::new(false), &|_, _| {})
        .unwrap()
        .film;
    let b = render(&scene, 0, &opts(4), &AtomicBool::new(false), &|_, _| {})
        .unwrap()
        .film;
    a.merge(&b);
    for (x, y) in a.means().iter().zip(full.film.means()) {
        assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0));
    }
}

#[test]
fn cancelled_render_keeps_what_it_has() {
    let scene = furnace(0.5, 1.0, MONO_500NM);
    let cancel = AtomicBool::new(true);
    let out = render(
        &scene,
        0,
        &RenderOptions {
            spp: Some(4),
            ..Default::default()
        },
        &cancel,
        &|_, _| {},
    )
    .unwrap();
    assert!(out.interrupted);
    assert_eq!(out.film.min_samples(), 0);
}
