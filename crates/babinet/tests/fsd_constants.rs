//! FSD Eq. 33: 𝔍₁, 𝔍₂ from babinet's own integration of their definitions, and agreement of the
//! sampling tables' normalisation with them.

use babinet::optics::fsd::tables::{lobe_power_constants, tables, TABLE_RHO_MAX};
use std::time::Instant;

/// design.md (independent integration of ∫(1−χ)α_n² over ℝ², χ = e^{−|ζ|²/6}): 0.004613 and
/// 0.12459 — not the printed 0.0045255 and 0.11487543.
const DESIGN_J1: f64 = 0.004613;
const DESIGN_J2: f64 = 0.12459;

#[test]
fn lobe_constants_from_definitions() {
    let (j1, j2) = lobe_power_constants(400.0);
    println!("J1 = {j1:.7}, J2 = {j2:.7}");
    // The design values carry 4 significant digits.
    assert!((j1 / DESIGN_J1 - 1.0).abs() < 2e-4 * 5.0, "J1 = {j1}");
    assert!((j2 / DESIGN_J2 - 1.0).abs() < 1e-4 * 5.0, "J2 = {j2}");
    // Converged in the cut-off radius (tail model C/ρ).
    let (j1b, j2b) = lobe_power_constants(100.0);
    assert!(
        (j1b / j1 - 1.0).abs() < 1e-3 && (j2b / j2 - 1.0).abs() < 1e-3,
        "{j1b} {j2b}"
    );
}

#[test]
fn sampling_tables_normalisation_matches_constants() {
    let t0 = Instant::now();
    let t = tables();
    println!("tables built in {:?}", t0.elapsed());
    let (j1, j2) = lobe_power_constants(400.0);
    // The tables stop at ρ_max; the α₂ tail beyond carries ≈ 1/(π ρ_max) of mass.
    let tail2 = 1.0 / (std::f64::consts::PI * TABLE_RHO_MAX);
    println!(
        "table J1 = {:.7}, J2 = {:.7} (+tail {tail2:.2e})",
        t.linear.total(),
        t.mean.total()
    );
    assert!((t.linear.total() / j1 - 1.0).abs() < 3e-3);
    assert!(((t.mean.total() + tail2) / j2 - 1.0).abs() < 3e-3);
}
