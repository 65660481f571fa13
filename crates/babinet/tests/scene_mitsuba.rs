//! Mitsuba 3 XML loading: every supported element and parameter, checked against hand-computed
//! values (matrices, areas, Mitsuba's documented defaults) rather than against the loader itself.

use babinet::emitters::Emitter;
use babinet::geometry::shapes::surface_area;
use babinet::geometry::Transform;
use babinet::optics::bsdf::Bsdf;
use babinet::scene::mitsuba::{load_scene, load_scene_str};
use babinet::scene::SceneDescription;
use babinet::sensors::{FovAxis, Measure, SensorDesc, SensorKind};
use babinet::spectrum::materials::{named_conductor, named_ior};
use babinet::spectrum::units::parse_wavelength;
use babinet::spectrum::{SensorResponse, Spectrum};
use glam::{DMat4, DVec3, DVec4};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// Wraps `body` in a scene and loads it as if it were tests/data/inline.xml.
fn scene(body: &str) -> babinet::Result<SceneDescription> {
    scene_with(body, &[])
}

fn scene_with(body: &str, defines: &[(&str, &str)]) -> babinet::Result<SceneDescription> {
    let xml = format!("<scene version=\"3.0.0\">\n{body}\n</scene>\n");
    let defines: Vec<(String, String)> = defines
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    load_scene_str(&xml, &data("inline.xml"), &defines)
}

fn ok(body: &str) -> SceneDescription {
    scene(body).unwrap_or_else(|e| panic!("{e}"))
}

fn err(body: &str) -> String {
    match scene(body) {
        Ok(_) => panic!("expected an error for {body}"),
        Err(e) => e.to_string(),
    }
}

/// A wavelength written as "<x>nm", through the spectrum module's parser.
fn nm(x: f64) -> f64 {
    parse_wavelength(&format!("{x}nm")).unwrap()
}

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-9
}

fn mat_close(a: DMat4, b: DMat4) -> bool {
    a.abs_diff_eq(b, 1e-9)
}

/// Row-major 4×4 → glam (column-major).
fn rows(r: [[f64; 4]; 4]) -> DMat4 {
    DMat4::from_cols(
        DVec4::new(r[0][0], r[1][0], r[2][0], r[3][0]),
        DVec4::new(r[0][1], r[1][1], r[2][1], r[3][1]),
        DVec4::new(r[0][2], r[1][2], r[2][2], r[3][2]),
        DVec4::new(r[0][3], r[1][3], r[2][3], r[3][3]),
    )
}

/// A perspective sensor's camera parameters.
struct Cam {
    to_world: Transform,
    fov_deg: f64,
    fov_axis: FovAxis,
    near_clip: f64,
    far_clip: f64,
}

fn cam(s: &SensorDesc) -> Cam {
    match s.kind {
        SensorKind::Perspective {
            to_world,
            fov_deg,
            fov_axis,
            near_clip,
            far_clip,
        } => Cam {
            to_world,
            fov_deg,
            fov_axis,
            near_clip,
            far_clip,
        },
        ref k => panic!("not a perspective sensor: {k:?}"),
    }
}

/// The camera-to-world matrix of a sensor with the given transform ops.
fn sensor_matrix(ops: &str) -> DMat4 {
    let d = ok(&format!(
        "<sensor type=\"perspective\"><transform name=\"to_world\">{ops}</transform></sensor>"
    ));
    cam(&d.sensors[0]).to_world.matrix
}

#[test]
fn cornell_box_loads_with_defaults_and_refs() {
    let d = load_scene(&data("cornell_box.xml"), &[]).unwrap();
    let ids: Vec<&str> = d.shapes.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "light",
            "floor",
            "ceiling",
            "back",
            "left_wall",
            "right_wall",
            "tall_block",
            "short_block"
        ]
    );
    // Four named twosided BSDFs, shared by reference, no default entry needed.
    assert_eq!(d.bsdfs.len(), 4);
    let white = d
        .bsdfs
        .iter()
        .position(|b| b.id.as_deref() == Some("white"))
        .unwrap();
    for s in ["floor", "ceiling", "back", "tall_block", "short_block"] {
        assert_eq!(
            d.shapes.iter().find(|x| x.id == s).unwrap().bsdf,
            white,
            "{s}"
        );
    }
    let expect_white = Bsdf::TwoSided {
        front: Box::new(Bsdf::Diffuse {
            reflectance: Spectrum::rgb_reflectance([0.725, 0.71, 0.68]).unwrap(),
        }),
        back: Box::new(Bsdf::Diffuse {
            reflectance: Spectrum::rgb_reflectance([0.725, 0.71, 0.68]).unwrap(),
        }),
    };
    assert_eq!(d.bsdfs[white].bsdf, expect_white);
    // One area light on the first shape, radiance from an emitter <rgb> = sRGB illuminant.
    assert_eq!(d.emitters.len(), 1);
    assert_eq!(d.shapes[0].emitter, Some(0));
    let Emitter::Area(a) = &d.emitters[0] else {
        panic!("not an area light")
    };
    assert_eq!(a.shape, 0);
    assert_eq!(
        a.radiance,
        Spectrum::rgb_illuminant([18.387, 13.9873, 6.75357]).unwrap()
    );
    assert!((a.total_area - 4.0 * 0.23 * 0.19).abs() < 1e-6);
    // Sensor, sampler and film from $defaults; integrator.
    let s = &d.sensors[0];
    assert_eq!(s.id.as_deref(), Some("camera"));
    assert_eq!((s.film.width, s.film.height), (256, 256));
    assert_eq!(s.sampler.sample_count, 64);
    assert_eq!(s.film.response, SensorResponse::Rgb);
    assert!((cam(s).fov_deg - 39.3077).abs() < 1e-12 && cam(s).fov_axis == FovAxis::X);
    assert!(close(
        cam(s).to_world.point(DVec3::ZERO),
        DVec3::new(0.0, 0.0, 3.9)
    ));
    assert_eq!(d.integrator.max_depth, 8);
    assert!(d.source.ends_with("cornell_box.xml"));
    // Command-line defines override the file's defaults.
    let d2 = load_scene(
        &data("cornell_box.xml"),
        &[("spp".into(), "16".into()), ("resx".into(), "320".into())],
    )
    .unwrap();
    assert_eq!(d2.sensors[0].sampler.sample_count, 16);
    assert_eq!(d2.sensors[0].film.width, 320);
}

