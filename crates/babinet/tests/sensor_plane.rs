//! Plane-sensor geometry (layout of rectangles and meshes, exact pixel coverage of the samplers,
//! χ² uniformity) and the perspective camera's light-tracing connection, against a light-tracing
//! loop written here from the closed form of a point light on a diffuse plane.

mod common;

use babinet::geometry::{shapes, Transform, TriangleMesh};
use babinet::sensors::{
    FilmDesc, FovAxis, Measure, PerspectiveCamera, PlaneSensor, SamplerDesc, SensorDesc, SensorKind,
};
use babinet::spectrum::SensorResponse;
use glam::{DVec2, DVec3, Vec3};

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).length() <= tol
}

/// A rectangle shape as the XML loader builds it: Mitsuba's tessellation under `to_world`.
fn rectangle_mesh(to_world: &Transform) -> TriangleMesh {
    let mut m = shapes::rectangle();
    shapes::transform_mesh(&mut m, to_world, true);
    m
}

fn wall_transform() -> Transform {
    // Cornell-box right wall: the rectangle turned to face −x, stretched, moved to x = 1.
    Transform::scale(DVec3::new(0.5, 0.8, 1.0))
        .unwrap()
        .followed_by(&Transform::rotate(DVec3::Y, -90.0).unwrap())
        .followed_by(&Transform::translate(DVec3::new(1.0, 0.2, 0.0)))
}

#[test]
fn rectangle_layout_is_local_x_by_minus_y_seen_from_the_front() {
    let t = wall_transform();
    let (w, h) = (5, 3);
    let s = PlaneSensor::on_shape(7, &rectangle_mesh(&t), w, h).unwrap();
    let v = PlaneSensor::virtual_plane(&t, w, h).unwrap();
    for p in [&s, &v] {
        assert!(close(p.corner(), t.point(DVec3::new(-1.0, 1.0, 0.0)), 1e-6));
        assert!(close(p.edge_u(), t.vector(DVec3::new(2.0, 0.0, 0.0)), 1e-6));
        assert!(close(
            p.edge_v(),
            t.vector(DVec3::new(0.0, -2.0, 0.0)),
            1e-6
        ));
        assert!(close(p.normal(), DVec3::NEG_X, 1e-6), "{}", p.normal());
        assert!((p.area() - 4.0 * 0.5 * 0.8).abs() < 1e-6);
        assert!((p.pixel_area() - p.area() / 15.0).abs() < 1e-12);
        assert_eq!(p.resolution(), (w, h));
        // Pixel (0, 0) is at local (−1, +1); the last pixel at local (+1, −1).
        let first = p.sample_in_pixel(0, 0, DVec2::splat(0.5));
        let want = t.point(DVec3::new(-1.0 + 1.0 / w as f64, 1.0 - 1.0 / h as f64, 0.0));
        assert!(close(first, want, 1e-6));
    }
    assert_eq!((s.shape(), v.shape()), (Some(7), None));
    // flip_normals: the measured side flips, the layout stays.
    let mut flipped = rectangle_mesh(&t);
    flipped.flip();
    let f = PlaneSensor::on_shape(0, &flipped, w, h).unwrap();
    assert!(close(f.normal(), DVec3::X, 1e-6));
    assert!(close(f.corner(), s.corner(), 1e-6) && close(f.edge_u(), s.edge_u(), 1e-6));
}

/// A planar n×m grid mesh over [x0, x1] × [y0, y1] at z = 0 (normal +z), without UVs.
fn grid(n: u32, m: u32, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> TriangleMesh {
    let mut positions = Vec::new();
    for j in 0..=m {
        for i in 0..=n {
            let x = x0 + (x1 - x0) * i as f64 / n as f64;
            let y = y0 + (y1 - y0) * j as f64 / m as f64;
            positions.push(Vec3::new(x as f32, y as f32, 0.0));
        }
    }
    let mut indices = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let a = j * (n + 1) + i;
            let (b, c, d) = (a + 1, a + n + 2, a + n + 1);
            indices.push([a, b, c]);
            indices.push([a, c, d]);
        }
    }
    TriangleMesh {
        positions,
        normals: None,
        uvs: None,
        indices,
    }
}

