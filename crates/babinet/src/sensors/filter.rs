//! Reconstruction filters of camera films (Mitsuba 3's `box`, `tent`, `gaussian`), applied by
//! filter importance sampling (Ernst et al. 2006, pbrt-v4 §8.8): a pixel's camera rays start
//! at offsets from its centre drawn from the normalised filter g(x)g(y)/G², each with weight
//! 1, so the pixel's mean is ∫ g·g·L / G² — the value Mitsuba's splatting and per-pixel weight
//! normalisation converge to (away from the image border, where Mitsuba renormalises over the
//! film and babinet's rays may start outside it). Every sample stays in its own pixel: rows
//! render independently and results do not depend on the thread count.
//!
//! Profiles, as Mitsuba 3 defines them (1-D; the 2-D filter is their product):
//! - `box`: uniform over the pixel (radius ½);
//! - `tent`: g(x) = max(0, 1 − |x|/r), `radius` r (default 1);
//! - `gaussian`: g(x) = max(0, e^{−x²/2s²} − e^{−r²/2s²}) with r = 4s, `stddev` s (default ½).

use crate::rng::SampleStream;
use glam::DVec2;

/// Mitsuba 3's default `tent` radius (pixels).
pub const DEFAULT_TENT_RADIUS: f64 = 1.0;
/// Mitsuba 3's default `gaussian` standard deviation (pixels).
pub const DEFAULT_GAUSSIAN_STDDEV: f64 = 0.5;
/// Mitsuba 3's `gaussian` radius in standard deviations.
pub const GAUSSIAN_RADIUS_STDDEVS: f64 = 4.0;
/// Accepted filter widths (tent radius, Gaussian stddev), in pixels. Below 10⁻³ pixel a filter
/// is a point sample (and below ~10⁻¹⁵⁴ the Gaussian's 1/σ² overflows, so its rejection sampler
/// never accepted: the render hung); above 64 it is far beyond any useful reconstruction filter.
pub const FILTER_WIDTH_RANGE: (f64, f64) = (1e-3, 64.0);

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ReconstructionFilter {
    /// One pixel, uniform: babinet's default (Mitsuba's is `gaussian`; write
    /// `<rfilter type="gaussian"/>` to match it).
    #[default]
    Box,
    Tent {
        radius: f64,
    },
    Gaussian {
        stddev: f64,
    },
}

impl ReconstructionFilter {
    /// Mitsuba's name of the filter.
    pub fn name(&self) -> &'static str {
        match self {
            ReconstructionFilter::Box => "box",
            ReconstructionFilter::Tent { .. } => "tent",
            ReconstructionFilter::Gaussian { .. } => "gaussian",
        }
    }

    /// Half-width of the support in pixels.
    pub fn radius(&self) -> f64 {
        match *self {
            ReconstructionFilter::Box => 0.5,
            ReconstructionFilter::Tent { radius } => radius,
            ReconstructionFilter::Gaussian { stddev } => GAUSSIAN_RADIUS_STDDEVS * stddev,
        }
    }

    /// The 1-D profile g(x) (unnormalised, Mitsuba's definition; 0 outside the radius).
    pub fn profile(&self, x: f64) -> f64 {
        let r = self.radius();
        if x.abs() > r {
            return 0.0;
        }
        match *self {
            ReconstructionFilter::Box => 1.0,
            ReconstructionFilter::Tent { radius } => (1.0 - x.abs() / radius).max(0.0),
            ReconstructionFilter::Gaussian { stddev } => {
                let a = -0.5 / (stddev * stddev);
                ((a * x * x).exp() - (a * r * r).exp()).max(0.0)
            }
        }
    }

    /// The film position of a camera ray for pixel (x, y) (pixel units, (0,0) the top-left
    /// corner): the box filter's uniform jitter over the pixel (two numbers, the position the
    /// renderer has always used), else an offset from the pixel's centre drawn exactly from the
    /// normalised filter (weight 1).
    pub fn film_position(&self, x: u32, y: u32, rng: &mut SampleStream) -> DVec2 {
        let corner = DVec2::new(x as f64, y as f64);
        match *self {
            ReconstructionFilter::Box => corner + rng.next_2d(),
            ReconstructionFilter::Tent { radius } => {
                let u = rng.next_2d();
                corner + DVec2::splat(0.5) + DVec2::new(tent(u.x), tent(u.y)) * radius
            }
            ReconstructionFilter::Gaussian { stddev } => {
                corner + DVec2::splat(0.5) + truncated_gaussian_pair(stddev, rng)
            }
        }
    }
}

/// The inverse CDF of the unit tent max(0, 1 − |t|) on [−1, 1].
fn tent(u: f64) -> f64 {
    if u < 0.5 {
        (2.0 * u).sqrt() - 1.0
    } else {
        1.0 - (2.0 * (1.0 - u)).sqrt()
    }
}

