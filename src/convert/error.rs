//! The one error type of the converters.

/// Why a thrust or drag file could not be converted.
///
/// Every variant that concerns a file names it, and where the problem sits on one line of the
/// file, names that 1-based line too, so that a user can open the file and fix it. The `Display`
/// form is `file:line: message` (or `file: message` when no single line is to blame), the form
/// compilers and editors understand.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ConvertError {
    /// The file could not be read at all.
    #[error("{file}: cannot read the file")]
    Io {
        /// The path as given.
        file: String,
        /// What the operating system reported.
        #[source]
        error: std::io::Error,
    },
    /// The text is not in the shape the format requires: a missing or extra field, a word where
    /// a number belongs, an unrecognised header, malformed XML.
    #[error("{}: {message}", location(.file, *.line))]
    Syntax {
        /// The file (or other source) being read.
        file: String,
        /// The 1-based line, when one line is to blame.
        line: Option<usize>,
        /// What was expected and what was found.
        message: String,
    },
    /// The numbers are well formed but cannot describe a motor or a drag table: a negative,
    /// non-finite or out-of-order value, or a table without data.
    #[error("{}: {message}", location(.file, *.line))]
    Value {
        /// The file (or other source) being read.
        file: String,
        /// The 1-based line, when one line is to blame.
        line: Option<usize>,
        /// Which value is wrong and why.
        message: String,
    },
    /// The file's kind is not one the converters read, or a conversion lacks an input it needs.
    #[error("{file}: {message}")]
    Unsupported {
        /// The file (or other source) being read.
        file: String,
        /// What is unsupported or missing.
        message: String,
    },
    /// A motor name did not pick exactly one motor out of the curves a file holds.
    #[error("{message}; available motors: {}", .available.join(", "))]
    Selection {
        /// What was asked for and why it did not match.
        message: String,
        /// The motor names that could have been asked for.
        available: Vec<String>,
    },
}

impl ConvertError {
    /// The file the error concerns, so a caller can group or re-word messages.
    pub fn file(&self) -> Option<&str> {
        match self {
            Self::Io { file, .. }
            | Self::Syntax { file, .. }
            | Self::Value { file, .. }
            | Self::Unsupported { file, .. } => Some(file),
            Self::Selection { .. } => None,
        }
    }

    /// The 1-based line the error concerns, when one line is to blame.
    pub fn line(&self) -> Option<usize> {
        match self {
            Self::Syntax { line, .. } | Self::Value { line, .. } => *line,
            _ => None,
        }
    }

    pub(super) fn syntax(file: &str, line: Option<usize>, message: impl Into<String>) -> Self {
        Self::Syntax {
            file: file.to_owned(),
            line,
            message: message.into(),
        }
    }

    pub(super) fn value(file: &str, line: Option<usize>, message: impl Into<String>) -> Self {
        Self::Value {
            file: file.to_owned(),
            line,
            message: message.into(),
        }
    }

    pub(super) fn unsupported(file: &str, message: impl Into<String>) -> Self {
        Self::Unsupported {
            file: file.to_owned(),
            message: message.into(),
        }
    }
}

/// `file:line` or `file`, the prefix of a located message.
fn location(file: &str, line: Option<usize>) -> String {
    match line {
        Some(line) => format!("{file}:{line}"),
        None => file.to_owned(),
    }
}
