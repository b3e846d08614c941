//! Loading FMI 2.0 / 3.0 Co-Simulation FMUs: unzip into a temporary directory, parse the model
//! description with the project's parser, `dlopen` the Linux binary and resolve its functions;
//! instances with typed, allocation-free get/set/doStep calls.

use crate::description::parse_description;
use crate::error::{chain, io_err, Error, Result};
use crate::ffi::*;
use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
use model_description::{Causality, FmiVersion, ModelDescription, ScalarVariable};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::{Arc, Mutex};

pub use crate::description::{Description, ValueKind};
pub use crate::host::{preload, preload_from_env};

/// FMI status codes (same numbering in 2.0 and 3.0).
pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

/// Whether an error is an FMU's fmiDiscard (a step it could not take in one piece; error
/// control retries it shorter).
#[must_use]
pub fn is_discard(e: &Error) -> bool {
    e.problem.starts_with("returned Discard")
}

fn status_name(s: c_int) -> &'static str {
    match s {
        OK => "OK",
        WARNING => "Warning",
        DISCARD => "Discard",
        ERROR => "Error",
        FATAL => "Fatal",
        5 => "Pending",
        _ => "an unknown status",
    }
}

struct Fmi2Api {
    instantiate: fmi2InstantiateTYPE,
    free_instance: fmi2FreeInstanceTYPE,
    set_debug_logging: fmi2SetDebugLoggingTYPE,
    setup_experiment: fmi2SetupExperimentTYPE,
    enter_initialization_mode: fmi2ComponentFnTYPE,
    exit_initialization_mode: fmi2ComponentFnTYPE,
    terminate: fmi2ComponentFnTYPE,
    reset: fmi2ComponentFnTYPE,
    get_real: fmi2GetRealTYPE,
    get_integer: fmi2GetIntegerTYPE,
    get_boolean: fmi2GetBooleanTYPE,
    get_string: fmi2GetStringTYPE,
    set_real: fmi2SetRealTYPE,
    set_integer: fmi2SetIntegerTYPE,
    set_boolean: fmi2SetBooleanTYPE,
    set_string: fmi2SetStringTYPE,
    do_step: fmi2DoStepTYPE,
    get_boolean_status: Option<fmi2GetBooleanStatusTYPE>,
    get_fmu_state: Option<fmi2GetFMUstateTYPE>,
    set_fmu_state: Option<fmi2SetFMUstateTYPE>,
    free_fmu_state: Option<fmi2FreeFMUstateTYPE>,
}

struct Fmi3Api {
    instantiate: fmi3InstantiateCoSimulationTYPE,
    free_instance: fmi3FreeInstanceTYPE,
    set_debug_logging: fmi3SetDebugLoggingTYPE,
    enter_initialization_mode: fmi3EnterInitializationModeTYPE,
    exit_initialization_mode: fmi3InstanceFnTYPE,
    /// Resolved when exported; not called (instances run with eventModeUsed = false, where
    /// fmi3ExitInitializationMode enters Step Mode directly).
    #[allow(dead_code)]
    enter_step_mode: Option<fmi3InstanceFnTYPE>,
    terminate: fmi3InstanceFnTYPE,
    reset: fmi3InstanceFnTYPE,
    get_float64: fmi3GetFloat64TYPE,
    get_int32: fmi3GetInt32TYPE,
    get_boolean: fmi3GetBooleanTYPE,
    get_string: fmi3GetStringTYPE,
    set_float64: fmi3SetFloat64TYPE,
    set_int32: fmi3SetInt32TYPE,
    set_boolean: fmi3SetBooleanTYPE,
    set_string: fmi3SetStringTYPE,
    do_step: fmi3DoStepTYPE,
    get_fmu_state: Option<fmi3GetFMUStateTYPE>,
    set_fmu_state: Option<fmi3SetFMUStateTYPE>,
    free_fmu_state: Option<fmi3FreeFMUStateTYPE>,
}

enum Api {
    V2(Fmi2Api),
    V3(Fmi3Api),
}

/// A loaded FMU: its unpacked files (removed on drop), model description and binary.
pub struct Fmu {
    /// The `.fmu` as given, for messages.
    pub file: String,
    pub md: ModelDescription,
    pub version: FmiVersion,
    pub model_identifier: String,
    api: Api,
    // Field order matters: the library is unloaded before the directory is removed.
    _lib: Library,
    dir: tempfile::TempDir,
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // The folder goes with the fields that follow; the signal handler must not race it.
        crate::cleanup::unregister(self.dir.path());
    }
}

