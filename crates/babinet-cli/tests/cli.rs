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

/// Render options that would silently write a black image (0 samples) or spend the run
/// spawning threads are errors before any work.
#[test]
fn bad_render_options_are_errors() {
    let out = tmp("bad-options");
    for (opt, value, expect) in [
        ("--spp", "0", "invalid spp: must be at least 1"),
        (
            "--threads",
            "100000",
            "invalid threads: 100000 is more than 4096",
        ),
    ] {
        let o = babinet()
            .args(["render", demo().to_str().unwrap(), "-o"])
            .arg(&out)
            .args([opt, value, "-D", "resx=8", "-D", "resy=8"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{opt} {value}: {}", stderr(&o));
        assert!(stderr(&o).contains(expect), "{}", stderr(&o));
        assert!(
            !out.join("cornell-box.png").exists(),
            "{opt}: wrote an image"
        );
    }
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

/// Reads a little-endian float64 `.npy` written by babinet (header length from the file).
fn read_npy_f64(path: &Path) -> Vec<f64> {
    let b = std::fs::read(path).unwrap();
    let header = u16::from_le_bytes([b[8], b[9]]) as usize;
    b[10 + header..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// End to end through XML: a monochrome irradiance sensor looking straight down at a plane lit by
/// a point light records E = I·cosθ/r² (the pixel at the image centre sees the point below the
/// camera; its footprint is 1/64 of the 1 m field, so the centre value holds to ~1e-4).
#[test]
fn irradiance_sensor_from_xml_matches_inverse_square_law() {
    let dir = tmp("irradiance");
    let scene = dir.join("plane.xml");
    std::fs::write(
        &scene,
        r#"<scene version="3.0.0">
    <sensor type="perspective">
        <string name="measure" value="irradiance"/>
        <float name="fov" value="53.13"/>
        <transform name="to_world"><lookat origin="0, 0, 1" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="63"/><integer name="height" value="63"/>
            <string name="wavelength" value="500nm"/>
        </film>
    </sensor>
    <shape type="rectangle"><transform name="to_world"><scale value="20"/></transform></shape>
    <emitter type="point">
        <point name="position" x="0.4" y="-0.3" z="1.2"/>
        <spectrum name="intensity" type="uniform"><float name="value" value="2.5"/></spectrum>
    </emitter>
</scene>
"#,
    )
    .unwrap();
    let o = babinet()
        .args([
            "render",
            scene.to_str().unwrap(),
            "-o",
            dir.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let img = read_npy_f64(&dir.join("plane.npy"));
    assert_eq!(img.len(), 63 * 63);
    let centre = img[31 * 63 + 31];
    let (dx, dy, dz) = (0.4f64, -0.3f64, 1.2f64);
    let r2 = dx * dx + dy * dy + dz * dz;
    let expected = 2.5 * (dz / r2.sqrt()) / r2;
    assert!(
        (centre - expected).abs() / expected < 0.01,
        "E = {centre}, expected {expected}"
    );
}

/// Plane sensors through the CLI: an irradiancemeter on a rectangle and a virtual irradiance plane
/// each write their image (one file per sensor, named by id), with E = I·cosθ/r² per pixel.
#[test]
fn plane_sensors_write_images() {
    let dir = tmp("plane_sensors");
    let scene = dir.join("walls.xml");
    std::fs::write(
        &scene,
        r#"<scene version="3.0.0">
    <sensor type="irradiancemeter" id="meter">
        <string name="shape" value="floor"/>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="3"/>
            <string name="wavelength" value="500nm"/></film>
    </sensor>
    <sensor type="irradianceplane" id="plane">
        <transform name="to_world"><scale value="0.01"/><translate z="0.5"/></transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm"><integer name="width" value="1"/><integer name="height" value="1"/>
            <string name="wavelength" value="500nm"/></film>
    </sensor>
    <shape type="rectangle" id="floor"/>
    <emitter type="point">
        <point name="position" x="0" y="0" z="1"/>
        <spectrum name="intensity" type="uniform"><float name="value" value="2"/></spectrum>
    </emitter>
</scene>
"#,
    )
    .unwrap();
    let o = babinet()
        .args([
            "render",
            scene.to_str().unwrap(),
            "-o",
            dir.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let meter = read_npy_f64(&dir.join("walls_meter.npy"));
    assert_eq!(meter.len(), 12);
    assert!(meter.iter().all(|&v| v > 0.0 && v < 2.0), "{meter:?}");
    // The 2 cm virtual plane (one pixel) half a metre below the light: E ≈ I/r² = 8.
    let plane = read_npy_f64(&dir.join("walls_plane.npy"));
    assert_eq!(plane.len(), 1);
    assert!((plane[0] - 8.0).abs() < 0.01, "{}", plane[0]);
}

/// A radio-wavelength film with a Mitsuba `<spectrum value="1"/>` emitter (D65-based: zero
/// outside 360–830 nm) would render black: the CLI says why and exits 1. The same scene with a
/// `uniform` spectrum renders.
#[test]
fn dark_emitter_at_the_film_wavelength_is_an_error() {
    let dir = tmp("radio");
    let write = |name: &str, spectrum: &str| {
        let scene = dir.join(name);
        std::fs::write(
            &scene,
            format!(
                r#"<scene version="3.0.0">
    <sensor type="perspective">
        <string name="measure" value="irradiance"/>
        <transform name="to_world"><lookat origin="0, 0, 1" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="1"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="4"/><integer name="height" value="4"/>
            <string name="wavelength" value="10cm"/>
        </film>
    </sensor>
    <shape type="rectangle"><transform name="to_world"><scale value="20"/></transform></shape>
    <emitter type="point">
        <point name="position" x="0" y="0" z="1"/>
        {spectrum}
    </emitter>
</scene>
"#
            ),
        )
        .unwrap();
        babinet()
            .args([
                "render",
                scene.to_str().unwrap(),
                "-o",
                dir.to_str().unwrap(),
                "--quiet",
            ])
            .output()
            .unwrap()
    };
    let dark = write("dark.xml", r#"<spectrum name="intensity" value="1"/>"#);
    assert_eq!(dark.status.code(), Some(1));
    let e = stderr(&dark);
    assert!(
        e.contains("no emitter emits") && e.contains("uniform") && e.contains("dark.xml:6"),
        "{e}"
    );
    assert!(!dir.join("dark.npy").exists());
    let lit = write(
        "lit.xml",
        r#"<spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum>"#,
    );
    assert!(lit.status.success(), "{}", stderr(&lit));
}

/// The demo scene at 8×8 pixels and 1 spp into `out`, with `extra` options.
fn tiny_demo(out: &Path, extra: &[&str]) -> Output {
    babinet()
        .args(["render", demo().to_str().unwrap(), "-o"])
        .arg(out)
        .args(["--spp", "1", "-D", "resx=8", "-D", "resy=8"])
        .args(extra)
        .output()
        .unwrap()
}

/// `--formats` writes exactly the formats asked for; `--exposure` is checked before any work (a
/// non-number or a non-finite value is an error that leaves no file behind).
#[test]
fn formats_and_exposure_are_honoured() {
    for (formats, expect) in [
        ("png", vec!["cornell-box.png"]),
        ("npy", vec!["cornell-box.npy"]),
        ("exr,png", vec!["cornell-box.exr", "cornell-box.png"]),
    ] {
        let out = tmp(&format!("formats-{}", formats.replace(',', "-")));
        let o = tiny_demo(&out, &["--formats", formats]);
        assert!(o.status.success(), "{}", stderr(&o));
        let mut files: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        files.sort();
        assert_eq!(files, expect, "--formats {formats}");
    }
    for bad in ["abc", "nan", "inf"] {
        let out = tmp(&format!("exposure-{bad}"));
        let o = tiny_demo(&out, &["--exposure", bad]);
        assert_eq!(o.status.code(), Some(1), "{bad}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("--exposure expects a finite number"),
            "{}",
            stderr(&o)
        );
        assert!(!out.exists() || std::fs::read_dir(&out).unwrap().next().is_none());
    }
}

/// Sensor ids become file-name parts: path separators are replaced (outputs stay inside `-o`),
/// and two sensors that would write the same files are an error before rendering.
#[test]
fn sensor_ids_make_safe_distinct_file_names() {
    let dir = tmp("sensor-ids");
    std::fs::create_dir_all(&dir).unwrap();
    let sensor = |id: &str| {
        format!(
            r#"<sensor type="perspective"{id}><transform name="to_world"><lookat origin="0,0,3" target="0,0,0"/></transform>
<film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
<sampler type="independent"><integer name="sample_count" value="1"/></sampler></sensor>"#
        )
    };
    let scene = |a: &str, b: &str| {
        format!(
            r#"<scene version="3.0.0">{}{}<shape type="rectangle"><bsdf type="diffuse"/></shape>
<emitter type="point"><point name="position" value="0,0,2"/><spectrum name="intensity" value="1"/></emitter></scene>"#,
            sensor(a),
            sensor(b)
        )
    };
    // No id and id "0": both would be "ids_0".
    let path = dir.join("ids.xml");
    std::fs::write(&path, scene("", r#" id="0""#)).unwrap();
    let out = dir.join("out-collide");
    let o = babinet()
        .args(["render"])
        .arg(&path)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("would both write 'ids_0.*'"),
        "{}",
        stderr(&o)
    );
    assert!(!out.join("ids_0.png").exists());
    // An id with path separators stays a file name inside the output directory.
    std::fs::write(&path, scene(r#" id="../../escaped""#, r#" id="b""#)).unwrap();
    let out = dir.join("out-safe");
    let o = babinet()
        .args(["render"])
        .arg(&path)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("ids_.._.._escaped.png").exists() && out.join("ids_b.png").exists());
}

/// A misspelt `-D` (`rez` for `res`) is an error naming the scene's parameters, not an image
/// silently rendered at the scene's own size; a name given twice takes its last value.
#[test]
fn unknown_defines_are_errors() {
    let dir = tmp("defines");
    let run = |defines: &[&str]| {
        let mut args = vec![
            "render".to_string(),
            demo().to_str().unwrap().to_string(),
            "-o".into(),
            dir.to_str().unwrap().into(),
            "--quiet".into(),
            "--formats".into(),
            "npy".into(),
        ];
        for d in defines {
            args.push("-D".into());
            args.push(d.to_string());
        }
        babinet().args(&args).output().unwrap()
    };
    // Next to valid defines, which the list of the scene's parameters still names.
    let typo = run(&["spp=1", "resx=4", "resy=4", "rez=8"]);
    assert_eq!(typo.status.code(), Some(1));
    let e = stderr(&typo);
    assert!(
        e.contains("cornell-box.xml")
            && e.contains("no parameter 'rez'")
            && e.contains("its parameters: spp, resx, resy, max_depth"),
        "{e}"
    );
    let twice = run(&["spp=1", "resx=8", "resy=8", "resx=4"]);
    assert!(twice.status.success(), "{}", stderr(&twice));
    let npy = std::fs::read(dir.join("cornell-box.npy")).unwrap();
    let header = String::from_utf8_lossy(&npy[..128]);
    assert!(header.contains("(8, 4, 3)"), "{header}");
}

/// FSD needs wavelength-scale precision: a vertex 10¹⁶ m out (with a 550 nm film) is an error
/// at its shape — it used to panic in the FSD sampling tables — while the same scene renders
/// with FSD off.
#[test]
fn fsd_refuses_coordinates_beyond_its_precision() {
    let dir = tmp("far");
    let scene = dir.join("far.xml");
    std::fs::write(
        &scene,
        r#"<scene version="3.0.0">
    <default name="fsd" value="true"/>
    <integrator type="ptracer"><boolean name="fsd" value="$fsd"/></integrator>
    <sensor type="irradiancemeter">
        <string name="shape" value="wall"/>
        <film type="hdrfilm">
            <integer name="width" value="2"/><integer name="height" value="2"/>
            <string name="wavelength" value="550nm"/>
        </film>
        <sampler type="independent"><integer name="sample_count" value="1"/></sampler>
    </sensor>
    <emitter type="point"><point name="position" x="0" y="0" z="1"/>
        <spectrum name="intensity" type="uniform"><float name="value" value="1"/></spectrum>
    </emitter>
    <shape type="rectangle" id="wall"/>
    <shape type="rectangle" id="far">
        <transform name="to_world"><translate x="1e16"/></transform>
    </shape>
</scene>
"#,
    )
    .unwrap();
    let run = |fsd: &str| {
        babinet()
            .args([
                "render",
                scene.to_str().unwrap(),
                "-o",
                dir.to_str().unwrap(),
                "--quiet",
                "--formats",
                "npy",
                "-D",
                &format!("fsd={fsd}"),
            ])
            .output()
            .unwrap()
    };
    let on = run("true");
    assert_eq!(on.status.code(), Some(1));
    let e = stderr(&on);
    assert!(
        e.contains("far.xml:16") && e.contains("shape 'far'") && e.contains("2^45 wavelengths"),
        "{e}"
    );
    let off = run("false");
    assert!(off.status.success(), "{}", stderr(&off));
    // The path tracer is ray optics only: no FSD, no limit.
    let path = dir.join("far-path.xml");
    let text = std::fs::read_to_string(&scene).unwrap();
    let ptracer = r#"<integrator type="ptracer"><boolean name="fsd" value="$fsd"/></integrator>"#;
    std::fs::write(&path, text.replace(ptracer, r#"<integrator type="path"/>"#)).unwrap();
    let o = babinet()
        .args([
            "render",
            path.to_str().unwrap(),
            "-o",
            dir.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
}

/// More threads than image rows: the render uses one per row (it used to spawn all 4096, which
/// took > 20 s for a 2 × 2 image).
#[test]
fn threads_beyond_the_rows_are_not_spawned() {
    let dir = tmp("threads");
    let o = babinet()
        .args([
            "render",
            demo().to_str().unwrap(),
            "-o",
            dir.to_str().unwrap(),
            "--formats",
            "npy",
            "--threads",
            "4096",
            "-D",
            "spp=1",
            "-D",
            "resx=2",
            "-D",
            "resy=2",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("on 2 threads"), "{}", stderr(&o));
}
