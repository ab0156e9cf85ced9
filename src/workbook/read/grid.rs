//! The sparse grid: one sheet's non-empty cells at their absolute positions, loaded from any
//! format calamine reads (an .xlsx/.xlsm sheet streamed cell by cell), and the choice of the
//! input sheet among a workbook's sheets.

use super::super::cell::{classify, Cell};
use super::super::limits::MAX_CELLS;
use super::super::open::{find_sheet, open_workbook, OpenError};
use super::error::ReadError;
use crate::layout::{layout, CellRef, Layout};
use calamine::{Data, Range, Reader, Sheets, Xlsx, XlsxError};
use std::collections::{BTreeMap, HashMap, HashSet};
use std::io::{Read, Seek};
use std::path::Path;

/// The sheet named "Input" (any case or spacing), else the one with the most known labels
/// (sheets that cannot be loaded, such as chart sheets, count none).
pub(super) fn input_sheet(path: &Path, shown: &str) -> Result<Grid, ReadError> {
    let mut wb = open_workbook(path, false)?;
    let l = layout();
    let names = wb.sheet_names();
    if let Some(name) = find_sheet(&names, &l.sheet) {
        return load_grid(&mut wb, name)
            .map(|g| with_ods_numbers(g, &wb, path))
            .map_err(|e| OpenError::sheet(path, name, e).into());
    }
    let labels = known_labels(l);
    let mut best: Option<(usize, Grid)> = None;
    for name in &names {
        let Ok(grid) = load_grid(&mut wb, name) else {
            continue;
        };
        let score = grid.count_labels(l, &labels);
        if score > 0 && best.as_ref().is_none_or(|(s, _)| score > *s) {
            best = Some((score, grid));
        }
    }
    best.map(|(_, g)| with_ods_numbers(g, &wb, path))
        .ok_or_else(|| ReadError::NoInputSheet {
            path: shown.to_string(),
            sheets: names.join(", "),
        })
}

/// An .ods sheet's cells with the numbers LibreOffice saved as booleans put back (see
/// `workbook::ods`); other formats as they are.
fn with_ods_numbers<RS: Read + Seek>(mut grid: Grid, wb: &Sheets<RS>, path: &Path) -> Grid {
    if matches!(wb, Sheets::Ods(_)) {
        for (row, col, v) in super::super::ods::boolean_numbers(path, &grid.name) {
            grid.insert(row, col, Data::Float(v));
        }
    }
    grid
}

/// One sheet's cells. An .xlsx/.xlsm sheet is streamed cell by cell, so a file with two cells
/// at opposite corners of the sheet costs two cells, not calamine's dense 17-billion-cell range;
/// the other formats come as calamine ranges.
fn load_grid<RS: Read + Seek>(wb: &mut Sheets<RS>, name: &str) -> Result<Grid, calamine::Error> {
    match wb {
        Sheets::Xlsx(x) => xlsx_grid(x, name).map_err(calamine::Error::Xlsx),
        other => other
            .worksheet_range(name)
            .map(|range| Grid::from_range(name, &range)),
    }
}

fn xlsx_grid<RS: Read + Seek>(x: &mut Xlsx<RS>, name: &str) -> Result<Grid, XlsxError> {
    let mut reader = x.worksheet_cells_reader(name)?;
    let mut grid = Grid::empty(name);
    let mut count: u64 = 0;
    while let Some(cell) = reader.next_cell()? {
        count += 1;
        if count > MAX_CELLS {
            return Err(XlsxError::Unexpected(
                "the sheet has more cells than a workbook may have",
            ));
        }
        let (row, col) = cell.get_position();
        grid.insert(row, col, Data::from(cell.get_value().clone()));
    }
    Ok(grid)
}

/// The formulas of one sheet's cells by position (empty when they cannot be read): what a
/// blank cell really holds when a workbook was saved without its formulas' results.
pub(super) fn formulas(path: &Path, sheet: &str) -> HashMap<CellRef, String> {
    let Ok(mut wb) = open_workbook(path, false) else {
        return HashMap::new();
    };
    let Ok(range) = wb.worksheet_formula(sheet) else {
        return HashMap::new();
    };
    let (r0, c0) = range.start().unwrap_or((0, 0));
    range
        .used_cells()
        .filter(|(_, _, f)| !f.trim().is_empty())
        .filter_map(|(r, c, f)| {
            let row = u32::try_from(r).ok()?.checked_add(r0)?;
            let col = u16::try_from(u32::try_from(c).ok()?.checked_add(c0)?).ok()?;
            Some((CellRef::new(row, col), f.clone()))
        })
        .collect()
}

