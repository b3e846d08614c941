//! Logging through the importer's callback, filtered by debug logging and categories.

use std::ffi::{c_char, c_int, c_void, CString};

/// Status of a message (same order and values as fmi2Status / fmi3Status).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

pub(crate) type Fmi2LoggerFn = unsafe extern "C" fn(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
    ...
);
pub(crate) type Fmi3LogFn = unsafe extern "C" fn(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

#[derive(Clone, Copy)]
pub(crate) enum Sink {
    None,
    Fmi2(Fmi2LoggerFn, *mut c_void),
    Fmi3(Fmi3LogFn, *mut c_void),
    /// Rust-side collection (tests of models without FFI).
    Collect,
}

/// The instance's logger. Errors, fatal errors and warnings always reach the importer; debug
/// messages only with debug logging on, and only in the enabled categories.
pub struct Logger {
    pub(crate) sink: Sink,
    instance_name: CString,
    debug: bool,
    /// `None`: all categories; otherwise the enabled ones.
    categories: Option<Vec<String>>,
    /// Messages kept when the sink is `Collect`.
    pub collected: Vec<(Status, String, String)>,
    /// Keys of the one-time warnings already given ([`Logger::warn_once`]).
    once: Vec<&'static str>,
}

// The raw environment pointer belongs to the importer, who promises one thread per instance at
// a time; the logger moves with its instance.
unsafe impl Send for Logger {}

impl Logger {
    pub(crate) fn new(sink: Sink, instance_name: &str, debug: bool) -> Self {
        Self {
            sink,
            instance_name: CString::new(instance_name.replace('\0', "")).unwrap_or_default(),
            debug,
            categories: None,
            collected: Vec::new(),
            once: Vec::new(),
        }
    }

    /// A logger that keeps messages in memory (for Rust tests of a model).
    #[must_use]
    pub fn collecting() -> Self {
        Self::new(Sink::Collect, "test", true)
    }

    pub(crate) fn set_debug(&mut self, on: bool, categories: Option<Vec<String>>) {
        self.debug = on;
        self.categories = categories;
    }

    /// Whether a message of this category and status would be delivered. Check this before
    /// formatting an expensive debug message.
    #[must_use]
    pub fn enabled(&self, status: Status, category: &str) -> bool {
        if matches!(self.sink, Sink::None) {
            return false;
        }
        // Warnings and errors always reach the importer; the debug switch and the category
        // list filter only the debug (OK-status) messages.
        if status >= Status::Warning {
            return true;
        }
        if !self.debug {
            return false;
        }
        match &self.categories {
            Some(c) => c.iter().any(|x| x == category),
            None => true,
        }
    }

    pub fn log(&mut self, status: Status, category: &str, message: &str) {
        if !self.enabled(status, category) {
            return;
        }
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let cat = CString::new(category).unwrap_or_default();
        match self.sink {
            Sink::None => {}
            // The message goes through "%s" so that a '%' in it is never read as a format.
            Sink::Fmi2(f, env) => unsafe {
                f(
                    env,
                    self.instance_name.as_ptr(),
                    status as c_int,
                    cat.as_ptr(),
                    c"%s".as_ptr(),
                    msg.as_ptr(),
                )
            },
            Sink::Fmi3(f, env) => unsafe { f(env, status as c_int, cat.as_ptr(), msg.as_ptr()) },
            Sink::Collect => {
                self.collected
                    .push((status, category.to_string(), message.to_string()))
            }
        }
    }

    pub fn error(&mut self, message: &str) {
        self.log(Status::Error, "logStatusError", message);
    }
    pub fn warning(&mut self, message: &str) {
        self.log(Status::Warning, "logStatusWarning", message);
    }
    /// A warning given at most once per instance for `key`: the logger lives as long as the
    /// instance, so the warning is not repeated when the model is rebuilt (initialization,
    /// FMU-state restore) or the run is reset. `message` is formatted only when the warning is
    /// given. Returns whether it was given now. Cheap enough to call from a hot path only
    /// behind the model's own flag: it searches the keys given so far.
    pub fn warn_once(&mut self, key: &'static str, message: impl FnOnce() -> String) -> bool {
        if self.once.contains(&key) {
            return false;
        }
        self.once.push(key);
        self.warning(&message());
        true
    }

    /// A model event (debug message, category `logEvents`).
    pub fn event(&mut self, message: &str) {
        self.log(Status::Ok, "logEvents", message);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warn_once_gives_each_key_once_and_formats_only_then() {
        let mut l = Logger::collecting();
        assert!(l.warn_once("a", || "first".into()));
        assert!(!l.warn_once("a", || panic!("formatted a second time")));
        assert!(l.warn_once("b", || "other".into()));
        let got: Vec<_> = l
            .collected
            .iter()
            .map(|(s, _, m)| (*s, m.as_str()))
            .collect();
        assert_eq!(
            got,
            [(Status::Warning, "first"), (Status::Warning, "other")]
        );
    }
}