impl Fmu {
    /// Unzips, parses and loads an FMU. Errors name the file, the element (a model-description
    /// location, the binary's path or a function name) and the problem.
    pub fn load(path: impl AsRef<Path>) -> Result<Arc<Fmu>> {
        let path = path.as_ref();
        Self::load_as(path, path.display().to_string())
    }

    /// As [`Fmu::load`], with the FMU named `file` in every message (load errors and the
    /// errors of its instances): a system names its FMUs by archive and component, not by the
    /// temporary folder it unpacked them into.
    pub fn load_as(path: impl AsRef<Path>, file: String) -> Result<Arc<Fmu>> {
        let path = path.as_ref();
        let f = std::fs::File::open(path).map_err(|e| io_err(&file, "", "cannot open", e))?;
        let mut zip =
            zip::ZipArchive::new(f).map_err(|e| io_err(&file, "", "not a zip archive", e))?;
        let dir = tempfile::Builder::new()
            .prefix("cosim-fmu-")
            .tempdir()
            .map_err(|e| io_err(&file, "", "cannot create a temporary directory", e))?;
        crate::cleanup::register(dir.path());
        if let Err(e) = zip.extract(dir.path()) {
            crate::cleanup::unregister(dir.path());
            return Err(io_err(&file, "", "cannot unzip", e));
        }
        let path = dir.path().to_path_buf();
        let fmu = Self::from_dir(file, dir);
        if fmu.is_err() {
            crate::cleanup::unregister(&path);
        }
        fmu
    }

    fn from_dir(file: String, dir: tempfile::TempDir) -> Result<Arc<Fmu>> {
        let md_path = dir.path().join("modelDescription.xml");
        if !md_path.is_file() {
            return Err(Error::new(
                &file,
                "modelDescription.xml",
                "missing from the archive",
            ));
        }
        let xml = std::fs::read_to_string(&md_path)
            .map_err(|e| io_err(&file, "modelDescription.xml", "cannot read", e))?;
        let (md, version) = parse_description(&file, &xml)?;
        let Some(cs) = &md.co_simulation else {
            unreachable!("parse_description checks the Co-Simulation interface")
        };
        let model_identifier = cs.model_identifier.clone();
        let platform = version.linux_platform();
        let rel = format!("binaries/{platform}/{model_identifier}.so");
        let so = dir.path().join(&rel);
        if !so.is_file() {
            let present: Vec<String> = std::fs::read_dir(dir.path().join("binaries"))
                .map(|rd| {
                    rd.flatten()
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default();
            let mut present = present;
            present.sort();
            return Err(Error::new(
                &file,
                &rel,
                format!(
                    "missing binary: the FMU has no shared library for 64-bit Linux ({})",
                    if present.is_empty() {
                        "no binaries/ folder at all".to_string()
                    } else {
                        format!("platforms present: {}", present.join(", "))
                    }
                ),
            ));
        }
        // The resources folder is passed to the FMU in any case: create it when absent.
        let _ = std::fs::create_dir_all(dir.path().join("resources"));
        preload_from_env()?;
        let pythonfmu = crate::python::is_pythonfmu(dir.path(), &md);
        if pythonfmu {
            crate::python::preload_libpython()?;
        }
        // SAFETY: loading a library runs its initialisers; that is what an FMU importer does.
        let lib = unsafe { Library::open(Some(&so), RTLD_NOW | RTLD_LOCAL) }.map_err(|e| {
            let text = chain(&e);
            let hint = if text.contains("undefined symbol: Py")
                || text.contains("undefined symbol: _Py")
            {
                " (the binary expects the host to provide libpython, as pythonfmu FMUs do, and \
                 no Python with a shared libpython was found: set COSIM_PYTHON to one, or run \
                 with --preload /path/to/libpython3.X.so or COSIM_PRELOAD)"
            } else {
                ""
            };
            Error::new(
                &file,
                &rel,
                format!("cannot load the shared library: {text}{hint}"),
            )
        })?;
        if pythonfmu {
            crate::python::reset_py_state_at_exit(&so);
        }
        let api = match version {
            FmiVersion::Fmi2 => Api::V2(resolve2(&lib, &file, &rel, cs.can_get_and_set_fmu_state)?),
            FmiVersion::Fmi3 => Api::V3(resolve3(&lib, &file, &rel, cs.can_get_and_set_fmu_state)?),
        };
        Ok(Arc::new(Fmu {
            file,
            md,
            version,
            model_identifier,
            api,
            _lib: lib,
            dir,
        }))
    }

    /// The directory the FMU was unpacked into.
    #[must_use]
    pub fn dir(&self) -> &Path {
        self.dir.path()
    }

    /// The FMU's `resources/` folder inside the unpacked directory.
    #[must_use]
    pub fn resources_dir(&self) -> PathBuf {
        self.dir.path().join("resources")
    }

    #[must_use]
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.md.variable(name)
    }

    /// Whether the model description allows getting and setting the FMU state.
    #[must_use]
    pub fn can_get_and_set_state(&self) -> bool {
        self.md
            .co_simulation
            .as_ref()
            .is_some_and(|c| c.can_get_and_set_fmu_state)
    }

    /// The declared unit of a variable (its own or its declared type's).
    #[must_use]
    pub fn unit_of(&self, v: &ScalarVariable) -> Option<String> {
        crate::description::unit_of(&self.md, v)
    }

    /// Inputs of the model, in model-description order.
    pub fn inputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.md
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
    }

