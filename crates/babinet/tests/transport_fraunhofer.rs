//! Issue 4 §5: free-space diffraction *in light transport* against an independent Fraunhofer
//! reference. A narrow spot light 15 000λ away lights a thin screen with a double slit (or a
//! square hole); a virtual irradiance plane 5 000λ behind the screen records a line across the
//! pattern. The reference is brute-force quadrature of the Fraunhofer integral (FSD Eq. 21 with
//! the exact Gaussian, no edge formula, no PLA) of the aperture lit by a beam of σ = 25λ centred
//! at each point y where light meets the screen — Babinet's principle turns the obstacle's
//! diffracted field into the aperture's outside the central lobe — summed over the spot's
//! footprint and mapped to irradiance on the plane (I·cos θ_o·cos θ_x/r²). The render must put
//! the fringes where the reference does (1 %) with the right relative heights (10 %).

use babinet::render::{render, RenderOptions};
use babinet::scene::{mitsuba, Scene};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;
use std::sync::atomic::AtomicBool;

const LAMBDA: f64 = 550e-9;
const SIGMA: f64 = 25.0; // beam σ in wavelengths (FSD §6)
const LIGHT_DISTANCE: f64 = 15_000.0;
const SENSOR_DISTANCE: f64 = 5_000.0;
/// Spot cone: a footprint of ≈ 10λ radius, small against σ, so every light path meets the
/// aperture with nearly the same beam weight (low variance per pixel).
const CUTOFF_DEG: f64 = 0.04;
const SCREEN_HALF: f64 = 400.0;
const SENSOR_HALF_HEIGHT: f64 = 5.0;
const PIXELS: usize = 200;

/// A screen in the plane x = 0 (screen coordinates (u, v) = world (z, y), in wavelengths) cut
/// from a grid of cells; `open(i, j)` removes cell (i, j). Written as OBJ in metres.
fn screen_obj(u: &[f64], v: &[f64], open: impl Fn(usize, usize) -> bool) -> String {
    let mut s = String::new();
    for &vv in v {
        for &uu in u {
            s += &format!("v 0 {:e} {:e}\n", vv * LAMBDA, uu * LAMBDA);
        }
    }
    let id = |i: usize, j: usize| j * u.len() + i + 1;
    for j in 0..v.len() - 1 {
        for i in 0..u.len() - 1 {
            if open(i, j) {
                continue;
            }
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            s += &format!("f {a} {b} {c}\nf {a} {c} {d}\n");
        }
    }
    s
}

/// The scene: spot light at x = −15 000λ aimed at the aperture, screen at x = 0, virtual plane
/// at x = 5 000λ facing the screen, spanning ±`half_width` along z (columns) and ±5λ along y
/// (thin: the line pattern of a slit falls off within tens of λ across it).
fn scene(obj: &str, name: &str, half_width: f64, integrator: &str) -> Scene {
    scene_with_depth(obj, name, half_width, integrator, 2)
}

