//! Tables found by what they hold (manual Figures 3b and 10), for sheets whose table headers
//! are missing or worded past recognition: a stage's thrust table is the block of numbers under
//! its "Motor data here" heading (or under a time or thrust header), its drag table the Mach/Cd
//! block (under a Mach or Cd header, the "Drag data here" heading, or right of the thrust table
//! on its first row), the wind table the block under "Wind Table of Input" (or under an altitude
//! or component header).
//!
//! Headers on the row above a block (or the row above that, over a blank row) confirm or assign
//! its columns. Columns no header names take the manual's order, and only in a block whose width
//! says it: thrust `time | thrust` or the manual's `time | time+ignition | thrust | vacuum
//! thrust`; drag `Mach | Cd`, `Mach | Cd | Cp base` or those and the power-off Cd; wind
//! `altitude | N-S | E-W`. A column placed so must look like one: the first column increases down
//! the block (time, Mach, altitude), thrust and Cd are never negative, time+ignition is the time
//! plus one constant, the vacuum thrust is at least the input. A block whose headers and width do
//! not say which column is which is refused, naming its cells: never a guess.

use super::super::cell::{classify, number};
use super::assemble::SheetReader;
use super::error::{InputProblem, LabelCandidate};
use super::search::TableHit;
use crate::label::squash;
use crate::layout::{CellRef, Table};
use std::collections::HashMap;
use std::ops::RangeInclusive;

/// The most rows between a heading or header and the first row of numbers under it.
const ROWS_BELOW: u32 = 6;
/// The most columns right of a stage's thrust table its drag table may start in.
const COLUMNS_RIGHT_OF_THRUST: u16 = 12;
/// The most data rows a content check looks at.
const CHECKED_ROWS: u32 = 100_000;

/// A block of numbers: its first data row and its first and last columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Block {
    pub(super) row: u32,
    pub(super) first: u16,
    pub(super) last: u16,
}

impl Block {
    fn width(&self) -> usize {
        usize::from(self.last - self.first) + 1
    }

    fn columns(&self) -> RangeInclusive<u16> {
        self.first..=self.last
    }
}

/// A table's column ids in the manual's order, for a block of `width` columns of numbers; none
/// when the width does not say which column is which.
fn manual_order(key: &str, width: usize) -> Option<&'static [&'static str]> {
    match (key, width) {
        ("thrust", 2) => Some(&["time", "input"]),
        ("thrust", 4) => Some(&["time", "time_plus_ignition", "input", "vacuum"]),
        ("drag", 2) => Some(&["mach", "cd_power_on"]),
        ("drag", 3) => Some(&["mach", "cd_power_on", "cp_base"]),
        ("drag", 4) => Some(&["mach", "cd_power_on", "cp_base", "cd_power_off"]),
        ("wind.profile", 3) => Some(&["altitude", "north", "east"]),
        _ => None,
    }
}

/// The manual's order as a message shows it: `"Time, s" | "Sea Level/Vacuum Thrust Input"`.
fn order_text(t: &Table) -> String {
    let widths: &[usize] = match t.key.as_str() {
        "thrust" => &[2, 4],
        "drag" => &[2, 3, 4],
        _ => &[3],
    };
    widths
        .iter()
        .filter_map(|w| manual_order(&t.key, *w))
        .map(|ids| {
            let names: Vec<String> = ids
                .iter()
                .filter_map(|id| t.column(id).map(|(_, c)| format!("{:?}", c.header)))
                .collect();
            names.join(" | ")
        })
        .collect::<Vec<_>>()
        .join(", or ")
}

/// Where to look for a table's block.
pub(super) enum Seed {
    /// Under a heading or header cell: the block starts within a few rows below it, in these
    /// columns.
    Below(CellRef, RangeInclusive<u16>),
    /// On this row, in these columns (right of another table).
    OnRow(u32, RangeInclusive<u16>),
}

impl<'a> SheetReader<'a> {
    fn is_number(&self, at: CellRef) -> bool {
        matches!(number(&classify(self.sheet.grid.get(at)), ""), Ok(Some(_)))
    }

