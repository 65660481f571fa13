//! Sensor plugins: `perspective` with its nested `hdrfilm` and `independent` sampler, Mitsuba 3
//! defaults (`src/sensors/perspective.cpp`, `include/mitsuba/render/sensor.h: parse_fov`,
//! `src/films/hdrfilm.cpp`, `src/samplers/independent.cpp`), plus babinet's `measure` and
//! monochrome `wavelength` extensions; `irradiancemeter` (Mitsuba's, nested in a `<shape>`, or
//! babinet's top-level form naming the shape by id) with a W×H film mapped over a planar
//! rectangular shape, and babinet's `irradianceplane` (a virtual plane).

use super::element::Element;
use super::loader::Loader;
use super::properties::Child;
use super::properties::Props;
use super::registry::{FILMS, FILTERS, SAMPLERS, SENSORS};
use crate::error::Result;
use crate::sensors::{
    FilmDesc, FovAxis, Measure, PlaneSensor, ReconstructionFilter, SamplerDesc, SensorDesc,
    SensorKind,
};
use crate::spectrum::units::parse_wavelength;
use crate::spectrum::SensorResponse;

/// Mitsuba's hdrfilm default resolution.
const DEFAULT_WIDTH: u32 = 768;
const DEFAULT_HEIGHT: u32 = 576;
/// Default film of the irradiance sensors (Mitsuba's irradiancemeter is 1×1).
const DEFAULT_IRRADIANCE_SIZE: u32 = 1;
/// Mitsuba's independent-sampler defaults.
const DEFAULT_SAMPLE_COUNT: u32 = 4;
const DEFAULT_SEED: u64 = 0;
/// Mitsuba's perspective clip planes.
const DEFAULT_NEAR_CLIP: f64 = 1e-2;
const DEFAULT_FAR_CLIP: f64 = 1e4;
/// Without `fov` Mitsuba assumes a 50 mm lens on a 36 × 24 mm ("35 mm") film, fov along the
/// diagonal.
const DEFAULT_FOCAL_LENGTH: &str = "50mm";
const FILM_WIDTH_MM: f64 = 36.0;
const FILM_HEIGHT_MM: f64 = 24.0;
/// Largest film side accepted (guards against absurd allocations downstream).
const MAX_RESOLUTION: i64 = 1 << 16;

impl<'a> Loader<'a> {
    /// A top-level `<sensor>`, appended to the scene's sensors.
    pub(crate) fn sensor(&mut self, el: &'a Element) -> Result<()> {
        let ctor = SENSORS.lookup(el)?;
        el.check_attrs(&["type", "id", "name"], &[])?;
        let mut props = self.props(el)?;
        let s = ctor(self, &mut props)?;
        if matches!(s.kind, SensorKind::ShapeIrradiance { .. }) {
            let Some(name) = props.string("shape")? else {
                return Err(el.err(
                    "a top-level irradiancemeter names the shape it measures on with \
                     <string name=\"shape\" value=\"<shape id>\"/> (or nest it inside the <shape>)",
                ));
            };
            let site = props.element("shape").unwrap_or(el);
            self.sensor_shapes
                .push((self.desc.sensors.len(), name, site));
        }
        props.finish()?;
        self.desc.sensors.push(s);
        Ok(())
    }

    /// A `<sensor>` nested in shape `shape` (already loaded): Mitsuba's irradiancemeter.
    pub(crate) fn shape_sensor(&mut self, child: Child<'a>, shape: usize) -> Result<()> {
        if child.via.is_some() {
            return Err(child
                .site()
                .err("a sensor must be written inside its shape, not referenced"));
        }
        let el = child.el;
        let ctor = SENSORS.lookup(el)?;
        let ty = el.plugin_type()?;
        if ty != "irradiancemeter" {
            return Err(el.err(format!(
                "only an irradiancemeter can be nested inside a <shape> (write a '{ty}' sensor at scene level)"
            )));
        }
        el.check_attrs(&["type", "id", "name"], &[])?;
        let mut props = self.props(el)?;
        let mut s = ctor(self, &mut props)?;
        if let Some(site) = props.element("shape") {
            return Err(site
                .err("a nested irradiancemeter measures on its enclosing shape; remove 'shape'"));
        }
        props.finish()?;
        s.kind = SensorKind::ShapeIrradiance { shape };
        self.check_on_shape(&s, shape, el)?;
        self.desc.sensors.push(s);
        Ok(())
    }

