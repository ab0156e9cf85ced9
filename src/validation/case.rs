//! One validation case and its `Validation` sheet.

use super::{ValidationError, CASE_SHEET};
use calamine::{open_workbook_auto, Data, Reader};
use rust_xlsxwriter::{Format, FormatAlign, Workbook, XlsxError};
use std::path::Path;

/// What a case is checked against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseKind {
    /// A real flight with a measured apogee: counts towards the acceptance bounds.
    Flight,
    /// A published simulation or design case (the Aerobee-like sustainer and RX-450 theses): reported, not bounded.
    Published,
}

impl CaseKind {
    fn word(self) -> &'static str {
        match self {
            Self::Flight => "flight",
            Self::Published => "published",
        }
    }
}

/// One sample of a flight log: time from lift-off and altitude above the pad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogPoint {
    /// Time after lift-off, s.
    pub time_s: f64,
    /// Altitude above the launch pad, m (flight logs are metric).
    pub altitude_agl_m: f64,
}

/// A validation case: the reference data beside a workbook's inputs. Altitudes are metres above
/// the pad, as the flights were reported.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Short name (`Valetudo`).
    pub name: String,
    /// Flight or published case.
    pub kind: CaseKind,
    /// Where the data come from.
    pub source: String,
    /// Measured apogee above the pad, m.
    pub measured_apogee_agl_m: Option<f64>,
    /// RocketPy's simulated apogee on the same flight, m (from its documentation).
    pub rocketpy_apogee_agl_m: Option<f64>,
    /// Another published apogee to compare with (the thesis' 6-DOF result), m.
    pub reference_apogee_agl_m: Option<f64>,
    /// What the reference apogee is.
    pub reference: String,
    /// The judgement the inputs needed, one statement each.
    pub notes: Vec<String>,
    /// The flight log, when one exists.
    pub log: Vec<LogPoint>,
}

impl Case {
    /// RocketPy's published error on this flight, % of the measured apogee.
    pub fn rocketpy_error_pct(&self) -> Option<f64> {
        Some(100.0 * (self.rocketpy_apogee_agl_m? / self.measured_apogee_agl_m? - 1.0))
    }
}

/// The labels of the sheet's rows, column A (values in column B).
const NAME: &str = "Case";
const KIND: &str = "Kind";
const SOURCE: &str = "Source";
const MEASURED: &str = "Measured apogee AGL, m";
const ROCKETPY: &str = "RocketPy simulated apogee AGL, m";
const REFERENCE_APOGEE: &str = "Reference apogee AGL, m";
const REFERENCE: &str = "Reference";
const NOTES: &str = "Notes";
const LOG_TIME: &str = "Log time, s";
const LOG_ALTITUDE: &str = "Log altitude AGL, m";

/// Adds the `Validation` sheet for `case` to a workbook (after the input sheets).
pub fn add_case_sheet(wb: &mut Workbook, case: &Case) -> Result<(), XlsxError> {
    let ws = wb.add_worksheet();
    ws.set_name(CASE_SHEET)?;
    ws.set_landscape().set_print_fit_to_pages(1, 0);
    let bold = Format::new().set_bold().set_align(FormatAlign::Top);
    let wrap = Format::new().set_text_wrap().set_align(FormatAlign::Top);
    ws.set_column_width(0, 32)?;
    ws.set_column_width(1, 90)?;
    ws.set_column_width(3, 12)?;
    ws.set_column_width(4, 20)?;
    let mut row = 0;
    let mut text = |ws: &mut rust_xlsxwriter::Worksheet, label: &str, value: &str| {
        let r = row;
        row += 1;
        ws.write_string_with_format(r, 0, label, &bold)?;
        ws.write_string_with_format(r, 1, value, &wrap).map(|_| ())
    };
    text(ws, NAME, &case.name)?;
    text(ws, KIND, case.kind.word())?;
    text(ws, SOURCE, &case.source)?;
    text(ws, REFERENCE, &case.reference)?;
    for (label, value) in [
        (MEASURED, case.measured_apogee_agl_m),
        (ROCKETPY, case.rocketpy_apogee_agl_m),
        (REFERENCE_APOGEE, case.reference_apogee_agl_m),
    ] {
        ws.write_string_with_format(row, 0, label, &bold)?;
        if let Some(v) = value {
            ws.write_number(row, 1, v)?;
        }
        row += 1;
    }
    for (i, note) in case.notes.iter().enumerate() {
        let label = if i == 0 { NOTES } else { "" };
        ws.write_string_with_format(row, 0, label, &bold)?;
        ws.write_string_with_format(row, 1, note, &wrap)?;
        // Row heights of wrapped text are not recomputed on opening: about 100 characters fit
        // a line of the 90-wide column, 15 points each.
        let lines = note.chars().count().div_ceil(100).max(1);
        ws.set_row_height(row, 15.0 * lines as f64)?;
        row += 1;
    }
    if !case.log.is_empty() {
        ws.write_string_with_format(0, 3, LOG_TIME, &bold)?;
        ws.write_string_with_format(0, 4, LOG_ALTITUDE, &bold)?;
        for (i, p) in case.log.iter().enumerate() {
            let r = u32::try_from(i + 1).unwrap_or(u32::MAX);
            ws.write_number(r, 3, p.time_s)?;
            ws.write_number(r, 4, p.altitude_agl_m)?;
        }
    }
    Ok(())
}

