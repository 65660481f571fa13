//! Free-space diffraction as a light-transport interaction (FSD paper §4.1, §6 "Practical
//! considerations", "Direct and diffracted terms"): at a hit of light travelling along ẑ, the
//! FSD BSDF of the triangles around the hit, the exit point moved into the opening, and the
//! share of the intercepted power left to the surface material.
//!
//! Energy bookkeeping (docs/transport.md §2). The kernel at a hit is
//! K(ẑ → ω) = f_FSD(ẑ; ω) + s·f_mat(ω), with the diffracted albedo a = P_diffracted/P_Ā =
//! E[FSD sample weight] and s = 1 − a, so diffracted + material share = intercepted power for a
//! white material (the paper only requires the material albedo to be low enough, §6). a is not
//! known in closed form (∫ŵ has no closed form for a polygon), so s is replaced by the unbiased
//! estimate ŝ = 1 − â with â the weight of one independent FSD sample: E\[ŝ·X\] = s·E\[X\] for any
//! X independent of â. ŝ can be negative when â > 1 (rare: weights are ≈ a with the paper's
//! importance sampling); it is never clamped, which would bias.

use crate::optics::fsd::{ApertureParams, FsdLobe, ScreenFrame};
use crate::rng::SampleStream;
use crate::scene::{
    fsd_box_covered, fsd_last_opening, fsd_opening_covered, FsdBoxAxes, FsdRegionScratch, Scene,
};
use glam::{DVec2, DVec3};
use std::cell::OnceCell;

/// A point u uniform in the open unit disc minus its centre and s = |u|², by rejection from the
/// square (π/4 accepted; `None` after 16 misses in a row, probability 2·10⁻¹¹).
fn unit_disc_point(rng: &mut SampleStream) -> Option<(DVec2, f64)> {
    (0..16).find_map(|_| {
        let u = rng.next_2d() * 2.0 - DVec2::ONE;
        let s = u.length_squared();
        (s > 0.0 && s < 1.0).then_some((u, s))
    })
}

/// `u < exp(−x)` for x ≥ 0, without the exp where u < 1 − x settles it (e^{−x} ≥ 1 − x; the
/// margin covers the rounding of both sides, so the answer is always the comparison's): a
/// proposal near the beam's axis is thinned by a factor close to 1.
#[inline]
fn below_exp_neg(u: f64, x: f64) -> bool {
    u < (1.0 - x) - SQUEEZE_MARGIN || u < (-x).exp()
}

/// Margin of [`below_exp_neg`]'s squeeze: 1 − x is rounded by half an ulp of 1, and libm's exp
/// errs by less than one ulp (≤ 2⁻⁵² near 1).
const SQUEEZE_MARGIN: f64 = 4.0 * f64::EPSILON;

/// One axis [lo, hi] of the exit point's box proposal, for the density ∝ exp(−x²/σ²) there:
/// uniform proposals thinned to it relative to its largest value on the interval (mass per
/// accepted point: the length times that value), or the normal law of that density (std σ/√2)
/// restricted to the interval by rejection (mass σ√π, its integral over ℝ) — whichever is less.
#[derive(Debug, Clone, Copy, PartialEq)]
enum BoxAxis {
    Uniform,
    Normal,
}

impl BoxAxis {
    fn new(lo: f64, hi: f64, sigma: f64) -> BoxAxis {
        let near = 0.0f64.clamp(lo, hi);
        let peak = (-(near * near) / (sigma * sigma)).exp();
        if (hi - lo) * peak <= sigma * std::f64::consts::PI.sqrt() {
            BoxAxis::Uniform
        } else {
            BoxAxis::Normal
        }
    }

    /// One proposal on [lo, hi]: the accepted coordinate, or `None` when rejected. `spare`
    /// keeps the polar method's second deviate for the next normal proposal.
    fn draw(
        self,
        lo: f64,
        hi: f64,
        sigma: f64,
        inv_s2: f64,
        rng: &mut SampleStream,
        spare: &mut Option<f64>,
    ) -> Option<f64> {
        match self {
            BoxAxis::Uniform => {
                let near = 0.0f64.clamp(lo, hi);
                let x = lo + (hi - lo) * rng.next_f64();
                below_exp_neg(rng.next_f64(), (x * x - near * near) * inv_s2).then_some(x)
            }
            BoxAxis::Normal => {
                let n = match spare.take() {
                    Some(n) => n,
                    None => {
                        // Polar method (Marsaglia 1964): two independent standard normals from a
                        // point uniform in the unit disc (else this proposal is rejected).
                        let (u, s) = unit_disc_point(rng)?;
                        let f = (-2.0 * s.ln() / s).sqrt();
                        *spare = Some(u.y * f);
                        u.x * f
                    }
                };
                let x = n * sigma * std::f64::consts::FRAC_1_SQRT_2;
                (lo..=hi).contains(&x).then_some(x)
            }
        }
    }
}

