//! The owned XML tree the loader works on: includes spliced in, `<default>`s consumed and `$name`
//! references substituted, each element remembering its file and position for error messages.

use crate::error::{Error, Location, Result};
use std::path::PathBuf;
use std::rc::Rc;

#[derive(Debug, Clone)]
pub(crate) struct Element {
    pub tag: String,
    /// Attributes in document order, after `$name` substitution.
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub file: Rc<PathBuf>,
    /// 1-based.
    pub line: u32,
    /// 1-based.
    pub column: u32,
}

/// Longest attribute value quoted in an element description before it is shortened.
const MAX_QUOTED_VALUE: usize = 40;

impl Element {
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    /// `<tag a="v" …>` as written (long values shortened), to name the element in errors.
    pub fn describe(&self) -> String {
        let mut s = format!("<{}", self.tag);
        for (k, v) in &self.attrs {
            if v.chars().count() > MAX_QUOTED_VALUE {
                let short: String = v.chars().take(MAX_QUOTED_VALUE).collect();
                s += &format!(" {k}=\"{short}…\"");
            } else {
                s += &format!(" {k}=\"{v}\"");
            }
        }
        s + ">"
    }

    pub fn location(&self) -> Location {
        Location {
            file: (*self.file).clone(),
            line: self.line,
            column: self.column,
            element: self.describe(),
        }
    }

    pub fn err(&self, message: impl Into<String>) -> Error {
        Error::parse(self.location(), message)
    }

    /// Errors on any attribute outside `allowed` and on a missing one from `required`.
    pub fn check_attrs(&self, allowed: &[&str], required: &[&str]) -> Result<()> {
        if let Some((k, _)) = self
            .attrs
            .iter()
            .find(|(k, _)| !allowed.contains(&k.as_str()))
        {
            return Err(self.err(format!(
                "unexpected attribute '{k}' (allowed here: {})",
                allowed.join(", ")
            )));
        }
        for r in required {
            self.required(r)?;
        }
        Ok(())
    }

    /// Attaches this element's location to a value-parsing error.
    pub fn ok<T>(&self, r: std::result::Result<T, String>) -> Result<T> {
        r.map_err(|m| self.err(m))
    }

    pub fn required(&self, name: &str) -> Result<&str> {
        self.attr(name)
            .ok_or_else(|| self.err(format!("missing attribute '{name}'")))
    }

    /// The plugin type (`type` attribute), required on object elements.
    pub fn plugin_type(&self) -> Result<&str> {
        self.required("type")
    }
}
