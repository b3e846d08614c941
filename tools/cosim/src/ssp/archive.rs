//! The entry points: an `.ssp` archive (unpacked into a temporary folder that lives as long as
//! the description, and that no message names) or a bare `.ssd` file, or SSD text.

use super::sources::Origin;
use super::structure::SystemDescription;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};
use std::sync::Arc;

impl SystemDescription {
    /// Loads an `.ssp` archive or a bare `.ssd` file. `resources` are extra folders in which
    /// sources are looked up by file name.
    pub fn load(path: impl AsRef<Path>, resources: &[PathBuf]) -> Result<SystemDescription> {
        let path = path.as_ref();
        let shown = path.display().to_string();
        let is_ssp = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
        if !is_ssp {
            let text = std::fs::read_to_string(path)
                .map_err(|e| Error::new(&shown, "", format!("cannot read: {e}")))?;
            let base = match path.parent() {
                Some(b) if !b.as_os_str().is_empty() => b.to_path_buf(),
                _ => PathBuf::from("."),
            };
            return Self::parse(&shown, &text, &base, resources, true);
        }
        let f = std::fs::File::open(path)
            .map_err(|e| Error::new(&shown, "", format!("cannot open: {e}")))?;
        let mut z = zip::ZipArchive::new(f)
            .map_err(|e| Error::new(&shown, "", format!("not a zip archive: {e}")))?;
        let dir = tempfile::Builder::new()
            .prefix("cosim-ssp-")
            .tempdir()
            .map_err(|e| Error::new(&shown, "", format!("cannot create a temp dir: {e}")))?;
        z.extract(dir.path())
            .map_err(|e| Error::new(&shown, "", format!("cannot unzip: {e}")))?;
        let file = format!("{shown}/SystemStructure.ssd");
        let text = std::fs::read_to_string(dir.path().join("SystemStructure.ssd"))
            .map_err(|_| Error::new(&shown, "SystemStructure.ssd", "missing from the archive"))?;
        let origin = Origin {
            shown_base: Some(&shown),
            ..Origin::bare(&file, dir.path(), resources, true, true)
        };
        let mut d = Self::parse_in(&origin, &text)?;
        d.archive = Some(shown.clone());
        d._unpacked = Some(Arc::new(dir));
        Ok(d)
    }

    /// Parses SSD text. With `resolve`, component and parameter sources must exist (looked up
    /// relative to `base`, then in `resources`).
    pub fn parse(
        file: &str,
        text: &str,
        base: &Path,
        resources: &[PathBuf],
        resolve: bool,
    ) -> Result<SystemDescription> {
        Self::parse_in(&Origin::bare(file, base, resources, resolve, resolve), text)
    }

    /// Parses SSD text with its parameter sets, the components' sources left unresolved (for
    /// the packer, which takes the FMUs from elsewhere).
    pub(crate) fn parse_for_packing(
        file: &str,
        text: &str,
        base: &Path,
        resources: &[PathBuf],
    ) -> Result<Self> {
        Self::parse_in(&Origin::bare(file, base, resources, false, true), text)
    }
}
