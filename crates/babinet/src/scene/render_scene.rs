//! The render-ready scene: shapes concatenated into one BVH, with the maps from BVH primitives
//! back to shapes, the light-selection distribution and ray offsets scaled to the scene.

use super::border_partners::BorderPartners;
use super::diffracting_edges::DiffractingEdges;
use super::{IntegratorDesc, SceneDescription, Shape};
use crate::accel::{Bvh, Ray};
use crate::emitters::Emitter;
use crate::error::{Error, Result};
use crate::geometry::mesh::SurfacePoint;
use crate::geometry::EdgeAdjacency;
use crate::optics::bsdf::Bsdf;
use crate::optics::fsd::CandidateTriangle;
use crate::sensors::SensorDesc;
use glam::{DVec3, Vec3};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

/// Relative size of the ray-origin offset: many f32 ulps of the hit coordinates, so the BVH's f32
/// arithmetic cannot re-hit the surface, yet orders of magnitude below optical wavelengths at the
/// FSD paper's centimetre Cornell-box scale (2·10⁴ λ).
const RAY_OFFSET_ULPS: f64 = 64.0 * f32::EPSILON as f64;
/// Floor of the offset relative to the scene's extent (for hits near the origin).
const RAY_OFFSET_EXTENT_FRACTION: f64 = 1e-7;

/// A shape's welded edge table and whether it is open (has boundary edges).
#[derive(Debug)]
struct ShapeTopology {
    adjacency: EdgeAdjacency,
    /// Per triangle: its connected component has a boundary edge (a sheet: two-sided for FSD).
    two_sided: Vec<bool>,
    /// Per triangle ([`EdgeAdjacency::component_sides`]): 0 open, +1 closed with outward
    /// geometric normals, −1 closed and wound inside out.
    sides: Vec<i8>,
}

/// A ray–surface hit with f64 surface data.
#[derive(Debug, Clone, Copy)]
pub struct SurfaceInteraction {
    pub shape: usize,
    pub triangle: usize,
    pub t: f64,
    pub point: SurfacePoint,
}

#[derive(Debug)]
pub struct Scene {
    pub shapes: Vec<Shape>,
    pub bsdfs: Vec<Bsdf>,
    pub emitters: Vec<Emitter>,
    pub sensors: Vec<SensorDesc>,
    pub integrator: IntegratorDesc,
    bvh: Bvh,
    /// `prim_start[s]` = first BVH primitive of shape s (prefix sums of triangle counts).
    prim_start: Vec<u32>,
    /// Axis-aligned bounds of all geometry.
    pub bounds_min: DVec3,
    pub bounds_max: DVec3,
    rays_traced: AtomicU64,
    /// Welded edge adjacency per shape, built on first use (free-space diffraction needs it;
    /// plain path tracing does not pay for it).
    adjacency: Vec<OnceLock<ShapeTopology>>,
    /// Index of the edges that can ever diffract (borders, non-manifold edges, creases) over
    /// all shapes, built on first use from the adjacency: the FSD early exit's one query.
    diffracting_edges: OnceLock<DiffractingEdges>,
    /// Border edges shared by two meshes (seams), built on first use.
    border_partners: OnceLock<BorderPartners>,
    /// Unique per scene built in this process (keys per-thread caches of scene data).
    uid: u64,
}

/// Source of [`Scene`] ids.
static NEXT_SCENE_UID: AtomicU64 = AtomicU64::new(1);

