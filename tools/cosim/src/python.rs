//! FMUs made with the PyPI package pythonfmu: their binary embeds a Python interpreter but
//! leaves `libpython3.X.so` to the host. `cosim` recognises such an FMU (its
//! `resources/slavemodule.txt`, or `generationTool="PythonFMU …"`) and, before loading its
//! binary, loads libpython itself (globally, once per process), taken from the first Python
//! that answers among:
//!
//! 1. `$COSIM_PYTHON` (an interpreter);
//! 2. `$VIRTUAL_ENV/bin/python` (an activated virtual environment);
//! 3. `.venv/bin/python` in the current directory or an ancestor of it, then of the `cosim`
//!    executable (the project's environment, `tools/setup.sh`);
//! 4. `python3` on `PATH`.
//!
//! The interpreter names its shared libpython (`sysconfig` LIBDIR/LDLIBRARY) and its
//! site-packages; the latter are put on `PYTHONPATH` (when it is unset) so that the embedded
//! interpreter imports what the FMU's script imports from that environment. `--preload` and
//! `COSIM_PRELOAD` still come first: a libpython loaded by them is used as is.

use crate::error::{Error, Result};
use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
use model_description::ModelDescription;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// Whether the unpacked FMU in `dir` was made by pythonfmu.
#[must_use]
pub fn is_pythonfmu(dir: &Path, md: &ModelDescription) -> bool {
    dir.join("resources/slavemodule.txt").is_file()
        || md
            .generation_tool
            .as_deref()
            .is_some_and(|t| t.starts_with("PythonFMU"))
}

/// Makes a pythonfmu binary reset its interpreter state at exit *before* the C++ static
/// destructors run. pythonfmu 0.7's library is never unloaded (its `STB_GNU_UNIQUE` C++
/// symbols make it NODELETE) and resets a static `shared_ptr<PyState>` from a destructor
/// function in `_dl_fini`, after `__run_exit_handlers` destroyed it: a reference-count
/// decrement in freed heap memory that can corrupt the heap of the process on its way out
/// (valgrind: "Invalid read ... at finalizePythonInterpreter ... free'd").
///
/// Exit handlers run in the reverse order of their registration, so one registered now, after
/// the library's static constructors registered its destructors, runs first: it calls the
/// library's own exported `finalizePythonInterpreter()` while the state is alive (finalizing
/// the interpreter the library started, at exit as pythonfmu intends), and the later resets
/// find an empty pointer. The library is opened once more and never closed, so the function
/// stays mapped whatever the importer's handle does. A binary without the function is left
/// as it is.
pub fn reset_py_state_at_exit(so: &Path) {
    // SAFETY: loading an FMU binary that is already loaded: its initialisers ran already.
    let Ok(lib) = (unsafe { Library::open(Some(so), RTLD_NOW | RTLD_LOCAL) }) else {
        return;
    };
    // SAFETY: pythonfmu's `extern "C" void finalizePythonInterpreter(void)`.
    let reset = match unsafe { lib.get::<unsafe extern "C" fn()>(b"finalizePythonInterpreter\0") } {
        Ok(f) => *f,
        Err(_) => return,
    };
    std::mem::forget(lib);
    let mut pending = PENDING_RESETS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    pending.push(reset);
    // SAFETY: a plain C function registered with the C library.
    unsafe { libc::atexit(run_last_reset) };
}

/// The resets [`reset_py_state_at_exit`] registered, in registration order.
static PENDING_RESETS: std::sync::Mutex<Vec<unsafe extern "C" fn()>> =
    std::sync::Mutex::new(Vec::new());

/// One exit handler per registration: handlers run last-registered first, so each takes the
/// last reset still pending (the one registered with it).
extern "C" fn run_last_reset() {
    let reset = PENDING_RESETS.lock().ok().and_then(|mut v| v.pop());
    if let Some(reset) = reset {
        // SAFETY: the library is kept loaded (its handle was forgotten); no instance is alive
        // at exit, and each held its own reference to the state anyway.
        unsafe { reset() };
    }
}

/// What a Python interpreter says about itself.
#[derive(Debug, Clone)]
pub struct PythonEnv {
    /// The interpreter asked.
    pub python: PathBuf,
    /// Its shared libpython.
    pub libpython: PathBuf,
    /// Its site-packages folders, `:`-separated.
    pub site_packages: String,
}

const ASK: &str = "import os, site, sysconfig\n\
v = sysconfig.get_config_var\n\
print(os.path.join(v('LIBDIR') or '', v('LDLIBRARY') or ''))\n\
print(os.pathsep.join(site.getsitepackages()))";

fn ask(python: &Path) -> Option<PythonEnv> {
    let out = Command::new(python).args(["-c", ASK]).output().ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8(out.stdout).ok()?;
    let mut lines = text.lines();
    let libpython = PathBuf::from(lines.next()?.trim());
    let site_packages = lines.next().unwrap_or("").trim().to_string();
    let shared = libpython
        .file_name()
        .is_some_and(|n| n.to_string_lossy().contains(".so"));
    (shared && libpython.is_file()).then(|| PythonEnv {
        python: python.to_path_buf(),
        libpython,
        site_packages,
    })
}

/// The interpreters tried, in order (see the module doc).
#[must_use]
pub fn candidates() -> Vec<PathBuf> {
    let mut c = Vec::new();
    if let Some(p) = std::env::var_os("COSIM_PYTHON") {
        c.push(PathBuf::from(p));
    }
    if let Some(v) = std::env::var_os("VIRTUAL_ENV") {
        c.push(Path::new(&v).join("bin/python"));
    }
    let mut starts = Vec::new();
    if let Ok(d) = std::env::current_dir() {
        starts.push(d);
    }
    if let Ok(e) = std::env::current_exe() {
        starts.push(e);
    }
    for s in &starts {
        if let Some(p) = s
            .ancestors()
            .map(|a| a.join(".venv/bin/python"))
            .find(|p| p.is_file())
        {
            c.push(p);
        }
    }
    c.push(PathBuf::from("python3"));
    c
}

/// The first candidate interpreter with a shared libpython.
#[must_use]
pub fn find() -> Option<PythonEnv> {
    candidates().iter().find_map(|p| ask(p))
}

fn libpython_loaded() -> bool {
    // A libpython preloaded globally (or linked in) exposes Py_IsInitialized to dlsym.
    // SAFETY: dlopen(NULL) is the running program; the symbol is only looked up.
    let this = libloading::os::unix::Library::this();
    unsafe { this.get::<unsafe extern "C" fn() -> i32>(b"Py_IsInitialized") }.is_ok()
}

/// Loads libpython for a pythonfmu FMU, once per process; a no-op when it is loaded already.
/// When no interpreter is found, nothing happens: loading the FMU's binary then fails with
/// the hint to `--preload` it.
pub fn preload_libpython() -> Result<()> {
    static DONE: OnceLock<std::result::Result<(), Error>> = OnceLock::new();
    DONE.get_or_init(|| {
        if libpython_loaded() {
            return Ok(());
        }
        let Some(env) = find() else { return Ok(()) };
        if std::env::var_os("PYTHONPATH").is_none() && !env.site_packages.is_empty() {
            // Before any FMU thread starts: the embedded interpreter reads it at its start.
            std::env::set_var("PYTHONPATH", &env.site_packages);
        }
        crate::host::preload(&env.libpython)
    })
    .clone()
}
