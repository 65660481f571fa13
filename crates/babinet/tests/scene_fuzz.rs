//! Robustness: random bytes, truncations and mutations of valid XML, PLY and OBJ must give errors,
//! never panics.

use babinet::scene::meshio::{parse_obj, parse_ply};
use babinet::scene::mitsuba::load_scene_str;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn cornell() -> (String, PathBuf) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/cornell_box.xml");
    (std::fs::read_to_string(&path).unwrap(), path)
}

fn valid_binary_ply() -> Vec<u8> {
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
        property float nx\nproperty float ny\nproperty float nz\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        .to_vec();
    for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in p.iter().chain(&[0.0, 0.0, 1.0]) {
            b.extend(c.to_le_bytes());
        }
    }
    b.push(3);
    for i in [0i32, 1, 2] {
        b.extend(i.to_le_bytes());
    }
    b
}

const VALID_OBJ: &str =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf -1 -2 -3\n";

#[test]
fn every_truncation_of_the_cornell_box_is_handled() {
    let (xml, path) = cornell();
    assert!(load_scene_str(&xml, &path, &[]).is_ok());
    for (i, _) in xml.char_indices() {
        let _ = load_scene_str(&xml[..i], &path, &[]);
    }
}

#[test]
fn every_truncation_of_a_binary_ply_and_an_obj_is_handled() {
    let ply = valid_binary_ply();
    assert!(parse_ply(&ply, Path::new("f.ply")).is_ok());
    for i in 0..ply.len() {
        assert!(
            parse_ply(&ply[..i], Path::new("f.ply")).is_err(),
            "prefix {i} accepted"
        );
    }
    for (i, _) in VALID_OBJ.char_indices() {
        let _ = parse_obj(&VALID_OBJ[..i], Path::new("f.obj"));
    }
}

/// Characters that matter to the XML and scene grammar, for targeted mutations.
const SPICY: &[char] = &[
    '<', '>', '/', '"', '=', '$', ' ', ',', ':', '-', '0', '9', 'e', '.', '&', '\n',
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = load_scene_str(&text, Path::new("fuzz.xml"), &[]);
        let _ = parse_ply(&bytes, Path::new("fuzz.ply"));
        let mut with_header = b"ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty double z\nelement face 1\nproperty list uint uint vertex_indices\nend_header\n".to_vec();
        with_header.extend(&bytes);
        let _ = parse_ply(&with_header, Path::new("fuzz.ply"));
        let _ = parse_obj(&text, Path::new("fuzz.obj"));
    }

    #[test]
    fn mutated_cornell_box_never_panics(edits in proptest::collection::vec((any::<prop::sample::Index>(), 0..SPICY.len()), 1..6)) {
        let (xml, path) = cornell();
        let mut chars: Vec<char> = xml.chars().collect();
        for (at, c) in edits {
            let i = at.index(chars.len());
            chars[i] = SPICY[c];
        }
        let mutated: String = chars.into_iter().collect();
        let _ = load_scene_str(&mutated, &path, &[]);
    }

    #[test]
    fn mutated_binary_ply_never_panics(edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8)) {
        let mut ply = valid_binary_ply();
        for (at, b) in edits {
            let i = at.index(ply.len());
            ply[i] = b;
        }
        let _ = parse_ply(&ply, Path::new("fuzz.ply"));
    }
}
