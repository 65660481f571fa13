//! Reading scene XML into an [`Element`] tree: well-formedness, the `<scene version>` root,
//! `<default>` and `$name` substitution, and recursive `<include>` with cycle detection — the
//! preprocessing half of Mitsuba 3's `src/core/xml.cpp`, whose conventions it follows:
//!
//! * defines passed by the caller win over `<default>`s; of several `<default>`s for one name the
//!   first wins;
//! * substitution applies to every attribute value, longest parameter name first, and a `$` left
//!   over afterwards is an error (an undefined parameter);
//! * an included file's `<scene>` root is dissolved into the including element; any other root is
//!   inserted as one element.

use super::element::Element;
use super::paths::Resolver;
use crate::error::{Error, Location, Result};
use std::path::{Path, PathBuf};
use std::rc::Rc;

/// Deepest `<include>` nesting accepted (Mitsuba 3's `MI_XML_INCLUDE_MAX_RECURSION`).
const MAX_INCLUDE_DEPTH: usize = 15;
/// Deepest element nesting accepted (a Mitsuba scene nests a handful of levels; the tree is
/// converted, checked and dropped recursively, so an unbounded depth would overflow the stack).
pub(crate) const MAX_ELEMENT_DEPTH: usize = 256;

/// Oldest scene-format version accepted: Mitsuba 2 renamed parameters (camelCase → snake_case)
/// and babinet does not replay Mitsuba's in-memory upgrade of older files.
const MIN_VERSION: (u32, u32, u32) = (2, 0, 0);

pub(crate) struct Preprocessor<'r> {
    params: Vec<(String, String)>,
    /// Per command-line define (the first entries of `params`): whether the scene declared it
    /// (`<default>`) or used it (`$name`). One that is neither is a typo (`-D rez=8`), which
    /// would otherwise render silently with the scene's own value.
    defines_used: Vec<bool>,
    /// Names of the scene's `<default>`s, in document order (for the message of an unused
    /// define).
    declared: Vec<String>,
    include_stack: Vec<PathBuf>,
    resolver: &'r Resolver,
    /// Elements open above the one being converted (across includes).
    depth: usize,
}

impl<'r> Preprocessor<'r> {
    pub fn new(defines: &[(String, String)], resolver: &'r Resolver) -> Self {
        // A name defined twice: the later value wins, as on a command line.
        let mut params: Vec<(String, String)> = Vec::new();
        for (k, v) in defines {
            match params.iter_mut().find(|(name, _)| name == k) {
                Some(p) => p.1 = v.clone(),
                None => params.push((k.clone(), v.clone())),
            }
        }
        Preprocessor {
            defines_used: vec![false; params.len()],
            declared: Vec::new(),
            params,
            include_stack: Vec::new(),
            resolver,
            depth: 0,
        }
    }

    /// Parses the top-level scene text into its `<scene>` element.
    pub fn scene(&mut self, text: &str, file: &Path) -> Result<Element> {
        self.include_stack.push(file.to_path_buf());
        let mut roots = self.document(text, file, true)?;
        self.include_stack.pop();
        if let Some(i) = self.defines_used.iter().position(|&used| !used) {
            // The scene's parameters: its <default>s and the defines it used without one.
            let mut declared: Vec<&str> = self.declared.iter().map(String::as_str).collect();
            for (j, (k, _)) in self.params[..self.defines_used.len()].iter().enumerate() {
                if self.defines_used[j] && !declared.contains(&k.as_str()) {
                    declared.push(k);
                }
            }
            return Err(Error::parse(
                Location {
                    file: file.into(),
                    element: "scene parameters".into(),
                    ..Default::default()
                },
                format!(
                    "the scene has no parameter '{}' (no <default name=\"{0}\"> and no ${0}); \
                     its parameters: {}",
                    self.params[i].0,
                    if declared.is_empty() {
                        "none".to_string()
                    } else {
                        declared.join(", ")
                    }
                ),
            ));
        }
        match roots.pop() {
            Some(root) if roots.is_empty() && root.tag == "scene" => Ok(root),
            _ => Err(Error::parse(
                Location {
                    file: file.into(),
                    line: 1,
                    column: 1,
                    element: "document root".into(),
                },
                "the root element must be <scene version=\"…\">",
            )),
        }
    }

