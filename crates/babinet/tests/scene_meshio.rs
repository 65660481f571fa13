//! PLY and OBJ readers. Binary PLY fixtures are written byte by byte here, so the encoding is checked
//! independently of the reader.

use babinet::geometry::TriangleMesh;
use babinet::scene::meshio::{load_mesh, parse_obj, parse_ply};
use glam::{Vec2, Vec3};
use std::path::Path;

const TRI_AND_QUAD_POSITIONS: [[f32; 3]; 5] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.5, 2.0, 0.5],
];

fn ply(bytes: &[u8]) -> TriangleMesh {
    parse_ply(bytes, Path::new("test.ply")).unwrap_or_else(|e| panic!("{e}"))
}

fn positions(m: &TriangleMesh) -> Vec<[f32; 3]> {
    m.positions.iter().map(|p| p.to_array()).collect()
}

/// Big- or little-endian byte writer for the binary fixtures.
struct Bytes {
    out: Vec<u8>,
    big: bool,
}

impl Bytes {
    fn new(header: &str, big: bool) -> Self {
        Bytes {
            out: header.as_bytes().to_vec(),
            big,
        }
    }
    fn put(&mut self, le: &[u8]) {
        let mut b = le.to_vec();
        if self.big {
            b.reverse();
        }
        self.out.extend(b);
    }
    fn f32(&mut self, v: f32) {
        self.put(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.put(&v.to_le_bytes());
    }
    fn u8(&mut self, v: u8) {
        self.out.push(v);
    }
    fn i32(&mut self, v: i32) {
        self.put(&v.to_le_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.put(&v.to_le_bytes());
    }
    fn i16(&mut self, v: i16) {
        self.put(&v.to_le_bytes());
    }
    fn u16(&mut self, v: u16) {
        self.put(&v.to_le_bytes());
    }
}

#[test]
fn ascii_with_normals_uvs_and_a_quad() {
    let text = "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\n\
        property float z\r\nproperty float nx\r\nproperty float ny\r\nproperty float nz\r\nproperty float u\r\nproperty float v\r\n\
        element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n\
        0 0 0 0 0 2 0 0\r\n1 0 0 0 0 2 1 0\r\n1 1 0 0 0 2 1 1\r\n0 1 0 0 0 2 0 1\r\n4 0 1 2 3\r\n";
    let m = ply(text.as_bytes());
    assert_eq!(positions(&m), TRI_AND_QUAD_POSITIONS[..4].to_vec());
    assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3]]);
    // Normals are normalised on load.
    assert_eq!(m.normals.unwrap(), vec![Vec3::Z; 4]);
    assert_eq!(m.uvs.unwrap()[2], Vec2::new(1.0, 1.0));
}

#[test]
fn ascii_without_normals_with_extra_elements_and_properties() {
    let text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty uchar red\nproperty float y\nproperty float z\n\
        element face 1\nproperty uchar flags\nproperty list uchar uint vertex_index\nelement edge 1\nproperty int vertex1\nproperty int vertex2\n\
        end_header\n0 255 0 0\n1 0 0 0\n0 7 1 0\n9 3 0 1 2\n0 1\n";
    let m = ply(text.as_bytes());
    assert_eq!(
        positions(&m),
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    );
    assert_eq!(m.indices, vec![[0, 1, 2]]);
    assert!(m.normals.is_none() && m.uvs.is_none());
}

/// Header for 5 vertices (positions of TRI_AND_QUAD_POSITIONS) and two faces (a triangle and a quad).
fn binary_header(format: &str, pos_ty: &str, extra_vertex: &str, list: &str) -> String {
    format!(
        "ply\nformat {format} 1.0\nelement vertex 5\nproperty {pos_ty} x\nproperty {pos_ty} y\nproperty {pos_ty} z\n{extra_vertex}\
         element face 2\nproperty list {list} vertex_indices\nend_header\n"
    )
}