    /// Outputs of the model, in model-description order.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.md
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// Whether output `out` depends directly on input `inp` (direct feedthrough). An output
    /// missing from ModelStructure/Outputs, or listed without `dependencies`, depends on all
    /// inputs.
    #[must_use]
    pub fn output_depends_on(&self, out: u32, inp: u32) -> bool {
        match self.md.output_unknown(out) {
            None => true,
            Some(u) => u.depends_on(inp),
        }
    }
}

type Sym<'a, T> = std::result::Result<libloading::os::unix::Symbol<T>, libloading::Error>;

fn req<T: Copy>(lib: &Library, file: &str, rel: &str, name: &str) -> Result<T> {
    // SAFETY: the symbol is declared with the type the standard header gives it.
    let s: Sym<T> = unsafe { lib.get::<T>(name) };
    match s {
        Ok(s) => Ok(*s),
        Err(_) => Err(Error::new(
            file,
            rel,
            format!("missing function: {name} is not exported by the binary"),
        )),
    }
}

fn opt<T: Copy>(lib: &Library, name: &str) -> Option<T> {
    // SAFETY: as in `req`.
    let s: Sym<T> = unsafe { lib.get::<T>(name) };
    s.ok().map(|s| *s)
}

fn state_fns<T: Copy>(
    lib: &Library,
    file: &str,
    rel: &str,
    name: &str,
    required: bool,
) -> Result<Option<T>> {
    if required {
        req(lib, file, rel, name).map(Some)
    } else {
        Ok(opt(lib, name))
    }
}

fn resolve2(lib: &Library, file: &str, rel: &str, state: bool) -> Result<Fmi2Api> {
    Ok(Fmi2Api {
        instantiate: req(lib, file, rel, "fmi2Instantiate")?,
        free_instance: req(lib, file, rel, "fmi2FreeInstance")?,
        set_debug_logging: req(lib, file, rel, "fmi2SetDebugLogging")?,
        setup_experiment: req(lib, file, rel, "fmi2SetupExperiment")?,
        enter_initialization_mode: req(lib, file, rel, "fmi2EnterInitializationMode")?,
        exit_initialization_mode: req(lib, file, rel, "fmi2ExitInitializationMode")?,
        terminate: req(lib, file, rel, "fmi2Terminate")?,
        reset: req(lib, file, rel, "fmi2Reset")?,
        get_real: req(lib, file, rel, "fmi2GetReal")?,
        get_integer: req(lib, file, rel, "fmi2GetInteger")?,
        get_boolean: req(lib, file, rel, "fmi2GetBoolean")?,
        get_string: req(lib, file, rel, "fmi2GetString")?,
        set_real: req(lib, file, rel, "fmi2SetReal")?,
        set_integer: req(lib, file, rel, "fmi2SetInteger")?,
        set_boolean: req(lib, file, rel, "fmi2SetBoolean")?,
        set_string: req(lib, file, rel, "fmi2SetString")?,
        do_step: req(lib, file, rel, "fmi2DoStep")?,
        get_boolean_status: opt(lib, "fmi2GetBooleanStatus"),
        get_fmu_state: state_fns(lib, file, rel, "fmi2GetFMUstate", state)?,
        set_fmu_state: state_fns(lib, file, rel, "fmi2SetFMUstate", state)?,
        free_fmu_state: state_fns(lib, file, rel, "fmi2FreeFMUstate", state)?,
    })
}