#[test]
fn cornell_box_walls_face_inward_and_enclose_the_room() {
    let d = load_scene(&data("cornell_box.xml"), &[]).unwrap();
    for s in d.shapes.iter().filter(|s| !s.id.ends_with("block")) {
        assert!(
            (surface_area(&s.mesh)
                - if s.id == "light" {
                    4.0 * 0.23 * 0.19
                } else {
                    4.0
                })
            .abs()
                < 1e-5
        );
        for t in 0..s.mesh.triangle_count() {
            let sp = s.mesh.surface_point(t, 1.0 / 3.0, 1.0 / 3.0);
            // Every wall (and the light) faces the room centre.
            assert!(
                sp.ng.dot(-sp.p) > 0.9 * sp.p.length(),
                "{} faces outward",
                s.id
            );
            assert!(sp.ns.dot(sp.ng) > 0.999);
        }
    }
    let light = &d.shapes[0];
    let sp = light.mesh.surface_point(0, 0.2, 0.2);
    assert!(close(sp.ng, DVec3::NEG_Y) && (sp.p.y - 0.99).abs() < 1e-6);
    // Blocks: scaled cubes, outward normals.
    let tall = d.shapes.iter().find(|s| s.id == "tall_block").unwrap();
    let area = 2.0 * (0.6 * 0.6 + 0.6 * 1.2 + 0.6 * 1.2);
    assert!((surface_area(&tall.mesh) - area).abs() < 1e-5);
}