/// Every label variant of every row, normalised.
pub(super) fn known_labels(l: &Layout) -> HashSet<String> {
    l.all_rows()
        .flat_map(|r| r.labels().map(|t| l.normalise(t)))
        .collect()
}

/// The non-empty cells of one sheet at their absolute positions.
#[derive(Debug, Clone)]
pub(super) struct Grid {
    /// The sheet's name, for cell names ("Input!C12").
    pub(super) name: String,
    /// The non-empty cells, row-major.
    pub(super) cells: BTreeMap<CellRef, Data>,
    /// The last row holding a cell.
    pub(super) last_row: u32,
}

impl Grid {
    /// The cells of a calamine range. calamine 0.32 mis-sizes the blank rows of an ODS sheet
    /// whose first columns are empty (each blank row gets the leading empty columns again, which
    /// shifts every later row); a range whose cell count does not match its size is decoded
    /// with that in mind.
    fn from_range(name: &str, range: &Range<Data>) -> Grid {
        let (height, width) = range.get_size();
        let start = range.start().unwrap_or((0, 0));
        let flat: Vec<&Data> = range.cells().map(|(_, _, d)| d).collect();
        let rows = if flat.len() == height * width {
            flat.chunks(width.max(1)).map(<[&Data]>::to_vec).collect()
        } else {
            let leading = usize::try_from(start.1).unwrap_or(0);
            decode_padded_rows(&flat, width, leading)
                .unwrap_or_else(|| flat.chunks(width.max(1)).map(<[&Data]>::to_vec).collect())
        };
        let mut grid = Grid::empty(name);
        for (r, row) in rows.iter().enumerate() {
            for (c, d) in row.iter().enumerate() {
                let row = u32::try_from(r).ok().and_then(|r| r.checked_add(start.0));
                let col = u32::try_from(c).ok().and_then(|c| c.checked_add(start.1));
                if let (Some(row), Some(col)) = (row, col) {
                    grid.insert(row, col, (*d).clone());
                }
            }
        }
        grid
    }

    fn empty(name: &str) -> Grid {
        Grid {
            name: name.to_string(),
            cells: BTreeMap::new(),
            last_row: 0,
        }
    }

    /// Keep a non-empty cell (columns beyond what a sheet can have are dropped).
    fn insert(&mut self, row: u32, col: u32, d: Data) {
        if matches!(d, Data::Empty) {
            return;
        }
        if let Ok(col) = u16::try_from(col) {
            self.cells.insert(CellRef::new(row, col), d);
            self.last_row = self.last_row.max(row);
        }
    }

    pub(super) fn get(&self, at: CellRef) -> &Data {
        self.cells.get(&at).unwrap_or(&Data::Empty)
    }

    pub(super) fn is_blank(&self, at: CellRef) -> bool {
        matches!(classify(self.get(at)), Cell::Blank)
    }

    pub(super) fn text(&self, at: CellRef) -> Option<&str> {
        match self.get(at) {
            Data::String(s) if !s.trim().is_empty() => Some(s.trim()),
            _ => None,
        }
    }

    /// How many distinct known labels the sheet carries.
    fn count_labels(&self, l: &Layout, labels: &HashSet<String>) -> usize {
        let found: HashSet<String> = self
            .cells
            .values()
            .filter_map(|d| match d {
                Data::String(s) => Some(l.normalise(s)),
                _ => None,
            })
            .filter(|n| labels.contains(n))
            .collect();
        found.len()
    }
}

/// Rows of width `width` from the flat cells of calamine's mis-sized ODS range: a row whose
/// first `width` cells are all empty can only be one of the padded blank rows (a data row has a
/// non-empty cell within its width), so it spans `width + leading` cells. `None` when the
/// cells do not decode that way.
fn decode_padded_rows<'d>(
    flat: &[&'d Data],
    width: usize,
    leading: usize,
) -> Option<Vec<Vec<&'d Data>>> {
    if width == 0 || leading == 0 {
        return None;
    }
    let mut rows = Vec::new();
    let mut i = 0;
    while i < flat.len() {
        let row = flat.get(i..i + width)?;
        if row.iter().all(|d| matches!(d, Data::Empty)) {
            i += width + leading;
            rows.push(vec![&Data::Empty; width]);
        } else {
            i += width;
            rows.push(row.to_vec());
        }
    }
    (i == flat.len()).then_some(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padded_ods_rows_decode() {
        let (e, x) = (Data::Empty, Data::Float(1.0));
        // Width 2, one leading empty column: a data row, a padded blank row (3 cells), a data row.
        let flat = vec![&x, &e, &e, &e, &e, &e, &x];
        let rows = decode_padded_rows(&flat, 2, 1).unwrap();
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[2], vec![&e, &x]);
        assert!(decode_padded_rows(&flat[..6], 2, 1).is_none());
    }
}
