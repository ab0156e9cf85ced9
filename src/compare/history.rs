//! A trajectory history in comparable form — TALO plus named columns — from either a flight of
//! ours or a Solution sheet, and the column vocabulary both share (model §12, manual §3.2).

use crate::sim::{Flight, SOLUTION_COLUMNS};

/// The Solution's column vocabulary is the flight's own.
pub use crate::sim::Quantity as Column;

/// Excel column letters for a 0-based index (the layout's own naming).
pub fn column_letters(col: usize) -> String {
    crate::layout::column_name(u16::try_from(col).unwrap_or(u16::MAX))
}

/// The Solution columns that are compared: every one but TALO, which aligns the rows.
pub fn compared_columns() -> impl Iterator<Item = Column> {
    SOLUTION_COLUMNS.into_iter().filter(|&q| q != Column::Talo)
}

impl Column {
    /// Recognise a Solution header, as SKYAERO's VBA or skyaero writes it. `h` is normalised
    /// (lowercase letters and digits only).
    pub fn from_header(h: &str) -> Option<Column> {
        let has = |w: &str| h.contains(w);
        let horizontal = has("vx") || has("horizontal");
        Some(if has("vz") || has("vertical") {
            Column::Vz
        } else if horizontal && (has("rel") || has("vxr")) {
            Column::VxRelative
        } else if horizontal {
            Column::VxInertial
        } else if has("range") {
            Column::Range
        } else if has("mass") {
            Column::Mass
        } else if has("altitude") || has("height") {
            Column::Altitude
        } else if has("factor") || has("correction") {
            Column::WindFactor
        } else if has("wind") && has("sim") {
            Column::WindSimulated
        } else if has("wind") {
            Column::WindPhysical
        } else if has("phase") {
            Column::Phase
        } else if has("flightpath") || has("gamma") {
            Column::FlightPath
        } else if has("accel") {
            Column::Acceleration
        } else if has("thrust") {
            Column::Thrust
        } else if has("drag") {
            Column::Drag
        } else if has("mach") {
            Column::Mach
        } else if has("dynamicpressure") || h == "q" || h.starts_with("qlb") || has("qbar") {
            Column::DynamicPressure
        } else if has("velocity") || has("speed") {
            Column::Velocity
        } else {
            return None;
        })
    }
}

/// True when a normalised header names TALO.
pub fn is_talo_header(h: &str) -> bool {
    h.starts_with("talo") || h.starts_with("time") || h == "t" || h == "ts"
}

/// TALO and the columns a source has, row by row (sorted by TALO, ties kept in order).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct History {
    /// TALO of each row, s.
    pub talo_s: Vec<f64>,
    /// The columns present, with one value per row (NaN where a cell was empty).
    pub columns: Vec<(Column, Vec<f64>)>,
    /// Where the values are, for messages that name the cell (`Solution!H301`).
    pub cells: SheetCells,
}

/// Where a history's values sit on its sheet.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SheetCells {
    /// The sheet's name.
    pub sheet: String,
    /// Each row's 1-based number on the sheet.
    pub rows: Vec<usize>,
    /// Each column's letters on the sheet.
    pub columns: Vec<(Column, String)>,
}

impl SheetCells {
    /// `Sheet!H301` for column `c` of history row `i`; the sheet and row alone when the
    /// column's letters are unknown.
    pub fn cell(&self, c: Column, i: usize) -> String {
        let letters = self
            .columns
            .iter()
            .find(|(k, _)| *k == c)
            .map_or("", |(_, l)| l.as_str());
        match self.rows.get(i) {
            Some(r) => format!("{}!{letters}{r}", self.sheet),
            None => String::new(),
        }
    }
}

/// One critical event: name (normalised) and its time, altitude and range.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EventValues {
    /// Event name, as every output spells it (`apogee`, `burnout_1`, …).
    pub name: String,
    /// TALO, s.
    pub time_s: f64,
    /// Altitude, ft.
    pub altitude_ft: f64,
    /// Range, ft.
    pub range_ft: f64,
}

impl History {
    /// Our flight as a history, with the cells our Solution sheet puts its values in (the
    /// header in row 1, a column per [`SOLUTION_COLUMNS`] entry).
    pub fn from_flight(flight: &Flight) -> History {
        History {
            talo_s: flight.rows.iter().map(|r| r.talo_s).collect(),
            columns: compared_columns()
                .map(|c| (c, flight.rows.iter().map(|r| c.value(r)).collect()))
                .collect(),
            cells: SheetCells {
                sheet: "Solution".into(),
                rows: (0..flight.rows.len()).map(|i| i + 2).collect(),
                columns: SOLUTION_COLUMNS
                    .iter()
                    .enumerate()
                    .map(|(k, &c)| (c, column_letters(k)))
                    .collect(),
            },
        }
    }

