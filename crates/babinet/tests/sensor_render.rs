//! Plane sensors through `render::render` against closed forms: a virtual irradiance plane above a
//! point light (pixel means of I·cosθ/r²), a shape sensor on a wall under a coaxial disk light
//! (the differential-element-to-parallel-disk view factor), a shape sensor and a virtual plane just
//! in front of the same wall (with interreflections), and both XML syntaxes.

mod common;

use babinet::emitters::Emitter;
use babinet::geometry::Transform;
use babinet::optics::bsdf::Bsdf;
use babinet::render::{render, RenderOptions};
use babinet::scene::mitsuba::load_scene_str;
use babinet::scene::{IntegratorDesc, Scene, SceneBuilder, SceneDescription};
use babinet::sensors::{
    FilmDesc, Measure, PlaneSensor, SamplerDesc, Sensor, SensorDesc, SensorKind,
};
use babinet::spectrum::{SensorResponse, Spectrum};
use glam::{DVec2, DVec3};
use std::path::Path;
use std::sync::atomic::AtomicBool;

const MONO: SensorResponse = SensorResponse::Monochrome { wavelength: 550e-9 };

fn run(scene: &Scene, sensor: usize, spp: u32) -> Vec<f64> {
    let opts = RenderOptions {
        spp: Some(spp),
        seed: Some(3),
        threads: 0,
        first_sample: 0,
    };
    let out = render(scene, sensor, &opts, &AtomicBool::new(false), &|_, _| {}).expect("render");
    assert!(!out.interrupted && out.stats.invalid_samples == 0);
    out.film.means()
}

/// A 1 × 1 virtual irradiance plane at z = 0 facing +z, `n` × `n` pixels at 550 nm (XML).
fn irradiance_plane(n: u32) -> String {
    format!(
        r#"<sensor type="irradianceplane">
        <transform name="to_world"><scale x="0.5" y="0.5"/></transform>
        <film type="hdrfilm"><integer name="width" value="{n}"/><integer name="height" value="{n}"/>
            <string name="wavelength" value="550nm"/></film>
        <sampler type="independent"><integer name="sample_count" value="1"/></sampler>
    </sensor>"#
    )
}

/// Pixel means of sensor 0 of an XML scene.
fn run_xml(xml: &str, spp: u32) -> Vec<f64> {
    let d = load_scene_str(xml, Path::new("inline.xml"), &[]).unwrap();
    run(&Scene::new(d).unwrap(), 0, spp)
}

fn plane_desc(kind: SensorKind, (w, h): (u32, u32), response: SensorResponse) -> SensorDesc {
    SensorDesc {
        id: None,
        kind,
        film: FilmDesc {
            width: w,
            height: h,
            response,
            filter: Default::default(),
            source: Default::default(),
        },
        sampler: SamplerDesc {
            sample_count: 16,
            seed: 0,
        },
        measure: Measure::Irradiance,
    }
}

fn black() -> Bsdf {
    Bsdf::Diffuse {
        reflectance: Spectrum::uniform(0.0).unwrap(),
    }
}

/// Pixel means of `f` over the pixels of `sensor` (k×k midpoint rule per pixel).
fn pixel_means(sensor: &PlaneSensor, k: u32, f: impl Fn(DVec3) -> f64) -> Vec<f64> {
    let (w, h) = sensor.resolution();
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let mut sum = 0.0;
            for a in 0..k {
                for b in 0..k {
                    let u = DVec2::new((a as f64 + 0.5) / k as f64, (b as f64 + 0.5) / k as f64);
                    sum += f(sensor.sample_in_pixel(x, y, u));
                }
            }
            out.push(sum / (k * k) as f64);
        }
    }
    out
}

#[test]
fn virtual_plane_above_point_light_matches_inverse_square_law() {
    let (intensity, h) = (2.5, 0.8);
    let light = DVec3::new(0.2, -0.1, 0.0);
    let mut b = SceneBuilder::new();
    // Something to trace against, far below and black.
    b.add_mesh("floor", common::rectangle(50.0, -10.0), black(), None);
    b.add_emitter(Emitter::Point {
        position: light,
        intensity: Spectrum::uniform(intensity).unwrap(),
    });
    let mut d = b.build();
    // A 1.2 × 0.8 m plane at height h facing down (+z of the local square turned to −z).
    let to_world = Transform::scale(DVec3::new(0.6, 0.4, 1.0))
        .unwrap()
        .followed_by(&Transform::rotate(DVec3::X, 180.0).unwrap())
        .followed_by(&Transform::translate(DVec3::new(0.0, 0.0, h)));
    let kind = SensorKind::VirtualPlane { to_world };
    d.sensors.push(plane_desc(kind.clone(), (6, 4), MONO));
    d.sensors
        .push(plane_desc(kind, (6, 4), SensorResponse::Rgb));
    let scene = Scene::new(d).unwrap();
    let Sensor::Plane(plane) = Sensor::new(&scene.sensors[0], &scene).unwrap() else {
        panic!("plane sensor expected")
    };
    assert!((plane.normal() - DVec3::NEG_Z).length() < 1e-12);
    let expected = pixel_means(&plane, 64, |p| {
        let d = p - light;
        intensity * (d.z / d.length()) / d.length_squared()
    });
    let mono = run(&scene, 0, 2048);
    let rgb = run(&scene, 1, 2048);
    for (i, e) in expected.iter().enumerate() {
        let rel = (mono[i] - e).abs() / e;
        assert!(rel < 0.01, "pixel {i}: {} vs {e}", mono[i]);
        // A uniform spectrum's luminance is its value: Y of the RGB film is the same irradiance.
        let y = rgb[3 * i + 1];
        assert!((y - e).abs() / e < 0.02, "pixel {i}: Y {y} vs {e}");
    }
}

