//! The template writer: the "Input" sheet laid out from `templates/layout.toml` with a deck's
//! values, and the "launcher angles" sheet (manual Figure 15). Reading the sheet back gives the
//! same deck, so an output workbook can be run again and flies the same flight (model §12).
//!
//! Inputs are written at full precision. Computed (white) cells are Excel formulas with the
//! engine's values cached, so Excel, LibreOffice and calamine all see numbers; where a formula is
//! impractical (the exact simulation launcher length, the Figure 12 weights) the value is written.
//!
//! The work is split by job: `values.rs` says what each cell holds (the deck's inputs and the
//! prepared run's computed values), `formulas.rs` turns the layout's formula placeholders into
//! cell references, `cells.rs` writes one cell (formats, plain values, formulas with cached
//! results), `input.rs` lays the Input sheet out and `angles.rs` the launcher angles sheet.

mod angles;
mod cells;
mod formulas;
mod input;
mod values;

use crate::deck::example::manual_single_stage;
use crate::deck::{Deck, Provenance};
use crate::layout::{layout, Layout};
use crate::sim::{AnglesSolution, LauncherAnglesInput, Prepared};
use rust_xlsxwriter::{DocProperties, ExcelDateTime, Workbook, XlsxError};
use std::path::Path;

/// Add the "Input" and "launcher angles" sheets for a prepared deck to a workbook; the launcher
/// angles sheet shows the manual's example (Figure 15).
pub fn add_input_sheets(wb: &mut Workbook, prepared: &Prepared) -> Result<(), XlsxError> {
    let deck = prepared.deck();
    let l = layout();
    let la = &l.launcher_angles;
    let example = LauncherAnglesInput {
        cross_displacement_ft: la.cross_displacement_ft,
        zero_wind: la.zero_wind.clone(),
        in_plane_wind: la.in_plane_wind.clone(),
        desired_in_plane_ft: la.desired_in_plane_ft,
        desired_cross_plane_ft: la.desired_cross_plane_ft,
        azimuth_deg: deck.initial.azimuth_deg,
    };
    add_sheets(wb, prepared, &example, None)
}

/// Add the "Input" sheet and the "launcher angles" sheet that `skyaero angles` flew, with its
/// closed-loop refinement.
pub fn add_angles_sheets(wb: &mut Workbook, solution: &AnglesSolution) -> Result<(), XlsxError> {
    add_sheets(
        wb,
        solution.flights.prepared(),
        &solution.sheet,
        Some(solution),
    )
}

/// Add only the "Input" sheet, for a run's output workbook: a launcher angles sheet there
/// would show angles computed for no flight of the run (the template's worked example), which
/// a crew could set a launcher from. `skyaero angles` writes that sheet as it flew it.
pub fn add_run_input_sheet(wb: &mut Workbook, prepared: &Prepared) -> Result<(), XlsxError> {
    add_input_sheet(wb, prepared)
}

fn add_input_sheet(wb: &mut Workbook, prepared: &Prepared) -> Result<(), XlsxError> {
    let l = layout();
    refuse_lost_fields(l, prepared.deck())?;
    let values = values::Values::new(l, prepared)?;
    let plan = input::InputSheet::new(l, &values);
    let ws = wb.add_worksheet();
    ws.set_name(&l.sheet)?;
    plan.write_input(ws)?;
    super::print::input_sheet(ws, l)
}

fn add_sheets(
    wb: &mut Workbook,
    prepared: &Prepared,
    sheet: &LauncherAnglesInput,
    refinement: Option<&AnglesSolution>,
) -> Result<(), XlsxError> {
    let l = layout();
    add_input_sheet(wb, prepared)?;
    let ws = wb.add_worksheet();
    ws.set_name(&l.launcher_angles.sheet)?;
    angles::write_launcher_angles(ws, l, prepared, sheet, refinement)?;
    super::print::whole_sheet(ws, true, None)
}

/// Refuses a deck with a field the Input sheet has no cell for (and that is not its default):
/// the workbook read back would fly without it, so it is not written at all.
fn refuse_lost_fields(l: &Layout, deck: &Deck) -> Result<(), XlsxError> {
    let blocks = l.stages.origins.len();
    if deck.stages.len() > blocks {
        return Err(XlsxError::ParameterError(format!(
            "the deck has {} stages and the Input sheet {blocks} stage blocks; a workbook would \
             lose the rest, so none is written: keep the deck as a .json or .toml file",
            deck.stages.len()
        )));
    }
    let lost = l.fields_without_a_cell(deck);
    if lost.is_empty() {
        return Ok(());
    }
    let fields: Vec<String> = lost.iter().map(|(f, v)| format!("{f} = {v}")).collect();
    Err(XlsxError::ParameterError(format!(
        "the Input sheet has no cell for the deck's {}; a workbook would lose {}, so none is \
         written: keep the deck as a .json or .toml file",
        fields.join(", "),
        if lost.len() == 1 { "it" } else { "them" }
    )))
}

/// A workbook holding only a deck's Input sheets, with fixed document properties so the file
/// is byte-for-byte reproducible (the committed template and samples are tested against it).
pub fn input_workbook(deck: &Deck) -> Result<Workbook, XlsxError> {
    let mut wb = Workbook::new();
    wb.set_properties(&template_properties());
    add_input_sheets(
        &mut wb,
        &Prepared::unvalidated(deck.clone(), Provenance::default()),
    )?;
    Ok(wb)
}

/// The template: the Input sheets with the manual's example rocket.
pub fn template_workbook() -> Result<Workbook, XlsxError> {
    input_workbook(&manual_single_stage())
}

/// Write the template to `path` atomically (temporary sibling file, then rename).
pub fn write_template(path: &Path) -> Result<(), super::WriteError> {
    let bytes = template_workbook()
        .and_then(|mut wb| wb.save_to_buffer())
        .map_err(|source| super::WriteError::Workbook {
            path: path.to_path_buf(),
            source,
        })?;
    super::atomic::write_atomically(path, &[], &bytes)
}

/// Document properties with a fixed creation date, for a reproducible template.
fn template_properties() -> DocProperties {
    let created = ExcelDateTime::from_ymd(2024, 1, 1).unwrap_or_default();
    DocProperties::new()
        .set_title("SKYAERO input template")
        .set_subject("SKYAERO 2-DOF sounding-rocket trajectory input")
        .set_author("skyaero")
        .set_creation_datetime(&created)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_deck_field_without_a_cell_refuses_the_workbook() {
        let mut l = layout().clone();
        l.rows.retain(|r| r.key != "chutes.drogue_trigger_delay_s");
        let mut deck = manual_single_stage();
        assert!(refuse_lost_fields(&l, &deck).is_ok());
        deck.chutes.drogue_trigger_delay_s = Some(1.5);
        let e = refuse_lost_fields(&l, &deck).unwrap_err().to_string();
        assert!(
            e.contains("chutes.drogue_trigger_delay_s = 1.5") && e.contains(".json"),
            "{e}"
        );
        // The real layout holds the field.
        assert!(refuse_lost_fields(layout(), &deck).is_ok());
        // A stage beyond the sheet's three blocks.
        while deck.stages.len() < 4 {
            deck.stages.push(deck.stages[0].clone());
        }
        let e = refuse_lost_fields(layout(), &deck).unwrap_err().to_string();
        assert!(
            e.contains("4 stages") && e.contains("3 stage blocks"),
            "{e}"
        );
    }

    #[test]
    fn the_template_builds() {
        let mut wb = template_workbook().unwrap();
        let bytes = wb.save_to_buffer().unwrap();
        assert!(bytes.starts_with(b"PK"));
    }
}
