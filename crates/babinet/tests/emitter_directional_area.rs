//! The collimated beam `directionalarea` (Mitsuba 3) against closed forms: irradiance E⊥·cos θ
//! inside the beam's exact polygonal footprint and nothing outside, ∫E dA over any receiving plane
//! = power = exitance × area, emission positions uniform over the disk (χ² on equal-area cells),
//! consistent densities, and the XML plugin (nesting, flatness, Dirac lines).

use babinet::emitters::{DirectionalAreaEmitter, Emitter, SceneSphere};
use babinet::geometry::TriangleMesh;
use babinet::math::chi2::{chi2_survival, pearson_pooled};
use babinet::math::Frame;
use babinet::rng::SampleStream;
use babinet::scene::mitsuba::load_scene_str;
use babinet::spectrum::{SpectralMeasure, Spectrum};
use glam::{DVec2, DVec3, Vec3};
use std::f64::consts::PI;
use std::path::Path;

const LAMBDA: f64 = 550e-9;
const M: SpectralMeasure = SpectralMeasure::Continuous;
const BOUNDS: SceneSphere = SceneSphere {
    center: DVec3::ZERO,
    radius: 1.0,
};
/// Exitance (W/m² per nm).
const E: f64 = 3.5;
const N: usize = 256;
const RADIUS: f64 = 0.3;

/// A tilted regular N-gon disk (fan from the centre, vertex k at angle 2πk/N in the frame
/// (s, t) of `normal`), wound so that its geometric normal is `normal`.
struct Disk {
    center: DVec3,
    frame: Frame,
    mesh: TriangleMesh,
}

fn disk() -> Disk {
    let center = DVec3::new(0.1, -0.2, 0.3);
    let normal = DVec3::new(1.0, 0.5, -0.3).normalize();
    let frame = Frame::from_normal(normal);
    let at = |phi: f64| center + RADIUS * (phi.cos() * frame.s + phi.sin() * frame.t);
    let mut positions: Vec<Vec3> = vec![center.as_vec3()];
    for k in 0..N {
        positions.push(at(2.0 * PI * k as f64 / N as f64).as_vec3());
    }
    let n = N as u32;
    let mut indices: Vec<[u32; 3]> = (0..n).map(|k| [0, 1 + k, 1 + (k + 1) % n]).collect();
    let m = TriangleMesh {
        positions: positions.clone(),
        normals: None,
        uvs: None,
        indices: indices.clone(),
    };
    // Make the winding agree with `normal` whatever the handedness of `frame`.
    let [a, b, c] = m.vertices(0);
    if (b - a).cross(c - a).dot(normal) < 0.0 {
        indices.iter_mut().for_each(|t| t.swap(1, 2));
    }
    Disk {
        center,
        frame,
        mesh: TriangleMesh {
            positions,
            normals: None,
            uvs: None,
            indices,
        },
    }
}

fn polygon_area() -> f64 {
    0.5 * N as f64 * RADIUS * RADIUS * (2.0 * PI / N as f64).sin()
}

fn emitter(d: &Disk) -> Emitter {
    Emitter::DirectionalArea(
        DirectionalAreaEmitter::new(0, &d.mesh, Spectrum::Uniform(E)).expect("flat disk"),
    )
}

