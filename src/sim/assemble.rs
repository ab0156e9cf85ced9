//! Assembling a flight from a prepared run and what the recorder recorded: the prepared values
//! (white cells, stage facts, Figure 12, resolved wind) with the flown phase times, and the
//! off-line Coriolis corrections of the flown apogee and impact (model §10).

use super::events::Record;
use super::flight::{CriticalEvent, EventPoint, Flight};
use super::prepare::Prepared;
use crate::deck::{Warning, WarningCode};
use crate::physics::coriolis::corrections;

/// The flight of `prepared` from its record, with the prepared run's warnings when
/// `with_warnings` (the dispersion fast path goes without: `sim::fast`).
pub fn assemble(prepared: &Prepared, record: Record, with_warnings: bool) -> Flight {
    let deck = prepared.deck();
    let mut warnings = record.warnings;
    if with_warnings {
        warnings.extend(prepared.warnings().iter().cloned());
    }
    if record.apogee.is_none() {
        warnings.push(Warning::new(
            WarningCode::NoApogee,
            "no apogee: the vertical velocity never changed sign in free flight",
        ));
    }
    let apogee = point(record.apogee.as_ref());
    let impact = point(record.impact.as_ref());
    let coriolis = corrections(
        apogee.altitude_ft - deck.initial.altitude_ft,
        impact.range_ft - deck.initial.range_ft,
        deck.initial.azimuth_deg,
        deck.site.latitude_deg,
        prepared.model().gravity.sea_level_fps2,
    );
    let mut phases = prepared.weights().to_vec();
    for (row, times) in phases.iter_mut().zip(record.phase_times.iter()) {
        if let Some((s, e)) = times {
            row.start_s = Some(*s);
            row.end_s = Some(*e);
        }
    }
    Flight {
        event_mode: deck.options.event_mode,
        rows: record.rows,
        events: record.events,
        phases,
        derived: *prepared.derived(),
        stages: prepared.stages().to_vec(),
        wind_table: prepared.wind_table().to_vec(),
        apogee,
        impact,
        coriolis,
        coriolis_online: Default::default(),
        warnings,
        separations: record.separations,
    }
}

/// Apogee or impact in brief; NaN when the flight has none.
fn point(e: Option<&CriticalEvent>) -> EventPoint {
    e.map_or(
        EventPoint {
            time_s: f64::NAN,
            altitude_ft: f64::NAN,
            range_ft: f64::NAN,
            velocity_fps: f64::NAN,
            crossrange_ft: None,
        },
        |e| EventPoint {
            time_s: e.time_s,
            altitude_ft: e.altitude_ft,
            range_ft: e.range_ft,
            velocity_fps: e.velocity_fps,
            crossrange_ft: e.crossrange_ft,
        },
    )
}
