//! What `skyaero dispersion` and `dispersion merge` report: the `--json` document and the
//! terminal's summary of every scenario and body.

use super::runs_path;
use anyhow::{Context, Result};
use skyaero::dispersion::{
    runs_for_bound, Exceedance, HazardOptions, Scenario, Statistics, StudyHeader, StudyStatistics,
};
use skyaero::outputs::OutputSet;
use skyaero::Run;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

/// The `--json` document.
#[derive(serde::Serialize)]
struct Report<'a> {
    study: StudyInfo<'a>,
    /// The nominal deck flown as `run` flies it (a study that flew its runs; not a merge).
    #[serde(skip_serializing_if = "Option::is_none")]
    nominal: Option<Nominal<'a>>,
    /// The uncertainties that change nothing in the nominal deck.
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    uncertainty_warnings: &'a [skyaero::Warning],
    /// The first scenario's flight statistics, at the top level as a one-scenario study has
    /// always had them.
    #[serde(flatten)]
    statistics: &'a Statistics,
    /// Every scenario's statistics, each with its boosters'.
    scenarios: &'a [skyaero::dispersion::ScenarioStatistics],
    workbook: String,
    runs_csv: String,
    /// The impacts outside `--boundary`.
    #[serde(skip_serializing_if = "Option::is_none")]
    boundary: Option<&'a BoundaryReport>,
}

/// How many impacts landed outside the range boundary: the first scenario's at the top level,
/// as the study's other figures are, and every scenario's in `scenarios`.
#[derive(serde::Serialize)]
pub(super) struct BoundaryReport {
    pub(super) file: String,
    #[serde(flatten)]
    pub(super) first: BoundaryCount,
    pub(super) scenarios: Vec<BoundaryCount>,
}

/// One scenario's impacts outside the boundary, with the exact 95 % interval of the share.
#[derive(Clone, Copy, serde::Serialize)]
pub(super) struct BoundaryCount {
    pub(super) scenario: Scenario,
    pub(super) outside: u64,
    pub(super) runs: u64,
    pub(super) share_outside: f64,
    /// Clopper–Pearson, as the study's other probabilities.
    pub(super) share_outside_interval: (f64, f64),
}

/// The nominal flight in the study's JSON: what `run --json` reports for the deck.
#[derive(serde::Serialize)]
struct Nominal<'a> {
    apogee: &'a skyaero::flight::EventPoint,
    impact: &'a skyaero::ImpactPoint,
    impact_speed_fps: f64,
    warnings: &'a [skyaero::Warning],
    /// The stages the nominal flight drops, each flown to the ground.
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    boosters: &'a [skyaero::flight::BoosterImpact],
}

impl<'a> Nominal<'a> {
    fn of(run: &'a Run, boosters: &'a [skyaero::flight::BoosterImpact]) -> Nominal<'a> {
        Nominal {
            apogee: run.apogee(),
            impact: run.impact(),
            impact_speed_fps: run.primary().impact.velocity_fps,
            warnings: run.warnings(),
            boosters,
        }
    }
}

#[derive(serde::Serialize)]
struct StudyInfo<'a> {
    title: &'a str,
    seed: u64,
    runs: u64,
    shard: u64,
    shards: u64,
    wind: skyaero::WindComponent,
    scenarios: Vec<Scenario>,
    boosters: &'a [u8],
    hazard: &'a HazardOptions,
}

/// What a study or merge reports once its outputs are staged.
pub(super) struct Finish<'a> {
    pub(super) header: &'a StudyHeader,
    pub(super) hazard: &'a HazardOptions,
    /// Given when the runs were flown, not merged.
    pub(super) flown: Option<Flown<'a>>,
    pub(super) study: &'a StudyStatistics,
    pub(super) output: &'a Path,
    pub(super) json: Option<&'a Path>,
    pub(super) started: Instant,
    pub(super) boundary: Option<&'a BoundaryReport>,
}

