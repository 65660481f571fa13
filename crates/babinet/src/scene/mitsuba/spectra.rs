//! Spectral parameters: `<float>`, `<rgb>`, `<spectrum value|filename>` and spectrum plugins
//! (`<spectrum type="blackbody|uniform|d65|lines">`), turned into [`Spectrum`]s according to
//! what the parameter means — Mitsuba 3's spectral-mode rules (`xml.cpp`, `Properties::texture_d65`):
//!
//! | written as                     | emission (emitters)                 | reflectance (BSDFs) |
//! |--------------------------------|-------------------------------------|---------------------|
//! | `<float>`, one-value spectrum  | D65 illuminant × value              | uniform value       |
//! | `<rgb>`                        | `rgb_illuminant` (sRGB × D65)       | `rgb_reflectance`   |
//! | `λ:value` list or `.spd` file  | piecewise linear, values as written | piecewise linear    |
//!
//! Mitsuba multiplies emitter `λ:value` lists by 1/∫ȳ (`MI_CIE_Y_NORMALIZATION`) because its film
//! integrates ∫L·ȳ dλ unnormalised; babinet's film divides by ∫ȳ instead, so the values are kept as
//! written and images agree. Complex IOR parts (`eta`, `k`) are "unbounded": numbers or spectra only.

use super::element::Element;
use super::loader::Loader;
use super::properties::{Props, Value};
use super::registry::SPECTRA;
use super::values;
use crate::error::{Error, Location, Result};
use crate::spectrum::{units::parse_wavelength, Spectrum};

/// What a spectral parameter means, which decides how colours and constants are interpreted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    /// Radiance, intensity or irradiance of an emitter.
    Emission,
    /// A reflectance or transmittance factor of a BSDF.
    Reflectance,
    /// An unbounded physical quantity (η, κ).
    Unbounded,
}

/// Nanometres per metre: Mitsuba spectra give wavelengths in nm, babinet stores metres. (Dividing
/// by 1e9 is exact for integral nm values, multiplying by 1e-9 is not.)
const NM_PER_M: f64 = 1e9;

/// Turns a spectrum-module error into a parse error at `el`.
pub(crate) fn at(el: &Element, r: Result<Spectrum>) -> Result<Spectrum> {
    r.map_err(|e| match e {
        Error::Invalid { what, message } => el.err(format!("invalid {what}: {message}")),
        other => other,
    })
}

pub(crate) fn constant(el: &Element, value: f64, role: Role) -> Result<Spectrum> {
    match role {
        Role::Emission => {
            if value < 0.0 {
                return Err(el.err(format!("emission {value} is negative")));
            }
            at(el, Spectrum::rgb_illuminant([value; 3]))
        }
        Role::Reflectance | Role::Unbounded => at(el, Spectrum::uniform(value)),
    }
}

fn rgb(el: &Element, c: [f64; 3], role: Role) -> Result<Spectrum> {
    match role {
        // `rgb_illuminant` clamps negative components (colours outside the gamut); a negative
        // emission given as such is an input error, as for a <float>.
        Role::Emission if c.iter().any(|&v| v < 0.0) => Err(el.err(format!(
            "emission rgb ({}, {}, {}) has a negative component",
            c[0], c[1], c[2]
        ))),
        Role::Emission => at(el, Spectrum::rgb_illuminant(c)),
        Role::Reflectance => at(el, Spectrum::rgb_reflectance(c)),
        Role::Unbounded => {
            Err(el
                .err("an <rgb> cannot give an index of refraction; use a <float> or a <spectrum>"))
        }
    }
}

