//! Wavefront OBJ reader: `v`, `vt`, `vn` and `f` with `v`, `v/vt`, `v//vn`, `v/vt/vn` corners,
//! negative (relative) indices and polygons of any size (fan-triangulated). Grouping, material and
//! smoothing statements (`o g s usemtl mtllib`) and non-triangle primitives (`l p vp`) are ignored;
//! any other statement is an error.
//!
//! Like Mitsuba's loader, a vertex is created per distinct (v, vt, vn) corner. Normals (uvs) are
//! kept only if every face corner names one; otherwise the mesh has none and the scene loader
//! recomputes smooth normals.

use super::{push_fan, read_file};
use crate::error::{Error, Location, Result};
use crate::geometry::TriangleMesh;
use glam::{Vec2, Vec3};
use std::collections::HashMap;
use std::path::Path;

/// Reads an OBJ file.
pub fn load_obj(path: &Path) -> Result<TriangleMesh> {
    let data = read_file(path)?;
    let text = std::str::from_utf8(&data).map_err(|e| {
        Error::parse(
            Location {
                file: path.into(),
                element: "OBJ file".into(),
                ..Default::default()
            },
            format!("not valid UTF-8 text at byte {}", e.valid_up_to()),
        )
    })?;
    parse_obj(text, path)
}

/// Statements that carry no triangle geometry and are skipped.
const IGNORED: [&str; 8] = ["o", "g", "s", "usemtl", "mtllib", "l", "p", "vp"];

type Corner = (u32, Option<u32>, Option<u32>);

/// Parses OBJ text; `file` is used in error locations only.
pub fn parse_obj(text: &str, file: &Path) -> Result<TriangleMesh> {
    let mut v: Vec<Vec3> = Vec::new();
    let mut vt: Vec<Vec2> = Vec::new();
    let mut vn: Vec<Vec3> = Vec::new();
    let mut corners: Vec<Corner> = Vec::new();
    let mut corner_index: HashMap<Corner, u32> = HashMap::new();
    let mut indices = Vec::new();
    let mut polygon = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line_no = i as u32 + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let loc = || Location {
            file: file.into(),
            line: line_no,
            column: 0,
            element: format!("OBJ statement '{keyword}'"),
        };
        let err = |msg: String| Error::parse(loc(), msg);
        let args: Vec<&str> = words.collect();
        let numbers = |min: usize, max: usize| -> Result<Vec<f32>> {
            if args.len() < min || args.len() > max {
                return Err(err(format!(
                    "expected {min}–{max} numbers, found {}",
                    args.len()
                )));
            }
            args.iter()
                .map(|a| {
                    a.parse::<f32>()
                        .map_err(|_| err(format!("'{a}' is not a number")))
                })
                .collect()
        };
        match keyword {
            "v" => {
                let n = numbers(3, 4)?;
                let p = Vec3::new(n[0], n[1], n[2]);
                if !p.is_finite() {
                    return Err(err(format!("non-finite vertex position {p}")));
                }
                v.push(p);
            }
            "vt" => {
                let n = numbers(1, 3)?;
                let t = Vec2::new(n[0], n.get(1).copied().unwrap_or(0.0));
                if !t.is_finite() {
                    return Err(err(format!("non-finite texture coordinate {t}")));
                }
                vt.push(t);
            }
            "vn" => {
                let n = numbers(3, 3)?;
                let d = Vec3::new(n[0], n[1], n[2]);
                if !d.is_finite() {
                    return Err(err(format!("non-finite normal {d}")));
                }
                vn.push(d.normalize_or_zero());
            }
            "f" => {
                if args.len() < 3 {
                    return Err(err(format!(
                        "face with {} corners (need at least 3)",
                        args.len()
                    )));
                }
                polygon.clear();
                for a in &args {
                    let corner = parse_corner(a, v.len(), vt.len(), vn.len()).map_err(&err)?;
                    let next = corners.len() as u32;
                    let idx = *corner_index.entry(corner).or_insert(next);
                    if idx == next {
                        corners.push(corner);
                    }
                    polygon.push(idx);
                }
                push_fan(&mut indices, &polygon);
            }
            k if IGNORED.contains(&k) => {}
            other => return Err(err(format!("unknown statement '{other}'"))),
        }
    }
    let all_uv = !corners.is_empty() && corners.iter().all(|c| c.1.is_some());
    let all_n = !corners.is_empty() && corners.iter().all(|c| c.2.is_some());
    Ok(TriangleMesh {
        positions: corners.iter().map(|c| v[c.0 as usize]).collect(),
        uvs: all_uv.then(|| {
            corners
                .iter()
                .map(|c| vt[c.1.unwrap_or(0) as usize])
                .collect()
        }),
        normals: all_n.then(|| {
            corners
                .iter()
                .map(|c| vn[c.2.unwrap_or(0) as usize])
                .collect()
        }),
        indices,
    })
}

/// One `v[/vt[/vn]]` corner with 1-based or negative (relative to the end) indices.
fn parse_corner(text: &str, nv: usize, nvt: usize, nvn: usize) -> Result<Corner, String> {
    let mut parts = text.split('/');
    let resolve = |s: &str, count: usize, what: &str| -> Result<u32, String> {
        let i: i64 = s
            .parse()
            .map_err(|_| format!("'{s}' in face corner '{text}' is not an integer index"))?;
        let resolved = if i > 0 { i - 1 } else { count as i64 + i };
        if i == 0 || resolved < 0 || resolved >= count as i64 {
            return Err(format!(
                "{what} index {i} in face corner '{text}' is out of range ({count} defined so far)"
            ));
        }
        Ok(resolved as u32)
    };
    let p = resolve(parts.next().unwrap_or(""), nv, "vertex")?;
    let t = match parts.next() {
        None | Some("") => None,
        Some(s) => Some(resolve(s, nvt, "texture coordinate")?),
    };
    let n = match parts.next() {
        None | Some("") => None,
        Some(s) => Some(resolve(s, nvn, "normal")?),
    };
    if parts.next().is_some() {
        return Err(format!(
            "face corner '{text}' has more than three components"
        ));
    }
    Ok((p, t, n))
}