#[test]
fn mesh_without_uvs_uses_minimum_rectangle_with_up_along_world_y() {
    // A wall in the plane z = 0 facing +z, rotated about z by 30°: up is the side nearest +y.
    let mut m = grid(4, 3, (-1.0, 2.0), (0.0, 1.0));
    let rot = Transform::rotate(DVec3::Z, 30.0).unwrap();
    shapes::transform_mesh(&mut m, &rot, false);
    let s = PlaneSensor::on_shape(0, &m, 6, 2).unwrap();
    assert!(close(s.normal(), DVec3::Z, 1e-6));
    assert!((s.area() - 3.0).abs() < 1e-5);
    let up = -s.edge_v().normalize();
    let right = s.edge_u().normalize();
    assert!(close(up, rot.vector(DVec3::Y), 1e-5), "up {up}");
    assert!(close(right, rot.vector(DVec3::X), 1e-5), "right {right}");
    assert!(close(
        s.corner(),
        rot.point(DVec3::new(-1.0, 1.0, 0.0)),
        1e-5
    ));
    // A floor (normal +y): up is the side toward world −z.
    let mut floor = grid(2, 2, (-1.0, 1.0), (-0.5, 0.5));
    let t = Transform::rotate(DVec3::X, -90.0).unwrap();
    shapes::transform_mesh(&mut floor, &t, false);
    let f = PlaneSensor::on_shape(0, &floor, 2, 2).unwrap();
    assert!(close(f.normal(), DVec3::Y, 1e-6), "{}", f.normal());
    assert!(close(-f.edge_v().normalize(), DVec3::NEG_Z, 1e-6));
    assert!(close(f.edge_u().normalize(), DVec3::X, 1e-6));
}

#[test]
fn non_rectangular_shapes_are_rejected_with_reasons() {
    let cube = shapes::cube();
    let e = PlaneSensor::on_shape(0, &cube, 1, 1).unwrap_err();
    assert!(e.contains("not planar"), "{e}");
    let disk = shapes::disk(32);
    let e = PlaneSensor::on_shape(0, &disk, 1, 1).unwrap_err();
    assert!(e.contains("does not fill a rectangle"), "{e}");
    let mut bent = grid(2, 1, (0.0, 2.0), (0.0, 1.0));
    bent.positions[1].z = 1e-3;
    let e = PlaneSensor::on_shape(0, &bent, 1, 1).unwrap_err();
    assert!(e.contains("vertex 1 lies"), "{e}");
    // An L-shaped mesh is planar but does not fill its bounding rectangle.
    let mut l = grid(2, 2, (0.0, 2.0), (0.0, 2.0));
    l.indices.truncate(6);
    let e = PlaneSensor::on_shape(0, &l, 1, 1).unwrap_err();
    assert!(e.contains("does not fill a rectangle"), "{e}");
}

