//! The malformed-input corpus (tests/data/malformed): every file must give an `Error::Parse` (never
//! a panic) whose message names the file, the line and the element, with the specific complaint.

use babinet::scene::{meshio, mitsuba};
use babinet::Error;
use std::path::{Path, PathBuf};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/malformed")
}

struct Case {
    file: &'static str,
    /// The file the error must name when it is not `file` itself (includes, meshes).
    in_file: Option<&'static str>,
    /// Expected 1-based line; 0 for binary data (no lines; the element gives the byte offset).
    line: u32,
    element: &'static str,
    message: &'static str,
}

const fn case(file: &'static str, line: u32, element: &'static str, message: &'static str) -> Case {
    Case {
        file,
        in_file: None,
        line,
        element,
        message,
    }
}

const fn case_in(
    file: &'static str,
    in_file: &'static str,
    line: u32,
    element: &'static str,
    message: &'static str,
) -> Case {
    Case {
        file,
        in_file: Some(in_file),
        line,
        element,
        message,
    }
}

const CASES: &[Case] = &[
    case("x01_unclosed.xml", 4, "XML", "malformed XML: expected 'shape' tag, not 'scene'"),
    case("x02_no_version.xml", 1, "<scene>", "missing attribute 'version'"),
    case("x03_root_not_scene.xml", 1, "<shape>", "root element must be <scene"),
    case("x04_unknown_tag.xml", 2, "<bogus>", "unexpected <bogus> in <scene>"),
    case(
        "x05_unknown_bsdf.xml",
        2,
        "<bsdf type=\"roughconductor\" id=\"metal\">",
        "unsupported bsdf plugin 'roughconductor' (babinet supports: diffuse, conductor, dielectric, twosided)",
    ),
    case("x06_unknown_shape.xml", 2, "<shape type=\"cylinder\">", "unsupported shape plugin 'cylinder'"),
    case("x07_unknown_param.xml", 3, "<float name=\"reflectanse\" value=\"0.5\">", "unknown parameter 'reflectanse'"),
    case("x08_bad_float.xml", 3, "<float name=\"fov\" value=\"abc\">", "'abc' is not a number"),
    case("x09_wrong_type.xml", 3, "<string name=\"fov\" value=\"45\">", "must be a <float>, but a <string> was given"),
    case("x10_missing_name.xml", 3, "<float value=\"1\">", "missing attribute 'name'"),
    case("x11_undefined_param.xml", 3, "<float name=\"radius\" value=\"$radius\">", "undefined parameter"),
    case("x12_duplicate_id.xml", 3, "<bsdf type=\"diffuse\" id=\"white\">", "duplicate id 'white' (first defined at"),
    case("x13_unresolved_ref.xml", 3, "<ref id=\"nothere\">", "unresolved reference: no object has id 'nothere'"),
    case("x14_missing_mesh.xml", 3, "<string name=\"filename\" value=\"does_not_exist.ply\">", "cannot read mesh file"),
    case("x15_missing_include.xml", 3, "<include filename=\"nope.xml\">", "cannot read included file"),
    case_in("x16_include_cycle_a.xml", "x17_include_cycle_b.xml", 4, "<include filename=\"x16_include_cycle_a.xml\">", "<include> cycle"),
    case_in("x17_include_cycle_b.xml", "x16_include_cycle_a.xml", 2, "<include filename=\"x17_include_cycle_b.xml\">", "<include> cycle"),
    case("x18_bad_wavelength_unit.xml", 4, "<string name=\"wavelength\" value=\"500parsec\">", "500parsec"),
    case("x19_negative_wavelength.xml", 3, "<spectrum name=\"reflectance\"", "wavelength -400 nm must be positive"),
    case("x20_bad_transform_op.xml", 4, "<float name=\"x\" value=\"1\">", "cannot appear in a <transform>"),
    case("x21_bad_rgb.xml", 3, "<rgb name=\"reflectance\" value=\"0.1 0.2\">", "one or three values, found 2"),
    case("x22_area_toplevel.xml", 2, "<emitter type=\"area\">", "must be nested inside a <shape>"),
    case("x23_bad_boolean.xml", 3, "<boolean name=\"flip_normals\" value=\"yes\">", "'yes' is not a boolean"),
    case("x24_bad_integer.xml", 3, "<integer name=\"max_depth\" value=\"1.5\">", "'1.5' is not an integer"),
    case("x25_spectrum_decreasing.xml", 3, "<spectrum name=\"reflectance\"", "wavelengths must increase strictly"),
    case("x26_text_content.xml", 3, "<shape type=\"sphere\">", "unexpected text 'radius 1'"),
    case("x27_singular_scale.xml", 4, "<scale value=\"0\">", "scale (0e0, 0e0, 0e0) has no usable inverse"),
    case("x28_degenerate_lookat.xml", 4, "<lookat origin=\"1,1,1\"", "origin and target coincide"),
    case("x29_twosided_three.xml", 2, "<bsdf type=\"twosided\">", "one or two nested BSDFs, found 3"),
    case("x30_matrix_15.xml", 4, "<matrix value=", "needs 16 (or 9) values, found 15"),
    case("x31_bad_focal_length.xml", 3, "<string name=\"focal_length\" value=\"fifty\">", "not of the form '<x>mm'"),
    case("x32_ref_not_bsdf.xml", 4, "<ref id=\"ball\">", "refers to a <shape>, which <shape type=\"rectangle\"> cannot contain"),
    case("x33_self_reference.xml", 2, "<bsdf type=\"twosided\" id=\"loop\">", "BSDF 'loop' refers to itself"),
    case_in("x34_nan_mesh.xml", "p09_nan_vertex.ply", 11, "PLY vertex 1", "non-finite vertex position"),
    case("x35_unknown_emitter.xml", 2, "<emitter type=\"envmap\">", "unsupported emitter plugin 'envmap'"),
    case("x36_negative_radius.xml", 3, "<float name=\"radius\" value=\"-2\">", "radius -2 must be positive"),
    case("x37_lines_without_unit.xml", 3, "<spectrum name=\"intensity\" type=\"lines\"", "needs a unit"),
    case("x38_duplicate_param.xml", 4, "<float name=\"radius\" value=\"2\">", "parameter 'radius' given twice"),
    case("x39_old_version.xml", 1, "<scene version=\"0.6.0\">", "predates Mitsuba 2"),
    case("x40_unsupported_sampler.xml", 3, "<sampler type=\"stratified\">", "unsupported sampler plugin 'stratified'"),
    case("x41_negative_film_wavelength.xml", 4, "<string name=\"wavelength\" value=\"-500nm\">", "-500nm"),
    case("x42_irradiancemeter_unknown_shape.xml", 3, "<string name=\"shape\" value=\"right-wal\">", "no shape has id 'right-wal'"),
    case("x43_irradiancemeter_nonplanar.xml", 4, "<string name=\"shape\" value=\"box\">", "x43_irradiancemeter_nonplanar.xml:2 <shape type=\"cube\" id=\"box\">) does not qualify: it is not planar (its triangles do not all face the same way)"),
    case("x44_irradiancemeter_on_sphere.xml", 4, "<sensor type=\"irradiancemeter\">", "x44_irradiancemeter_on_sphere.xml:2 <shape type=\"sphere\" id=\"ball\">) does not qualify: it is not planar"),
    case("x45_irradiancemeter_on_disk.xml", 3, "<sensor type=\"irradiancemeter\">", "x45_irradiancemeter_on_disk.xml:2 <shape type=\"disk\" id=\"spot\">) does not qualify: it does not fill a rectangle"),
    case("x46_irradiancemeter_without_shape.xml", 2, "<sensor type=\"irradiancemeter\">", "a top-level irradiancemeter names the shape it measures on"),
    case("x47_irradiancemeter_shape_is_bsdf.xml", 4, "<string name=\"shape\" value=\"white\">", "'white' is the id of a <bsdf>, not of a <shape>"),
    case("x48_perspective_in_shape.xml", 3, "<sensor type=\"perspective\">", "only an irradiancemeter can be nested inside a <shape>"),
    case("x49_huge_fsd_beam_sigma.xml", 3, "<float name=\"fsd_beam_sigma\" value=\"1e200\">", "fsd_beam_sigma 1e200 must lie in [1, 1e6] wavelengths"),
    case("x50_huge_fsd_search_radius.xml", 3, "<float name=\"fsd_search_radius\" value=\"1000\">", "fsd_search_radius 1000 must lie in [0.1, 1e2] beam sigmas"),
    case("x51_tiny_gaussian_stddev.xml", 5, "<float name=\"stddev\" value=\"1e-200\">", "stddev 1e-200 must be in [0.001, 64] pixels"),
    case("x52_invalid_utf8.xml", 2, "file text", "not valid UTF-8 (byte 34 of the file)"),
    case("p01_bad_magic.ply", 1, "PLY header line 1", "not a PLY file"),
    case("p02_bad_format.ply", 2, "PLY header line 2", "unknown PLY format 'binary_middle_endian'"),
    case("p03_bad_property_type.ply", 4, "PLY header line 4", "unknown property type 'flot'"),
    case("p04_no_end_header.ply", 5, "PLY header line 5", "without 'end_header'"),
    case("p05_too_few_values.ply", 11, "PLY vertex 1", "line ends early"),
    case("p06_bad_number.ply", 9, "PLY vertex 1", "'abc' is not a number"),
    case("p07_index_out_of_range.ply", 13, "PLY face 0", "vertex index 7 out of range (there are 3 vertices)"),
    case("p08_truncated_binary.ply", 0, "PLY binary data (byte offset", "truncated binary data"),
    case("p09_nan_vertex.ply", 11, "PLY vertex 1", "non-finite vertex position"),
    case("p10_extra_data.ply", 11, "PLY data", "data after the last declared element"),
    case("p11_face_two_vertices.ply", 13, "PLY face 0", "face with 2 vertices"),
    case("p12_missing_z.ply", 3, "PLY header line 3", "lacks scalar x, y and z"),
    case("p13_bad_count.ply", 3, "PLY header line 3", "element count 'many'"),
    case("p14_binary_index_out_of_range.ply", 0, "PLY binary face 0", "vertex index 3 out of range"),
    case("o01_bad_index.obj", 5, "OBJ statement 'f'", "vertex index 9 in face corner '9' is out of range"),
    case("o02_unparsable.obj", 2, "OBJ statement 'v'", "'x' is not a number"),
    case("o03_unknown_statement.obj", 2, "OBJ statement 'foo'", "unknown statement"),
    case("o04_zero_index.obj", 4, "OBJ statement 'f'", "vertex index 0"),
    case("o05_face_two.obj", 3, "OBJ statement 'f'", "face with 2 corners"),
    case("o06_nan.obj", 2, "OBJ statement 'v'", "non-finite vertex position"),
    case("o07_bad_corner.obj", 4, "OBJ statement 'f'", "'a' in face corner '1/a' is not an integer index"),
];

