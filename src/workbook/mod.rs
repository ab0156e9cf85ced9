//! Workbook I/O: the label-anchored reader, the template/Input-sheet writer and the output
//! sheets with native charts (architecture.md "Workbook I/O"). One layout description
//! (`templates/layout.toml`) drives both the reader and the template writer.

pub mod atomic;
pub mod cell;
pub mod charts;
pub mod guard;
pub mod limits;
pub mod mark;
mod ods;
pub mod open;
pub mod print;
pub mod range;
pub mod read;
pub mod template;
pub mod write;

use crate::deck::{Deck, Provenance};
use crate::sim::{AnglesSolution, Prepared, Run};
pub use atomic::WriteError;
use rust_xlsxwriter::Workbook;
use std::path::Path;

/// The output workbook of a run: Input (the deck in the template layout, so it runs again to
/// the same flight), Solution (and the cross-plane run's beside it when both wind components
/// were flown), Critical Events with the predicted impact point, Phases, Chart Data and Charts;
/// written atomically and never over one of `inputs`. It has no launcher angles sheet: the run
/// flew no angles procedure (`skyaero angles` writes that sheet from its own flights).
pub fn write_output(output: &Path, inputs: &[&Path], run: &Run) -> Result<(), WriteError> {
    let mut wb = output_workbook(run).map_err(|source| sheet_error(output, source))?;
    atomic::save_workbook(&mut wb, output, inputs)
}

/// The output workbook of a run in memory (what [`write_output`] saves), to add sheets to.
pub fn output_workbook(run: &Run) -> Result<Workbook, rust_xlsxwriter::XlsxError> {
    let mut wb = Workbook::new();
    wb.set_properties(&mark::result_properties(mark::ResultKind::Run));
    template::add_run_input_sheet(&mut wb, run.prepared())?;
    write::add_run_sheets(&mut wb, run)?;
    Ok(wb)
}

/// The `skyaero angles` workbook: the deck's Input sheet and the launcher angles sheet as the
/// procedure flew it (manual Figure 15) with the closed-loop refinement.
pub fn write_angles_output(
    output: &Path,
    inputs: &[&Path],
    solution: &AnglesSolution,
) -> Result<(), WriteError> {
    let mut wb = Workbook::new();
    wb.set_properties(&mark::result_properties(mark::ResultKind::Angles));
    template::add_angles_sheets(&mut wb, solution).map_err(|source| sheet_error(output, source))?;
    atomic::save_workbook(&mut wb, output, inputs)
}

/// A workbook holding only the deck's Input sheets (what `convert --into` writes).
pub fn write_input_workbook(
    output: &Path,
    inputs: &[&Path],
    deck: &Deck,
) -> Result<(), WriteError> {
    let mut wb = Workbook::new();
    let shown = Prepared::unvalidated(deck.clone(), Provenance::default());
    template::add_input_sheets(&mut wb, &shown).map_err(|source| sheet_error(output, source))?;
    atomic::save_workbook(&mut wb, output, inputs)
}

fn sheet_error(output: &Path, source: rust_xlsxwriter::XlsxError) -> WriteError {
    WriteError::Workbook {
        path: output.to_path_buf(),
        source,
    }
}
