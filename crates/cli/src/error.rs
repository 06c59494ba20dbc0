//! The two kinds of failure the command line reports.

use std::fmt;

/// A failure of a `pt` command.
#[derive(Debug)]
pub enum CliError {
    /// The input was wrong (exit code 2): unknown names, impossible values, bad scene files.
    Usage(String),
    /// The work failed (exit code 1): I/O and the like.
    Failed(anyhow::Error),
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(m) => write!(f, "{m}"),
            CliError::Failed(e) => write!(f, "{e:#}"),
        }
    }
}

impl<E: Into<anyhow::Error>> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError::Failed(e.into())
    }
}

/// Shorthand for a usage error.
pub fn usage(message: impl Into<String>) -> CliError {
    CliError::Usage(message.into())
}
