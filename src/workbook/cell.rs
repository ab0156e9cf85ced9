//! The one cell-to-value parser: a calamine cell as a number, boolean or text, with numbers
//! stored as text accepted ("12.5", " 12 ") and a comma refused as ambiguous (model §12). The
//! reader and `compare` read cells here.

use crate::label::squash;
use calamine::Data;

/// A cell's content as the reader sees it.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell<'a> {
    /// Empty, or only spaces.
    Blank,
    /// A number (dates as their serial number).
    Number(f64),
    /// An Excel boolean.
    Bool(bool),
    /// Text.
    Text(&'a str),
    /// An Excel error value (#DIV/0!, #N/A).
    Error(String),
}

/// What a calamine cell holds.
pub fn classify(d: &Data) -> Cell<'_> {
    match d {
        Data::Empty => Cell::Blank,
        Data::Int(i) => Cell::Number(*i as f64),
        Data::Float(f) => Cell::Number(*f),
        Data::Bool(b) => Cell::Bool(*b),
        Data::DateTime(dt) => Cell::Number(dt.as_f64()),
        Data::String(s) | Data::DateTimeIso(s) | Data::DurationIso(s) => {
            if s.trim().is_empty() {
                Cell::Blank
            } else {
                Cell::Text(s)
            }
        }
        Data::Error(e) => Cell::Error(e.to_string()),
    }
}

/// What a cell shows, for messages.
pub fn shown(cell: &Cell) -> String {
    match cell {
        Cell::Blank => "a blank cell".into(),
        Cell::Number(v) => format!("the number {v}"),
        Cell::Bool(true) => "TRUE".into(),
        Cell::Bool(false) => "FALSE".into(),
        Cell::Text(t) => format!("the text {:?}", t.trim()),
        Cell::Error(e) => format!("the Excel error {e}"),
    }
}

/// A number from a number cell or a number stored as text; `None` for a blank.
pub fn number(cell: &Cell, expected: &str) -> Result<Option<f64>, String> {
    match cell {
        Cell::Blank => Ok(None),
        Cell::Number(v) if v.is_finite() => Ok(Some(*v)),
        Cell::Text(t) => number_text(t, expected).map(Some),
        other => Err(format!("found {}, expected {expected}", shown(other))),
    }
}

/// "12.5", " 12 ", "-1e3": a decimal number typed as text. A comma is refused: "1,898" is a
/// thousands separator in one locale and a decimal comma in another.
pub fn number_text(t: &str, expected: &str) -> Result<f64, String> {
    let s = t.trim();
    if s.contains(',') {
        return Err(format!(
            "found the text {s:?}, expected {expected}: a comma is ambiguous (thousands \
             separator or decimal comma); type the number without it, with a decimal point"
        ));
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("found the text {s:?}, expected {expected}")),
    }
}

/// TRUE/FALSE from an Excel boolean or the text in any case; `None` for a blank.
pub fn boolean(cell: &Cell) -> Result<Option<bool>, String> {
    match cell {
        Cell::Blank => Ok(None),
        Cell::Bool(b) => Ok(Some(*b)),
        Cell::Text(t) => match squash(t).as_str() {
            "true" => Ok(Some(true)),
            "false" => Ok(Some(false)),
            _ => Err(format!("found {}, expected TRUE or FALSE", shown(cell))),
        },
        other => Err(format!("found {}, expected TRUE or FALSE", shown(other))),
    }
}

/// A cell as a finite number, if it holds one (a number, or a number stored as text).
pub fn number_of(d: &Data) -> Option<f64> {
    number(&classify(d), "a number").ok().flatten()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_stored_as_text() {
        assert_eq!(number(&Cell::Text(" 12.5 "), "x"), Ok(Some(12.5)));
        assert_eq!(number(&Cell::Text("-1e3"), "x"), Ok(Some(-1000.0)));
        assert!(number(&Cell::Text("1,898"), "x")
            .unwrap_err()
            .contains("comma"));
        assert!(number(&Cell::Text("abc"), "x")
            .unwrap_err()
            .contains("\"abc\""));
        assert!(number(&Cell::Text("NaN"), "x").is_err());
        assert!(number(&Cell::Bool(true), "x").is_err());
        assert_eq!(number(&Cell::Blank, "x"), Ok(None));
    }

    #[test]
    fn booleans_in_any_case() {
        assert_eq!(boolean(&Cell::Text("true")), Ok(Some(true)));
        assert_eq!(boolean(&Cell::Text(" FALSE ")), Ok(Some(false)));
        assert_eq!(boolean(&Cell::Bool(true)), Ok(Some(true)));
        assert!(boolean(&Cell::Text("yes")).unwrap_err().contains("\"yes\""));
        assert!(boolean(&Cell::Number(1.0)).is_err());
    }

    #[test]
    fn number_of_a_calamine_cell() {
        assert_eq!(number_of(&Data::Int(3)), Some(3.0));
        assert_eq!(number_of(&Data::String(" 2.5 ".into())), Some(2.5));
        assert_eq!(number_of(&Data::String("TALO".into())), None);
        assert_eq!(number_of(&Data::Empty), None);
    }
}
