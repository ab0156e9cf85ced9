//! Reading a Solution sheet — SKYAERO's VBA output or ours — by its headers: the header row is
//! the first row that names TALO and at least two other known columns; data runs until the first
//! row without a TALO. The values at critical events are found by their names anywhere on the
//! sheet (SKYAERO puts them at the far right).

use super::history::{column_letters, is_talo_header, Column, EventValues, History, SheetCells};
use crate::label::squash;
use crate::workbook::cell::number_of;
use calamine::{Data, Range};

/// A cell as a number: numbers, and numbers stored as text (the reader's parser).
fn number(cell: Option<&Data>) -> Option<f64> {
    number_of(cell?)
}

fn text(cell: Option<&Data>) -> Option<String> {
    match cell? {
        Data::String(s) => Some(s.clone()),
        _ => None,
    }
}

/// The cell at a position relative to the range's start.
fn at(range: &Range<Data>, r: usize, c: usize) -> Option<&Data> {
    range.get((r, c))
}

/// The sheet's address of a relative position ("A1" style, 1-based row).
fn address(range: &Range<Data>, r: usize, c: usize) -> String {
    let (r0, c0) = range.start().unwrap_or((0, 0));
    format!("{}{}", column_letters(c + c0 as usize), r + r0 as usize + 1)
}

/// A located header row: (row, TALO column, recognised (column, kind) pairs).
type Header = (usize, usize, Vec<(usize, Column)>);

/// The header row, relative to the range start.
fn header(range: &Range<Data>) -> Option<Header> {
    let (height, width) = range.get_size();
    for r in 0..height.min(30) {
        let mut talo = None;
        let mut cols: Vec<(usize, Column)> = Vec::new();
        for c in 0..width {
            let Some(h) = text(at(range, r, c)) else {
                continue;
            };
            let h = squash(&h);
            if talo.is_none() && is_talo_header(&h) {
                talo = Some(c);
            } else if let Some(col) = Column::from_header(&h) {
                if !cols.iter().any(|(_, k)| *k == col) {
                    cols.push((c, col));
                }
            }
        }
        if let Some(t) = talo {
            if cols.len() >= 2 {
                return Some((r, t, cols));
            }
        }
    }
    None
}

/// The Solution history of a sheet.
pub fn read_history(range: &Range<Data>, sheet: &str) -> Result<History, String> {
    let (hr, tc, cols) = header(range).ok_or_else(|| {
        format!(
            "sheet '{sheet}': no header row naming TALO (or Time) and at least two Solution \
             columns (Altitude, Range, Vz, …) in its first 30 rows"
        )
    })?;
    let (height, _) = range.get_size();
    let (r0, c0) = range.start().unwrap_or((0, 0));
    let mut h = History {
        columns: cols.iter().map(|&(_, c)| (c, Vec::new())).collect(),
        cells: SheetCells {
            sheet: sheet.to_string(),
            rows: Vec::new(),
            columns: cols
                .iter()
                .map(|&(c, k)| (k, column_letters(c + c0 as usize)))
                .collect(),
        },
        ..History::default()
    };
    for r in hr + 1..height {
        let Some(t) = number(at(range, r, tc)) else {
            break;
        };
        h.talo_s.push(t);
        h.cells.rows.push(r + r0 as usize + 1);
        for (k, &(c, _)) in cols.iter().enumerate() {
            h.columns[k]
                .1
                .push(number(at(range, r, c)).unwrap_or(f64::NAN));
        }
    }
    if h.talo_s.is_empty() {
        return Err(format!(
            "sheet '{sheet}': the Solution table under {} is empty",
            address(range, hr, tc)
        ));
    }
    if h.talo_s.windows(2).any(|w| w[1] < w[0] - 1e-9) {
        return Err(format!(
            "sheet '{sheet}': TALO decreases down the Solution table"
        ));
    }
    Ok(h)
}