/// [`scene`] with paths of up to `max_depth` segments (2: light → screen → sensor).
fn scene_with_depth(
    obj: &str,
    name: &str,
    half_width: f64,
    integrator: &str,
    max_depth: u32,
) -> Scene {
    let dir = std::env::temp_dir().join(format!("babinet-transport-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = dir.join("screen.obj");
    std::fs::write(&mesh, obj).unwrap();
    let l = |x: f64| format!("{:e}", x * LAMBDA);
    let xml = format!(
        r#"<scene version="3.0.0">
  <integrator type="{integrator}"><integer name="max_depth" value="{max_depth}"/></integrator>
  <emitter type="spot">
    <transform name="to_world"><lookat origin="{lx},0,0" target="0,0,0" up="0,1,0"/></transform>
    <spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum>
    <float name="cutoff_angle" value="{CUTOFF_DEG}"/>
    <float name="beam_width" value="{CUTOFF_DEG}"/>
  </emitter>
  <shape type="obj">
    <string name="filename" value="{mesh}"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
  </shape>
  <sensor type="irradianceplane">
    <transform name="to_world">
      <scale x="{hw}" y="{hh}"/>
      <lookat origin="{sx},0,0" target="0,0,0" up="0,1,0"/>
    </transform>
    <film type="hdrfilm">
      <integer name="width" value="{PIXELS}"/> <integer name="height" value="1"/>
      <string name="wavelength" value="550nm"/>
    </film>
    <sampler type="independent"><integer name="sample_count" value="24"/></sampler>
  </sensor>
</scene>"#,
        lx = l(-LIGHT_DISTANCE),
        sx = l(SENSOR_DISTANCE),
        hw = l(half_width),
        hh = l(SENSOR_HALF_HEIGHT),
        mesh = mesh.display(),
    );
    let desc = mitsuba::load_scene_str(&xml, &dir.join("scene.xml"), &[]).unwrap();
    Scene::new(desc).unwrap()
}

/// Sensor column centres along world z, in wavelengths (column 0 at local x = −1).
fn columns(half_width: f64) -> Vec<f64> {
    (0..PIXELS)
        .map(|i| -half_width + (i as f64 + 0.5) * 2.0 * half_width / PIXELS as f64)
        .collect()
}

fn render_profile(scene: &Scene, spp: u32, threads: usize) -> Vec<f64> {
    let out = render(
        scene,
        0,
        &RenderOptions {
            spp: Some(spp),
            threads,
            ..Default::default()
        },
        &AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap();
    out.film.means()
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Aperture rectangles [u0, u1] × [v0, v1] (wavelengths) → quadrature points (u, v, weight).
fn aperture_points(rects: &[[f64; 4]], nu: usize, nv: usize) -> Vec<(f64, f64, f64)> {
    let (gu, gv) = (gauss_legendre(nu), gauss_legendre(nv));
    let mut pts = Vec::new();
    for r in rects {
        let (cu, hu) = (0.5 * (r[0] + r[1]), 0.5 * (r[1] - r[0]));
        let (cv, hv) = (0.5 * (r[2] + r[3]), 0.5 * (r[3] - r[2]));
        for &(xu, wu) in &gu {
            for &(xv, wv) in &gv {
                pts.push((cu + hu * xu, cv + hv * xv, wu * wv * hu * hv));
            }
        }
    }
    pts
}

/// Reference irradiance at sensor points (z along the plane, y = 0), up to a constant:
/// Σ_y |∫_A e^{−|q−y|²/2σ²} e^{ik[z_q(1−cos θ_o) − ξ·q⊥]} d²q|² cos θ_o cos θ_x / r² over hit
/// points y of the spot's footprint outside the aperture (FSD Eq. 21 per beam, Babinet).
fn reference_profile(rects: &[[f64; 4]], xs: &[f64]) -> Vec<f64> {
    let k = 2.0 * PI; // wavelengths as the length unit
    let light = DVec3::new(-LIGHT_DISTANCE, 0.0, 0.0);
    let footprint = LIGHT_DISTANCE * CUTOFF_DEG.to_radians().tan();
    // Gauss–Legendre orders per rectangle: the phase k ξ·q varies by up to 2π·width across
    // it (|ξ| < 1), so ~3 nodes per wavelength plus a margin integrate it to ≪ 1 %.
    let q: Vec<(f64, f64, f64)> = rects
        .iter()
        .flat_map(|r| {
            let n = |w: f64| (3.0 * w).ceil() as usize + 8;
            aperture_points(&[*r], n(r[1] - r[0]), n(r[3] - r[2]).max(24))
        })
        .collect();
    let inside = |u: f64, v: f64| {
        rects
            .iter()
            .any(|r| u > r[0] && u < r[1] && v > r[2] && v < r[3])
    };
    let h = 0.5;
    let n = (footprint / h).ceil() as i64;
    let mut out = vec![0.0; xs.len()];
    for iu in -n..=n {
        for iv in -n..=n {
            let (yu, yv) = (iu as f64 * h, iv as f64 * h);
            if yu * yu + yv * yv > footprint * footprint || inside(yu, yv) {
                continue;
            }
            // World: screen (u, v) = (z, y) at x = 0.
            let y = DVec3::new(0.0, yv, yu);
            let ez = (y - light).normalize();
            let ex = DVec3::Y.cross(ez).normalize();
            let ey = ez.cross(ex);
            // The renderer's lobe is per unit intercepted power: f = ŵ/P_Ā (FSD Eq. 31).
            let beam_in_aperture: f64 = q
                .iter()
                .map(|&(qu, qv, wq)| {
                    let d2 = (qu - yu).powi(2) + (qv - yv).powi(2);
                    (-d2 / (SIGMA * SIGMA)).exp() * wq
                })
                .sum();
            let obstacle_power = PI * SIGMA * SIGMA - beam_in_aperture;
            for (o, &xz) in out.iter_mut().zip(xs) {
                let x = DVec3::new(SENSOR_DISTANCE, 0.0, xz);
                let d = x - y;
                let r = d.length();
                let w = d / r;
                let cos_o = w.dot(ez);
                let xi = DVec2::new(w.dot(ex), w.dot(ey));
                let (mut re, mut im) = (0.0, 0.0);
                for &(qu, qv, wq) in &q {
                    let p = DVec3::new(0.0, qv, qu) - y;
                    let qs = DVec2::new(p.dot(ex), p.dot(ey));
                    let depth = p.dot(ez);
                    let amp = (-qs.length_squared() / (2.0 * SIGMA * SIGMA)).exp() * wq;
                    let phase = k * (depth * (1.0 - cos_o) - xi.dot(qs));
                    let (s, c) = phase.sin_cos();
                    re += amp * c;
                    im += amp * s;
                }
                let cos_x = w.x; // sensor normal −x faces the screen
                *o += (re * re + im * im) * cos_o * cos_x / (r * r * obstacle_power);
            }
        }
    }
    out
}

/// Least-squares parabola through f over columns [i − w, i + w]: (vertex x, vertex value).
fn parabola_peak(xs: &[f64], f: &[f64], i: usize, w: usize) -> (f64, f64) {
    let (lo, hi) = (i.saturating_sub(w), (i + w).min(f.len() - 1));
    let x0 = xs[i];
    // Normal equations for f ≈ a + b t + c t², t = x − x0.
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for j in lo..=hi {
        let t = xs[j] - x0;
        let p = [1.0, t, t * t];
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += p[a] * p[b];
            }
            r[a] += p[a] * f[j];
        }
    }
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let solve = |k: usize| {
        let mut mk = m;
        for a in 0..3 {
            mk[a][k] = r[a];
        }
        det(&mk) / d
    };
    let (a, b, c) = (solve(0), solve(1), solve(2));
    let t = if c < 0.0 {
        (-b / (2.0 * c)).clamp(xs[lo] - x0, xs[hi] - x0)
    } else {
        0.0
    };
    (x0 + t, a + b * t + c * t * t)
}

/// Local maxima of `f` at x > `min_x` (strict neighbours), refined by [`parabola_peak`].
fn peaks(xs: &[f64], f: &[f64], min_x: f64, w: usize) -> Vec<(f64, f64)> {
    (1..f.len() - 1)
        .filter(|&i| xs[i] > min_x && f[i] > f[i - 1] && f[i] >= f[i + 1])
        .map(|i| parabola_peak(xs, f, i, w))
        .collect()
}

/// The rendered maximum near a reference peak at `x`: the largest column within ±`search`,
/// refined by the same parabola fit.
fn peak_near(xs: &[f64], f: &[f64], x: f64, search: f64, w: usize) -> (f64, f64) {
    let i = (0..f.len())
        .filter(|&i| (xs[i] - x).abs() <= search)
        .max_by(|&a, &b| f[a].total_cmp(&f[b]))
        .expect("columns near the peak");
    parabola_peak(xs, f, i, w)
}

/// Folds a profile symmetric about z = 0 onto z > 0 (mean of both sides: halves the noise).
fn fold(f: &[f64]) -> Vec<f64> {
    let n = f.len();
    (0..n).map(|i| 0.5 * (f[i] + f[n - 1 - i])).collect()
}

fn check_orders(name: &str, rects: &[[f64; 4]], obj: &str, half_width: f64, min_x: f64, w: usize) {
    let xs = columns(half_width);
    let scene = scene(obj, name, half_width, "bdpt");
    let spp = std::env::var("BABINET_TRANSPORT_SPP")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(48);
    let rendered = fold(&render_profile(&scene, spp, 0));
    let reference = fold(&reference_profile(rects, &xs));
    if std::env::var_os("BABINET_PROFILE_DUMP").is_some() {
        let scale = rendered[PIXELS * 3 / 4] / reference[PIXELS * 3 / 4];
        for ((x, r), m) in xs.iter().zip(&reference).zip(&rendered) {
            eprintln!("{name} {x:.1} {:.5e} {m:.5e}", r * scale);
        }
    }
    let pr = peaks(&xs, &reference, min_x, w);
    eprintln!("{name}: reference orders {pr:?}");
    assert!(pr.len() >= 3, "{name}: reference has {} orders", pr.len());
    let matched: Vec<(f64, f64)> = pr[..3]
        .iter()
        .map(|&(x, _)| peak_near(&xs, &rendered, x, 0.15 * x, w))
        .collect();
    eprintln!("{name}: rendered orders  {matched:?}");
    for (m, (&(xr, _), &(xm, _))) in pr[..3].iter().zip(&matched).enumerate() {
        let err = (xm - xr).abs() / xr;
        assert!(
            err < 0.01,
            "{name}: order {} at {xm:.1}λ, reference {xr:.1}λ ({:.2} %)",
            m + 1,
            100.0 * err
        );
    }
    for m in 1..3 {
        let ratio_r = pr[m].1 / pr[0].1;
        let ratio_m = matched[m].1 / matched[0].1;
        let err = (ratio_m / ratio_r - 1.0).abs();
        assert!(
            err < 0.10,
            "{name}: order {} / order 1 = {ratio_m:.4}, reference {ratio_r:.4} ({:.1} %)",
            m + 1,
            100.0 * err
        );
    }
}

#[test]
fn double_slit_fringes_match_fraunhofer() {
    // 1λ slits, 5λ apart, 40λ long: orders at sin θ = 0.2, 0.4, 0.6.
    let u = [-SCREEN_HALF, -3.0, -2.0, 2.0, 3.0, SCREEN_HALF];
    let v = [-SCREEN_HALF, -20.0, 20.0, SCREEN_HALF];
    let obj = screen_obj(&u, &v, |i, j| j == 1 && (i == 1 || i == 3));
    let rects = [[-3.0, -2.0, -20.0, 20.0], [2.0, 3.0, -20.0, 20.0]];
    check_orders("double-slit", &rects, &obj, 4_500.0, 500.0, 6);
}

#[test]
fn square_aperture_side_lobes_match_fraunhofer() {
    // 8λ square: side lobes of sinc² at sin θ ≈ 0.18, 0.31, 0.43.
    let u = [-SCREEN_HALF, -4.0, 4.0, SCREEN_HALF];
    let obj = screen_obj(&u, &u, |i, j| i == 1 && j == 1);
    let rects = [[-4.0, 4.0, -4.0, 4.0]];
    check_orders("square", &rects, &obj, 3_600.0, 500.0, 3);
}

/// The same double slit with the screen's one-sided material facing away from the light: its
/// sampling fails at every light vertex that picks the material (1 − p = 10 % of them), and
/// such a vertex must still connect (its FSD-labelled connections carry the diffraction); the
/// pattern must equal the one with the material facing the light (reflectance 0 on both sides,
/// and an open sheet diffracts either way). Dropping those vertices made it 5.7 % darker.
#[test]
fn a_material_that_cannot_continue_keeps_its_vertex() {
    let u = [-SCREEN_HALF, -3.0, -2.0, 2.0, 3.0, SCREEN_HALF];
    let v = [-SCREEN_HALF, -20.0, 20.0, SCREEN_HALF];
    let front = screen_obj(&u, &v, |i, j| j == 1 && (i == 1 || i == 3));
    // The same faces wound the other way: normals toward +x, away from the light.
    let back: String = front
        .lines()
        .map(|l| match l.strip_prefix("f ") {
            Some(f) => {
                let ids: Vec<&str> = f.split(' ').collect();
                format!("f {} {} {}\n", ids[0], ids[2], ids[1])
            }
            None => format!("{l}\n"),
        })
        .collect();
    // Depth 3: the screen vertex samples a continuation (at depth 2 it is the last vertex).
    let sum = |obj: &str, name: &str| -> f64 {
        let f = fold(&render_profile(
            &scene_with_depth(obj, name, 4_500.0, "bdpt", 3),
            8,
            0,
        ));
        columns(4_500.0)
            .iter()
            .zip(&f)
            .filter(|(x, _)| **x > 500.0)
            .map(|(_, v)| v)
            .sum()
    };
    let (a, b) = (sum(&front, "side-front"), sum(&back, "side-back"));
    eprintln!("sums {a:e} {b:e}");
    assert!(
        (b / a - 1.0).abs() < 0.01,
        "facing away {b:e} vs facing the light {a:e}"
    );
}

#[test]
fn light_tracer_and_bdpt_agree_and_threads_do_not_matter() {
    let u = [-SCREEN_HALF, -3.0, -2.0, 2.0, 3.0, SCREEN_HALF];
    let v = [-SCREEN_HALF, -20.0, 20.0, SCREEN_HALF];
    let obj = screen_obj(&u, &v, |i, j| j == 1 && (i == 1 || i == 3));
    let bdpt = scene(&obj, "agree-bdpt", 4_500.0, "bdpt");
    let one = render_profile(&bdpt, 4, 1);
    let two = render_profile(&bdpt, 4, 2);
    assert_eq!(one, two, "BDPT film depends on the thread count");
    let light = scene(&obj, "agree-light", 4_500.0, "ptracer");
    let l1 = render_profile(&light, 2, 1);
    let l2 = render_profile(&light, 2, 2);
    assert_eq!(l1, l2, "light-tracer film depends on the thread count");
    // Both estimate the same irradiance: compare totals over the pattern away from the centre
    // (the light tracer splats, so compare sums over many pixels).
    let lt = fold(&render_profile(&light, 32, 0));
    let bd = fold(&render_profile(&bdpt, 8, 0));
    let xs = columns(4_500.0);
    let sum = |f: &[f64]| -> f64 {
        xs.iter()
            .zip(f)
            .filter(|(x, _)| **x > 500.0)
            .map(|(_, v)| v)
            .sum()
    };
    let (a, b) = (sum(&lt), sum(&bd));
    assert!(
        (a / b - 1.0).abs() < 0.05,
        "light tracer {a:e} vs BDPT {b:e}"
    );
}
