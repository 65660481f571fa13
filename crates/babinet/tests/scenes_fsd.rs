//! Issue 4 §4: every bundled FSD scene (scenes/fsd/*.xml) loads and renders — at a tiny film,
//! through the same loader and render call the CLI uses — and its diffraction scenes actually
//! diffract: with FSD on, light reaches the right wall away from the direct term that ray optics
//! alone cannot put there.

use babinet::render::{render, RenderOptions};
use babinet::scene::{mitsuba, Scene};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/fsd")
}

fn render_mean(path: &std::path::Path, defines: &[(&str, &str)], spp: u32) -> Vec<f64> {
    render_with_stats(path, defines, spp).0
}

fn render_with_stats(
    path: &std::path::Path,
    defines: &[(&str, &str)],
    spp: u32,
) -> (Vec<f64>, babinet::render::RenderStats) {
    let defines: Vec<(String, String)> = defines
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    let scene = Scene::new(mitsuba::load_scene(path, &defines).unwrap()).unwrap();
    let out = render(
        &scene,
        0,
        &RenderOptions {
            spp: Some(spp),
            ..Default::default()
        },
        &AtomicBool::new(false),
        &|_, _| {},
    )
    .unwrap();
    (out.film.means(), out.stats)
}

#[test]
fn every_fsd_scene_loads_and_renders() {
    let mut names: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xml"))
        .collect();
    names.sort();
    assert!(names.len() >= 12, "{} scenes", names.len());
    for path in names {
        let means = render_mean(&path, &[("res", "8")], 1);
        assert!(
            means.iter().all(|v| v.is_finite()),
            "{}: non-finite pixels",
            path.display()
        );
    }
}

#[test]
fn the_double_slit_diffracts_only_with_fsd_on() {
    let path = scenes_dir().join("fig8-double-slit.xml");
    let sum_off_centre = |fsd: &str| -> f64 {
        let res = 32usize;
        let m = render_mean(&path, &[("res", "32"), ("fsd", fsd), ("max_depth", "2")], 4);
        // The central row (the fringes), away from the central columns (the direct term).
        let row = res / 2;
        (0..res)
            .filter(|&c| (c as f64 - (res as f64 - 1.0) / 2.0).abs() > 2.0)
            .map(|c| m[row * res + c] + m[(row - 1) * res + c])
            .sum()
    };
    let (on, off) = (sum_off_centre("true"), sum_off_centre("false"));
    assert!(on > 0.0, "no diffracted light with FSD on");
    assert_eq!(off, 0.0, "ray optics put light beside the slits");
}

#[test]
fn bidirectional_renders_count_rays_and_fsd_lobes() {
    // Every light subpath of the Fig. 8 double slit meets the slits: ≥ 1 lobe per light subpath
    // with FSD on (light side), none with it off; at least the camera subpath's first ray per
    // sample. With one light subpath per sample (light_reuse 1), ≥ 1 lobe per sample.
    let path = scenes_dir().join("fig8-double-slit.xml");
    for (fsd, lobes) in [("true", true), ("false", false)] {
        let defines = [("res", "8"), ("fsd", fsd), ("light_reuse", "1")];
        let (_, stats) = render_with_stats(&path, &defines, 2);
        assert!(stats.rays >= stats.samples, "{fsd}: {stats:?}");
        if lobes {
            assert!(stats.fsd_lobes >= stats.samples * 9 / 10, "{stats:?}");
        } else {
            assert_eq!(stats.fsd_lobes, 0, "{stats:?}");
        }
    }
    // The scene's own light_reuse 4: four samples share each light subpath and its lobe at the
    // slits, so the lobes built fall to about a quarter per sample (plus the camera side's
    // ≈ 0.2 at connection ends near the screen's border).
    let (_, stats) = render_with_stats(&path, &[("res", "8")], 8);
    assert!(stats.fsd_lobes >= stats.samples / 4 * 9 / 10, "{stats:?}");
    assert!(stats.fsd_lobes < stats.samples * 6 / 10, "{stats:?}");
}
