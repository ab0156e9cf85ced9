//! The stages a flight drops, each flown to the ground as its own body (`Run::boosters`), on
//! the Critical Events sheet: when and where it separated, where and how fast it lands, and
//! what it weighs, or why it could not be flown.

use super::{num, put_fmt, write_headers, write_section, Styles, EVENTS_VALUE_COL};
use crate::report::booster_summaries;
use crate::sim::Run;
use rust_xlsxwriter::{ColNum, FormatAlign, RowNum, Worksheet, XlsxError};

/// The block's value columns, from the sheet's first value column.
const HEADERS: [&str; 7] = [
    "Separation TALO, s",
    "Separation altitude, ft MSL",
    "Weight, lb",
    "Impact TALO, s",
    "Impact downrange, ft",
    "Impact crossrange, ft",
    "Impact speed, ft/s",
];

/// The dropped stages' block a blank row below `free` (the sheet's first free row), when the
/// flight drops any; returns the first free row after it (`free` itself when it drops none,
/// so the sheet of a flight that drops nothing is as it was).
pub(super) fn write_boosters(
    ws: &mut Worksheet,
    free: RowNum,
    run: &Run,
    styles: &Styles,
) -> Result<RowNum, XlsxError> {
    let separations = &run.primary().separations;
    if separations.is_empty() {
        return Ok(free);
    }
    let row = free + 1;
    write_section(
        ws,
        row,
        "Dropped stages, each flown to the ground from its separation (Coriolis applied)",
        styles,
    )?;
    write_headers(ws, row + 1, 0, ["Stage", "Impact"], styles)?;
    write_headers(ws, row + 1, EVENTS_VALUE_COL, HEADERS, styles)?;
    // Three lines for the longest header.
    ws.set_row_height(row + 1, 45)?;
    let formats = [
        num("0.000"),
        num("0.00"),
        num("0.00"),
        num("0.000"),
        num("0.0"),
        num("0.0"),
        num("0.0"),
    ];
    let stage_format = num("0").set_align(FormatAlign::Center);
    let mut r = row + 2;
    for b in booster_summaries(run) {
        let altitude_ft = separations
            .iter()
            .find(|s| s.stage == b.stage)
            .map_or(f64::NAN, |s| s.state[0]);
        ws.write_number_with_format(r, 0, f64::from(b.stage), &stage_format)?;
        let what = match &b.error {
            None => format!("stage {} booster lands", b.stage),
            Some(e) => format!("not flown to the ground: {e}"),
        };
        ws.write_string(r, 1, what)?;
        let values = [
            b.separation_time_s,
            altitude_ft,
            b.weight_lb,
            b.time_s,
            b.downrange_ft,
            b.crossrange_ft,
            b.impact_speed_fps,
        ];
        for (k, (v, format)) in values.iter().zip(&formats).enumerate() {
            put_fmt(ws, r, EVENTS_VALUE_COL + k as ColNum, *v, format)?;
        }
        r += 1;
    }
    Ok(r)
}