    fn number_at(&self, at: CellRef) -> Option<f64> {
        number(&classify(self.sheet.grid.get(at)), "")
            .ok()
            .flatten()
    }

    /// The block whose first row is `row`, around a number at `col`: the run of numbers on that
    /// row, two columns or more, with a number under its first column (one row is no table).
    fn block_at(&self, row: u32, col: u16) -> Option<Block> {
        if !self.is_number(CellRef::new(row, col)) {
            return None;
        }
        let mut first = col;
        while first > 0 && self.is_number(CellRef::new(row, first - 1)) {
            first -= 1;
        }
        let mut last = col;
        while last < u16::MAX && self.is_number(CellRef::new(row, last + 1)) {
            last += 1;
        }
        let below = row
            .checked_add(1)
            .is_some_and(|r| self.is_number(CellRef::new(r, first)));
        (last > first && below).then_some(Block { row, first, last })
    }

    /// The first block a seed points at.
    pub(super) fn block(&self, seed: &Seed) -> Option<Block> {
        match seed {
            Seed::Below(at, cols) => (1..=ROWS_BELOW).find_map(|k| {
                let row = at.row.checked_add(k)?;
                cols.clone().find_map(|col| self.block_at(row, col))
            }),
            Seed::OnRow(row, cols) => cols.clone().find_map(|col| self.block_at(*row, col)),
        }
    }

    /// Cells whose text starts with a heading's words ("Motor data here: ..."), in stage `n`
    /// (or anywhere when `n` is none).
    pub(super) fn headings(&self, start: &str, n: Option<usize>) -> Vec<CellRef> {
        let grid = self.sheet.grid;
        grid.cells
            .keys()
            .copied()
            .filter(|at| grid.text(*at).is_some_and(|t| squash(t).starts_with(start)))
            .filter(|at| n.is_none_or(|n| self.sheet.in_stage(*at, n)))
            .collect()
    }

    /// Cells spelling a header of one of a table's input columns (in stage `n`, when given).
    pub(super) fn header_cells(&self, t: &Table, n: Option<usize>) -> Vec<CellRef> {
        let mut out: Vec<CellRef> = t
            .input_columns()
            .flat_map(|c| self.sheet.find_label(c.headers()))
            .map(|h| h.at)
            .filter(|at| n.is_none_or(|n| self.sheet.in_stage(*at, n)))
            .collect();
        out.sort();
        out.dedup();
        out
    }

    /// The seeds under a heading or header cell: the block may start a column left of it (the
    /// manual's "Motor data here" stands over the table's second column) or up to three right.
    pub(super) fn seeds_below(cells: Vec<CellRef>) -> Vec<Seed> {
        cells
            .into_iter()
            .map(|at| Seed::Below(at, at.col.saturating_sub(1)..=at.col.saturating_add(3)))
            .collect()
    }

    /// The seed right of a block on its first row (the drag table right of the thrust table).
    pub(super) fn seed_right_of(b: Block) -> Seed {
        Seed::OnRow(
            b.row,
            b.last.saturating_add(2)..=b.last.saturating_add(COLUMNS_RIGHT_OF_THRUST),
        )
    }

    /// A table found by its content: the first seed's block, its columns assigned. `Ok(None)`
    /// when no seed points at a block.
    pub(super) fn table_by_content(
        &self,
        t: &Table,
        seeds: &[Seed],
        (key, what): (&str, &str),
    ) -> Result<Option<(TableHit, Block)>, Box<InputProblem>> {
        let Some(b) = seeds.iter().find_map(|s| self.block(s)) else {
            return Ok(None);
        };
        self.block_columns(t, b, (key, what)).map(|h| Some((h, b)))
    }

