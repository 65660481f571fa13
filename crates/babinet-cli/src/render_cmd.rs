//! `babinet render`: load a scene, render each sensor with progress, write images and statistics.

use anyhow::{bail, Context, Result};
use babinet::io::{tonemap, write_exr_mono, write_exr_rgb, write_npy_f64, write_png_rgb8};
use babinet::render::{render, RenderOptions, RenderOutput};
use babinet::scene::{mitsuba, Scene};
use babinet::spectrum::SensorResponse;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Exit status after a render interrupted by Ctrl-C (128 + SIGINT, the shell convention).
const EXIT_INTERRUPTED: u8 = 130;

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    Png,
    Exr,
    Npy,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Scene file (Mitsuba 3 XML).
    pub scene: PathBuf,
    /// Output directory (created if missing).
    #[arg(short, long, default_value = "out")]
    pub output: PathBuf,
    /// Override a scene `<default>`: -D name=value (repeatable).
    #[arg(short = 'D', value_name = "NAME=VALUE")]
    pub defines: Vec<String>,
    /// Samples per pixel (default: the scene's sampler `sample_count`).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Random seed (default: the scene's sampler `seed`); same seed ⇒ identical images.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (0 = all cores); the image does not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// PNG exposure in stops; "auto" scales the 99.5th percentile to white (default: 0 for RGB
    /// radiance, auto for irradiance and monochrome films).
    #[arg(long)]
    pub exposure: Option<String>,
    /// Files to write, comma separated: png (tonemapped sRGB), exr (linear float32), npy (linear
    /// float64, [H, W, 3] or [H, W] for monochrome films).
    #[arg(long, value_delimiter = ',', default_value = "png,exr,npy")]
    pub formats: Vec<OutputFormat>,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

fn parse_defines(defines: &[String]) -> Result<Vec<(String, String)>> {
    defines
        .iter()
        .map(|d| match d.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.to_string())),
            _ => bail!("-D expects NAME=VALUE, got '{d}'"),
        })
        .collect()
}

pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let defines = parse_defines(&args.defines)?;
    let t_load = Instant::now();
    let desc = mitsuba::load_scene(&args.scene, &defines)?;
    let scene = Scene::new(desc).with_context(|| format!("preparing {}", args.scene.display()))?;
    if scene.sensors.is_empty() {
        bail!("{}: the scene has no <sensor>", args.scene.display());
    }
    if !args.quiet {
        eprintln!(
            "loaded {} ({} shapes, {} triangles, {} emitters) in {:.2} s",
            args.scene.display(),
            scene.shapes.len(),
            scene.triangle_count(),
            scene.emitters.len(),
            t_load.elapsed().as_secs_f64()
        );
    }
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;

    let cancel = Arc::new(AtomicBool::new(false));
    {
        let cancel = cancel.clone();
        // A second Ctrl-C while writing is ignored: the first one already asked to stop.
        let _ = ctrlc::set_handler(move || cancel.store(true, Ordering::SeqCst));
    }
    let stem = args
        .scene
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("render")
        .to_string();
    let options = RenderOptions {
        spp: args.spp,
        seed: args.seed,
        threads: args.threads,
        first_sample: 0,
    };

    let mut interrupted = false;
    for (i, sensor) in scene.sensors.iter().enumerate() {
        let name = if scene.sensors.len() == 1 {
            stem.clone()
        } else {
            format!(
                "{stem}_{}",
                sensor.id.clone().unwrap_or_else(|| i.to_string())
            )
        };
        let bar = if args.quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
        };
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix} [{bar:40}] {percent:>3}% {elapsed_precise} ETA {eta_precise} {msg}",
            )
            .expect("static template")
            .progress_chars("=> "),
        );
        bar.set_prefix(name.clone());
        let out = render(&scene, i, &options, &cancel, &|done, total| {
            bar.set_length(total);
            bar.set_position(done);
        })?;
        bar.finish_and_clear();
        write_outputs(
            &args.output,
            &name,
            &out,
            args.exposure.as_deref(),
            sensor.measure,
        )?;
        let s = out.stats;
        if !args.quiet || out.interrupted {
            eprintln!(
                "{name}: {} samples in {:.2} s on {} threads{} — {:.3} M samples/s, {:.3} M rays/s{}{}{}",
                s.samples,
                s.seconds,
                s.threads,
                if s.setup_seconds > 0.0 { format!(" (after {:.2} s of FSD set-up)", s.setup_seconds) } else { String::new() },
                s.samples as f64 / s.seconds.max(1e-9) / 1e6,
                s.rays as f64 / s.seconds.max(1e-9) / 1e6,
                if s.fsd_lobes > 0 { format!(", {:.3} FSD lobes per sample", s.fsd_lobes as f64 / s.samples.max(1) as f64) } else { String::new() },
                if s.invalid_samples > 0 { format!(", {} invalid samples discarded", s.invalid_samples) } else { String::new() },
                if out.interrupted { format!(" (interrupted: ≥{} spp written)", out.film.min_samples()) } else { String::new() },
            );
        }
        if out.interrupted {
            interrupted = true;
            break;
        }
    }
    Ok(if interrupted {
        ExitCode::from(EXIT_INTERRUPTED)
    } else {
        ExitCode::SUCCESS
    })
}

fn write_outputs(
    dir: &Path,
    name: &str,
    out: &RenderOutput,
    exposure: Option<&str>,
    measure: babinet::sensors::Measure,
) -> Result<()> {
    let film = &out.film;
    let (w, h) = (film.width, film.height);
    let rgb = film.linear_rgb();
    let mono = matches!(film.response, SensorResponse::Monochrome { .. });
    let exr = dir.join(format!("{name}.exr"));
    let npy = dir.join(format!("{name}.npy"));
    // The writers convert per pixel: no copy of the image beyond `rgb` (a film that fits
    // should not fail for want of memory to write it).
    if mono {
        let v: Vec<f64> = film.means();
        write_exr_mono(&exr, w, h, &v)?;
        write_npy_f64(&npy, &[h as usize, w as usize], &v)?;
    } else {
        write_exr_rgb(&exr, w, h, &rgb)?;
        write_npy_f64(&npy, &[h as usize, w as usize, 3], rgb.as_flattened())?;
    }
    let ev = match exposure {
        Some("auto") => tonemap::auto_exposure(&rgb, AUTO_EXPOSURE_QUANTILE),
        Some(v) => v.parse::<f64>().with_context(|| {
            format!("--exposure expects a number of stops or 'auto', got '{v}'")
        })?,
        None if mono || measure == babinet::sensors::Measure::Irradiance => {
            tonemap::auto_exposure(&rgb, AUTO_EXPOSURE_QUANTILE)
        }
        None => 0.0,
    };
    write_png_rgb8(
        &dir.join(format!("{name}.png")),
        w,
        h,
        &tonemap::to_srgb8(&rgb, ev),
    )?;
    Ok(())
}

/// Quantile mapped to white by automatic exposure (robust to a few fireflies).
const AUTO_EXPOSURE_QUANTILE: f64 = 0.995;