    /// Parses one document; for `top_level` returns the root itself, else (an include) the root's
    /// children when it is a `<scene>`.
    fn document(&mut self, text: &str, file: &Path, top_level: bool) -> Result<Vec<Element>> {
        let options = roxmltree::ParsingOptions {
            allow_dtd: false,
            ..Default::default()
        };
        let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
            let pos = e.pos();
            Error::parse(
                Location {
                    file: file.into(),
                    line: pos.row,
                    column: pos.col,
                    element: "XML".into(),
                },
                format!("malformed XML: {e}"),
            )
        })?;
        let file_rc = Rc::new(file.to_path_buf());
        let root = doc.root_element();
        let is_scene = root.tag_name().name() == "scene";
        if top_level && !is_scene {
            let pos = text_pos(&doc, root.range().start);
            return Err(Error::parse(
                Location {
                    file: file.into(),
                    line: pos.row,
                    column: pos.col,
                    element: format!("<{}>", root.tag_name().name()),
                },
                "the root element must be <scene version=\"…\">",
            ));
        }
        let converted = self.convert(&doc, root, &file_rc)?;
        let mut out = Vec::new();
        for el in converted {
            if is_scene {
                check_version(&el, top_level)?;
            }
            if is_scene && !top_level {
                out.extend(el.children);
            } else {
                out.push(el);
            }
        }
        Ok(out)
    }

    /// Converts `node` (an element) and its subtree; `<default>` yields nothing, `<include>` the
    /// included elements.
    fn convert(
        &mut self,
        doc: &roxmltree::Document,
        node: roxmltree::Node,
        file: &Rc<PathBuf>,
    ) -> Result<Vec<Element>> {
        let pos = text_pos(doc, node.range().start);
        let mut el = Element {
            tag: node.tag_name().name().to_string(),
            attrs: Vec::new(),
            children: Vec::new(),
            file: file.clone(),
            line: pos.row,
            column: pos.col,
        };
        if node.tag_name().namespace().is_some() {
            return Err(el.err("XML namespaces are not part of the Mitsuba scene format"));
        }
        if self.depth >= MAX_ELEMENT_DEPTH {
            return Err(el.err(format!(
                "elements nested deeper than {MAX_ELEMENT_DEPTH} levels"
            )));
        }
        for a in node.attributes() {
            el.attrs.push((a.name().to_string(), a.value().to_string()));
        }
        for i in 0..el.attrs.len() {
            let v = self.substitute(&el.attrs[i].1).map_err(|m| el.err(m))?;
            el.attrs[i].1 = v;
        }
        match el.tag.as_str() {
            "default" => {
                el.check_attrs(&["name", "value"], &["name", "value"])?;
                let name = el.required("name")?.to_string();
                if name.is_empty() {
                    return Err(el.err("<default> needs a non-empty name"));
                }
                if !self.declared.contains(&name) {
                    self.declared.push(name.clone());
                }
                match self.params.iter().position(|(k, _)| *k == name) {
                    Some(i) if i < self.defines_used.len() => self.defines_used[i] = true,
                    Some(_) => {}
                    None => self.params.push((name, el.required("value")?.to_string())),
                }
                if node.children().any(|c| c.is_element()) {
                    return Err(el.err("<default> cannot have children"));
                }
                return Ok(Vec::new());
            }
            "include" => {
                el.check_attrs(&["filename"], &["filename"])?;
                return self.include(&el);
            }
            _ => {}
        }
        for child in node.children() {
            match child.node_type() {
                roxmltree::NodeType::Element => {
                    self.depth += 1;
                    let converted = self.convert(doc, child, file);
                    self.depth -= 1;
                    el.children.extend(converted?);
                }
                roxmltree::NodeType::Text => {
                    let t = child.text().unwrap_or("");
                    if !t.trim().is_empty() {
                        // Point at the first non-blank character, not at the preceding newline.
                        let p =
                            text_pos(doc, child.range().start + (t.len() - t.trim_start().len()));
                        return Err(Error::parse(
                            Location {
                                file: (**file).clone(),
                                line: p.row,
                                column: p.col,
                                element: el.describe(),
                            },
                            format!(
                                "unexpected text '{}' (values go in attributes)",
                                t.trim().chars().take(30).collect::<String>()
                            ),
                        ));
                    }
                }
                _ => {}
            }
        }
        Ok(vec![el])
    }

    fn include(&mut self, el: &Element) -> Result<Vec<Element>> {
        let name = el.required("filename")?;
        let path = self.resolver.resolve(name, &el.file);
        if self.include_stack.len() > MAX_INCLUDE_DEPTH {
            return Err(el.err(format!(
                "<include> nested deeper than {MAX_INCLUDE_DEPTH} levels"
            )));
        }
        let canonical = path.canonicalize().unwrap_or_else(|_| path.clone());
        let chain = || {
            let mut names: Vec<String> = self
                .include_stack
                .iter()
                .map(|p| p.display().to_string())
                .collect();
            names.push(path.display().to_string());
            names.join(" → ")
        };
        if self
            .include_stack
            .iter()
            .any(|p| p.canonicalize().unwrap_or_else(|_| p.clone()) == canonical)
        {
            return Err(el.err(format!("<include> cycle: {}", chain())));
        }
        let bytes = std::fs::read(&path).map_err(|e| {
            el.err(format!(
                "cannot read included file '{}': {e}",
                path.display()
            ))
        })?;
        let text = super::utf8_text(bytes, &path)?;
        self.include_stack.push(path.clone());
        let result = self.document(&text, &path, false);
        self.include_stack.pop();
        result
    }

    fn substitute(&mut self, value: &str) -> Result<String, String> {
        if !value.contains('$') {
            return Ok(value.to_string());
        }
        let mut params: Vec<(usize, &(String, String))> = self.params.iter().enumerate().collect();
        params.sort_by_key(|(_, (k, _))| std::cmp::Reverse(k.len()));
        let mut out = value.to_string();
        for (i, (k, v)) in params {
            let key = format!("${k}");
            if out.contains(&key) {
                out = out.replace(&key, v);
                if let Some(used) = self.defines_used.get_mut(i) {
                    *used = true;
                }
            }
        }
        if out.contains('$') {
            return Err(format!(
                "undefined parameter in '{value}': give it a <default name=\"…\" value=\"…\"/> or define it on the command line"
            ));
        }
        Ok(out)
    }
}

/// Checks the `version` attribute ("major.minor.patch"); mandatory on the top-level scene.
fn check_version(scene: &Element, required: bool) -> Result<()> {
    let Some(v) = scene.attr("version") else {
        return if required {
            Err(scene.err("missing attribute 'version' (e.g. version=\"3.0.0\")"))
        } else {
            Ok(())
        };
    };
    let parts: Vec<Option<u32>> = v.split('.').map(|p| p.trim().parse().ok()).collect();
    let [Some(a), Some(b), Some(c)] = parts.as_slice() else {
        return Err(scene.err(format!(
            "could not parse version number '{v}' (expected major.minor.patch)"
        )));
    };
    if (*a, *b, *c) < MIN_VERSION {
        return Err(scene.err(format!(
            "scene version {v} predates Mitsuba 2's parameter names; upgrade the file (e.g. by loading and saving it with Mitsuba 3)"
        )));
    }
    Ok(())
}

/// Line/column of byte `offset`, snapped back to a character boundary (roxmltree's `text_pos_at`
/// slices the text there).
fn text_pos(doc: &roxmltree::Document, offset: usize) -> roxmltree::TextPos {
    let text = doc.input_text();
    let mut at = offset.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    doc.text_pos_at(at)
}
