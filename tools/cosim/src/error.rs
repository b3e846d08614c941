use std::fmt;

/// Every error of the master names the file, the element inside it (a model-description
/// location, an SSD element such as `Connection plant.payload_x -> ctrl.payload_q`, a
/// function name, ...) and the problem.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    pub file: String,
    pub element: String,
    pub problem: String,
}

impl Error {
    pub fn new(
        file: impl Into<String>,
        element: impl Into<String>,
        problem: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            element: element.into(),
            problem: problem.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.file.is_empty(), self.element.is_empty()) {
            (true, true) => write!(f, "{}", self.problem),
            (true, false) => write!(f, "{}: {}", self.element, self.problem),
            (false, true) => write!(f, "{}: {}", self.file, self.problem),
            (false, false) => write!(f, "{}: {}: {}", self.file, self.element, self.problem),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// An I/O (or archive) error as the master's [`Error`]: `what` failed, with the cause.
pub(crate) fn io_err(file: &str, element: &str, what: &str, e: impl fmt::Display) -> Error {
    Error::new(file, element, format!("{what}: {e}"))
}

/// An error with its chain of sources (libloading puts dlerror's text in the source).
pub(crate) fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        s.push_str(": ");
        s.push_str(&x.to_string());
        src = x.source();
    }
    s
}
