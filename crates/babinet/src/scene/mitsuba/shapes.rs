//! Shape plugins (`rectangle`, `cube`, `disk`, `sphere`, `ply`, `obj`) and what all shapes share:
//! `to_world`, `flip_normals`, a nested or referenced `<bsdf>` and a nested area `<emitter>`.
//!
//! Orientation under a mirroring `to_world` follows Mitsuba: the analytic shapes (rectangle,
//! disk, sphere) keep their normal (the winding is reversed to match), triangle meshes (cube, PLY,
//! OBJ) keep their winding.

use super::element::Element;
use super::loader::Loader;
use super::properties::Props;
use super::registry::{EMITTERS, SHAPES};
use crate::error::{Error, Result};
use crate::geometry::shapes as tess;
use crate::geometry::{Transform, TriangleMesh};
use crate::scene::meshio;
use crate::scene::Shape;
use glam::DVec3;

impl<'a> Loader<'a> {
    pub(crate) fn shape(&mut self, el: &'a Element) -> Result<()> {
        let ctor = SHAPES.lookup(el)?;
        el.check_attrs(&["type", "id", "name"], &[])?;
        let mut props = self.props(el)?;
        let mut mesh = ctor(self, &mut props)?;
        if props.boolean_or("flip_normals", false)? {
            mesh.flip();
        }
        let bsdf_child = props.child("bsdf")?;
        let emitter_child = props.child("emitter")?;
        let sensor_children = props.children("sensor");
        props.finish()?;
        let index = self.desc.shapes.len();
        let id = match el.attr("id") {
            Some(id) => id.to_string(),
            None => {
                // A generated id must not collide with an XML id used elsewhere.
                let mut id = format!("shape_{index}");
                while self.ids.contains_key(&id) {
                    id.push('_');
                }
                id
            }
        };
        // A mesh file's name in the messages (its own errors name it already).
        let from_file = el
            .children
            .iter()
            .find(|c| c.tag == "string" && c.attr("name") == Some("filename"))
            .and_then(|c| c.attr("value"))
            .map_or(String::new(), |f| format!(" (from '{f}')"));
        mesh.validate(&format!("mesh of shape '{id}'{from_file}"))
            .map_err(|e| match e {
                Error::Invalid { what, message } => el.err(format!("invalid {what}: {message}")),
                other => other,
            })?;
        if mesh.indices.is_empty() {
            return Err(el.err(format!("shape '{id}'{from_file} has no triangles")));
        }
        let bsdf = self.shape_bsdf(bsdf_child)?;
        let emitter = match emitter_child {
            None => None,
            Some(c) => {
                if c.via.is_some() {
                    return Err(c
                        .site()
                        .err("an area emitter must be written inside its shape, not referenced"));
                }
                let e = self.emitter(c.el, Some((index, &mesh)))?;
                self.desc.emitters.push(e);
                Some(self.desc.emitters.len() - 1)
            }
        };
        self.desc.shapes.push(Shape {
            id,
            mesh,
            bsdf,
            emitter,
            source: el.location(),
        });
        for c in sensor_children {
            self.shape_sensor(c, index)?;
        }
        Ok(())
    }

    pub(crate) fn emitter(
        &mut self,
        el: &'a Element,
        shape: Option<(usize, &TriangleMesh)>,
    ) -> Result<crate::emitters::Emitter> {
        let ctor = EMITTERS.lookup(el)?;
        el.check_attrs(&["type", "id", "name"], &[])?;
        let mut props = self.props(el)?;
        let e = ctor(self, &mut props, shape)?;
        props.finish()?;
        Ok(e)
    }
}

fn to_world(p: &mut Props) -> Result<Transform> {
    Ok(p.transform("to_world")?.unwrap_or_default())
}

/// babinet extension `segments` (disk, sphere): tessellation density, see
/// [`tess::DEFAULT_SEGMENTS`].
fn segments(p: &mut Props) -> Result<u32> {
    let n = p.integer_in(
        "segments",
        i64::from(tess::DEFAULT_SEGMENTS),
        i64::from(tess::MIN_SEGMENTS),
        i64::from(tess::MAX_SEGMENTS),
    )?;
    Ok(n as u32)
}

