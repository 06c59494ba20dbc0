//! Errors and warnings of the Mitsuba loader, each at a file, line and column.

use std::fmt;
use std::rc::Rc;

/// Why a Mitsuba scene could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum MitsubaError {
    /// A file could not be read.
    #[error("{file}: cannot read scene file: {source}")]
    Io {
        /// The file, as given.
        file: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not a scene this loader takes: malformed XML, an element or property
    /// outside the supported subset, a wrong or missing value.
    #[error("{file}:{line}:{column}: {message}")]
    Invalid {
        /// The file the offending text is in (an included file's path if it is there).
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column, in characters.
        column: usize,
        /// What is wrong.
        message: String,
    },
}

/// Something the loader ignored: harmless for the image, but said so.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// The file.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What was ignored, and why that is harmless.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: warning: {}",
            self.file, self.line, self.column, self.message
        )
    }
}

/// A place in a scene file.
#[derive(Clone, Debug)]
pub(super) struct Loc {
    pub(super) file: Rc<str>,
    pub(super) line: usize,
    pub(super) column: usize,
}

impl Loc {
    /// An error here.
    pub(super) fn error(&self, message: impl Into<String>) -> Located {
        Located {
            at: self.clone(),
            message: message.into(),
        }
    }

    /// A warning here.
    pub(super) fn warning(&self, message: impl Into<String>) -> Warning {
        Warning {
            file: self.file.to_string(),
            line: self.line,
            column: self.column,
            message: message.into(),
        }
    }
}

/// A problem at a place.
#[derive(Debug)]
pub(super) struct Located {
    pub(super) at: Loc,
    pub(super) message: String,
}

impl From<Located> for MitsubaError {
    fn from(e: Located) -> Self {
        MitsubaError::Invalid {
            file: e.at.file.to_string(),
            line: e.at.line,
            column: e.at.column,
            message: e.message,
        }
    }
}

/// The result of checking one part of a scene.
pub(super) type Check<T> = Result<T, Located>;

/// `"`a`, `b`"`, for messages.
pub(super) fn list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let names: Vec<String> = names.into_iter().map(|n| format!("`{n}`")).collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}
