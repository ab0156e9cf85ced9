//! Machine-readable outputs of a run: the JSON summary with stable key names for scripts
//! (`run --json`), the CSV tables (`run --csv`), the launcher-angles summary and the batch
//! summary's columns. Text only; writing files is the caller's job.

use crate::deck::{Acknowledged, Acknowledgement, ReportedWarning};
use crate::geodesy::{GeoPoint, LaunchSite};
use crate::physics::launcher_angles::bearing_deg;
use crate::sim::{
    AnglesIteration, AnglesSolution, CoriolisCorrections, CriticalEvent, Derived, EventPoint,
    ImpactPoint, ModelComparison, PhaseSummary, Run,
};
use serde::Serialize;

/// The `run --json` document. Key names are a stable interface for scripts.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Summary {
    /// The workbook's white cells.
    pub derived: Derived,
    /// The thirteen phases (Figure 12 and when each flew).
    pub phases: Vec<PhaseSummary>,
    /// Critical events in time order.
    pub events: Vec<CriticalEvent>,
    /// Apogee.
    pub apogee: EventPoint,
    /// Impact: the primary run's impact event and the predicted impact point (`downrange_ft`,
    /// `crossrange_ft`, `north_ft`, `east_ft`, `before_coriolis`, `coriolis_applied`).
    pub impact: ImpactSummary,
    /// The cross-plane run's impact, when both components were flown.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cross_plane_impact: Option<EventPoint>,
    /// Off-line Coriolis corrections (model §10).
    pub coriolis: CoriolisCorrections,
    /// Warnings, each with its stable `code`, the `cells` it concerns, its `message`, and
    /// whether the deck `acknowledged` its code (with the `reason`).
    pub warnings: Vec<ReportedWarning>,
    /// The deck's acknowledgements of codes the run raised no warning of.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub unraised_acknowledgements: Vec<Acknowledgement>,
    /// Every stage the flight drops, flown to the ground as its own body (absent for a flight
    /// that drops none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub boosters: Vec<BoosterSummary>,
    /// `"3d"` when the three-dimensional model flew (model §13); absent for the planar one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<&'static str>,
    /// The planar and three-dimensional impact points side by side (`run --model both`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model_comparison: Option<ModelComparison>,
}

/// A dropped stage's impact in the summary: where and when it lands (Coriolis applied), or why
/// it could not be flown.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct BoosterSummary {
    /// The stage, 1-based.
    pub stage: u8,
    /// Separation TALO, s.
    pub separation_time_s: f64,
    /// The body's weight, lb.
    pub weight_lb: f64,
    /// Along the trajectory azimuth, ft.
    pub downrange_ft: f64,
    /// To the right of the trajectory plane, ft.
    pub crossrange_ft: f64,
    /// North of the launcher, ft.
    pub north_ft: f64,
    /// East of the launcher, ft.
    pub east_ft: f64,
    /// Impact TALO, s.
    pub time_s: f64,
    /// Speed at impact, ft/s.
    pub impact_speed_fps: f64,
    /// Why the body has no impact, when it has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The dropped stages of a run, flown (`Run::boosters`); a body that cannot be flown is listed
/// with its error and no numbers.
pub fn booster_summaries(run: &Run) -> Vec<BoosterSummary> {
    let separations = &run.primary().separations;
    if separations.is_empty() {
        return Vec::new();
    }
    match run.boosters() {
        Ok(bs) => bs
            .iter()
            .map(|b| {
                let p = b.impact.point;
                BoosterSummary {
                    stage: b.stage,
                    separation_time_s: b.separation_time_s,
                    weight_lb: b.weight_lb,
                    downrange_ft: p.downrange_ft,
                    crossrange_ft: p.crossrange_ft,
                    north_ft: p.north_ft,
                    east_ft: p.east_ft,
                    time_s: b.impact.predicted_time_s,
                    impact_speed_fps: b.impact_speed_fps,
                    error: None,
                }
            })
            .collect(),
        Err(e) => separations
            .iter()
            .map(|s| BoosterSummary {
                stage: s.stage,
                separation_time_s: s.time_s,
                weight_lb: s.weight_lb,
                downrange_ft: f64::NAN,
                crossrange_ft: f64::NAN,
                north_ft: f64::NAN,
                east_ft: f64::NAN,
                time_s: f64::NAN,
                impact_speed_fps: f64::NAN,
                error: Some(crate::message::with_causes(&e)),
            })
            .collect(),
    }
}