fn analytic(mut mesh: TriangleMesh, t: &Transform) -> TriangleMesh {
    tess::transform_mesh(&mut mesh, t, true);
    mesh
}

pub(crate) fn rectangle<'a>(_: &mut Loader<'a>, p: &mut Props<'a>) -> Result<TriangleMesh> {
    Ok(analytic(tess::rectangle(), &to_world(p)?))
}

pub(crate) fn cube<'a>(_: &mut Loader<'a>, p: &mut Props<'a>) -> Result<TriangleMesh> {
    let mut m = tess::cube();
    tess::transform_mesh(&mut m, &to_world(p)?, false);
    Ok(m)
}

pub(crate) fn disk<'a>(_: &mut Loader<'a>, p: &mut Props<'a>) -> Result<TriangleMesh> {
    let t = to_world(p)?;
    Ok(analytic(tess::disk(segments(p)?), &t))
}

/// Mitsuba's sphere: `to_world` · translate(`center`) · scale(`radius`).
pub(crate) fn sphere<'a>(_: &mut Loader<'a>, p: &mut Props<'a>) -> Result<TriangleMesh> {
    let t = to_world(p)?;
    let center = p.vec3("center")?.unwrap_or(DVec3::ZERO);
    let radius = p.float_or("radius", 1.0)?;
    if radius <= 0.0 {
        return Err(p
            .element("radius")
            .unwrap_or(p.el)
            .err(format!("radius {radius} must be positive")));
    }
    let local = Transform::translate(center).followed_by(&t);
    let scale =
        Transform::scale(DVec3::splat(radius)).ok_or_else(|| p.el.err("degenerate radius"))?;
    Ok(analytic(
        tess::sphere(segments(p)?),
        &scale.followed_by(&local),
    ))
}

/// Loads the mesh file named by `filename`, reporting a missing file at the `<string>` element.
fn mesh_file<'a>(l: &Loader<'a>, p: &mut Props<'a>) -> Result<TriangleMesh> {
    let name = p
        .string("filename")?
        .ok_or_else(|| p.el.err("missing parameter 'filename'"))?;
    let site = p.element("filename").unwrap_or(p.el);
    let path = l.resolver.resolve(&name, &site.file);
    meshio::load_mesh(&path).map_err(|e| match e {
        Error::Io { path, source } => site.err(format!(
            "cannot read mesh file '{}': {source}",
            path.display()
        )),
        Error::Parse { location, message } => Error::parse(
            location,
            format!(
                "{message} (mesh of {} at {}:{})",
                p.el.describe(),
                p.el.file.display(),
                p.el.line
            ),
        ),
        other => other,
    })
}

/// Shared by `ply` and `obj`: `to_world`, then Mitsuba's normal policy — `face_normals` drops
/// vertex normals; otherwise missing ones are recomputed (angle-weighted, in world space).
fn finish_mesh(mut mesh: TriangleMesh, p: &mut Props) -> Result<TriangleMesh> {
    let t = to_world(p)?;
    let face_normals = p.boolean_or("face_normals", false)?;
    tess::transform_mesh(&mut mesh, &t, false);
    if face_normals {
        mesh.normals = None;
    } else if mesh.normals.is_none() {
        mesh.normals = Some(tess::angle_weighted_normals(&mesh));
    }
    Ok(mesh)
}

pub(crate) fn ply<'a>(l: &mut Loader<'a>, p: &mut Props<'a>) -> Result<TriangleMesh> {
    let mesh = mesh_file(l, p)?;
    finish_mesh(mesh, p)
}

/// `flip_tex_coords` (default true, as in Mitsuba's OBJ loader) maps v to 1 − v.
pub(crate) fn obj<'a>(l: &mut Loader<'a>, p: &mut Props<'a>) -> Result<TriangleMesh> {
    let mut mesh = mesh_file(l, p)?;
    if p.boolean_or("flip_tex_coords", true)? {
        if let Some(uv) = &mut mesh.uvs {
            for t in uv.iter_mut() {
                t.y = 1.0 - t.y;
            }
        }
    }
    finish_mesh(mesh, p)
}
