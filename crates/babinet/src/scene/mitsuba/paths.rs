//! Resolving relative file names (meshes, spectra, includes).
//!
//! Mitsuba resolves them against the directory of the top-level scene file (its file resolver),
//! also from inside included files. babinet does the same and, when the file is not found there,
//! falls back to the directory of the XML file that names it — so an included file can refer to
//! its own neighbours.

use std::path::{Path, PathBuf};

#[derive(Debug, Clone)]
pub(crate) struct Resolver {
    scene_dir: PathBuf,
}

impl Resolver {
    pub fn new(scene_file: &Path) -> Self {
        Resolver {
            scene_dir: scene_file
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default(),
        }
    }

    /// The path to use for `name` written in `from_file`; the scene-directory candidate when no
    /// candidate exists (so errors name the primary location).
    pub fn resolve(&self, name: &str, from_file: &Path) -> PathBuf {
        let p = Path::new(name);
        if p.is_absolute() {
            return p.to_path_buf();
        }
        let primary = self.scene_dir.join(p);
        if primary.exists() {
            return primary;
        }
        let local = from_file.parent().map(|d| d.join(p));
        match local {
            Some(l) if l.exists() => l,
            _ => primary,
        }
    }
}