/// The impact block of the summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ImpactSummary {
    /// The impact event of the (primary) run.
    #[serde(flatten)]
    pub event: EventPoint,
    /// The predicted impact point of the wind runs, Coriolis applied.
    #[serde(flatten)]
    pub predicted: ImpactPoint,
    /// The predicted impact point's latitude and longitude (`latitude_deg`, `longitude_deg`),
    /// when the deck gives the launch site's longitude.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub position: Option<GeoPoint>,
}

/// The summary of a run: the primary flight's, with the predicted impact point.
pub fn summary(run: &Run) -> Summary {
    let flight = run.primary();
    let acknowledged = Acknowledged::new(run.warnings(), &run.deck().acknowledged_warnings);
    Summary {
        derived: flight.derived,
        phases: flight.phases.clone(),
        events: flight.events.clone(),
        apogee: flight.apogee,
        impact: ImpactSummary {
            // A 3-D flight's crossrange is the predicted point's `crossrange_ft` (the same).
            event: EventPoint {
                crossrange_ft: None,
                ..flight.impact
            },
            predicted: *run.impact(),
            position: LaunchSite::of(run.deck())
                .map(|site| site.place(run.impact().point.north_ft, run.impact().point.east_ft)),
        },
        cross_plane_impact: run.cross().map(|c| c.impact),
        coriolis: flight.coriolis,
        warnings: acknowledged.warnings,
        unraised_acknowledgements: acknowledged.unraised,
        boosters: booster_summaries(run),
        model: (!run.model().is_planar()).then(|| run.model().name()),
        model_comparison: run.model_comparison().copied(),
    }
}

/// The summary as pretty JSON (non-finite numbers become null).
pub fn summary_json(run: &Run) -> String {
    to_json(&summary(run))
}

fn to_json(s: &Summary) -> String {
    serde_json::to_string_pretty(s).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

/// The `angles --json` document: the manual's procedure (§11) as flown and the refined setting.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct AnglesSummary {
    /// Cross-plane wind-induced impact displacement at QE = 90°, D_c, ft.
    pub d_c_ft: f64,
    /// Zero-wind sweep, by tilt.
    pub zero_wind_sweep: Vec<SweepPoint>,
    /// In-plane-wind sweep, by tilt.
    pub in_plane_wind_sweep: Vec<SweepPoint>,
    /// Cross-plane compensatory tilt T_C, deg.
    pub t_c_deg: f64,
    /// In-plane compensatory tilt T_I, deg.
    pub t_i_deg: f64,
    /// Total tilt T_T, deg.
    pub t_t_deg: f64,
    /// The sheet's QE, deg (before the refinement).
    pub manual_qe_deg: f64,
    /// The sheet's true launcher azimuth, deg clockwise from north in [0, 360) (absolute, not
    /// added to the trajectory azimuth).
    pub manual_launcher_azimuth_deg: f64,
    /// Refined quadrant elevation, deg.
    pub qe_deg: f64,
    /// Refined true launcher azimuth, deg clockwise from north in [0, 360) (absolute).
    pub launcher_azimuth_deg: f64,
    /// Achieved impact along the trajectory azimuth, ft (both winds, Coriolis applied).
    pub achieved_downrange_ft: f64,
    /// Achieved impact across it, ft.
    pub achieved_crossrange_ft: f64,
    /// Distance from the target, ft.
    pub achieved_miss_ft: f64,
    /// Every flight of the closed loop, the sheet's setting first.
    pub iterations: Vec<AnglesIteration>,
}

/// One flight of a tilt sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct SweepPoint {
    /// Tilt 90° − QE, deg.
    pub tilt_deg: f64,
    /// Impact range, ft.
    pub impact_range_ft: f64,
}

fn sweep(table: &[(f64, f64)]) -> Vec<SweepPoint> {
    let mut v: Vec<SweepPoint> = table
        .iter()
        .map(|&(impact_range_ft, tilt_deg)| SweepPoint {
            tilt_deg,
            impact_range_ft,
        })
        .collect();
    v.sort_by(|a, b| a.tilt_deg.total_cmp(&b.tilt_deg));
    v
}