impl<'a> Loader<'a> {
    /// The spectral parameter `name` of `props`, if given.
    pub(crate) fn spectrum(
        &self,
        props: &mut Props<'a>,
        name: &'static str,
        role: Role,
    ) -> Result<Option<Spectrum>> {
        let s = match props.get(name) {
            None => return Ok(None),
            Some((Value::Float(v), el)) => constant(el, v, role)?,
            Some((Value::Integer(v), el)) => constant(el, v as f64, role)?,
            Some((Value::Rgb(c), el)) => rgb(el, c, role)?,
            Some((Value::Spectrum(el), _)) => self.spectrum_element(el, role)?,
            Some((other, el)) => {
                return Err(el.err(format!(
                "parameter '{name}' must be a <float>, <rgb> or <spectrum>, but a <{}> was given",
                other.kind()
            )))
            }
        };
        // Every form of emission (a float, an <rgb>, sampled, uniform, blackbody …) is checked
        // here once: a negative or overflowing one would render black or as invalid samples.
        if role == Role::Emission {
            if let Some(problem) = s.emission_problem() {
                let el = props.element(name).unwrap_or(props.el);
                return Err(el.err(problem));
            }
        }
        Ok(Some(s))
    }

    /// Like [`Loader::spectrum`] with a constant default (interpreted in the same role).
    pub(crate) fn spectrum_or(
        &self,
        props: &mut Props<'a>,
        name: &'static str,
        role: Role,
        default: f64,
    ) -> Result<Spectrum> {
        match self.spectrum(props, name, role)? {
            Some(s) => Ok(s),
            None => constant(props.el, default, role),
        }
    }

    fn spectrum_element(&self, el: &'a Element, role: Role) -> Result<Spectrum> {
        if let Some(ty) = el.attr("type") {
            let ctor = SPECTRA.lookup(el)?;
            let allowed: &[&str] = if ty == "lines" {
                &["type", "name", "value", "id"]
            } else {
                &["type", "name", "id"]
            };
            el.check_attrs(allowed, &[])?;
            let mut props = self.props(el)?;
            let s = ctor(self, &mut props, role)?;
            props.finish()?;
            return Ok(s);
        }
        el.check_attrs(&["name", "value", "filename"], &[])?;
        let samples = match (el.attr("value"), el.attr("filename")) {
            (Some(v), None) => {
                let toks = values::tokens(v);
                if let [single] = toks.as_slice() {
                    if !single.contains(':') {
                        let c = values::float(single).map_err(|m| el.err(m))?;
                        return constant(el, c, role);
                    }
                }
                inline_samples(el, &toks)?
            }
            (None, Some(f)) => {
                let path = self.resolver.resolve(f, &el.file);
                let bytes = std::fs::read(&path).map_err(|e| {
                    el.err(format!(
                        "cannot read spectrum file '{}': {e}",
                        path.display()
                    ))
                })?;
                let text = super::utf8_text(bytes, &path)?;
                spd_samples(&text, &path)?
            }
            _ => {
                return Err(
                    el.err("<spectrum> needs exactly one of 'value' and 'filename' (or a 'type')")
                )
            }
        };
        let (wavelengths, values): (Vec<f64>, Vec<f64>) = samples.into_iter().unzip();
        at(el, Spectrum::piecewise_linear(wavelengths, values))
    }
}

/// Checks one (nm, value) sample list for positive, strictly increasing wavelengths and converts
/// to metres.
fn checked(
    samples: Vec<(f64, f64)>,
    err: impl Fn(usize, String) -> Error,
) -> Result<Vec<(f64, f64)>> {
    if samples.is_empty() {
        return Err(err(0, "no wavelength:value samples".into()));
    }
    for (i, &(w, _)) in samples.iter().enumerate() {
        if w <= 0.0 {
            return Err(err(i, format!("wavelength {w} nm must be positive")));
        }
        if i > 0 && w <= samples[i - 1].0 {
            return Err(err(
                i,
                format!(
                    "wavelengths must increase strictly ({} nm then {w} nm)",
                    samples[i - 1].0
                ),
            ));
        }
    }
    Ok(samples
        .into_iter()
        .map(|(w, v)| (w / NM_PER_M, v))
        .collect())
}

fn inline_samples(el: &Element, toks: &[&str]) -> Result<Vec<(f64, f64)>> {
    let mut out = Vec::with_capacity(toks.len());
    for t in toks {
        let Some((w, v)) = t.split_once(':') else {
            return Err(el.err(format!(
                "'{t}' is not a wavelength:value pair (wavelengths in nm)"
            )));
        };
        let w = values::float(w).map_err(|m| el.err(format!("in '{t}': {m}")))?;
        let v = values::float(v).map_err(|m| el.err(format!("in '{t}': {m}")))?;
        out.push((w, v));
    }
    checked(out, |_, m| el.err(m))
}