    /// Resolves the shape ids of top-level irradiancemeters (after every shape is loaded).
    pub(crate) fn resolve_sensor_shapes(&mut self) -> Result<()> {
        for (i, name, site) in std::mem::take(&mut self.sensor_shapes) {
            match self.ids.get(name.as_str()) {
                Some(e) if e.tag != "shape" => {
                    return Err(site.err(format!(
                        "'{name}' is the id of a <{}>, not of a <shape>",
                        e.tag
                    )))
                }
                _ => {}
            }
            let Some(shape) = self.desc.shapes.iter().position(|s| s.id == name) else {
                return Err(site.err(format!(
                    "no shape has id '{name}' (the irradiancemeter's 'shape')"
                )));
            };
            self.desc.sensors[i].kind = SensorKind::ShapeIrradiance { shape };
            let s = self.desc.sensors[i].clone();
            self.check_on_shape(&s, shape, site)?;
        }
        Ok(())
    }

    /// Checks at load time that shape `shape` is a planar rectangle (reported at `site`).
    fn check_on_shape(&self, s: &SensorDesc, shape: usize, site: &Element) -> Result<()> {
        let sh = &self.desc.shapes[shape];
        PlaneSensor::on_shape(shape, &sh.mesh, s.film.width, s.film.height)
            .map(|_| ())
            .map_err(|m| {
                site.err(format!(
                    "an irradiancemeter needs a planar rectangular shape, but shape '{}' ({}:{} {}) does not qualify: {m}",
                    sh.id,
                    sh.source.file.display(),
                    sh.source.line,
                    sh.source.element
                ))
            })
    }

    fn film(&mut self, props: &mut Props<'a>, default: (u32, u32)) -> Result<FilmDesc> {
        let Some(child) = props.child("film")? else {
            return Ok(FilmDesc {
                width: default.0,
                height: default.1,
                response: SensorResponse::Rgb,
                filter: ReconstructionFilter::Box,
                source: props.el.location(),
            });
        };
        let el = inline(child.el, child.via)?;
        let ctor = FILMS.lookup(el)?;
        el.check_attrs(&["type", "id", "name"], &[])?;
        let mut p = self.props(el)?;
        let f = ctor(self, &mut p)?;
        p.finish()?;
        Ok(f)
    }

    fn sampler(&mut self, props: &mut Props<'a>) -> Result<SamplerDesc> {
        let Some(child) = props.child("sampler")? else {
            return Ok(SamplerDesc {
                sample_count: DEFAULT_SAMPLE_COUNT,
                seed: DEFAULT_SEED,
            });
        };
        let el = inline(child.el, child.via)?;
        let ctor = SAMPLERS.lookup(el)?;
        el.check_attrs(&["type", "id", "name"], &[])?;
        let mut p = self.props(el)?;
        let s = ctor(&mut p)?;
        p.finish()?;
        Ok(s)
    }
}

fn inline<'a>(el: &'a Element, via: Option<&'a Element>) -> Result<&'a Element> {
    match via {
        Some(r) => Err(r.err(format!(
            "a <{}> must be written inside its sensor, not referenced",
            el.tag
        ))),
        None => Ok(el),
    }
}

