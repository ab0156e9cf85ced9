//! The workbook side of `compare`: their Input and Solution sheets, our VBA-compatible flight of
//! the same inputs (or an existing output of ours), and the derived constants side by side.

use super::history::{events_of, History};
use super::sheet::{read_events, read_history};
use super::{compare, Comparison, DerivedDiff};
use crate::deck::EventMode;
use crate::sim::Prepared;
use calamine::{open_workbook_auto, Data, Range, Reader};
use std::path::Path;

/// Why a comparison could not be made (exit status 2).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct CompareError(pub String);

/// A named sheet (case and spacing ignored) as a cell range; a panic inside calamine on a
/// corrupted file becomes an error.
fn sheet(path: &Path, wanted: &[&str]) -> Result<Option<Range<Data>>, CompareError> {
    std::panic::catch_unwind(|| sheet_unguarded(path, wanted)).unwrap_or_else(|_| {
        Err(CompareError(format!(
            "{}: the workbook reader failed on this file (corrupted?)",
            path.display()
        )))
    })
}

fn sheet_unguarded(path: &Path, wanted: &[&str]) -> Result<Option<Range<Data>>, CompareError> {
    let mut wb = open_workbook_auto(path)
        .map_err(|e| CompareError(format!("cannot open {} as a workbook: {e}", path.display())))?;
    let names = wb.sheet_names();
    let norm = |s: &str| {
        s.chars()
            .filter(|c| c.is_alphanumeric())
            .collect::<String>()
            .to_lowercase()
    };
    for w in wanted {
        if let Some(n) = names.iter().find(|n| norm(n) == norm(w)).cloned() {
            return wb.worksheet_range(&n).map(Some).map_err(|e| {
                CompareError(format!("{}: cannot read sheet '{n}': {e}", path.display()))
            });
        }
    }
    Ok(None)
}

/// History and events of a workbook's Solution sheet (events also from a "Critical Events"
/// sheet, where skyaero writes them).
fn solution_of(path: &Path) -> Result<(History, Vec<super::history::EventValues>), CompareError> {
    let range = sheet(path, &["Solution"])?
        .ok_or_else(|| CompareError(format!("{}: no sheet named Solution", path.display())))?;
    let history = read_history(&range, "Solution")
        .map_err(|e| CompareError(format!("{}: {e}", path.display())))?;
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
    let read = crate::workbook::read::read_deck_file(vba)
        .map_err(|e| CompareError(format!("cannot read the inputs of {}: {e}", vba.display())))?;
    let mut deck = read.deck;
    deck.options.event_mode = EventMode::VbaCompatible;
    deck.options.print_interval_s = 0.0;
    let prepared = Prepared::unvalidated(deck);
    let (theirs, their_events) = solution_of(vba)?;
    let (our_history, our_events) = match ours {
        Some(p) => solution_of(p)?,
        None => {
            let flight = prepared
                .fly()
                .map_err(|e| CompareError(format!("cannot fly {}: {e}", vba.display())))?;
            (History::from_flight(&flight), events_of(&flight))
        }
    };
    let mut c = compare(&theirs, &their_events, &our_history, &our_events, tol_rel);
    for (key, ours) in prepared.derived().entries() {
        c.derived.push(DerivedDiff {
            key,
            theirs: prepared.deck().cached.get(key).copied(),
            ours,
        });
    }
    Ok(c)
}
