//! BDPT's `light_reuse` (docs/transport.md §3, "Light-subpath reuse"): consecutive samples of a
//! pixel share one light subpath.
//!
//! - Reproducible: the same film for 1 and 2 threads, and a render split into sample ranges
//!   that cut a group in two merges into the film of the whole render (the shared subpath is a
//!   pure function of its group).
//! - `light_reuse` 1 is the plain estimator, bitwise.
//! - The parameter is checked: 0 is refused, and the light tracer (whose samples are nothing but
//!   their light subpaths) does not take it.
//!
//! That shared subpaths estimate the right irradiance is checked against an independent
//! reference, the emitted power, in `transport_energy.rs` (flux through a closed box).

mod common;

use babinet::render::{render, RenderOptions};
use babinet::scene::{mitsuba, Scene};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

const LAMBDA: f64 = 1e-6;
static FILES: AtomicUsize = AtomicUsize::new(0);

/// A 400λ sheet with a 40λ square hole in z = 0 (two-sided diffuse, albedo 0.5), lit by a
/// 3° spot 3000λ before it; an irradiance plane 2000λ behind it. `reuse`: the integrator's
/// `light_reuse` element, if any.
fn xml(integrator: &str, reuse: Option<&str>) -> String {
    let h = 200.0 * LAMBDA;
    let a = 20.0 * LAMBDA;
    let reuse = reuse.map_or(String::new(), |r| {
        format!(r#"<integer name="light_reuse" value="{r}"/>"#)
    });
    let ply = common::sheet_with_hole_ply([-h, -a, a, h]);
    // Tests run in parallel: each scene gets a file of its own (rewriting a shared one while
    // another test parses it fails).
    let n = FILES.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("babinet-light-reuse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("screen-{n}.ply"));
    std::fs::write(&path, ply).unwrap();
    format!(
        r#"<scene version="3.0.0">
  <integrator type="{integrator}"><integer name="max_depth" value="4"/>{reuse}</integrator>
  <emitter type="spot">
    <transform name="to_world"><lookat origin="0,0,{lz:e}" target="0,0,0" up="0,1,0"/></transform>
    <spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum>
    <float name="cutoff_angle" value="3"/><float name="beam_width" value="3"/>
  </emitter>
  <shape type="ply"><string name="filename" value="{ply}"/>
    <bsdf type="twosided"><bsdf type="diffuse"><float name="reflectance" value="0.5"/></bsdf></bsdf></shape>
  <sensor type="irradianceplane">
    <transform name="to_world"><scale x="{s:e}" y="{s:e}"/><lookat origin="0,0,{sz:e}" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="12"/><integer name="height" value="12"/><string name="wavelength" value="1000nm"/></film>
  </sensor>
</scene>"#,
        lz = -3000.0 * LAMBDA,
        ply = path.display(),
        s = 400.0 * LAMBDA,
        sz = 2000.0 * LAMBDA,
    )
}

fn load(xml: &str) -> babinet::error::Result<Scene> {
    let dir = std::env::temp_dir().join(format!("babinet-light-reuse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let desc = mitsuba::load_scene_str(xml, &dir.join("scene.xml"), &[])?;
    Scene::new(desc)
}

fn film(scene: &Scene, spp: u32, first: u64, threads: usize) -> babinet::film::Film {
    render(
        scene,
        0,
        &RenderOptions {
            spp: Some(spp),
            seed: Some(11),
            threads,
            first_sample: first,
        },
        &AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap()
    .film
}

fn bits(f: &babinet::film::Film) -> Vec<u64> {
    f.sums().iter().map(|v| v.to_bits()).collect()
}

#[test]
fn shared_light_subpaths_do_not_depend_on_threads_or_sample_ranges() {
    let scene = load(&xml("bdpt", Some("4"))).unwrap();
    let one = film(&scene, 12, 0, 1);
    let two = film(&scene, 12, 0, 2);
    assert_eq!(bits(&one), bits(&two), "film depends on the thread count");
    // Samples 0..6 and 6..12: the group of samples 4..7 is cut in two.
    let mut a = film(&scene, 6, 0, 2);
    a.merge(&film(&scene, 6, 6, 1));
    for (x, y) in a.means().iter().zip(one.means()) {
        assert!(
            (x - y).abs() <= 1e-12 * y.abs().max(1e-30),
            "split render {x:e} vs whole {y:e}"
        );
    }
    // Sharing changes the estimate (else the test would not see the groups at all).
    let own = film(&load(&xml("bdpt", None)).unwrap(), 12, 0, 2);
    assert_ne!(bits(&own), bits(&one));
    assert!(one.means().iter().any(|&v| v > 0.0));
}

#[test]
fn light_reuse_one_is_the_plain_estimator() {
    let plain = film(&load(&xml("bdpt", None)).unwrap(), 8, 0, 2);
    let one = film(&load(&xml("bdpt", Some("1"))).unwrap(), 8, 0, 2);
    assert_eq!(bits(&plain), bits(&one));
}

#[test]
fn light_reuse_is_checked() {
    let Err(zero) = load(&xml("bdpt", Some("0"))) else {
        panic!("light_reuse 0 was accepted");
    };
    let msg = zero.to_string();
    assert!(msg.contains("light_reuse"), "{msg}");
    let Err(ptracer) = load(&xml("ptracer", Some("4"))) else {
        panic!("the light tracer took light_reuse");
    };
    let msg = ptracer.to_string();
    assert!(msg.contains("unknown parameter 'light_reuse'"), "{msg}");
}
