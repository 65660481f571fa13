//! Stanford PLY reader: ASCII, binary little- and big-endian; every scalar type (char…double, and
//! the int8…float64 aliases); optional normals (nx, ny, nz) and texture coordinates (u, v / s, t /
//! texture_u, texture_v / texture_s, texture_t); faces from `vertex_indices` or `vertex_index`
//! lists of any length, fan-triangulated. Other elements and properties are read and ignored.
//!
//! Strictness beyond the format: an ASCII element instance must occupy exactly one line, and data
//! after the last declared element is an error — both catch element counts that disagree with the
//! data instead of silently misreading it.

use super::{push_fan, read_file, MAX_PREALLOCATION};
use crate::error::{Error, Location, Result};
use crate::geometry::TriangleMesh;
use glam::{Vec2, Vec3};
use std::path::Path;

/// Reads a PLY file.
pub fn load_ply(path: &Path) -> Result<TriangleMesh> {
    let data = read_file(path)?;
    parse_ply(&data, path)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn from_name(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Scalar::F32 | Scalar::F64)
    }

    fn range(self) -> (f64, f64) {
        match self {
            Scalar::I8 => (i8::MIN.into(), i8::MAX.into()),
            Scalar::U8 => (0.0, u8::MAX.into()),
            Scalar::I16 => (i16::MIN.into(), i16::MAX.into()),
            Scalar::U16 => (0.0, u16::MAX.into()),
            Scalar::I32 => (i32::MIN.into(), i32::MAX.into()),
            Scalar::U32 => (0.0, u32::MAX.into()),
            Scalar::F32 | Scalar::F64 => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }
}

#[derive(Debug, Clone, Copy)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Debug)]
struct ElementDef {
    name: String,
    /// Header line declaring the element.
    line: u32,
    count: usize,
    props: Vec<Property>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Ascii,
    BinaryLe,
    BinaryBe,
}

struct Header {
    format: Format,
    elements: Vec<ElementDef>,
    /// Byte offset of the first data byte.
    data_start: usize,
    /// Line number (1-based) of the first data line.
    data_line: u32,
}

fn header_err(file: &Path, line: u32, msg: impl Into<String>) -> Error {
    Error::parse(
        Location {
            file: file.into(),
            line,
            column: 0,
            element: format!("PLY header line {line}"),
        },
        msg,
    )
}

