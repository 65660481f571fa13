//! `babinet fsd-lobe`: build the free-space-diffraction BSDF at one hit of a mesh and write what
//! babinet builds — the lobe on a grid of the ξ-plane, the powers, and optionally samples.
//! The interface is fixed by issue 3 (other tooling depends on it).

use anyhow::{Context, Result};
use babinet::io::write_npy_f64;
use babinet::optics::fsd::{FsdLobe, DIRECTION_MAP};
use babinet::scene::{fsd_probe, meshio, FsdProbe, FsdProbeSettings};
use babinet::spectrum::units::parse_wavelength;
use clap::Args;
use glam::DVec3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct FsdLobeArgs {
    /// Mesh file (PLY or OBJ), coordinates in metres.
    pub mesh: PathBuf,
    /// Hit point O: X,Y,Z in metres.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub origin: DVec3,
    /// Propagation direction ẑ of the incident light: X,Y,Z (normalised).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub direction: DVec3,
    /// Up vector: the screen's ŷ is its part orthogonal to ẑ; x̂ = ŷ × ẑ.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub up: DVec3,
    /// Wavelength (500nm, 0.5um, 10cm, …) or frequency (3.5GHz, …).
    #[arg(long, allow_hyphen_values = true)]
    pub wavelength: String,
    /// Beam σ (amplitude standard deviation) in wavelengths.
    #[arg(long, default_value_t = 25.0)]
    pub beam_sigma: f64,
    /// Search radius in beam σ.
    #[arg(long, default_value_t = 3.0)]
    pub search_radius: f64,
    /// Half-width T of the ξ grid: ξ ∈ [−T, T]².
    #[arg(long, default_value_t = 1.0)]
    pub extent: f64,
    /// Grid resolution N (N×N cells).
    #[arg(long, default_value_t = 512)]
    pub resolution: usize,
    /// Number of importance samples to write to PREFIX.samples.npy.
    #[arg(long)]
    pub samples: Option<usize>,
    /// Seed of the samples.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output prefix: writes PREFIX.lobe.npy, PREFIX.json[, PREFIX.samples.npy].
    #[arg(long)]
    pub out: PathBuf,
}

fn parse_vec3(s: &str) -> Result<DVec3, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|c| {
            c.trim()
                .parse::<f64>()
                .map_err(|_| format!("'{c}' in '{s}' is not a number"))
        })
        .collect::<Result<_, _>>()?;
    match v[..] {
        [x, y, z] if x.is_finite() && y.is_finite() && z.is_finite() => Ok(DVec3::new(x, y, z)),
        [_, _, _] => Err(format!("'{s}' has a non-finite component")),
        _ => Err(format!(
            "expected X,Y,Z (three comma-separated numbers), got '{s}'"
        )),
    }
}

fn with_suffix(prefix: &Path, suffix: &str) -> PathBuf {
    let mut s = prefix.as_os_str().to_owned();
    s.push(suffix);
    PathBuf::from(s)
}

fn json_vec(v: DVec3) -> String {
    format!("[{:e}, {:e}, {:e}]", v.x, v.y, v.z)
}

pub fn run(a: FsdLobeArgs) -> Result<()> {
    let wavelength =
        parse_wavelength(&a.wavelength).map_err(|e| anyhow::anyhow!("--wavelength: {e}"))?;
    let settings = FsdProbeSettings {
        beam_sigma_wavelengths: a.beam_sigma,
        search_radius_sigmas: a.search_radius,
        extent: a.extent,
        resolution: a.resolution,
        samples: a.samples.unwrap_or(0),
        seed: a.seed,
        ..FsdProbeSettings::new(a.origin, a.direction, a.up, wavelength)
    };
    let mesh = meshio::load_mesh(&a.mesh)?;
    let probe = fsd_probe(mesh, &settings).map_err(|e| {
        let text = option_name(e);
        match text.strip_prefix("invalid mesh") {
            Some(rest) => anyhow::anyhow!("{}{rest}", a.mesh.display()),
            None => anyhow::anyhow!("{text}"),
        }
    })?;

    let n = a.resolution;
    let lobe_path = with_suffix(&a.out, ".lobe.npy");
    if let Some(dir) = lobe_path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    write_npy_f64(&lobe_path, &[n, n], &probe.grid)?;
    let json_path = with_suffix(&a.out, ".json");
    std::fs::write(&json_path, summary_json(&a, &probe))
        .with_context(|| format!("writing {}", json_path.display()))?;
    if let Some(m) = a.samples {
        write_npy_f64(
            &with_suffix(&a.out, ".samples.npy"),
            &[m, 5],
            probe.samples.as_flattened(),
        )?;
    }
    Ok(())
}

