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
    /// Override a scene `<default>`: -D name=value (repeatable; the last of one name wins; a name the scene does not have is an error).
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

/// `--exposure`: stops, or the automatic exposure (`None`: the film's default).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Exposure {
    Auto,
    Stops(f64),
}

/// Parses `--exposure` before any work: a finite number of stops or "auto".
fn parse_exposure(v: Option<&str>) -> Result<Option<Exposure>> {
    match v {
        None => Ok(None),
        Some("auto") => Ok(Some(Exposure::Auto)),
        Some(v) => match v.parse::<f64>() {
            Ok(s) if s.is_finite() => Ok(Some(Exposure::Stops(s))),
            _ => bail!("--exposure expects a finite number of stops or 'auto', got '{v}'"),
        },
    }
}

/// A sensor id as a file-name part: letters, digits, '-', '_' and '.' kept, anything else
/// (path separators included) replaced by '_', so outputs stay inside `-o`.
fn file_safe(id: &str) -> String {
    let s: String = id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.chars().all(|c| c == '.') {
        s.replace('.', "_")
    } else {
        s
    }
}

/// The output name of every sensor: the scene's stem, with `_<id>` (or `_<index>`) where the
/// scene has several; distinct names are checked before rendering (a later sensor must not
/// overwrite an earlier one's files).
fn sensor_names(stem: &str, ids: &[Option<String>]) -> Result<Vec<String>> {
    if ids.len() == 1 {
        return Ok(vec![stem.to_string()]);
    }
    let names: Vec<String> = ids
        .iter()
        .enumerate()
        .map(|(i, id)| {
            let part = id.as_deref().map_or_else(|| i.to_string(), file_safe);
            format!("{stem}_{part}")
        })
        .collect();
    for (i, a) in names.iter().enumerate() {
        if let Some(j) = names[..i].iter().position(|b| b == a) {
            bail!(
                "sensors {j} and {i} would both write '{a}.*': give them distinct ids \
                 (ids are used in output file names)"
            );
        }
    }
    Ok(names)
}

pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let defines = parse_defines(&args.defines)?;
    let exposure = parse_exposure(args.exposure.as_deref())?;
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
    if !args.quiet {
        for caveat in babinet::render::caveats(&scene) {
            eprintln!("warning: {caveat}");
        }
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

    let ids: Vec<Option<String>> = scene.sensors.iter().map(|s| s.id.clone()).collect();
    let names = sensor_names(&stem, &ids)?;
    let mut interrupted = false;
    for (i, sensor) in scene.sensors.iter().enumerate() {
        let name = names[i].clone();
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
            exposure,
            &args.formats,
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
    exposure: Option<Exposure>,
    formats: &[OutputFormat],
    measure: babinet::sensors::Measure,
) -> Result<()> {
    let film = &out.film;
    let (w, h) = (film.width, film.height);
    let wants = |f: OutputFormat| formats.contains(&f);
    let mono = matches!(film.response, SensorResponse::Monochrome { .. });
    // The writers convert per pixel: no copy of the image beyond the values they read (a film
    // that fits should not fail for want of memory to write it).
    if mono && (wants(OutputFormat::Exr) || wants(OutputFormat::Npy)) {
        let v: Vec<f64> = film.means();
        if wants(OutputFormat::Exr) {
            write_exr_mono(&dir.join(format!("{name}.exr")), w, h, &v)?;
        }
        if wants(OutputFormat::Npy) {
            write_npy_f64(
                &dir.join(format!("{name}.npy")),
                &[h as usize, w as usize],
                &v,
            )?;
        }
    }
    let rgb_needed = wants(OutputFormat::Png)
        || (!mono && (wants(OutputFormat::Exr) || wants(OutputFormat::Npy)));
    if !rgb_needed {
        return Ok(());
    }
    let rgb = film.linear_rgb();
    if !mono {
        if wants(OutputFormat::Exr) {
            write_exr_rgb(&dir.join(format!("{name}.exr")), w, h, &rgb)?;
        }
        if wants(OutputFormat::Npy) {
            write_npy_f64(
                &dir.join(format!("{name}.npy")),
                &[h as usize, w as usize, 3],
                rgb.as_flattened(),
            )?;
        }
    }
    if wants(OutputFormat::Png) {
        let ev = match exposure {
            Some(Exposure::Auto) => tonemap::auto_exposure(&rgb, AUTO_EXPOSURE_QUANTILE),
            Some(Exposure::Stops(s)) => s,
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
    }
    Ok(())
}

/// Quantile mapped to white by automatic exposure (robust to a few fireflies).
const AUTO_EXPOSURE_QUANTILE: f64 = 0.995;