/// Irradiance at a point of a plane at distance ρ from the axis of a parallel disk of radius R
/// and radiance L at height h facing it (view factor of a differential element to a disk).
fn disk_irradiance(l: f64, r: f64, h: f64, rho: f64) -> f64 {
    let (h2, r2, p2) = (h * h, r * r, rho * rho);
    0.5 * std::f64::consts::PI
        * l
        * (1.0 - (h2 + p2 - r2) / ((h2 + p2 + r2).powi(2) - 4.0 * r2 * p2).sqrt())
}

/// A wall (the rectangle [−a, a]² at z = 0, facing +z) under a coaxial disk light facing down.
fn wall_scene(wall_reflectance: f64, extra_panel: bool) -> (SceneDescription, usize) {
    let mut b = SceneBuilder::new();
    let wall = b.add_mesh(
        "wall",
        common::rectangle(1.0, 0.0),
        Bsdf::Diffuse {
            reflectance: Spectrum::uniform(wall_reflectance).unwrap(),
        },
        None,
    );
    b.add_mesh(
        "light",
        common::disk_facing_down(0.5, 1.0, 256),
        black(),
        Some(Spectrum::uniform(1.5).unwrap()),
    );
    if extra_panel {
        // A white panel above the wall, beside the light, facing down: light bounces
        // wall → panel → wall.
        let mut panel = common::disk_facing_down(0.6, 1.2, 64);
        for p in &mut panel.positions {
            p.x += 1.0;
        }
        b.add_mesh(
            "panel",
            panel,
            Bsdf::Diffuse {
                reflectance: Spectrum::uniform(0.8).unwrap(),
            },
            None,
        );
    }
    b.integrator(IntegratorDesc {
        max_depth: -1,
        rr_depth: 5,
        hide_emitters: false,
        ..IntegratorDesc::default()
    });
    (b.build(), wall)
}

#[test]
fn shape_sensor_under_disk_light_matches_view_factor() {
    let (mut d, wall) = wall_scene(0.0, false);
    d.sensors.push(plane_desc(
        SensorKind::ShapeIrradiance { shape: wall },
        (4, 4),
        MONO,
    ));
    let scene = Scene::new(d).unwrap();
    let Sensor::Plane(plane) = Sensor::new(&scene.sensors[0], &scene).unwrap() else {
        panic!()
    };
    assert_eq!(plane.shape(), Some(wall));
    assert!((plane.normal() - DVec3::Z).length() < 1e-9);
    let expected = pixel_means(&plane, 32, |p| {
        disk_irradiance(1.5, 0.5, 1.0, DVec2::new(p.x, p.y).length())
    });
    let got = run(&scene, 0, 4096);
    for (i, e) in expected.iter().enumerate() {
        assert!(
            (got[i] - e).abs() / e < 0.02,
            "pixel {i}: {} vs {e}",
            got[i]
        );
    }
}

#[test]
fn shape_sensor_and_virtual_plane_in_front_agree() {
    let (mut d, wall) = wall_scene(0.5, true);
    d.sensors.push(plane_desc(
        SensorKind::ShapeIrradiance { shape: wall },
        (4, 3),
        MONO,
    ));
    let to_world = Transform::translate(DVec3::new(0.0, 0.0, 1e-4));
    d.sensors.push(plane_desc(
        SensorKind::VirtualPlane { to_world },
        (4, 3),
        MONO,
    ));
    let scene = Scene::new(d).unwrap();
    let on_wall = run(&scene, 0, 2048);
    let in_front = run(&scene, 1, 2048);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    for (i, (a, b)) in on_wall.iter().zip(&in_front).enumerate() {
        assert!((a - b).abs() / a < 0.03, "pixel {i}: wall {a}, plane {b}");
    }
    let (a, b) = (mean(&on_wall), mean(&in_front));
    assert!((a - b).abs() / a < 0.01, "means: wall {a}, plane {b}");
    // Interreflection is there: more than the direct view factor alone.
    let direct = disk_irradiance(1.5, 0.5, 1.0, 0.0);
    assert!(on_wall.iter().any(|&v| v > 0.0) && a > 0.3 * direct);
}

