//! A table taken from any workbook calamine opens — `Sheet!A1:C40` or a whole sheet — as rows of
//! text, so the converters can read thrust and drag sheets inside old workbooks.

use super::open::{find_sheet, guarded, open_workbook, OpenError};
use calamine::{Data, Reader};
use std::path::{Path, PathBuf};

/// Why a workbook table could not be taken.
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum RangeError {
    /// The spec is not `SHEET!A1:C40` or a sheet name.
    #[error("'{spec}': expected SHEET!A1:C40 or a sheet name")]
    BadSpec {
        /// The spec given.
        spec: String,
    },
    /// The range part is not a cell range.
    #[error("'{spec}': '{range}' is not a cell range like A1:C40")]
    BadRange {
        /// The spec given.
        spec: String,
        /// Its range part.
        range: String,
    },
    /// The workbook could not be opened or the sheet loaded.
    #[error(transparent)]
    Workbook(#[from] OpenError),
    /// The workbook has no such sheet.
    #[error("{}: no sheet '{sheet}' (sheets: {})", path.display(), sheets.join(", "))]
    NoSheet {
        /// The file.
        path: PathBuf,
        /// The sheet asked for.
        sheet: String,
        /// The sheets it has.
        sheets: Vec<String>,
    },
    /// The range holds no cells.
    #[error("{}: {spec} is empty", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
        /// The spec given.
        spec: String,
    },
}

/// Parse "A1" (any case, `$` anchors allowed) into 0-based (row, column).
fn cell_ref(a1: &str) -> Option<(u32, u32)> {
    let c = crate::layout::CellRef::parse(&a1.trim().replace('$', "").to_ascii_uppercase())?;
    Some((c.row, u32::from(c.col)))
}

/// Top-left and bottom-right (row, column), 0-based.
type Corners = ((u32, u32), (u32, u32));

/// Split `'Sheet name'!A1:C40` into the sheet and the optional corners.
fn parse_spec(spec: &str) -> Result<(String, Option<Corners>), RangeError> {
    let (sheet, range) = match spec.rsplit_once('!') {
        Some((s, r)) => (s, Some(r)),
        None => (spec, None),
    };
    let sheet = sheet.trim().trim_matches('\'').to_string();
    if sheet.is_empty() {
        return Err(RangeError::BadSpec {
            spec: spec.to_string(),
        });
    }
    let corners = match range {
        None => None,
        Some(r) => {
            let (a, b) = r.split_once(':').unwrap_or((r, r));
            match (cell_ref(a), cell_ref(b)) {
                (Some(a), Some(b)) => {
                    Some(((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1))))
                }
                _ => {
                    return Err(RangeError::BadRange {
                        spec: spec.to_string(),
                        range: r.to_string(),
                    })
                }
            }
        }
    };
    Ok((sheet, corners))
}

fn cell_text(d: &Data) -> String {
    match d {
        Data::Empty => String::new(),
        Data::Float(f) => format!("{f}"),
        Data::Int(i) => i.to_string(),
        Data::Bool(b) => b.to_string().to_uppercase(),
        other => other.to_string(),
    }
}

/// The rows of a workbook table as text (trailing empty rows dropped).
pub fn read_range(file: &Path, spec: &str) -> Result<Vec<Vec<String>>, RangeError> {
    // calamine parses untrusted bytes: a panic inside it becomes an error naming the file.
    guarded(file, || read_range_unguarded(file, spec))
}

fn read_range_unguarded(file: &Path, spec: &str) -> Result<Vec<Vec<String>>, RangeError> {
    let (sheet, corners) = parse_spec(spec)?;
    let mut wb = open_workbook(file, true)?;
    let names = wb.sheet_names();
    let Some(name) = find_sheet(&names, &sheet).cloned() else {
        return Err(RangeError::NoSheet {
            path: file.to_path_buf(),
            sheet,
            sheets: names,
        });
    };
    let range = wb
        .worksheet_range(&name)
        .map_err(|e| OpenError::sheet(file, &name, e))?;
    let range = match corners {
        Some((a, b)) => range.range(a, b),
        None => range,
    };
    let mut rows: Vec<Vec<String>> = range
        .rows()
        .map(|r| r.iter().map(cell_text).collect())
        .collect();
    while rows.last().is_some_and(|r| r.iter().all(String::is_empty)) {
        rows.pop();
    }
    if rows.is_empty() {
        return Err(RangeError::Empty {
            path: file.to_path_buf(),
            spec: spec.to_string(),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs() {
        assert_eq!(cell_ref("A1"), Some((0, 0)));
        assert_eq!(cell_ref("$C$40"), Some((39, 2)));
        assert_eq!(cell_ref("AA10"), Some((9, 26)));
        assert_eq!(cell_ref("10"), None);
        assert_eq!(cell_ref("A0"), None);
        let (s, c) = parse_spec("'Drag Data'!B2:C9").unwrap();
        assert_eq!(s, "Drag Data");
        assert_eq!(c, Some(((1, 1), (8, 2))));
        assert!(parse_spec("Motor").unwrap().1.is_none());
        assert!(parse_spec("X!A1:ZZ").is_err());
    }
}
