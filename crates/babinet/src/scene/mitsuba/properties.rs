//! The parameters of one plugin element (`<float name=… value=…>` etc., nested objects and
//! `<ref>`s), typed access to them, and the strict end-of-construction check: every parameter and
//! nested object must have been used by the plugin. Mitsuba 3 likewise rejects unreferenced
//! properties; here the error also lists the parameters the plugin does accept.

use super::element::Element;
use super::transforms::parse_transform;
use super::values;
use crate::error::Result;
use crate::geometry::Transform;
use glam::DVec3;
use std::collections::HashMap;

/// Tags of typed parameters.
const PROPERTY_TAGS: [&str; 9] = [
    "float",
    "integer",
    "boolean",
    "string",
    "point",
    "vector",
    "rgb",
    "spectrum",
    "transform",
];

/// Tags of nested plugin objects (Mitsuba's object classes, supported or not).
pub(crate) const OBJECT_TAGS: [&str; 12] = [
    "shape",
    "bsdf",
    "emitter",
    "sensor",
    "film",
    "sampler",
    "rfilter",
    "integrator",
    "texture",
    "medium",
    "phase",
    "volume",
];

#[derive(Debug, Clone)]
pub(crate) enum Value<'a> {
    Float(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
    Point(DVec3),
    Vector(DVec3),
    Rgb([f64; 3]),
    /// A `<spectrum>`; interpreted by `spectra` once the role (emission, reflectance…) is known.
    Spectrum(&'a Element),
    /// Boxed: two 4×4 matrices would make every value large.
    Transform(Box<Transform>),
}

impl Value<'_> {
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Float(_) => "float",
            Value::Integer(_) => "integer",
            Value::Boolean(_) => "boolean",
            Value::String(_) => "string",
            Value::Point(_) => "point",
            Value::Vector(_) => "vector",
            Value::Rgb(_) => "rgb",
            Value::Spectrum(_) => "spectrum",
            Value::Transform(_) => "transform",
        }
    }
}

struct Prop<'a> {
    name: String,
    value: Value<'a>,
    el: &'a Element,
    used: bool,
}

/// A nested object: written inline or referenced by `<ref id>`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Child<'a> {
    /// The object's definition.
    pub el: &'a Element,
    /// The `<ref>` that pulled it in, if any (for error locations).
    pub via: Option<&'a Element>,
}

impl<'a> Child<'a> {
    /// Where to point errors about this use of the object.
    pub fn site(&self) -> &'a Element {
        self.via.unwrap_or(self.el)
    }
}

pub(crate) struct Props<'a> {
    pub el: &'a Element,
    props: Vec<Prop<'a>>,
    children: Vec<(Child<'a>, bool)>,
    queried: Vec<&'static str>,
}

impl<'a> Props<'a> {
    /// Collects the parameters and nested objects of plugin element `el`; `ids` resolves `<ref>`s.
    pub fn new(el: &'a Element, ids: &HashMap<String, &'a Element>) -> Result<Self> {
        let mut props: Vec<Prop<'a>> = Vec::new();
        let mut children = Vec::new();
        for c in &el.children {
            let tag = c.tag.as_str();
            if tag == "ref" {
                c.check_attrs(&["id", "name"], &["id"])?;
                let id = c.required("id")?;
                let target = ids.get(id).ok_or_else(|| {
                    c.err(format!("unresolved reference: no object has id '{id}'"))
                })?;
                children.push((
                    Child {
                        el: target,
                        via: Some(c),
                    },
                    false,
                ));
            } else if OBJECT_TAGS.contains(&tag)
                || (tag == "spectrum" && c.attr("type").is_some() && c.attr("name").is_none())
            {
                children.push((Child { el: c, via: None }, false));
            } else if PROPERTY_TAGS.contains(&tag) {
                let name = c.required("name")?.to_string();
                if let Some(prev) = props.iter().find(|p| p.name == name) {
                    return Err(c.err(format!(
                        "parameter '{name}' given twice (first at line {})",
                        prev.el.line
                    )));
                }
                let value = parse_value(c)?;
                props.push(Prop {
                    name,
                    value,
                    el: c,
                    used: false,
                });
            } else {
                return Err(c.err(format!("unexpected <{tag}> inside {}", el.describe())));
            }
        }
        Ok(Props {
            el,
            props,
            children,
            queried: Vec::new(),
        })
    }

