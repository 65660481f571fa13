//! Backward (camera-to-light) spectral path tracer with next-event estimation and multiple
//! importance sampling (Veach 1997, §9.2, power heuristic β = 2), Russian roulette, and Mitsuba 3's
//! `max_depth` convention (1 = emitters seen directly, 2 = direct illumination, −1 = unbounded;
//! a plane sensor's point is the path's end, so there 1 = direct irradiance, as in BDPT).

use super::PathVertex;
use crate::math::Frame;
use crate::optics::bsdf::{Bsdf, BsdfSample};
use crate::rng::SampleStream;
use crate::scene::{IntegratorDesc, Scene, SurfaceInteraction};
use crate::sensors::{CameraRay, Measure};
use crate::spectrum::SpectralMeasure;
use glam::{DVec2, DVec3};

/// Largest survival probability of Russian roulette (Mitsuba 3 uses 0.95 too): a path is never
/// certain to continue, which bounds path length with unbounded `max_depth`.
const RR_MAX_SURVIVAL: f64 = 0.95;

/// Relative shortening of shadow rays toward points on emitters, so the f32 traversal cannot hit
/// the emitter itself: its t carries relative errors of ~1e-5 at oblique incidence. Mitsuba 3 uses
/// the same order (ShadowEpsilon = 10 · RayEpsilon ≈ 8.9e-4 in single precision).
const SHADOW_EPSILON: f64 = 1e-3;

/// Veach's power heuristic with β = 2.
#[inline]
fn power_heuristic(pdf_a: f64, pdf_b: f64) -> f64 {
    let (a, b) = (pdf_a * pdf_a, pdf_b * pdf_b);
    if a + b > 0.0 {
        a / (a + b)
    } else {
        0.0
    }
}

/// What a path can do at a surface hit. Today: the surface BSDF, or — for the first hit of an
/// irradiance camera, or a plane sensor's sample point — an ideal cosine probe (f·cos = cos θ, so
/// the estimate is irradiance).
/// `path` is ray optics: free-space diffraction is the light side's interaction
/// (`integrators::fsd_event`, used by `bdpt` and `ptracer`), since its BSDF depends on the
/// light's incident direction.
enum Interaction<'a> {
    Surface(&'a Bsdf),
    IrradianceProbe,
}

impl Interaction<'_> {
    fn is_delta(&self) -> bool {
        match self {
            Interaction::Surface(b) => b.is_delta(),
            Interaction::IrradianceProbe => false,
        }
    }
    fn eval(&self, lambda: f64, wo: DVec3, wi: DVec3) -> f64 {
        match self {
            Interaction::Surface(b) => b.eval(lambda, wo, wi),
            Interaction::IrradianceProbe => wi.z.max(0.0),
        }
    }
    fn pdf(&self, lambda: f64, wo: DVec3, wi: DVec3) -> f64 {
        match self {
            Interaction::Surface(b) => b.pdf(lambda, wo, wi),
            Interaction::IrradianceProbe => crate::math::warp::cosine_hemisphere_pdf(wi.z),
        }
    }
    fn sample(&self, lambda: f64, wo: DVec3, u_lobe: f64, u: DVec2) -> Option<BsdfSample> {
        match self {
            Interaction::Surface(b) => b.sample(lambda, wo, u_lobe, u),
            Interaction::IrradianceProbe => {
                let wi = crate::math::warp::square_to_cosine_hemisphere(u);
                let pdf = crate::math::warp::cosine_hemisphere_pdf(wi.z);
                // f·cos/pdf = cos θ / (cos θ/π) = π.
                (pdf > 0.0).then_some(BsdfSample {
                    wi,
                    weight: std::f64::consts::PI,
                    pdf,
                    delta: false,
                })
            }
        }
    }
}

#[derive(Debug, Clone, Copy)]
pub struct PathIntegrator {
    pub settings: IntegratorDesc,
    pub measure: Measure,
}

/// Rays traced by one estimate (statistics).
#[derive(Debug, Default, Clone, Copy)]
pub struct RayCount(pub u64);

impl PathIntegrator {
    pub fn new(settings: IntegratorDesc, measure: Measure) -> Self {
        PathIntegrator { settings, measure }
    }

    /// Path length limit in segments (u32::MAX for unbounded).
    fn max_depth(&self) -> u32 {
        if self.settings.max_depth < 0 {
            u32::MAX
        } else {
            self.settings.max_depth as u32
        }
    }