#[test]
fn binary_little_endian_float_with_st_uvs() {
    let mut b = Bytes::new(
        &binary_header(
            "binary_little_endian",
            "float",
            "property float s\nproperty float t\n",
            "uchar int",
        ),
        false,
    );
    for (i, p) in TRI_AND_QUAD_POSITIONS.iter().enumerate() {
        p.iter().for_each(|&c| b.f32(c));
        b.f32(i as f32 * 0.25);
        b.f32(1.0 - i as f32 * 0.25);
    }
    b.u8(3);
    [2, 3, 4].iter().for_each(|&i| b.i32(i));
    b.u8(4);
    [0, 1, 2, 3].iter().for_each(|&i| b.i32(i));
    let m = ply(&b.out);
    assert_eq!(positions(&m), TRI_AND_QUAD_POSITIONS.to_vec());
    assert_eq!(m.indices, vec![[2, 3, 4], [0, 1, 2], [0, 2, 3]]);
    assert_eq!(m.uvs.unwrap()[4], Vec2::new(1.0, 0.0));
}

#[test]
fn binary_big_endian_double_with_normals() {
    let extra = "property double nx\nproperty double ny\nproperty double nz\n";
    let mut b = Bytes::new(
        &binary_header("binary_big_endian", "double", extra, "uchar uint"),
        true,
    );
    for p in TRI_AND_QUAD_POSITIONS {
        p.iter().for_each(|&c| b.f64(f64::from(c)));
        [0.0, 3.0, 0.0].iter().for_each(|&c| b.f64(c));
    }
    b.u8(3);
    [2, 3, 4].iter().for_each(|&i| b.u32(i));
    b.u8(4);
    [0, 1, 2, 3].iter().for_each(|&i| b.u32(i));
    let m = ply(&b.out);
    assert_eq!(positions(&m), TRI_AND_QUAD_POSITIONS.to_vec());
    assert_eq!(m.indices, vec![[2, 3, 4], [0, 1, 2], [0, 2, 3]]);
    assert_eq!(m.normals.unwrap(), vec![Vec3::Y; 5]);
}

#[test]
fn binary_integer_positions_and_16_bit_lists_with_texture_uv_names() {
    let extra = "property float texture_u\nproperty float texture_v\n";
    for big in [false, true] {
        let format = if big {
            "binary_big_endian"
        } else {
            "binary_little_endian"
        };
        let mut b = Bytes::new(&binary_header(format, "short", extra, "ushort short"), big);
        for (i, p) in TRI_AND_QUAD_POSITIONS.iter().enumerate() {
            p.iter().for_each(|&c| b.i16((c * 2.0) as i16));
            b.f32(i as f32);
            b.f32(-(i as f32));
        }
        b.u16(3);
        [2, 3, 4].iter().for_each(|&i| b.i16(i));
        b.u16(5);
        [0, 1, 2, 3, 4].iter().for_each(|&i| b.i16(i));
        let m = ply(&b.out);
        let want: Vec<[f32; 3]> = TRI_AND_QUAD_POSITIONS
            .iter()
            .map(|p| p.map(|c| (c * 2.0).trunc()))
            .collect();
        assert_eq!(positions(&m), want);
        // A pentagon becomes a fan of three triangles around its first vertex.
        assert_eq!(m.indices, vec![[2, 3, 4], [0, 1, 2], [0, 2, 3], [0, 3, 4]]);
        assert_eq!(m.uvs.unwrap()[3], Vec2::new(3.0, -3.0));
    }
}