fn parse_header(data: &[u8], file: &Path) -> Result<Header> {
    let mut pos = 0;
    let mut line_no = 0u32;
    let mut format = None;
    let mut elements: Vec<ElementDef> = Vec::new();
    loop {
        line_no += 1;
        let Some(len) = data[pos..].iter().position(|&b| b == b'\n') else {
            // The last line without its newline: say what it is (PLY requires the newline).
            let rest = std::str::from_utf8(&data[pos..]).unwrap_or("").trim();
            let msg = if rest == "end_header" {
                "'end_header' must end with a newline (the data starts after it)"
            } else {
                "header ends without 'end_header'"
            };
            return Err(header_err(file, line_no, msg));
        };
        let raw = &data[pos..pos + len];
        pos += len + 1;
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        let text = std::str::from_utf8(raw)
            .map_err(|_| header_err(file, line_no, "header line is not text"))?;
        let words: Vec<&str> = text.split_whitespace().collect();
        if line_no == 1 {
            if text.trim() != "ply" {
                return Err(header_err(
                    file,
                    1,
                    format!(
                        "not a PLY file: first line is '{}', expected 'ply'",
                        truncate(text)
                    ),
                ));
            }
            continue;
        }
        match words.first().copied() {
            None | Some("comment") | Some("obj_info") => {}
            Some("format") => {
                if words.len() != 3 {
                    return Err(header_err(
                        file,
                        line_no,
                        "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'",
                    ));
                }
                format = Some(match words[1] {
                    "ascii" => Format::Ascii,
                    "binary_little_endian" => Format::BinaryLe,
                    "binary_big_endian" => Format::BinaryBe,
                    other => {
                        return Err(header_err(
                            file,
                            line_no,
                            format!("unknown PLY format '{other}'"),
                        ))
                    }
                });
                if words[2] != "1.0" {
                    return Err(header_err(
                        file,
                        line_no,
                        format!("unsupported PLY version '{}' (expected 1.0)", words[2]),
                    ));
                }
            }
            Some("element") => {
                if words.len() != 3 {
                    return Err(header_err(
                        file,
                        line_no,
                        "expected 'element <name> <count>'",
                    ));
                }
                let count = words[2].parse::<usize>().map_err(|_| {
                    header_err(
                        file,
                        line_no,
                        format!("element count '{}' is not a non-negative integer", words[2]),
                    )
                })?;
                if elements.iter().any(|e| e.name == words[1]) {
                    return Err(header_err(
                        file,
                        line_no,
                        format!("element '{}' declared twice", words[1]),
                    ));
                }
                elements.push(ElementDef {
                    name: words[1].to_string(),
                    line: line_no,
                    count,
                    props: Vec::new(),
                });
            }
            Some("property") => {
                let Some(element) = elements.last_mut() else {
                    return Err(header_err(file, line_no, "property before any element"));
                };
                let ty = |name: &str| {
                    Scalar::from_name(name).ok_or_else(|| {
                        header_err(file, line_no, format!("unknown property type '{name}'"))
                    })
                };
                let prop = match words.as_slice() {
                    ["property", "list", count, item, name] => {
                        let count = ty(count)?;
                        if !count.is_integer() {
                            return Err(header_err(file, line_no, "list count type must be an integer type"));
                        }
                        Property { name: name.to_string(), kind: Kind::List { count, item: ty(item)? } }
                    }
                    ["property", t, name] if *t != "list" => Property { name: name.to_string(), kind: Kind::Scalar(ty(t)?) },
                    _ => return Err(header_err(file, line_no, "expected 'property <type> <name>' or 'property list <count type> <type> <name>'")),
                };
                if element.props.iter().any(|p| p.name == prop.name) {
                    return Err(header_err(
                        file,
                        line_no,
                        format!("property '{}' declared twice", prop.name),
                    ));
                }
                element.props.push(prop);
            }
            Some("end_header") => break,
            Some(other) => {
                return Err(header_err(
                    file,
                    line_no,
                    format!("unknown header keyword '{}'", truncate(other)),
                ))
            }
        }
    }
    let format =
        format.ok_or_else(|| header_err(file, line_no, "no 'format' line before 'end_header'"))?;
    Ok(Header {
        format,
        elements,
        data_start: pos,
        data_line: line_no + 1,
    })
}

fn truncate(s: &str) -> String {
    const MAX: usize = 40;
    if s.chars().count() > MAX {
        format!("{}…", s.chars().take(MAX).collect::<String>())
    } else {
        s.to_string()
    }
}

/// Where body values come from: ASCII lines or a binary cursor.
trait Source {
    /// Starts element instance `index` of `element`.
    fn begin(&mut self, element: &str, index: usize) -> Result<()>;
    fn value(&mut self, ty: Scalar) -> Result<f64>;
    /// Ends the instance (ASCII: the line must be used up).
    fn end(&mut self) -> Result<()>;
    /// After the last element: nothing but whitespace (ASCII) or nothing at all (binary) may follow.
    fn finish(&mut self) -> Result<()>;
    /// Location of the current instance, for errors found while interpreting values.
    fn location(&self) -> Location;
}

struct AsciiSource<'a> {
    file: &'a Path,
    lines: std::iter::Enumerate<std::str::Lines<'a>>,
    first_line: u32,
    line: u32,
    tokens: Vec<&'a str>,
    next: usize,
    what: String,
}

impl AsciiSource<'_> {
    fn err(&self, msg: impl Into<String>) -> Error {
        Error::parse(self.location(), msg)
    }
}

