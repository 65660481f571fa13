//! Render jobs: progressive passes over the image, rows in parallel (rayon), a counter-based
//! random stream per (pixel, sample) so the result is bitwise identical for any thread count, and
//! cooperative cancellation (Ctrl-C) that keeps every completed sample.

use crate::error::{Error, Result};
use crate::film::Film;
use crate::integrators::bdpt::BidirIntegrator;
use crate::integrators::path::RayCount;
use crate::integrators::{PathIntegrator, PathVertex};
use crate::rng::SampleStream;
use crate::scene::IntegratorKind;
use crate::scene::Scene;
use crate::sensors::{ReconstructionFilter, Sensor, SensorDesc};
use crate::spectrum::{SensorResponse, SpectralMeasure, WavelengthSampler};
use rayon::prelude::*;

mod bidir;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

/// 1/φ: the golden-ratio (Kronecker) sequence {s/φ} is evenly spread for every prefix length.
const GOLDEN_RATIO_CONJUGATE: f64 = 0.618_033_988_749_894_8;

/// The wavelength variate of sample `s` of a pixel: a randomly rotated golden-ratio sequence over
/// the pixel's samples (Cranley–Patterson rotation), so a pixel's wavelengths cover the spectrum
/// evenly and colour noise falls faster than with independent draws. Still a pure function of
/// (seed, pixel, s), and each sample's variate is uniform on [0, 1).
fn stratified_wavelength_u(seed: u64, pixel: u64, s: u64) -> f64 {
    let rotation = crate::rng::to_unit_f64(crate::rng::hash3(seed, pixel, WAVELENGTH_STREAM));
    (rotation + (s as f64) * GOLDEN_RATIO_CONJUGATE).fract()
}

/// Key of the per-pixel wavelength rotation (distinct from every sample index in practice).
const WAVELENGTH_STREAM: u64 = u64::MAX;

/// Number of progressive passes a render is split into (finer passes react faster to Ctrl-C and
/// give smoother progress; each pass renders every pixel).
const TARGET_PASSES: u32 = 32;

#[derive(Debug, Clone, Default)]
pub struct RenderOptions {
    /// Samples per pixel; `None` = the scene's sampler `sample_count`.
    pub spp: Option<u32>,
    /// Seed; `None` = the scene's sampler `seed`.
    pub seed: Option<u64>,
    /// Worker threads; 0 = all cores.
    pub threads: usize,
    /// Index of the first sample: a render of samples [first, first + spp) can be merged with
    /// other ranges into exactly the film a single render of all of them gives.
    pub first_sample: u64,
}

/// Most worker threads a render accepts: far above any node's cores (oversubscription is
/// allowed), far below what makes spawning the pool itself the job (10⁵ threads took minutes).
pub const MAX_THREADS: usize = 4096;

/// The worker threads a render of `rows` rows uses: the requested count (0: every core), but
/// never more than the rows — the unit of parallel work — so that a large `--threads` on a
/// small image does not spend the run spawning idle threads (4096 threads took > 20 s on a
/// 2 × 2 image). The image does not depend on it.
pub(crate) fn worker_threads(options: &RenderOptions, rows: u32) -> usize {
    let requested = if options.threads == 0 {
        rayon::current_num_threads().max(1)
    } else {
        options.threads
    };
    requested.min(rows.max(1) as usize)
}