    /// Radiance (or, for irradiance sensors, irradiance at the first hit) carried toward the
    /// camera along `ray` at the path's wavelength, for the spectral `measure` it was sampled with.
    pub fn estimate(
        &self,
        scene: &Scene,
        camera_ray: &CameraRay,
        vertex: &PathVertex,
        measure: SpectralMeasure,
        rng: &mut SampleStream,
        rays: &mut RayCount,
    ) -> f64 {
        let origin = camera_ray.origin + camera_ray.dir * camera_ray.t_min;
        let mut walk = Walk {
            extra_depth: 0,
            radiance: 0.0,
            beta: 1.0,
            origin,
            dir: camera_ray.dir,
            t_max: camera_ray.t_max - camera_ray.t_min,
            prev_pdf: 0.0,
            prev_delta: true,
            prev_p: origin,
        };
        self.trace(scene, &mut walk, 0, vertex, measure, rng, rays);
        walk.radiance
    }

    /// Irradiance (W/m², per unit wavelength for continuous spectra) at point `p` on the side of
    /// unit normal `n`: `p` is an ideal cosine probe, the path's sensor end (`max_depth` 1 =
    /// direct light only, as BDPT, the light tracer and Mitsuba's irradiancemeter count). If
    /// `on_surface`, `p` lies on scene geometry and rays leave from it offset along `n`
    /// ([`Scene::spawn_origin`]); otherwise (a virtual plane) from `p` itself.
    #[allow(clippy::too_many_arguments)]
    pub fn estimate_from_point(
        &self,
        scene: &Scene,
        p: DVec3,
        n: DVec3,
        on_surface: bool,
        vertex: &PathVertex,
        measure: SpectralMeasure,
        rng: &mut SampleStream,
        rays: &mut RayCount,
    ) -> f64 {
        let mut walk = Walk {
            extra_depth: 1,
            radiance: 0.0,
            beta: 1.0,
            origin: p,
            dir: -n,
            t_max: 0.0,
            prev_pdf: 0.0,
            prev_delta: true,
            prev_p: p,
        };
        if self.max_depth() < 1 {
            return 0.0;
        }
        let frame = Frame::from_normal(n);
        let spawn = on_surface.then_some(n);
        let wo = DVec3::Z;
        if self.scatter(
            scene,
            &mut walk,
            &Interaction::IrradianceProbe,
            &frame,
            p,
            spawn,
            wo,
            0,
            vertex.wavelength,
            measure,
            rng,
            rays,
        ) {
            self.trace(scene, &mut walk, 1, vertex, measure, rng, rays);
        }
        walk.radiance
    }

    fn light_pmf(scene: &Scene) -> f64 {
        if scene.emitters.is_empty() {
            0.0
        } else {
            1.0 / scene.emitters.len() as f64
        }
    }

    /// Follows `walk` from its current ray, whose next hit has index `depth`.
    #[allow(clippy::too_many_arguments)]
    fn trace(
        &self,
        scene: &Scene,
        walk: &mut Walk,
        mut depth: u32,
        vertex: &PathVertex,
        measure: SpectralMeasure,
        rng: &mut SampleStream,
        rays: &mut RayCount,
    ) {
        let lambda = vertex.wavelength;
        let max_depth = self.max_depth().saturating_add(walk.extra_depth);
        let light_pmf = Self::light_pmf(scene);
        // `depth` = index of the current hit; the path to it has depth + 1 segments, less
        // `walk.extra_depth` from a plane sensor's point (whose probe is depth 0).
        while depth < max_depth {
            rays.0 += 1;
            let Some(hit) = scene.intersect(walk.origin, walk.dir, walk.t_max) else {
                break;
            };
            let SurfaceInteraction {
                shape, point: sp, ..
            } = hit;
            let shape = &scene.shapes[shape];
            let probe = depth == 0 && self.measure == Measure::Irradiance;
            let dir = walk.dir;

            // Emission seen at this hit (path of depth + 1 − extra_depth segments).
            if let Some(ei) = shape.emitter {
                let hidden = depth == 0 && self.settings.hide_emitters;
                if !probe && !hidden {
                    let emitter = &scene.emitters[ei];
                    let le = emitter.eval_area(lambda, measure, sp.ng, -dir);
                    if le > 0.0 {
                        let w = if walk.prev_delta {
                            1.0
                        } else {
                            power_heuristic(
                                walk.prev_pdf,
                                light_pmf * emitter.pdf_direct(walk.prev_p, sp.p, sp.ng),
                            )
                        };
                        walk.radiance += walk.beta * w * le;
                    }
                }
            }
            if depth + 1 >= max_depth {
                break;
            }

            let (interaction, frame) = if probe {
                // The probe faces the camera: irradiance on the side the pixel sees.
                let n = if sp.ng.dot(dir) < 0.0 { sp.ng } else { -sp.ng };
                (Interaction::IrradianceProbe, Frame::from_normal(n))
            } else {
                (
                    Interaction::Surface(&scene.bsdfs[shape.bsdf]),
                    Frame::from_normal(sp.ns),
                )
            };
            let wo = frame.to_local(-dir);
            if !self.scatter(
                scene,
                walk,
                &interaction,
                &frame,
                sp.p,
                Some(sp.ng),
                wo,
                depth,
                lambda,
                measure,
                rng,
                rays,
            ) {
                break;
            }
            depth += 1;
        }
    }

