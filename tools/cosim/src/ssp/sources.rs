//! Where an SSD's sources are found (the lookup rules of [`super`]) and how messages name
//! the files found.

use crate::error::Error;
use std::path::{Path, PathBuf};

/// Looks a source up by the rules in the module documentation.
#[must_use]
pub fn resolve_source(base: &Path, source: &str, resources: &[PathBuf]) -> Option<PathBuf> {
    let s = source
        .strip_prefix("file://")
        .or_else(|| source.strip_prefix("file:"))
        .unwrap_or(source);
    let p = Path::new(s);
    if p.is_absolute() {
        return p.is_file().then(|| p.to_path_buf());
    }
    let direct = base.join(p);
    if direct.is_file() {
        return Some(direct);
    }
    let fname = p.file_name()?;
    let b = base.join(fname);
    if b.is_file() {
        return Some(b);
    }
    for r in resources {
        let c = r.join(fname);
        if c.is_file() {
            return Some(c);
        }
    }
    None
}

/// Where an SSD's text comes from and how its sources are found.
pub(super) struct Origin<'a> {
    /// The SSD as messages name it.
    pub(super) file: &'a str,
    /// Folder the sources are resolved against.
    pub(super) base: &'a Path,
    /// How messages name `base`: an archive's path (its members live in a temporary folder that
    /// no message shows); `None`: `base` itself.
    pub(super) shown_base: Option<&'a str>,
    pub(super) resources: &'a [PathBuf],
    pub(super) resolve_components: bool,
    pub(super) resolve_parameters: bool,
}

impl Origin<'_> {
    /// A resolved file as messages name it: inside an archive `X.ssp/resources/a.ssv`.
    pub(super) fn show(&self, p: &Path) -> String {
        match (self.shown_base, p.strip_prefix(self.base)) {
            (Some(b), Ok(rel)) => format!("{b}/{}", rel.display()),
            _ => p.display().to_string(),
        }
    }

    /// Where a source is looked up, for "not found" messages: the system's folder, then each
    /// `--resources` folder.
    pub(super) fn looked_in(&self) -> String {
        let mut s = format!(
            "looked in {}",
            self.shown_base
                .map(str::to_string)
                .unwrap_or_else(|| self.base.display().to_string())
        );
        for r in self.resources {
            s.push_str(&format!(", {}", r.display()));
        }
        if self.resources.is_empty() {
            s.push_str("; add a folder with --resources DIR");
        }
        s
    }

    pub(super) fn err(&self, element: impl Into<String>, problem: impl Into<String>) -> Error {
        Error::new(self.file, element, problem)
    }
}

impl<'a> Origin<'a> {
    /// An SSD read where it lies (messages name `base` as it is).
    pub(super) fn bare(
        file: &'a str,
        base: &'a Path,
        resources: &'a [PathBuf],
        resolve_components: bool,
        resolve_parameters: bool,
    ) -> Origin<'a> {
        Origin {
            file,
            base,
            shown_base: None,
            resources,
            resolve_components,
            resolve_parameters,
        }
    }
}
