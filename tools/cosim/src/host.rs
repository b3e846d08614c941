//! What the host process provides to FMU binaries that leave symbols to it: shared libraries
//! loaded globally for the rest of the process (`--preload`, `COSIM_PRELOAD`, and libpython
//! for pythonfmu FMUs, [`crate::python`]).

use crate::error::{chain, Error, Result};
use libloading::os::unix::{Library, RTLD_NOW};
use std::path::Path;

/// Loads a shared library with RTLD_GLOBAL for the rest of the process, so that FMU binaries
/// that leave symbols to the host find them: e.g. the FMUs of the PyPI package `pythonfmu`,
/// which need `libpython3.X.so` (`cosim run --preload`, or `COSIM_PRELOAD=a.so:b.so`).
pub fn preload(path: &Path) -> Result<()> {
    use libloading::os::unix::RTLD_GLOBAL;
    // SAFETY: as for an FMU binary; the library is never unloaded.
    let lib = unsafe { Library::open(Some(path), RTLD_NOW | RTLD_GLOBAL) }.map_err(|e| {
        Error::new(
            path.display().to_string(),
            "preload",
            format!("cannot load: {}", chain(&e)),
        )
    })?;
    std::mem::forget(lib);
    Ok(())
}

/// Preloads the libraries listed in `COSIM_PRELOAD` (colon-separated), once per process.
pub fn preload_from_env() -> Result<()> {
    static DONE: std::sync::OnceLock<std::result::Result<(), Error>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        if let Ok(v) = std::env::var("COSIM_PRELOAD") {
            for p in v.split(':').filter(|p| !p.is_empty()) {
                preload(Path::new(p))?;
            }
        }
        Ok(())
    })
    .clone()
}