    /// The value of `name` and the element that gave it; marks it used.
    pub fn get(&mut self, name: &'static str) -> Option<(Value<'a>, &'a Element)> {
        if !self.queried.contains(&name) {
            self.queried.push(name);
        }
        let p = self.props.iter_mut().find(|p| p.name == name)?;
        p.used = true;
        Some((p.value.clone(), p.el))
    }

    pub fn has(&self, name: &str) -> bool {
        self.props.iter().any(|p| p.name == name)
    }

    fn wrong_type(el: &Element, name: &str, want: &str, got: &Value) -> crate::error::Error {
        el.err(format!(
            "parameter '{name}' must be {want}, but a <{}> was given",
            got.kind()
        ))
    }

    /// A float (an `<integer>` is accepted too, as in Mitsuba).
    pub fn float(&mut self, name: &'static str) -> Result<Option<f64>> {
        match self.get(name) {
            None => Ok(None),
            Some((Value::Float(v), _)) => Ok(Some(v)),
            Some((Value::Integer(v), _)) => Ok(Some(v as f64)),
            Some((v, el)) => Err(Self::wrong_type(el, name, "a <float>", &v)),
        }
    }

    pub fn float_or(&mut self, name: &'static str, default: f64) -> Result<f64> {
        Ok(self.float(name)?.unwrap_or(default))
    }

    pub fn integer(&mut self, name: &'static str) -> Result<Option<i64>> {
        match self.get(name) {
            None => Ok(None),
            Some((Value::Integer(v), _)) => Ok(Some(v)),
            Some((v, el)) => Err(Self::wrong_type(el, name, "an <integer>", &v)),
        }
    }

    /// An integer in `[min, max]`, or `default`.
    pub fn integer_in(
        &mut self,
        name: &'static str,
        default: i64,
        min: i64,
        max: i64,
    ) -> Result<i64> {
        let v = self.integer(name)?.unwrap_or(default);
        if v < min || v > max {
            let el = self.element(name).unwrap_or(self.el);
            return Err(el.err(format!("'{name}' = {v} is outside [{min}, {max}]")));
        }
        Ok(v)
    }

    pub fn boolean_or(&mut self, name: &'static str, default: bool) -> Result<bool> {
        match self.get(name) {
            None => Ok(default),
            Some((Value::Boolean(v), _)) => Ok(v),
            Some((v, el)) => Err(Self::wrong_type(el, name, "a <boolean>", &v)),
        }
    }

    pub fn string(&mut self, name: &'static str) -> Result<Option<String>> {
        match self.get(name) {
            None => Ok(None),
            Some((Value::String(v), _)) => Ok(Some(v)),
            Some((v, el)) => Err(Self::wrong_type(el, name, "a <string>", &v)),
        }
    }

    /// A `<point>` or `<vector>` (Mitsuba stores both as 3-arrays).
    pub fn vec3(&mut self, name: &'static str) -> Result<Option<DVec3>> {
        match self.get(name) {
            None => Ok(None),
            Some((Value::Point(v) | Value::Vector(v), _)) => Ok(Some(v)),
            Some((v, el)) => Err(Self::wrong_type(el, name, "a <point> or <vector>", &v)),
        }
    }

    pub fn transform(&mut self, name: &'static str) -> Result<Option<Transform>> {
        match self.get(name) {
            None => Ok(None),
            Some((Value::Transform(t), _)) => Ok(Some(*t)),
            Some((v, el)) => Err(Self::wrong_type(el, name, "a <transform>", &v)),
        }
    }

