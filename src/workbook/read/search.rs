//! The label-searchable sheet: a grid indexed by normalised text, answering where a label is,
//! where its value is, where a table's header row and columns are, and which stage block a cell
//! belongs to. It knows the layout's search rules but no deck field.

use super::super::cell::{classify, number_text, Cell};
use super::grid::{known_labels, Grid};
use crate::label::squash;
use crate::layout::{CellRef, Layout, Table};
use calamine::Data;
use std::collections::{HashMap, HashSet};

/// A label found on the sheet.
#[derive(Debug, Clone, Copy)]
pub(super) struct Hit<'g> {
    pub(super) at: CellRef,
    pub(super) text: &'g str,
}

/// A table's header row found on the sheet: the anchor cell and its columns' absolute indices.
#[derive(Debug, Clone)]
pub(super) struct TableHit {
    pub(super) anchor: CellRef,
    pub(super) columns: HashMap<String, u16>,
}

/// A sheet indexed for label search.
pub(super) struct Sheet<'a> {
    pub(super) layout: &'a Layout,
    pub(super) grid: &'a Grid,
    /// Normalised text of every text cell → its cells, row-major.
    by_text: HashMap<String, Vec<CellRef>>,
    labels: HashSet<String>,
    headings: Vec<(CellRef, usize)>,
}