/// How an integrator applies free-space diffraction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FsdSettings {
    pub enabled: bool,
    /// Probability of choosing the FSD lobe over the surface material where a lobe exists
    /// (FSD §6: "constant probability of 0.9 (chosen ad hoc)").
    pub probability: f64,
    /// Beam amplitude σ in wavelengths (FSD §6: 25λ).
    pub beam_sigma_wavelengths: f64,
    /// Ball-query radius in beam sigmas (FSD Alg. 1; 3σ).
    pub search_radius_sigmas: f64,
}

/// The paper's choice of FSD probability (FSD §6).
pub const DEFAULT_FSD_PROBABILITY: f64 = 0.9;
/// Proposals of the exit-point rejection sampler before falling back to the hit point itself
/// (offset through the surface: a thin sheet then still lets the ray through; a thick screen
/// does not, so a fallback loses the diffracted light there). Most proposals are rejected by a
/// 2-D test without a ray. Where 2 % of the beam falls in the opening (the Fig. 8 slits hold
/// 2–3 % of a 25λ beam), 256 proposals from the whole beam all miss it with probability 0.6 %
/// (0.7 % measured at the Fig. 8 hits); from the opening's box, which the sampler uses there,
/// none of 2000 events fell back, where the sampler that cast a ray per proposal (32 of them)
/// fell back 50 % of the time (tests/fsd_exit_point.rs).
pub const EXIT_POINT_TRIALS: u32 = 256;
/// Proposals covered by the obstacle in a row after which the exit-point sampler checks once
/// whether its box holds an opening at all (`scene::fsd_box_covered`, which decides from the
/// box's 8 largest triangles and counts slivers below 10⁻¹² of the box as covered): rare where
/// there is one (the Fig. 8 slits are 2λ of their box's 6λ width: an estimated 0.7¹⁶ ≈ 0.3 %
/// of events get there), and where there is none — the rim of a region over a wall just behind it, e.g.
/// the collimated Fig. 1a's emitter disk, lit by light its aluminium screen sends back — it
/// ends what were 256 rejected proposals (60 % of that scene's exit points that draw any).
pub const EXIT_POINT_COVERAGE_CHECK: u32 = 16;
/// Shadow rays of the exit-point sampler before the fallback: proposals that pass the 2-D test
/// but are blocked by geometry outside the region (a second screen behind the first).
pub const EXIT_POINT_RAYS: u32 = 32;

impl Default for FsdSettings {
    fn default() -> Self {
        FsdSettings {
            enabled: true,
            probability: DEFAULT_FSD_PROBABILITY,
            beam_sigma_wavelengths: super::DEFAULT_FOOTPRINT_SIGMA_WAVELENGTHS,
            search_radius_sigmas: 3.0,
        }
    }
}

/// Accepted beam σ, in wavelengths. Below one wavelength the Fraunhofer edge model of a
/// beam is meaningless (FSD §6 uses 25λ); above 10⁶ its squares and fourth powers, in the
/// tessellation and the obstacle integrals, leave f64's range at any wavelength (a σ of 10²⁰⁰λ
/// rendered black without an error).
pub const BEAM_SIGMA_WAVELENGTHS_RANGE: (f64, f64) = (1.0, 1e6);
/// Accepted search radius, in beam σ (FSD Alg. 1 uses 3): beyond 100σ the beam is < e⁻⁵⁰⁰⁰
/// of its peak and the region only costs time.
pub const SEARCH_RADIUS_SIGMAS_RANGE: (f64, f64) = (0.1, 100.0);

/// Checks a beam σ (in wavelengths) against [`BEAM_SIGMA_WAVELENGTHS_RANGE`]; the message
/// names the accepted range.
pub fn check_beam_sigma(v: f64) -> Result<(), String> {
    check_range(v, BEAM_SIGMA_WAVELENGTHS_RANGE, "wavelengths")
}

/// Checks a search radius (in beam σ) against [`SEARCH_RADIUS_SIGMAS_RANGE`].
pub fn check_search_radius(v: f64) -> Result<(), String> {
    check_range(v, SEARCH_RADIUS_SIGMAS_RANGE, "beam sigmas")
}

fn check_range(v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), String> {
    if v >= lo && v <= hi {
        Ok(())
    } else if v.is_finite() && v != 0.0 && !(1e-3..1e6).contains(&v.abs()) {
        Err(format!("{v:e} must lie in [{lo}, {hi:e}] {unit}"))
    } else {
        Err(format!("{v} must lie in [{lo}, {hi:e}] {unit}"))
    }
}

