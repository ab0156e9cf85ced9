//! What the reader reports when no deck can be read: the file-level errors and the per-input
//! problems, each naming its sheet, cell and label.

use super::super::open::OpenError;
use crate::deck::DeckError;
use std::fmt;
use std::sync::Arc;

/// One missing or mistyped input.
#[derive(Debug, Clone, PartialEq)]
pub struct InputProblem {
    /// Deck field path.
    pub key: String,
    /// Sheet name.
    pub sheet: String,
    /// The cell, when the label was found.
    pub cell: Option<String>,
    /// The label found, or the labels searched for.
    pub label: String,
    /// What the cell shows ("the text \"about 1900\"", "a blank cell", "12 rows under it");
    /// `None` when nothing was found: the label, table or column is missing.
    pub found: Option<String>,
    /// What belongs there ("a number (ft)", "TRUE or FALSE", "a column headed \"Time\"").
    pub expected: String,
    /// How to put it right, when `expected` does not say it all.
    pub fix: Option<String>,
    /// The cells that probably hold it, nearest first: for a label not found, the texts most
    /// like it; for a label two cells match equally, both.
    pub candidates: Vec<LabelCandidate>,
}

/// A cell that probably holds a missing input's label.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelCandidate {
    /// The cell, e.g. `Input!B41`.
    pub cell: String,
    /// Its text.
    pub text: String,
}

impl fmt::Display for InputProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.cell {
            Some(cell) => write!(f, "{}!{} ({}): ", self.sheet, cell, self.label)?,
            None => write!(f, "{}: {}: ", self.sheet, self.label)?,
        }
        match &self.found {
            Some(found) => write!(f, "found {found}, expected {}", self.expected)?,
            None => write!(f, "not found: expected {}", self.expected)?,
        }
        if let Some(fix) = &self.fix {
            write!(f, ": {fix}")?;
        }
        if !self.candidates.is_empty() {
            let named: Vec<String> = self
                .candidates
                .iter()
                .map(|c| format!("`{}` {:?}", c.cell, c.text))
                .collect();
            write!(f, "; did you mean {}?", named.join(" or "))?;
        }
        Ok(())
    }
}

/// Why no deck could be read. Every variant names the file; the sources are kept.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The extension names no format the reader knows.
    #[error(
        "{path}: unknown file type: expected a workbook (.xlsx, .xlsm, .xls, .ods) or a deck \
         (.json, .toml)"
    )]
    UnknownFileType {
        /// The file.
        path: String,
    },
    /// The workbook could not be opened or its sheets loaded.
    #[error(transparent)]
    Workbook(#[from] OpenError),
    /// A JSON or TOML deck file could not be read or parsed.
    #[error("{path}: cannot read it as a deck")]
    DeckFile {
        /// The file.
        path: String,
        /// The I/O or syntax error.
        #[source]
        source: Arc<dyn std::error::Error + Send + Sync>,
    },
    /// No sheet looks like SKYAERO's input sheet.
    #[error(
        "{path}: no input sheet: no sheet is named \"Input\" and none carries SKYAERO's input \
         labels (sheets: {sheets})"
    )]
    NoInputSheet {
        /// The file.
        path: String,
        /// The sheets it has.
        sheets: String,
    },
    /// Inputs are missing or mistyped.
    #[error("{path}: {}:{}", problem_count(.problems.len()), render(.problems))]
    Inputs {
        /// The file.
        path: String,
        /// Every problem found.
        problems: Vec<InputProblem>,
    },
    /// The deck was read but is invalid; the issues name their cells.
    #[error("{path}: {source}")]
    Invalid {
        /// The file.
        path: String,
        /// The validation issues.
        source: DeckError,
    },
}

/// "1 input problem", "2 input problems".
fn problem_count(n: usize) -> String {
    match n {
        1 => "1 input problem".into(),
        n => format!("{n} input problems"),
    }
}

fn render(problems: &[InputProblem]) -> String {
    problems.iter().map(|p| format!("\n  {p}")).collect()
}
