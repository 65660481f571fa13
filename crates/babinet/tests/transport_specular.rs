//! Light that reaches an irradiance sensor by a specular bounce from a point-like source (a spot
//! seen in a mirror): no connection can end such a path — the mirror's Dirac lobe has no finite
//! value toward a sampled sensor point, and a camera subpath that meets the mirror must then hit
//! the spot's exact position — so it needs strategy t = 0, the light subpath landing on the
//! sensor. Without it BDPT and the light tracer rendered these sensors black, with no error.
//!
//! References: the mirror image of the spot (I·cos θ/r² from the image source, a closed form),
//! the path tracer for an area light (it reaches the light through the mirror by itself), and
//! the light tracer for BDPT's MIS between t = 0 and a connection after a diffuse bounce.

use babinet::render::{render, RenderOptions};
use babinet::scene::mitsuba::load_scene_str;
use babinet::scene::Scene;
use glam::DVec3;
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// Film side of every sensor here (pixels of 2/16 m on the 2 m wall).
const RES: usize = 16;

/// The mirror (a perfect conductor, 0.6 m square, normal (1, 0, 1)/√2) at the origin reflects
/// light going down −z into +x, onto the wall x = 1 (2 m square, facing −x) that carries the
/// sensor. `light` is the emitter XML; `extra` more shapes (or a virtual plane sensor, then
/// `wall_sensor` false). Paths of exactly `max_depth` segments are the length limit's: the light
/// subpath's last vertex stores no continuation, so t = 0 must trace it apart.
fn mirror_scene(
    integrator: &str,
    max_depth: u32,
    light: &str,
    extra: &str,
    wall_sensor: bool,
) -> Scene {
    let sensor = format!(
        r#"<sensor type="irradiancemeter">
      <film type="hdrfilm"><integer name="width" value="{RES}"/><integer name="height" value="{RES}"/>
        <string name="wavelength" value="550nm"/></film>
      <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
    </sensor>"#
    );
    let xml = format!(
        r#"<scene version="3.0.0">
  <integrator type="{integrator}"><integer name="max_depth" value="{max_depth}"/></integrator>
  {light}
  <shape type="rectangle" id="mirror">
    <transform name="to_world"><scale value="0.3"/><rotate y="1" angle="45"/></transform>
    <bsdf type="conductor"/>
  </shape>
  <shape type="rectangle" id="wall">
    <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1"/></transform>
    <bsdf type="diffuse"><float name="reflectance" value="0.5"/></bsdf>
    {}
  </shape>
  {extra}
</scene>"#,
        if wall_sensor { sensor.as_str() } else { "" }
    );
    load_scene_str(&xml, Path::new("mirror.xml"), &[])
        .and_then(Scene::new)
        .expect("mirror scene")
}

/// A spot at (0, 0, 1) aimed down at the mirror, cone half-angle 10° (all of it on the mirror):
/// intensity 1 W/sr inside the cone.
const SPOT: &str = r#"<emitter type="spot">
    <transform name="to_world"><lookat origin="0, 0, 1" target="0, 0, 0" up="0, 1, 0"/></transform>
    <float name="cutoff_angle" value="10"/><float name="beam_width" value="10"/>
    <spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum>
  </emitter>"#;

fn means(scene: &Scene, spp: u32, seed: u64) -> Vec<f64> {
    let opts = RenderOptions {
        spp: Some(spp),
        seed: Some(seed),
        threads: 2,
        first_sample: 0,
    };
    let out = render(scene, 0, &opts, &AtomicBool::new(false), &|_, _| {}).expect("render");
    assert!(!out.interrupted);
    out.film.means()
}

/// World point at the centre of pixel (col, row) of the wall's film: columns along world +z,
/// rows down world y (a `rectangle` seen from its front, docs/scene-format.md).
fn wall_pixel_centre(col: usize, row: usize) -> DVec3 {
    let h = 2.0 / RES as f64;
    DVec3::new(
        1.0,
        1.0 - (row as f64 + 0.5) * h,
        -1.0 + (col as f64 + 0.5) * h,
    )
}