/// What a study that flew its runs adds to the report.
#[derive(Clone, Copy)]
pub(super) struct Flown<'a> {
    pub(super) flights_per_run: u64,
    pub(super) nominal: &'a Run,
    pub(super) boosters: &'a [skyaero::flight::BoosterImpact],
    pub(super) uncertainty_warnings: &'a [skyaero::Warning],
}

impl Finish<'_> {
    /// Stage the JSON, rename every output in `set` into place, and print the summary.
    /// Returns how many runs failed (over every scenario).
    pub(super) fn commit(self, mut set: OutputSet) -> Result<u64> {
        let Finish {
            header,
            hazard,
            flown,
            study,
            output,
            json,
            started,
            boundary,
        } = self;
        let flights_per_run = flown.map(|f| f.flights_per_run);
        let nominal = flown.map(|f| (f.nominal, f.boosters));
        let uncertainty_warnings = flown.map_or(&[][..], |f| f.uncertainty_warnings);
        let stats = study.first().context("no scenario")?;
        let to_stdout = json == Some(Path::new("-"));
        if let Some(json) = json {
            let report = Report {
                study: StudyInfo {
                    title: &header.title,
                    seed: header.seed,
                    runs: header.runs,
                    shard: header.shard,
                    shards: header.shards,
                    wind: header.wind,
                    scenarios: header.scenarios(),
                    boosters: &header.boosters,
                    hazard,
                },
                nominal: nominal.map(|(run, b)| Nominal::of(run, b)),
                uncertainty_warnings,
                statistics: stats,
                scenarios: &study.scenarios,
                workbook: output.display().to_string(),
                runs_csv: runs_path(output).display().to_string(),
                boundary,
            };
            let text = serde_json::to_string_pretty(&report)?;
            if !to_stdout {
                set.stage(json, text.as_bytes())?;
            }
            set.commit()?;
            if to_stdout {
                writeln!(std::io::stdout().lock(), "{text}")?;
            }
        } else {
            set.commit()?;
        }
        let mut out: Box<dyn Write> = if to_stdout {
            Box::new(std::io::stderr())
        } else {
            Box::new(std::io::stdout())
        };
        let secs = started.elapsed().as_secs_f64();
        let s = stats;
        let rate = s.runs.total as f64 / secs;
        // A merge flew nothing: it reports no rate.
        let done = match flights_per_run {
            Some(k) => {
                let scenarios = header.scenarios().len();
                let bodies = 1 + header.boosters.len();
                let three_d = flown.is_some_and(|f| !f.nominal.model().is_planar());
                let mut what = if three_d {
                    "one 3-D flight, the whole wind at once".to_string()
                } else {
                    skyaero::dispersion::wind_runs(header.wind).to_string()
                };
                if scenarios > 1 {
                    what += &format!(", in {scenarios} scenarios");
                }
                if bodies > 1 {
                    what += &format!(
                        ", for the rocket and {}",
                        count(bodies as u64 - 1, "booster")
                    );
                }
                format!(
                    "in {secs:.2} s, {rate:.0} runs/s, {:.0} flights/s ({k} per run: {what})",
                    rate * k as f64,
                )
            }
            None => format!("merged in {secs:.2} s"),
        };
        writeln!(
            out,
            "{}: {} ({} flew, {} failed) {done}",
            header.title,
            count(s.runs.total, "run"),
            s.runs.ok,
            s.runs.failed,
        )?;
        if let Some((n, boosters)) = nominal {
            let p = n.impact().point;
            writeln!(
                out,
                "  nominal: apogee {:.1} ft MSL, impact {} ft downrange, {} ft crossrange at {:.1} ft/s",
                n.apogee().altitude_ft,
                tenths(p.downrange_ft),
                tenths(p.crossrange_ft),
                n.primary().impact.velocity_fps
            )?;
            for b in boosters {
                let q = b.impact.point;
                writeln!(
                    out,
                    "  nominal stage {} booster ({:.1} lb, dropped at {:.2} s): impact {} ft downrange, {} ft crossrange at {:.1} s, {:.1} ft/s",
                    b.stage,
                    b.weight_lb,
                    b.separation_time_s,
                    tenths(q.downrange_ft),
                    tenths(q.crossrange_ft),
                    b.impact.predicted_time_s,
                    b.impact_speed_fps
                )?;
            }
            let acknowledged =
                skyaero::deck::Acknowledged::new(n.warnings(), &n.deck().acknowledged_warnings);
            for w in acknowledged.open() {
                writeln!(out, "  nominal warning: {w}")?;
            }
            if let Some(line) = acknowledged.summary_line() {
                writeln!(out, "  nominal: {line}")?;
            }
        }
        for w in uncertainty_warnings {
            writeln!(out, "  uncertainty warning: {w}")?;
        }
        let several = study.scenarios.len() > 1;
        for sc in &study.scenarios {
            let indent = if several {
                writeln!(
                    out,
                    "  scenario {}: {} flew, {} failed",
                    sc.scenario, sc.statistics.runs.ok, sc.statistics.runs.failed
                )?;
                "    "
            } else {
                "  "
            };
            body(&mut out, indent, &sc.statistics, true)?;
            for b in &sc.boosters {
                writeln!(
                    out,
                    "{indent}stage {} booster: {} landed, {} failed",
                    b.stage, b.statistics.runs.ok, b.statistics.runs.failed
                )?;
                body(&mut out, &format!("{indent}  "), &b.statistics, false)?;
            }
        }
        let n = s.runs.ok;
        if n > 0 && !hazard.radii_ft.is_empty() || hazard.ceiling_ft.is_some() {
            writeln!(
                out,
                "  intervals are exact (Clopper–Pearson) at 95 %; with none of {n} runs beyond, the upper bound is {}: a bound of 1e-4 needs {} runs",
                sig(s.hazard.upper_bound_with_none_beyond),
                thousands(runs_for_bound(1e-4, hazard.confidence))
            )?;
        }
        let failed = study.failed();
        for sc in &study.scenarios {
            for f in &sc.statistics.failures {
                if several {
                    writeln!(out, "  failed run {} ({}): {}", f.run, sc.scenario, f.error)?;
                } else {
                    writeln!(out, "  failed run {}: {}", f.run, f.error)?;
                }
            }
        }
        if let Some(b) = boundary {
            for c in &b.scenarios {
                let (lo, hi) = c.share_outside_interval;
                writeln!(
                    out,
                    "  outside the boundary {}{}: {} of {} impacts ({:.2} %, 95 % interval {:.2}–{:.2} %)",
                    b.file,
                    if several {
                        format!(" ({})", c.scenario)
                    } else {
                        String::new()
                    },
                    c.outside,
                    c.runs,
                    100.0 * c.share_outside,
                    100.0 * lo,
                    100.0 * hi
                )?;
            }
        }
        let listed: u64 = study
            .scenarios
            .iter()
            .map(|sc| sc.statistics.failures.len() as u64)
            .sum();
        if failed > listed {
            writeln!(
                out,
                "  … and {} more failed runs (status \"failed\" in {})",
                failed - listed,
                runs_path(output).display()
            )?;
        }
        writeln!(
            out,
            "  wrote {} and {}",
            output.display(),
            runs_path(output).display()
        )?;
        Ok(failed)
    }
}

