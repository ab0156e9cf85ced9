//! The hazard table of the Dispersion sheet: one column per scenario and body (the flight, then
//! each dropped stage), one row per figure — impact ellipses, distance percentiles, the keep-out
//! radius, the exceedance probabilities with their Clopper–Pearson intervals, impact speed and
//! energy — under the study's statistics and chart.

use super::hazard::runs_for_bound;
use super::{Exceedance, Statistics, StudyStatistics};
use rust_xlsxwriter::{Format, Worksheet, XlsxError};

/// One value column: its heading and statistics.
struct Column<'a> {
    heading: String,
    stats: &'a Statistics,
}

/// Write the table from row `first`; returns the last row written.
pub(super) fn write_hazard(
    ws: &mut Worksheet,
    first: u32,
    study: &StudyStatistics,
) -> Result<u32, XlsxError> {
    let bold = Format::new().set_bold();
    let title = Format::new().set_bold().set_font_size(12);
    let num = Format::new().set_num_format("#,##0.000");
    let count = Format::new().set_num_format("#,##0");
    let prob = Format::new().set_num_format("0.000000");
    let wrap = Format::new().set_text_wrap().set_bold();
    let mut columns = Vec::new();
    for s in &study.scenarios {
        columns.push(Column {
            heading: s.scenario.name().to_string(),
            stats: &s.statistics,
        });
        for b in &s.boosters {
            columns.push(Column {
                heading: format!("{} stage {} booster", s.scenario.name(), b.stage),
                stats: &b.statistics,
            });
        }
    }
    let Some(head) = columns.first() else {
        return Ok(first);
    };
    let confidence = head.stats.hazard.confidence;
    let pct = 100.0 * confidence;
    let mut r = first;
    ws.write_string_with_format(r, 0, "Hazard figures by scenario and body", &title)?;
    r += 1;
    ws.write_string_with_format(r, 0, "figure", &bold)?;
    for (c, col) in columns.iter().enumerate() {
        ws.write_string_with_format(r, 1 + c as u16, &col.heading, &wrap)?;
    }
    ws.set_row_height(r, 30)?;
    // Rows: label, format, value of a column's statistics.
    type Value = Box<dyn Fn(&Statistics) -> f64>;
    let fixed: Vec<(String, &Format, Value)> = vec![
        (
            "runs that flew".into(),
            &count,
            Box::new(|s: &Statistics| s.runs.ok as f64),
        ),
        (
            "runs that failed".into(),
            &count,
            Box::new(|s: &Statistics| s.runs.failed as f64),
        ),
        (
            "mean impact downrange_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.mean_impact.downrange_ft),
        ),
        (
            "mean impact crossrange_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.mean_impact.crossrange_ft),
        ),
        (
            "1σ semi-major_ft".into(),
            &num,
            Box::new(|s: &Statistics| ell(s, 0).0),
        ),
        (
            "1σ semi-minor_ft".into(),
            &num,
            Box::new(|s: &Statistics| ell(s, 0).1),
        ),
        (
            "2σ semi-major_ft".into(),
            &num,
            Box::new(|s: &Statistics| ell(s, 1).0),
        ),
        (
            "2σ semi-minor_ft".into(),
            &num,
            Box::new(|s: &Statistics| ell(s, 1).1),
        ),
        (
            "3σ semi-major_ft".into(),
            &num,
            Box::new(|s: &Statistics| ell(s, 2).0),
        ),
        (
            "3σ semi-minor_ft".into(),
            &num,
            Box::new(|s: &Statistics| ell(s, 2).1),
        ),
        (
            "major axis clockwise from downrange_deg".into(),
            &num,
            Box::new(|s: &Statistics| ell(s, 0).2),
        ),
        (
            "impact distance p50_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_distance.p50_ft),
        ),
        (
            "impact distance p90_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_distance.p90_ft),
        ),
        (
            "impact distance p99_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_distance.p99_ft),
        ),
        (
            "impact distance p99.9_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_distance.p99_9_ft),
        ),
        (
            "impact distance max_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_distance.max_ft),
        ),
        (
            format!(
                "keep-out radius ({} of impacts)_ft",
                share(head.stats.hazard.containment.share)
            ),
            &num,
            Box::new(|s: &Statistics| s.hazard.containment.radius_ft),
        ),
    ];
    let mut rows = fixed;
    type Part = fn(&Exceedance) -> f64;
    let parts: [(&str, &Format, Part); 4] = [
        ("runs beyond", &count, |e| e.runs_beyond as f64),
        ("estimate", &prob, |e| e.probability),
        ("lower", &prob, |e| e.lower),
        ("upper", &prob, |e| e.upper),
    ];
    for (i, e) in head.stats.hazard.beyond_radius.iter().enumerate() {
        let limit = feet(e.limit_ft);
        for (what, format, part) in parts {
            let what = if what == "lower" || what == "upper" {
                format!("{pct}% {what}")
            } else {
                what.to_string()
            };
            let value: Value = Box::new(move |s: &Statistics| {
                s.hazard.beyond_radius.get(i).map_or(f64::NAN, part)
            });
            rows.push((format!("P(beyond {limit} ft) {what}"), format, value));
        }
    }
    if let Some(c) = head.stats.hazard.above_ceiling {
        let h = feet(c.limit_ft);
        for (what, format, part) in parts {
            let what = match what {
                "runs beyond" => "runs above".to_string(),
                "lower" | "upper" => format!("{pct}% {what}"),
                w => w.to_string(),
            };
            let value: Value = Box::new(move |s: &Statistics| {
                s.hazard.above_ceiling.as_ref().map_or(f64::NAN, part)
            });
            rows.push((format!("P(apogee above {h} ft) {what}"), format, value));
        }
    }
    let tail: Vec<(String, &Format, Value)> = vec![
        (
            format!("{pct}% upper bound with none beyond"),
            &prob,
            Box::new(|s: &Statistics| s.hazard.upper_bound_with_none_beyond),
        ),
        (
            "apogee p50_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.apogee_percentiles.p50_ft),
        ),
        (
            "apogee p99_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.apogee_percentiles.p99_ft),
        ),
        (
            "apogee max_ft".into(),
            &num,
            Box::new(|s: &Statistics| s.apogee_percentiles.max_ft),
        ),
        (
            "impact speed p50_fps".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_speed.p50_fps),
        ),
        (
            "impact speed p90_fps".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_speed.p90_fps),
        ),
        (
            "impact speed p99_fps".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_speed.p99_fps),
        ),
        (
            "impact speed max_fps".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_speed.max_fps),
        ),
        (
            "impact speed p50_mps".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_speed.p50_mps),
        ),
        (
            "impact speed p99_mps".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_speed.p99_mps),
        ),
        (
            "impact speed max_mps".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_speed.max_mps),
        ),
        (
            "impact energy p50_ftlbf".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_energy.p50_ftlbf),
        ),
        (
            "impact energy p90_ftlbf".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_energy.p90_ftlbf),
        ),
        (
            "impact energy p99_ftlbf".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_energy.p99_ftlbf),
        ),
        (
            "impact energy max_ftlbf".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_energy.max_ftlbf),
        ),
        (
            "impact energy p50_j".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_energy.p50_j),
        ),
        (
            "impact energy p99_j".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_energy.p99_j),
        ),
        (
            "impact energy max_j".into(),
            &num,
            Box::new(|s: &Statistics| s.hazard.impact_energy.max_j),
        ),
    ];
    rows.extend(tail);
    for (label, format, value) in &rows {
        r += 1;
        ws.write_string(r, 0, label)?;
        for (c, col) in columns.iter().enumerate() {
            let v = value(col.stats);
            if v.is_finite() {
                ws.write_number_with_format(r, 1 + c as u16, v, format)?;
            } else {
                ws.write_string(r, 1 + c as u16, "#N/A")?;
            }
        }
    }
    r += 2;
    ws.write_string(
        r,
        0,
        format!(
            "Intervals are exact (Clopper–Pearson) at {pct}%. With none of n runs beyond, the upper \
             bound is 1 − ({:.3})^(1/n) ≈ 3.7/n: a bound of 1e-3 needs {} runs, 1e-4 needs {}, \
             1e-5 needs {}.",
            (1.0 - confidence) / 2.0,
            thousands(runs_for_bound(1e-3, confidence)),
            thousands(runs_for_bound(1e-4, confidence)),
            thousands(runs_for_bound(1e-5, confidence)),
        ),
    )?;
    Ok(r)
}

/// (semi-major, semi-minor, orientation) of ellipse `k`.
fn ell(s: &Statistics, k: usize) -> (f64, f64, f64) {
    s.ellipses
        .get(k)
        .map_or((f64::NAN, f64::NAN, f64::NAN), |e| {
            (e.semi_major_ft, e.semi_minor_ft, e.orientation_deg)
        })
}

/// A distance in a label: to 0.1 ft, without a trailing ".0".
fn feet(v: f64) -> String {
    let s = format!("{v:.1}");
    s.strip_suffix(".0").map_or(s.clone(), str::to_string)
}

/// A share as a percentage: 0.997 → "99.7 %".
fn share(s: f64) -> String {
    format!("{} %", (s * 1000.0).round() / 10.0)
}

/// 36887 → "36,887".
pub(super) fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}
