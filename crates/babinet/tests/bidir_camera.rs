//! The bidirectional integrators through a pinhole camera against the path tracer: an area
//! emitter seen directly and the light it throws on a diffuse floor. BDPT must give the emitter
//! its full weight from the camera ray that hits it (it does not evaluate strategy (1, 1), the
//! emitter point connected to the pinhole), and the light tracer's own (1, 1) splat must divide
//! by the emitter point's density — both were wrong for small emitters (BDPT rendered them
//! black, the light tracer 1/(area × lights) too bright).

use babinet::render::{render, RenderOptions};
use babinet::scene::mitsuba::load_scene_str;
use babinet::scene::Scene;
use std::path::Path;
use std::sync::atomic::AtomicBool;

fn scene(integrator: &str, hide: bool) -> Scene {
    let xml = format!(
        r#"<scene version="3.0.0">
  <integrator type="{integrator}">
    <integer name="max_depth" value="3"/>
    <boolean name="hide_emitters" value="{hide}"/>
  </integrator>
  <sensor type="perspective">
    <float name="fov" value="50"/>
    <transform name="to_world"><lookat origin="0,1,-3" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="24"/>
      <string name="wavelength" value="550nm"/></film>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
  </sensor>
  <!-- A 0.4 m square emitter facing the camera and the floor, 0.8 m up. -->
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.2"/><rotate x="1" angle="160"/><translate y="0.8"/></transform>
    <emitter type="area"><spectrum name="radiance" value="5"/></emitter>
  </shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><float name="reflectance" value="0.5"/></bsdf>
  </shape>
</scene>"#
    );
    load_scene_str(&xml, Path::new("camera.xml"), &[])
        .and_then(Scene::new)
        .unwrap()
}

fn image(s: &Scene, spp: u32) -> Vec<f64> {
    let opts = RenderOptions {
        spp: Some(spp),
        seed: Some(2),
        threads: 0,
        first_sample: 0,
    };
    render(s, 0, &opts, &AtomicBool::new(false), &|_, _| {})
        .expect("render")
        .film
        .means()
}

#[test]
fn pinhole_bdpt_and_light_tracer_agree_with_the_path_tracer() {
    let reference = image(&scene("path", false), 1024);
    let total = |v: &[f64]| v.iter().sum::<f64>();
    // The emitter's own pixels: where the path tracer sees radiance 5·(illuminant at 550 nm).
    let lit: Vec<usize> = (0..reference.len())
        .filter(|&i| reference[i] > 4.0)
        .collect();
    assert!(lit.len() >= 4, "the emitter covers {} pixels", lit.len());
    let mean_on = |v: &[f64]| lit.iter().map(|&i| v[i]).sum::<f64>() / lit.len() as f64;
    for (integrator, spp) in [("bdpt", 256), ("ptracer", 4096)] {
        let img = image(&scene(integrator, false), spp);
        let (a, b) = (total(&img), total(&reference));
        assert!(
            (a / b - 1.0).abs() < 0.03,
            "{integrator}: image sum {a} vs path {b}"
        );
        let (e, r) = (mean_on(&img), mean_on(&reference));
        assert!(
            (e / r - 1.0).abs() < 0.05,
            "{integrator}: emitter pixels {e} vs path {r}"
        );
    }
    // hide_emitters: the emitter's pixels go dark for every integrator; the floor stays lit.
    for integrator in ["path", "bdpt", "ptracer"] {
        let img = image(&scene(integrator, true), 64);
        assert!(
            mean_on(&img) < 0.2,
            "{integrator}: hidden emitter reads {}",
            mean_on(&img)
        );
    }
}

/// Light subpaths on a mesh whose shading normals differ from its faces' (a coarse sphere with
/// interpolated normals) carry the adjoint BSDF's correction |wo·n_s||wi·n_g|/(|wo·n_g||wi·n_s|)
/// (Veach §5.3): without it the light tracer read 7.6 % below the path tracer here, with it
/// the three integrators agree to their noise (≈ 1 %).
#[test]
fn light_subpaths_use_the_adjoint_shading_normal_correction() {
    let scene = |integrator: &str| {
        let xml = format!(
            r#"<scene version="3.0.0">
  <integrator type="{integrator}"><integer name="max_depth" value="2"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,0,4" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="32"/>
      <string name="wavelength" value="550nm"/></film>
  </sensor>
  <shape type="sphere"><integer name="segments" value="6"/>
    <bsdf type="diffuse"><float name="reflectance" value="0.8"/></bsdf></shape>
  <emitter type="point"><point name="position" value="2,2,3"/><spectrum name="intensity" value="10"/></emitter>
</scene>"#
        );
        load_scene_str(&xml, Path::new("sphere.xml"), &[])
            .and_then(Scene::new)
            .unwrap()
    };
    let total = |s: &Scene, spp| image(s, spp).iter().sum::<f64>();
    let reference = total(&scene("path"), 512);
    for (integrator, spp) in [("bdpt", 256), ("ptracer", 4096)] {
        let t = total(&scene(integrator), spp);
        assert!(
            (t / reference - 1.0).abs() < 0.03,
            "{integrator}: {t} vs path {reference}"
        );
    }
}

/// BDPT's camera rays stop at the camera's far clip, as the path tracer's do: an emitter beyond
/// it is not seen directly (it still lights what is nearer).
#[test]
fn bdpt_camera_rays_stop_at_the_far_clip() {
    let scene = |integrator: &str| {
        let xml = format!(
            r#"<scene version="3.0.0">
  <integrator type="{integrator}"><integer name="max_depth" value="1"/></integrator>
  <sensor type="perspective">
    <float name="far_clip" value="2"/>
    <transform name="to_world"><lookat origin="0,0,0" target="0,0,1" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <string name="wavelength" value="550nm"/></film>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world"><scale value="10"/><rotate y="1" angle="180"/><translate z="3"/></transform>
    <emitter type="area"><spectrum name="radiance" value="1"/></emitter>
  </shape>
</scene>"#
        );
        load_scene_str(&xml, Path::new("far.xml"), &[])
            .and_then(Scene::new)
            .unwrap()
    };
    for integrator in ["path", "bdpt"] {
        let img = image(&scene(integrator), 4);
        assert!(
            img.iter().all(|&v| v == 0.0),
            "{integrator}: {:?}",
            &img[..4]
        );
    }
}