impl Source for AsciiSource<'_> {
    fn begin(&mut self, element: &str, index: usize) -> Result<()> {
        self.what = format!("PLY {element} {index}");
        loop {
            match self.lines.next() {
                None => {
                    return Err(Error::parse(
                        Location {
                            file: self.file.into(),
                            line: self.line + 1,
                            column: 0,
                            element: self.what.clone(),
                        },
                        "unexpected end of file: fewer element lines than the header declares",
                    ))
                }
                Some((i, l)) => {
                    self.line = self.first_line + i as u32;
                    if !l.trim().is_empty() {
                        self.tokens = l.split_whitespace().collect();
                        self.next = 0;
                        return Ok(());
                    }
                }
            }
        }
    }

    fn value(&mut self, ty: Scalar) -> Result<f64> {
        let Some(tok) = self.tokens.get(self.next).copied() else {
            return Err(self.err(format!(
                "line ends early: expected more than {} values",
                self.tokens.len()
            )));
        };
        self.next += 1;
        let v = if ty.is_integer() {
            let i: i64 = tok
                .parse()
                .map_err(|_| self.err(format!("'{}' is not an integer", truncate(tok))))?;
            i as f64
        } else {
            tok.parse::<f64>()
                .map_err(|_| self.err(format!("'{}' is not a number", truncate(tok))))?
        };
        let (lo, hi) = ty.range();
        if v < lo || v > hi {
            return Err(self.err(format!("{tok} is out of range for its type {ty:?}")));
        }
        Ok(v)
    }

    fn end(&mut self) -> Result<()> {
        if self.next != self.tokens.len() {
            return Err(self.err(format!(
                "expected {} values on the line, found {}",
                self.next,
                self.tokens.len()
            )));
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<()> {
        for (i, l) in self.lines.by_ref() {
            if !l.trim().is_empty() {
                let line = self.first_line + i as u32;
                return Err(Error::parse(
                    Location { file: self.file.into(), line, column: 0, element: "PLY data".into() },
                    "data after the last declared element (element counts in the header too small?)",
                ));
            }
        }
        Ok(())
    }

    fn location(&self) -> Location {
        Location {
            file: self.file.into(),
            line: self.line,
            column: 0,
            element: self.what.clone(),
        }
    }
}

struct BinarySource<'a> {
    file: &'a Path,
    data: &'a [u8],
    pos: usize,
    big_endian: bool,
    what: String,
}

impl Source for BinarySource<'_> {
    fn begin(&mut self, element: &str, index: usize) -> Result<()> {
        self.what = format!("PLY binary {element} {index} (byte offset {})", self.pos);
        Ok(())
    }

    fn value(&mut self, ty: Scalar) -> Result<f64> {
        let n = ty.size();
        let Some(bytes) = self.data.get(self.pos..self.pos + n) else {
            return Err(Error::parse(
                self.location(),
                format!(
                    "truncated binary data: file ends at byte {}",
                    self.data.len()
                ),
            ));
        };
        self.pos += n;
        let mut b = [0u8; 8];
        b[..n].copy_from_slice(bytes);
        if self.big_endian {
            b[..n].reverse();
        }
        Ok(match ty {
            Scalar::I8 => f64::from(b[0] as i8),
            Scalar::U8 => f64::from(b[0]),
            Scalar::I16 => f64::from(i16::from_le_bytes([b[0], b[1]])),
            Scalar::U16 => f64::from(u16::from_le_bytes([b[0], b[1]])),
            Scalar::I32 => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Scalar::U32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Scalar::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Scalar::F64 => f64::from_le_bytes(b),
        })
    }

    fn end(&mut self) -> Result<()> {
        Ok(())
    }

    fn finish(&mut self) -> Result<()> {
        if self.pos != self.data.len() {
            return Err(Error::parse(
                Location {
                    file: self.file.into(),
                    line: 0,
                    column: 0,
                    element: format!("PLY binary data (byte offset {})", self.pos),
                },
                format!(
                    "{} bytes after the last declared element",
                    self.data.len() - self.pos
                ),
            ));
        }
        Ok(())
    }

    fn location(&self) -> Location {
        Location {
            file: self.file.into(),
            line: 0,
            column: 0,
            element: self.what.clone(),
        }
    }
}

