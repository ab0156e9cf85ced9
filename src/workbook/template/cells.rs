//! Writing one cell of the Input or launcher angles sheet: the class colours and number
//! formats, a plain value, a formula with its cached result.

use crate::layout::{CellRef, Class, Layout};
use rust_xlsxwriter::{Color, Format, FormatBorder, Formula, Worksheet, XlsxError};

/// A cell's content before it is written.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum CellValue {
    Number(f64),
    Bool(bool),
    Text(String),
    /// Excel's #N/A: a Figure 12 row of a phase that is not flown.
    NotAvailable,
    Blank,
}

impl CellValue {
    /// The cached result text of a formula cell.
    pub(super) fn as_result(&self) -> String {
        match self {
            CellValue::Number(v) if v.is_finite() => v.to_string(),
            CellValue::Number(_) => "#NUM!".into(),
            CellValue::Bool(true) => "TRUE".into(),
            CellValue::Bool(false) => "FALSE".into(),
            CellValue::Text(t) => t.clone(),
            CellValue::NotAvailable => "#N/A".into(),
            CellValue::Blank => String::new(),
        }
    }
}

/// A fill in a class colour with a thin border.
pub(super) fn class_format(l: &Layout, class: Class) -> Format {
    let base = Format::new()
        .set_background_color(Color::from(l.colours.of(class)))
        .set_border(FormatBorder::Thin);
    match class {
        Class::Title => base.set_bold().set_font_size(12),
        Class::Header => base.set_bold().set_text_wrap(),
        Class::Guidance => base.set_italic(),
        _ => base,
    }
}

/// The value-cell format of a class and optional number format.
pub(super) fn value_format(l: &Layout, class: Class, num_format: Option<&str>) -> Format {
    let f = class_format(l, class);
    match (num_format, class) {
        (Some(n), _) => f.set_num_format(n),
        (None, Class::Computed) => f.set_num_format("0.0000"),
        _ => f,
    }
}

/// A plain value into a cell.
pub(super) fn write_value(
    ws: &mut Worksheet,
    at: CellRef,
    v: &CellValue,
    fmt: &Format,
) -> Result<(), XlsxError> {
    match v {
        CellValue::Number(n) => ws.write_number_with_format(at.row, at.col, *n, fmt),
        // Excel shows booleans as TRUE/FALSE whatever the format; LibreOffice stores them as
        // numbers and needs the format to show TRUE/FALSE rather than 1/0 (a FALSE deployment
        // time would otherwise read as "0 s").
        CellValue::Bool(b) => {
            let f = fmt.clone().set_num_format("\"TRUE\";\"TRUE\";\"FALSE\"");
            ws.write_boolean_with_format(at.row, at.col, *b, &f)
        }
        CellValue::Text(t) => ws.write_string_with_format(at.row, at.col, t, fmt),
        CellValue::NotAvailable => {
            let f = Formula::new("NA()").set_result("#N/A");
            ws.write_formula_with_format(at.row, at.col, f, fmt)
        }
        CellValue::Blank => ws.write_blank(at.row, at.col, fmt),
    }
    .map(|_| ())
}
