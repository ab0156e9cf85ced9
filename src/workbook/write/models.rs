//! The "Planar vs 3-D" sheet (model §13): the planar method's and the three-dimensional
//! model's impact points of the same deck, and how far apart they are.

use super::{num, print, put_fmt, write_headers, Styles};
use crate::sim::ModelComparison;
use rust_xlsxwriter::{Worksheet, XlsxError};

/// The sheet's name.
pub const MODELS_SHEET: &str = "Planar vs 3-D";

/// One row per quantity: planar, 3-D, and 3-D less planar.
pub(super) fn write_comparison(
    ws: &mut Worksheet,
    c: &ModelComparison,
    styles: &Styles,
) -> Result<(), XlsxError> {
    ws.set_name(MODELS_SHEET)?;
    ws.set_column_width(0, 40)?;
    for col in 1..=3 {
        ws.set_column_width(col, 16)?;
    }
    let title = "Impact point: planar method and 3-D point mass";
    ws.merge_range(0, 0, 0, 3, title, &styles.section)?;
    write_headers(ws, 1, 0, ["Quantity"], styles)?;
    write_headers(
        ws,
        1,
        1,
        ["Planar (SKYAERO)", "3-D", "3-D less planar"],
        styles,
    )?;
    ws.set_row_height(1, 30)?;
    let (p, s) = (&c.planar, &c.three_d);
    let lines: [(&str, f64, f64); 6] = [
        (
            "Downrange, ft (along the azimuth)",
            p.downrange_ft,
            s.downrange_ft,
        ),
        (
            "Crossrange, ft (+ right of the plane)",
            p.crossrange_ft,
            s.crossrange_ft,
        ),
        ("North of the launcher, ft", p.north_ft, s.north_ft),
        ("East of the launcher, ft", p.east_ft, s.east_ft),
        ("Impact TALO, s", c.planar_time_s, c.three_d_time_s),
        ("Apogee, ft MSL", c.planar_apogee_ft, c.three_d_apogee_ft),
    ];
    let f = num("0.00");
    for (k, (label, planar, three_d)) in lines.into_iter().enumerate() {
        let r = 2 + k as u32;
        ws.write_string(r, 0, label)?;
        put_fmt(ws, r, 1, planar, &f)?;
        put_fmt(ws, r, 2, three_d, &f)?;
        put_fmt(ws, r, 3, three_d - planar, &f)?;
    }
    ws.write_string(9, 0, "Distance between the impact points, ft")?;
    put_fmt(ws, 9, 3, c.difference_ft, &f)?;
    ws.write_string(10, 0, "As a share of the planar impact range")?;
    put_fmt(ws, 10, 3, c.share_of_range, &num("0.00%"))?;
    ws.merge_range(
        12,
        0,
        12,
        3,
        "Planar: SKYAERO's method, one wind component per run, the runs superposed, Coriolis \
         integrated as a perturbation about the planar flight. 3-D: one flight with the whole \
         wind vector and the Earth's rotation in the equations of motion (model §13).",
        &styles.wrapped_note,
    )?;
    ws.set_row_height(12, 60)?;
    print::whole_sheet(ws, false, None)?;
    Ok(())
}
