//! Mitsuba 3 XML scene loading.
//!
//! Scenes written for Mitsuba 3 load unmodified where the features overlap, with Mitsuba's
//! conventions (transform order, shape frames, defaults, spectral-mode colour rules); the
//! accepted elements, babinet's extensions and deliberate differences are listed in
//! `docs/scene-format.md`. Loading is strict: unknown plugins, tags and parameters are errors, and
//! every error is an [`Error::Parse`] naming file, line, column and element.
//!
//! Pipeline: `document` reads the XML (includes, `<default>`, `$name`), `loader` walks the
//! tree and instantiates objects through the `registry` of plugin constructors.

mod bsdfs;
mod document;
mod element;
mod emitters;
mod integrators;
mod loader;
mod paths;
mod properties;
mod registry;
mod sensors;
mod shapes;
mod spectra;
mod transforms;
mod values;

use crate::error::{Error, Location, Result};
use crate::scene::SceneDescription;
use std::path::Path;

/// Loads a Mitsuba 3 XML scene file. `defines` are `$name` values (like Mitsuba's `-D name=value`)
/// that override the file's `<default>`s.
pub fn load_scene(path: &Path, defines: &[(String, String)]) -> Result<SceneDescription> {
    let bytes = std::fs::read(path).map_err(|e| {
        Error::parse(
            Location {
                file: path.to_path_buf(),
                element: "scene file".into(),
                ..Default::default()
            },
            format!("cannot read scene file: {e}"),
        )
    })?;
    let text = utf8_text(bytes, path)?;
    load_scene_str(&text, path, defines)
}

/// The text of file `path` (read as `bytes`), or an error at the line and column (in
/// characters) of its first byte that is not UTF-8 — where a text editor can go.
pub(crate) fn utf8_text(bytes: Vec<u8>, path: &Path) -> Result<String> {
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let good = std::str::from_utf8(good).unwrap_or_default();
        Error::parse(
            Location {
                file: path.to_path_buf(),
                line: good.matches('\n').count() as u32 + 1,
                column: good.rsplit('\n').next().unwrap_or("").chars().count() as u32 + 1,
                element: "file text".into(),
            },
            format!("not valid UTF-8 (byte {} of the file)", good.len()),
        )
    })
}

/// Loads a scene from XML text as if it were the file `virtual_path`: relative file names resolve
/// against its directory and errors name it.
pub fn load_scene_str(
    xml: &str,
    virtual_path: &Path,
    defines: &[(String, String)],
) -> Result<SceneDescription> {
    let resolver = paths::Resolver::new(virtual_path);
    let root = document::Preprocessor::new(defines, &resolver).scene(xml, virtual_path)?;
    let loader = loader::Loader::new(resolver.clone(), &root)?;
    let mut desc = loader.load(&root)?;
    desc.source = virtual_path.to_path_buf();
    Ok(desc)
}