    /// The header row of a block: the row above it, or the one above that over a blank row
    /// when that one names a column of the table (a title over a blank row is no header row).
    fn header_row(&self, t: &Table, b: Block) -> Option<u32> {
        let blank = |row: u32| {
            b.columns()
                .all(|c| self.sheet.grid.is_blank(CellRef::new(row, c)))
        };
        let above = b.row.checked_sub(1)?;
        if !blank(above) {
            return Some(above);
        }
        let two = above.checked_sub(1)?;
        (!self.named(t, b, Some(two)).is_empty()).then_some(two)
    }

    /// The block's columns its header row names.
    fn named(&self, t: &Table, b: Block, header_row: Option<u32>) -> HashMap<String, u16> {
        header_row
            .map(|h| {
                self.sheet
                    .table_columns(t, CellRef::new(h, b.first))
                    .into_iter()
                    .filter(|(_, c)| b.columns().contains(c))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// A block's columns: named by their headers, the rest by the manual's order when the
    /// block's width says it, each placed by order checked against what it holds.
    fn block_columns(
        &self,
        t: &Table,
        b: Block,
        (key, what): (&str, &str),
    ) -> Result<TableHit, Box<InputProblem>> {
        let header_row = self.header_row(t, b);
        let named = self.named(t, b, header_row);
        let mut columns = named.clone();
        let mut placed = Vec::new();
        if let Some(order) = manual_order(&t.key, b.width()) {
            for (col, id) in b.columns().zip(order.iter()) {
                let header_says = named.iter().find(|(_, c)| **c == col).map(|(i, _)| i);
                match (named.get(*id), header_says) {
                    (Some(&c), _) if c != col => {
                        return Err(self.undecided(t, b, header_row, (key, what)))
                    }
                    (None, Some(_)) => return Err(self.undecided(t, b, header_row, (key, what))),
                    (Some(_), _) => {}
                    (None, None) => {
                        columns.insert((*id).to_string(), col);
                        placed.push(*id);
                    }
                }
            }
        }
        let mut absent = Vec::new();
        for c in t.input_columns() {
            if columns.contains_key(&c.id) {
                continue;
            }
            match (c.default, manual_order(&t.key, b.width())) {
                (Some(_), Some(order)) if !order.contains(&c.id.as_str()) => {
                    absent.push(c.id.clone())
                }
                _ => return Err(self.undecided(t, b, header_row, (key, what))),
            }
        }
        if !placed.is_empty() {
            self.check_placed(t, b, &columns, (key, what))?;
        }
        let anchor_col = t
            .anchor_column()
            .and_then(|(_, c)| columns.get(&c.id))
            .copied()
            .unwrap_or(b.first);
        Ok(TableHit {
            anchor: CellRef::new(b.row.saturating_sub(1), anchor_col),
            columns,
            absent,
        })
    }

    /// A block whose headers and width do not say which column is which: refused, naming its
    /// header cells (or its first row).
    fn undecided(
        &self,
        t: &Table,
        b: Block,
        header_row: Option<u32>,
        (key, what): (&str, &str),
    ) -> Box<InputProblem> {
        let first = CellRef::new(b.row, b.first);
        let range = format!(
            "{}:{}",
            self.sheet.cell_name(first),
            CellRef::new(b.row, b.last)
        );
        let mut p = self.problem(
            key,
            Some(first),
            what,
            super::super::cell::CellProblem {
                found: format!(
                    "a block of {} columns of numbers ({range} on its first row) whose headers \
                     do not say which column is which",
                    b.width()
                ),
                expected: format!(
                    "headers naming its columns, or the manual's columns {}",
                    order_text(t)
                ),
                fix: Some(format!(
                    "type the manual's header over each column in {} (or give the table the \
                     manual's columns, in order)",
                    self.header_span(b, header_row)
                )),
            },
        );
        let row = header_row.unwrap_or(b.row.saturating_sub(1));
        p.candidates = b
            .columns()
            .map(|c| CellRef::new(row, c))
            .filter_map(|at| {
                self.sheet.grid.text(at).map(|text| LabelCandidate {
                    cell: self.sheet.cell_name(at),
                    text: text.to_string(),
                })
            })
            .collect();
        Box::new(p)
    }

    /// The cells a block's headers belong in: "Input!Q21:T21".
    fn header_span(&self, b: Block, header_row: Option<u32>) -> String {
        let row = header_row.unwrap_or(b.row.saturating_sub(1));
        format!(
            "{}:{}",
            self.sheet.cell_name(CellRef::new(row, b.first)),
            CellRef::new(row, b.last)
        )
    }

    /// Columns placed by the manual's order hold what such a column holds.
    fn check_placed(
        &self,
        t: &Table,
        b: Block,
        columns: &HashMap<String, u16>,
        (key, what): (&str, &str),
    ) -> Result<(), Box<InputProblem>> {
        let Some(order) = manual_order(&t.key, b.width()) else {
            return Ok(());
        };
        let rows: Vec<u32> = (b.row..b.row.saturating_add(CHECKED_ROWS))
            .take_while(|r| self.is_number(CellRef::new(*r, b.first)))
            .collect();
        let values = |id: &str| -> Vec<(CellRef, Option<f64>)> {
            columns.get(id).map_or_else(Vec::new, |&c| {
                rows.iter()
                    .map(|&r| (CellRef::new(r, c), self.number_at(CellRef::new(r, c))))
                    .collect()
            })
        };
        let refuse = |at: CellRef, id: &str, found: String, expected: &str| {
            let header = t.column(id).map_or(id, |(_, c)| c.header.as_str());
            Box::new(self.problem(
                key,
                Some(at),
                &format!("{header} of {what}, placed by the manual's column order"),
                super::super::cell::CellProblem {
                    found,
                    expected: expected.to_string(),
                    fix: Some(format!(
                        "type the manual's header over each column in {}",
                        self.header_span(b, self.header_row(t, b))
                    )),
                },
            ))
        };
        let first = order[0];
        let mut previous: Option<f64> = None;
        for (at, v) in values(first) {
            let Some(v) = v else { continue };
            if previous.is_none() && first != "altitude" && v < 0.0 {
                return Err(refuse(
                    at,
                    first,
                    format!("{v}, below zero"),
                    "a first column from 0 up",
                ));
            }
            if let Some(p) = previous.filter(|p| v <= *p) {
                return Err(refuse(
                    at,
                    first,
                    format!("{v} after {p}"),
                    "a first column increasing down the table",
                ));
            }
            previous = Some(v);
        }
        for id in ["input", "cd_power_on"]
            .into_iter()
            .filter(|id| order.contains(id))
        {
            if let Some((at, Some(v))) = values(id)
                .into_iter()
                .find(|(_, v)| v.is_some_and(|v| v < 0.0))
            {
                return Err(refuse(
                    at,
                    id,
                    format!("{v}, below zero"),
                    "values of zero or more",
                ));
            }
        }
        if order.contains(&"time_plus_ignition") {
            let pairs: Vec<(CellRef, f64)> = values("time")
                .into_iter()
                .zip(values("time_plus_ignition"))
                .filter_map(|((_, a), (at, b))| Some((at, b? - a?)))
                .collect();
            if let Some(&(_, offset)) = pairs.first() {
                let tolerance = 1e-6 * offset.abs().max(1.0);
                if let Some((at, d)) = pairs.iter().find(|(_, d)| (d - offset).abs() > tolerance) {
                    return Err(refuse(
                        *at,
                        "time_plus_ignition",
                        format!("the time plus {d}, not plus {offset} as above"),
                        "the time plus one ignition time",
                    ));
                }
            }
            let low = values("input")
                .into_iter()
                .zip(values("vacuum"))
                .find(|((_, i), (_, v))| matches!((i, v), (Some(i), Some(v)) if v + 1e-9 < *i));
            if let Some(((_, Some(i)), (at, Some(v)))) = low {
                return Err(refuse(
                    at,
                    "vacuum",
                    format!("{v}, below the thrust input {i}"),
                    "a vacuum thrust of at least the thrust input",
                ));
            }
        }
        Ok(())
    }
}