    /// The element that gave parameter `name` (without marking it used).
    pub fn element(&self, name: &str) -> Option<&'a Element> {
        self.props.iter().find(|p| p.name == name).map(|p| p.el)
    }

    /// Nested objects with tag `tag` (inline or referenced), in document order; marks them used.
    pub fn children(&mut self, tag: &str) -> Vec<Child<'a>> {
        self.children
            .iter_mut()
            .filter(|(c, _)| c.el.tag == tag)
            .map(|(c, used)| {
                *used = true;
                *c
            })
            .collect()
    }

    /// At most one nested object with tag `tag`.
    pub fn child(&mut self, tag: &str) -> Result<Option<Child<'a>>> {
        let all = self.children(tag);
        match all.as_slice() {
            [] => Ok(None),
            [one] => Ok(Some(*one)),
            [_, second, ..] => Err(second
                .site()
                .err(format!("{} takes at most one <{tag}>", self.el.describe()))),
        }
    }

    /// Errors on the first parameter or nested object the plugin did not use.
    pub fn finish(self) -> Result<()> {
        let accepted = if self.queried.is_empty() {
            "none".to_string()
        } else {
            self.queried.join(", ")
        };
        if let Some(p) = self.props.iter().find(|p| !p.used) {
            return Err(p.el.err(format!(
                "unknown parameter '{}' for {} (babinet rejects unused parameters so that typos cannot \
                 render silently wrong; parameters accepted here: {accepted})",
                p.name,
                self.el.describe()
            )));
        }
        if let Some((c, _)) = self.children.iter().find(|(_, used)| !used) {
            let what = if c.via.is_some() { "refers to" } else { "is" };
            return Err(c.site().err(format!(
                "{what} a <{}>, which {} cannot contain",
                c.el.tag,
                self.el.describe()
            )));
        }
        Ok(())
    }
}

fn parse_value(el: &Element) -> Result<Value<'_>> {
    let tag = el.tag.as_str();
    let value = || el.required("value");
    Ok(match tag {
        "float" => {
            el.check_attrs(&["name", "value"], &["value"])?;
            Value::Float(el.ok(values::float(value()?))?)
        }
        "integer" => {
            el.check_attrs(&["name", "value"], &["value"])?;
            Value::Integer(el.ok(values::integer(value()?))?)
        }
        "boolean" => {
            el.check_attrs(&["name", "value"], &["value"])?;
            Value::Boolean(el.ok(values::boolean(value()?))?)
        }
        "string" => {
            el.check_attrs(&["name", "value"], &["value"])?;
            Value::String(value()?.to_string())
        }
        "point" | "vector" => {
            let v = xyz(el, 0.0)?;
            if tag == "point" {
                Value::Point(v)
            } else {
                Value::Vector(v)
            }
        }
        "rgb" => {
            el.check_attrs(&["name", "value"], &["value"])?;
            let v = el.ok(values::floats(value()?))?;
            match v.as_slice() {
                [g] => Value::Rgb([*g; 3]),
                [r, g, b] => Value::Rgb([*r, *g, *b]),
                _ => {
                    return Err(el.err(format!(
                        "<rgb> needs one or three values, found {}",
                        v.len()
                    )))
                }
            }
        }
        "spectrum" => Value::Spectrum(el),
        "transform" => {
            el.check_attrs(&["name"], &["name"])?;
            Value::Transform(Box::new(parse_transform(el)?))
        }
        _ => return Err(el.err(format!("unknown parameter tag <{tag}>"))),
    })
}

/// A 3-vector from `value="x y z"` (or one value for all three) or `x`/`y`/`z` attributes, missing
/// components taking `default` (Mitsuba's `expand_value_to_xyz` + `parse_vector`).
pub(crate) fn xyz(el: &Element, default: f64) -> Result<DVec3> {
    let allowed: &[&str] = if el.tag == "point" || el.tag == "vector" {
        &["name", "value", "x", "y", "z"]
    } else {
        &["value", "x", "y", "z"]
    };
    let extra: &[&str] = if el.tag == "rotate" {
        &["value", "x", "y", "z", "angle"]
    } else {
        allowed
    };
    el.check_attrs(extra, &[])?;
    if let Some(v) = el.attr("value") {
        if el.attr("x").is_some() || el.attr("y").is_some() || el.attr("z").is_some() {
            return Err(el.err("cannot mix a 'value' attribute with 'x'/'y'/'z'"));
        }
        let f = el.ok(values::floats(v))?;
        return match f.as_slice() {
            [s] => Ok(DVec3::splat(*s)),
            [x, y, z] => Ok(DVec3::new(*x, *y, *z)),
            _ => Err(el.err(format!("'value' needs 1 or 3 numbers, found {}", f.len()))),
        };
    }
    let comp = |k: &str| {
        el.attr(k)
            .map(values::float)
            .transpose()
            .map(|o| o.unwrap_or(default))
    };
    Ok(DVec3::new(
        el.ok(comp("x"))?,
        el.ok(comp("y"))?,
        el.ok(comp("z"))?,
    ))
}