#[test]
fn samplers_cover_pixels_exactly_and_uniformly() {
    // A sheared, tilted parallelogram (a rectangle under a shearing to_world).
    let m = glam::DMat4::from_cols_array(&[
        0.7, 0.1, 0.2, 0.0, 0.3, 0.5, -0.1, 0.0, 0.1, -0.2, 0.9, 0.0, 0.2, -0.3, 1.1, 1.0,
    ]);
    let t = Transform::from_matrix(m).unwrap();
    let (w, h) = (7u32, 5u32);
    let s = PlaneSensor::virtual_plane(&t, w, h).unwrap();
    // Exact coverage: every sample in pixel (x, y) is found in (x, y).
    let k = 16;
    for y in 0..h {
        for x in 0..w {
            for a in 0..k {
                for b in 0..k {
                    let u = DVec2::new((a as f64 + 0.5) / k as f64, (b as f64 + 0.5) / k as f64);
                    let p = s.sample_in_pixel(x, y, u);
                    assert_eq!(s.pixel_of(p), Some((y * w + x) as usize));
                }
            }
        }
    }
    // Outside: beyond each edge, and a point off the corner.
    let c = s.corner();
    for p in [
        c - 0.01 * s.edge_u(),
        c - 0.01 * s.edge_v(),
        c + 1.01 * s.edge_u(),
        c + 1.01 * s.edge_v(),
    ] {
        assert_eq!(s.pixel_of(p), None);
    }
    // χ² over pixels of sample_point with pseudo-random u; its pixel agrees with pixel_of.
    let n = 350_000u64;
    let mut counts = vec![0u64; (w * h) as usize];
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..n {
        let u = DVec2::new(next(), next());
        let (p, i) = s.sample_point(u);
        counts[i] += 1;
        assert_eq!(s.pixel_of(p), Some(i));
    }
    let e = n as f64 / counts.len() as f64;
    let chi2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
    // 34 degrees of freedom: P(χ² > 70) ≈ 3e-4.
    assert!(chi2 < 70.0, "χ² = {chi2}");
    // And within a pixel: 4×4 sub-cells of pixel (3, 2) under uniform u are equally filled.
    let mut sub = [0u64; 16];
    let m = 160_000;
    // Recover the in-pixel coordinates through the finer 28×20 virtual grid.
    let fine = PlaneSensor::virtual_plane(&t, 4 * w, 4 * h).unwrap();
    for _ in 0..m {
        let u = DVec2::new(next(), next());
        let p = s.sample_in_pixel(3, 2, u);
        let i = fine.pixel_of(p).unwrap();
        let (fx, fy) = (i % (4 * w) as usize, i / (4 * w) as usize);
        assert_eq!((fx / 4, fy / 4), (3, 2));
        sub[(fy % 4) * 4 + fx % 4] += 1;
    }
    let e = m as f64 / 16.0;
    let chi2: f64 = sub.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
    assert!(chi2 < 40.0, "χ² = {chi2}"); // 15 dof: P(χ² > 40) ≈ 5e-4
}

fn camera_desc(to_world: Transform, fov: f64, axis: FovAxis, (w, h): (u32, u32)) -> SensorDesc {
    SensorDesc {
        id: None,
        kind: SensorKind::Perspective {
            to_world,
            fov_deg: fov,
            fov_axis: axis,
            near_clip: 1e-3,
            far_clip: 1e3,
        },
        film: FilmDesc {
            width: w,
            height: h,
            response: SensorResponse::Monochrome { wavelength: 500e-9 },
            filter: Default::default(),
            source: Default::default(),
        },
        sampler: SamplerDesc {
            sample_count: 1,
            seed: 0,
        },
        measure: Measure::Radiance,
    }
}

#[test]
fn connect_inverts_ray_and_rejects_points_outside() {
    let t = Transform::look_at(
        DVec3::new(0.3, 2.0, -1.0),
        DVec3::new(0.0, 0.0, 0.1),
        DVec3::new(0.0, 0.2, 1.0),
    )
    .unwrap();
    let cam = PerspectiveCamera::new(&camera_desc(t, 50.0, FovAxis::Y, (9, 6))).unwrap();
    for (px, py) in [(0.3, 0.2), (4.5, 3.0), (8.9, 5.9), (2.25, 4.75)] {
        let ray = cam.ray(DVec2::new(px, py));
        let p = ray.origin + 2.7 * ray.dir;
        let c = cam.connect(p).expect("visible");
        assert!(
            (c.raster - DVec2::new(px, py)).length() < 1e-9,
            "{}",
            c.raster
        );
        assert_eq!(c.pixel, (py as usize) * 9 + px as usize);
        assert!(close(c.position, ray.origin, 1e-12));
    }
    let ray = cam.ray(DVec2::new(4.0, 3.0));
    assert!(cam.connect(ray.origin - ray.dir).is_none(), "behind");
    assert!(
        cam.connect(ray.origin + 1e-4 * ray.dir).is_none(),
        "before near clip"
    );
    assert!(
        cam.connect(ray.origin + 2e3 * ray.dir).is_none(),
        "beyond far clip"
    );
    let edge = cam.ray(DVec2::new(-0.5, 3.0));
    assert!(
        cam.connect(edge.origin + edge.dir).is_none(),
        "left of the image"
    );
}