const XML: &str = r#"<scene version="3.0.0">
    <sensor type="irradiancemeter" id="top">
        <string name="shape" value="wall"/>
        <film type="hdrfilm"><integer name="width" value="3"/><integer name="height" value="2"/>
            <string name="wavelength" value="550nm"/></film>
        <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
    </sensor>
    <sensor type="irradianceplane" id="virtual">
        <transform name="to_world"><scale x="0.5" y="0.5"/><translate z="0.3"/></transform>
        <film type="hdrfilm"><integer name="width" value="2"/><integer name="height" value="2"/></film>
    </sensor>
    <shape type="rectangle" id="floor">
        <transform name="to_world"><scale value="0.5"/><translate z="-2"/></transform>
        <sensor type="irradiancemeter"/>
    </shape>
    <shape type="rectangle" id="wall">
        <sensor type="irradiancemeter" id="nested">
            <film type="hdrfilm"><integer name="width" value="3"/><integer name="height" value="2"/>
                <string name="wavelength" value="550nm"/></film>
            <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
        </sensor>
    </shape>
    <emitter type="point">
        <point name="position" x="0.1" y="0.2" z="1"/>
        <spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum>
    </emitter>
</scene>"#;

#[test]
fn xml_irradiancemeter_both_syntaxes_and_irradianceplane() {
    let d = load_scene_str(XML, Path::new("sensors.xml"), &[]).unwrap();
    assert_eq!(d.sensors.len(), 4);
    // Document order: top-level, top-level, nested in floor, nested in wall.
    assert_eq!(d.sensors[0].kind, SensorKind::ShapeIrradiance { shape: 1 });
    assert!(matches!(d.sensors[1].kind, SensorKind::VirtualPlane { .. }));
    assert_eq!(d.sensors[2].kind, SensorKind::ShapeIrradiance { shape: 0 });
    assert_eq!(d.sensors[3].kind, SensorKind::ShapeIrradiance { shape: 1 });
    assert_eq!(d.sensors[3].id.as_deref(), Some("nested"));
    // Mitsuba's irradiancemeter default film is 1×1.
    assert_eq!((d.sensors[2].film.width, d.sensors[2].film.height), (1, 1));
    assert!(d.sensors.iter().all(|s| s.measure == Measure::Irradiance));
    let scene = Scene::new(d).unwrap();
    // The two syntaxes for the same shape give the same film, bit for bit.
    let top = run(&scene, 0, 8192);
    let nested = run(&scene, 3, 8192);
    assert_eq!(top, nested);
    // And the wall's pixels hold the inverse-square law (the light is above its centre region).
    let Sensor::Plane(plane) = Sensor::new(&scene.sensors[0], &scene).unwrap() else {
        panic!()
    };
    let light = DVec3::new(0.1, 0.2, 1.0);
    let expected = pixel_means(&plane, 64, |p| {
        let d = light - p;
        (d.z / d.length()) / d.length_squared()
    });
    for (g, e) in top.iter().zip(&expected) {
        assert!((g - e).abs() / e < 0.01, "{g} vs {e}");
    }
    // The virtual plane (RGB) at z = 0.3, between the light and the wall, sees the light on its
    // +z side, and does not shadow the wall (which matched the closed form above).
    let v = run(&scene, 1, 16);
    assert!(v.len() == 12 && v.iter().all(|&x| x > 0.0), "{v:?}");
}

/// `hide_emitters` hides emitters a camera sees; a plane sensor's direct light is irradiance,
/// which every integrator keeps. A virtual plane 1 below a 2 × 2 area light: BDPT renders
/// bitwise the same with it on and off, and matches the path tracer and the light tracer.
/// (BDPT used to drop only its camera-ray-hits-emitter strategy and kept the sensor-point
/// connection's weight for it: 1.11 against 1.63.)
#[test]
fn hide_emitters_keeps_a_plane_sensors_direct_light() {
    let sensor = irradiance_plane(2);
    let xml = |integrator: &str, hide: bool| {
        format!(
            r#"<scene version="3.0.0">
    <integrator type="{integrator}"><boolean name="hide_emitters" value="{hide}"/></integrator>
    {sensor}
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="180"/><translate z="1"/></transform>
        <emitter type="area"><spectrum name="radiance" type="uniform"><float name="value" value="1"/></spectrum></emitter>
        <bsdf type="diffuse"><float name="reflectance" value="0"/></bsdf>
    </shape>
</scene>"#
        )
    };
    let render_xml = |integrator: &str, hide: bool| run_xml(&xml(integrator, hide), 2048);
    let hidden = render_xml("bdpt", true);
    assert_eq!(hidden, render_xml("bdpt", false));
    for other in ["path", "ptracer"] {
        let reference = render_xml(other, true);
        for (i, (a, b)) in hidden.iter().zip(&reference).enumerate() {
            assert!(
                (a - b).abs() / b < 0.03,
                "pixel {i}: bdpt {a} vs {other} {b}"
            );
        }
    }
}

