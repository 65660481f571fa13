//! `babinet fsd-lobe` end to end: the documented files with the documented shapes and fields,
//! sample weights that average to the diffracted albedo the JSON reports, a hit with no edge in
//! reach, and clear errors for bad arguments.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const LAMBDA: f64 = 500e-9;

fn babinet() -> Command {
    Command::new(env!("CARGO_BIN_EXE_babinet"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("babinet-fsd-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Screen in z = 0 (normals +z, facing light that travels −z) with two 8λ slits centred at
/// x = ±12λ, as three blocks spanning ±200λ.
fn double_slit_obj(dir: &Path) -> PathBuf {
    let mut s = String::new();
    let mut n = 0;
    for (x0, x1) in [(-200.0, -16.0), (-8.0, 8.0), (16.0, 200.0)] {
        for (x, y) in [(x0, -200.0), (x1, -200.0), (x1, 200.0), (x0, 200.0)] {
            s += &format!("v {:e} {:e} 0\n", x * LAMBDA, y * LAMBDA);
        }
        s += &format!(
            "f {} {} {}\nf {} {} {}\n",
            n + 1,
            n + 2,
            n + 3,
            n + 1,
            n + 3,
            n + 4
        );
        n += 4;
    }
    let p = dir.join("double_slit.obj");
    std::fs::write(&p, s).unwrap();
    p
}

fn read_npy(path: &Path) -> (Vec<usize>, Vec<f64>) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..6], b"\x93NUMPY");
    let hl = u16::from_le_bytes([b[8], b[9]]) as usize;
    let header = std::str::from_utf8(&b[10..10 + hl]).unwrap();
    assert!(header.contains("'descr': '<f8'"), "{header}");
    let shape_txt = header
        .split("'shape': (")
        .nth(1)
        .unwrap()
        .split(')')
        .next()
        .unwrap();
    let shape = shape_txt
        .split(',')
        .filter_map(|t| t.trim().parse().ok())
        .collect();
    let data = b[10 + hl..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    (shape, data)
}

fn json_number(json: &str, key: &str) -> f64 {
    let after = json
        .split(&format!("\"{key}\":"))
        .nth(1)
        .unwrap_or_else(|| panic!("no {key} in {json}"));
    after
        .trim()
        .split([',', '\n'])
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap()
}

fn run(args: &[&str]) -> Output {
    babinet().arg("fsd-lobe").args(args).output().unwrap()
}

#[test]
fn writes_lobe_json_and_samples_as_documented() {
    let dir = tmp("ds");
    let mesh = double_slit_obj(&dir);
    let prefix = dir.join("ds");
    let o = run(&[
        mesh.to_str().unwrap(),
        "--origin",
        "0,0,0",
        "--direction",
        "0,0,-1",
        "--up",
        "0,1,0",
        "--wavelength",
        "500nm",
        "--resolution",
        "64",
        "--samples",
        "4000",
        "--seed",
        "3",
        "--out",
        prefix.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (shape, lobe) = read_npy(&dir.join("ds.lobe.npy"));
    assert_eq!(shape, vec![64, 64]);
    assert!(lobe.iter().all(|v| v.is_finite() && *v >= 0.0));
    // The slits run along y: the pattern spreads along screen x (= −world x), so the row
    // through ξ_y ≈ 0 carries far more than the column through ξ_x ≈ 0.
    let row: f64 = (0..64).map(|i| lobe[32 * 64 + i]).sum();
    let col: f64 = (0..64).map(|j| lobe[j * 64 + 32]).sum();
    assert!(row > 10.0 * col, "row {row} col {col}");

    let json = std::fs::read_to_string(dir.join("ds.json")).unwrap();
    for key in [
        "edge_count",
        "P_obstacle",
        "P_diffracted",
        "P_central",
        "frame",
        "direction_map",
    ] {
        assert!(
            json.contains(&format!("\"{key}\"")),
            "{key} missing: {json}"
        );
    }
    assert!(json.contains("\"direction_map\": \"sine\""));
    assert!(
        json.contains("\"x\": [-1e0, 0e0, 0e0]"),
        "x̂ = ŷ × ẑ: {json}"
    );
    let (po, pd) = (
        json_number(&json, "P_obstacle"),
        json_number(&json, "P_diffracted"),
    );
    assert!(json_number(&json, "edge_count") >= 4.0 && po > 0.0 && pd > 0.0 && pd < po);

    let (shape, s) = read_npy(&dir.join("ds.samples.npy"));
    assert_eq!(shape, vec![4000, 5]);
    let (mut mean, mut sq) = (0.0, 0.0);
    for r in s.chunks_exact(5) {
        let len = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        assert!(
            (len - 1.0).abs() < 1e-9 && r[2] < 0.0 && r[3] > 0.0,
            "{r:?}"
        );
        mean += r[4];
        sq += r[4] * r[4];
    }
    mean /= 4000.0;
    let sem = ((sq / 4000.0 - mean * mean) / 4000.0).sqrt();
    assert!(
        (mean - pd / po).abs() < 4.0 * sem + 0.01 * pd / po,
        "E[w] = {mean} ± {sem}, albedo {}",
        pd / po
    );
}

#[test]
fn a_hit_without_edges_in_reach_has_no_lobe() {
    let dir = tmp("plate");
    // A plate of ±1000λ: from its centre the border is 40σ away, far beyond the beam's reach;
    // only the diagonal shared by its two triangles is near, and it is no edge.
    let h = 1000.0 * LAMBDA;
    let mesh = dir.join("plate.obj");
    std::fs::write(
        &mesh,
        format!(
            "v {} {} 0\nv {h} {} 0\nv {h} {h} 0\nv {} {h} 0\nf 1 2 3\nf 1 3 4\n",
            -h, -h, -h, -h
        ),
    )
    .unwrap();
    let prefix = dir.join("plate");
    let x = format!("{:e},{:e},0", 3.0 * LAMBDA, -2.0 * LAMBDA);
    let o = run(&[
        mesh.to_str().unwrap(),
        "--origin",
        &x,
        "--direction",
        "0,0,-1",
        "--up",
        "0,1,0",
        "--wavelength",
        "600THz",
        "--resolution",
        "8",
        "--out",
        prefix.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json = std::fs::read_to_string(dir.join("plate.json")).unwrap();
    assert!(
        json.contains("\"fsd\": false") && json_number(&json, "edge_count") == 0.0,
        "{json}"
    );
    assert!(read_npy(&dir.join("plate.lobe.npy"))
        .1
        .iter()
        .all(|&v| v == 0.0));
}

#[test]
fn bad_arguments_fail_with_a_message() {
    let dir = tmp("bad");
    let mesh = double_slit_obj(&dir);
    let m = mesh.to_str().unwrap();
    let out = dir.join("x");
    let o = out.to_str().unwrap();
    // (origin, up, wavelength, extra options, expected message)
    // Grids and sample sets too large for any machine (8·10¹⁸ and 4·10¹⁸ bytes: beyond even a
    // 57-bit address space) are errors naming the option and the memory — not an allocation
    // abort (exit 134); a grid whose cell count overflows likewise.
    let cases: [(&str, &str, &str, &[&str], &str); 10] = [
        ("0,0,0", "0,1,0", "-500nm", &[], "positive"),
        (
            "0,0,0",
            "0,1,0",
            "500nm",
            &["--resolution", "1000000000"],
            "--resolution: a 1000000000×1000000000 grid would need 8000.0 PB",
        ),
        (
            "0,0,0",
            "0,1,0",
            "500nm",
            &["--resolution", "100000000000"],
            "would need more bytes than the address space",
        ),
        (
            "0,0,0",
            "0,1,0",
            "500nm",
            &["--samples", "100000000000000000"],
            "--samples: 100000000000000000 samples would need",
        ),
        ("0,0,0", "0,1,0", "500parsec", &[], "unit"),
        (
            "0,0,0",
            "0,1,0",
            "500nm",
            &["--beam-sigma", "0"],
            "--beam-sigma",
        ),
        ("0,0,0", "0,0,2", "500nm", &[], "parallel"),
        // A σ of 10²⁰⁰λ wrote an all-NaN lobe and JSON with bare NaN; a hit 10¹⁶ m out
        // panicked in the sampling tables.
        (
            "0,0,0",
            "0,1,0",
            "500nm",
            &["--beam-sigma", "1e200"],
            "--beam-sigma: 1e200 must lie in [1, 1e6] wavelengths",
        ),
        (
            "1e16,0,0",
            "0,1,0",
            "500nm",
            &[],
            "double_slit.obj: a vertex or the origin",
        ),
        ("1,2", "0,1,0", "500nm", &[], "X,Y,Z"),
    ];
    for (origin, up, wavelength, extra, expect) in cases {
        let mut args = vec![
            m,
            "--origin",
            origin,
            "--direction",
            "0,0,-1",
            "--up",
            up,
            "--wavelength",
            wavelength,
            "--out",
            o,
        ];
        args.extend_from_slice(extra);
        let r = run(&args);
        let e = String::from_utf8_lossy(&r.stderr);
        assert!(
            // 1: a babinet error; 2: clap's usage error. Never an abort (134) or a signal.
            matches!(r.status.code(), Some(1 | 2)) && e.contains(expect),
            "{args:?}: {:?} {e}",
            r.status
        );
    }
    let r = run(&[
        "no/such.ply",
        "--origin",
        "0,0,0",
        "--direction",
        "0,0,-1",
        "--up",
        "0,1,0",
        "--wavelength",
        "500nm",
        "--out",
        o,
    ]);
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("no/such.ply"));
}
