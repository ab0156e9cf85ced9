//! The label-searchable sheet: a grid indexed by normalised text, answering where a label is,
//! where its value is, where a table's header row and columns are, and which stage block a cell
//! belongs to. It knows the layout's search rules but no deck field.

use super::super::cell::{classify, number_text, Cell};
use super::grid::{known_labels, Grid};
use super::words::{likeness, score, Score, Words};
use crate::label::squash;
use crate::layout::{CellRef, Layout, Row, Table};
use calamine::Data;
use std::cell::OnceCell;
use std::collections::{HashMap, HashSet};
use std::ops::RangeInclusive;

/// The most text cells a sheet may have for its labels to be searched by their words (a SKYAERO
/// input sheet has a few hundred).
const MAX_WORD_SEARCH_TEXTS: usize = 20_000;

/// A label found on the sheet.
#[derive(Debug, Clone, Copy)]
pub(super) struct Hit<'g> {
    pub(super) at: CellRef,
    pub(super) text: &'g str,
}

/// A table's header row found on the sheet: the anchor cell and its columns' absolute indices.
#[derive(Debug, Clone, Default)]
pub(super) struct TableHit {
    pub(super) anchor: CellRef,
    pub(super) columns: HashMap<String, u16>,
    /// Input columns the table does not have (a table found by its content, narrower than the
    /// manual's): each row takes the column's default.
    pub(super) absent: Vec<String>,
}

/// Where a table the reader took lies: its header row down to its last data row.
#[derive(Debug, Clone)]
pub(super) struct Claimed {
    rows: RangeInclusive<u32>,
    cols: RangeInclusive<u16>,
}

impl Claimed {
    /// The cells of a table read from `hit` with `rows` data rows (a blank row under the header
    /// row is allowed for).
    pub(super) fn of(hit: &TableHit, rows: usize) -> Option<Claimed> {
        let first = *hit.columns.values().min()?;
        let last = *hit.columns.values().max()?;
        let end = hit
            .anchor
            .row
            .saturating_add(u32::try_from(rows).unwrap_or(u32::MAX))
            .saturating_add(2);
        Some(Claimed {
            rows: hit.anchor.row..=end,
            cols: first.min(hit.anchor.col)..=last.max(hit.anchor.col),
        })
    }

    pub(super) fn holds(&self, at: CellRef) -> bool {
        self.rows.contains(&at.row) && self.cols.contains(&at.col)
    }
}