/// Reads the `Validation` sheet of a workbook; an error names the file and what is missing.
pub fn read_case(path: &Path) -> Result<Case, ValidationError> {
    let mut wb = open_workbook_auto(path).map_err(|source| ValidationError::Open {
        path: path.to_path_buf(),
        source,
    })?;
    let range = wb
        .worksheet_range(CASE_SHEET)
        .map_err(|source| ValidationError::NoCaseSheet {
            path: path.to_path_buf(),
            source,
        })?;
    // Absolute positions (A1 is (0, 0)), whatever cell the used range starts at.
    let cell = |r: usize, c: u32| u32::try_from(r).ok().and_then(|r| range.get_value((r, c)));
    let text = |d: Option<&Data>| match d {
        Some(Data::String(s)) => s.clone(),
        Some(Data::Empty) | None => String::new(),
        Some(other) => other.to_string(),
    };
    let wrong = |column: char, r: usize, label: &str, expected: &str, found: String| {
        ValidationError::CaseCell {
            path: path.to_path_buf(),
            cell: format!("{column}{}", r + 1),
            label: label.to_string(),
            expected: expected.to_string(),
            found,
        }
    };
    let number = |d: Option<&Data>, column: char, label: &str, r: usize| match d {
        Some(Data::Float(v)) => Ok(Some(*v)),
        Some(Data::Int(v)) => Ok(Some(*v as f64)),
        Some(Data::Empty) | None => Ok(None),
        Some(other) => Err(wrong(column, r, label, "a number", format!("{other:?}"))),
    };
    let mut case = Case {
        name: String::new(),
        kind: CaseKind::Flight,
        source: String::new(),
        measured_apogee_agl_m: None,
        rocketpy_apogee_agl_m: None,
        reference_apogee_agl_m: None,
        reference: String::new(),
        notes: Vec::new(),
        log: Vec::new(),
    };
    let mut in_notes = false;
    let last_row = range.end().map_or(0, |(r, _)| r as usize);
    for r in 0..=last_row {
        let label = text(cell(r, 0));
        let value = cell(r, 1);
        in_notes = label == NOTES || (in_notes && label.is_empty());
        match label.as_str() {
            NAME => case.name = text(value),
            KIND => {
                case.kind = match text(value).as_str() {
                    "flight" => CaseKind::Flight,
                    "published" => CaseKind::Published,
                    other => {
                        let found = format!("{other:?}");
                        return Err(wrong('B', r, "kind", "\"flight\" or \"published\"", found));
                    }
                }
            }
            SOURCE => case.source = text(value),
            REFERENCE => case.reference = text(value),
            MEASURED => case.measured_apogee_agl_m = number(value, 'B', label.as_str(), r)?,
            ROCKETPY => case.rocketpy_apogee_agl_m = number(value, 'B', label.as_str(), r)?,
            REFERENCE_APOGEE => {
                case.reference_apogee_agl_m = number(value, 'B', label.as_str(), r)?
            }
            _ if in_notes && !text(value).is_empty() => case.notes.push(text(value)),
            _ => {}
        }
        if r > 0 {
            if let (Some(t), Some(h)) = (
                number(cell(r, 3), 'D', LOG_TIME, r)?,
                number(cell(r, 4), 'E', LOG_ALTITUDE, r)?,
            ) {
                case.log.push(LogPoint {
                    time_s: t,
                    altitude_agl_m: h,
                });
            }
        }
    }
    let incomplete = |missing: String| ValidationError::CaseIncomplete {
        path: path.to_path_buf(),
        missing,
    };
    if case.name.is_empty() {
        return Err(incomplete(format!(
            "expected the row \"{NAME}\" naming the case (cell A1)"
        )));
    }
    if case.kind == CaseKind::Flight && case.measured_apogee_agl_m.is_none() {
        return Err(incomplete(format!(
            "a flight case needs \"{MEASURED}\": its error is measured against it"
        )));
    }
    Ok(case)
}