/// Column of each vertex attribute babinet uses, by property index.
struct VertexLayout {
    xyz: [usize; 3],
    normal: Option<[usize; 3]>,
    uv: Option<[usize; 2]>,
}

/// Texture-coordinate property names Mitsuba accepts, in order of preference.
const UV_NAMES: [[&str; 2]; 4] = [
    ["u", "v"],
    ["s", "t"],
    ["texture_u", "texture_v"],
    ["texture_s", "texture_t"],
];

fn vertex_layout(def: &ElementDef, file: &Path) -> Result<VertexLayout> {
    let find = |name: &str| {
        def.props
            .iter()
            .position(|p| p.name == name && matches!(p.kind, Kind::Scalar(_)))
    };
    let Some(xyz) = ["x", "y", "z"]
        .map(find)
        .into_iter()
        .collect::<Option<Vec<_>>>()
    else {
        return Err(header_err(
            file,
            def.line,
            "vertex element lacks scalar x, y and z properties",
        ));
    };
    let normal = ["nx", "ny", "nz"]
        .map(find)
        .into_iter()
        .collect::<Option<Vec<_>>>()
        .map(|v| [v[0], v[1], v[2]]);
    let uv = UV_NAMES
        .iter()
        .find_map(|[u, v]| Some([find(u)?, find(v)?]));
    Ok(VertexLayout {
        xyz: [xyz[0], xyz[1], xyz[2]],
        normal,
        uv,
    })
}

