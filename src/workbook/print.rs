//! Print setup of the sheets skyaero writes, so the output reads at a glance:
//! every sheet prints one page wide, in the orientation its shape needs, with its header rows
//! repeated and the sheet name and page number in the margins.
//!
//! The Input sheet's main block (manual Figures 2–8 and 12: the label, value and unit columns,
//! B:D) prints portrait on at most [`INPUT_PAGES`] pages, so a label is never printed apart from
//! its value and unit. The notes column and the wind and stage blocks to the right stay on
//! screen; the Output workbook's other sheets print the flight.

use crate::layout::Layout;
use rust_xlsxwriter::{ColNum, RowNum, Worksheet, XlsxError};

/// Most pages the Input sheet's main block prints on.
pub const INPUT_PAGES: u16 = 3;
/// The main block's columns: label (B), value (C) and unit (D).
const INPUT_FIRST_COL: ColNum = 1;
const INPUT_LAST_COL: ColNum = 3;

/// The sheet name and the page, in the header and footer of every printed page.
fn margins_text(ws: &mut Worksheet) {
    ws.set_header("&L&A&R&F");
    ws.set_footer("&CPage &P of &N");
}

/// The last row (zero-based) of the Input sheet's main block: the lowest label, text or table
/// row in columns B:D.
pub fn input_last_row(l: &Layout) -> RowNum {
    let in_block = |col: u16| (INPUT_FIRST_COL..=INPUT_LAST_COL).contains(&col);
    let rows = l
        .rows
        .iter()
        .map(|r| r.value_at())
        .filter(|c| in_block(c.col))
        .map(|c| c.row);
    let texts = l
        .texts
        .iter()
        .filter(|t| in_block(t.at.col))
        .map(|t| t.at.row);
    let tables = [&l.phases, &l.weights, &l.acknowledgements]
        .into_iter()
        .filter(|t| in_block(t.at.col))
        .map(|t| t.at.row + t.rows.unwrap_or(1) as RowNum + t.spare_rows);
    rows.chain(texts).chain(tables).max().unwrap_or(0)
}

/// The Input sheet: its main block B:D, portrait, one page wide and at most [`INPUT_PAGES`]
/// tall.
pub fn input_sheet(ws: &mut Worksheet, l: &Layout) -> Result<(), XlsxError> {
    ws.set_print_area(0, INPUT_FIRST_COL, input_last_row(l), INPUT_LAST_COL)?;
    ws.set_portrait();
    ws.set_margins(0.5, 0.5, 0.6, 0.6, 0.3, 0.3);
    ws.set_print_fit_to_pages(1, INPUT_PAGES);
    ws.set_print_center_horizontally(true);
    margins_text(ws);
    Ok(())
}

/// A sheet printed whole: landscape or portrait, one page wide, as many tall as it needs, the
/// rows up to `header_rows` repeated on every page.
pub fn whole_sheet(
    ws: &mut Worksheet,
    landscape: bool,
    header_rows: Option<(RowNum, RowNum)>,
) -> Result<(), XlsxError> {
    if landscape {
        ws.set_landscape();
    } else {
        ws.set_portrait();
    }
    ws.set_print_fit_to_pages(1, 0);
    if let Some((first, last)) = header_rows {
        ws.set_repeat_rows(first, last)?;
    }
    margins_text(ws);
    Ok(())
}

#[cfg(test)]
mod tests;