/// The light-tracing estimate of a camera image of a diffuse plane lit by a point light, splatted
/// through `connect`, against the pixel means of the closed-form radiance ρ·I·cosθ/(π r²).
#[test]
fn connect_splats_match_closed_form_pixel_radiance() {
    let (intensity, rho) = (2.0, 0.6);
    let light = DVec3::new(0.2, 0.1, 0.9);
    // The plane z = 0, normal +z, half-size 3 (fills the image).
    let half = 3.0;
    let radiance = |p: DVec3| {
        let d = light - p;
        let r2 = d.length_squared();
        let cos = d.z / r2.sqrt();
        rho / std::f64::consts::PI * intensity * cos.max(0.0) / r2
    };
    let cases = [
        (
            Transform::look_at(DVec3::new(0.1, -0.8, 1.6), DVec3::ZERO, DVec3::Y).unwrap(),
            45.0,
            FovAxis::X,
            (8u32, 6u32),
        ),
        // Non-rigid camera-to-world (a scale): connect uses the general Jacobian.
        (
            Transform::scale(DVec3::new(1.3, 0.8, 1.0))
                .unwrap()
                .followed_by(
                    &Transform::look_at(DVec3::new(0.0, 0.3, 2.0), DVec3::ZERO, DVec3::Y).unwrap(),
                ),
            40.0,
            FovAxis::Diagonal,
            (5u32, 7u32),
        ),
    ];
    for (t, fov, axis, (w, h)) in cases {
        let cam = PerspectiveCamera::new(&camera_desc(t, fov, axis, (w, h))).unwrap();
        let npix = (w * h) as usize;
        // Closed form: pixel mean over film positions (what the path tracer estimates).
        let k = 24;
        let mut expected = vec![0.0; npix];
        for (i, e) in expected.iter_mut().enumerate() {
            let (x, y) = ((i % w as usize) as f64, (i / w as usize) as f64);
            for a in 0..k {
                for b in 0..k {
                    let pos = DVec2::new(
                        x + (a as f64 + 0.5) / k as f64,
                        y + (b as f64 + 0.5) / k as f64,
                    );
                    let ray = cam.ray(pos);
                    let tz = -ray.origin.z / ray.dir.z;
                    assert!(tz > 0.0);
                    *e += radiance(ray.origin + tz * ray.dir) / (k * k) as f64;
                }
            }
        }
        // Light tracing: light reaches the plane at a uniform point p with irradiance E(p);
        // beta = E·A / (pdf 1/A → ·A), f = ρ/π, splat through connect. N = spp·W·H paths.
        let spp = 160_000u64;
        let n = spp * npix as u64;
        let side = (n as f64).sqrt().ceil() as u64;
        let mut splat = vec![0.0; npix];
        let area = (2.0 * half) * (2.0 * half);
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut traced = 0u64;
        'outer: for j in 0..side {
            for i in 0..side {
                if traced == n {
                    break 'outer;
                }
                traced += 1;
                let u = (i as f64 + rnd()) / side as f64;
                let v = (j as f64 + rnd()) / side as f64;
                let p = DVec3::new(half * (2.0 * u - 1.0), half * (2.0 * v - 1.0), 0.0);
                let d = light - p;
                let e = intensity * (d.z / d.length()) / d.length_squared();
                let beta = e * area;
                let Some(c) = cam.connect(p) else { continue };
                let to_cam = c.position - p;
                let dist2 = to_cam.length_squared();
                let cos_p = to_cam.z / dist2.sqrt();
                if cos_p <= 0.0 {
                    continue;
                }
                splat[c.pixel] += beta * rho / std::f64::consts::PI * cos_p / dist2 * c.importance;
            }
        }
        // Over the whole image the pixel-boundary noise averages out.
        let total: f64 = splat.iter().sum::<f64>() / spp as f64;
        let want: f64 = expected.iter().sum();
        assert!(
            (total - want).abs() / want < 0.002,
            "image sum {total} vs {want}"
        );
        for i in 0..npix {
            let got = splat[i] / spp as f64;
            let rel = (got - expected[i]).abs() / expected[i];
            assert!(
                rel < 0.01,
                "{w}×{h} pixel {i}: light tracing {got}, closed form {}",
                expected[i]
            );
        }
    }
}