/// Parses PLY bytes; `file` is used in error locations only.
pub fn parse_ply(data: &[u8], file: &Path) -> Result<TriangleMesh> {
    let header = parse_header(data, file)?;
    let Some(vertex_def) = header.elements.iter().find(|e| e.name == "vertex") else {
        return Err(header_err(
            file,
            header.data_line - 1,
            "no 'vertex' element declared",
        ));
    };
    let layout = vertex_layout(vertex_def, file)?;
    let n_vertices = vertex_def.count;
    if n_vertices > u32::MAX as usize {
        return Err(header_err(
            file,
            header.data_line - 1,
            "more vertices than 32-bit indices can address",
        ));
    }
    let body = &data[header.data_start..];
    let mut source: Box<dyn Source + '_> = match header.format {
        Format::Ascii => {
            let text = std::str::from_utf8(body).map_err(|e| {
                Error::parse(
                    Location {
                        file: file.into(),
                        element: "PLY ASCII data".into(),
                        ..Default::default()
                    },
                    format!(
                        "not valid text at byte {}",
                        header.data_start + e.valid_up_to()
                    ),
                )
            })?;
            Box::new(AsciiSource {
                file,
                lines: text.lines().enumerate(),
                first_line: header.data_line,
                line: header.data_line - 1,
                tokens: Vec::new(),
                next: 0,
                what: String::new(),
            })
        }
        Format::BinaryLe | Format::BinaryBe => Box::new(BinarySource {
            file,
            data,
            pos: header.data_start,
            big_endian: header.format == Format::BinaryBe,
            what: String::new(),
        }),
    };

    let mut mesh = TriangleMesh {
        positions: Vec::with_capacity(n_vertices.min(MAX_PREALLOCATION)),
        normals: layout
            .normal
            .map(|_| Vec::with_capacity(n_vertices.min(MAX_PREALLOCATION))),
        uvs: layout
            .uv
            .map(|_| Vec::with_capacity(n_vertices.min(MAX_PREALLOCATION))),
        indices: Vec::new(),
    };
    if header.format != Format::Ascii {
        check_binary_size(&header, data.len() - header.data_start, file)?;
    }
    let mut scalars = Vec::new();
    let mut polygon = Vec::new();
    for def in &header.elements {
        let is_vertex = def.name == "vertex";
        let is_face = def.name == "face";
        let index_prop = def.props.iter().position(|p| {
            (p.name == "vertex_indices" || p.name == "vertex_index")
                && matches!(p.kind, Kind::List { .. })
        });
        if is_face && index_prop.is_none() {
            return Err(header_err(
                file,
                header.data_line - 1,
                "face element lacks a 'vertex_indices' list property",
            ));
        }
        for i in 0..def.count {
            source.begin(&def.name, i)?;
            scalars.clear();
            for (pi, prop) in def.props.iter().enumerate() {
                match prop.kind {
                    Kind::Scalar(ty) => scalars.push(source.value(ty)?),
                    Kind::List { count, item } => {
                        scalars.push(f64::NAN);
                        let n = source.value(count)?;
                        if n < 0.0 {
                            return Err(Error::parse(
                                source.location(),
                                format!("negative list length {n}"),
                            ));
                        }
                        let wanted = is_face && Some(pi) == index_prop;
                        if wanted {
                            polygon.clear();
                        }
                        for _ in 0..n as usize {
                            let v = source.value(item)?;
                            if wanted {
                                if !(v >= 0.0 && v.fract() == 0.0 && (v as usize) < n_vertices) {
                                    return Err(Error::parse(
                                        source.location(),
                                        format!("vertex index {v} out of range (there are {n_vertices} vertices)"),
                                    ));
                                }
                                polygon.push(v as u32);
                            }
                        }
                        if wanted {
                            if polygon.len() < 3 {
                                return Err(Error::parse(
                                    source.location(),
                                    format!(
                                        "face with {} vertices (need at least 3)",
                                        polygon.len()
                                    ),
                                ));
                            }
                            push_fan(&mut mesh.indices, &polygon);
                        }
                    }
                }
            }
            source.end()?;
            if is_vertex {
                let get = |k: usize| scalars[k] as f32;
                let p = Vec3::new(get(layout.xyz[0]), get(layout.xyz[1]), get(layout.xyz[2]));
                if !p.is_finite() {
                    return Err(Error::parse(
                        source.location(),
                        format!("non-finite vertex position {p}"),
                    ));
                }
                mesh.positions.push(p);
                if let (Some(n), Some(ns)) = (layout.normal, &mut mesh.normals) {
                    let v = Vec3::new(get(n[0]), get(n[1]), get(n[2]));
                    if !v.is_finite() {
                        return Err(Error::parse(
                            source.location(),
                            format!("non-finite vertex normal {v}"),
                        ));
                    }
                    ns.push(v);
                }
                if let (Some(t), Some(uvs)) = (layout.uv, &mut mesh.uvs) {
                    let uv = Vec2::new(get(t[0]), get(t[1]));
                    if !uv.is_finite() {
                        return Err(Error::parse(
                            source.location(),
                            format!("non-finite texture coordinate {uv}"),
                        ));
                    }
                    uvs.push(uv);
                }
            }
        }
    }
    source.finish()?;
    if let Some(ns) = &mut mesh.normals {
        for n in ns.iter_mut() {
            *n = n.normalize_or_zero();
        }
    }
    Ok(mesh)
}

/// Rejects binary bodies too short for the declared counts before reading (each instance needs at
/// least its scalars and list counts), which also bounds the work a corrupt header can cause.
fn check_binary_size(header: &Header, available: usize, file: &Path) -> Result<()> {
    let mut needed: u128 = 0;
    for def in &header.elements {
        let min: usize = def
            .props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(t) => t.size(),
                Kind::List { count, .. } => count.size(),
            })
            .sum();
        if min == 0 && def.count > 0 {
            return Err(header_err(
                file,
                header.data_line - 1,
                format!(
                    "element '{}' has {} instances but no properties",
                    def.name, def.count
                ),
            ));
        }
        needed += min as u128 * def.count as u128;
    }
    if needed > available as u128 {
        return Err(Error::parse(
            Location {
                file: file.into(),
                line: 0,
                column: 0,
                element: format!("PLY binary data (byte offset {})", header.data_start),
            },
            format!("truncated binary data: the header declares at least {needed} bytes, the file has {available}"),
        ));
    }
    Ok(())
}
