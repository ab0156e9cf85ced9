//! `skyaero compare`: cross-check against a workbook SKYAERO's VBA has already run:
//! align the two Solution histories on TALO, report per column the largest absolute and
//! relative differences and where they occur, per event the differences in time, altitude and
//! range, and the derived constants side by side.

mod history;
mod output;
mod sheet;
mod workbook;

pub use history::{Column, EventValues, History, SheetCells};
pub use output::{add_comparison_sheet, write_comparison};
use serde::Serialize;
pub use workbook::{compare_workbook, CompareError};

/// The largest difference in one column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColumnDiff {
    /// Column name (`altitude_ft`, …).
    pub column: &'static str,
    /// Rows compared.
    pub rows_compared: usize,
    /// Largest |ours − theirs|.
    pub max_abs: f64,
    /// Largest |ours − theirs| / scale, where the scale is |theirs| floored at 1e-3 of the
    /// column's largest magnitude (so values crossing zero do not blow up).
    pub max_rel: f64,
    /// TALO of the largest relative difference, s.
    pub at_talo_s: f64,
    /// Their cell that differs most (e.g. `Solution!H301`).
    pub at_cell: String,
    /// Theirs and ours there.
    pub theirs: f64,
    /// Ours there.
    pub ours: f64,
    /// Within the tolerance.
    pub ok: bool,
}

/// One event compared.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventDiff {
    /// Event name, as every output spells it (`burnout_1`).
    pub event: String,
    /// Ours − theirs: TALO, s.
    pub dt_s: f64,
    /// Ours − theirs: altitude, ft.
    pub daltitude_ft: f64,
    /// Ours − theirs: range, ft.
    pub drange_ft: f64,
    /// Within the tolerance (relative to |value| floored at 1).
    pub ok: bool,
}

/// A derived constant side by side.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DerivedDiff {
    /// Key, as in the JSON summary.
    pub key: &'static str,
    /// The workbook's cached value, if it carries one.
    pub theirs: Option<f64>,
    /// Ours.
    pub ours: f64,
}

/// The whole comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Comparison {
    /// Relative tolerance used.
    pub tol_rel: f64,
    /// Per column.
    pub columns: Vec<ColumnDiff>,
    /// Per event found in both.
    pub events: Vec<EventDiff>,
    /// Events only one side has.
    pub unmatched_events: Vec<String>,
    /// Derived constants.
    pub derived: Vec<DerivedDiff>,
    /// Everything within tolerance.
    pub ok: bool,
}

/// Compare two histories and their events at a relative tolerance.
pub fn compare(
    theirs: &History,
    their_events: &[EventValues],
    ours: &History,
    our_events: &[EventValues],
    tol_rel: f64,
) -> Comparison {
    let columns: Vec<ColumnDiff> = history::compared_columns()
        .filter_map(|c| column_diff(theirs, ours, c, tol_rel))
        .collect();
    let mut events = Vec::new();
    let mut unmatched = Vec::new();
    for e in their_events {
        match our_events.iter().find(|o| o.name == e.name) {
            Some(o) => {
                let within = |a: f64, b: f64| (a - b).abs() <= tol_rel * b.abs().max(1.0);
                events.push(EventDiff {
                    event: e.name.clone(),
                    dt_s: o.time_s - e.time_s,
                    daltitude_ft: o.altitude_ft - e.altitude_ft,
                    drange_ft: o.range_ft - e.range_ft,
                    ok: within(o.time_s, e.time_s)
                        && within(o.altitude_ft, e.altitude_ft)
                        && within(o.range_ft, e.range_ft),
                });
            }
            None => unmatched.push(format!("{} (theirs only)", e.name)),
        }
    }
    let ok = columns.iter().all(|c| c.ok) && events.iter().all(|e| e.ok) && !columns.is_empty();
    Comparison {
        tol_rel,
        columns,
        events,
        unmatched_events: unmatched,
        derived: Vec::new(),
        ok,
    }
}

fn column_diff(theirs: &History, ours: &History, c: Column, tol: f64) -> Option<ColumnDiff> {
    let tv = theirs.column(c)?;
    ours.column(c)?;
    let floor = 1e-3
        * tv.iter()
            .filter(|v| v.is_finite())
            .fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut best: Option<ColumnDiff> = None;
    let mut n = 0;
    let mut max_abs = 0.0_f64;
    let their_phase = theirs.column(Column::Phase);
    let mut occurrence = 0;
    for (i, (&t, &v)) in theirs.talo_s.iter().zip(tv).enumerate() {
        // The k-th of their rows at one TALO meets the k-th of ours (event rows).
        occurrence = match i.checked_sub(1).map(|j| theirs.talo_s[j]) {
            Some(prev) if (prev - t).abs() <= 1e-9 => occurrence + 1,
            _ => 0,
        };
        let phase = their_phase.and_then(|p| p.get(i).copied());
        let Some(o) = ours.value_at(c, t, phase, occurrence) else {
            continue;
        };
        if !v.is_finite() || !o.is_finite() {
            continue;
        }
        n += 1;
        let abs = (o - v).abs();
        max_abs = max_abs.max(abs);
        let rel = abs / v.abs().max(floor).max(1e-300);
        if best.as_ref().is_none_or(|b| rel > b.max_rel) {
            best = Some(ColumnDiff {
                column: c.name(),
                rows_compared: 0,
                max_abs: 0.0,
                max_rel: rel,
                at_talo_s: t,
                at_cell: theirs.cells.cell(c, i),
                theirs: v,
                ours: o,
                ok: true,
            });
        }
    }
    let mut d = best?;
    d.rows_compared = n;
    d.max_abs = max_abs;
    d.ok = d.max_rel <= tol;
    Some(d)
}