/// An ellipse's major axis as a direction in [0°, 180°) clockwise from downrange: an axis
/// has no sense, so −62.7° and 117.3° are the same line, and −0.0 prints as 0.0.
fn axis_deg(orientation_deg: f64) -> f64 {
    let a = orientation_deg.rem_euclid(180.0);
    if a == 0.0 || a >= 179.95 {
        0.0
    } else {
        a
    }
}

/// The statistics of one body of one scenario, each line after `indent`; `flight` adds the
/// apogee, which a dropped stage's report leaves out.
fn body(out: &mut dyn Write, indent: &str, s: &Statistics, flight: bool) -> Result<()> {
    writeln!(
        out,
        "{indent}mean impact {} ft downrange, {} ft crossrange",
        tenths(s.mean_impact.downrange_ft),
        tenths(s.mean_impact.crossrange_ft)
    )?;
    for e in &s.ellipses {
        writeln!(
            out,
            "{indent}{}σ ellipse: semi-axes {:.1} × {:.1} ft, major axis {:.1}° clockwise from downrange",
            e.sigma,
            e.semi_major_ft,
            e.semi_minor_ft,
            axis_deg(e.orientation_deg)
        )?;
    }
    if let Some(f) = s.farthest_impact {
        writeln!(
            out,
            "{indent}farthest impact: run {} at {:.1} ft",
            f.run, f.distance_ft
        )?;
    }
    if flight {
        let p = s.apogee_percentiles;
        writeln!(
            out,
            "{indent}apogee p1 {:.1}, p50 {:.1}, p99 {:.1} ft",
            p.p1_ft, p.p50_ft, p.p99_ft
        )?;
    }
    let h = &s.hazard;
    let d = h.impact_distance;
    writeln!(
        out,
        "{indent}impact distance from the launcher p50 {:.1}, p90 {:.1}, p99 {:.1}, p99.9 {:.1}, max {:.1} ft; keep-out radius {:.1} ft holds {} % of impacts",
        d.p50_ft,
        d.p90_ft,
        d.p99_ft,
        d.p99_9_ft,
        d.max_ft,
        h.containment.radius_ft,
        100.0 * h.containment.share
    )?;
    for e in &h.beyond_radius {
        writeln!(
            out,
            "{indent}P(beyond {:.0} ft) = {}",
            e.limit_ft,
            exceedance(e)
        )?;
    }
    if let Some(e) = &h.above_ceiling {
        writeln!(
            out,
            "{indent}P(apogee above {:.0} ft) = {}",
            e.limit_ft,
            exceedance(e)
        )?;
    }
    let v = h.impact_speed;
    let k = h.impact_energy;
    writeln!(
        out,
        "{indent}impact speed p50 {:.1}, p99 {:.1}, max {:.1} ft/s ({:.1}, {:.1}, {:.1} m/s); energy p50 {}, p99 {}, max {} ft·lbf ({}, {}, {} J)",
        v.p50_fps, v.p99_fps, v.max_fps, v.p50_mps, v.p99_mps, v.max_mps,
        sig(k.p50_ftlbf), sig(k.p99_ftlbf), sig(k.max_ftlbf),
        sig(k.p50_j), sig(k.p99_j), sig(k.max_j)
    )?;
    Ok(())
}