impl Scene {
    pub fn new(desc: SceneDescription) -> Result<Scene> {
        // Emitters that could only render black (whatever built them: XML, the Rust or Python
        // builder): negative or overflowing emission, an area light without area.
        for (i, e) in desc.emitters.iter().enumerate() {
            if let Some(problem) = e.spectrum().emission_problem() {
                return Err(Error::invalid(format!("emitter {i}"), problem));
            }
            if let crate::emitters::Emitter::Area(a) = e {
                if !(a.total_area.is_finite() && a.total_area > 0.0) {
                    return Err(Error::invalid(
                        format!("emitter {i}"),
                        "the shape has zero area: an area emitter needs a surface",
                    ));
                }
            }
        }
        let mut tris: Vec<[Vec3; 3]> = Vec::new();
        let mut prim_start = Vec::with_capacity(desc.shapes.len() + 1);
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for shape in &desc.shapes {
            shape
                .mesh
                .validate(&format!("shape '{}' ({})", shape.id, shape.source))?;
            if shape.bsdf >= desc.bsdfs.len() {
                return Err(Error::invalid(
                    "scene",
                    format!("shape '{}' refers to a missing BSDF", shape.id),
                ));
            }
            if let Some(e) = shape.emitter {
                if e >= desc.emitters.len() {
                    return Err(Error::invalid(
                        "scene",
                        format!("shape '{}' refers to a missing emitter", shape.id),
                    ));
                }
            }
            prim_start.push(tris.len() as u32);
            let m = &shape.mesh;
            for t in &m.indices {
                tris.push([
                    m.positions[t[0] as usize],
                    m.positions[t[1] as usize],
                    m.positions[t[2] as usize],
                ]);
            }
            for p in &m.positions {
                lo = lo.min(p.as_dvec3());
                hi = hi.max(p.as_dvec3());
            }
        }
        if tris.len() > u32::MAX as usize {
            return Err(Error::invalid("scene", "more than 2³² triangles"));
        }
        prim_start.push(tris.len() as u32);
        if tris.is_empty() {
            lo = DVec3::ZERO;
            hi = DVec3::ZERO;
        }
        let bvh = Bvh::build(&tris);
        let adjacency = desc.shapes.iter().map(|_| OnceLock::new()).collect();
        Ok(Scene {
            adjacency,
            diffracting_edges: OnceLock::new(),
            border_partners: OnceLock::new(),
            shapes: desc.shapes,
            bsdfs: desc.bsdfs.into_iter().map(|b| b.bsdf).collect(),
            emitters: desc.emitters,
            sensors: desc.sensors,
            integrator: desc.integrator,
            bvh,
            prim_start,
            bounds_min: lo,
            bounds_max: hi,
            rays_traced: AtomicU64::new(0),
            uid: NEXT_SCENE_UID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        })
    }

    /// This scene's process-unique id.
    pub(super) fn uid(&self) -> u64 {
        self.uid
    }

    pub fn triangle_count(&self) -> usize {
        *self.prim_start.last().unwrap_or(&0) as usize
    }

    /// Length of the bounding-box diagonal.
    pub fn extent(&self) -> f64 {
        (self.bounds_max - self.bounds_min).length()
    }

    /// Maps a BVH primitive id to (shape, local triangle).
    fn locate(&self, prim: u32) -> (usize, usize) {
        let s = self.prim_start.partition_point(|&start| start <= prim) - 1;
        (s, (prim - self.prim_start[s]) as usize)
    }

    /// Closest hit along `origin + t·dir` (unit `dir`) for t in (0, t_max).
    pub fn intersect(&self, origin: DVec3, dir: DVec3, t_max: f64) -> Option<SurfaceInteraction> {
        let ray = Ray {
            origin: origin.as_vec3(),
            dir: dir.as_vec3(),
        };
        let hit = self
            .bvh
            .intersect(&ray, t_max.min(f32::MAX as f64) as f32)?;
        let (shape, triangle) = self.locate(hit.prim);
        let point = self.shapes[shape]
            .mesh
            .surface_point(triangle, hit.u as f64, hit.v as f64);
        Some(SurfaceInteraction {
            shape,
            triangle,
            t: hit.t as f64,
            point,
        })
    }

    /// True if anything blocks `origin + t·dir` for t in (0, t_max).
    pub fn occluded(&self, origin: DVec3, dir: DVec3, t_max: f64) -> bool {
        let ray = Ray {
            origin: origin.as_vec3(),
            dir: dir.as_vec3(),
        };
        self.bvh.occluded(&ray, t_max.min(f32::MAX as f64) as f32)
    }

    /// Offset distance for spawning rays at `p`.
    pub fn ray_offset(&self, p: DVec3) -> f64 {
        (p.abs().max_element() * RAY_OFFSET_ULPS).max(self.extent() * RAY_OFFSET_EXTENT_FRACTION)
    }

    /// A point just off the surface at `p` (geometric normal `ng`) on the side `dir` leaves to.
    pub fn spawn_origin(&self, p: DVec3, ng: DVec3, dir: DVec3) -> DVec3 {
        let eps = self.ray_offset(p);
        if ng.dot(dir) >= 0.0 {
            p + ng * eps
        } else {
            p - ng * eps
        }
    }

    /// Edge adjacency of shape `shape` (vertices welded where positions coincide exactly), built
    /// once, on first request, thread-safely.
    pub fn adjacency(&self, shape: usize) -> &EdgeAdjacency {
        &self.topology(shape).adjacency
    }

