//! Integrator plugins: Mitsuba's `path` (`src/integrators/path.cpp`) and `ptracer`
//! (`src/integrators/ptracer.cpp`), and babinet's `bdpt` (Mitsuba 0.6's `bdpt` name). The light
//! tracer and BDPT take babinet's free-space-diffraction parameters (`fsd`, `fsd_probability`,
//! `fsd_beam_sigma` in wavelengths, `fsd_search_radius` in beam sigmas); `path` is ray optics
//! only (a camera path cannot sample the FSD lobe, which depends on the light-side direction).

use super::properties::Props;
use crate::error::Result;
use crate::integrators::bdpt::MAX_LIGHT_REUSE;
use crate::integrators::FsdSettings;
use crate::scene::{IntegratorDesc, IntegratorKind};

/// Shared `max_depth` (−1 = unbounded, default), `rr_depth` (default 5, ≥ 1), `hide_emitters`.
fn common(p: &mut Props<'_>, kind: IntegratorKind) -> Result<IntegratorDesc> {
    let d = IntegratorDesc::default();
    let max_depth =
        p.integer_in("max_depth", i64::from(d.max_depth), -1, i64::from(i32::MAX))? as i32;
    let rr_depth = p.integer_in("rr_depth", i64::from(d.rr_depth), 1, i64::from(u32::MAX))? as u32;
    let hide_emitters = p.boolean_or("hide_emitters", d.hide_emitters)?;
    Ok(IntegratorDesc {
        kind,
        max_depth,
        rr_depth,
        hide_emitters,
        fsd: FsdSettings::disabled(),
        light_reuse: d.light_reuse,
    })
}

pub(crate) fn path<'a>(p: &mut Props<'a>) -> Result<IntegratorDesc> {
    common(p, IntegratorKind::Path)
}

/// FSD parameters with the paper's defaults (FSD §6: probability 0.9, σ = 25λ, radius 3σ).
fn fsd(p: &mut Props<'_>) -> Result<FsdSettings> {
    let d = FsdSettings::default();
    let enabled = p.boolean_or("fsd", true)?;
    let probability = p.float_or("fsd_probability", d.probability)?;
    if !(probability > 0.0 && probability < 1.0) {
        return Err(p
            .element("fsd_probability")
            .unwrap_or(p.el)
            .err(format!("fsd_probability {probability} must lie in (0, 1)")));
    }
    let beam_sigma = p.float_or("fsd_beam_sigma", d.beam_sigma_wavelengths)?;
    if let Err(why) = crate::integrators::check_beam_sigma(beam_sigma) {
        return Err(p
            .element("fsd_beam_sigma")
            .unwrap_or(p.el)
            .err(format!("fsd_beam_sigma {why}")));
    }
    let radius = p.float_or("fsd_search_radius", d.search_radius_sigmas)?;
    if let Err(why) = crate::integrators::check_search_radius(radius) {
        return Err(p
            .element("fsd_search_radius")
            .unwrap_or(p.el)
            .err(format!("fsd_search_radius {why}")));
    }
    Ok(FsdSettings {
        enabled,
        probability,
        beam_sigma_wavelengths: beam_sigma,
        search_radius_sigmas: radius,
    })
}

pub(crate) fn ptracer<'a>(p: &mut Props<'a>) -> Result<IntegratorDesc> {
    let mut d = common(p, IntegratorKind::LightTracer)?;
    d.fsd = fsd(p)?;
    Ok(d)
}

pub(crate) fn bdpt<'a>(p: &mut Props<'a>) -> Result<IntegratorDesc> {
    let mut d = common(p, IntegratorKind::Bdpt)?;
    d.fsd = fsd(p)?;
    d.light_reuse = p.integer_in(
        "light_reuse",
        i64::from(d.light_reuse),
        1,
        i64::from(MAX_LIGHT_REUSE),
    )? as u32;
    Ok(d)
}
