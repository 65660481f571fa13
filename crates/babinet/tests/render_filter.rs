//! Reconstruction filters against their closed form: a camera looking at the straight edge of
//! an emitter (radiance L on one side of a vertical line through the image centre, black on the
//! other) sees, in the pixel whose centre is s pixels from the edge, L·C(s) with C the
//! normalised cumulative of the filter's 1-D profile — here integrated by Simpson's rule from
//! Mitsuba 3's definitions, independently of the sampler. With the filter ignored (a box) the
//! edge would be a one-pixel step.

use babinet::render::{render, RenderOptions};
use babinet::scene::mitsuba::load_scene_str;
use babinet::scene::Scene;
use std::path::Path;
use std::sync::atomic::AtomicBool;

const W: u32 = 16;

fn edge_scene(rfilter: &str, integrator: &str) -> String {
    // Camera at the origin looking along +z (local +x = world +x, which is the image's left
    // half: raster x < W/2); the emitter covers world x ∈ [0, 10] at z = 1, facing the camera.
    format!(
        r#"<scene version="3.0.0">
  <integrator type="{integrator}"><integer name="max_depth" value="1"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,0,0" target="0,0,1" up="0,1,0"/></transform>
    <film type="hdrfilm">
      <integer name="width" value="{W}"/><integer name="height" value="4"/>
      <string name="wavelength" value="550nm"/>
      {rfilter}
    </film>
    <sampler type="independent"><integer name="sample_count" value="8192"/></sampler>
  </sensor>
  <shape type="rectangle">
    <transform name="to_world">
      <scale x="5" y="10"/><rotate y="1" angle="180"/><translate x="5" z="1"/>
    </transform>
    <emitter type="area"><spectrum name="radiance" value="2"/></emitter>
  </shape>
</scene>"#
    )
}

fn scene(xml: &str) -> babinet::error::Result<Scene> {
    load_scene_str(xml, Path::new("edge.xml"), &[]).and_then(Scene::new)
}

/// Per column, the mean over the rows.
fn columns(scene: &Scene) -> Vec<f64> {
    let opts = RenderOptions {
        spp: None,
        seed: Some(5),
        threads: 0,
        first_sample: 0,
    };
    let out = render(scene, 0, &opts, &AtomicBool::new(false), &|_, _| {}).expect("render");
    let m = out.film.means();
    let h = m.len() / W as usize;
    (0..W as usize)
        .map(|x| (0..h).map(|y| m[y * W as usize + x]).sum::<f64>() / h as f64)
        .collect()
}

/// C(s) = ∫_{−r}^{s} g / ∫_{−r}^{r} g by composite Simpson (4000 intervals).
fn cumulative(g: impl Fn(f64) -> f64, r: f64, s: f64) -> f64 {
    let simpson = |a: f64, b: f64| {
        if b <= a {
            return 0.0;
        }
        let n = 4000;
        let h = (b - a) / n as f64;
        (0..=n)
            .map(|k| {
                let c = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                c * g(a + k as f64 * h)
            })
            .sum::<f64>()
            * h
            / 3.0
    };
    simpson(-r, s.min(r)) / simpson(-r, r)
}

#[test]
fn filtered_edges_follow_the_filters_cumulative() {
    let gauss = |s: f64| {
        move |x: f64| {
            let r = 4.0 * s;
            if x.abs() > r {
                0.0
            } else {
                (-x * x / (2.0 * s * s)).exp() - (-r * r / (2.0 * s * s)).exp()
            }
        }
    };
    let tent = |r: f64| move |x: f64| (1.0 - x.abs() / r).max(0.0);
    type Profile = Box<dyn Fn(f64) -> f64>;
    let cases: [(&str, Profile, f64); 4] = [
        ("", Box::new(|_| 1.0), 0.5), // no <rfilter>: babinet's box
        (r#"<rfilter type="gaussian"/>"#, Box::new(gauss(0.5)), 2.0),
        (
            r#"<rfilter type="gaussian"><float name="stddev" value="0.8"/></rfilter>"#,
            Box::new(gauss(0.8)),
            3.2,
        ),
        (
            r#"<rfilter type="tent"><float name="radius" value="1.5"/></rfilter>"#,
            Box::new(tent(1.5)),
            1.5,
        ),
    ];
    for (rfilter, g, r) in cases {
        let cols = columns(&scene(&edge_scene(rfilter, "path")).unwrap());
        // The emitted radiance at the film's 550 nm (Mitsuba's illuminant uplift of the value 2,
        // ≈ 2.10): the far-lit column, 7.5 pixels from the edge, beyond every filter here.
        let radiance = cols[0];
        assert!((radiance - 2.1).abs() < 0.05, "{radiance}");
        for (x, &v) in cols.iter().enumerate() {
            // Pixel x's centre is x + ½; the lit side is raster x < W/2.
            let s = W as f64 / 2.0 - (x as f64 + 0.5);
            let want = radiance * cumulative(&g, r, s);
            // 4 rows × 8192 samples of a Bernoulli times L: σ ≤ L/(2·181) = 0.0058.
            assert!(
                (v - want).abs() < 0.03,
                "{rfilter:?} column {x}: {v} vs {want}"
            );
        }
    }
}

#[test]
fn wide_filters_are_refused_by_the_bidirectional_integrators() {
    for integrator in ["bdpt", "ptracer"] {
        let s = scene(&edge_scene(r#"<rfilter type="gaussian"/>"#, integrator)).unwrap();
        let opts = RenderOptions {
            spp: Some(1),
            seed: None,
            threads: 1,
            first_sample: 0,
        };
        let err = render(&s, 0, &opts, &AtomicBool::new(false), &|_, _| {})
            .expect_err("refused")
            .to_string();
        assert!(
            err.starts_with("edge.xml:")
                && err
                    .contains("<rfilter type=\"gaussian\"> is implemented for the path integrator"),
            "{err}"
        );
        // A box filter renders.
        let s = scene(&edge_scene(r#"<rfilter type="box"/>"#, integrator)).unwrap();
        assert!(render(&s, 0, &opts, &AtomicBool::new(false), &|_, _| {}).is_ok());
    }
}

#[test]
fn filter_parameters_are_checked() {
    for (rfilter, expect) in [
        (
            r#"<rfilter type="gaussian"><float name="stddev" value="0"/></rfilter>"#,
            "stddev 0 must be in [0.001, 64] pixels",
        ),
        (
            // Its 1/σ² overflows: the Gaussian's rejection sampler used to spin forever.
            r#"<rfilter type="gaussian"><float name="stddev" value="1e-200"/></rfilter>"#,
            "stddev 1e-200 must be in [0.001, 64] pixels",
        ),
        (
            r#"<rfilter type="tent"><float name="radius" value="-1"/></rfilter>"#,
            "radius -1 must be in [0.001, 64] pixels",
        ),
        (
            r#"<rfilter type="box"><float name="radius" value="1"/></rfilter>"#,
            "radius",
        ),
        (
            r#"<rfilter type="gaussian"><float name="radius" value="1"/></rfilter>"#,
            "radius",
        ),
        (r#"<rfilter type="lanczos"/>"#, "lanczos"),
    ] {
        let err = scene(&edge_scene(rfilter, "path"))
            .expect_err("error")
            .to_string();
        assert!(
            err.starts_with("edge.xml:") && err.contains(expect),
            "{rfilter}: {err}"
        );
    }
}
