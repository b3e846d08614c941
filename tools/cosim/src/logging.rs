//! The importer's logging: the component environment every FMU instance gets, the sink its
//! messages reach (printed by level, the last error kept for error reports), and the status
//! codes' names. Also the `file://` URI FMI 2.0 wants for the resources.

use std::ffi::{c_char, c_int, c_void, CStr};
use std::path::Path;
use std::sync::Mutex;

/// FMI status codes (same numbering in 2.0 and 3.0).
pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

pub(crate) fn status_name(s: c_int) -> &'static str {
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
pub(crate) struct LogEnv {
    pub sink: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char),
    pub level: LogLevel,
    pub instance_name: String,
    /// The last message of status Error or Fatal (for error reports).
    pub last_error: Mutex<String>,
}

pub(crate) unsafe fn cstr_lossy<'a>(p: *const c_char) -> std::borrow::Cow<'a, str> {
    if p.is_null() {
        "".into()
    } else {
        CStr::from_ptr(p).to_string_lossy()
    }
}

pub(crate) unsafe extern "C" fn log_sink(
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
