//! Mitsuba's analytic shapes as tessellated by babinet: extents, areas, normals, and convergence
//! of the curved ones to the exact area and volume.

use babinet::geometry::shapes::{self, signed_volume, surface_area, DEFAULT_SEGMENTS};
use babinet::geometry::TriangleMesh;
use babinet::scene::mitsuba::load_scene_str;
use glam::DVec3;
use std::f64::consts::PI;
use std::path::Path;

fn centroid_normal(m: &TriangleMesh, t: usize) -> (DVec3, DVec3, DVec3) {
    let sp = m.surface_point(t, 1.0 / 3.0, 1.0 / 3.0);
    (sp.p, sp.ng, sp.ns)
}

#[test]
fn rectangle_is_the_unit_square_pair_facing_z() {
    let m = shapes::rectangle();
    m.validate("rectangle").unwrap();
    assert!((surface_area(&m) - 4.0).abs() < 1e-12);
    for p in &m.positions {
        assert!(p.x.abs() == 1.0 && p.y.abs() == 1.0 && p.z == 0.0);
    }
    for t in 0..m.triangle_count() {
        let (_, ng, ns) = centroid_normal(&m, t);
        assert_eq!((ng, ns), (DVec3::Z, DVec3::Z));
    }
}

#[test]
fn cube_has_area_24_volume_8_and_outward_normals() {
    let m = shapes::cube();
    m.validate("cube").unwrap();
    assert_eq!(m.triangle_count(), 12);
    assert!((surface_area(&m) - 24.0).abs() < 1e-12);
    assert!((signed_volume(&m) - 8.0).abs() < 1e-12);
    for t in 0..12 {
        let (p, ng, ns) = centroid_normal(&m, t);
        // The face centroid direction's dominant axis is the face normal.
        let axis = if p.x.abs() > 0.99 {
            DVec3::X * p.x.signum()
        } else if p.y.abs() > 0.99 {
            DVec3::Y * p.y.signum()
        } else {
            DVec3::Z * p.z.signum()
        };
        assert!(
            (ng - axis).length() < 1e-12 && (ns - axis).length() < 1e-12,
            "triangle {t}: {ng} vs {axis}"
        );
    }
    for p in &m.positions {
        assert!(p.x.abs() == 1.0 && p.y.abs() == 1.0 && p.z.abs() == 1.0);
    }
}

#[test]
fn disk_area_converges_to_pi() {
    let mut last = f64::MAX;
    for n in [8, 32, 128, 512, 2048] {
        let m = shapes::disk(n);
        m.validate("disk").unwrap();
        let err = (PI - surface_area(&m)) / PI;
        // Inscribed polygon: relative error (2π/N)²/6 to leading order, always from below.
        let predicted = (2.0 * PI / f64::from(n)).powi(2) / 6.0;
        assert!(
            err > 0.0 && (err - predicted).abs() < 0.05 * predicted + 1e-7,
            "N={n}: {err} vs {predicted}"
        );
        assert!(err < last);
        last = err;
        for t in 0..m.triangle_count() {
            assert!((centroid_normal(&m, t).1 - DVec3::Z).length() < 1e-12);
        }
    }
    let err = (PI - surface_area(&shapes::disk(DEFAULT_SEGMENTS))) / PI;
    assert!(err < 1.7e-3, "documented default error bound: {err}");
}

#[test]
fn sphere_area_and_volume_converge() {
    let mut last = f64::MAX;
    for n in [8, 32, 128, 512] {
        let m = shapes::sphere(n);
        m.validate("sphere").unwrap();
        for p in &m.positions {
            assert!((p.length() - 1.0).abs() < 1e-6);
        }
        let area_err = (4.0 * PI - surface_area(&m)) / (4.0 * PI);
        let vol_err = (4.0 / 3.0 * PI - signed_volume(&m)) / (4.0 / 3.0 * PI);
        assert!(
            area_err > 0.0 && vol_err > 0.0 && area_err < last,
            "N={n}: {area_err}"
        );
        // Second-order convergence: quadrupling N divides the error by ~16.
        if last < f64::MAX {
            assert!(last / area_err > 12.0, "N={n}: ratio {}", last / area_err);
        }
        last = area_err;
        for t in 0..m.triangle_count() {
            let (p, ng, _) = centroid_normal(&m, t);
            assert!(ng.dot(p) > 0.0, "inward triangle {t}");
        }
    }
    let m = shapes::sphere(DEFAULT_SEGMENTS);
    let area_err = (4.0 * PI - surface_area(&m)) / (4.0 * PI);
    let vol_err = (4.0 / 3.0 * PI - signed_volume(&m)) / (4.0 / 3.0 * PI);
    assert!(
        area_err < 2.1e-3 && vol_err < 4.1e-3,
        "documented default errors: area {area_err}, volume {vol_err}"
    );
}

#[test]
fn scene_sphere_radius_scales_area_by_r_squared() {
    let xml = r#"<scene version="3.0.0"><shape type="sphere"><float name="radius" value="2"/><integer name="segments" value="512"/></shape>
                 <shape type="disk"><transform name="to_world"><scale value="3"/></transform><integer name="segments" value="512"/></shape></scene>"#;
    let d = load_scene_str(xml, Path::new("mem.xml"), &[]).unwrap();
    assert!((surface_area(&d.shapes[0].mesh) / (16.0 * PI) - 1.0).abs() < 2e-4);
    assert!((signed_volume(&d.shapes[0].mesh) / (32.0 / 3.0 * PI) - 1.0).abs() < 2e-4);
    assert!((surface_area(&d.shapes[1].mesh) / (9.0 * PI) - 1.0).abs() < 2e-4);
}