/// The event a label names, in the vocabulary of every other output (`launcher_exit`,
/// `burnout_2`, `max_q`, …), if it names one.
fn event_name(label: &str) -> Option<String> {
    let n = squash(label);
    // Longer keys first where one starts another (`maxqdescent` before `maxq`).
    let known = [
        ("liftoff", "liftoff"),
        ("launcherexit", "launcher_exit"),
        ("railexit", "launcher_exit"),
        ("leavelauncher", "launcher_exit"),
        ("ignition", "ignition"),
        ("burnout", "burnout"),
        ("separation", "separation"),
        ("preignitionchute", "pre_ignition_chute"),
        ("apogee", "apogee"),
        ("droguedeploy", "drogue_deploy"),
        ("drogue", "drogue_deploy"),
        ("maindeploy", "main_deploy"),
        ("main", "main_deploy"),
        ("maxqdescent", "max_q_descent"),
        ("maxq", "max_q"),
        ("maximumdynamicpressure", "max_q"),
        ("maxmachdescent", "max_mach_descent"),
        ("maxmach", "max_mach"),
        ("maximummach", "max_mach"),
        ("impact", "impact"),
    ];
    for (key, name) in known {
        if let Some(rest) = n.strip_prefix(key) {
            let digits: String = rest
                .chars()
                .filter(|c| c.is_ascii_digit())
                .take(1)
                .collect();
            let staged = matches!(name, "ignition" | "burnout" | "separation");
            return Some(if staged {
                format!("{name}_{}", if digits.is_empty() { "1" } else { &digits })
            } else {
                name.to_string()
            });
        }
    }
    None
}

/// The values at critical events: every cell naming an event, with the time, altitude and range
/// read from the columns whose header (the nearest header row above) names them.
pub fn read_events(range: &Range<Data>) -> Vec<EventValues> {
    let (height, width) = range.get_size();
    let mut out: Vec<EventValues> = Vec::new();
    for r in 0..height {
        for c in 0..width {
            let Some(label) = text(at(range, r, c)) else {
                continue;
            };
            let Some(name) = event_name(&label) else {
                continue;
            };
            if out.iter().any(|e| e.name == name) {
                continue;
            }
            if let Some((tc, ac, rc)) = event_columns(range, r, c) {
                let get = |col: usize| number(at(range, r, col));
                if let (Some(t), Some(a), Some(x)) = (get(tc), get(ac), get(rc)) {
                    out.push(EventValues {
                        name,
                        time_s: t,
                        altitude_ft: a,
                        range_ft: x,
                    });
                }
            }
        }
    }
    out
}

/// Columns of time, altitude and range for an event label at (r, c): from the nearest row above
/// whose cells to the right of `c` name them.
fn event_columns(range: &Range<Data>, r: usize, c: usize) -> Option<(usize, usize, usize)> {
    let (_, width) = range.get_size();
    for hr in (0..r).rev().take(40) {
        let (mut t, mut a, mut x) = (None, None, None);
        for col in c + 1..width.min(c + 13) {
            let Some(h) = text(at(range, hr, col)) else {
                continue;
            };
            let h = squash(&h);
            if t.is_none() && (is_talo_header(&h) || h.starts_with("talo")) {
                t = Some(col);
            } else if a.is_none() && (h.starts_with("altitude") || h.starts_with("height")) {
                a = Some(col);
            } else if x.is_none() && h.starts_with("range") {
                x = Some(col);
            }
        }
        if let (Some(t), Some(a), Some(x)) = (t, a, x) {
            return Some((t, a, x));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn letters() {
        assert_eq!(column_letters(0), "A");
        assert_eq!(column_letters(25), "Z");
        assert_eq!(column_letters(26), "AA");
        assert_eq!(column_letters(701), "ZZ");
    }

    #[test]
    fn event_labels() {
        assert_eq!(event_name("Apogee").as_deref(), Some("apogee"));
        assert_eq!(event_name("burnout_1").as_deref(), Some("burnout_1"));
        assert_eq!(event_name("Stage 2 Burnout"), None);
        assert_eq!(event_name("Burnout 2").as_deref(), Some("burnout_2"));
        assert_eq!(
            event_name("Launcher Exit").as_deref(),
            Some("launcher_exit")
        );
        assert_eq!(event_name("max_q").as_deref(), Some("max_q"));
        assert_eq!(
            event_name("max_q_descent").as_deref(),
            Some("max_q_descent")
        );
        assert_eq!(event_name("Maximum Mach").as_deref(), Some("max_mach"));
        assert_eq!(event_name("Drogue").as_deref(), Some("drogue_deploy"));
        assert_eq!(event_name("Mach"), None);
    }
}