impl RenderOptions {
    /// `spp` ≥ 1 where given (0 samples would write an all-black image as if rendered) and at
    /// most [`MAX_THREADS`] threads.
    pub fn validate(&self) -> Result<()> {
        if self.spp == Some(0) {
            return Err(Error::invalid("spp", "must be at least 1"));
        }
        if self.threads > MAX_THREADS {
            return Err(Error::invalid(
                "threads",
                format!(
                    "{} is more than {MAX_THREADS} (0 uses every core)",
                    self.threads
                ),
            ));
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RenderStats {
    /// Seconds spent on the samples.
    pub seconds: f64,
    /// Seconds of one-off preparation before the first sample, not in `seconds`: the FSD lobe
    /// tables and diffracting-edge index ([`Scene::prepare_fsd`]) where FSD is on.
    pub setup_seconds: f64,
    /// Camera samples taken (pixel samples).
    pub samples: u64,
    pub rays: u64,
    /// Free-space-diffraction lobes built (hits near diffracting edges; bidirectional
    /// integrators only).
    pub fsd_lobes: u64,
    /// Samples whose estimate was NaN or infinite and was discarded (counted as zero).
    pub invalid_samples: u64,
    pub threads: usize,
}

#[derive(Debug, Clone)]
pub struct RenderOutput {
    pub film: Film,
    pub stats: RenderStats,
    /// True if the render stopped early; `film` holds every sample completed.
    pub interrupted: bool,
}

/// A monochrome film at a wavelength where every emitter is dark would render a silently
/// black image. The usual cause is Mitsuba's emitter spectra: `<spectrum value="…"/>` and `<rgb>`
/// are D65-based and vanish outside 360–830 nm, so an infrared or radio film sees nothing.
fn check_emission_at_film_wavelength(
    scene: &Scene,
    response: SensorResponse,
    film_source: &crate::error::Location,
) -> Result<()> {
    let SensorResponse::Monochrome { wavelength } = response else {
        return Ok(());
    };
    let emits = |s: &crate::spectrum::Spectrum| {
        s.eval(wavelength) > 0.0
            || s.line_list()
                .iter()
                .any(|&(l, w)| w > 0.0 && (l - wavelength).abs() <= 1e-9 * wavelength)
    };
    if scene.emitters.is_empty() || scene.emitters.iter().any(|e| emits(e.spectrum())) {
        return Ok(());
    }
    Err(located(
        film_source,
        "scene",
        format!(
            "no emitter emits at the film's wavelength ({wavelength:e} m): the image would be \
             black. Mitsuba's <spectrum value=\"…\"/> and <rgb> emitter spectra are D65-based and \
             zero outside 360–830 nm; for infrared or radio films write <spectrum type=\"uniform\">\
             <float name=\"value\" value=\"…\"/></spectrum> (or a blackbody)"
        ),
    ))
}

/// An error at `source` where the scene came from a file, else one naming `what` (scenes built
/// in code, e.g. from Python, have no location).
fn located(source: &crate::error::Location, what: &str, message: String) -> Error {
    if source.file.as_os_str().is_empty() {
        Error::invalid(what, message)
    } else {
        Error::parse(source.clone(), message)
    }
}

/// Largest vertex coordinate, in wavelengths, at which free-space diffraction is computed: 2⁴⁵.
/// The construction tessellates a boundary edge on the grid t = s/n of n ≤ length/λ pieces
/// (pieces ≤ σ ≥ 1λ); an edge within 2⁴⁵λ of the origin has n ≤ 2⁴⁶, so the grid's f64
/// parameters still place a piece to 2⁻⁷ of its length, and f64 positions there carry a
/// rounding of 2⁻⁸λ, far below the beam (25λ). Beyond it (a vertex at 10¹⁶ m with a 550 nm
/// film: n ≈ 10²¹ saturated its integer) the pieces came out longer than the sampling tables
/// reach and the render panicked. 2⁴⁵λ is 1.3·10⁷ m at 360 nm and 3.5·10¹² m at 10 cm.
pub const FSD_MAX_COORDINATE_WAVELENGTHS: f64 = 35_184_372_088_832.0;
/// Shortest wavelength an RGB film samples (the CIE tables' 360 nm).
const RGB_SHORTEST_WAVELENGTH: f64 = 360e-9;

/// Refuses FSD where a vertex lies beyond [`FSD_MAX_COORDINATE_WAVELENGTHS`] of the film's
/// shortest wavelength, naming the shape.
fn check_fsd_precision(scene: &Scene, response: SensorResponse) -> Result<()> {
    // The path tracer is ray optics only, whatever its FSD settings say.
    if !scene.integrator.fsd.enabled || scene.integrator.kind == IntegratorKind::Path {
        return Ok(());
    }
    let lambda = match response {
        SensorResponse::Monochrome { wavelength } => wavelength,
        SensorResponse::Rgb => RGB_SHORTEST_WAVELENGTH,
    };
    let limit = FSD_MAX_COORDINATE_WAVELENGTHS * lambda;
    for shape in &scene.shapes {
        let largest = shape
            .mesh
            .positions
            .iter()
            .map(|p| p.abs().max_element())
            .fold(0.0f32, f32::max) as f64;
        if largest > limit {
            return Err(located(
                &shape.source,
                "shape",
                format!(
                    "shape '{}' has a vertex coordinate of {largest:e} m, beyond the {limit:e} m \
                     (2^45 wavelengths at {lambda:e} m) up to which free-space diffraction can \
                     tessellate its edges: move the scene nearer the origin, or render with \
                     fsd=false",
                    shape.id
                ),
            ));
        }
    }
    Ok(())
}

/// Called from worker threads with (samples done, samples total).
pub type ProgressFn<'a> = dyn Fn(u64, u64) + Sync + 'a;

/// What the scene's integrator cannot render in this scene, one sentence each (the CLI prints
/// them as warnings, Python returns them): empty when nothing is known to be missing. The path
/// tracer starts at the sensor, so light from a point, spot or collimated emitter that reaches
/// a diffuse surface or the sensor by a mirror or glass (a caustic) needs its rays to hit the
/// emitter's one point or direction: such light is absent from its images.
pub fn caveats(scene: &Scene) -> Vec<String> {
    let mut out = Vec::new();
    if scene.integrator.kind != IntegratorKind::Path || !scene.emitters.iter().any(|e| e.is_delta())
    {
        return out;
    }
    if let Some(shape) = scene
        .shapes
        .iter()
        .find(|s| scene.bsdfs[s.bsdf].has_delta_lobe())
    {
        out.push(format!(
            "the path tracer misses light from point, spot and collimated emitters that reaches \
             a surface or the sensor through a mirror or glass (shape '{}' has a specular \
             material): render with bdpt or ptracer to include it",
            shape.id
        ));
    }
    out
}

/// Renders sensor `sensor` of `scene`: one match arm per (sensor, integrator) pair, each giving
/// the per-sample estimate that the shared pass loop accumulates.
pub fn render(
    scene: &Scene,
    sensor: usize,
    options: &RenderOptions,
    cancel: &AtomicBool,
    progress: &ProgressFn<'_>,
) -> Result<RenderOutput> {
    let desc = scene.sensors.get(sensor).ok_or_else(|| {
        Error::invalid(
            "sensor",
            format!("index {sensor}, the scene has {}", scene.sensors.len()),
        )
    })?;
    options.validate()?;
    let sensor_model = Sensor::new(desc, scene)?;
    check_emission_at_film_wavelength(scene, desc.film.response, &desc.film.source)?;
    check_fsd_precision(scene, desc.film.response)?;
    match scene.integrator.kind {
        IntegratorKind::Path => {}
        // Light tracing splats into the pixel a connection lands in, and BDPT's MIS weights take
        // the camera's importance of a one-pixel box: a wider filter would need both.
        _ if matches!(sensor_model, Sensor::Perspective(_))
            && desc.film.filter != ReconstructionFilter::Box =>
        {
            let message = format!(
                "<rfilter type=\"{}\"> is implemented for the path integrator; bdpt and ptracer \
                 reconstruct camera images with a box filter (use <rfilter type=\"box\"/>)",
                desc.film.filter.name()
            );
            return Err(located(&desc.film.source, "rfilter", message));
        }
        kind => {
            return bidir::render_bidirectional(
                scene,
                desc,
                &sensor_model,
                BidirIntegrator::new(scene.integrator, kind == IntegratorKind::LightTracer),
                options,
                cancel,
                progress,
            );
        }
    }
    let integrator = PathIntegrator::new(scene.integrator, desc.measure);
    match sensor_model {
        Sensor::Perspective(camera) => render_pixels(
            scene,
            desc,
            camera.resolution(),
            options,
            cancel,
            progress,
            &|x, y, vertex, measure, rng, rays| {
                // Filter importance sampling (sensors::filter): weight 1.
                let ray = camera.ray(desc.film.filter.film_position(x, y, rng));
                integrator.estimate(scene, &ray, vertex, measure, rng, rays)
            },
        ),
        Sensor::Plane(plane) => render_pixels(
            scene,
            desc,
            plane.resolution(),
            options,
            cancel,
            progress,
            &|x, y, vertex, measure, rng, rays| {
                let p = plane.sample_in_pixel(x, y, rng.next_2d());
                let on_surface = plane.shape().is_some();
                integrator.estimate_from_point(
                    scene,
                    p,
                    plane.normal(),
                    on_surface,
                    vertex,
                    measure,
                    rng,
                    rays,
                )
            },
        ),
    }
}

/// One sample's estimate for pixel (x, y): (x, y, path vertex, spectral measure, rng, ray count).
type PixelEstimate<'a> = dyn Fn(u32, u32, &PathVertex, SpectralMeasure, &mut SampleStream, &mut RayCount) -> f64
    + Sync
    + 'a;

/// The pass loop shared by every backward estimator: passes × rows in parallel, per pixel and
/// sample a counter-based stream and a wavelength, `estimate` weighted into the film.
fn render_pixels(
    scene: &Scene,
    desc: &SensorDesc,
    (width, height): (u32, u32),
    options: &RenderOptions,
    cancel: &AtomicBool,
    progress: &ProgressFn<'_>,
    estimate: &PixelEstimate<'_>,
) -> Result<RenderOutput> {
    let spp = options.spp.unwrap_or(desc.sampler.sample_count);
    let seed = options.seed.unwrap_or(desc.sampler.seed);
    let emission: Vec<_> = scene.emitters.iter().map(|e| e.spectrum()).collect();
    let wavelengths = WavelengthSampler::new(desc.film.response, &emission)?;
    let mut film = desc.film.allocate(width, height)?;
    let channels = film.channels();
    let threads = worker_threads(options, height);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::invalid("threads", e.to_string()))?;

    let total = spp as u64 * width as u64 * height as u64;
    let done = AtomicU64::new(0);
    let rays = AtomicU64::new(0);
    let invalid = AtomicU64::new(0);
    let start = Instant::now();
    let pass_spp = spp.div_ceil(TARGET_PASSES).max(1);

    let mut next = 0u32;
    while next < spp && !cancel.load(Ordering::Relaxed) {
        let count = pass_spp.min(spp - next);
        let first = options.first_sample + next as u64;
        let (sum_rows, count_rows) = film.rows_mut();
        pool.install(|| {
            sum_rows
                .zip(count_rows)
                .enumerate()
                .par_bridge()
                .for_each(|(y, (sums, counts))| {
                    if cancel.load(Ordering::Relaxed) {
                        return;
                    }
                    let mut ray_count = RayCount::default();
                    let mut bad = 0u64;
                    for x in 0..width as usize {
                        let pixel = y as u64 * width as u64 + x as u64;
                        let acc = &mut sums[x * channels..(x + 1) * channels];
                        for s in first..first + count as u64 {
                            let mut rng = SampleStream::new(seed, pixel, s);
                            let wl = wavelengths.sample(stratified_wavelength_u(seed, pixel, s));
                            let vertex = PathVertex::new(wl.lambda);
                            let value = estimate(
                                x as u32,
                                y as u32,
                                &vertex,
                                wl.measure,
                                &mut rng,
                                &mut ray_count,
                            );
                            if value.is_finite() {
                                for (a, w) in acc.iter_mut().zip(wl.weight) {
                                    *a += w * value;
                                }
                            } else {
                                bad += 1;
                            }
                        }
                        counts[x] += count;
                    }
                    rays.fetch_add(ray_count.0, Ordering::Relaxed);
                    invalid.fetch_add(bad, Ordering::Relaxed);
                    let d = done.fetch_add(count as u64 * width as u64, Ordering::Relaxed)
                        + count as u64 * width as u64;
                    progress(d, total);
                });
        });
        next += count;
    }
    let samples = done.load(Ordering::Relaxed);
    let stats = RenderStats {
        seconds: start.elapsed().as_secs_f64(),
        samples,
        rays: rays.load(Ordering::Relaxed),
        fsd_lobes: 0,
        setup_seconds: 0.0,
        invalid_samples: invalid.load(Ordering::Relaxed),
        threads,
    };
    scene.count_rays(stats.rays);
    Ok(RenderOutput {
        film,
        stats,
        interrupted: samples < total,
    })
}