/// Irradiance of the spot's mirror image at (−1, 0, 0) on the wall x = 1: I·cos θ/r².
fn image_irradiance(x: DVec3) -> f64 {
    let d = x - DVec3::new(-1.0, 0.0, 0.0);
    let r = d.length();
    (d.x / r) / (r * r)
}

/// The four central pixels: well inside the reflected cone (10° about +x from the image source:
/// radius 0.35 m on the wall), where a pixel's mean is its centre's value to 0.2 %.
fn inner_pixels() -> Vec<(usize, usize)> {
    let mut v = Vec::new();
    for row in 0..RES {
        for col in 0..RES {
            let c = wall_pixel_centre(col, row);
            if (c.y * c.y + c.z * c.z).sqrt() < 0.1 {
                v.push((col, row));
            }
        }
    }
    v
}

#[test]
fn a_spot_seen_in_a_mirror_lights_the_sensor_like_its_image() {
    let inner = inner_pixels();
    assert_eq!(inner.len(), 4, "the four central pixels");
    // Spot, mirror, sensor: 2 segments, the length limit at max_depth 2.
    for (integrator, max_depth) in [("bdpt", 2), ("bdpt", 4), ("ptracer", 2), ("ptracer", 4)] {
        let scene = mirror_scene(integrator, max_depth, SPOT, "", true);
        let m = means(&scene, 2048, 1);
        let integrator = format!("{integrator} (max_depth {max_depth})");
        for &(col, row) in &inner {
            let got = m[row * RES + col];
            let want = image_irradiance(wall_pixel_centre(col, row));
            assert!(
                (got / want - 1.0).abs() < 0.015,
                "{integrator} pixel ({col}, {row}): {got} against the image's {want}"
            );
        }
        // All the spot's power lands on the wall: Σ E·|P| = I·2π(1 − cos 10°).
        let pixel_area = (2.0 / RES as f64).powi(2);
        let flux: f64 = m.iter().sum::<f64>() * pixel_area;
        let power = std::f64::consts::TAU * (1.0 - 10f64.to_radians().cos());
        assert!(
            (flux / power - 1.0).abs() < 0.01,
            "{integrator}: flux {flux} against the spot's {power}"
        );
    }
}

#[test]
fn a_virtual_plane_across_the_reflected_beam_reads_it_too() {
    // The same wall without a sensor; a virtual plane at x = 0.5 facing the mirror (−x) — it is
    // not geometry, the light crosses it on its way to the wall.
    let plane = format!(
        r#"<sensor type="irradianceplane">
    <transform name="to_world"><rotate y="1" angle="-90"/><translate x="0.5"/></transform>
    <film type="hdrfilm"><integer name="width" value="{RES}"/><integer name="height" value="{RES}"/>
      <string name="wavelength" value="550nm"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>"#
    );
    for (integrator, max_depth) in [("bdpt", 2), ("bdpt", 4), ("ptracer", 2), ("ptracer", 4)] {
        let scene = mirror_scene(integrator, max_depth, SPOT, &plane, false);
        let m = means(&scene, 2048, 2);
        let integrator = format!("{integrator} (max_depth {max_depth})");
        // The plane's pixel centres, as the wall's but at x = 0.5 (image source 1.5 m away).
        let h = 2.0 / RES as f64;
        for (col, row) in [(7, 7), (8, 8), (7, 8), (8, 7)] {
            let c = DVec3::new(
                0.5,
                1.0 - (row as f64 + 0.5) * h,
                -1.0 + (col as f64 + 0.5) * h,
            );
            let d = c - DVec3::new(-1.0, 0.0, 0.0);
            let want = (d.x / d.length()) / d.length_squared();
            let got = m[row * RES + col];
            assert!(
                (got / want - 1.0).abs() < 0.015,
                "{integrator} pixel ({col}, {row}): {got} against the image's {want}"
            );
        }
    }
}

