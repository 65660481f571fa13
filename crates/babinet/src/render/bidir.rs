//! Render jobs for the bidirectional integrators (`bdpt`, `ptracer`): like [`super::render`]
//! (passes × rows in parallel, counter-based random numbers), plus splats — contributions a
//! sample makes to other pixels (light tracing onto a camera or over a whole plane sensor).
//!
//! Determinism: each row returns its own pixel sums and its splats in generation order; rows
//! are applied to the film in row order after the pass, so the film is bitwise identical for
//! any thread count. Splat normalisation assumes every pixel took its samples (a pass renders
//! W·H·n light paths for n samples per pixel), so a pass interrupted by Ctrl-C is dropped as a
//! whole: the film keeps every completed pass.

use super::{stratified_wavelength_u, ProgressFn, RenderOutput, RenderStats, TARGET_PASSES};
use crate::error::{Error, Result};
use crate::integrators::bdpt::{BidirIntegrator, BidirScratch, LightGroup, LightSubpath, Splat};
use crate::rng::SampleStream;
use crate::scene::Scene;
use crate::sensors::{Sensor, SensorDesc};
use crate::spectrum::WavelengthSampler;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

/// Sample-index bit of the shared light subpaths' streams: (seed, pixel, bit | group) never
/// meets a sample's own stream (seed, pixel, s) for s < 2⁶³, nor the wavelength key (u64::MAX
/// would need 2⁶³ − 1 groups).
const SHARED_LIGHT_SUBPATH: u64 = 1 << 63;

/// One row's results of one pass.
struct RowResult {
    sums: Vec<f64>,
    splats: Vec<(usize, [f64; 3])>,
    bad: u64,
}

#[allow(clippy::too_many_arguments)]
pub(super) fn render_bidirectional(
    scene: &Scene,
    desc: &SensorDesc,
    sensor: &Sensor,
    integrator: BidirIntegrator,
    options: &super::RenderOptions,
    cancel: &AtomicBool,
    progress: &ProgressFn<'_>,
) -> Result<RenderOutput> {
    let spp = options.spp.unwrap_or(desc.sampler.sample_count);
    let seed = options.seed.unwrap_or(desc.sampler.seed);
    let emission: Vec<_> = scene.emitters.iter().map(|e| e.spectrum()).collect();
    let wavelengths = WavelengthSampler::new(desc.film.response, &emission)?;
    let (width, height) = sensor.resolution();
    let mut film = desc.film.allocate(width, height)?;
    let channels = film.channels();
    let threads = super::worker_threads(options, height);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::invalid("threads", e.to_string()))?;

    let total = spp as u64 * width as u64 * height as u64;
    let done = AtomicU64::new(0);
    let (rays, fsd_lobes) = (AtomicU64::new(0), AtomicU64::new(0));
    let mut completed = 0u64;
    let mut invalid = 0u64;
    let setup = Instant::now();
    if integrator.settings.fsd.enabled {
        scene.prepare_fsd();
    }
    let setup_seconds = setup.elapsed().as_secs_f64();
    let start = Instant::now();
    let reuse = u64::from(integrator.light_reuse());
    let pass_spp = spp.div_ceil(TARGET_PASSES).max(1);
    let mut next = 0u32;
    let mut interrupted = false;
    while next < spp {
        if cancel.load(Ordering::Relaxed) {
            interrupted = true;
            break;
        }
        let first = options.first_sample + next as u64;
        // A pass ends on a light-reuse group boundary (counted from sample 0), also when the
        // range starts inside a group, so only the range's own ends can cut a group. (A cut
        // group traces its light subpath once per piece: the same subpath, so the film is
        // unchanged, but the reuse is lost.)
        let end = (first + u64::from(pass_spp)).next_multiple_of(reuse);
        let count = ((end - first) as u32).min(spp - next);
        let rows: Vec<Option<RowResult>> = pool.install(|| {
            (0..height)
                .into_par_iter()
                .map_init(BidirScratch::new, |scratch, y| {
                    if cancel.load(Ordering::Relaxed) {
                        return None;
                    }
                    let mut row = RowResult {
                        sums: vec![0.0; width as usize * channels],
                        splats: Vec::new(),
                        bad: 0,
                    };
                    let mut splats: Vec<Splat> = Vec::new();
                    for x in 0..width {
                        let pixel = y as u64 * width as u64 + x as u64;
                        for s in first..first + count as u64 {
                            let mut rng = SampleStream::new(seed, pixel, s);
                            // Samples of one light-reuse group share the light subpath and so
                            // its wavelength (stratified over the groups).
                            let group = s / reuse;
                            let wl =
                                wavelengths.sample(stratified_wavelength_u(seed, pixel, group));
                            let light_subpath = if reuse == 1 {
                                LightSubpath::Own
                            } else {
                                LightSubpath::Shared {
                                    key: LightGroup {
                                        seed,
                                        pixel,
                                        group,
                                        lambda_bits: wl.lambda.to_bits(),
                                    },
                                    stream: SampleStream::new(
                                        seed,
                                        pixel,
                                        SHARED_LIGHT_SUBPATH | group,
                                    ),
                                }
                            };
                            splats.clear();
                            let value = integrator.estimate(
                                scene,
                                sensor,
                                (x, y),
                                wl.lambda,
                                wl.measure,
                                &mut rng,
                                light_subpath,
                                scratch,
                                &mut splats,
                            );
                            if !value.is_finite() || splats.iter().any(|s| !s.value.is_finite()) {
                                row.bad += 1;
                                continue;
                            }
                            let acc =
                                &mut row.sums[x as usize * channels..(x as usize + 1) * channels];
                            for (a, w) in acc.iter_mut().zip(wl.weight) {
                                *a += w * value;
                            }
                            row.splats.extend(
                                splats
                                    .iter()
                                    .map(|s| (s.pixel, wl.weight.map(|w| w * s.value))),
                            );
                        }
                    }
                    let (r, l) = scratch.take_counts();
                    rays.fetch_add(r, Ordering::Relaxed);
                    fsd_lobes.fetch_add(l, Ordering::Relaxed);
                    let d = done.fetch_add(count as u64 * width as u64, Ordering::Relaxed)
                        + count as u64 * width as u64;
                    progress(d, total);
                    Some(row)
                })
                .collect()
        });
        if rows.iter().any(Option::is_none) {
            interrupted = true;
            break;
        }
        for (y, row) in rows.into_iter().flatten().enumerate() {
            for x in 0..width as usize {
                let pixel = y * width as usize + x;
                film.add(pixel, &row.sums[x * channels..(x + 1) * channels], count);
            }
            for (pixel, v) in &row.splats {
                film.add(*pixel, &v[..channels], 0);
            }
            invalid += row.bad;
        }
        completed += count as u64 * width as u64 * height as u64;
        next += count;
    }
    let stats = RenderStats {
        seconds: start.elapsed().as_secs_f64(),
        setup_seconds,
        samples: completed,
        rays: rays.load(Ordering::Relaxed),
        fsd_lobes: fsd_lobes.load(Ordering::Relaxed),
        invalid_samples: invalid,
        threads,
    };
    Ok(RenderOutput {
        film,
        stats,
        interrupted: interrupted || completed < total,
    })
}