fn resolve3(lib: &Library, file: &str, rel: &str, state: bool) -> Result<Fmi3Api> {
    Ok(Fmi3Api {
        instantiate: req(lib, file, rel, "fmi3InstantiateCoSimulation")?,
        free_instance: req(lib, file, rel, "fmi3FreeInstance")?,
        set_debug_logging: req(lib, file, rel, "fmi3SetDebugLogging")?,
        enter_initialization_mode: req(lib, file, rel, "fmi3EnterInitializationMode")?,
        exit_initialization_mode: req(lib, file, rel, "fmi3ExitInitializationMode")?,
        enter_step_mode: opt(lib, "fmi3EnterStepMode"),
        terminate: req(lib, file, rel, "fmi3Terminate")?,
        reset: req(lib, file, rel, "fmi3Reset")?,
        get_float64: req(lib, file, rel, "fmi3GetFloat64")?,
        get_int32: req(lib, file, rel, "fmi3GetInt32")?,
        get_boolean: req(lib, file, rel, "fmi3GetBoolean")?,
        get_string: req(lib, file, rel, "fmi3GetString")?,
        set_float64: req(lib, file, rel, "fmi3SetFloat64")?,
        set_int32: req(lib, file, rel, "fmi3SetInt32")?,
        set_boolean: req(lib, file, rel, "fmi3SetBoolean")?,
        set_string: req(lib, file, rel, "fmi3SetString")?,
        do_step: req(lib, file, rel, "fmi3DoStep")?,
        get_fmu_state: state_fns(lib, file, rel, "fmi3GetFMUState", state)?,
        set_fmu_state: state_fns(lib, file, rel, "fmi3SetFMUState", state)?,
        free_fmu_state: state_fns(lib, file, rel, "fmi3FreeFMUState", state)?,
    })
}

// ---------------------------------------------------------------- logging

/// Which FMU log messages are printed on stderr.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LogLevel {
    /// Nothing (messages of status Error and Fatal are still kept for error reports).
    Quiet,
    /// Warnings, errors (default).
    #[default]
    Warnings,
    /// Everything; the FMU is instantiated with loggingOn and debug logging enabled.
    All,
}

/// The component environment handed to the FMU. `#[repr(C)]` with the sink first: the C
/// logger shim reads it from there.
#[repr(C)]
struct LogEnv {
    sink: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char),
    level: LogLevel,
    instance_name: String,
    /// The last message of status Error or Fatal (for error reports).
    last_error: Mutex<String>,
}

unsafe fn cstr_lossy<'a>(p: *const c_char) -> std::borrow::Cow<'a, str> {
    if p.is_null() {
        "".into()
    } else {
        CStr::from_ptr(p).to_string_lossy()
    }
}

unsafe extern "C" fn log_sink(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let env = &*(env as *const LogEnv);
    let msg = cstr_lossy(message);
    if status >= ERROR {
        if let Ok(mut l) = env.last_error.lock() {
            *l = msg.to_string();
        }
    }
    let show = match env.level {
        LogLevel::Quiet => false,
        LogLevel::Warnings => status >= WARNING,
        LogLevel::All => true,
    };
    if show {
        let name = if instance_name.is_null() {
            env.instance_name.clone()
        } else {
            cstr_lossy(instance_name).into_owned()
        };
        eprintln!(
            "[{name}] {} {}: {msg}",
            status_name(status),
            cstr_lossy(category)
        );
    }
}

unsafe extern "C" fn log_message3(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    log_sink(env, ptr::null(), status, category, message);
}

// ---------------------------------------------------------------- instances

/// What a doStep ended with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepOutcome {
    Completed,
    /// The FMU asked to end the simulation (FMI 2.0 fmi2Terminated status, FMI 3.0
    /// terminateSimulation).
    Terminated,
}

/// One instance of an FMU. Calls return an error naming the FMU file, the function and the
/// status (with the last error message the FMU logged).
pub struct Instance {
    fmu: Arc<Fmu>,
    c: *mut c_void,
    name: CString,
    env: Box<LogEnv>,
    _callbacks: Option<Box<fmi2CallbackFunctions>>,
    /// FMI 2.0 booleans are C ints: conversion buffer, sized at set-up (no allocation in the
    /// stepping loop).
    int_scratch: Vec<c_int>,
    /// A saved FMU state (for rollback), reused in place.
    state: *mut c_void,
    pub instance_name: String,
}