#[test]
fn truncated_and_overlong_binary_are_rejected() {
    let mut b = Bytes::new(
        &binary_header("binary_little_endian", "float", "", "uchar int"),
        false,
    );
    for p in TRI_AND_QUAD_POSITIONS {
        p.iter().for_each(|&c| b.f32(c));
    }
    b.u8(3);
    [0, 1, 2].iter().for_each(|&i| b.i32(i));
    b.u8(3);
    [0, 1, 2].iter().for_each(|&i| b.i32(i));
    assert!(parse_ply(&b.out, Path::new("ok.ply")).is_ok());
    let e = parse_ply(&b.out[..b.out.len() - 1], Path::new("short.ply"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("short.ply") && e.contains("truncated"), "{e}");
    let mut long = b.out.clone();
    long.push(0);
    let e = parse_ply(&long, Path::new("long.ply"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("1 bytes after the last declared element"), "{e}");
}

#[test]
fn obj_forms_negative_indices_and_polygons() {
    let text = "# a test\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1.0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
        vn 0 0 2\ng group\nusemtl red\ns off\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf -4/-4/-1 -2/-2/-1 -1/-1/-1\n";
    let m = parse_obj(text, Path::new("t.obj")).unwrap();
    // Corners (v, vt, vn) are deduplicated: the second face reuses 1, 3 and 4.
    assert_eq!(positions(&m), TRI_AND_QUAD_POSITIONS[..4].to_vec());
    assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3], [0, 2, 3]]);
    assert_eq!(m.normals.unwrap(), vec![Vec3::Z; 4]);
    assert_eq!(m.uvs.unwrap()[1], Vec2::new(1.0, 0.0));

    // v//vn and plain v forms; a corner without vt means no uvs.
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 1 0 0\nf 1//1 2//1 3//1\nf 1 2 4\n";
    let m = parse_obj(text, Path::new("t.obj")).unwrap();
    assert_eq!(m.triangle_count(), 2);
    // Six distinct corners: (1,–,1) (2,–,1) (3,–,1) from the first face, (1) (2) (4) from the second.
    assert_eq!(m.positions.len(), 6);
    assert!(m.uvs.is_none() && m.normals.is_none());
}

#[test]
fn load_mesh_dispatches_on_extension() {
    let dir = std::env::temp_dir().join(format!("babinet-meshio-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("a.OBJ"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    std::fs::write(dir.join("b.ply"), "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").unwrap();
    assert_eq!(load_mesh(&dir.join("a.OBJ")).unwrap().triangle_count(), 1);
    assert_eq!(load_mesh(&dir.join("b.ply")).unwrap().triangle_count(), 1);
    assert!(load_mesh(&dir.join("c.stl"))
        .unwrap_err()
        .to_string()
        .contains("unknown mesh format"));
    assert!(matches!(
        load_mesh(&dir.join("missing.ply")),
        Err(babinet::Error::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}

/// Non-finite texture coordinates are errors at their line, like non-finite positions and
/// normals (an infinite uv made a shape sensor's parameterisation "degenerate", a NaN one was
/// accepted).
#[test]
fn non_finite_texture_coordinates_are_errors() {
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt nan 1\nvt 0 1\nf 1/1 2/2 3/3\n";
    let err = parse_obj(obj, Path::new("t.obj"))
        .expect_err("NaN vt")
        .to_string();
    assert!(
        err.starts_with("t.obj:5") && err.contains("non-finite texture coordinate"),
        "{err}"
    );
    let ply = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0 0\n1 0 0 inf 0\n0 1 0 0 1\n3 0 1 2\n";
    let err = parse_ply(ply, Path::new("t.ply"))
        .expect_err("inf uv")
        .to_string();
    assert!(
        err.starts_with("t.ply:13") && err.contains("non-finite texture coordinate"),
        "{err}"
    );
}

/// A header whose `end_header` lacks its newline says so (it used to say "no end_header").
#[test]
fn end_header_without_newline_is_named() {
    let err = parse_ply(
        b"ply\nformat ascii 1.0\nelement vertex 0\nend_header",
        Path::new("h.ply"),
    )
    .expect_err("no newline")
    .to_string();
    assert!(
        err.contains("'end_header' must end with a newline"),
        "{err}"
    );
}
