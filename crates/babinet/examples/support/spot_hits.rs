//! Shared by the `fsd_scene_hits` and `fsd_weight_tails` harnesses: a scene loaded from the
//! command line, and the hits the Fig. 8 spot light makes on its screen.

use babinet::optics::fsd::ScreenFrame;
use babinet::scene::{mitsuba, Scene};
use glam::DVec3;

/// The Fig. 8 screen plane and the spot footprint on it (scenes/fsd/make_scenes.py).
pub const SCREEN_X: f64 = 0.00275;
pub const FOOTPRINT_RADIUS: f64 = 14e-6;
pub const WAVELENGTH: f64 = 550e-9;

/// The scene at `path`, or its error printed and exit status 1.
pub fn load_or_exit(path: &str) -> Scene {
    match mitsuba::load_scene(path.as_ref(), &[]).and_then(Scene::new) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}

/// A fixed LCG (Knuth's MMIX constants): the same numbers every run.
pub struct Lcg(u64);

impl Lcg {
    pub fn new() -> Lcg {
        Lcg(12_345)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` points uniform over the spot's footprint on the screen plane.
pub fn footprint_points(n: usize, rng: &mut Lcg) -> Vec<DVec3> {
    (0..n)
        .map(|_| {
            let (r, a) = (
                FOOTPRINT_RADIUS * rng.uniform().sqrt(),
                std::f64::consts::TAU * rng.uniform(),
            );
            DVec3::new(SCREEN_X, r * a.cos(), r * a.sin())
        })
        .collect()
}

/// The screen frame of a hit for light along +x.
pub fn frame(p: DVec3) -> ScreenFrame {
    ScreenFrame::new(p, DVec3::X, DVec3::Y)
}