/// "k/n = p (95 % CI lo – hi)".
fn exceedance(e: &Exceedance) -> String {
    format!(
        "{}/{} = {} (95 % interval {} – {})",
        e.runs_beyond,
        e.runs,
        sig(e.probability),
        sig(e.lower),
        sig(e.upper)
    )
}

/// A number to four significant figures, in scientific notation when small or large.
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}

/// 36887 → "36,887".
fn thousands(n: u64) -> String {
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

/// "1 run", "2 runs".
fn count(n: u64, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

/// `v` to 0.1, with a value that rounds to zero shown as 0.0, never -0.0.
fn tenths(v: f64) -> String {
    let s = format!("{v:.1}");
    if s == "-0.0" {
        "0.0".into()
    } else {
        s
    }
}

#[cfg(test)]
mod axis_tests {
    use super::axis_deg;

    #[test]
    fn an_ellipse_axis_is_a_direction_in_0_to_180_degrees() {
        assert!((axis_deg(-62.7) - 117.3).abs() < 1e-9);
        assert_eq!(axis_deg(-0.0).to_string(), "0");
        assert_eq!(axis_deg(180.0), 0.0);
        assert!((axis_deg(58.6) - 58.6).abs() < 1e-12);
        assert!((axis_deg(-179.99) - 0.0).abs() < 0.02);
    }
}