    /// True if shape `shape` has boundary edges (an open sheet rather than a closed surface).
    pub fn is_open(&self, shape: usize) -> bool {
        self.topology(shape).two_sided.iter().any(|&o| o)
    }

    /// Per triangle of `shape`: is it two-sided for free-space diffraction, i.e. does its
    /// connected component have a boundary edge ([`EdgeAdjacency::open_components`])? A mesh
    /// may hold a closed solid (back faces culled) beside an open sheet.
    pub fn two_sided_triangles(&self, shape: usize) -> &[bool] {
        &self.topology(shape).two_sided
    }

    /// [`Scene::two_sided_triangles`] of one triangle.
    pub fn is_two_sided(&self, shape: usize, triangle: u32) -> bool {
        self.topology(shape).two_sided[triangle as usize]
    }

    /// Which way triangle `triangle` of `shape` faces its solid's outside: +1 along its geometric
    /// normal, −1 against it (a closed component wound inside out), 0 for an open sheet, which
    /// has no outside ([`EdgeAdjacency::component_sides`]).
    pub fn outside_sign(&self, shape: usize, triangle: u32) -> i8 {
        self.topology(shape).sides[triangle as usize]
    }

    /// Triangle `triangle` of `shape` as FSD sees it: two-sided for open sheets, else wound so
    /// that its normal points out of its solid (corners 1 and 2 swapped for an inside-out
    /// component), which is what FSD's back-face culling assumes. No region cuts.
    pub fn fsd_triangle(&self, shape: usize, triangle: u32) -> CandidateTriangle {
        let [a, b, c] = self.shapes[shape].mesh.vertices(triangle as usize);
        match self.outside_sign(shape, triangle) {
            0 => CandidateTriangle::new([a, b, c], true),
            1 => CandidateTriangle::new([a, b, c], false),
            _ => CandidateTriangle::new([a, c, b], false),
        }
    }

    fn topology(&self, shape: usize) -> &ShapeTopology {
        self.adjacency[shape].get_or_init(|| {
            let mesh = &self.shapes[shape].mesh;
            let adjacency = EdgeAdjacency::new(mesh);
            let sides = adjacency.component_sides(mesh);
            ShapeTopology {
                two_sided: sides.iter().map(|&s| s == 0).collect(),
                adjacency,
                sides,
            }
        })
    }

    /// The diffracting-edge index over all shapes (see [`DiffractingEdges`]), built once, on
    /// first request, thread-safely, after every shape's adjacency. Serial on purpose: a rayon
    /// build inside `get_or_init` could steal a render task that re-enters this `OnceLock`.
    pub fn diffracting_edges(&self) -> &DiffractingEdges {
        self.diffracting_edges.get_or_init(|| {
            let shapes: Vec<_> = (0..self.shapes.len())
                .map(|s| {
                    let t = self.topology(s);
                    (&self.shapes[s].mesh, &t.adjacency, t.two_sided.as_slice())
                })
                .collect();
            DiffractingEdges::build_with_seams(&shapes, self.border_partners())
        })
    }

    /// Builds everything free-space diffraction builds on first use — every shape's adjacency,
    /// the seam partners, the diffracting-edge index and the process's lobe tables — so that a
    /// render can time its samples alone (the tables take ~60 ms; the index of a city, seconds)
    /// and its threads do not wait on one another for them.
    pub fn prepare_fsd(&self) {
        self.diffracting_edges();
        crate::optics::fsd::tables::tables();
    }

    pub(super) fn border_partners_cell(&self) -> &OnceLock<BorderPartners> {
        &self.border_partners
    }

    /// The BVH over all shapes' triangles (primitive ids: see [`Scene::locate_primitive`]).
    pub(super) fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// First BVH primitive id of shape `shape`.
    pub(super) fn first_primitive(&self, shape: usize) -> u32 {
        self.prim_start[shape]
    }

    /// Maps a BVH primitive id to (shape, triangle of that shape).
    pub fn locate_primitive(&self, prim: u32) -> (usize, usize) {
        self.locate(prim)
    }

    /// Adds to the traced-ray counter (for statistics).
    pub fn count_rays(&self, n: u64) {
        self.rays_traced.fetch_add(n, Ordering::Relaxed);
    }

    pub fn rays_traced(&self) -> u64 {
        self.rays_traced.load(Ordering::Relaxed)
    }
}
