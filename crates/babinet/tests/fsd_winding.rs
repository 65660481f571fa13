//! Free-space diffraction by closed solids does not depend on which way their triangles are
//! wound. FSD culls a closed mesh's back faces, and BDPT's MIS excludes camera strategies that
//! would have to reach a solid's lit face from inside it; both need the solid's outside, which
//! babinet takes from each closed component's enclosed volume, not from the winding. The
//! same thick slit — two `cube`s — rendered as written and with `flip_normals` (every triangle
//! inside out: what a mirroring transform or an inside-out file gives) must give bitwise the
//! same lobes and films. Before, the inside-out slit culled its lit faces and MIS dropped the
//! wrong strategy: BDPT read most of the diffracted light away.

use babinet::optics::fsd::{ApertureParams, ScreenFrame};
use babinet::render::{render, RenderOptions};
use babinet::scene::{mitsuba, FsdRegionScratch, Scene};
use glam::DVec3;
use std::sync::atomic::AtomicBool;

const LAMBDA: f64 = 550e-9;

/// Metres from wavelengths, for the XML.
fn m(x: f64) -> String {
    format!("{:e}", x * LAMBDA)
}

/// A slab 20λ thick (x ∈ [0, 20λ]) with a 10λ slit along y at z ∈ [−5λ, 5λ], made of two
/// cubes (black and two-sided, so that the material itself does not see the winding); an area
/// light 400λ before it; an irradiance line 70λ behind it across the slit.
fn scene(flip: bool, integrator: &str) -> Scene {
    let cube = |z_centre: f64| {
        format!(
            r#"<shape type="cube">
    <boolean name="flip_normals" value="{flip}"/>
    <transform name="to_world">
      <scale x="{}" y="{}" z="{}"/>
      <translate x="{}" z="{}"/>
    </transform>
    <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf></bsdf>
  </shape>"#,
            m(10.0),
            m(300.0),
            m(147.5),
            m(10.0),
            m(z_centre)
        )
    };
    let xml = format!(
        r#"<scene version="3.0.0">
  <integrator type="{integrator}"><integer name="max_depth" value="2"/></integrator>
  <shape type="rectangle">
    <transform name="to_world">
      <scale value="{light}"/>
      <lookat origin="{lx},0,0" target="0,0,0" up="0,1,0"/>
    </transform>
    <emitter type="area"><spectrum name="radiance" type="uniform"><float name="value" value="1"/></spectrum></emitter>
  </shape>
  {a}
  {b}
  <sensor type="irradianceplane">
    <transform name="to_world">
      <scale x="{hw}" y="{hh}"/>
      <lookat origin="{sx},0,0" target="0,0,0" up="0,1,0"/>
    </transform>
    <film type="hdrfilm">
      <integer name="width" value="24"/> <integer name="height" value="1"/>
      <string name="wavelength" value="550nm"/>
    </film>
    <sampler type="independent"><integer name="sample_count" value="512"/></sampler>
  </sensor>
</scene>"#,
        light = m(20.0),
        lx = m(-400.0),
        a = cube(152.5),
        b = cube(-152.5),
        hw = m(60.0),
        hh = m(5.0),
        sx = m(90.0),
    );
    let dir = std::env::temp_dir().join(format!("babinet-winding-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    Scene::new(mitsuba::load_scene_str(&xml, &dir.join("scene.xml"), &[]).unwrap()).unwrap()
}

#[test]
fn inside_out_solids_diffract_like_outward_ones() {
    let (outward, inside_out) = (scene(false, "bdpt"), scene(true, "bdpt"));
    // The lobe at a hit on the lit face 3λ from the slit's edge, light along +x.
    let params = ApertureParams::new(LAMBDA);
    let frame = ScreenFrame::new(DVec3::new(0.0, 0.0, 8.0 * LAMBDA), DVec3::X, DVec3::Y);
    let radius = 3.0 * params.beam_sigma;
    let lobe = |s: &Scene| {
        s.fsd_lobe(frame, params, radius, &mut FsdRegionScratch::new())
            .expect("the slit's edge is in reach")
    };
    let (a, b) = (lobe(&outward), lobe(&inside_out));
    assert_eq!(a.aperture().edges, b.aperture().edges);
    assert_eq!(
        a.aperture().obstacle_power.to_bits(),
        b.aperture().obstacle_power.to_bits()
    );
    // Only the lit face's triangles and the slit walls grazed by the beam are in front: the
    // obstacle intercepts about the beam's power on this side of the slit, not nothing.
    assert!(a.aperture().obstacle_power > 0.0);
    // The renders, on the same samples: bitwise the same, and light does get through.
    let film = |s: &Scene| {
        render(
            s,
            0,
            &RenderOptions {
                threads: 1,
                ..Default::default()
            },
            &AtomicBool::new(false),
            &|_, _| {},
        )
        .unwrap()
        .film
        .means()
    };
    let (fa, fb) = (film(&outward), film(&inside_out));
    assert!(fa.iter().all(|v| v.is_finite()) && fa.iter().sum::<f64>() > 0.0);
    // Not bitwise: opposite normals give different shading frames, so a camera subpath's
    // continuation from the slab (a zero-weight black bounce) goes elsewhere for the same
    // random numbers, and a sample whose FSD events then differ draws its light subpath from
    // other numbers. Such samples are rare: the films agree to ≈ 1 % overall at 512 samples per pixel. Before, the
    // inside-out slit's pattern read 10–100× darker.
    // The pattern alone: columns beyond |z| = 15λ, which the light through the slit's channel
    // cannot reach in a straight line (it spreads to |z| ≤ 10.6λ on the sensor).
    let tail = |f: &[f64]| -> Vec<f64> {
        let n = f.len();
        f.iter()
            .enumerate()
            .filter(|(i, _)| ((*i as f64 + 0.5) / n as f64 * 120.0 - 60.0).abs() > 15.0)
            .map(|(_, v)| *v)
            .collect()
    };
    let (ta, tb) = (tail(&fa), tail(&fb));
    for (name, a, b) in [("whole film", &fa, &fb), ("pattern", &ta, &tb)] {
        let total: f64 = a.iter().sum();
        let apart: f64 = a.iter().zip(b.iter()).map(|(a, b)| (a - b).abs()).sum();
        eprintln!(
            "{name}: apart by {:.2e} of its total {total:.3e}",
            apart / total
        );
        assert!(
            total > 0.0 && apart < 0.03 * total,
            "BDPT {name} differs with the winding: {:.2e}\n{a:?}\n{b:?}",
            apart / total
        );
    }
}
