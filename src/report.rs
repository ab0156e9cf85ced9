//! Machine-readable outputs of a flight: the JSON summary with stable key names for scripts
//! (`run --json`) and CSV tables (`run --csv`). Text only; writing files is the caller's job.

use crate::sim::{CoriolisCorrections, CriticalEvent, Derived, EventPoint, Flight, PhaseSummary};
use serde::Serialize;

/// The `run --json` document. Key names are a stable interface for scripts (issue 3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The workbook's white cells.
    pub derived: Derived,
    /// The thirteen phases (Figure 12 and when each flew).
    pub phases: Vec<PhaseSummary>,
    /// Critical events in time order.
    pub events: Vec<CriticalEvent>,
    /// Apogee.
    pub apogee: EventPoint,
    /// Impact.
    pub impact: EventPoint,
    /// Off-line Coriolis corrections (model §10).
    pub coriolis: CoriolisCorrections,
    /// Warnings.
    pub warnings: Vec<String>,
}

/// The summary of a flight.
pub fn summary(flight: &Flight) -> Summary {
    Summary {
        derived: flight.derived,
        phases: flight.phases.clone(),
        events: flight.events.clone(),
        apogee: flight.apogee,
        impact: flight.impact,
        coriolis: flight.coriolis,
        warnings: flight.warnings.clone(),
    }
}

/// The summary as pretty JSON (non-finite numbers become null).
pub fn summary_json(flight: &Flight) -> String {
    serde_json::to_string_pretty(&summary(flight))
        .unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

/// The Solution rows as CSV with unit-carrying column names.
pub fn solution_csv(flight: &Flight) -> Result<String, csv::Error> {
    to_csv(&flight.rows)
}

/// The critical events as CSV.
pub fn events_csv(flight: &Flight) -> Result<String, csv::Error> {
    to_csv(&flight.events)
}

fn to_csv<T: Serialize>(rows: &[T]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;

    #[test]
    fn json_keys_are_the_documented_ones() {
        let f = crate::run(&manual_single_stage()).unwrap();
        let v: serde_json::Value = serde_json::from_str(&summary_json(&f)).unwrap();
        for key in [
            "sea_level_temperature_r",
            "tropopause_altitude_ft",
            "tropopause_temperature_r",
            "tropopause_pressure_psf",
            "sea_level_density_slug_ft3",
            "launch_site_g_fps2",
            "launch_site_earth_radius_ft",
            "pitch_yaw_wavenumber_rad_per_ft",
            "simulation_launcher_length_ft",
        ] {
            assert!(v["derived"][key].is_number(), "derived.{key}");
        }
        let p = &v["phases"][3];
        for key in [
            "number",
            "name",
            "start_s",
            "end_s",
            "initial_weight_lb",
            "initial_mass_slug",
            "final_weight_lb",
        ] {
            assert!(p.get(key).is_some(), "phases[].{key}");
        }
        assert_eq!(p["initial_weight_lb"], 61.0);
        let names: Vec<&str> = v["events"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["event"].as_str().unwrap())
            .collect();
        for n in [
            "liftoff",
            "launcher_exit",
            "ignition_1",
            "burnout_1",
            "apogee",
            "drogue_deploy",
            "main_deploy",
            "max_q",
            "max_mach",
            "impact",
        ] {
            assert!(names.contains(&n), "event {n} missing from {names:?}");
        }
        for key in ["time_s", "altitude_ft", "range_ft", "velocity_fps"] {
            assert!(
                v["apogee"][key].is_number() && v["impact"][key].is_number(),
                "{key}"
            );
        }
        assert!(v["coriolis"].is_object() && v["warnings"].is_array());
    }

    #[test]
    fn csv_has_a_row_per_solution_row() {
        let f = crate::run(&manual_single_stage()).unwrap();
        let text = solution_csv(&f).unwrap();
        let mut lines = text.lines();
        assert!(lines.next().unwrap().starts_with("talo_s,phase,vz_fps"));
        assert_eq!(lines.count(), f.rows.len());
    }
}
