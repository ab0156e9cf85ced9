//! Workbook I/O: the label-anchored reader, the template/Input-sheet writer and the output
//! sheets with native charts (architecture.md "Workbook I/O"). One layout description
//! (`templates/layout.toml`) drives both the reader and the template writer.

pub mod atomic;
pub mod charts;
pub mod dispersion;
pub mod layout;
pub mod range;
pub mod read;
pub mod template;
pub mod write;

use crate::sim::Flight;
use crate::Deck;
use anyhow::Result;
use rust_xlsxwriter::Workbook;
use std::path::Path;

/// The output workbook of a run: Input (the deck in the template layout, so it runs again to
/// the same flight), launcher angles, Solution, Critical Events, Phases, Chart Data and Charts;
/// written atomically and never over one of `inputs`.
pub fn write_output(output: &Path, inputs: &[&Path], deck: &Deck, flight: &Flight) -> Result<()> {
    let mut wb = Workbook::new();
    template::add_input_sheets(&mut wb, deck)?;
    write::add_flight_sheets(&mut wb, deck, flight)?;
    atomic::save_workbook(&mut wb, output, inputs)
}

/// A workbook holding only the deck's Input sheets (what `convert --into` writes).
pub fn write_input_workbook(output: &Path, inputs: &[&Path], deck: &Deck) -> Result<()> {
    let mut wb = Workbook::new();
    template::add_input_sheets(&mut wb, deck)?;
    atomic::save_workbook(&mut wb, output, inputs)
}
