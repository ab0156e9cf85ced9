//! Writing one cell of the Input or launcher angles sheet: the class colours and number
//! formats, a plain value, a formula with its cached result.

use crate::layout::{CellRef, Class, Layout};
use rust_xlsxwriter::{Color, Format, FormatBorder, Formula, Worksheet, XlsxError};

/// A cell's content before it is written.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum CellValue {
    Number(f64),
    Bool(bool),
    /// FALSE in a cell that takes a number or FALSE (DT_MC, a trigger altitude): written as a
    /// boolean, with a number format that shows any number typed over it as that number.
    FalseOrNumber,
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
            CellValue::Bool(false) | CellValue::FalseOrNumber => "FALSE".into(),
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

/// The number format of a TRUE/FALSE cell: LibreOffice stores booleans as numbers.
pub(super) const BOOL_FORMAT: &str = "\"TRUE\";\"TRUE\";\"FALSE\"";

/// The number format of a number-or-FALSE cell.
pub(super) const FALSE_OR_NUMBER_FORMAT: &str = "General;-General;\"FALSE\"";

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
            let f = fmt.clone().set_num_format(BOOL_FORMAT);
            ws.write_boolean_with_format(at.row, at.col, *b, &f)
        }
        // Not the TRUE/FALSE format: LibreOffice takes a cell with that format for a boolean
        // and saves a 60 typed into it as `boolean-value="60"`, shown as TRUE and read as
        // FALSE. With this one a typed number stays a number in every format, and FALSE (0)
        // still shows as FALSE.
        CellValue::FalseOrNumber => {
            let f = fmt.clone().set_num_format(FALSE_OR_NUMBER_FORMAT);
            ws.write_boolean_with_format(at.row, at.col, false, &f)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::{layout, Kind};

    /// A number-or-FALSE cell's FALSE carries the format under which a typed number stays a
    /// number (LibreOffice saves a number under the TRUE/FALSE format as a boolean); a
    /// TRUE/FALSE cell keeps the format that shows its 1/0 as TRUE/FALSE.
    #[test]
    fn a_number_or_false_cell_is_not_formatted_as_a_boolean() {
        let l = layout();
        assert!(l.rows.iter().any(|r| r.kind == Kind::NumberOrFalse));
        let mut wb = rust_xlsxwriter::Workbook::new();
        let deck = crate::deck::example::manual_single_stage();
        let shown = crate::sim::Prepared::unvalidated(deck, Default::default());
        super::super::add_input_sheets(&mut wb, &shown).unwrap();
        let bytes = wb.save_to_buffer().unwrap();
        let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).unwrap();
        let mut styles = String::new();
        std::io::Read::read_to_string(&mut zip.by_name("xl/styles.xml").unwrap(), &mut styles)
            .unwrap();
        let quoted = |f: &str| f.replace('"', "&quot;");
        assert!(styles.contains(&quoted(FALSE_OR_NUMBER_FORMAT)), "{styles}");
        assert!(styles.contains(&quoted(BOOL_FORMAT)), "{styles}");
    }
}