/// Two independent draws from Mitsuba's truncated, shifted Gaussian profile (module docs):
/// normal deviates (Box–Muller) each kept with probability 1 − e^{(x² − r²)/2s²}, the ratio of
/// the profile to the normal density's shape, and |x| ≤ r — exact rejection sampling, which
/// keeps 99.97 % of the proposals at r = 4s.
fn truncated_gaussian_pair(stddev: f64, rng: &mut SampleStream) -> DVec2 {
    let r = GAUSSIAN_RADIUS_STDDEVS * stddev;
    let a = 0.5 / (stddev * stddev);
    let mut out = [0.0; 2];
    let mut filled = 0;
    while filled < 2 {
        let (u, v) = (1.0 - rng.next_f64(), rng.next_f64()); // u ∈ (0, 1]
        let rho = stddev * (-2.0 * u.ln()).sqrt();
        let phi = std::f64::consts::TAU * v;
        for x in [rho * phi.cos(), rho * phi.sin()] {
            let keep = rng.next_f64() < -((x * x - r * r) * a).exp_m1();
            if filled < 2 && x.abs() <= r && keep {
                out[filled] = x;
                filled += 1;
            }
        }
    }
    DVec2::new(out[0], out[1])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::chi2::{chi2_survival, pearson_pooled};

    /// Offsets from the pixel centre follow the normalised filter: a χ² test of 40 bins per
    /// axis against the profile integrated by Simpson's rule (independent of the samplers), and
    /// the two axes uncorrelated; box positions stay the renderer's historical uniform jitter.
    #[test]
    fn film_positions_follow_the_filter() {
        let filters = [
            ReconstructionFilter::Tent { radius: 1.0 },
            ReconstructionFilter::Tent { radius: 1.7 },
            ReconstructionFilter::Gaussian { stddev: 0.5 },
            ReconstructionFilter::Gaussian { stddev: 0.3 },
        ];
        for f in filters {
            let r = f.radius();
            let bins = 40;
            let n = 200_000;
            let (mut hx, mut hy, mut xy) = (vec![0u64; bins], vec![0u64; bins], 0.0);
            for i in 0..n {
                let mut rng = SampleStream::new(3, 1, i);
                let p = f.film_position(7, 2, &mut rng) - DVec2::new(7.5, 2.5);
                assert!(p.x.abs() <= r && p.y.abs() <= r, "{f:?}: {p}");
                let bin = |t: f64| (((t + r) / (2.0 * r) * bins as f64) as usize).min(bins - 1);
                hx[bin(p.x)] += 1;
                hy[bin(p.y)] += 1;
                xy += p.x * p.y;
            }
            // Expected bin masses by Simpson's rule on the profile (64 intervals per bin).
            let mass = |b: usize| {
                let (lo, hi) = (
                    -r + 2.0 * r * b as f64 / bins as f64,
                    -r + 2.0 * r * (b + 1) as f64 / bins as f64,
                );
                let m = 64;
                let h = (hi - lo) / m as f64;
                (0..=m)
                    .map(|k| {
                        let c = if k == 0 || k == m {
                            1.0
                        } else if k % 2 == 1 {
                            4.0
                        } else {
                            2.0
                        };
                        c * f.profile(lo + k as f64 * h)
                    })
                    .sum::<f64>()
                    * h
                    / 3.0
            };
            let masses: Vec<f64> = (0..bins).map(mass).collect();
            let total: f64 = masses.iter().sum();
            let expected: Vec<f64> = masses.iter().map(|m| m / total * n as f64).collect();
            for h in [&hx, &hy] {
                let observed: Vec<f64> = h.iter().map(|&c| c as f64).collect();
                let (stat, dof, outside) = pearson_pooled(&observed, &expected, 5.0);
                let p = chi2_survival(dof as f64, stat);
                assert!(
                    p > 1e-4 && outside == 0.0,
                    "{f:?}: χ² {stat} on {dof}: p = {p}"
                );
            }
            // E[xy] = 0 for independent axes: |mean| ≲ 5 standard errors.
            let var = (0..bins)
                .map(|b| {
                    let c = -r + 2.0 * r * (b as f64 + 0.5) / bins as f64;
                    expected[b] / n as f64 * c * c
                })
                .sum::<f64>();
            assert!(
                (xy / n as f64).abs() < 5.0 * var / (n as f64).sqrt(),
                "{f:?}"
            );
        }
        // Box: the corner plus the stream's first two numbers, exactly.
        let mut a = SampleStream::new(9, 4, 2);
        let mut b = SampleStream::new(9, 4, 2);
        let p = ReconstructionFilter::Box.film_position(3, 5, &mut a);
        assert_eq!(p, DVec2::new(3.0, 5.0) + b.next_2d());
    }

    /// The profiles are Mitsuba 3's: tent 1 − |x|/r, Gaussian e^{−x²/2s²} − e^{−8} at r = 4s.
    #[test]
    fn profiles_are_mitsubas() {
        let t = ReconstructionFilter::Tent { radius: 2.0 };
        assert_eq!(
            (t.profile(0.0), t.profile(1.0), t.profile(2.5)),
            (1.0, 0.5, 0.0)
        );
        let g = ReconstructionFilter::Gaussian { stddev: 0.5 };
        assert_eq!(g.radius(), 2.0);
        assert!((g.profile(0.0) - (1.0 - (-8f64).exp())).abs() < 1e-15);
        assert!((g.profile(0.5) - ((-0.5f64).exp() - (-8f64).exp())).abs() < 1e-15);
        assert_eq!(g.profile(2.0), 0.0);
    }
}