/// An area light seen in the mirror: the path tracer finds it on its own (its sensor rays
/// reflect into the light), BDPT weighs that strategy (s = 0) against t = 0, and the light
/// tracer has t = 0 alone. A wrong normalisation of t = 0's splats would part them.
#[test]
fn bdpt_through_a_mirror_matches_the_path_tracer_for_an_area_light() {
    // A 0.25 m disk at z = 1 facing down: it lights the wall directly and through the mirror.
    let area = r#"<shape type="disk">
    <transform name="to_world"><scale value="0.25"/><rotate x="1" angle="180"/><translate z="1"/></transform>
    <emitter type="area"><spectrum name="radiance" value="2"/></emitter>
  </shape>"#;
    // Disk, mirror, sensor at the length limit (max_depth 2).
    let bdpt = means(&mirror_scene("bdpt", 2, area, "", true), 512, 3);
    let light = means(&mirror_scene("ptracer", 2, area, "", true), 512, 4);
    let path = means(&mirror_scene("path", 2, area, "", true), 4096, 5);
    // The central 4 × 4 pixels, where the mirror image adds ≈ half of the irradiance.
    let centre = |m: &[f64]| -> f64 {
        (6..10)
            .flat_map(|row| (6..10).map(move |col| m[row * RES + col]))
            .sum()
    };
    let reference = centre(&path);
    for (name, m) in [("bdpt", &bdpt), ("ptracer", &light)] {
        let got = centre(m);
        assert!(
            (got / reference - 1.0).abs() < 0.03,
            "{name} {got} against the path tracer's {reference}"
        );
        let (total, total_ref): (f64, f64) = (m.iter().sum(), path.iter().sum());
        assert!(
            (total / total_ref - 1.0).abs() < 0.015,
            "{name} wall {total} against the path tracer's {total_ref}"
        );
    }
}

/// A diffuse ceiling lit by the spot, seen by the wall through the mirror: such paths come
/// from a connection after the ceiling (s = 1: the camera subpath reflects off the mirror onto
/// the ceiling and connects to the spot) and from t = 0; BDPT must agree with the light tracer,
/// where t = 0 is alone. At max_depth 3 they are the longest paths (spot, ceiling, mirror,
/// sensor): the light subpath's last vertex is the mirror, whose continuation t = 0 traces
/// apart — without it BDPT gave t = 0 a share of these paths it never delivered (a reviewer's
/// probe: −8 % on a similar scene, against the path tracer).
#[test]
fn bdpt_and_the_light_tracer_agree_on_a_ceiling_seen_in_the_mirror() {
    // The spot at (−0.5, 0, 0) points up at the ceiling (z = 0.8, facing down, x ∈ [−0.8, 0.2]);
    // its 8° cone misses the mirror (x ≥ −0.21).
    let spot = r#"<emitter type="spot">
    <transform name="to_world"><lookat origin="-0.5, 0, 0" target="-0.5, 0, 0.8" up="0, 1, 0"/></transform>
    <float name="cutoff_angle" value="8"/><float name="beam_width" value="8"/>
    <spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum>
  </emitter>"#;
    let ceiling = r#"<shape type="rectangle">
    <transform name="to_world"><scale x="0.5" y="0.6"/><rotate x="1" angle="180"/><translate x="-0.3" z="0.8"/></transform>
    <bsdf type="diffuse"><float name="reflectance" value="0.8"/></bsdf>
  </shape>"#;
    for max_depth in [3, 5] {
        let bdpt = means(
            &mirror_scene("bdpt", max_depth, spot, ceiling, true),
            1024,
            5,
        );
        let light = means(
            &mirror_scene("ptracer", max_depth, spot, ceiling, true),
            1024,
            6,
        );
        let (b, l): (f64, f64) = (bdpt.iter().sum(), light.iter().sum());
        // The wall sees the ceiling directly too (≈ 0.33 of the ≈ 0.42 here).
        assert!(l > 0.4, "max_depth {max_depth}: light tracer {l}");
        assert!(
            (b / l - 1.0).abs() < 0.015,
            "max_depth {max_depth}: BDPT {b} against the light tracer's {l}"
        );
    }
}