impl FsdSettings {
    pub fn disabled() -> Self {
        FsdSettings {
            enabled: false,
            ..Self::default()
        }
    }

    /// Aperture parameters at wavelength `lambda` (edges tessellated to ≤ σ, FSD §4.2).
    pub fn aperture_params(&self, lambda: f64) -> ApertureParams {
        let mut p = ApertureParams::new(lambda);
        p.beam_sigma = self.beam_sigma_wavelengths * lambda;
        p.max_edge_length = p.beam_sigma;
        p
    }
}

/// The FSD interaction at one hit for one direction of incidence.
#[derive(Debug, Clone)]
pub struct FsdEvent {
    pub lobe: FsdLobe,
    /// The random numbers of the independent FSD sample behind ŝ, drawn with the event (so the
    /// stream does not depend on whether ŝ is needed), and ŝ once computed.
    share_u: [f64; 3],
    share: OnceCell<f64>,
    /// The search radius the lobe was built with (the exit-point sampler stays inside it).
    radius: f64,
}

impl FsdEvent {
    /// Builds the FSD BSDF at `p` for light travelling along unit `z`; `None` where no
    /// diffracting edge is within reach (the early exit: the material then takes everything and
    /// no random numbers are consumed, so scenes without edges render exactly as with FSD off).
    pub fn at(
        scene: &Scene,
        settings: &FsdSettings,
        lambda: f64,
        p: DVec3,
        z: DVec3,
        scratch: &mut FsdRegionScratch,
        rng: &mut SampleStream,
    ) -> Option<FsdEvent> {
        if !settings.enabled {
            return None;
        }
        let params = settings.aperture_params(lambda);
        let radius = settings.search_radius_sigmas * params.beam_sigma;
        let frame = ScreenFrame::from_unit_direction(p, z);
        let lobe = scene.fsd_lobe(frame, params, radius, scratch)?;
        let share_u = [rng.next_f64(), rng.next_f64(), rng.next_f64()];
        Some(FsdEvent {
            lobe,
            share_u,
            share: OnceCell::new(),
            radius,
        })
    }

    /// Unbiased estimate ŝ = 1 − â of the material share 1 − P_diffracted/P_Ā (module docs),
    /// â the weight of one FSD sample independent of everything else at this vertex. Computed
    /// on first use: most light-side events continue by FSD and connect only to points the
    /// material cannot reach (behind a screen), so their ŝ, a full lobe sample, is never
    /// needed. Its random numbers were drawn with the event, so results do not depend on it.
    pub fn material_share(&self) -> f64 {
        *self
            .share
            .get_or_init(|| 1.0 - self.lobe.sample(self.share_u).map_or(0.0, |s| s.weight))
    }

    /// ŝ·`f` for a material term `f`, without computing ŝ where `f` is 0.
    pub fn material_term(&self, f: f64) -> f64 {
        if f == 0.0 {
            0.0
        } else {
            self.material_share() * f
        }
    }

    /// f·cos θ_z toward unit `w` (the FSD lobe's projected value: f = ŵ/P_Ā, FSD Eq. 37 with
    /// direction sines, d²ξ = cos θ_z dω).
    pub fn eval_projected(&self, w: DVec3) -> f64 {
        let c = w.dot(self.lobe.aperture().frame.z);
        if c <= 0.0 {
            0.0
        } else {
            self.lobe.eval(w) * c
        }
    }