/// Names the CLI option behind a settings error (the library speaks of "beam sigma", the user
/// typed `--beam-sigma`).
fn option_name(e: babinet::Error) -> String {
    let text = e.to_string();
    for (what, option) in [
        ("invalid beam sigma", "--beam-sigma"),
        ("invalid search radius", "--search-radius"),
        ("invalid extent", "--extent"),
        ("invalid resolution", "--resolution"),
        ("invalid sample count", "--samples"),
        ("invalid up", "--up"),
        ("invalid direction", "--direction"),
        ("invalid wavelength", "--wavelength"),
    ] {
        if let Some(rest) = text.strip_prefix(what) {
            return format!("{option}{rest}");
        }
    }
    text
}

fn summary_json(a: &FsdLobeArgs, probe: &FsdProbe) -> String {
    let (frame, lobe, powers) = (&probe.frame, probe.lobe.as_ref(), &probe.powers);
    let (wavelength, sigma, radius) = (
        probe.params.wavelength,
        probe.params.beam_sigma,
        probe.search_radius,
    );
    let edges = probe.edge_count();
    let p = |f: fn(&babinet::optics::fsd::FsdPowers) -> f64| powers.as_ref().map_or(0.0, f);
    let mut s = String::from("{\n");
    let _ = writeln!(s, "  \"mesh\": {:?},", a.mesh.display().to_string());
    let _ = writeln!(s, "  \"fsd\": {},", lobe.is_some());
    let _ = writeln!(s, "  \"edge_count\": {edges},");
    let _ = writeln!(s, "  \"P_obstacle\": {:e},", p(|q| q.obstacle));
    let _ = writeln!(s, "  \"P_diffracted\": {:e},", p(|q| q.diffracted));
    let _ = writeln!(s, "  \"P_central\": {:e},", p(|q| q.central));
    // FSD Eq. 35 as printed, and ψ̄(0) (Eq. 34) it is built from: for comparison only
    // (docs/fsd.md §8, Figures).
    let _ = writeln!(
        s,
        "  \"P_central_paper_eq35\": {:e},",
        lobe.map_or(0.0, FsdLobe::paper_central_lobe_power)
    );
    let _ = writeln!(
        s,
        "  \"field_at_zero\": {:e},",
        lobe.map_or(0.0, |l| l.aperture().field_at_zero)
    );
    let _ = writeln!(
        s,
        "  \"surface_fraction\": {:e},",
        powers.as_ref().map_or(1.0, |q| q.surface_fraction)
    );
    let _ = writeln!(s, "  \"wavelength_m\": {wavelength:e},");
    let _ = writeln!(s, "  \"beam_sigma_m\": {sigma:e},");
    let _ = writeln!(s, "  \"search_radius_m\": {radius:e},");
    let _ = writeln!(s, "  \"extent\": {:e},", a.extent);
    let _ = writeln!(s, "  \"resolution\": {},", a.resolution);
    let _ = writeln!(
        s,
        "  \"frame\": {{\"origin\": {}, \"x\": {}, \"y\": {}, \"z\": {}}},",
        json_vec(frame.origin),
        json_vec(frame.x),
        json_vec(frame.y),
        json_vec(frame.z)
    );
    let _ = writeln!(s, "  \"direction_map\": \"{DIRECTION_MAP}\"");
    s.push_str("}\n");
    s
}
