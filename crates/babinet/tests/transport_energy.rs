//! Issue 4 §1, §5: energy bookkeeping of free-space diffraction in light transport, and no bias
//! from the early exit.
//!
//! - **Flux balance.** A hard-edged spot light (power Φ = 2πI(1 − cos θ_c)) 3000λ before a lossless
//!   screen (white two-sided diffuse, a square hole, FSD on), inside a closed box of six virtual
//!   irradiance planes facing inward. Nothing absorbs, nothing comes back, so the flux through
//!   the box, Σ_faces (mean irradiance × area), must equal Φ — with the diffracted power and the
//!   material's share (1 − P_diffracted/P_Ā) together equal to what the screen intercepts. If
//!   FSD added its lobe without taking the material's share, the flux would exceed Φ by the
//!   diffracted power: +0.7 % for BDPT here (measured by disabling the share). Tolerance
//!   0.5 %: three seeds gave −0.07 … +0.23 % (BDPT) and −0.3 … +0.2 % (light tracer).
//!   BDPT with FSD off, the light tracer with FSD on, and BDPT with four samples sharing each
//!   light subpath (`light_reuse`, at 4× the samples) are checked the same way.
//! - **Early exit.** A closed box seen from inside has no diffracting edge (every triangle faces
//!   away from light inside it): BDPT with FSD on and off give bitwise-identical films.

mod common;

use babinet::render::{render, RenderOptions};
use babinet::scene::{mitsuba, Scene};
use std::f64::consts::PI;
use std::sync::atomic::AtomicBool;

const LAMBDA: f64 = 1e-6;