    /// At vertex `p` (index `depth`): next-event estimation (a path of depth + 2 segments), then
    /// the continuation ray sampled from `interaction` and Russian roulette. `spawn_normal` is the
    /// geometric normal rays are offset along (None: leave from `p`). False ends the path.
    #[allow(clippy::too_many_arguments)]
    fn scatter(
        &self,
        scene: &Scene,
        walk: &mut Walk,
        interaction: &Interaction,
        frame: &Frame,
        p: DVec3,
        spawn_normal: Option<DVec3>,
        wo: DVec3,
        depth: u32,
        lambda: f64,
        measure: SpectralMeasure,
        rng: &mut SampleStream,
        rays: &mut RayCount,
    ) -> bool {
        let light_pmf = Self::light_pmf(scene);
        let spawn = |d: DVec3| match spawn_normal {
            Some(ng) => scene.spawn_origin(p, ng, d),
            None => p,
        };
        if !interaction.is_delta() && light_pmf > 0.0 {
            let u_light = rng.next_f64();
            let u_pos = rng.next_2d();
            let li =
                ((u_light * scene.emitters.len() as f64) as usize).min(scene.emitters.len() - 1);
            let emitter = &scene.emitters[li];
            if let Some(es) = emitter.sample_direct(p, lambda, measure, u_pos) {
                let wi = frame.to_local(es.wi);
                let f = interaction.eval(lambda, wo, wi);
                if f > 0.0 && es.value > 0.0 {
                    let o = spawn(es.wi);
                    let dist = if es.dist.is_finite() {
                        (es.p - o).length() * (1.0 - SHADOW_EPSILON)
                    } else {
                        f64::INFINITY
                    };
                    rays.0 += 1;
                    if dist > 0.0 && !scene.occluded(o, es.wi, dist) {
                        let w = if es.delta {
                            1.0
                        } else {
                            power_heuristic(light_pmf * es.pdf, interaction.pdf(lambda, wo, wi))
                        };
                        walk.radiance += walk.beta * f * es.value / light_pmf * w;
                    }
                }
            }
        } else {
            // Keep the random-number dimensions aligned across paths.
            rng.next_f64();
            rng.next_2d();
        }

        // Continue the path by sampling the interaction.
        let u_lobe = rng.next_f64();
        let u_dir = rng.next_2d();
        let Some(bs) = interaction.sample(lambda, wo, u_lobe, u_dir) else {
            return false;
        };
        if !(bs.weight > 0.0 && bs.weight.is_finite()) {
            return false;
        }
        walk.beta *= bs.weight;
        let wi_world = frame.to_world(bs.wi);
        walk.prev_pdf = bs.pdf;
        walk.prev_delta = bs.delta;
        walk.prev_p = p;
        walk.origin = spawn(wi_world);
        walk.dir = wi_world;
        walk.t_max = f64::INFINITY;

        // Russian roulette from rr_depth on (counted in path segments, like Mitsuba; a plane
        // sensor's point is the path's end, not a segment's: `Walk::extra_depth`).
        if depth + 1 >= self.settings.rr_depth.saturating_add(walk.extra_depth) {
            let q = walk.beta.min(RR_MAX_SURVIVAL);
            if rng.next_f64() >= q {
                return false;
            }
            walk.beta /= q;
        }
        true
    }
}

/// The state of a path between vertices: what it has gathered, its throughput, the next ray, and
/// the previous scattering event (for MIS on emitter hits).
struct Walk {
    /// Segments not counted against `max_depth`: 1 for a plane sensor's point, which is the
    /// path's sensor end (as in BDPT and Mitsuba's irradiancemeter: `max_depth` 1 = direct
    /// light), not a first hit as for an irradiance camera.
    extra_depth: u32,
    radiance: f64,
    beta: f64,
    origin: DVec3,
    dir: DVec3,
    t_max: f64,
    prev_pdf: f64,
    prev_delta: bool,
    prev_p: DVec3,
}