fn load(path: &Path) -> babinet::Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("xml") => mitsuba::load_scene(path, &[]).map(|_| ()),
        _ => meshio::load_mesh(path).map(|_| ()),
    }
}

#[test]
fn corpus_is_large_enough_and_fully_tabled() {
    assert!(CASES.len() >= 25);
    let mut on_disk: Vec<String> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    on_disk.sort();
    for f in &on_disk {
        assert!(
            CASES.iter().any(|c| c.file == f),
            "{f} has no expected error in the table"
        );
    }
}

#[test]
fn every_malformed_file_gives_a_located_parse_error() {
    let mut failures = Vec::new();
    for c in CASES {
        let path = dir().join(c.file);
        let result = std::panic::catch_unwind(|| load(&path));
        let Ok(result) = result else {
            failures.push(format!("{}: panicked", c.file));
            continue;
        };
        let err = match result {
            Ok(()) => {
                failures.push(format!("{}: loaded without error", c.file));
                continue;
            }
            Err(e) => e,
        };
        let Error::Parse { location, .. } = &err else {
            failures.push(format!("{}: not a parse error: {err}", c.file));
            continue;
        };
        let msg = err.to_string();
        let file = c.in_file.unwrap_or(c.file);
        let mut ok = location.file.ends_with(file) && msg.contains(file);
        if c.line > 0 {
            ok &= location.line == c.line && msg.contains(&format!("{file}:{}", c.line));
        }
        ok &= location.element.contains(c.element) && msg.contains(c.message);
        if !ok {
            failures.push(format!(
                "{}: expected {file}:{} in '{}' with '{}', got: {msg}",
                c.file, c.line, c.element, c.message
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases wrong:\n{}",
        failures.len(),
        CASES.len(),
        failures.join("\n")
    );
}