/// The path tracer cannot sample these paths at all; it says so instead of rendering a dark
/// sensor silently, and only where it applies.
#[test]
fn the_path_tracer_names_what_it_misses() {
    let path = mirror_scene("path", 4, SPOT, "", true);
    let caveats = babinet::render::caveats(&path);
    assert_eq!(caveats.len(), 1, "{caveats:?}");
    assert!(
        caveats[0].contains("'mirror'") && caveats[0].contains("bdpt or ptracer"),
        "{caveats:?}"
    );
    assert!(babinet::render::caveats(&mirror_scene("bdpt", 4, SPOT, "", true)).is_empty());
    // An area light is found through the mirror by the path tracer itself.
    let area = r#"<shape type="disk">
    <transform name="to_world"><scale value="0.25"/><rotate x="1" angle="180"/><translate z="1"/></transform>
    <emitter type="area"><spectrum name="radiance" value="2"/></emitter>
  </shape>"#;
    assert!(babinet::render::caveats(&mirror_scene("path", 4, area, "", true)).is_empty());
}

/// A spot through a glass slab (two Dirac vertices in a row) onto a floor sensor: at normal
/// incidence each face passes T = 1 − ((n − 1)/(n + 1))² and the slab moves the spot's
/// paraxial image by t(1 − 1/n) toward it, so the floor's central irradiance is
/// I·T²/(d − t + t/n)² and the flux P·T² (light reflected inside the slab needs two more
/// segments than max_depth 3 allows, and within the 10° cone T changes by < 0.1 %).
#[test]
fn a_spot_through_a_glass_slab_lights_the_floor_like_its_image() {
    let (n, d, t) = (1.5f64, 2.0f64, 0.2f64);
    let transmit = 1.0 - ((n - 1.0) / (n + 1.0)).powi(2);
    for (integrator, max_depth) in [("bdpt", 3), ("ptracer", 3), ("bdpt", 5)] {
        // Floor (1 m square, facing +z) under a 1.2 × 1.2 × 0.2 m slab at z = 0.9 … 1.1; the
        // spot 2 m up, aimed down.
        let xml = format!(
            r#"<scene version="3.0.0">
  <integrator type="{integrator}"><integer name="max_depth" value="{max_depth}"/></integrator>
  <emitter type="spot">
    <transform name="to_world"><lookat origin="0, 0, {d}" target="0, 0, 0" up="0, 1, 0"/></transform>
    <float name="cutoff_angle" value="10"/><float name="beam_width" value="10"/>
    <spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum>
  </emitter>
  <shape type="cube">
    <transform name="to_world"><scale x="0.6" y="0.6" z="{h}"/><translate z="1"/></transform>
    <bsdf type="dielectric"><float name="int_ior" value="{n}"/><float name="ext_ior" value="1"/></bsdf>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.5"/></transform>
    <bsdf type="diffuse"><float name="reflectance" value="0.5"/></bsdf>
    <sensor type="irradiancemeter">
      <film type="hdrfilm"><integer name="width" value="{RES}"/><integer name="height" value="{RES}"/>
        <string name="wavelength" value="550nm"/></film>
      <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
    </sensor>
  </shape>
</scene>"#,
            h = t / 2.0
        );
        let scene = load_scene_str(&xml, Path::new("slab.xml"), &[])
            .and_then(Scene::new)
            .expect("slab scene");
        let m = means(&scene, 2048, 7);
        let label = format!("{integrator} (max_depth {max_depth})");
        let want = transmit * transmit / (d - t + t / n).powi(2);
        let h = RES / 2;
        let centre =
            (m[(h - 1) * RES + h - 1] + m[(h - 1) * RES + h] + m[h * RES + h - 1] + m[h * RES + h])
                / 4.0;
        assert!(
            (centre / want - 1.0).abs() < 0.015,
            "{label}: centre {centre} against the image's {want}"
        );
        let flux = m.iter().sum::<f64>() * (1.0 / RES as f64).powi(2);
        let power = std::f64::consts::TAU * (1.0 - 10f64.to_radians().cos()) * transmit.powi(2);
        assert!(
            (flux / power - 1.0).abs() < 0.005,
            "{label}: flux {flux} against P·T² = {power}"
        );
    }
}
