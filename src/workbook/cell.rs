//! The one cell-to-value parser: a calamine cell as a number, boolean or text, with numbers
//! stored as text accepted ("12.5", " 12 ") and a comma refused as ambiguous (model §12). The
//! reader and `compare` read cells here.

use crate::label::squash;
use calamine::Data;
use std::fmt;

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

/// A cell that does not hold what belongs there: what it shows, what was expected and, where
/// there is more to say, how to put it right.
#[derive(Debug, Clone, PartialEq)]
pub struct CellProblem {
    /// What the cell shows ("the text \"abc\"", "a blank cell").
    pub found: String,
    /// What belongs there ("a number (ft)", "TRUE or FALSE").
    pub expected: String,
    /// How to put it right, when `expected` does not say it all.
    pub fix: Option<String>,
}

impl CellProblem {
    /// A cell showing `cell` where `expected` belongs.
    pub fn new(cell: &Cell, expected: impl Into<String>) -> CellProblem {
        CellProblem {
            found: shown(cell),
            expected: expected.into(),
            fix: None,
        }
    }
}

impl fmt::Display for CellProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "found {}, expected {}", self.found, self.expected)?;
        match &self.fix {
            Some(fix) => write!(f, ": {fix}"),
            None => Ok(()),
        }
    }
}

/// A number from a number cell or a number stored as text; `None` for a blank.
pub fn number(cell: &Cell, expected: &str) -> Result<Option<f64>, CellProblem> {
    match cell {
        Cell::Blank => Ok(None),
        Cell::Number(v) if v.is_finite() => Ok(Some(*v)),
        Cell::Text(t) => number_text(t, expected).map(Some),
        other => Err(CellProblem::new(other, expected)),
    }
}

/// "12.5", " 12 ", "-1e3": a decimal number typed as text. A comma is refused: "1,898" is a
/// thousands separator in one locale and a decimal comma in another.
pub fn number_text(t: &str, expected: &str) -> Result<f64, CellProblem> {
    let s = t.trim();
    let problem = CellProblem::new(&Cell::Text(s), expected);
    if s.contains(',') {
        return Err(CellProblem {
            fix: Some(
                "a comma is ambiguous (thousands separator or decimal comma); type the number \
                 without it, with a decimal point"
                    .into(),
            ),
            ..problem
        });
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(problem),
    }
}

/// TRUE/FALSE from an Excel boolean, the text in any case, or the numbers 1 and 0: BIFF .xls
/// files from LibreOffice and old Excel, and LibreOffice's .xlsx, store TRUE()/FALSE() results
/// as 1/0; `None` for a blank.
pub fn boolean(cell: &Cell) -> Result<Option<bool>, CellProblem> {
    match cell {
        Cell::Blank => Ok(None),
        Cell::Bool(b) => Ok(Some(*b)),
        Cell::Number(v) if *v == 1.0 => Ok(Some(true)),
        Cell::Number(v) if *v == 0.0 => Ok(Some(false)),
        Cell::Number(_) => Err(CellProblem::new(
            cell,
            "TRUE or FALSE (or 1 for TRUE, 0 for FALSE)",
        )),
        Cell::Text(t) => match squash(t).as_str() {
            "true" => Ok(Some(true)),
            "false" => Ok(Some(false)),
            _ => Err(CellProblem::new(cell, "TRUE or FALSE")),
        },
        other => Err(CellProblem::new(other, "TRUE or FALSE")),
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
        let comma = number(&Cell::Text(" 1,898 "), "a number (ft)").unwrap_err();
        assert_eq!(comma.found, "the text \"1,898\"");
        assert_eq!(comma.expected, "a number (ft)");
        assert!(comma.fix.as_deref().is_some_and(|f| f.contains("comma")));
        assert!(comma
            .to_string()
            .starts_with("found the text \"1,898\", expected a number (ft): a comma"));
        let word = number(&Cell::Text("abc"), "x").unwrap_err();
        assert_eq!(word.to_string(), "found the text \"abc\", expected x");
        assert_eq!(word.fix, None);
        assert!(number(&Cell::Text("NaN"), "x").is_err());
        assert!(number(&Cell::Bool(true), "x").is_err());
        assert_eq!(number(&Cell::Blank, "x"), Ok(None));
    }

    #[test]
    fn booleans_in_any_case() {
        assert_eq!(boolean(&Cell::Text("true")), Ok(Some(true)));
        assert_eq!(boolean(&Cell::Text(" FALSE ")), Ok(Some(false)));
        assert_eq!(boolean(&Cell::Bool(true)), Ok(Some(true)));
        assert_eq!(
            boolean(&Cell::Text("yes")).unwrap_err().found,
            "the text \"yes\""
        );
        // .xls and LibreOffice's .xlsx keep TRUE()/FALSE() as 1/0; other numbers stay errors.
        assert_eq!(boolean(&Cell::Number(1.0)), Ok(Some(true)));
        assert_eq!(boolean(&Cell::Number(0.0)), Ok(Some(false)));
        assert!(boolean(&Cell::Number(2.0))
            .unwrap_err()
            .expected
            .contains("1 for TRUE"));
        assert!(boolean(&Cell::Number(0.5)).is_err());
    }

    #[test]
    fn number_of_a_calamine_cell() {
        assert_eq!(number_of(&Data::Int(3)), Some(3.0));
        assert_eq!(number_of(&Data::String(" 2.5 ".into())), Some(2.5));
        assert_eq!(number_of(&Data::String("TALO".into())), None);
        assert_eq!(number_of(&Data::Empty), None);
    }
}
