//! BSDF plugins: `diffuse`, `conductor`, `dielectric`, `twosided` with Mitsuba 3's parameter names
//! and defaults (`src/bsdfs/*.cpp`).

use super::loader::Loader;
use super::properties::{Props, Value};
use super::spectra::Role;
use crate::error::Result;
use crate::optics::bsdf::Bsdf;
use crate::spectrum::materials::{named_conductor, named_ior};
use crate::spectrum::Spectrum;

/// Mitsuba's `diffuse` reflectance default.
const DEFAULT_DIFFUSE_REFLECTANCE: f64 = 0.5;
/// Mitsuba's `dielectric` defaults: interior BK7 glass, exterior air.
const DEFAULT_INT_IOR: &str = "bk7";
const DEFAULT_EXT_IOR: &str = "air";

pub(crate) fn diffuse<'a>(l: &mut Loader<'a>, p: &mut Props<'a>) -> Result<Bsdf> {
    let reflectance = l.spectrum_or(
        p,
        "reflectance",
        Role::Reflectance,
        DEFAULT_DIFFUSE_REFLECTANCE,
    )?;
    Ok(Bsdf::Diffuse { reflectance })
}

/// `material` (a Mitsuba conductor name) or `eta`/`k`; neither means Mitsuba's "none" (η = 0,
/// κ = 1: a perfect mirror).
pub(crate) fn conductor<'a>(l: &mut Loader<'a>, p: &mut Props<'a>) -> Result<Bsdf> {
    let material = p.string("material")?;
    let eta = l.spectrum(p, "eta", Role::Unbounded)?;
    let k = l.spectrum(p, "k", Role::Unbounded)?;
    let (eta, k) = match material {
        Some(name) if name != "none" => {
            let el = p.element("material").unwrap_or(p.el);
            if eta.is_some() || k.is_some() {
                return Err(el.err("give either 'material' or 'eta'/'k', not both"));
            }
            named_conductor(&name)
                .ok_or_else(|| el.err(format!("unknown conductor material '{name}'")))?
        }
        _ => (
            eta.unwrap_or(Spectrum::Uniform(0.0)),
            k.unwrap_or(Spectrum::Uniform(1.0)),
        ),
    };
    let specular_reflectance = l.spectrum_or(p, "specular_reflectance", Role::Reflectance, 1.0)?;
    Ok(Bsdf::Conductor {
        eta,
        k,
        specular_reflectance,
    })
}

/// An IOR given as a number or a Mitsuba material name.
fn ior(p: &mut Props, name: &'static str, default: &str) -> Result<f64> {
    let (v, el) = match p.get(name) {
        None => {
            let v = named_ior(default).ok_or_else(|| {
                p.el.err(format!(
                    "the default {name} '{default}' is not in babinet's IOR table"
                ))
            })?;
            return Ok(v);
        }
        Some((Value::Float(v), el)) => (v, el),
        Some((Value::Integer(v), el)) => (v as f64, el),
        Some((Value::String(s), el)) => (
            named_ior(&s).ok_or_else(|| el.err(format!("unknown IOR name '{s}'")))?,
            el,
        ),
        Some((other, el)) => {
            return Err(el.err(format!(
                "'{name}' must be a <float> or a <string> material name, not a <{}>",
                other.kind()
            )))
        }
    };
    if v <= 0.0 {
        return Err(el.err(format!("{name} = {v} must be positive")));
    }
    Ok(v)
}

pub(crate) fn dielectric<'a>(l: &mut Loader<'a>, p: &mut Props<'a>) -> Result<Bsdf> {
    let int_ior = ior(p, "int_ior", DEFAULT_INT_IOR)?;
    let ext_ior = ior(p, "ext_ior", DEFAULT_EXT_IOR)?;
    let specular_reflectance = l.spectrum_or(p, "specular_reflectance", Role::Reflectance, 1.0)?;
    let specular_transmittance =
        l.spectrum_or(p, "specular_transmittance", Role::Reflectance, 1.0)?;
    Ok(Bsdf::Dielectric {
        int_ior,
        ext_ior,
        specular_reflectance,
        specular_transmittance,
    })
}

/// One nested BSDF for both sides, or two (front, back).
pub(crate) fn twosided<'a>(l: &mut Loader<'a>, p: &mut Props<'a>) -> Result<Bsdf> {
    let children = p.children("bsdf");
    let mut sides = Vec::with_capacity(2);
    for c in &children {
        let b = l.child_bsdf(*c)?;
        if matches!(b, Bsdf::TwoSided { .. }) {
            return Err(c
                .site()
                .err("a twosided BSDF cannot contain another twosided BSDF"));
        }
        sides.push(b);
    }
    match sides.len() {
        1 => {
            let b = Box::new(sides.remove(0));
            Ok(Bsdf::TwoSided {
                front: b.clone(),
                back: b,
            })
        }
        2 => {
            let back = Box::new(sides.remove(1));
            Ok(Bsdf::TwoSided {
                front: Box::new(sides.remove(0)),
                back,
            })
        }
        n => Err(p
            .el
            .err(format!("twosided needs one or two nested BSDFs, found {n}"))),
    }
}