    /// The values of a column, if present.
    pub fn column(&self, c: Column) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(k, _)| *k == c)
            .map(|(_, v)| v.as_slice())
    }

    /// Column `c` at TALO `t` by linear interpolation between the rows around it. Where several
    /// rows share a TALO (the two sides of an event), the one in `phase` if given and present,
    /// else the `occurrence`-th (0 = the first, clamped to the last). `None` outside the history.
    pub fn value_at(
        &self,
        c: Column,
        t: f64,
        phase: Option<f64>,
        occurrence: usize,
    ) -> Option<f64> {
        let v = self.column(c)?;
        let n = self.talo_s.len();
        let first = *self.talo_s.first()?;
        let last = *self.talo_s.last()?;
        if !(t >= first - 1e-9 && t <= last + 1e-9) {
            return None;
        }
        let lo = self.talo_s.partition_point(|&x| x < t - 1e-9);
        let hi = self.talo_s.partition_point(|&x| x <= t + 1e-9);
        if hi > lo {
            let same_phase = phase
                .zip(self.column(Column::Phase))
                .and_then(|(p, phases)| (lo..hi).find(|&k| phases.get(k) == Some(&p)));
            let k = same_phase.unwrap_or((lo + occurrence).min(hi - 1));
            return v.get(k).copied();
        }
        // Strictly between rows lo-1 and lo.
        if lo == 0 || lo >= n {
            return None;
        }
        Some(crate::physics::table::lerp(
            self.talo_s[lo - 1],
            v[lo - 1],
            self.talo_s[lo],
            v[lo],
            t,
        ))
    }
}

/// Our events in comparable form.
pub fn events_of(flight: &Flight) -> Vec<EventValues> {
    flight
        .events
        .iter()
        .map(|e| EventValues {
            name: e.event.name().to_string(),
            time_s: e.time_s,
            altitude_ft: e.altitude_ft,
            range_ft: e.range_ft,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::label::squash;

    #[test]
    fn headers_are_recognised() {
        let c = |h: &str| Column::from_header(&squash(h));
        assert_eq!(c("Vertical Velocity, ft/s"), Some(Column::Vz));
        assert_eq!(c("Vx (relative), ft/s"), Some(Column::VxRelative));
        assert_eq!(c("Inertial Horizontal Velocity"), Some(Column::VxInertial));
        assert_eq!(c("Wind (simulated), ft/s"), Some(Column::WindSimulated));
        assert_eq!(c("Wind Correction Factor"), Some(Column::WindFactor));
        assert_eq!(
            c("Dynamic Pressure, lbf/ft²"),
            Some(Column::DynamicPressure)
        );
        assert_eq!(c("Velocity, ft/s"), Some(Column::Velocity));
        assert_eq!(c("Altitude (ft)"), Some(Column::Altitude));
        assert_eq!(c("Notes"), None);
        assert!(is_talo_header(&squash("TALO, s")));
    }

    #[test]
    fn interpolates_on_talo() {
        let h = History {
            talo_s: vec![0.0, 1.0, 1.0, 2.0],
            columns: vec![
                (Column::Altitude, vec![0.0, 10.0, 12.0, 20.0]),
                (Column::Phase, vec![3.0, 3.0, 4.0, 4.0]),
            ],
            cells: SheetCells::default(),
        };
        assert_eq!(h.value_at(Column::Altitude, 1.0, Some(4.0), 0), Some(12.0));
        assert_eq!(h.value_at(Column::Altitude, 1.0, Some(3.0), 1), Some(10.0));
        assert_eq!(h.value_at(Column::Altitude, 0.5, None, 0), Some(5.0));
        assert_eq!(h.value_at(Column::Altitude, 1.0, None, 0), Some(10.0));
        assert_eq!(h.value_at(Column::Altitude, 1.0, None, 1), Some(12.0));
        assert_eq!(h.value_at(Column::Altitude, 1.0, None, 5), Some(12.0));
        assert_eq!(h.value_at(Column::Altitude, 1.5, None, 0), Some(16.0));
        assert_eq!(h.value_at(Column::Altitude, 2.5, None, 0), None);
        assert_eq!(h.value_at(Column::Mach, 1.0, None, 0), None);
    }
}
