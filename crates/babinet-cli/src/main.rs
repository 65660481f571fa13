//! `babinet` — command-line interface of the babinet wave-optical path tracer.

mod fsd_lobe_cmd;
mod render_cmd;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// babinet: a spectral, wave-optical path tracer (free-space diffraction, Gaussian beams, radio).
///
/// Scenes are Mitsuba 3 XML files (see docs/scene-format.md). Examples:
///
///   babinet render scenes/cornell-box/cornell-box.xml -o out/
///
///   babinet render scene.xml -o out/ -D spp=64 --seed 7 --threads 2
///
///   babinet fsd-lobe slit.ply --origin 0,0,0 --direction 0,0,-1 --up 0,1,0 --wavelength 500nm --out lobe
#[derive(Parser, Debug)]
#[command(name = "babinet", version, about, long_about, verbatim_doc_comment)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render every sensor of a scene to EXR (linear), PNG (sRGB) and NPY (float64) files.
    Render(render_cmd::RenderArgs),
    /// Build the free-space-diffraction BSDF at one hit of a mesh and write its lobe on the
    /// ξ-plane (PREFIX.lobe.npy), its powers and frame (PREFIX.json) and optional samples.
    FsdLobe(fsd_lobe_cmd::FsdLobeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render_cmd::run(args),
        Command::FsdLobe(args) => fsd_lobe_cmd::run(args).map(|()| ExitCode::SUCCESS),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
