//! The `compare -o` workbook: one "Comparison" sheet with the per-column, per-event and derived
//! tables that `compare` prints. It lives with the comparison, so the workbook layer below never
//! imports `compare`.

use super::Comparison;
use crate::workbook::atomic::save_workbook;
use crate::workbook::WriteError;
use rust_xlsxwriter::{Format, Workbook, Worksheet, XlsxError};
use std::path::Path;

/// The `compare -o` workbook, written atomically and never over one of `inputs`.
pub fn write_comparison(output: &Path, inputs: &[&Path], c: &Comparison) -> Result<(), WriteError> {
    let mut wb = Workbook::new();
    add_comparison_sheet(&mut wb, c).map_err(|source| WriteError::Workbook {
        path: output.to_path_buf(),
        source,
    })?;
    save_workbook(&mut wb, output, inputs)
}

fn num(ws: &mut Worksheet, r: u32, c: u16, v: f64, f: &Format) -> Result<(), XlsxError> {
    if v.is_finite() {
        ws.write_number_with_format(r, c, v, f)?;
    }
    Ok(())
}

/// Add the Comparison sheet.
pub fn add_comparison_sheet(wb: &mut Workbook, c: &Comparison) -> Result<(), XlsxError> {
    let head = Format::new().set_bold().set_background_color("#C6EFCE");
    let bad = Format::new().set_font_color("#C00000").set_bold();
    let g = Format::new().set_num_format("0.000000");
    let e = Format::new().set_num_format("0.00E+00");
    let ws = wb.add_worksheet().set_name("Comparison")?;
    ws.write_string(
        0,
        0,
        format!(
            "relative tolerance {:e}: {}",
            c.tol_rel,
            if c.ok {
                "WITHIN TOLERANCE"
            } else {
                "OUTSIDE TOLERANCE"
            }
        ),
    )?;
    let headers = [
        "column",
        "rows compared",
        "max |Δ|",
        "max relative Δ",
        "at TALO, s",
        "theirs",
        "ours",
        "where",
        "within tolerance",
    ];
    for (i, h) in headers.iter().enumerate() {
        ws.write_string_with_format(2, i as u16, *h, &head)?;
    }
    let mut r = 3;
    for d in &c.columns {
        ws.write_string(r, 0, d.column)?;
        ws.write_number(r, 1, d.rows_compared as f64)?;
        num(ws, r, 2, d.max_abs, &g)?;
        num(ws, r, 3, d.max_rel, &e)?;
        num(ws, r, 4, d.at_talo_s, &g)?;
        num(ws, r, 5, d.theirs, &g)?;
        num(ws, r, 6, d.ours, &g)?;
        ws.write_string(r, 7, &d.at_cell)?;
        if d.ok {
            ws.write_boolean(r, 8, true)?;
        } else {
            ws.write_boolean_with_format(r, 8, false, &bad)?;
        }
        r += 1;
    }
    r += 1;
    for (i, h) in [
        "event",
        "Δt, s",
        "Δaltitude, ft",
        "Δrange, ft",
        "within tolerance",
    ]
    .iter()
    .enumerate()
    {
        ws.write_string_with_format(r, i as u16, *h, &head)?;
    }
    r += 1;
    for d in &c.events {
        ws.write_string(r, 0, &d.event)?;
        num(ws, r, 1, d.dt_s, &g)?;
        num(ws, r, 2, d.daltitude_ft, &g)?;
        num(ws, r, 3, d.drange_ft, &g)?;
        ws.write_boolean(r, 4, d.ok)?;
        r += 1;
    }
    for u in &c.unmatched_events {
        ws.write_string(r, 0, u)?;
        r += 1;
    }
    r += 1;
    for (i, h) in ["derived constant", "theirs", "ours"].iter().enumerate() {
        ws.write_string_with_format(r, i as u16, *h, &head)?;
    }
    r += 1;
    for d in &c.derived {
        ws.write_string(r, 0, d.key)?;
        if let Some(t) = d.theirs {
            num(ws, r, 1, t, &g)?;
        }
        num(ws, r, 2, d.ours, &g)?;
        r += 1;
    }
    ws.set_column_width(0, 34)?;
    ws.set_column_range_width(1, 8, 16)?;
    ws.set_freeze_panes(3, 0)?;
    crate::workbook::print::whole_sheet(ws, true, Some((2, 2)))?;
    Ok(())
}