// The FMU instance is used from one thread at a time.
unsafe impl Send for Instance {}

impl Instance {
    /// Instantiates a Co-Simulation instance. A null return (e.g. a token mismatch) is an error
    /// that says so, with the message the FMU logged.
    pub fn new(fmu: &Arc<Fmu>, instance_name: &str, level: LogLevel) -> Result<Instance> {
        let name = CString::new(instance_name)
            .map_err(|_| Error::new(&fmu.file, "instance name", "contains a NUL character"))?;
        let token = CString::new(fmu.md.token.clone()).map_err(|_| {
            Error::new(
                &fmu.file,
                "modelDescription.xml: fmiModelDescription@guid",
                "contains a NUL character",
            )
        })?;
        let env = Box::new(LogEnv {
            sink: log_sink,
            level,
            instance_name: instance_name.to_string(),
            last_error: Mutex::new(String::new()),
        });
        let env_ptr = &*env as *const LogEnv as *mut c_void;
        let logging_on = level == LogLevel::All;
        let res = fmu.resources_dir();
        let mut callbacks = None;
        let c = match &fmu.api {
            Api::V2(a) => {
                let uri = CString::new(file_uri(&res)).unwrap_or_default();
                let cb = Box::new(fmi2CallbackFunctions {
                    logger: cosim_fmi2_logger,
                    allocate_memory: calloc,
                    free_memory: free,
                    step_finished: None,
                    component_environment: env_ptr,
                });
                // SAFETY: arguments per fmi2Instantiate; the callbacks outlive the instance.
                let c = unsafe {
                    (a.instantiate)(
                        name.as_ptr(),
                        FMI2_COSIMULATION,
                        token.as_ptr(),
                        uri.as_ptr(),
                        &*cb,
                        0,
                        c_int::from(logging_on),
                    )
                };
                callbacks = Some(cb);
                c
            }
            Api::V3(a) => {
                let mut p = res.display().to_string();
                if !p.ends_with('/') {
                    p.push('/');
                }
                let path = CString::new(p).unwrap_or_default();
                // SAFETY: arguments per fmi3InstantiateCoSimulation.
                unsafe {
                    (a.instantiate)(
                        name.as_ptr(),
                        token.as_ptr(),
                        path.as_ptr(),
                        false,
                        logging_on,
                        false,
                        false,
                        ptr::null(),
                        0,
                        env_ptr,
                        Some(log_message3),
                        None,
                    )
                }
            }
        };
        if c.is_null() {
            let last = env.last_error.lock().map(|s| s.clone()).unwrap_or_default();
            let fname = match fmu.version {
                FmiVersion::Fmi2 => "fmi2Instantiate",
                FmiVersion::Fmi3 => "fmi3InstantiateCoSimulation",
            };
            return Err(Error::new(
                &fmu.file,
                fname,
                format!(
                    "instantiation returned null (e.g. the {} does not match the binary's{}){}",
                    match fmu.version {
                        FmiVersion::Fmi2 => "guid of modelDescription.xml",
                        FmiVersion::Fmi3 => "instantiationToken of modelDescription.xml",
                    },
                    if fmu.md.token.is_empty() {
                        "; the token is empty"
                    } else {
                        ""
                    },
                    if last.is_empty() {
                        String::new()
                    } else {
                        format!("; the FMU said: {last}")
                    }
                ),
            ));
        }
        let mut inst = Instance {
            fmu: fmu.clone(),
            c,
            name,
            env,
            _callbacks: callbacks,
            int_scratch: Vec::new(),
            state: ptr::null_mut(),
            instance_name: instance_name.to_string(),
        };
        if logging_on {
            inst.set_debug_logging(true)?;
        } else if level == LogLevel::Warnings {
            inst.enable_status_categories()?;
        }
        Ok(inst)
    }

    #[must_use]
    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    /// Reserves the conversion buffer for boolean batches of up to `n` values.
    pub fn reserve_scratch(&mut self, n: usize) {
        if self.int_scratch.len() < n {
            self.int_scratch.resize(n, 0);
        }
    }

    #[cold]
    #[inline(never)]
    fn fail(&self, func: &str, status: c_int) -> Error {
        let last = self
            .env
            .last_error
            .lock()
            .map(|s| s.clone())
            .unwrap_or_default();
        Error::new(
            &self.fmu.file,
            format!("{func} (instance {})", self.instance_name),
            format!(
                "returned {}{}",
                status_name(status),
                if last.is_empty() {
                    String::new()
                } else {
                    format!(": {last}")
                }
            ),
        )
    }

