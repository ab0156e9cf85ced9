//! Why the validation set could not be run or reported: each variant names the file and keeps
//! the error it came from.

use super::CASE_SHEET;
use crate::sim::RunError;
use crate::workbook::read::ReadError;
use crate::workbook::WriteError;
use std::path::PathBuf;

/// An error of the validation set: reading a case, flying it, or writing the report or plot.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ValidationError {
    /// The validation folder could not be listed.
    #[error("cannot list {}", .path.display())]
    List {
        /// The folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The folder holds no `*.xlsx` workbook.
    #[error("{}: no validation workbooks (*.xlsx) found", .path.display())]
    NoCases {
        /// The folder.
        path: PathBuf,
    },
    /// A workbook could not be opened to read its `Validation` sheet.
    #[error("cannot open {}", .path.display())]
    Open {
        /// The workbook.
        path: PathBuf,
        /// calamine's error.
        #[source]
        source: calamine::Error,
    },
    /// The workbook has no `Validation` sheet.
    #[error("{}: no {CASE_SHEET:?} sheet: not a validation workbook", .path.display())]
    NoCaseSheet {
        /// The workbook.
        path: PathBuf,
        /// calamine's error.
        #[source]
        source: calamine::Error,
    },
    /// A cell of the `Validation` sheet holds the wrong kind of value.
    #[error("{}: {CASE_SHEET}!{cell}: {label} should be {expected}, found {found}", .path.display())]
    CaseCell {
        /// The workbook.
        path: PathBuf,
        /// The cell, e.g. `B4`.
        cell: String,
        /// The row's label.
        label: String,
        /// What belongs there.
        expected: String,
        /// What the cell holds.
        found: String,
    },
    /// A row the case needs is missing.
    #[error("{}: {CASE_SHEET}: {missing}", .path.display())]
    CaseIncomplete {
        /// The workbook.
        path: PathBuf,
        /// What is missing, and why it is needed.
        missing: String,
    },
    /// The case's input sheets could not be read as a deck.
    #[error("cannot read {}", .path.display())]
    Read {
        /// The workbook.
        path: PathBuf,
        /// The reader's error.
        #[source]
        source: ReadError,
    },
    /// A flight of the case (standard day, warm day, or without the pressure term) failed.
    #[error("{}{variant} does not fly", .path.display())]
    Run {
        /// The workbook.
        path: PathBuf,
        /// Which flight: "", " (warm day)", " (no pressure term)".
        variant: &'static str,
        /// The engine's error.
        #[source]
        source: RunError,
    },
    /// The report workbook could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// No case has a flight log, so there is nothing to plot.
    #[error("no validation case has a flight log to plot")]
    NothingToPlot,
    /// The embedded plot font is unreadable (a build defect).
    #[error("the embedded plot font cannot be read")]
    PlotFont,
    /// Drawing the plot failed.
    #[error("cannot draw {}", .path.display())]
    Plot {
        /// The PNG being drawn.
        path: PathBuf,
        /// plotters' error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The drawn plot could not be moved into place.
    #[error("could not move {} into place", .path.display())]
    Move {
        /// The PNG.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}