/// Field of view and axis as Mitsuba's `parse_fov` reads them: `fov` (degrees) with `fov_axis`,
/// or `focal_length` ("<f>mm", default 50mm) converted to a diagonal fov on 36 × 24 mm film.
fn field_of_view(p: &mut Props) -> Result<(f64, FovAxis)> {
    if p.has("fov") && p.has("focal_length") {
        return Err(p.el.err("give either 'fov' or 'focal_length', not both"));
    }
    if let Some(fov) = p.float("fov")? {
        let site = p.element("fov").unwrap_or(p.el);
        if !(fov > 0.0 && fov < 180.0) {
            return Err(site.err(format!("fov {fov}° must be in (0°, 180°)")));
        }
        let axis = match p
            .string("fov_axis")?
            .map(|s| s.to_ascii_lowercase())
            .as_deref()
        {
            None | Some("x") => FovAxis::X,
            Some("y") => FovAxis::Y,
            Some("diagonal") => FovAxis::Diagonal,
            Some("smaller") => FovAxis::Smaller,
            Some("larger") => FovAxis::Larger,
            Some(other) => {
                return Err(p.element("fov_axis").unwrap_or(p.el).err(format!(
                    "fov_axis '{other}' is not one of x, y, diagonal, smaller, larger"
                )))
            }
        };
        return Ok((fov, axis));
    }
    let text = p
        .string("focal_length")?
        .unwrap_or_else(|| DEFAULT_FOCAL_LENGTH.to_string());
    let site = p.element("focal_length").unwrap_or(p.el);
    let number = text.trim().strip_suffix("mm").unwrap_or(text.trim());
    let f: f64 = number
        .trim()
        .parse()
        .map_err(|_| site.err(format!("focal_length '{text}' is not of the form '<x>mm'")))?;
    if !(f > 0.0 && f.is_finite()) {
        return Err(site.err(format!("focal_length '{text}' must be positive")));
    }
    let diagonal = FILM_WIDTH_MM.hypot(FILM_HEIGHT_MM);
    Ok((
        2.0 * (diagonal / (2.0 * f)).atan().to_degrees(),
        FovAxis::Diagonal,
    ))
}

pub(crate) fn perspective<'a>(l: &mut Loader<'a>, p: &mut Props<'a>) -> Result<SensorDesc> {
    let to_world = p.transform("to_world")?.unwrap_or_default();
    let (fov_deg, fov_axis) = field_of_view(p)?;
    let near_clip = p.float_or("near_clip", DEFAULT_NEAR_CLIP)?;
    let far_clip = p.float_or("far_clip", DEFAULT_FAR_CLIP)?;
    if !(near_clip > 0.0 && far_clip > near_clip) {
        return Err(p.el.err(format!(
            "need 0 < near_clip < far_clip (got {near_clip}, {far_clip})"
        )));
    }
    let measure = match p.string("measure")?.as_deref() {
        None | Some("radiance") => Measure::Radiance,
        Some("irradiance") => Measure::Irradiance,
        Some(other) => {
            return Err(p.element("measure").unwrap_or(p.el).err(format!(
                "measure '{other}' is not 'radiance' or 'irradiance'"
            )))
        }
    };
    let film = l.film(p, (DEFAULT_WIDTH, DEFAULT_HEIGHT))?;
    let sampler = l.sampler(p)?;
    Ok(SensorDesc {
        id: p.el.attr("id").map(str::to_string),
        kind: SensorKind::Perspective {
            to_world,
            fov_deg,
            fov_axis,
            near_clip,
            far_clip,
        },
        film,
        sampler,
        measure,
    })
}

/// Mitsuba's `irradiancemeter`: film and sampler only; the shape is the enclosing `<shape>` or
/// (top level, babinet) the `shape` string, both resolved by the caller.
pub(crate) fn irradiancemeter<'a>(l: &mut Loader<'a>, p: &mut Props<'a>) -> Result<SensorDesc> {
    let size = (DEFAULT_IRRADIANCE_SIZE, DEFAULT_IRRADIANCE_SIZE);
    let film = l.film(p, size)?;
    let sampler = l.sampler(p)?;
    Ok(SensorDesc {
        id: p.el.attr("id").map(str::to_string),
        kind: SensorKind::ShapeIrradiance { shape: usize::MAX },
        film,
        sampler,
        measure: Measure::Irradiance,
    })
}

/// babinet's `irradianceplane`: the local square [−1, 1]² at z = 0 under `to_world`, measuring
/// on its +z side, not part of the geometry.
pub(crate) fn irradianceplane<'a>(l: &mut Loader<'a>, p: &mut Props<'a>) -> Result<SensorDesc> {
    let to_world = p.transform("to_world")?.unwrap_or_default();
    let size = (DEFAULT_IRRADIANCE_SIZE, DEFAULT_IRRADIANCE_SIZE);
    let film = l.film(p, size)?;
    let sampler = l.sampler(p)?;
    let (w, h) = (film.width, film.height);
    PlaneSensor::virtual_plane(&to_world, w, h).map_err(|m| p.el.err(m))?;
    Ok(SensorDesc {
        id: p.el.attr("id").map(str::to_string),
        kind: SensorKind::VirtualPlane { to_world },
        film,
        sampler,
        measure: Measure::Irradiance,
    })
}