/// A `.spd` file: one "wavelength(nm) value" pair per line, `#` comments.
fn spd_samples(text: &str, path: &std::path::Path) -> Result<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut lines = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let loc = || Location {
            file: path.into(),
            line: i as u32 + 1,
            column: 0,
            element: format!("spectrum file line {}", i + 1),
        };
        let nums = values::floats(line).map_err(|m| Error::parse(loc(), m))?;
        let [w, v] = nums.as_slice() else {
            return Err(Error::parse(
                loc(),
                format!("expected 'wavelength value', found {} numbers", nums.len()),
            ));
        };
        out.push((*w, *v));
        lines.push(i as u32 + 1);
    }
    checked(out, |k, m| {
        let line = lines.get(k).copied().unwrap_or(0);
        Error::parse(
            Location {
                file: path.into(),
                line,
                column: 0,
                element: format!("spectrum file line {line}"),
            },
            m,
        )
    })
}

/// `<spectrum type="blackbody"><float name="temperature" value="…"/></spectrum>` (kelvin).
pub(crate) fn blackbody<'a>(_: &Loader<'a>, props: &mut Props<'a>, _: Role) -> Result<Spectrum> {
    let t = props
        .float("temperature")?
        .ok_or_else(|| props.el.err("blackbody needs a 'temperature' (kelvin)"))?;
    if t <= 0.0 {
        return Err(props
            .element("temperature")
            .unwrap_or(props.el)
            .err(format!("temperature {t} K must be positive")));
    }
    at(props.el, Spectrum::blackbody(t))
}

/// `<spectrum type="uniform"><float name="value" …/></spectrum>`: Mitsuba's explicit uniform
/// spectrum (not D65-weighted, even in an emitter).
pub(crate) fn uniform<'a>(_: &Loader<'a>, props: &mut Props<'a>, _: Role) -> Result<Spectrum> {
    let v = props.float_or("value", 1.0)?;
    at(props.el, Spectrum::uniform(v))
}

/// `<spectrum type="d65"><float name="scale" …/></spectrum>`: the D65 illuminant, normalised like
/// an `<rgb>` emission of (1, 1, 1).
pub(crate) fn d65<'a>(_: &Loader<'a>, props: &mut Props<'a>, _: Role) -> Result<Spectrum> {
    let s = props.float_or("scale", 1.0)?;
    if s < 0.0 {
        return Err(props.el.err(format!("scale {s} is negative")));
    }
    at(props.el, Spectrum::rgb_illuminant([s; 3]))
}

/// babinet extension: Dirac lines, `<spectrum name="intensity" type="lines" value="500nm:1.0,
/// 3.5GHz:2.0"/>`. Each position is a wavelength or a frequency with an explicit unit; each weight
/// is the line's integrated emission (e.g. W/sr for a point light's intensity). Emission only.
pub(crate) fn lines<'a>(_: &Loader<'a>, props: &mut Props<'a>, role: Role) -> Result<Spectrum> {
    let el = props.el;
    if role != Role::Emission {
        return Err(el.err("Dirac-line spectra are only meaningful for emission"));
    }
    let value = el.required("value")?;
    let mut out = Vec::new();
    for t in values::tokens(value) {
        let Some((pos, w)) = t.rsplit_once(':') else {
            return Err(el.err(format!(
                "'{t}' is not a position:weight pair (e.g. 500nm:1.0 or 3.5GHz:2.0)"
            )));
        };
        if !pos.chars().any(char::is_alphabetic) {
            return Err(el.err(format!(
                "line position '{pos}' needs a unit (nm, um, m, GHz…)"
            )));
        }
        let lambda = parse_wavelength(pos).map_err(|m| el.err(format!("in '{t}': {m}")))?;
        let weight = values::float(w).map_err(|m| el.err(format!("in '{t}': {m}")))?;
        if weight < 0.0 {
            return Err(el.err(format!("line weight {weight} is negative")));
        }
        out.push((lambda, weight));
    }
    if out.is_empty() {
        return Err(el.err("no lines given"));
    }
    at(el, Spectrum::lines(out))
}