    #[inline]
    fn check(&self, func: &str, status: c_int) -> Result<()> {
        if status == OK || status == WARNING {
            Ok(())
        } else {
            Err(self.fail(func, status))
        }
    }

    fn fname(&self, v2: &'static str, v3: &'static str) -> &'static str {
        match self.fmu.version {
            FmiVersion::Fmi2 => v2,
            FmiVersion::Fmi3 => v3,
        }
    }

    pub fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        // SAFETY: valid instance; no categories.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.set_debug_logging)(self.c, c_int::from(on), 0, ptr::null()),
                Api::V3(a) => (a.set_debug_logging)(self.c, on, 0, ptr::null()),
            }
        };
        self.check(self.fname("fmi2SetDebugLogging", "fmi3SetDebugLogging"), st)
    }

    /// FMI 3.0 instantiated with `loggingOn = false` calls the logger for errors at most
    /// (FMI 3.0.2 §2.3.1): for the default level, switch on the warning and discard categories
    /// the FMU declares (an importer may name declared categories only). FMI 2.0 logs
    /// warnings without debug logging; nothing to do there.
    fn enable_status_categories(&mut self) -> Result<()> {
        let Api::V3(a) = &self.fmu.api else {
            return Ok(());
        };
        let names: Vec<CString> = self
            .fmu
            .md
            .log_categories
            .iter()
            .filter(|c| matches!(c.name.as_str(), "logStatusWarning" | "logStatusDiscard"))
            .filter_map(|c| CString::new(c.name.clone()).ok())
            .collect();
        if names.is_empty() {
            return Ok(());
        }
        let ptrs: Vec<*const c_char> = names.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: valid instance; `ptrs` holds `names.len()` NUL-terminated strings.
        let st = unsafe { (a.set_debug_logging)(self.c, true, ptrs.len(), ptrs.as_ptr()) };
        // Best effort: an FMU that refuses its own categories fails, if at all, at its next
        // call, with its own message.
        if st > WARNING {
            eprintln!(
                "[{}] Warning cosim: fmi3SetDebugLogging for its warning categories returned \
                 {}: its warnings stay off",
                self.instance_name,
                status_name(st)
            );
        }
        Ok(())
    }

    /// FMI 2.0: fmi2SetupExperiment + fmi2EnterInitializationMode; FMI 3.0:
    /// fmi3EnterInitializationMode.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        match &self.fmu.api {
            Api::V2(a) => {
                // SAFETY: valid instance.
                let st = unsafe {
                    (a.setup_experiment)(
                        self.c,
                        c_int::from(tolerance.is_some()),
                        tolerance.unwrap_or(0.0),
                        start,
                        c_int::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    )
                };
                self.check("fmi2SetupExperiment", st)?;
                // SAFETY: valid instance.
                let st = unsafe { (a.enter_initialization_mode)(self.c) };
                self.check("fmi2EnterInitializationMode", st)
            }
            Api::V3(a) => {
                // SAFETY: valid instance.
                let st = unsafe {
                    (a.enter_initialization_mode)(
                        self.c,
                        tolerance.is_some(),
                        tolerance.unwrap_or(0.0),
                        start,
                        stop.is_some(),
                        stop.unwrap_or(0.0),
                    )
                };
                self.check("fmi3EnterInitializationMode", st)
            }
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: valid instance.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.exit_initialization_mode)(self.c),
                Api::V3(a) => (a.exit_initialization_mode)(self.c),
            }
        };
        self.check(
            self.fname("fmi2ExitInitializationMode", "fmi3ExitInitializationMode"),
            st,
        )
    }

    pub fn terminate(&mut self) -> Result<()> {
        // SAFETY: valid instance.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.terminate)(self.c),
                Api::V3(a) => (a.terminate)(self.c),
            }
        };
        self.check(self.fname("fmi2Terminate", "fmi3Terminate"), st)
    }

    pub fn reset(&mut self) -> Result<()> {
        // SAFETY: valid instance.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.reset)(self.c),
                Api::V3(a) => (a.reset)(self.c),
            }
        };
        self.check(self.fname("fmi2Reset", "fmi3Reset"), st)
    }

    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        debug_assert_eq!(vrs.len(), out.len());
        if vrs.is_empty() {
            return Ok(());
        }
        // SAFETY: buffers of vrs.len() values.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
                Api::V3(a) => {
                    (a.get_float64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
                }
            }
        };
        self.check(self.fname("fmi2GetReal", "fmi3GetFloat64"), st)
    }

    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Result<()> {
        debug_assert_eq!(vrs.len(), vals.len());
        if vrs.is_empty() {
            return Ok(());
        }
        // SAFETY: buffers of vrs.len() values.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.set_real)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()),
                Api::V3(a) => {
                    (a.set_float64)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len())
                }
            }
        };
        self.check(self.fname("fmi2SetReal", "fmi3SetFloat64"), st)
    }

    #[inline]
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<()> {
        if vrs.is_empty() {
            return Ok(());
        }
        // SAFETY: buffers of vrs.len() values.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.get_integer)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()),
                Api::V3(a) => {
                    (a.get_int32)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
                }
            }
        };
        self.check(self.fname("fmi2GetInteger", "fmi3GetInt32"), st)
    }

    #[inline]
    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Result<()> {
        if vrs.is_empty() {
            return Ok(());
        }
        // SAFETY: buffers of vrs.len() values.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.set_integer)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()),
                Api::V3(a) => {
                    (a.set_int32)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len())
                }
            }
        };
        self.check(self.fname("fmi2SetInteger", "fmi3SetInt32"), st)
    }

    #[inline]
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<()> {
        if vrs.is_empty() {
            return Ok(());
        }
        let n = vrs.len();
        let st = match &self.fmu.api {
            Api::V2(a) => {
                if self.int_scratch.len() < n {
                    self.int_scratch.resize(n, 0);
                }
                // SAFETY: scratch holds at least n ints.
                let st = unsafe {
                    (a.get_boolean)(self.c, vrs.as_ptr(), n, self.int_scratch.as_mut_ptr())
                };
                for (o, i) in out.iter_mut().zip(&self.int_scratch[..n]) {
                    *o = *i != 0;
                }
                st
            }
            // SAFETY: buffers of n values; fmi3Boolean is C bool.
            Api::V3(a) => unsafe {
                (a.get_boolean)(self.c, vrs.as_ptr(), n, out.as_mut_ptr(), out.len())
            },
        };
        self.check(self.fname("fmi2GetBoolean", "fmi3GetBoolean"), st)
    }

    #[inline]
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> Result<()> {
        if vrs.is_empty() {
            return Ok(());
        }
        let n = vrs.len();
        let st = match &self.fmu.api {
            Api::V2(a) => {
                if self.int_scratch.len() < n {
                    self.int_scratch.resize(n, 0);
                }
                for (o, b) in self.int_scratch[..n].iter_mut().zip(vals) {
                    *o = c_int::from(*b);
                }
                // SAFETY: scratch holds n ints.
                unsafe { (a.set_boolean)(self.c, vrs.as_ptr(), n, self.int_scratch.as_ptr()) }
            }
            // SAFETY: buffers of n values.
            Api::V3(a) => unsafe {
                (a.set_boolean)(self.c, vrs.as_ptr(), n, vals.as_ptr(), vals.len())
            },
        };
        self.check(self.fname("fmi2SetBoolean", "fmi3SetBoolean"), st)
    }

    /// Reads one string variable (allocates: not for the stepping loop).
    pub fn get_string(&mut self, vr: u32) -> Result<String> {
        let mut p: *const c_char = ptr::null();
        // SAFETY: one value.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.get_string)(self.c, &vr, 1, &mut p),
                Api::V3(a) => (a.get_string)(self.c, &vr, 1, &mut p, 1),
            }
        };
        self.check(self.fname("fmi2GetString", "fmi3GetString"), st)?;
        // SAFETY: the FMU returns a NUL-terminated string valid until the next call.
        Ok(unsafe { cstr_lossy(p) }.into_owned())
    }

    pub fn set_string(&mut self, vr: u32, value: &str) -> Result<()> {
        let s = CString::new(value).map_err(|_| {
            Error::new(
                &self.fmu.file,
                "fmiSetString",
                "value contains a NUL character",
            )
        })?;
        let p = s.as_ptr();
        // SAFETY: one value.
        let st = unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.set_string)(self.c, &vr, 1, &p),
                Api::V3(a) => (a.set_string)(self.c, &vr, 1, &p, 1),
            }
        };
        self.check(self.fname("fmi2SetString", "fmi3SetString"), st)
    }

    /// One communication step from `t` of size `h`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> Result<StepOutcome> {
        match &self.fmu.api {
            Api::V2(a) => {
                // SAFETY: valid instance.
                let st = unsafe { (a.do_step)(self.c, t, h, c_int::from(no_set_prior)) };
                if st == OK || st == WARNING {
                    return Ok(StepOutcome::Completed);
                }
                if st == DISCARD {
                    if let Some(gbs) = a.get_boolean_status {
                        let mut term: c_int = 0;
                        // SAFETY: valid instance, one value.
                        let s2 = unsafe { gbs(self.c, FMI2_TERMINATED, &mut term) };
                        if s2 == OK && term != 0 {
                            return Ok(StepOutcome::Terminated);
                        }
                    }
                }
                Err(self.step_fail("fmi2DoStep", st, t, h))
            }
            Api::V3(a) => {
                let mut event = false;
                let mut terminate = false;
                let mut early = false;
                let mut last = 0.0;
                // SAFETY: valid instance and out-pointers.
                let st = unsafe {
                    (a.do_step)(
                        self.c,
                        t,
                        h,
                        no_set_prior,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                };
                if st == OK || st == WARNING || (st == DISCARD && terminate) {
                    return Ok(if terminate {
                        StepOutcome::Terminated
                    } else {
                        StepOutcome::Completed
                    });
                }
                Err(self.step_fail("fmi3DoStep", st, t, h))
            }
        }
    }

    #[cold]
    fn step_fail(&self, func: &str, st: c_int, t: f64, h: f64) -> Error {
        let mut e = self.fail(func, st);
        e.element = format!("{} at t = {t} s, step {h} s", e.element);
        e
    }

    /// Saves the FMU state into the instance's state slot (updated in place after the first
    /// call, so no allocation by the master).
    pub fn save_state(&mut self) -> Result<()> {
        let st = match &self.fmu.api {
            Api::V2(a) => match a.get_fmu_state {
                // SAFETY: valid instance and state slot.
                Some(f) => unsafe { f(self.c, &mut self.state) },
                None => return Err(self.no_state("fmi2GetFMUstate")),
            },
            Api::V3(a) => match a.get_fmu_state {
                // SAFETY: as above.
                Some(f) => unsafe { f(self.c, &mut self.state) },
                None => return Err(self.no_state("fmi3GetFMUState")),
            },
        };
        self.check(self.fname("fmi2GetFMUstate", "fmi3GetFMUState"), st)
    }

    /// Restores the state saved by [`Instance::save_state`].
    pub fn restore_state(&mut self) -> Result<()> {
        if self.state.is_null() {
            return Err(Error::new(
                &self.fmu.file,
                "restore_state",
                "no FMU state saved",
            ));
        }
        let st = match &self.fmu.api {
            Api::V2(a) => match a.set_fmu_state {
                // SAFETY: a state obtained from this instance.
                Some(f) => unsafe { f(self.c, self.state) },
                None => return Err(self.no_state("fmi2SetFMUstate")),
            },
            Api::V3(a) => match a.set_fmu_state {
                // SAFETY: as above.
                Some(f) => unsafe { f(self.c, self.state) },
                None => return Err(self.no_state("fmi3SetFMUState")),
            },
        };
        self.check(self.fname("fmi2SetFMUstate", "fmi3SetFMUState"), st)
    }

    fn no_state(&self, f: &str) -> Error {
        Error::new(
            &self.fmu.file,
            f,
            "missing function: the FMU cannot get and set its state",
        )
    }

    fn free_state(&mut self) {
        if self.state.is_null() {
            return;
        }
        // SAFETY: a state obtained from this instance.
        unsafe {
            match &self.fmu.api {
                Api::V2(a) => {
                    if let Some(f) = a.free_fmu_state {
                        f(self.c, &mut self.state);
                    }
                }
                Api::V3(a) => {
                    if let Some(f) = a.free_fmu_state {
                        f(self.c, &mut self.state);
                    }
                }
            }
        }
        self.state = ptr::null_mut();
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        self.free_state();
        // SAFETY: the instance was returned by instantiate and is freed once.
        unsafe {
            match &self.fmu.api {
                Api::V2(a) => (a.free_instance)(self.c),
                Api::V3(a) => (a.free_instance)(self.c),
            }
        }
        let _ = &self.name;
    }
}

/// `file://` URI of a directory (FMI 2.0 fmuResourceLocation), with a trailing slash.
#[must_use]
pub fn file_uri(p: &Path) -> String {
    let mut s = String::from("file://");
    for b in p.display().to_string().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    if !s.ends_with('/') {
        s.push('/');
    }
    s
}