/// `max_depth` on a plane sensor counts segments from the sensor point in every integrator
/// (Mitsuba's irradiancemeter: 1 = direct light). A virtual plane that sees only a lamp's light
/// reflected by a ceiling (the lamp faces up): nothing at depths 0 and 1, the one-bounce light
/// from 2 on, equal in the path tracer, BDPT and the light tracer; with the lamp turned down,
/// depth 1 is its direct light in all three. (The path tracer counted
/// one segment more — 0 at depth 2 — and the light tracer's direct splat ignored depth 0.)
#[test]
fn max_depth_counts_from_a_plane_sensor_in_every_integrator() {
    let sensor = irradiance_plane(1);
    let scene_xml = |integrator: &str, depth: i32, lamp_turn: f64| {
        format!(
            r#"<scene version="3.0.0">
    <integrator type="{integrator}"><integer name="max_depth" value="{depth}"/></integrator>
    {sensor}
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.2"/><rotate x="1" angle="{lamp_turn}"/><translate z="0.3"/></transform>
        <emitter type="area"><spectrum name="radiance" type="uniform"><float name="value" value="1"/></spectrum></emitter>
        <bsdf type="diffuse"><float name="reflectance" value="0"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="180"/><translate z="1"/></transform>
        <bsdf type="diffuse"><float name="reflectance" value="0.5"/></bsdf>
    </shape>
</scene>"#
        )
    };
    let value = |integrator: &str, depth: i32| run_xml(&scene_xml(integrator, depth, 0.0), 8192)[0];
    for integrator in ["path", "bdpt", "ptracer"] {
        for depth in [0, 1] {
            assert_eq!(
                value(integrator, depth),
                0.0,
                "{integrator} at depth {depth}"
            );
        }
    }
    let reference = value("bdpt", 2);
    assert!(reference > 0.01, "{reference}");
    for integrator in ["path", "ptracer"] {
        let v = value(integrator, 2);
        assert!(
            (v - reference).abs() < 0.05 * reference,
            "{integrator} {v} vs bdpt {reference}"
        );
    }
    // The lamp turned to face the plane: depth 1 is its direct light, the same everywhere.
    let direct = |integrator: &str| run_xml(&scene_xml(integrator, 1, 180.0), 4096)[0];
    let reference = direct("bdpt");
    assert!(reference > 0.1, "{reference}");
    for integrator in ["path", "ptracer"] {
        let v = direct(integrator);
        assert!(
            (v - reference).abs() < 0.03 * reference,
            "direct: {integrator} {v} vs bdpt {reference}"
        );
    }
}

/// FSD's coordinate limit (render::FSD_MAX_COORDINATE_WAVELENGTHS) applies where FSD runs: the
/// path tracer is ray optics only, so a scene built with FSD settings on and a shape 10¹⁶ m out
/// renders with it, and is refused, naming the shape, with the light tracer.
#[test]
fn fsd_coordinate_limit_applies_to_fsd_integrators_only() {
    use babinet::scene::IntegratorKind;
    for (kind, renders) in [
        (IntegratorKind::Path, true),
        (IntegratorKind::LightTracer, false),
    ] {
        let (mut d, wall) = wall_scene(0.0, false);
        let mut far = d.shapes[wall].clone();
        far.id = "far".into();
        for p in &mut far.mesh.positions {
            p.x += 1e16;
        }
        d.shapes.push(far);
        d.integrator.kind = kind;
        d.integrator.fsd = babinet::integrators::FsdSettings::default();
        d.sensors.push(plane_desc(
            SensorKind::ShapeIrradiance { shape: wall },
            (1, 1),
            MONO,
        ));
        let scene = Scene::new(d).unwrap();
        let opts = RenderOptions {
            spp: Some(1),
            seed: Some(1),
            threads: 1,
            first_sample: 0,
        };
        let out = render(&scene, 0, &opts, &AtomicBool::new(false), &|_, _| {});
        match out {
            Ok(_) => assert!(renders, "{kind:?} rendered"),
            Err(e) => assert!(
                !renders && e.to_string().contains("shape 'far'"),
                "{kind:?}: {e}"
            ),
        }
    }
}
