//! Emitter plugins: `point`, `spot`, `directional`, `area`, `directionalarea`, with Mitsuba 3's
//! parameters and defaults (`src/emitters/*.cpp`; every emission spectrum defaults to a D65
//! illuminant of scale 1, Mitsuba's `texture_d65(…, 1)`).

use super::loader::Loader;
use super::properties::Props;
use super::spectra::Role;
use crate::emitters::{AreaEmitter, DirectionalAreaEmitter, Emitter};
use crate::error::Result;
use crate::geometry::TriangleMesh;
use glam::DVec3;

/// Mitsuba's `spot` defaults: cutoff 20°, beam width ¾ of the cutoff.
const DEFAULT_CUTOFF_DEG: f64 = 20.0;
const DEFAULT_BEAM_FRACTION: f64 = 0.75;
/// Largest spot cutoff: a half-space.
const MAX_CUTOFF_DEG: f64 = 90.0;

fn not_in_shape(p: &Props, shape: Option<(usize, &TriangleMesh)>) -> Result<()> {
    match shape {
        Some(_) => Err(p
            .el
            .err("only an 'area' emitter (or 'directionalarea') can be nested in a shape")),
        None => Ok(()),
    }
}

/// `position` or `to_world` (its translation), `intensity`.
pub(crate) fn point<'a>(
    l: &mut Loader<'a>,
    p: &mut Props<'a>,
    shape: Option<(usize, &TriangleMesh)>,
) -> Result<Emitter> {
    not_in_shape(p, shape)?;
    let position = match (p.vec3("position")?, p.transform("to_world")?) {
        (Some(_), Some(_)) => {
            return Err(p.el.err("give either 'position' or 'to_world', not both"))
        }
        (Some(pos), None) => pos,
        (None, Some(t)) => t.point(DVec3::ZERO),
        (None, None) => DVec3::ZERO,
    };
    let intensity = l.spectrum_or(p, "intensity", Role::Emission, 1.0)?;
    Ok(Emitter::Point {
        position,
        intensity,
    })
}

/// `to_world` (local +z is the axis), `intensity`, `cutoff_angle`, `beam_width` (degrees).
pub(crate) fn spot<'a>(
    l: &mut Loader<'a>,
    p: &mut Props<'a>,
    shape: Option<(usize, &TriangleMesh)>,
) -> Result<Emitter> {
    not_in_shape(p, shape)?;
    let to_world = p.transform("to_world")?.unwrap_or_default();
    let intensity = l.spectrum_or(p, "intensity", Role::Emission, 1.0)?;
    let cutoff = p.float_or("cutoff_angle", DEFAULT_CUTOFF_DEG)?;
    let beam = p.float_or("beam_width", cutoff * DEFAULT_BEAM_FRACTION)?;
    if !(cutoff > 0.0 && cutoff <= MAX_CUTOFF_DEG) {
        return Err(p
            .element("cutoff_angle")
            .unwrap_or(p.el)
            .err(format!("cutoff_angle {cutoff}° must be in (0°, 90°]")));
    }
    if !(beam > 0.0 && beam <= cutoff) {
        return Err(p.element("beam_width").unwrap_or(p.el).err(format!(
            "beam_width {beam}° must be in (0°, cutoff_angle = {cutoff}°]"
        )));
    }
    Ok(Emitter::Spot {
        to_world,
        intensity,
        cutoff_angle_deg: cutoff,
        beam_width_deg: beam,
    })
}

/// `direction` (where the light travels) or `to_world` (its local +z), `irradiance`.
pub(crate) fn directional<'a>(
    l: &mut Loader<'a>,
    p: &mut Props<'a>,
    shape: Option<(usize, &TriangleMesh)>,
) -> Result<Emitter> {
    not_in_shape(p, shape)?;
    let dir = match (p.vec3("direction")?, p.transform("to_world")?) {
        (Some(_), Some(_)) => {
            return Err(p.el.err("give either 'direction' or 'to_world', not both"))
        }
        (Some(d), None) => d,
        (None, Some(t)) => t.vector(DVec3::Z),
        (None, None) => DVec3::Z,
    };
    let site = p
        .element("direction")
        .or(p.element("to_world"))
        .unwrap_or(p.el);
    let direction = dir
        .try_normalize()
        .ok_or_else(|| site.err("the direction is zero"))?;
    let irradiance = l.spectrum_or(p, "irradiance", Role::Emission, 1.0)?;
    Ok(Emitter::Directional {
        direction,
        irradiance,
    })
}

/// `radiance`; only inside a shape, whose transform it inherits.
pub(crate) fn area<'a>(
    l: &mut Loader<'a>,
    p: &mut Props<'a>,
    shape: Option<(usize, &TriangleMesh)>,
) -> Result<Emitter> {
    let Some((index, mesh)) = shape else {
        return Err(p.el.err("an area emitter must be nested inside a <shape>"));
    };
    if p.has("to_world") {
        return Err(p
            .element("to_world")
            .unwrap_or(p.el)
            .err("an area emitter inherits its shape's transform; 'to_world' is not allowed"));
    }
    // An emitter without area emits nothing and cannot be sampled (its position density is
    // infinite): an input error, as for `directionalarea`.
    let area = crate::geometry::shapes::surface_area(mesh);
    if area.is_nan() || area <= 0.0 {
        return Err(p
            .el
            .err("the shape has zero area: an area emitter needs a surface"));
    }
    let radiance = l.spectrum_or(p, "radiance", Role::Emission, 1.0)?;
    Ok(Emitter::Area(AreaEmitter::new(index, mesh, radiance)))
}

/// `radiance` (the exitance, W/m² per unit wavelength); only inside a flat shape, along whose
/// normal it emits.
pub(crate) fn directional_area<'a>(
    l: &mut Loader<'a>,
    p: &mut Props<'a>,
    shape: Option<(usize, &TriangleMesh)>,
) -> Result<Emitter> {
    let Some((index, mesh)) = shape else {
        return Err(p
            .el
            .err("a directionalarea emitter must be nested inside a <shape>"));
    };
    if p.has("to_world") {
        return Err(p.element("to_world").unwrap_or(p.el).err(
            "a directionalarea emitter inherits its shape's transform; 'to_world' is not allowed",
        ));
    }
    let radiance = l.spectrum_or(p, "radiance", Role::Emission, 1.0)?;
    DirectionalAreaEmitter::new(index, mesh, radiance)
        .map(Emitter::DirectionalArea)
        .map_err(|e| p.el.err(format!("directionalarea: {e}")))
}
