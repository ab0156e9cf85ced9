//! The workbook side of `compare`: their Input and Solution sheets, our VBA-compatible flight of
//! the same inputs (or an existing output of ours), and the derived constants side by side.

use super::history::{events_of, History};
use super::sheet::{read_events, read_history};
use super::{compare, Comparison, DerivedDiff};
use crate::deck::EventMode;
use crate::sim::RunError;
use crate::sim::{Fidelity, Prepared};
use crate::workbook::open::{find_sheet, guarded, open_workbook, OpenError};
use crate::workbook::read::ReadError;
use calamine::{Data, Range, Reader};
use std::path::{Path, PathBuf};

/// Why a comparison could not be made (exit status 2). Every variant names the file.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum CompareError {
    /// The inputs of the VBA-run workbook could not be read.
    #[error("cannot read the inputs of {}", path.display())]
    Inputs {
        /// The workbook.
        path: PathBuf,
        /// Why.
        #[source]
        source: ReadError,
    },
    /// A workbook could not be opened or a sheet loaded.
    #[error(transparent)]
    Workbook(#[from] OpenError),
    /// The workbook has no Solution sheet.
    #[error("{}: no sheet named Solution", path.display())]
    NoSolution {
        /// The workbook.
        path: PathBuf,
    },
    /// The Solution sheet's headers could not be read.
    #[error("{}: {message}", path.display())]
    Solution {
        /// The workbook.
        path: PathBuf,
        /// What was wrong, naming the sheet.
        message: String,
    },
    /// Our VBA-compatible flight of the inputs failed.
    #[error("cannot fly {}", path.display())]
    Fly {
        /// The workbook.
        path: PathBuf,
        /// Why.
        #[source]
        source: RunError,
    },
}

/// A named sheet (case and spacing ignored) as a cell range; a panic inside calamine on a
/// corrupted file becomes an error.
fn sheet(path: &Path, wanted: &[&str]) -> Result<Option<Range<Data>>, CompareError> {
    guarded(path, || {
        let mut wb = open_workbook(path, true)?;
        let names = wb.sheet_names();
        for w in wanted {
            if let Some(n) = find_sheet(&names, w) {
                return wb
                    .worksheet_range(n)
                    .map(Some)
                    .map_err(|e| OpenError::sheet(path, n, e).into());
            }
        }
        Ok(None)
    })
}

/// History and events of a workbook's Solution sheet (events also from a "Critical Events"
/// sheet, where skyaero writes them).
fn solution_of(path: &Path) -> Result<(History, Vec<super::history::EventValues>), CompareError> {
    let range = sheet(path, &["Solution"])?.ok_or_else(|| CompareError::NoSolution {
        path: path.to_path_buf(),
    })?;
    let history = read_history(&range, "Solution").map_err(|message| CompareError::Solution {
        path: path.to_path_buf(),
        message,
    })?;
    let mut events = read_events(&range);
    if let Some(ce) = sheet(path, &["Critical Events"])? {
        for e in read_events(&ce) {
            if !events.iter().any(|x| x.name == e.name) {
                events.push(e);
            }
        }
    }
    Ok((history, events))
}

/// Compare a VBA-run workbook with our VBA-compatible run of its inputs, or with `ours`.
pub fn compare_workbook(
    vba: &Path,
    ours: Option<&Path>,
    tol_rel: f64,
) -> Result<Comparison, CompareError> {
    let read =
        crate::workbook::read::read_deck_file(vba).map_err(|source| CompareError::Inputs {
            path: vba.to_path_buf(),
            source,
        })?;
    let mut deck = read.deck;
    deck.options.event_mode = EventMode::VbaCompatible;
    deck.options.print_interval_s = 0.0;
    let prepared = Prepared::unvalidated(deck, read.provenance);
    let (theirs, their_events) = solution_of(vba)?;
    let (our_history, our_events) = match ours {
        Some(p) => solution_of(p)?,
        None => {
            let run = prepared
                .fly(Fidelity::Full)
                .map_err(|source| CompareError::Fly {
                    path: vba.to_path_buf(),
                    source,
                })?;
            (
                History::from_flight(run.primary()),
                events_of(run.primary()),
            )
        }
    };
    let mut c = compare(&theirs, &their_events, &our_history, &our_events, tol_rel);
    for (key, ours) in prepared.derived().entries() {
        c.derived.push(DerivedDiff {
            key,
            theirs: prepared.provenance().cached.get(key).copied(),
            ours,
        });
    }
    Ok(c)
}
