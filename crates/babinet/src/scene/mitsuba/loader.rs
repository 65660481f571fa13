//! Instantiation of the preprocessed tree: the id table, top-level dispatch to the plugin
//! registry, and BSDF resolution (inline, by `<ref>`, memoised by id, cycle-checked).

use super::element::Element;
use super::paths::Resolver;
use super::properties::{Child, Props};
use super::registry::{BSDFS, INTEGRATORS};
use crate::error::Result;
use crate::optics::bsdf::Bsdf;
use crate::scene::{NamedBsdf, SceneDescription};
use std::collections::HashMap;

pub(crate) struct Loader<'a> {
    pub resolver: Resolver,
    /// Every element with an `id` (except `<ref>`s), by id.
    pub ids: HashMap<String, &'a Element>,
    bsdf_index: HashMap<String, usize>,
    /// Ids whose BSDF is being built (cycle detection).
    resolving: Vec<String>,
    default_bsdf: Option<usize>,
    integrator_seen: bool,
    /// Top-level irradiancemeters naming their shape by id: (sensor index, id, the `shape` element),
    /// resolved once every shape is loaded (the shape may come later in the file).
    pub sensor_shapes: Vec<(usize, String, &'a Element)>,
    pub desc: SceneDescription,
}

/// Top-level elements babinet does not support, with the reason given in the error.
const UNSUPPORTED_TOP_LEVEL: [(&str, &str); 4] = [
    (
        "texture",
        "textures are not supported; give colours as <rgb> or <spectrum>",
    ),
    ("medium", "participating media are not supported"),
    ("phase", "phase functions are not supported"),
    ("alias", "<alias> is not supported; use the original id"),
];

impl<'a> Loader<'a> {
    pub fn new(resolver: Resolver, root: &'a Element) -> Result<Self> {
        let mut ids = HashMap::new();
        collect_ids(root, &mut ids)?;
        Ok(Loader {
            resolver,
            ids,
            bsdf_index: HashMap::new(),
            resolving: Vec::new(),
            default_bsdf: None,
            integrator_seen: false,
            sensor_shapes: Vec::new(),
            desc: SceneDescription::default(),
        })
    }

    pub fn props(&self, el: &'a Element) -> Result<Props<'a>> {
        Props::new(el, &self.ids)
    }

    /// Instantiates every top-level object of `<scene>` in document order.
    pub fn load(mut self, scene: &'a Element) -> Result<SceneDescription> {
        scene.check_attrs(&["version"], &[])?;
        for el in &scene.children {
            match el.tag.as_str() {
                "shape" => self.shape(el)?,
                "bsdf" => {
                    self.bsdf_index_of(el)?;
                }
                "emitter" => {
                    let e = self.emitter(el, None)?;
                    self.desc.emitters.push(e);
                }
                "sensor" => {
                    self.sensor(el)?;
                }
                "integrator" => {
                    if self.integrator_seen {
                        return Err(el.err("a scene has at most one <integrator>"));
                    }
                    self.integrator_seen = true;
                    let ctor = INTEGRATORS.lookup(el)?;
                    el.check_attrs(&["type", "id", "name"], &[])?;
                    let mut props = self.props(el)?;
                    self.desc.integrator = ctor(&mut props)?;
                    props.finish()?;
                }
                "ref" => return Err(el.err("a <ref> at scene level refers to nothing; use it inside the object that needs it")),
                tag => {
                    if let Some((_, why)) = UNSUPPORTED_TOP_LEVEL.iter().find(|(t, _)| *t == tag) {
                        return Err(el.err(*why));
                    }
                    return Err(el.err(format!(
                        "unexpected <{tag}> in <scene> (expected shape, bsdf, emitter, sensor, integrator, default or include)"
                    )));
                }
            }
        }
        self.resolve_sensor_shapes()?;
        Ok(self.desc)
    }

    /// Index in `desc.bsdfs` of the BSDF defined by `el`, building it on first use.
    pub fn bsdf_index_of(&mut self, el: &'a Element) -> Result<usize> {
        if let Some(id) = el.attr("id") {
            if let Some(&i) = self.bsdf_index.get(id) {
                return Ok(i);
            }
        }
        let bsdf = self.build_bsdf(el)?;
        let id = el.attr("id").map(str::to_string);
        let index = self.desc.bsdfs.len();
        self.desc.bsdfs.push(NamedBsdf {
            id: id.clone(),
            bsdf,
        });
        if let Some(id) = id {
            self.bsdf_index.insert(id, index);
        }
        Ok(index)
    }

    /// The BSDF value of a nested or referenced `<bsdf>` (twosided's children).
    pub fn child_bsdf(&mut self, child: Child<'a>) -> Result<Bsdf> {
        self.expect_tag(child, "bsdf")?;
        if child.via.is_some() {
            let i = self.bsdf_index_of(child.el)?;
            return Ok(self.desc.bsdfs[i].bsdf.clone());
        }
        self.build_bsdf(child.el)
    }

    /// Index of the BSDF a shape uses: its nested/referenced one, else the shared default.
    pub fn shape_bsdf(&mut self, child: Option<Child<'a>>) -> Result<usize> {
        match child {
            Some(c) => {
                self.expect_tag(c, "bsdf")?;
                self.bsdf_index_of(c.el)
            }
            None => Ok(*self.default_bsdf.get_or_insert_with(|| {
                self.desc.bsdfs.push(NamedBsdf {
                    id: None,
                    bsdf: Bsdf::default(),
                });
                self.desc.bsdfs.len() - 1
            })),
        }
    }

    pub fn expect_tag(&self, child: Child<'a>, tag: &str) -> Result<()> {
        if child.el.tag != tag {
            return Err(child.site().err(format!(
                "refers to a <{}> where a <{tag}> is expected",
                child.el.tag
            )));
        }
        Ok(())
    }

    fn build_bsdf(&mut self, el: &'a Element) -> Result<Bsdf> {
        let ctor = BSDFS.lookup(el)?;
        el.check_attrs(&["type", "id", "name"], &[])?;
        let id = el.attr("id").map(str::to_string);
        if let Some(id) = &id {
            if self.resolving.contains(id) {
                return Err(el.err(format!(
                    "BSDF '{id}' refers to itself (through {})",
                    self.resolving.join(" → ")
                )));
            }
            self.resolving.push(id.clone());
        }
        let result = self.props(el).and_then(|mut props| {
            let b = ctor(self, &mut props)?;
            props.finish()?;
            Ok(b)
        });
        if id.is_some() {
            self.resolving.pop();
        }
        result
    }
}

fn collect_ids<'a>(el: &'a Element, ids: &mut HashMap<String, &'a Element>) -> Result<()> {
    if el.tag != "ref" {
        if let Some(id) = el.attr("id") {
            if id.is_empty() {
                return Err(el.err("empty id"));
            }
            if let Some(prev) = ids.insert(id.to_string(), el) {
                // The same element twice: its file was included more than once.
                let same = prev.file == el.file && prev.line == el.line && prev.column == el.column;
                return Err(el.err(if same {
                    format!(
                        "duplicate id '{id}': this element is loaded twice — '{}' is included \
                         more than once",
                        el.file.display()
                    )
                } else {
                    format!(
                        "duplicate id '{id}' (first defined at {}:{})",
                        prev.file.display(),
                        prev.line
                    )
                }));
            }
        }
    }
    el.children.iter().try_for_each(|c| collect_ids(c, ids))
}
