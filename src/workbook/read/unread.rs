//! Numbers no input claims. A wind table whose title and headers are both gone is found by
//! nothing, so the reader would fly without it and say nothing. After every table is read, a
//! block of numbers that looks like the manual's wind table (Figure 3b: three columns, the first
//! an altitude rising from zero up) and lies in no table the reader took is reported: refused
//! when the wind selector asks for wind (the user meant that block), a warning when it says
//! none. Never read by guess: the fix is to give the block its title or headers.

use super::super::cell::{classify, number, CellProblem};
use super::assemble::{Collected, SheetReader};
use super::error::LabelCandidate;
use super::search::Claimed;
use crate::layout::CellRef;
use serde_json::Value as Json;

/// The columns of the manual's wind input table.
const WIND_COLUMNS: u16 = 3;

/// A block of numbers like a wind table: its first cell and its data rows.
struct WindLike {
    first: CellRef,
    rows: u32,
}

impl<'a> SheetReader<'a> {
    fn numeric(&self, at: CellRef) -> Option<f64> {
        number(&classify(self.sheet.grid.get(at)), "")
            .ok()
            .flatten()
    }

    /// Blocks of exactly three columns of numbers, two rows or more, the first column rising
    /// from zero up, that start in no claimed table.
    fn wind_like_blocks(&self, claimed: &[Claimed]) -> Vec<WindLike> {
        let is_number = |at: CellRef| self.numeric(at).is_some();
        let above = |at: CellRef| at.row.checked_sub(1).map(|r| CellRef::new(r, at.col));
        let left = |at: CellRef| at.col.checked_sub(1).map(|c| CellRef::new(at.row, c));
        let mut out = Vec::new();
        for &at in self.sheet.grid.cells.keys() {
            if !is_number(at)
                || above(at).is_some_and(is_number)
                || left(at).is_some_and(is_number)
                || claimed.iter().any(|c| c.holds(at))
            {
                continue;
            }
            let width = (0..=WIND_COLUMNS)
                .take_while(|k| {
                    at.col
                        .checked_add(*k)
                        .is_some_and(|c| is_number(CellRef::new(at.row, c)))
                })
                .count();
            if width != usize::from(WIND_COLUMNS) {
                continue;
            }
            let mut rows = 0u32;
            let mut last = f64::NEG_INFINITY;
            let rising = loop {
                let Some(r) = at.row.checked_add(rows) else {
                    break true;
                };
                let Some(h) = self.numeric(CellRef::new(r, at.col)) else {
                    break true;
                };
                if h <= last || (rows == 0 && h < 0.0) {
                    break false;
                }
                last = h;
                rows += 1;
            };
            if rising && rows >= 2 {
                out.push(WindLike { first: at, rows });
            }
        }
        out
    }

    /// A wind-table-like block that no title or header names, reported when the sheet gave no
    /// wind table at all.
    pub(super) fn check_unread_wind(&self, c: &mut Collected) {
        if c.json.get("wind").and_then(|w| w.get("profile")).is_some() {
            return;
        }
        let blocks = self.wind_like_blocks(&c.claimed);
        let Some(b) = blocks.first() else {
            return;
        };
        let t = &self.sheet.layout.wind;
        let headers: Vec<String> = t
            .input_columns()
            .map(|col| format!("{:?}", col.header))
            .collect();
        let title = "\"Wind Table of Input\"";
        let last = CellRef::new(
            b.first.row.saturating_add(b.rows - 1),
            b.first.col.saturating_add(WIND_COLUMNS - 1),
        );
        let range = format!("{}:{last}", self.sheet.cell_name(b.first));
        let header_span = format!(
            "{}:{}",
            self.sheet
                .cell_name(CellRef::new(b.first.row.saturating_sub(1), b.first.col)),
            CellRef::new(
                b.first.row.saturating_sub(1),
                b.first.col.saturating_add(WIND_COLUMNS - 1)
            )
        );
        let component = c
            .json
            .get("wind")
            .and_then(|w| w.get("component"))
            .and_then(Json::as_str)
            .unwrap_or("none");
        if component == "none" {
            c.warnings.push(format!(
                "{range} holds three columns of numbers like a wind table (altitude, N-S, E-W), \
                 but no title or header names it: it is not read, and the wind selector says \
                 none; if it is the wind table, type the title {title} over it or the headers \
                 {} in {header_span}",
                headers.join(" | ")
            ));
            return;
        }
        let mut p = self.problem(
            "wind.profile",
            Some(b.first),
            "the wind table",
            CellProblem {
                found: format!(
                    "no title or header naming a wind table, but {range} holds three columns of \
                     numbers like one"
                ),
                expected: format!(
                    "the wind table the wind selector ({component}) asks for, under its title \
                     {title} or its headers"
                ),
                fix: Some(format!(
                    "if {range} is the wind table, type the headers {} in {header_span} (or the \
                     title {title} above it)",
                    headers.join(" | ")
                )),
            },
        );
        p.candidates = blocks
            .iter()
            .skip(1)
            .map(|b| LabelCandidate {
                cell: self.sheet.cell_name(b.first),
                text: "three columns of numbers".into(),
            })
            .collect();
        c.problems.push(p);
    }
}