/// The emitter's normal (from the f32 vertices: within ~1e-7 of the disk's exact normal; the
/// receivers are placed along it).
fn normal_of(e: &Emitter) -> DVec3 {
    let Emitter::DirectionalArea(da) = e else {
        panic!("directionalarea");
    };
    assert!((da.normal - disk().frame.n).length() < 1e-6);
    da.normal
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn irradiance_inside_the_footprint_and_none_outside() {
    let d = disk();
    let e = emitter(&d);
    let n = normal_of(&e);
    assert!(e.is_delta());
    let apothem = RADIUS * (PI / N as f64).cos();
    for (i, h) in [1e-6, 0.05, 1.0, 37.0].into_iter().enumerate() {
        for k in 0..N {
            let vertex_dir = 2.0 * PI * k as f64 / N as f64;
            let mid_dir = vertex_dir + PI / N as f64;
            let lateral =
                |phi: f64, rho: f64| rho * (phi.cos() * d.frame.s + phi.sin() * d.frame.t);
            // Inside: at the centre, towards a vertex just inside the circumradius, towards an
            // edge midpoint just inside the apothem.
            let inside = [
                lateral(0.0, 0.0),
                lateral(vertex_dir, RADIUS * (1.0 - 1e-6)),
                lateral(mid_dir, apothem * (1.0 - 1e-6)),
                lateral(mid_dir + 0.3 * (i as f64), 0.5 * apothem),
            ];
            for l in inside {
                let p = d.center + l + n * h;
                let s = e
                    .sample_direct(p, LAMBDA, M, DVec2::new(0.3, 0.7))
                    .unwrap_or_else(|| panic!("h {h}, k {k}: inside the beam"));
                assert!(s.delta && s.pdf == 1.0);
                assert_eq!(s.value, E);
                assert!(
                    (s.wi + n).length() < 1e-12,
                    "wi = −normal (toward the emitter)"
                );
                assert!(
                    (s.dist - h).abs() < 1e-7 * (1.0 + h),
                    "dist {} vs {h}",
                    s.dist
                );
                // The sample point lies on the emitter plane, straight upstream.
                assert!((s.p - (d.center + l)).length() < 1e-6 * RADIUS.max(h));
                // Irradiance on receivers facing the beam (normal m): E⊥ cos θ, zero from behind.
                for m in [-n, (d.frame.s - n).normalize(), n] {
                    let irr = s.value * s.wi.dot(m).max(0.0);
                    let want = E * (-n.dot(m)).max(0.0);
                    assert!((irr - want).abs() <= 1e-12 * E, "{irr} vs {want}");
                }
            }
            // Outside: beyond the edge midpoint (inside the circle, outside the polygon: the
            // decision follows the emitter's own triangles), beyond the vertices, far away.
            let outside = [
                lateral(mid_dir, apothem * (1.0 + 1e-6)),
                lateral(vertex_dir, RADIUS * (1.0 + 1e-6)),
                lateral(mid_dir, 10.0 * RADIUS),
            ];
            for l in outside {
                let p = d.center + l + n * h;
                assert!(
                    e.sample_direct(p, LAMBDA, M, DVec2::new(0.3, 0.7))
                        .is_none(),
                    "h {h}, k {k}: outside the beam"
                );
            }
            // Behind the emitter: no light.
            let p = d.center + lateral(mid_dir, 0.5 * apothem) - n * h;
            assert!(e.sample_direct(p, LAMBDA, M, DVec2::ZERO).is_none());
        }
    }
    // Never hit by chance.
    let on = d.center + 0.1 * d.frame.s;
    assert_eq!(e.eval_area(LAMBDA, M, n, n), 0.0);
    assert_eq!(e.pdf_direct(on + n, on, n), 0.0);
}

/// All of the beam's power crosses any plane it meets: ∫ E(p) dA over an oblique receiving plane
/// (E = E⊥ cos θ inside the footprint, whose area is A / cos θ) equals M·A, the closed-form
/// power of the polygon.
#[test]
fn irradiance_integrates_to_the_power_over_an_oblique_plane() {
    let d = disk();
    let e = emitter(&d);
    let n = normal_of(&e);
    let area = polygon_area();
    assert!(close(e.power(LAMBDA, M, &BOUNDS), E * area, 1e-6));
    // The polygonal deficit against πr² is (2π/N)²/6 = 1.0e-4 at N = 256.
    assert!(close(area, PI * RADIUS * RADIUS, 1.1e-4));

    // Receiving plane through c + 2n, its normal m facing the beam at 50°.
    let theta = 50f64.to_radians();
    let m = -(theta.cos() * n + theta.sin() * d.frame.s).normalize();
    let rf = Frame::from_normal(m);
    let origin = d.center + 2.0 * n;
    let half = 1.2 * RADIUS / theta.cos(); // covers the stretched footprint
    let grid = 800;
    let cell = (2.0 * half / grid as f64).powi(2);
    let mut flux = 0.0;
    for i in 0..grid {
        for j in 0..grid {
            let u = -half + (i as f64 + 0.5) * 2.0 * half / grid as f64;
            let v = -half + (j as f64 + 0.5) * 2.0 * half / grid as f64;
            let p = origin + u * rf.s + v * rf.t;
            if let Some(s) = e.sample_direct(p, LAMBDA, M, DVec2::ZERO) {
                flux += s.value * s.wi.dot(m).max(0.0) * cell;
            }
        }
    }
    let power = e.power(LAMBDA, M, &BOUNDS);
    assert!(close(flux, power, 3e-3), "∫E dA {flux} vs power {power}");
}

/// Emission: positions uniform over the polygon (Pearson χ² on 16 sectors × 8 equal-area bands,
/// exact cell areas for the fan), direction the normal (a delta), weight M·A = power, densities
/// matching `pdf_emission`.
#[test]
fn emission_positions_are_uniform_over_the_disk() {
    let d = disk();
    let e = emitter(&d);
    let n = normal_of(&e);
    let area = polygon_area();
    let (sectors, bands) = (16usize, 8usize);
    let mut observed = vec![0.0; sectors * bands];
    let samples = 256_000u64;
    let apothem = RADIUS * (PI / N as f64).cos();
    for i in 0..samples {
        let mut rng = SampleStream::new(7, 0, i);
        let s = e
            .sample_emission(rng.next_2d(), rng.next_2d(), LAMBDA, M, &BOUNDS)
            .expect("sample");
        assert!(s.delta_dir && !s.delta_pos);
        assert!((s.direction - n).length() < 1e-12 && (s.normal - n).length() < 1e-12);
        assert!(close(s.pdf_pos, 1.0 / area, 1e-6) && s.pdf_dir == 1.0);
        assert_eq!(
            e.pdf_emission(s.origin, s.normal, s.direction, &BOUNDS),
            (s.pdf_pos, s.pdf_dir)
        );
        assert!(close(s.weight, E * area, 1e-6));
        let q = s.origin - d.center;
        assert!(q.dot(n).abs() < 1e-6 * RADIUS, "in the plane");
        let (x, y) = (q.dot(d.frame.s), q.dot(d.frame.t));
        let phi = y.atan2(x).rem_euclid(2.0 * PI);
        let k = ((phi / (2.0 * PI) * N as f64) as usize).min(N - 1);
        // Distance ratio to the boundary along the fan triangle's apothem: bands of s² width.
        let mid = (k as f64 + 0.5) * 2.0 * PI / N as f64;
        let ratio = (x * mid.cos() + y * mid.sin()) / apothem;
        assert!(ratio <= 1.0 + 1e-5, "inside the polygon");
        let band = ((ratio * ratio).clamp(0.0, 1.0 - 1e-12) * bands as f64) as usize;
        let sector = k * sectors / N;
        observed[sector * bands + band] += 1.0;
    }
    let expected = vec![samples as f64 / (sectors * bands) as f64; sectors * bands];
    let (stat, dof, _) = pearson_pooled(&observed, &expected, 5.0);
    let p = chi2_survival(dof as f64, stat);
    assert!(p > 1e-4, "χ² = {stat:.1} with {dof} dof, p = {p:.2e}");
}

fn load(xml: &str) -> babinet::error::Result<babinet::scene::SceneDescription> {
    load_scene_str(xml, Path::new("directionalarea.xml"), &[])
}

#[test]
fn xml_plugin_on_a_disk_with_dirac_lines() {
    let r = 80e-6;
    let xml = format!(
        r#"<scene version="3.0.0">
    <shape type="disk" id="beam">
        <integer name="segments" value="256"/>
        <transform name="to_world">
            <scale value="{r}"/>
            <rotate y="1" angle="90"/>
            <translate x="-0.005" y="0.001"/>
        </transform>
        <emitter type="directionalarea">
            <spectrum name="radiance" type="lines" value="475nm:1.0, 535nm:2.0, 620nm:0.5"/>
        </emitter>
    </shape>
</scene>"#
    );
    let desc = load(&xml).expect("loads");
    assert_eq!(desc.emitters.len(), 1);
    assert_eq!(desc.shapes[0].emitter, Some(0));
    let e = &desc.emitters[0];
    let Emitter::DirectionalArea(da) = e else {
        panic!("expected a directionalarea emitter, got {e:?}");
    };
    // rotate y by 90° takes the disk's +z normal to +x.
    assert!((da.normal - DVec3::X).length() < 1e-6, "{:?}", da.normal);
    let area = 0.5 * 256.0 * r * r * (2.0 * PI / 256.0).sin();
    assert!(close(da.area(), area, 1e-5));
    let line = SpectralMeasure::Line;
    assert!(close(e.power(535e-9, line, &BOUNDS), 2.0 * area, 1e-5));
    assert!(close(e.power(620e-9, line, &BOUNDS), 0.5 * area, 1e-5));
    assert_eq!(e.power(550e-9, line, &BOUNDS), 0.0);
    // On the beam axis downstream: the line's exitance; off the 80 µm beam: nothing.
    let p = DVec3::new(0.004, 0.001 + 0.5 * r, 0.0);
    let s = e
        .sample_direct(p, 475e-9, line, DVec2::ZERO)
        .expect("in the beam");
    assert!(s.delta && close(s.value, 1.0, 1e-12) && (s.wi + DVec3::X).length() < 1e-6);
    assert!(close(s.dist, 0.009, 1e-6));
    let off = DVec3::new(0.004, 0.001 + 1.1 * r, 0.0);
    assert!(e.sample_direct(off, 475e-9, line, DVec2::ZERO).is_none());
    let upstream = DVec3::new(-0.006, 0.001, 0.0);
    assert!(e
        .sample_direct(upstream, 475e-9, line, DVec2::ZERO)
        .is_none());
}

#[test]
fn xml_plugin_errors() {
    let err = |xml: &str| load(xml).expect_err("must fail").to_string();
    let top = err(r#"<scene version="3.0.0"><emitter type="directionalarea"/></scene>"#);
    assert!(top.contains("must be nested inside a <shape>"), "{top}");
    let curved = err(r#"<scene version="3.0.0"><shape type="sphere">
        <emitter type="directionalarea"/></shape></scene>"#);
    assert!(curved.contains("not flat"), "{curved}");
    let tw = err(r#"<scene version="3.0.0"><shape type="rectangle">
        <emitter type="directionalarea"><transform name="to_world"><translate x="1"/></transform>
        </emitter></shape></scene>"#);
    assert!(tw.contains("'to_world' is not allowed"), "{tw}");
    let typo = err(r#"<scene version="3.0.0"><shape type="rectangle">
        <emitter type="directionalarea"><float name="irradiance" value="1"/></emitter>
        </shape></scene>"#);
    assert!(typo.contains("irradiance"), "{typo}");
    // A rectangle works, with the default exitance (D65 × 1) and normal +z.
    let ok = load(
        r#"<scene version="3.0.0"><shape type="rectangle">
        <emitter type="directionalarea"/></shape></scene>"#,
    )
    .expect("rectangle");
    let Emitter::DirectionalArea(da) = &ok.emitters[0] else {
        panic!("directionalarea");
    };
    assert!((da.normal - DVec3::Z).length() < 1e-9 && close(da.area(), 4.0, 1e-6));
}

/// End to end through the XML loader and the path integrator: an irradiance camera looking at a
/// black floor lit by a beam at 30° from the vertical records exactly E⊥·cos 30° inside the
/// elliptical footprint (every sample: the light is a delta; 1e-6 covers the f32 normal) and
/// nothing outside.
#[test]
fn rendered_irradiance_of_an_oblique_beam_on_a_floor() {
    use babinet::render::{render, RenderOptions};
    use babinet::scene::Scene;
    use std::sync::atomic::AtomicBool;
    let (a, e) = (0.3, 2.5);
    let tilt = 30f64.to_radians();
    // rotate y by 150° sends the disk normal +z to (sin 150°, 0, cos 150°) = (0.5, 0, −0.866); the
    // axis from the centre meets the floor z = 0 at the origin.
    let cx = -2.0 * tilt.tan();
    let res = 32usize;
    let xml = format!(
        r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <string name="measure" value="irradiance"/>
        <float name="fov" value="60"/>
        <transform name="to_world"><lookat origin="0, 0, 1" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm"><integer name="width" value="{res}"/><integer name="height" value="{res}"/>
            <string name="wavelength" value="550nm"/></film>
    </sensor>
    <shape type="rectangle" id="floor">
        <transform name="to_world"><scale value="10"/></transform>
        <bsdf type="diffuse"><float name="reflectance" value="0"/></bsdf>
    </shape>
    <shape type="disk" id="beam">
        <integer name="segments" value="256"/>
        <transform name="to_world">
            <scale value="{a}"/><rotate y="1" angle="150"/><translate x="{cx}" z="2"/>
        </transform>
        <bsdf type="diffuse"><float name="reflectance" value="0"/></bsdf>
        <emitter type="directionalarea">
            <spectrum name="radiance" type="uniform"><float name="value" value="{e}"/></spectrum>
        </emitter>
    </shape>
</scene>"#
    );
    let scene = Scene::new(load(&xml).expect("loads")).expect("scene");
    let opts = RenderOptions {
        spp: Some(4),
        seed: Some(1),
        threads: 1,
        first_sample: 0,
    };
    let out = render(&scene, 0, &opts, &AtomicBool::new(false), &|_, _| {}).expect("render");
    let img = out.film.means();
    let t = 30f64.to_radians().tan(); // half field at the floor (camera 1 above it, fov 60°)
    let pixel = 2.0 * t / res as f64;
    let (ax, ay) = (a / tilt.cos(), a); // footprint semi-axes
    let (mut inside, mut outside) = (0, 0);
    for j in 0..res {
        for i in 0..res {
            // lookat: image column 0 looks toward camera +x = up × dir = y × (−z) = −x world.
            let x = -(1.0 - 2.0 * (i as f64 + 0.5) / res as f64) * t;
            let y = (1.0 - 2.0 * (j as f64 + 0.5) / res as f64) * t;
            let r = ((x / ax).powi(2) + (y / ay).powi(2)).sqrt();
            let margin = 1.5 * pixel / ay;
            let got = img[j * res + i];
            if r < 1.0 - margin {
                inside += 1;
                assert!(close(got, e * tilt.cos(), 1e-6), "({i}, {j}) inside: {got}");
            } else if r > 1.0 + margin {
                outside += 1;
                assert_eq!(got, 0.0, "({i}, {j}) outside");
            }
        }
    }
    assert!(
        inside > 100 && outside > 300,
        "{inside} inside, {outside} outside"
    );
}