/// A sheet indexed for label search.
pub(super) struct Sheet<'a> {
    pub(super) layout: &'a Layout,
    pub(super) grid: &'a Grid,
    /// Normalised text of every text cell → its cells, row-major.
    by_text: HashMap<String, Vec<CellRef>>,
    labels: HashSet<String>,
    /// Every table column header and alternative, normalised.
    headers: HashSet<String>,
    /// Every row's note as the template writes it, normalised: a note describes its row and is
    /// never matched to a row by its words.
    notes: HashSet<String>,
    headings: Vec<(CellRef, usize)>,
    /// Every row's label and alternatives, normalised → the rows' keys: a label is told from
    /// another row's without normalising the layout again for every cell.
    label_keys: HashMap<String, Vec<&'a str>>,
    /// Every text cell's words, computed on the first search by words.
    words: OnceCell<Vec<(CellRef, Words)>>,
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
        let tables = [
            &layout.phases,
            &layout.weights,
            &layout.wind,
            &layout.acknowledgements,
        ]
        .into_iter()
        .chain(&layout.stages.tables);
        let headers = tables
            .flat_map(|t| &t.columns)
            .flat_map(|c| c.headers().map(|h| layout.normalise(h)))
            .filter(|h| !h.is_empty())
            .collect();
        let notes = layout
            .all_rows()
            .flat_map(|r| (0..3).map(|i| layout.normalise(&layout.stages.fill(&r.note, i))))
            .filter(|n| !n.is_empty())
            .collect();
        let mut label_keys: HashMap<String, Vec<&'a str>> = HashMap::new();
        for r in layout.all_rows() {
            for l in r.labels() {
                label_keys
                    .entry(layout.normalise(l))
                    .or_default()
                    .push(r.key.as_str());
            }
        }
        Sheet {
            layout,
            grid,
            by_text,
            label_keys,
            labels: known_labels(layout),
            headers,
            notes,
            headings,
            words: OnceCell::new(),
        }
    }

    /// Every text cell's words; none on a sheet with more text cells than a SKYAERO input
    /// sheet could have, where a search by words would take too long (labels are then matched
    /// as spelled only).
    fn text_words(&self) -> &[(CellRef, Words)] {
        self.words.get_or_init(|| {
            let texts = self
                .grid
                .cells
                .values()
                .filter(|d| matches!(d, Data::String(_)))
                .count();
            if texts > MAX_WORD_SEARCH_TEXTS {
                return Vec::new();
            }
            self.grid
                .cells
                .iter()
                .filter_map(|(at, d)| match d {
                    Data::String(s) if !s.trim().is_empty() => {
                        Some((*at, Words::of(&self.layout.normalise, s)))
                    }
                    _ => None,
                })
                .collect()
        })
    }

    /// True when a text is, exactly, a label of some row or a header of some table: it belongs
    /// to that row or column and is never matched to another by its words.
    pub(super) fn is_known_text(&self, text: &str) -> bool {
        let t = self.layout.normalise(text);
        self.labels.contains(&t) || self.headers.contains(&t) || self.notes.contains(&t)
    }

    /// The best score of any of `texts` on a cell's words.
    fn best_score<'t>(&self, texts: impl Iterator<Item = &'t str>, cell: &Words) -> Option<Score> {
        let n = &self.layout.normalise;
        texts
            .filter_map(|t| score(n, &Words::of(n, t), cell))
            .fold(None, |best, s| match best {
                Some(b) if b >= s => Some(b),
                _ => Some(s),
            })
    }

    /// The cells whose words match a row's label, best first: a cell that is exactly another
    /// row's label or a table header, or that another row's label matches as well or better, is
    /// left out.
    pub(super) fn word_hits(&self, r: &Row) -> Vec<(Hit<'a>, Score)> {
        let mut out = Vec::new();
        for (at, w) in self.text_words() {
            let Some(text) = self.grid.text(*at) else {
                continue;
            };
            if self.is_known_text(text) {
                continue;
            }
            let Some(mine) = self.best_score(r.labels(), w) else {
                continue;
            };
            let rival = self
                .layout
                .all_rows()
                .filter(|o| o.key != r.key)
                .filter_map(|o| self.best_score(o.labels(), w))
                .any(|s| s >= mine);
            if !rival {
                out.push((Hit { at: *at, text }, mine));
            }
        }
        out.sort_by(|a, b| b.1.partial_cmp(&a.1).unwrap_or(std::cmp::Ordering::Equal));
        out
    }

    /// The text cells nearest a set of labels, for "did you mean": the closest few, cells that
    /// are exactly another input's label left out.
    pub(super) fn nearest<'t>(
        &self,
        texts: impl Iterator<Item = &'t str>,
        skip: impl Fn(&str) -> bool,
    ) -> Vec<Hit<'a>> {
        let n = &self.layout.normalise;
        let labels: Vec<(Words, &str)> = texts.map(|t| (Words::of(n, t), t)).collect();
        let mut scored: Vec<(f64, Hit<'a>)> = Vec::new();
        for (at, w) in self.text_words() {
            let Some(text) = self.grid.text(*at) else {
                continue;
            };
            if skip(text) {
                continue;
            }
            let like = labels
                .iter()
                .map(|(lw, lt)| likeness(lw, lt, w, text))
                .fold(0.0, f64::max);
            if like >= 0.3 {
                scored.push((like, Hit { at: *at, text }));
            }
        }
        scored.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap_or(std::cmp::Ordering::Equal));
        scored.into_iter().take(3).map(|(_, h)| h).collect()
    }

    /// True when a text is exactly the label of a row other than `key`.
    pub(super) fn is_label_of_another(&self, key: &str, text: &str) -> bool {
        self.label_keys
            .get(&self.layout.normalise(text))
            .is_some_and(|keys| keys.iter().any(|k| *k != key))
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
        let by_words = hits.is_empty();
        if by_words {
            hits = self.word_cells(t, anchor.id.as_str(), None);
        }
        hits.sort();
        hits.dedup();
        hits.into_iter()
            .map(|at| TableHit {
                anchor: at,
                columns: self.table_columns(t, at),
                absent: Vec::new(),
            })
            // A header row found by its words is one only when it has every input column: a
            // stray text like a table header never makes a table appear.
            .filter(|h| !by_words || t.input_columns().all(|c| h.columns.contains_key(&c.id)))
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
        for col in t.columns.iter().filter(|c| !c.is_spacer()) {
            if out.contains_key(&col.id) {
                continue;
            }
            let taken: HashSet<u16> = out.values().copied().collect();
            let mut cells: Vec<CellRef> = self
                .word_cells(t, &col.id, Some(anchor.row))
                .into_iter()
                .filter(|at| !taken.contains(&at.col))
                .collect();
            cells.sort_by_key(|at| at.col.abs_diff(anchor.col));
            if let Some(at) = cells.first() {
                out.insert(col.id.clone(), at.col);
            }
        }
        out
    }

    /// The cells (on one row, or anywhere) whose words match a table column's headers and no
    /// other column's of the table as well; cells that are exactly a known label or header are
    /// left out.
    fn word_cells(&self, t: &Table, id: &str, row: Option<u32>) -> Vec<CellRef> {
        let Some((_, col)) = t.column(id) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for (at, w) in self.text_words() {
            if row.is_some_and(|r| r != at.row) {
                continue;
            }
            let Some(text) = self.grid.text(*at) else {
                continue;
            };
            if self.is_known_text(text) {
                continue;
            }
            let Some(mine) = self.best_score(col.headers(), w) else {
                continue;
            };
            let rival = t
                .columns
                .iter()
                .filter(|o| o.id != col.id && !o.is_spacer())
                .filter_map(|o| self.best_score(o.headers(), w))
                .any(|s| s >= mine);
            if !rival {
                out.push(*at);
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

    /// True when a cell is in stage block `n`: under its heading, or anywhere for stage 1 on a
    /// sheet with no stage headings.
    pub(super) fn in_stage(&self, at: CellRef, n: usize) -> bool {
        match self.nearest_heading(at) {
            Some(m) => m == n,
            None => n == 1 && self.headings.is_empty(),
        }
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
