//! The `babinet` binary end to end: the demo scene renders, bad input fails with a located
//! message and exit status 1, Ctrl-C writes what it has, and the thread count does not matter.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn babinet() -> Command {
    Command::new(env!("CARGO_BIN_EXE_babinet"))
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn demo() -> PathBuf {
    repo().join("scenes/cornell-box/cornell-box.xml")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("babinet-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn renders_the_demo_scene() {
    let out = tmp("demo");
    let o = babinet()
        .args([
            "render",
            demo().to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-D",
            "resx=32",
            "-D",
            "resy=24",
            "--spp",
            "4",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for ext in ["png", "exr", "npy"] {
        let f = out.join(format!("cornell-box.{ext}"));
        assert!(
            f.metadata().map(|m| m.len() > 0).unwrap_or(false),
            "missing {}",
            f.display()
        );
    }
    // The NPY holds 24×32×3 float64 values after a 128-byte header.
    let npy = std::fs::read(out.join("cornell-box.npy")).unwrap();
    assert_eq!(npy.len(), 128 + 24 * 32 * 3 * 8);
}

#[test]
fn same_image_for_one_and_two_threads() {
    let (a, b) = (tmp("t1"), tmp("t2"));
    for (dir, threads) in [(&a, "1"), (&b, "2")] {
        let o = babinet()
            .args([
                "render",
                demo().to_str().unwrap(),
                "-o",
                dir.to_str().unwrap(),
                "-D",
                "resx=16",
                "-D",
                "resy=16",
            ])
            .args(["--spp", "3", "--seed", "9", "--threads", threads, "--quiet"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(
        std::fs::read(a.join("cornell-box.npy")).unwrap(),
        std::fs::read(b.join("cornell-box.npy")).unwrap()
    );
}

#[test]
fn missing_scene_file_is_an_error() {
    let o = babinet()
        .args([
            "render",
            "no/such/scene.xml",
            "-o",
            tmp("missing").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no/such/scene.xml"), "{}", stderr(&o));
}

#[test]
fn malformed_scene_names_file_and_line() {
    let dir = tmp("malformed");
    let scene = dir.join("bad.xml");
    std::fs::write(
        &scene,
        "<scene version=\"3.0.0\">\n  <shape type=\"teapot\"/>\n</scene>\n",
    )
    .unwrap();
    let o = babinet()
        .args([
            "render",
            scene.to_str().unwrap(),
            "-o",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("bad.xml:2") && e.contains("teapot"), "{e}");
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn bad_define_is_an_error() {
    let o = babinet()
        .args(["render", demo().to_str().unwrap(), "-D", "novalue"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("NAME=VALUE"));
}

#[test]
fn ctrl_c_writes_what_it_has() {
    let out = tmp("sigint");
    let child = babinet()
        .args([
            "render",
            demo().to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-D",
            "resx=64",
            "-D",
            "resy=64",
        ])
        .args(["--spp", "100000", "--threads", "1", "--quiet"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    assert!(out.join("cornell-box.exr").exists() && out.join("cornell-box.png").exists());
}

#[test]
fn help_explains_the_commands() {
    let o = babinet().arg("--help").output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && text.contains("render") && text.contains("Mitsuba"));
}
