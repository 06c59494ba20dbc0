//! Errors and their locations: [`SceneFileError`], and [`Located`] problems with the byte
//! span they blame, turned into a 1-based line and column.

use std::ops::Range;
use toml::Spanned;

/// Why a scene file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum SceneFileError {
    /// The file could not be read.
    #[error("{file}: cannot read scene file: {source}")]
    Io {
        /// The file, as given.
        file: String,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not a valid scene: malformed TOML, a wrong or missing key, or a value out
    /// of range.
    #[error("{file}:{line}:{column}: {message}")]
    Invalid {
        /// The file name, as given.
        file: String,
        /// 1-based line of the offending text.
        line: usize,
        /// 1-based column of the offending text, in characters.
        column: usize,
        /// What is wrong.
        message: String,
    },
}

/// A problem with the text at `span` (byte offsets into the source).
pub(super) struct Located {
    pub(super) span: Range<usize>,
    pub(super) message: String,
}

/// The result of checking one part of a scene file.
pub(super) type Check<T> = Result<T, Located>;

/// An error located at `value`.
pub(super) fn fail<T, V>(value: &Spanned<V>, message: impl Into<String>) -> Check<T> {
    Err(Located {
        span: value.span(),
        message: message.into(),
    })
}

/// A `toml` error as a one-line message at its span.
pub(super) fn toml_error(e: &toml::de::Error) -> Located {
    let message = e.message().lines().collect::<Vec<_>>().join(": ");
    Located {
        span: e.span().unwrap_or(0..0),
        // The parser's message is empty for some errors (a value cut off at the end of the
        // file): never report an error without words.
        message: if message.trim().is_empty() {
            "malformed TOML here (a value or a closing bracket or quote may be missing)".into()
        } else {
            message
        },
    }
}

/// 1-based line and column (counted in characters) of byte `offset` in `source`.
pub(super) fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(source.len());
    while !source.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &source[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        before.matches('\n').count() + 1,
        before[line_start..].chars().count() + 1,
    )
}