    /// Moves the exit point into the opening (FSD §6 "Practical considerations"): draws offsets
    /// q on the virtual screen from the beam intensity exp(−|q|²/σ²) within the search radius
    /// until q is in the opening the construction's obstacle leaves on the screen (𝒜⊥) and the line
    /// through O + q along ẑ crosses no geometry within the search radius, so the diffracted
    /// ray leaves through the aperture and cannot re-hit the diffracting mesh. Proposals come
    /// from the beam restricted to the opening's box where one is proven (`scene::fsd_opening`;
    /// per axis uniform and thinned, or normal and restricted: `BoxAxis`), else from the whole
    /// beam; the 2-D test rejects most without a ray. Falls back to `fallback`
    /// after [`EXIT_POINT_TRIALS`] proposals or [`EXIT_POINT_RAYS`] rays, at once where the
    /// region covers the whole disc, and after [`EXIT_POINT_COVERAGE_CHECK`] covered proposals
    /// in a row where the obstacle proves to cover the whole box.
    ///
    /// `scratch` must be the one this event was built with, unused since; `rays` counts the
    /// test rays cast.
    pub fn exit_point(
        &self,
        scene: &Scene,
        scratch: &mut FsdRegionScratch,
        rng: &mut SampleStream,
        fallback: DVec3,
        rays: &mut u64,
    ) -> DVec3 {
        let frame = &self.lobe.aperture().frame;
        let sigma = self.lobe.aperture().params.beam_sigma;
        let reach = self.radius;
        let (obstacle, opening, axes) = fsd_last_opening(scratch, reach);
        let inv_s2 = 1.0 / (sigma * sigma);
        // Polar method (Marsaglia 1964) for the 2-D normal law of std σ/√2 per axis: a point
        // (u, v) uniform in the unit disc gives a uniform direction (u, v)/√s and an independent
        // s = u² + v² uniform on [0, 1), so r = σ·√(−ln(1 − s)) has the radial density
        // ∝ r·exp(−r²/σ²) by inversion — no sine or cosine. r ≤ reach ⇔ s ≤ 1 − e^{−reach²/σ²}.
        let s_max = -(-reach * reach * inv_s2).exp_m1();
        // From the opening's box where there is one: the beam restricted to it factorises, so
        // each axis proposes from whichever law puts less mass per accepted point (`BoxAxis`),
        // which is never more than the whole beam's (σ√π per axis). Both axes uniform: one
        // joint thinning.
        let boxed = match opening {
            Some((lo, hi)) if lo.x > hi.x || lo.y > hi.y => return fallback,
            Some((lo, hi)) => Some((
                lo,
                hi,
                DVec2::ZERO.clamp(lo, hi).length_squared(),
                [
                    BoxAxis::new(lo.x, hi.x, sigma),
                    BoxAxis::new(lo.y, hi.y, sigma),
                ],
            )),
            None => None,
        };
        let mut cast = 0;
        // Proposals the obstacle covered since the last uncovered one: after
        // [`EXIT_POINT_COVERAGE_CHECK`] of them in a row, whether the box holds an opening at
        // all is checked once (where it does not, every proposal would be rejected).
        let (mut covered_in_a_row, mut checked) = (0u32, false);
        let mut last = 0; // the triangle that covered the previous proposal: usually again
        let mut spare = None; // the polar method's second normal deviate
        for _ in 0..EXIT_POINT_TRIALS {
            let q = if let Some((lo, hi, d2, axes)) = boxed {
                if axes == [BoxAxis::Uniform; 2] {
                    let q = lo + (hi - lo) * rng.next_2d();
                    let r2 = q.length_squared();
                    if r2 > reach * reach || !below_exp_neg(rng.next_f64(), (r2 - d2) * inv_s2) {
                        continue;
                    }
                    q
                } else {
                    let mut draw = |a: usize, lo: f64, hi: f64| {
                        axes[a].draw(lo, hi, sigma, inv_s2, rng, &mut spare)
                    };
                    let Some(x) = draw(0, lo.x, hi.x) else {
                        continue;
                    };
                    let Some(y) = draw(1, lo.y, hi.y) else {
                        continue;
                    };
                    let q = DVec2::new(x, y);
                    if q.length_squared() > reach * reach {
                        continue;
                    }
                    q
                }
            } else {
                let Some((u, s)) = unit_disc_point(rng) else {
                    continue;
                };
                if s > s_max {
                    continue;
                }
                u * (sigma * (-(-s).ln_1p() / s).sqrt())
            };
            // Outside the opening's box the disc is covered (and the obstacle list holds only
            // the triangles meeting the box).
            let outside = opening
                .is_some_and(|(lo, hi)| q.x < lo.x || q.y < lo.y || q.x > hi.x || q.y > hi.y);
            if outside {
                continue;
            }
            if let Some(i) = fsd_opening_covered(obstacle, last, q) {
                last = i;
                covered_in_a_row += 1;
                if covered_in_a_row == EXIT_POINT_COVERAGE_CHECK && !checked {
                    checked = true;
                    if let Some((lo, hi, ..)) = boxed {
                        if fsd_box_covered(obstacle, lo, hi) {
                            break; // no opening: the fallback, without the other proposals
                        }
                    }
                }
                continue;
            }
            covered_in_a_row = 0;
            // Box coordinates (the screen's, or along an oblique opening) back to the screen.
            let q = if axes == FsdBoxAxes::SCREEN {
                q
            } else {
                axes.to_screen(q)
            };
            let c = frame.origin + frame.x * q.x + frame.y * q.y;
            *rays += 1;
            if !scene.occluded(c - frame.z * reach, frame.z, 2.0 * reach) {
                return c;
            }
            cast += 1;
            if cast == EXIT_POINT_RAYS {
                break;
            }
        }
        fallback
    }
}