impl<'a> Sheet<'a> {
    pub(super) fn new(layout: &'a Layout, grid: &'a Grid) -> Sheet<'a> {
        let mut by_text: HashMap<String, Vec<CellRef>> = HashMap::new();
        let mut headings = Vec::new();
        for (at, d) in &grid.cells {
            if let Data::String(s) = d {
                by_text.entry(layout.normalise(s)).or_default().push(*at);
                if let Some(n) = stage_heading(s) {
                    headings.push((*at, n));
                }
            }
        }
        Sheet {
            layout,
            grid,
            by_text,
            labels: known_labels(layout),
            headings,
        }
    }

    /// "Input!C12".
    pub(super) fn cell_name(&self, at: CellRef) -> String {
        format!("{}!{}", self.grid.name, at)
    }

    /// The cells whose text matches a label or one of its alternatives, the first variant found.
    pub(super) fn find_label<'s>(
        &'s self,
        variants: impl Iterator<Item = &'s str>,
    ) -> Vec<Hit<'a>> {
        for v in variants {
            if let Some(cells) = self.by_text.get(&self.layout.normalise(v)) {
                return cells
                    .iter()
                    .filter_map(|at| self.grid.text(*at).map(|text| Hit { at: *at, text }))
                    .collect();
            }
        }
        Vec::new()
    }

    /// Where a label's value is: under the block's "Value" header, else the first non-empty
    /// cell to its right (a units text there means the value is blank: the cell right of the
    /// label).
    pub(super) fn value_cell(&self, label: CellRef, units: &str) -> CellRef {
        if let Some(col) = self.value_column(label) {
            return CellRef::new(label.row, col);
        }
        let n = &self.layout.normalise;
        for k in 1..=n.value_search_columns {
            let at = label.right(k);
            if self.grid.is_blank(at) {
                continue;
            }
            let is_units = self
                .grid
                .text(at)
                .is_some_and(|t| n.is_unit(t) || (!units.is_empty() && squash(t) == squash(units)));
            return if is_units { label.right(1) } else { at };
        }
        self.value_left_of(label, units).unwrap_or(label.right(1))
    }

    /// Legacy rows put the description right of the value ("dt | 0.05 | s | General
    /// Integration Time Step", manual Figure 7): with nothing to the right of the label, the
    /// nearest number or boolean to its left (over a units text) is the value.
    fn value_left_of(&self, label: CellRef, units: &str) -> Option<CellRef> {
        let n = &self.layout.normalise;
        for k in 1..=n.value_search_columns.min(label.col) {
            let at = CellRef::new(label.row, label.col - k);
            match classify(self.grid.get(at)) {
                Cell::Blank => continue,
                Cell::Number(_) | Cell::Bool(_) => return Some(at),
                Cell::Text(t)
                    if n.is_unit(t) || (!units.is_empty() && squash(t) == squash(units)) =>
                {
                    continue
                }
                Cell::Text(t) if number_text(t, "").is_ok() => return Some(at),
                _ => return None,
            }
        }
        None
    }

    /// The "Value" column of the block a label is in: up the label column over labels and
    /// blanks to a "Parameter(s)" header whose row has a "Value" header to the right.
    fn value_column(&self, label: CellRef) -> Option<u16> {
        let n = &self.layout.normalise;
        let is = |words: &[String], text: &str| {
            let t = self.layout.normalise(text);
            words.iter().any(|w| self.layout.normalise(w) == t)
        };
        let top = label.row.saturating_sub(n.header_search_rows);
        for row in (top..label.row).rev() {
            let at = CellRef::new(row, label.col);
            if self.grid.is_blank(at) {
                continue;
            }
            let text = self.grid.text(at)?;
            if is(&n.parameter, text) {
                return (1..=n.value_search_columns).find_map(|k| {
                    let h = at.right(k);
                    self.grid.text(h).filter(|t| is(&n.value, t)).map(|_| h.col)
                });
            }
            if !self.labels.contains(&self.layout.normalise(text)) {
                return None;
            }
        }
        None
    }

    /// Every header row of a table on the sheet, with its columns found.
    pub(super) fn find_tables(&self, t: &Table) -> Vec<TableHit> {
        let Some((_, anchor)) = t.anchor_column() else {
            return Vec::new();
        };
        let mut hits: Vec<CellRef> = anchor
            .headers()
            .filter_map(|h| self.by_text.get(&self.layout.normalise(h)))
            .flatten()
            .copied()
            .collect();
        hits.sort();
        hits.dedup();
        hits.into_iter()
            .map(|at| TableHit {
                anchor: at,
                columns: self.table_columns(t, at),
            })
            .collect()
    }

    /// Each column's header on the anchor's row: the matching cell nearest the anchor.
    pub(super) fn table_columns(&self, t: &Table, anchor: CellRef) -> HashMap<String, u16> {
        let mut out = HashMap::new();
        for col in t.columns.iter().filter(|c| !c.is_spacer()) {
            let names: HashSet<String> = col.headers().map(|h| self.layout.normalise(h)).collect();
            let best = self
                .grid
                .cells
                .range(CellRef::new(anchor.row, 0)..=CellRef::new(anchor.row, u16::MAX))
                .filter(|(_, d)| matches!(d, Data::String(s) if names.contains(&self.layout.normalise(s))))
                .map(|(at, _)| at.col)
                .min_by_key(|c| c.abs_diff(anchor.col));
            if let Some(c) = best {
                out.insert(col.id.clone(), c);
            }
        }
        out
    }

    /// Give each item to the stage of the nearest heading above it; items no heading is above
    /// go, in sheet order, to stages 1, 2, 3.
    pub(super) fn assign<T>(&self, items: Vec<T>, at: impl Fn(&T) -> CellRef) -> Vec<(usize, T)> {
        let mut next = 1;
        let mut out = Vec::new();
        for item in items {
            match self.nearest_heading(at(&item)) {
                Some(n) => out.push((n, item)),
                None if next <= 3 => {
                    out.push((next, item));
                    next += 1;
                }
                None => {}
            }
        }
        out
    }

    /// The stage of the nearest "Stage N" heading above a cell, preferring those above and left
    /// (a block's heading is its top-left cell); distance counts rows plus columns.
    fn nearest_heading(&self, at: CellRef) -> Option<usize> {
        let above = self.headings.iter().filter(|(h, _)| h.row <= at.row);
        let distance = |h: &CellRef| (at.row - h.row) + u32::from(h.col.abs_diff(at.col));
        let left = above
            .clone()
            .filter(|(h, _)| h.col <= at.col)
            .min_by_key(|(h, _)| distance(h));
        left.or_else(|| above.min_by_key(|(h, _)| distance(h)))
            .map(|(_, n)| *n)
    }
}

/// "Stage 2 (2nd rocket section)" → 2: a stage block heading.
fn stage_heading(text: &str) -> Option<usize> {
    let t = text.trim().to_lowercase();
    let rest = t.strip_prefix("stage")?.trim_start();
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    let n: usize = digits.parse().ok()?;
    (1..=3).contains(&n).then_some(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_headings() {
        assert_eq!(stage_heading("Stage 1 (1st rocket section)"), Some(1));
        assert_eq!(stage_heading("STAGE2"), Some(2));
        assert_eq!(stage_heading("stage 12"), None);
        assert_eq!(stage_heading("First Stage Coasting Flight"), None);
        assert_eq!(stage_heading("Stage"), None);
    }
}