impl Comparison {
    /// The comparison as a text table.
    pub fn render(&self) -> String {
        let mut s = format!(
            "{:<22} {:>6} {:>12} {:>10} {:>11} {:>14} {:>14}  {}\n",
            "column", "rows", "max |Δ|", "max rel", "at TALO, s", "theirs", "ours", "where"
        );
        for c in &self.columns {
            s.push_str(&format!(
                "{:<22} {:>6} {:>12} {:>10.2e} {:>11} {:>14} {:>14}  {}{}\n",
                c.column,
                c.rows_compared,
                fixed(c.max_abs, 5),
                c.max_rel,
                fixed(c.at_talo_s, 4),
                fixed(c.theirs, 6),
                fixed(c.ours, 6),
                c.at_cell,
                if c.ok { "" } else { "  OUTSIDE TOLERANCE" }
            ));
        }
        s.push_str(&format!(
            "\n{:<18} {:>12} {:>14} {:>12}\n",
            "event", "Δt, s", "Δaltitude, ft", "Δrange, ft"
        ));
        for e in &self.events {
            s.push_str(&format!(
                "{:<18} {:>12} {:>14} {:>12}{}\n",
                e.event,
                fixed(e.dt_s, 5),
                fixed(e.daltitude_ft, 4),
                fixed(e.drange_ft, 4),
                if e.ok { "" } else { "  OUTSIDE TOLERANCE" }
            ));
        }
        for u in &self.unmatched_events {
            s.push_str(&format!("{u}\n"));
        }
        if !self.derived.is_empty() {
            s.push_str(&format!(
                "\n{:<34} {:>18} {:>18}\n",
                "derived constant", "theirs", "ours"
            ));
            for d in &self.derived {
                let theirs = d.theirs.map_or("—".to_string(), |v| fixed(v, 6));
                s.push_str(&format!(
                    "{:<34} {:>18} {:>18}\n",
                    d.key,
                    theirs,
                    fixed(d.ours, 6)
                ));
            }
        }
        s.push_str(&format!(
            "\n{} (relative tolerance {:e})\n",
            if self.ok {
                "WITHIN TOLERANCE"
            } else {
                "OUTSIDE TOLERANCE"
            },
            self.tol_rel
        ));
        s
    }
}

/// `v` with `decimals` decimals, without the sign of a value that rounds to zero: a
/// difference of −0.00001 reads "0.0000", not "-0.0000".
pub fn fixed(v: f64, decimals: usize) -> String {
    let text = format!("{v:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_that_round_to_zero_have_no_sign() {
        assert_eq!(fixed(-0.00001, 4), "0.0000");
        assert_eq!(fixed(-0.0, 2), "0.00");
        assert_eq!(fixed(-0.00005, 4), "-0.0001");
        assert_eq!(fixed(-12.5, 1), "-12.5");
        assert_eq!(fixed(f64::NAN, 3), "NaN");
    }

    fn hist(alt: Vec<f64>) -> History {
        let n = alt.len();
        History {
            talo_s: (0..n).map(|i| i as f64 * 0.1).collect(),
            columns: vec![(Column::Altitude, alt), (Column::Range, vec![5.0; n])],
            cells: history::SheetCells {
                sheet: "Solution".into(),
                rows: (0..n).map(|i| i + 2).collect(),
                columns: vec![(Column::Altitude, "H".into()), (Column::Range, "F".into())],
            },
        }
    }

    #[test]
    fn finds_a_planted_difference_where_it_is() {
        let ours = hist(vec![100.0, 110.0, 120.0, 130.0]);
        let mut theirs = ours.clone();
        theirs.columns[0].1[2] = 121.0;
        let c = compare(&theirs, &[], &ours, &[], 1e-3);
        assert!(!c.ok);
        let alt = c
            .columns
            .iter()
            .find(|d| d.column == "altitude_ft")
            .unwrap();
        assert!(!alt.ok);
        assert!((alt.at_talo_s - 0.2).abs() < 1e-12);
        assert_eq!(alt.at_cell, "Solution!H4");
        assert!((alt.max_abs - 1.0).abs() < 1e-12);
        assert!(
            c.columns
                .iter()
                .find(|d| d.column == "range_ft")
                .unwrap()
                .ok
        );
        assert!(compare(&ours, &[], &ours, &[], 1e-3).ok);
    }
}