#[test]
fn defaults_defines_and_substitution() {
    let body = r#"<default name="r" value="2"/>
        <default name="r" value="7"/>
        <default name="rr" value="3"/>
        <shape type="sphere" id="a"><float name="radius" value="$r"/></shape>
        <shape type="sphere" id="b"><float name="radius" value="$rr"/></shape>"#;
    let radius = |d: &SceneDescription, i: usize| {
        d.shapes[i]
            .mesh
            .positions
            .iter()
            .map(|p| p.length())
            .fold(0.0f32, f32::max)
    };
    let d = scene_with(body, &[]).unwrap();
    // First <default> wins; "$rr" is not "$r" followed by "r".
    assert!((radius(&d, 0) - 2.0).abs() < 1e-5 && (radius(&d, 1) - 3.0).abs() < 1e-5);
    let d = scene_with(body, &[("r", "5")]).unwrap();
    assert!((radius(&d, 0) - 5.0).abs() < 1e-5 && (radius(&d, 1) - 3.0).abs() < 1e-5);
    // Substitution works in any attribute, including type names and ids.
    let d = scene_with(r#"<shape type="$kind" id="$kind-1"/>"#, &[("kind", "cube")]).unwrap();
    assert_eq!(d.shapes[0].id, "cube-1");
    assert!(
        err(r#"<shape type="sphere"><float name="radius" value="$nope"/></shape>"#)
            .contains("undefined parameter")
    );
}

#[test]
fn include_is_recursive_and_dissolves_scene_roots() {
    let d = load_scene(&data("include/main.xml"), &[]).unwrap();
    assert_eq!(d.bsdfs.len(), 1);
    assert_eq!(d.bsdfs[0].id.as_deref(), Some("gray"));
    // $refl defined in main.xml is visible inside the included file.
    assert_eq!(
        d.bsdfs[0].bsdf,
        Bsdf::Diffuse {
            reflectance: Spectrum::uniform(0.25).unwrap()
        }
    );
    assert_eq!(d.shapes[0].bsdf, 0);
    // light.xml (included by materials.xml) has a bare <emitter> root.
    assert_eq!(
        d.emitters,
        vec![Emitter::Point {
            position: DVec3::new(0.0, 2.0, 0.0),
            intensity: Spectrum::rgb_illuminant([3.0; 3]).unwrap()
        }]
    );
}

/// A file included twice defines its ids twice: the error says so instead of naming the same
/// place as "first defined at".
#[test]
fn a_file_included_twice_is_named() {
    let e = err(r#"<default name="refl" value="0.5"/>
        <include filename="include/materials.xml"/>
        <include filename="include/materials.xml"/>"#);
    assert!(
        e.contains("materials.xml:3")
            && e.contains("duplicate id 'gray': this element is loaded twice")
            && e.contains("included more than once"),
        "{e}"
    );
}

#[test]
fn translate_forms() {
    let t = rows([
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 2.0],
        [0.0, 0.0, 1.0, 3.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert!(mat_close(
        sensor_matrix(r#"<translate x="1" y="2" z="3"/>"#),
        t
    ));
    assert!(mat_close(
        sensor_matrix(r#"<translate value="1, 2, 3"/>"#),
        t
    ));
    assert!(mat_close(sensor_matrix(r#"<translate value="1 2 3"/>"#), t));
    // Missing components are 0.
    let ty = rows([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 4.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert!(mat_close(sensor_matrix(r#"<translate y="4"/>"#), ty));
}

#[test]
fn rotate_forms() {
    // 90° about z maps x to y: rows (0 −1 0; 1 0 0; 0 0 1).
    let rz = rows([
        [0.0, -1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert!(mat_close(
        sensor_matrix(r#"<rotate z="1" angle="90"/>"#),
        rz
    ));
    assert!(mat_close(
        sensor_matrix(r#"<rotate value="0 0 1" angle="90"/>"#),
        rz
    ));
    // Axis length does not matter. 90° about x maps y to z.
    let rx = rows([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert!(mat_close(
        sensor_matrix(r#"<rotate x="3" angle="90"/>"#),
        rx
    ));
    // 30° about y: (cos 0 sin; 0 1 0; −sin 0 cos).
    let (s, c) = 30f64.to_radians().sin_cos();
    let ry = rows([
        [c, 0.0, s, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [-s, 0.0, c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert!(mat_close(
        sensor_matrix(r#"<rotate y="1" angle="30"/>"#),
        ry
    ));
}

#[test]
fn scale_forms() {
    let s2 = DMat4::from_diagonal(DVec4::new(2.0, 2.0, 2.0, 1.0));
    assert!(mat_close(sensor_matrix(r#"<scale value="2"/>"#), s2));
    let sxyz = DMat4::from_diagonal(DVec4::new(2.0, 3.0, 4.0, 1.0));
    assert!(mat_close(
        sensor_matrix(r#"<scale x="2" y="3" z="4"/>"#),
        sxyz
    ));
    assert!(mat_close(sensor_matrix(r#"<scale value="2 3 4"/>"#), sxyz));
    // Missing components are 1.
    let sx = DMat4::from_diagonal(DVec4::new(5.0, 1.0, 1.0, 1.0));
    assert!(mat_close(sensor_matrix(r#"<scale x="5"/>"#), sx));
}

#[test]
fn matrix_is_row_major() {
    let m = sensor_matrix(r#"<matrix value="1 0 0 5  0 0 -1 6  0 1 0 7  0 0 0 1"/>"#);
    let expect = rows([
        [1.0, 0.0, 0.0, 5.0],
        [0.0, 0.0, -1.0, 6.0],
        [0.0, 1.0, 0.0, 7.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert!(mat_close(m, expect));
    assert!(close(
        DVec3::new(m.w_axis.x, m.w_axis.y, m.w_axis.z),
        DVec3::new(5.0, 6.0, 7.0)
    ));
    // 3×3 form: linear part only.
    let m3 = sensor_matrix(r#"<matrix value="2 0 0, 0 3 0, 0 0 4"/>"#);
    assert!(mat_close(
        m3,
        DMat4::from_diagonal(DVec4::new(2.0, 3.0, 4.0, 1.0))
    ));
}

#[test]
fn lookat_axes_match_mitsuba() {
    // Camera at (0,0,5) looking at the origin, up +y: z → −z, y → y, x = up × dir → −x.
    let m = sensor_matrix(r#"<lookat origin="0,0,5" target="0,0,0" up="0,1,0"/>"#);
    let expect = rows([
        [-1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 5.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    assert!(mat_close(m, expect));
    // Without `up`, an orthonormal frame is still produced with z toward the target.
    let m = sensor_matrix(r#"<lookat origin="1,2,3" target="1,2,4"/>"#);
    assert!(close(m.transform_vector3(DVec3::Z), DVec3::Z));
    assert!((m.determinant().abs() - 1.0).abs() < 1e-9);
}

#[test]
fn transform_ops_apply_in_document_order() {
    // scale then translate: p ↦ 2p + (1,0,0).
    let m = sensor_matrix(r#"<scale value="2"/><translate x="1"/>"#);
    assert!(close(
        m.transform_point3(DVec3::ONE),
        DVec3::new(3.0, 2.0, 2.0)
    ));
    // translate then scale: p ↦ 2(p + (1,0,0)).
    let m = sensor_matrix(r#"<translate x="1"/><scale value="2"/>"#);
    assert!(close(
        m.transform_point3(DVec3::ONE),
        DVec3::new(4.0, 2.0, 2.0)
    ));
    // rotate 90° about z, then translate: (1,0,0) ↦ (0,1,0) ↦ (0,1,5).
    let m = sensor_matrix(r#"<rotate z="1" angle="90"/><translate z="5"/>"#);
    assert!(close(
        m.transform_point3(DVec3::X),
        DVec3::new(0.0, 1.0, 5.0)
    ));
}

#[test]
fn sensor_parameters_and_defaults() {
    let d = ok(r#"<sensor type="perspective"/>"#);
    let s = &d.sensors[0];
    // Mitsuba: 50 mm lens on 36×24 mm film, diagonal fov = 2·atan(√(36²+24²)/100) = 46.7930°.
    assert!(
        (cam(s).fov_deg - 46.79300).abs() < 1e-4,
        "{}",
        cam(s).fov_deg
    );
    assert_eq!(cam(s).fov_axis, FovAxis::Diagonal);
    assert_eq!((s.film.width, s.film.height), (768, 576));
    assert_eq!((s.sampler.sample_count, s.sampler.seed), (4, 0));
    assert_eq!((cam(s).near_clip, cam(s).far_clip), (1e-2, 1e4));
    assert_eq!(s.measure, Measure::Radiance);
    assert_eq!(s.id, None);
    // focal_length 35mm → 2·atan(43.2666/70) = 63.4400°.
    let d = ok(r#"<sensor type="perspective"><string name="focal_length" value="35mm"/></sensor>"#);
    assert!(
        (cam(&d.sensors[0]).fov_deg - 63.4400).abs() < 1e-3,
        "{}",
        cam(&d.sensors[0]).fov_deg
    );
    for (axis, want) in [
        ("x", FovAxis::X),
        ("y", FovAxis::Y),
        ("diagonal", FovAxis::Diagonal),
        ("smaller", FovAxis::Smaller),
        ("larger", FovAxis::Larger),
    ] {
        let d = ok(&format!(
            r#"<sensor type="perspective" id="cam"><float name="fov" value="30"/><string name="fov_axis" value="{axis}"/>
               <float name="near_clip" value="0.5"/><float name="far_clip" value="50"/>
               <string name="measure" value="irradiance"/>
               <sampler type="independent"><integer name="sample_count" value="128"/><integer name="seed" value="7"/></sampler>
               <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="16"/>
                 <string name="wavelength" value="500nm"/><string name="pixel_format" value="rgb"/>
                 <rfilter type="gaussian"><float name="stddev" value="0.5"/></rfilter></film></sensor>"#
        ));
        let s = &d.sensors[0];
        assert_eq!((cam(s).fov_deg, cam(s).fov_axis), (30.0, want));
        assert_eq!((cam(s).near_clip, cam(s).far_clip), (0.5, 50.0));
        assert_eq!(s.measure, Measure::Irradiance);
        assert_eq!((s.sampler.sample_count, s.sampler.seed), (128, 7));
        assert_eq!((s.film.width, s.film.height), (32, 16));
        assert_eq!(
            s.film.response,
            SensorResponse::Monochrome {
                wavelength: nm(500.0)
            }
        );
        assert_eq!(s.id.as_deref(), Some("cam"));
    }
    assert!(err(r#"<sensor type="perspective"><float name="fov" value="30"/><string name="focal_length" value="35mm"/></sensor>"#)
        .contains("either 'fov' or 'focal_length'"));
    assert!(err(r#"<sensor type="orthographic"/>"#)
        .contains("unsupported sensor plugin 'orthographic'"));
}

#[test]
fn diffuse_reflectance_forms() {
    let refl =
        |inner: &str| match &ok(&format!(r#"<bsdf type="diffuse">{inner}</bsdf>"#)).bsdfs[0].bsdf {
            Bsdf::Diffuse { reflectance } => reflectance.clone(),
            other => panic!("{other:?}"),
        };
    assert_eq!(refl(""), Spectrum::uniform(0.5).unwrap());
    assert_eq!(
        refl(r#"<float name="reflectance" value="0.3"/>"#),
        Spectrum::uniform(0.3).unwrap()
    );
    assert_eq!(
        refl(r#"<rgb name="reflectance" value="0.2, 0.4, 0.6"/>"#),
        Spectrum::rgb_reflectance([0.2, 0.4, 0.6]).unwrap()
    );
    assert_eq!(
        refl(r#"<rgb name="reflectance" value="0.4"/>"#),
        Spectrum::rgb_reflectance([0.4; 3]).unwrap()
    );
    // A one-value spectrum in a BSDF is a uniform reflectance.
    assert_eq!(
        refl(r#"<spectrum name="reflectance" value="0.7"/>"#),
        Spectrum::uniform(0.7).unwrap()
    );
    // Wavelength:value pairs are nanometres.
    assert_eq!(
        refl(r#"<spectrum name="reflectance" value="400:0.1, 500:0.2,600:0.4"/>"#),
        Spectrum::piecewise_linear(vec![400e-9, 500e-9, 600e-9], vec![0.1, 0.2, 0.4]).unwrap()
    );
    // .spd file relative to the scene file, with comments and blank lines.
    assert_eq!(
        refl(r#"<spectrum name="reflectance" filename="include/measured.spd"/>"#),
        Spectrum::piecewise_linear(vec![400e-9, 500e-9, 600e-9], vec![0.1, 0.2, 0.4]).unwrap()
    );
}

#[test]
fn conductor_forms() {
    let d = ok(r#"<bsdf type="conductor"/>"#);
    // Mitsuba's material "none": η = 0, κ = 1.
    assert_eq!(
        d.bsdfs[0].bsdf,
        Bsdf::Conductor {
            eta: Spectrum::uniform(0.0).unwrap(),
            k: Spectrum::uniform(1.0).unwrap(),
            specular_reflectance: Spectrum::uniform(1.0).unwrap()
        }
    );
    let d = ok(
        r#"<bsdf type="conductor"><float name="eta" value="0.2"/><spectrum name="k" value="400:3, 700:4"/>
                  <rgb name="specular_reflectance" value="0.9 0.8 0.7"/></bsdf>"#,
    );
    assert_eq!(
        d.bsdfs[0].bsdf,
        Bsdf::Conductor {
            eta: Spectrum::uniform(0.2).unwrap(),
            k: Spectrum::piecewise_linear(vec![400e-9, 700e-9], vec![3.0, 4.0]).unwrap(),
            specular_reflectance: Spectrum::rgb_reflectance([0.9, 0.8, 0.7]).unwrap()
        }
    );
    if let Some((eta, k)) = named_conductor("Au") {
        let d = ok(r#"<bsdf type="conductor"><string name="material" value="Au"/></bsdf>"#);
        assert_eq!(
            d.bsdfs[0].bsdf,
            Bsdf::Conductor {
                eta,
                k,
                specular_reflectance: Spectrum::uniform(1.0).unwrap()
            }
        );
    }
    assert!(
        err(r#"<bsdf type="conductor"><string name="material" value="unobtainium"/></bsdf>"#)
            .contains("unknown conductor material")
    );
    assert!(
        err(r#"<bsdf type="conductor"><rgb name="eta" value="1 2 3"/></bsdf>"#)
            .contains("cannot give an index of refraction")
    );
}

#[test]
fn dielectric_forms() {
    let d = ok(
        r#"<bsdf type="dielectric"><float name="int_ior" value="1.33"/><float name="ext_ior" value="1.0"/>
                  <float name="specular_transmittance" value="0.5"/></bsdf>"#,
    );
    assert_eq!(
        d.bsdfs[0].bsdf,
        Bsdf::Dielectric {
            int_ior: 1.33,
            ext_ior: 1.0,
            specular_reflectance: Spectrum::uniform(1.0).unwrap(),
            specular_transmittance: Spectrum::uniform(0.5).unwrap()
        }
    );
    let d = ok(
        r#"<bsdf type="dielectric"><string name="int_ior" value="vacuum"/><float name="ext_ior" value="1.5"/></bsdf>"#,
    );
    assert!(
        matches!(d.bsdfs[0].bsdf, Bsdf::Dielectric { int_ior, ext_ior, .. } if int_ior == named_ior("vacuum").unwrap() && ext_ior == 1.5)
    );
    // Mitsuba's defaults: BK7 inside, air outside.
    match (named_ior("bk7"), named_ior("air")) {
        (Some(bk7), Some(air)) => {
            let d = ok(r#"<bsdf type="dielectric"/>"#);
            assert!(
                matches!(d.bsdfs[0].bsdf, Bsdf::Dielectric { int_ior, ext_ior, .. } if int_ior == bk7 && ext_ior == air)
            );
        }
        _ => assert!(err(r#"<bsdf type="dielectric"/>"#).contains("bk7")),
    }
    assert!(
        err(r#"<bsdf type="dielectric"><float name="int_ior" value="-1"/></bsdf>"#)
            .contains("must be positive")
    );
    assert!(
        err(r#"<bsdf type="dielectric"><string name="int_ior" value="kryptonite"/></bsdf>"#)
            .contains("unknown IOR name")
    );
}

#[test]
fn twosided_with_one_or_two_children_and_refs() {
    let d = ok(
        r#"<bsdf type="diffuse" id="a"><float name="reflectance" value="0.1"/></bsdf>
        <bsdf type="twosided" id="two"><ref id="a"/><bsdf type="diffuse"><float name="reflectance" value="0.9"/></bsdf></bsdf>
        <shape type="rectangle"><ref name="bsdf" id="two"/></shape>"#,
    );
    let front = Bsdf::Diffuse {
        reflectance: Spectrum::uniform(0.1).unwrap(),
    };
    let back = Bsdf::Diffuse {
        reflectance: Spectrum::uniform(0.9).unwrap(),
    };
    assert_eq!(
        d.bsdfs[1].bsdf,
        Bsdf::TwoSided {
            front: Box::new(front),
            back: Box::new(back)
        }
    );
    assert_eq!(d.shapes[0].bsdf, 1);
    // A reference may precede the definition.
    let d =
        ok(r#"<shape type="rectangle"><ref id="late"/></shape><bsdf type="diffuse" id="late"/>"#);
    assert_eq!(d.bsdfs.len(), 1);
    assert_eq!(d.shapes[0].bsdf, 0);
}

#[test]
fn shapes_without_bsdf_share_one_default_diffuse() {
    let d = ok(
        r#"<shape type="rectangle"/><shape type="cube" id="box"/><shape type="disk"><bsdf type="conductor"/></shape>"#,
    );
    assert_eq!(d.bsdfs.len(), 2);
    assert_eq!(
        d.bsdfs[d.shapes[0].bsdf].bsdf,
        Bsdf::Diffuse {
            reflectance: Spectrum::uniform(0.5).unwrap()
        }
    );
    assert_eq!(d.shapes[0].bsdf, d.shapes[1].bsdf);
    assert_ne!(d.shapes[2].bsdf, d.shapes[0].bsdf);
    let ids: Vec<&str> = d.shapes.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(ids, ["shape_0", "box", "shape_2"]);
    // Generated ids avoid XML ids.
    let d = ok(r#"<shape type="rectangle"/><shape type="rectangle" id="shape_0"/>"#);
    assert_eq!(
        (d.shapes[0].id.as_str(), d.shapes[1].id.as_str()),
        ("shape_0_", "shape_0")
    );
    assert_eq!(d.shapes[1].source.line, 2);
}

#[test]
fn flip_normals_and_sphere_parameters() {
    let d = ok(r#"<shape type="rectangle"><boolean name="flip_normals" value="true"/></shape>"#);
    let sp = d.shapes[0].mesh.surface_point(0, 0.2, 0.2);
    assert!(close(sp.ng, DVec3::NEG_Z) && close(sp.ns, DVec3::NEG_Z));
    let d = ok(
        r#"<shape type="sphere"><point name="center" x="1" y="2" z="3"/><float name="radius" value="0.5"/>
                  <integer name="segments" value="16"/></shape>"#,
    );
    for p in &d.shapes[0].mesh.positions {
        assert!(((p.as_dvec3() - DVec3::new(1.0, 2.0, 3.0)).length() - 0.5).abs() < 1e-6);
    }
    // to_world applies after center/radius (Mitsuba: to_world · translate(center) · scale(radius)).
    let d = ok(r#"<shape type="sphere"><point name="center" value="1 0 0"/>
                  <transform name="to_world"><scale value="2"/></transform></shape>"#);
    let xs: Vec<f32> = d.shapes[0].mesh.positions.iter().map(|p| p.x).collect();
    let (lo, hi) = xs
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!((lo - 0.0).abs() < 1e-5 && (hi - 4.0).abs() < 1e-5);
}

#[test]
fn point_spot_directional_emitters() {
    let d = ok(
        r#"<emitter type="point"><point name="position" value="1, 2, 3"/><rgb name="intensity" value="1 2 3"/></emitter>
        <emitter type="point"><transform name="to_world"><translate x="4"/></transform><float name="intensity" value="10"/></emitter>
        <emitter type="spot"><transform name="to_world"><lookat origin="0,5,0" target="0,0,0" up="1,0,0"/></transform></emitter>
        <emitter type="spot"><float name="cutoff_angle" value="40"/><float name="beam_width" value="10"/></emitter>
        <emitter type="directional"><vector name="direction" value="0, -2, 0"/><spectrum name="irradiance" value="2"/></emitter>
        <emitter type="directional"><transform name="to_world"><rotate x="1" angle="90"/></transform></emitter>"#,
    );
    assert_eq!(
        d.emitters[0],
        Emitter::Point {
            position: DVec3::new(1.0, 2.0, 3.0),
            intensity: Spectrum::rgb_illuminant([1.0, 2.0, 3.0]).unwrap()
        }
    );
    // A plain float in an emitter is a D65 illuminant of that scale (Mitsuba's texture_d65).
    assert_eq!(
        d.emitters[1],
        Emitter::Point {
            position: DVec3::new(4.0, 0.0, 0.0),
            intensity: Spectrum::rgb_illuminant([10.0; 3]).unwrap()
        }
    );
    let Emitter::Spot {
        to_world,
        intensity,
        cutoff_angle_deg,
        beam_width_deg,
    } = &d.emitters[2]
    else {
        panic!()
    };
    // Mitsuba: cutoff 20°, beam width ¾ of it, intensity D65 × 1.
    assert_eq!((*cutoff_angle_deg, *beam_width_deg), (20.0, 15.0));
    assert_eq!(*intensity, Spectrum::rgb_illuminant([1.0; 3]).unwrap());
    assert!(close(to_world.vector(DVec3::Z), DVec3::NEG_Y));
    assert!(matches!(
        d.emitters[3],
        Emitter::Spot {
            cutoff_angle_deg: 40.0,
            beam_width_deg: 10.0,
            ..
        }
    ));
    // One-value spectrum in an emitter: D65 × value, like a float.
    assert_eq!(
        d.emitters[4],
        Emitter::Directional {
            direction: DVec3::NEG_Y,
            irradiance: Spectrum::rgb_illuminant([2.0; 3]).unwrap()
        }
    );
    let Emitter::Directional { direction, .. } = &d.emitters[5] else {
        panic!()
    };
    assert!(close(*direction, DVec3::NEG_Y));
    assert!(err(r#"<emitter type="point"><point name="position" value="0 0 0"/><transform name="to_world"/></emitter>"#).contains("not both"));
    assert!(
        err(r#"<emitter type="spot"><float name="beam_width" value="30"/></emitter>"#)
            .contains("beam_width")
    );
}

#[test]
fn area_emitter_and_emission_spectra() {
    let d = ok(r#"<shape type="rectangle" id="lamp">
            <transform name="to_world"><scale value="0.5"/></transform>
            <emitter type="area"><spectrum name="radiance" value="400:1, 700:2"/></emitter></shape>
        <shape type="disk"><emitter type="area"/></shape>"#);
    let Emitter::Area(a) = &d.emitters[0] else {
        panic!()
    };
    assert_eq!(a.shape, 0);
    assert!((a.total_area - 1.0).abs() < 1e-6);
    // Wavelength:value pairs in an emitter are kept as written (see docs/scene-format.md).
    assert_eq!(
        a.radiance,
        Spectrum::piecewise_linear(vec![400e-9, 700e-9], vec![1.0, 2.0]).unwrap()
    );
    let Emitter::Area(b) = &d.emitters[1] else {
        panic!()
    };
    assert_eq!(
        (b.shape, &b.radiance),
        (1, &Spectrum::rgb_illuminant([1.0; 3]).unwrap())
    );
    assert_eq!(
        (d.shapes[0].emitter, d.shapes[1].emitter),
        (Some(0), Some(1))
    );
    assert!(err(
        r#"<shape type="disk"><emitter type="area"><transform name="to_world"/></emitter></shape>"#
    )
    .contains("inherits"));
    assert!(err(r#"<shape type="disk"><emitter type="point"/></shape>"#)
        .contains("only an 'area' emitter"));
}

#[test]
fn spectrum_plugins() {
    let intensity = |body: &str| match ok(body).emitters.remove(0) {
        Emitter::Point { intensity, .. } => intensity,
        other => panic!("{other:?}"),
    };
    // Blackbody, as Mitsuba writes it.
    let body = r#"<emitter type="point"><spectrum name="intensity" type="blackbody"><float name="temperature" value="5000"/></spectrum></emitter>"#;
    match Spectrum::blackbody(5000.0) {
        Ok(s) => assert_eq!(intensity(body), s),
        Err(_) => assert!(err(body).contains("blackbody")),
    }
    assert_eq!(
        intensity(
            r#"<emitter type="point"><spectrum name="intensity" type="uniform"><float name="value" value="3"/></spectrum></emitter>"#
        ),
        Spectrum::uniform(3.0).unwrap()
    );
    assert_eq!(
        intensity(
            r#"<emitter type="point"><spectrum name="intensity" type="d65"><float name="scale" value="2"/></spectrum></emitter>"#
        ),
        Spectrum::rgb_illuminant([2.0; 3]).unwrap()
    );
    // babinet extension: Dirac lines by wavelength (or frequency).
    assert_eq!(
        intensity(
            r#"<emitter type="point"><spectrum name="intensity" type="lines" value="500nm:1.0, 600nm:2.5"/></emitter>"#
        ),
        Spectrum::lines(vec![(nm(500.0), 1.0), (nm(600.0), 2.5)]).unwrap()
    );
    if let Ok(l) = parse_wavelength("3.5GHz") {
        assert_eq!(
            intensity(
                r#"<emitter type="point"><spectrum name="intensity" type="lines" value="500nm:1.0, 3.5GHz:2.0"/></emitter>"#
            ),
            Spectrum::lines(vec![(nm(500.0), 1.0), (l, 2.0)]).unwrap()
        );
    }
    assert!(err(
        r#"<bsdf type="diffuse"><spectrum name="reflectance" type="lines" value="500nm:1"/></bsdf>"#
    )
    .contains("only meaningful for emission"));
    assert!(err(
        r#"<emitter type="point"><spectrum name="intensity" type="blackbody"/></emitter>"#
    )
    .contains("temperature"));
}

#[test]
fn integrator_parameters() {
    assert_eq!(ok("").integrator, babinet::scene::IntegratorDesc::default());
    let d = ok(
        r#"<integrator type="path"><integer name="max_depth" value="3"/><integer name="rr_depth" value="2"/>
                  <boolean name="hide_emitters" value="TRUE"/></integrator>"#,
    );
    assert_eq!(
        (
            d.integrator.max_depth,
            d.integrator.rr_depth,
            d.integrator.hide_emitters
        ),
        (3, 2, true)
    );
    assert!(
        err(r#"<integrator type="path"><integer name="max_depth" value="-2"/></integrator>"#)
            .contains("outside [-1")
    );
    assert!(
        err(r#"<integrator type="volpath"/>"#).contains("unsupported integrator plugin 'volpath'")
    );
    assert!(err(r#"<integrator type="path"/><integrator type="path"/>"#).contains("at most one"));
}

#[test]
fn strictness_on_plugins_parameters_and_nesting() {
    let e = err(r#"<bsdf type="plastic"/>"#);
    assert!(
        e.contains("unsupported bsdf plugin 'plastic'")
            && e.contains("diffuse, conductor, dielectric, twosided")
    );
    let e = err(r#"<shape type="rectangle"><float name="radius" value="1"/></shape>"#);
    assert!(e.contains("unknown parameter 'radius'") && e.contains("to_world"));
    assert!(
        err(r#"<shape type="rectangle"><bsdf type="diffuse"/><bsdf type="diffuse"/></shape>"#)
            .contains("at most one <bsdf>")
    );
    assert!(err(r#"<texture type="bitmap"/>"#).contains("textures are not supported"));
    // Vertices pushed out of f32 range by to_world fail TriangleMesh::validate, located at the shape.
    let e = err(
        r#"<shape type="rectangle"><transform name="to_world"><translate x="1e39"/></transform></shape>"#,
    );
    assert!(
        e.contains("inline.xml:2") && e.contains("non-finite position"),
        "{e}"
    );
    assert!(
        err(r#"<shape type="rectangle" colour="red"/>"#).contains("unexpected attribute 'colour'")
    );
}

/// A unique scratch directory under the system temp dir.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("babinet-scene-test-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn mesh_shapes_resolve_relative_to_the_scene_and_handle_normals() {
    let dir = scratch("meshes");
    // A bent quad: two triangles sharing an edge, no normals in the file.
    std::fs::write(
        dir.join("bent.ply"),
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 1\n0 1 0\n3 0 1 2\n3 0 2 3\n",
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(
        dir.join("sub/tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n",
    )
    .unwrap();
    let xml = r#"<scene version="3.0.0">
        <shape type="ply"><string name="filename" value="bent.ply"/>
            <transform name="to_world"><translate z="1"/></transform></shape>
        <shape type="ply"><string name="filename" value="bent.ply"/><boolean name="face_normals" value="true"/></shape>
        <shape type="obj"><string name="filename" value="sub/tri.obj"/></shape>
        <shape type="obj"><string name="filename" value="sub/tri.obj"/><boolean name="flip_tex_coords" value="false"/></shape>
    </scene>"#;
    let d = load_scene_str(xml, &dir.join("virtual.xml"), &[]).unwrap();
    assert_eq!(d.shapes[0].mesh.triangle_count(), 2);
    assert!((d.shapes[0].mesh.positions[2].z - 2.0).abs() < 1e-6);
    // Missing normals are recomputed (smooth at the shared edge), face_normals drops them.
    let n = d.shapes[0].mesh.normals.as_ref().unwrap();
    assert!(n.iter().all(|v| (v.length() - 1.0).abs() < 1e-5));
    assert!(d.shapes[1].mesh.normals.is_none());
    // OBJ: v flipped by default (Mitsuba's flip_tex_coords), recomputed normals face +z.
    assert_eq!(
        d.shapes[2].mesh.uvs.as_ref().unwrap()[2],
        glam::Vec2::new(0.0, 0.0)
    );
    assert_eq!(
        d.shapes[3].mesh.uvs.as_ref().unwrap()[2],
        glam::Vec2::new(0.0, 1.0)
    );
    assert!(d.shapes[2]
        .mesh
        .normals
        .as_ref()
        .unwrap()
        .iter()
        .all(|v| (v.z - 1.0).abs() < 1e-6));
    let e = load_scene_str(
        r#"<scene version="3.0.0"><shape type="obj"><string name="filename" value="missing.obj"/></shape></scene>"#,
        &dir.join("virtual.xml"),
        &[],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("virtual.xml:1")
            && e.contains("cannot read mesh file")
            && e.contains("missing.obj")
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn load_scene_reports_a_missing_scene_file() {
    let e = load_scene(&data("no_such_scene.xml"), &[]).unwrap_err();
    assert!(matches!(e, babinet::Error::Parse { .. }));
    assert!(e.to_string().contains("no_such_scene.xml"));
}

#[test]
fn the_example_in_the_format_docs_loads() {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scene-format.md"),
    )
    .unwrap();
    let example = &doc[doc.find("## Example").unwrap()..];
    let start = example.find("```xml\n").unwrap() + "```xml\n".len();
    let xml = &example[start..start + example[start..].find("```").unwrap()];
    let d = load_scene_str(xml, &data("example.xml"), &[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (d.shapes.len(), d.emitters.len(), d.sensors.len()),
        (2, 1, 1)
    );
    assert_eq!(
        d.sensors[0].film.response,
        SensorResponse::Monochrome {
            wavelength: nm(550.0)
        }
    );
}

/// Nesting beyond 256 elements is an error at the element that crosses it — not a stack
/// overflow in the recursive conversion, checks or drop of the element tree (20 000 levels
/// aborted the process).
#[test]
fn deeply_nested_elements_are_an_error() {
    let depth = 20_000;
    let xml = format!(
        r#"<scene version="3.0.0">{}{}</scene>"#,
        r#"<shape type="rectangle">"#.repeat(depth),
        "</shape>".repeat(depth)
    );
    let err = load_scene_str(&xml, std::path::Path::new("deep.xml"), &[])
        .expect_err("too deep")
        .to_string();
    assert!(
        err.starts_with("deep.xml:1:") && err.contains("nested deeper than 256 levels"),
        "{err}"
    );
}

/// Inputs that used to render black (or as discarded samples) without a word are errors naming
/// the element: negative emission in every form, emission that overflows, a blackbody hotter
/// than Planck's law stays finite for, an area emitter without area, a projective `<matrix>`.
#[test]
fn silently_black_inputs_are_errors() {
    let with = |emitter: &str, shape: &str| {
        format!(
            r#"<scene version="3.0.0">
  <sensor type="perspective"><transform name="to_world"><lookat origin="0,0,3" target="0,0,0"/></transform></sensor>
  <shape type="{shape}">{emitter}</shape>
</scene>"#
        )
    };
    let cases = [
        (with(r#"<emitter type="area"><rgb name="radiance" value="-1 0.5 0.5"/></emitter>"#, "rectangle"), "has a negative component"),
        (with(r#"<emitter type="area"><spectrum name="radiance" value="400:-1, 700:-1"/></emitter>"#, "rectangle"), "emission sample -1 is negative"),
        (with(r#"<emitter type="area"><spectrum type="uniform" name="radiance"><float name="value" value="-2"/></spectrum></emitter>"#, "rectangle"), "emission -2 is negative"),
        (with(r#"<emitter type="area"><rgb name="radiance" value="1e308"/></emitter>"#, "rectangle"), "overflows"),
        (with(r#"<emitter type="area"><spectrum type="blackbody" name="radiance"><float name="temperature" value="1e300"/></spectrum></emitter>"#, "rectangle"), "blackbody temperature 1e300 K"),
        (
            r#"<scene version="3.0.0"><shape type="rectangle"><transform name="to_world"><scale x="0" y="1"/></transform>
  <emitter type="area"/></shape></scene>"#
                .to_string(),
            "scale (0e0, 1e0, 1e0)",
        ),
        (
            r#"<scene version="3.0.0"><sensor type="perspective"><transform name="to_world">
  <matrix value="1 0 0 0  0 1 0 0  0 0 1 3.9  0 0 1 1"/></transform></sensor></scene>"#
                .to_string(),
            "the last row (0 0 1 1) must be 0 0 0 1",
        ),
    ];
    for (xml, expect) in cases {
        let err = load_scene_str(&xml, std::path::Path::new("s.xml"), &[])
            .expect_err(expect)
            .to_string();
        assert!(
            err.starts_with("s.xml:") && err.contains(expect),
            "{expect}: {err}"
        );
    }
    // A mesh whose every triangle is degenerate carries no area emitter.
    let dir = std::env::temp_dir().join(format!("babinet-zero-area-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("line.obj"), "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").unwrap();
    let xml = r#"<scene version="3.0.0"><shape type="obj"><string name="filename" value="line.obj"/>
  <emitter type="area"/></shape></scene>"#;
    let err = load_scene_str(xml, &dir.join("z.xml"), &[])
        .expect_err("zero area")
        .to_string();
    assert!(err.contains("the shape has zero area"), "{err}");
}
