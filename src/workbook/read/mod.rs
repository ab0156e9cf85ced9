//! The reader: a deck from a SKYAERO workbook (.xlsx, .xlsm, .xls, .ods, read with calamine) or a
//! deck file (.json, .toml). Workbooks differ by SKYAERO version and by hand edits (model §12),
//! so every input is found by its label (`templates/layout.toml`), never by a fixed cell:
//!
//! * the input sheet is the one named "Input" (any case or spacing), else the sheet carrying
//!   the most known labels;
//! * a label matches when it normalises equal to the manual's text or an alternative (case,
//!   spacing, punctuation, unit suffixes, subscripts and Greek letters do not matter, see
//!   [`crate::layout::Normalise::label`]); a required input no cell spells so is matched by its
//!   words (synonyms such as lb/lbs/Ibs and north/N made one; "Exit Area" inside "Engine Nozzle
//!   Exit Area"), taken only when one cell scores best with a value of its kind to the right —
//!   two cells scoring equally are refused naming both, and a missing input's problem names the
//!   cells most like its label; a user's [`LabelMap`] places inputs the reader cannot;
//! * a value is the cell under the "Value" header of the label's block, or else the first
//!   non-empty cell right of the label (a units text there means the value is blank);
//! * a table is found by its header row (headers matched by their words too) and read down to
//!   the first empty row; numbers after that row make the table ambiguous and are refused; the
//!   phase table is also found by its 13 phase names with the booleans and numbers beside them;
//!   stage blocks are told apart by the nearest "Stage N" heading above and left of a label or
//!   table; the motor name may be the text under a block's "Motor data here";
//! * numbers may be stored as text ("12.5", " 12 "); text with a comma ("1,898") is rejected as
//!   ambiguous (thousands separator or decimal comma); booleans are Excel booleans or
//!   TRUE/FALSE text in any case, or 1/0 as .xls files and LibreOffice's .xlsx store TRUE() and
//!   FALSE(); FALSE (or a blank, or 0 as in VBA) means "not given" for deployment times.
//!
//! Every value found records its cell in the deck's [`Provenance`], every computed (white) cell
//! the workbook carries goes there too for the prepared run to cross-check, and every missing or
//! mistyped input is reported (all of them, with sheet, cell, label, what was found and what was
//! expected). [`ReadResult::prepare`] then validates the deck once, naming the cells. No file
//! makes the reader panic.

mod assemble;
mod blocks;
mod deck_file;
mod error;
mod grid;
mod labels;
mod search;
mod stages;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_corpus;
#[cfg(test)]
mod tests_words;
mod unread;
mod value;
mod words;

pub use deck_file::to_json as deck_file_json;
pub use error::{InputProblem, LabelCandidate, ReadError};
pub use labels::{LabelMap, LabelMapError, LabelPlace};

use super::open::guarded;
use crate::deck::{Deck, Provenance};
use crate::layout::layout;
use crate::sim::Prepared;
use std::path::Path;
use std::sync::Arc;

/// One input found in a workbook, for the user to check what was read.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FoundInput {
    /// Deck field path, e.g. `initial.altitude_ft`, `stages[0].thrust`, `cached.<name>`.
    pub key: String,
    /// The label as the workbook spells it.
    pub label: String,
    /// Where the value is, e.g. `Input!C12`.
    pub cell: String,
    /// The value as read.
    pub value: String,
}

/// A deck and how it was found.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ReadResult {
    /// The file as the messages name it.
    pub path: String,
    /// The deck, not yet validated: change it (QE, the wind selector) before preparing.
    pub deck: Deck,
    /// Which cell each input came from, the white cells the workbook carried, and what the
    /// reader noticed (repeated labels, ignored stage blocks, unreadable white cells).
    pub provenance: Provenance,
    /// Every input found (empty for JSON and TOML decks).
    pub found: Vec<FoundInput>,
}

impl ReadResult {
    /// Validate the deck (once) and prepare it; errors name the workbook's cells.
    pub fn prepare(&self) -> Result<Prepared, ReadError> {
        Prepared::with_provenance(self.deck.clone(), self.provenance.clone()).map_err(|source| {
            ReadError::Invalid {
                path: self.path.clone(),
                source,
            }
        })
    }
}

/// Read a deck from a workbook (.xlsx, .xlsm, .xls, .ods) or a deck file (.json, .toml).
pub fn read_deck_file(path: &Path) -> Result<ReadResult, ReadError> {
    read_deck_file_with_labels(path, &LabelMap::default())
}

/// Read a deck as [`read_deck_file`] does, with a user's label map placing the inputs it names
/// (a deck file has no labels: the map does not apply to it).
pub fn read_deck_file_with_labels(path: &Path, map: &LabelMap) -> Result<ReadResult, ReadError> {
    let shown = path.display().to_string();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "xlsx" | "xlsm" | "xls" | "ods" => read_workbook_file(path, &shown, map),
        "json" | "toml" => read_deck_text(path, &shown, &ext),
        _ => Err(ReadError::UnknownFileType { path: shown }),
    }
}

/// A JSON or TOML deck, validated.
fn read_deck_text(path: &Path, shown: &str, ext: &str) -> Result<ReadResult, ReadError> {
    let unreadable = |source: Arc<dyn std::error::Error + Send + Sync>| ReadError::DeckFile {
        path: shown.to_string(),
        source,
    };
    let text = std::fs::read_to_string(path).map_err(|e| unreadable(Arc::new(e)))?;
    let (deck, provenance) = if ext == "json" {
        deck_file::from_json(&text).map_err(|e| unreadable(Arc::new(e)))?
    } else {
        deck_file::from_toml(&text).map_err(|e| unreadable(Arc::new(e)))?
    };
    Ok(ReadResult {
        path: shown.to_string(),
        deck,
        provenance,
        found: Vec::new(),
    })
}

/// A workbook: find the input sheet, read it, validate.
fn read_workbook_file(path: &Path, shown: &str, map: &LabelMap) -> Result<ReadResult, ReadError> {
    // calamine parses untrusted bytes; should it ever panic on a corrupted file, the user still
    // gets an error naming the file rather than a crash.
    let grid = guarded(path, || grid::input_sheet(path, shown))?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let sheet = assemble::SheetReader::new(layout(), &grid, map);
    let (deck, provenance, found) = sheet.read(&stem).map_err(|mut problems| {
        unsaved_formulas(path, &grid.name, &mut problems);
        ReadError::Inputs {
            path: shown.to_string(),
            problems,
        }
    })?;
    Ok(ReadResult {
        path: shown.to_string(),
        deck,
        provenance,
        found,
    })
}

/// A blank input cell that holds a formula was saved without the formula's result (a workbook
/// written by a script and never opened in a spreadsheet): say so, and how to compute it.
fn unsaved_formulas(path: &Path, sheet: &str, problems: &mut [InputProblem]) {
    let blank = |p: &InputProblem| p.found.as_deref() == Some("a blank cell") && p.sheet == sheet;
    if !problems.iter().any(blank) {
        return;
    }
    let Ok(formulas) = guarded(path, || Ok::<_, ReadError>(grid::formulas(path, sheet))) else {
        return;
    };
    for p in problems.iter_mut().filter(|p| blank(p)) {
        let formula = p
            .cell
            .as_deref()
            .and_then(crate::layout::CellRef::parse)
            .and_then(|at| formulas.get(&at));
        if let Some(f) = formula {
            p.found = Some(format!("a formula with no saved result (={f})"));
            p.fix = Some(
                "the workbook was saved without computing its formulas; open it in Excel or \
                 LibreOffice and save it, which computes them"
                    .into(),
            );
        }
    }
}
