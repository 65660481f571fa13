//! The plugin registry: for each object tag, a table from Mitsuba `type` name to constructor.
//! Adding a plugin is one constructor function plus one line here.

use super::element::Element;
use super::loader::Loader;
use super::properties::Props;
use super::spectra::Role;
use super::{bsdfs, emitters, integrators, sensors, shapes, spectra};
use crate::emitters::Emitter;
use crate::error::Result;
use crate::geometry::TriangleMesh;
use crate::optics::bsdf::Bsdf;
use crate::scene::IntegratorDesc;
use crate::sensors::{FilmDesc, ReconstructionFilter, SamplerDesc, SensorDesc};

/// A constructor table for one object tag.
pub(crate) struct PluginTable<F: 'static> {
    pub tag: &'static str,
    pub entries: &'static [(&'static str, F)],
}

impl<F: Copy> PluginTable<F> {
    /// The constructor for `el`'s `type`, or an error naming the plugin and the supported ones.
    pub fn lookup(&self, el: &Element) -> Result<F> {
        let ty = el.plugin_type()?;
        self.entries
            .iter()
            .find(|(name, _)| *name == ty)
            .map(|(_, f)| *f)
            .ok_or_else(|| {
                let supported: Vec<&str> = self.entries.iter().map(|(n, _)| *n).collect();
                el.err(format!(
                    "unsupported {} plugin '{ty}' (babinet supports: {})",
                    self.tag,
                    supported.join(", ")
                ))
            })
    }
}

/// Builds a shape's mesh in world space; the caller handles `flip_normals`, the BSDF and the area
/// emitter, which every shape shares.
pub(crate) type ShapeCtor = for<'a> fn(&mut Loader<'a>, &mut Props<'a>) -> Result<TriangleMesh>;
pub(crate) type BsdfCtor = for<'a> fn(&mut Loader<'a>, &mut Props<'a>) -> Result<Bsdf>;
/// `shape` is the index and world-space mesh of the enclosing shape for nested emitters.
pub(crate) type EmitterCtor =
    for<'a> fn(&mut Loader<'a>, &mut Props<'a>, Option<(usize, &TriangleMesh)>) -> Result<Emitter>;
pub(crate) type SensorCtor = for<'a> fn(&mut Loader<'a>, &mut Props<'a>) -> Result<SensorDesc>;
pub(crate) type FilmCtor = for<'a> fn(&mut Loader<'a>, &mut Props<'a>) -> Result<FilmDesc>;
pub(crate) type SamplerCtor = for<'a> fn(&mut Props<'a>) -> Result<SamplerDesc>;
/// Reconstruction filters of camera films (`sensors::box_filter`, …).
pub(crate) type FilterCtor = for<'a> fn(&mut Props<'a>) -> Result<ReconstructionFilter>;
pub(crate) type IntegratorCtor = for<'a> fn(&mut Props<'a>) -> Result<IntegratorDesc>;
pub(crate) type SpectrumCtor =
    for<'a> fn(&Loader<'a>, &mut Props<'a>, Role) -> Result<crate::spectrum::Spectrum>;

pub(crate) const SHAPES: PluginTable<ShapeCtor> = PluginTable {
    tag: "shape",
    entries: &[
        ("rectangle", shapes::rectangle),
        ("cube", shapes::cube),
        ("disk", shapes::disk),
        ("sphere", shapes::sphere),
        ("ply", shapes::ply),
        ("obj", shapes::obj),
    ],
};

pub(crate) const BSDFS: PluginTable<BsdfCtor> = PluginTable {
    tag: "bsdf",
    entries: &[
        ("diffuse", bsdfs::diffuse),
        ("conductor", bsdfs::conductor),
        ("dielectric", bsdfs::dielectric),
        ("twosided", bsdfs::twosided),
    ],
};

pub(crate) const EMITTERS: PluginTable<EmitterCtor> = PluginTable {
    tag: "emitter",
    entries: &[
        ("point", emitters::point),
        ("spot", emitters::spot),
        ("directional", emitters::directional),
        ("area", emitters::area),
        ("directionalarea", emitters::directional_area),
    ],
};

pub(crate) const SENSORS: PluginTable<SensorCtor> = PluginTable {
    tag: "sensor",
    entries: &[
        ("perspective", sensors::perspective),
        ("irradiancemeter", sensors::irradiancemeter),
        ("irradianceplane", sensors::irradianceplane),
    ],
};

pub(crate) const FILMS: PluginTable<FilmCtor> = PluginTable {
    tag: "film",
    entries: &[("hdrfilm", sensors::hdrfilm)],
};

pub(crate) const SAMPLERS: PluginTable<SamplerCtor> = PluginTable {
    tag: "sampler",
    entries: &[("independent", sensors::independent)],
};

pub(crate) const FILTERS: PluginTable<FilterCtor> = PluginTable {
    tag: "rfilter",
    entries: &[
        ("box", sensors::box_filter),
        ("tent", sensors::tent_filter),
        ("gaussian", sensors::gaussian_filter),
    ],
};

pub(crate) const INTEGRATORS: PluginTable<IntegratorCtor> = PluginTable {
    tag: "integrator",
    entries: &[
        ("bdpt", integrators::bdpt),
        ("path", integrators::path),
        ("ptracer", integrators::ptracer),
    ],
};

pub(crate) const SPECTRA: PluginTable<SpectrumCtor> = PluginTable {
    tag: "spectrum",
    entries: &[
        ("blackbody", spectra::blackbody),
        ("uniform", spectra::uniform),
        ("d65", spectra::d65),
        ("lines", spectra::lines),
    ],
};