fn load(xml: &str, name: &str, defines: &[(&str, &str)]) -> Scene {
    let dir = std::env::temp_dir().join(format!("babinet-energy-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let defines: Vec<(String, String)> = defines
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    let desc = mitsuba::load_scene_str(xml, &dir.join("scene.xml"), &defines).unwrap();
    Scene::new(desc).unwrap()
}

fn mean(scene: &Scene, spp: u32) -> f64 {
    let out = render(
        scene,
        0,
        &RenderOptions {
            spp: Some(spp),
            ..Default::default()
        },
        &AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap();
    let m = out.film.means();
    m.iter().sum::<f64>() / m.len() as f64
}

/// The screen: a 400λ square sheet in z = 0 with a 40λ square hole, as one welded grid mesh.
fn screen_ply() -> String {
    common::sheet_with_hole_ply([-200.0, -20.0, 20.0, 200.0].map(|c| c * LAMBDA))
}

#[test]
fn flux_through_a_closed_surface_equals_the_emitted_power_with_fsd_on() {
    let dir = std::env::temp_dir().join(format!("babinet-energy-{}-flux", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ply = dir.join("screen.ply");
    std::fs::write(&ply, screen_ply()).unwrap();
    let half = 4000.0 * LAMBDA;
    let intensity = 1.0;
    // A hard-edged spot 3000λ before the screen whose cone covers the hole and the reach of
    // its edges (footprint radius 150λ): the FSD paper's regime (a beam meeting an aperture).
    let distance = 3000.0;
    let cutoff_deg = (150.0f64 / distance).atan().to_degrees();
    // Face centres and inward normals of the enclosing cube; lookat aims local +z inward.
    let faces = [
        ([half, 0.0, 0.0], "0,1,0"),
        ([-half, 0.0, 0.0], "0,1,0"),
        ([0.0, half, 0.0], "1,0,0"),
        ([0.0, -half, 0.0], "1,0,0"),
        ([0.0, 0.0, half], "0,1,0"),
        ([0.0, 0.0, -half], "0,1,0"),
    ];
    let mut flux = [0.0; 4];
    // (integrator, fsd, light_reuse): BDPT with four samples sharing each light subpath too.
    let runs = [
        ("bdpt", "true", 1),
        ("bdpt", "false", 1),
        ("ptracer", "true", 1),
        ("bdpt", "true", 4),
    ];
    for (k, (integrator, fsd, reuse)) in runs.iter().enumerate() {
        for (i, (c, up)) in faces.iter().enumerate() {
            let xml = format!(
                r#"<scene version="3.0.0">
  <integrator type="{integrator}"><integer name="max_depth" value="6"/>{fsdparam}</integrator>
  <emitter type="spot">
    <transform name="to_world"><lookat origin="0,0,{lz:e}" target="0,0,0" up="0,1,0"/></transform>
    <spectrum name="intensity" type="uniform"><float name="value" value="{intensity}"/></spectrum>
    <float name="cutoff_angle" value="{cutoff_deg}"/><float name="beam_width" value="{cutoff_deg}"/>
  </emitter>
  <shape type="ply"><string name="filename" value="{ply}"/>
    <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="1"/></bsdf></bsdf></shape>
  <sensor type="irradianceplane">
    <transform name="to_world"><scale x="{half:e}" y="{half:e}"/><lookat origin="{cx:e},{cy:e},{cz:e}" target="0,0,0" up="{up}"/></transform>
    <film type="hdrfilm"><integer name="width" value="{res}"/><integer name="height" value="{res}"/><string name="wavelength" value="1000nm"/></film>
  </sensor>
</scene>"#,
                lz = -distance * LAMBDA,
                // The face behind the screen gets the direct beam through the hole, a spot of
                // 10⁻⁴ of its area: fine pixels stratify the sensor point over it.
                res = if c[2] > 0.0 { 192 } else { 32 },
                fsdparam = match (*integrator, reuse) {
                    ("bdpt", r) if *r > 1 => format!(
                        "<boolean name=\"fsd\" value=\"{fsd}\"/><integer name=\"light_reuse\" value=\"{r}\"/>"
                    ),
                    _ => format!("<boolean name=\"fsd\" value=\"{fsd}\"/>"),
                },
                ply = ply.display(),
                cx = c[0],
                cy = c[1],
                cz = c[2],
            );
            let scene = load(&xml, &format!("flux-{integrator}-{fsd}-{reuse}-{i}"), &[]);
            // The light tracer splats one sensor point per light subpath: its flux is about 2×
            // noisier per sample than BDPT's (σ ≈ 0.35 % of Φ per run at BDPT's counts over six
            // seeds, against the 0.5 % tolerance). 4× the samples halve that, so the assertion
            // holds with ≈ 3σ margin for any seed, not just the one a change happens to draw.
            // Shared light subpaths: as many distinct ones as plain BDPT traces.
            let boost = if *integrator == "ptracer" { 4 } else { *reuse };
            let spp = boost * if c[2] > 0.0 { 4 } else { 16 };
            flux[k] += mean(&scene, spp) * (2.0 * half) * (2.0 * half);
        }
    }
    // Φ = 2πI(1 − cos θ_c) for a uniform cone.
    let power = 2.0 * PI * intensity * (1.0 - cutoff_deg.to_radians().cos());
    eprintln!("flux {flux:?}, emitted {power:.5}");
    for (f, what) in flux.iter().zip([
        "BDPT, FSD on",
        "BDPT, FSD off",
        "light tracer, FSD on",
        "BDPT, FSD on, light_reuse 4",
    ]) {
        assert!(
            (f / power - 1.0).abs() < 0.005,
            "{what}: flux {f} vs emitted {power}"
        );
    }
}

#[test]
fn a_scene_without_diffracting_edges_renders_identically_with_fsd_on_and_off() {
    // A welded cube seen from inside: every face points away from light inside it, so the
    // FSD early exit fires at every hit.
    let inside = r#"<scene version="3.0.0">
  <default name="fsd" value="true"/>
  <integrator type="bdpt"><integer name="max_depth" value="4"/><boolean name="fsd" value="$fsd"/></integrator>
  <emitter type="point"><point name="position" x="0" y="0" z="0"/><spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum></emitter>
  <shape type="cube">
    <transform name="to_world"><scale value="2e-4"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
  </shape>
  <sensor type="irradianceplane">
    <transform name="to_world"><scale value="1e-4"/><lookat origin="0,0,-1e-4" target="0,0,1" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><string name="wavelength" value="500nm"/></film>
  </sensor>
</scene>"#;
    let render_with = |fsd: &str| {
        let scene = load(inside, &format!("noedge-{fsd}"), &[("fsd", fsd)]);
        render(
            &scene,
            0,
            &RenderOptions {
                spp: Some(16),
                ..Default::default()
            },
            &AtomicBool::new(false),
            &|_, _| {},
        )
        .unwrap()
        .film
    };
    let on = render_with("true");
    let off = render_with("false");
    assert!(on.means().iter().all(|v| *v > 0.0));
    assert_eq!(
        on.sums(),
        off.sums(),
        "FSD on changed a scene without edges"
    );
}