/// The summary of a launcher-angles solution.
pub fn angles_summary(s: &AnglesSolution) -> AnglesSummary {
    let last = s.last();
    AnglesSummary {
        d_c_ft: s.sheet.cross_displacement_ft,
        zero_wind_sweep: sweep(&s.sheet.zero_wind),
        in_plane_wind_sweep: sweep(&s.sheet.in_plane_wind),
        t_c_deg: s.manual.cross_tilt_deg,
        t_i_deg: s.manual.in_plane_tilt_deg,
        t_t_deg: s.manual.total_tilt_deg,
        manual_qe_deg: s.manual.quadrant_elevation_deg,
        manual_launcher_azimuth_deg: bearing_deg(s.manual.launcher_azimuth_deg),
        qe_deg: last.qe_deg,
        launcher_azimuth_deg: bearing_deg(last.launcher_azimuth_deg),
        achieved_downrange_ft: last.achieved_downrange_ft,
        achieved_crossrange_ft: last.achieved_crossrange_ft,
        achieved_miss_ft: last.miss_ft,
        iterations: s
            .iterations
            .iter()
            .map(|it| AnglesIteration {
                launcher_azimuth_deg: bearing_deg(it.launcher_azimuth_deg),
                ..*it
            })
            .collect(),
    }
}

/// The launcher-angles summary as pretty JSON.
pub fn angles_json(s: &AnglesSolution) -> String {
    serde_json::to_string_pretty(&angles_summary(s))
        .unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

/// The primary flight's Solution rows as CSV with unit-carrying column names.
pub fn solution_csv(run: &Run) -> Result<String, csv::Error> {
    to_csv(&run.primary().rows)
}

/// The primary flight's critical events as CSV.
pub fn events_csv(run: &Run) -> Result<String, csv::Error> {
    to_csv(&run.primary().events)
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

/// Columns of the batch summary (sheet, CSV and the keys of each JSON row), with units (`skyaero
/// batch`, `batch::SUMMARY_COLUMNS`); the output policy recognises our summaries by them. The
/// impact is the run's predicted impact point, as `run` reports it.
pub const BATCH_SUMMARY_COLUMNS: [&str; 16] = [
    "file",
    "status",
    "wind",
    "apogee_agl_ft",
    "apogee_msl_ft",
    "apogee_time_s",
    "impact_downrange_ft",
    "impact_crossrange_ft",
    "impact_north_ft",
    "impact_east_ft",
    "impact_time_s",
    "impact_speed_fps",
    "max_mach",
    "max_q_psf",
    "warnings",
    "error",
];

/// The batch summary's columns before it carried the predicted impact point: a summary an
/// earlier skyaero wrote is still ours to replace.
pub const EARLIER_BATCH_SUMMARY_COLUMNS: [&str; 9] = [
    "file",
    "status",
    "apogee_ft",
    "apogee_time_s",
    "impact_range_ft",
    "impact_time_s",
    "max_mach",
    "max_q_psf",
    "error",
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;
    use crate::sim::Fidelity;

    #[test]
    fn json_keys_are_the_documented_ones() {
        let f = manual_single_stage()
            .prepare()
            .unwrap()
            .fly(Fidelity::Full)
            .unwrap();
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
    fn the_wind_runs_add_the_impact_point() {
        let deck = crate::deck::example::manual_with_wind();
        let w = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
        let v: serde_json::Value = serde_json::from_str(&summary_json(&w)).unwrap();
        let i = &v["impact"];
        for key in [
            "time_s",
            "range_ft",
            "downrange_ft",
            "crossrange_ft",
            "north_ft",
            "east_ft",
        ] {
            assert!(i[key].is_number(), "impact.{key}");
        }
        let c = &i["coriolis_applied"];
        for key in [
            "north_change_ft",
            "east_change_ft",
            "downrange_change_ft",
            "time_change_s",
        ] {
            assert!(c[key].is_number(), "impact.coriolis_applied.{key}");
        }
        // After = before + applied.
        let after = i["east_ft"].as_f64().unwrap();
        let before = i["before_coriolis"]["east_ft"].as_f64().unwrap();
        assert_eq!(after, before + c["east_change_ft"].as_f64().unwrap());
        assert_eq!(i["wind"], "both");
        assert!(v["cross_plane_impact"]["range_ft"].is_number());
    }

    #[test]
    fn csv_has_a_row_per_solution_row() {
        let f = manual_single_stage()
            .prepare()
            .unwrap()
            .fly(Fidelity::Full)
            .unwrap();
        let text = solution_csv(&f).unwrap();
        let mut lines = text.lines();
        assert!(lines.next().unwrap().starts_with("talo_s,phase,vz_fps"));
        assert_eq!(lines.count(), f.primary().rows.len());
    }
}