/// Output-format parameters of Mitsuba's hdrfilm that babinet accepts and leaves to its writers.
const FORMAT_PARAMS: [(&str, &[&str]); 3] = [
    (
        "pixel_format",
        &["luminance", "luminance_alpha", "rgb", "rgba", "xyz", "xyza"],
    ),
    ("component_format", &["float16", "float32", "uint32"]),
    ("file_format", &["openexr", "exr", "rgbe", "pfm"]),
];

/// `width`, `height`; babinet extension `wavelength` (e.g. "500nm", "3.5GHz") for a monochrome
/// film recording that single wavelength.
pub(crate) fn hdrfilm<'a>(_: &mut Loader<'a>, p: &mut Props<'a>) -> Result<FilmDesc> {
    let width = p.integer_in("width", i64::from(DEFAULT_WIDTH), 1, MAX_RESOLUTION)? as u32;
    let height = p.integer_in("height", i64::from(DEFAULT_HEIGHT), 1, MAX_RESOLUTION)? as u32;
    let response = match p.string("wavelength")? {
        None => SensorResponse::Rgb,
        Some(w) => {
            let site = p.element("wavelength").unwrap_or(p.el);
            SensorResponse::Monochrome {
                wavelength: parse_wavelength(&w).map_err(|m| site.err(m))?,
            }
        }
    };
    for (name, allowed) in FORMAT_PARAMS {
        if let Some(v) = p.string(name)? {
            if !allowed.contains(&v.as_str()) {
                let site = p.element(name).unwrap_or(p.el);
                return Err(site.err(format!("{name} '{v}' is not one of {}", allowed.join(", "))));
            }
        }
    }
    let mut filter = ReconstructionFilter::Box;
    for c in p.children("rfilter") {
        let el = inline(c.el, c.via)?;
        let ctor = FILTERS.lookup(el)?;
        el.check_attrs(&["type", "id", "name"], &[])?;
        let mut fp = Props::new(el, &Default::default())?;
        filter = ctor(&mut fp)?;
        fp.finish()?;
    }
    Ok(FilmDesc {
        width,
        height,
        response,
        filter,
        source: p.el.location(),
    })
}

/// A positive, finite filter parameter (pixels) with Mitsuba's default.
fn filter_width(p: &mut Props<'_>, name: &'static str, default: f64) -> Result<f64> {
    let v = p.float(name)?.unwrap_or(default);
    let (lo, hi) = crate::sensors::filter::FILTER_WIDTH_RANGE;
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(p.element(name).unwrap_or(p.el).err(format!(
            "{name} {} must be in [{lo}, {hi}] pixels",
            shown(v)
        )))
    }
}

/// A number as written in messages: plain, or in exponent form far from 1 (1e-200 would print
/// 200 digits).
fn shown(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-3..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `<rfilter type="box">` (no parameters, one pixel, as Mitsuba's).
pub(crate) fn box_filter<'a>(_: &mut Props<'a>) -> Result<ReconstructionFilter> {
    Ok(ReconstructionFilter::Box)
}

/// `<rfilter type="tent">`: `radius` (default 1).
pub(crate) fn tent_filter<'a>(p: &mut Props<'a>) -> Result<ReconstructionFilter> {
    let radius = filter_width(p, "radius", crate::sensors::filter::DEFAULT_TENT_RADIUS)?;
    Ok(ReconstructionFilter::Tent { radius })
}

/// `<rfilter type="gaussian">`: `stddev` (default 0.5; radius 4·stddev).
pub(crate) fn gaussian_filter<'a>(p: &mut Props<'a>) -> Result<ReconstructionFilter> {
    let stddev = filter_width(p, "stddev", crate::sensors::filter::DEFAULT_GAUSSIAN_STDDEV)?;
    Ok(ReconstructionFilter::Gaussian { stddev })
}

/// `sample_count` (per pixel), `seed`.
pub(crate) fn independent<'a>(p: &mut Props<'a>) -> Result<SamplerDesc> {
    let sample_count = p.integer_in(
        "sample_count",
        i64::from(DEFAULT_SAMPLE_COUNT),
        1,
        i64::from(u32::MAX),
    )? as u32;
    let seed = p.integer_in("seed", DEFAULT_SEED as i64, 0, i64::MAX)? as u64;
    Ok(SamplerDesc { sample_count, seed })
}
