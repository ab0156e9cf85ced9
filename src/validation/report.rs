//! Running the validation set and reporting it: a table per case (simulated against measured
//! apogee, RocketPy's published error, time to apogee), the simulated altitude history beside
//! the measured one, a report workbook with one chart per logged flight, and a Markdown table.

use rust_xlsxwriter::{
    Chart, ChartFont, ChartLegendPosition, ChartType, Format, Workbook, XlsxError,
};
use std::path::{Path, PathBuf};

use super::case::{read_case, Case, CaseKind, LogPoint};
use super::descent::{descent, Descent};
use super::{ValidationError, METRES_PER_FOOT};
use crate::deck::Deck;
use crate::sim::{Fidelity, Prepared, RunError};
use crate::workbook::read::{read_deck_file_with_labels, LabelMap};
use crate::workbook::WriteError;

/// How much warmer than the standard day the sensitivity run flies, °F (10 °C): what flying a
/// standard day costs when the real day was that much warmer.
pub const HOT_DAY_DELTA_F: f64 = 18.0;

/// One case flown.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct CaseResult {
    /// The workbook.
    pub file: PathBuf,
    /// Its reference data.
    pub case: Case,
    /// Simulated apogee above the pad, m.
    pub simulated_apogee_agl_m: f64,
    /// Simulated apogee above mean sea level, m (the atmosphere works in MSL).
    pub simulated_apogee_msl_m: f64,
    /// Simulated time to apogee, s.
    pub apogee_time_s: f64,
    /// Time of the log's highest sample, s.
    pub measured_apogee_time_s: Option<f64>,
    /// Simulated apogee against measured, % of measured.
    pub error_pct: Option<f64>,
    /// Apogee change when the day is [`HOT_DAY_DELTA_F`] warmer than standard, %.
    pub hot_day_change_pct: f64,
    /// Apogee change when the thrust table is flown as given at every altitude, without model
    /// §5's ambient-pressure term (p0 − p)·A_e — how RocketPy flies a curve — %.
    pub no_pressure_term_change_pct: f64,
    /// Largest Mach number of the flight.
    pub max_mach: f64,
    /// Range at impact, m.
    pub impact_range_m: f64,
    /// Time of impact, s.
    pub impact_time_s: f64,
    /// Simulated altitude above the pad, (s, m), at the Solution's print interval up to the end
    /// of the log (or impact without a log).
    pub history: Vec<LogPoint>,
    /// The descent under each chute and the landing, against the log.
    pub descent: Descent,
    /// The run's warnings.
    pub warnings: Vec<crate::deck::Warning>,
}

/// Runs every validation workbook of `dir` ([`case_files`]), in file-name order. A workbook
/// that cannot be read or flown is an error naming it.
pub fn validate(dir: &Path) -> Result<Vec<CaseResult>, ValidationError> {
    validate_with_labels(dir, &LabelMap::default())
}

/// [`validate`] with a user's label map placing the inputs of customised workbooks.
pub fn validate_with_labels(
    dir: &Path,
    labels: &LabelMap,
) -> Result<Vec<CaseResult>, ValidationError> {
    case_files(dir)?
        .iter()
        .map(|f| run_case(f, labels))
        .collect()
}

/// The validation workbooks of `dir`, sorted: every `*.xlsx` except skyaero's own results (a
/// report saved into the folder is neither a case nor an input, and a re-run replaces it).
pub fn case_files(dir: &Path) -> Result<Vec<PathBuf>, ValidationError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|source| ValidationError::List {
            path: dir.to_path_buf(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("xlsx"))
                && !crate::workbook::mark::is_marked_result(p)
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(ValidationError::NoCases {
            path: dir.to_path_buf(),
        });
    }
    Ok(files)
}

fn run_case(file: &Path, labels: &LabelMap) -> Result<CaseResult, ValidationError> {
    let case = read_case(file)?;
    let read =
        read_deck_file_with_labels(file, labels).map_err(|source| ValidationError::Read {
            path: file.to_path_buf(),
            source,
        })?;
    let fly = |deck: &Deck, variant: &'static str| {
        Prepared::with_provenance(deck.clone(), read.provenance.clone())
            .map_err(RunError::from)
            .and_then(|p| p.fly(Fidelity::Full))
            .map(|run| run.primary().clone())
            .map_err(|source| ValidationError::Run {
                path: file.to_path_buf(),
                variant,
                source,
            })
    };
    let deck = read.deck.clone();
    let flight = fly(&deck, "")?;
    let pad_ft = deck.initial.altitude_ft;
    let agl_m = |ft: f64| (ft - pad_ft) * METRES_PER_FOOT;
    let simulated_apogee_agl_m = agl_m(flight.apogee.altitude_ft);
    let mut hot: Deck = deck.clone();
    hot.site.launch_temperature_f += HOT_DAY_DELTA_F;
    let hot_flight = fly(&hot, " (warm day)")?;
    let hot_day_change_pct =
        100.0 * (agl_m(hot_flight.apogee.altitude_ft) / simulated_apogee_agl_m - 1.0);
    let bare = fly(&without_pressure_term(&deck), " (no pressure term)")?;
    let no_pressure_term_change_pct =
        100.0 * (agl_m(bare.apogee.altitude_ft) / simulated_apogee_agl_m - 1.0);
    let log_end = case.log.last().map_or(f64::INFINITY, |p| p.time_s);
    let history = flight
        .rows
        .iter()
        .filter(|r| r.talo_s <= log_end)
        .map(|r| LogPoint {
            time_s: r.talo_s,
            altitude_agl_m: agl_m(r.altitude_ft),
        })
        .collect();
    let measured_apogee_time_s = case
        .log
        .iter()
        .max_by(|a, b| a.altitude_agl_m.total_cmp(&b.altitude_agl_m))
        .map(|p| p.time_s);
    let error_pct = case
        .measured_apogee_agl_m
        .map(|m| 100.0 * (simulated_apogee_agl_m / m - 1.0));
    Ok(CaseResult {
        file: file.to_path_buf(),
        simulated_apogee_msl_m: flight.apogee.altitude_ft * METRES_PER_FOOT,
        apogee_time_s: flight.apogee.time_s,
        measured_apogee_time_s,
        error_pct,
        hot_day_change_pct,
        no_pressure_term_change_pct,
        max_mach: flight.rows.iter().map(|r| r.mach).fold(0.0, f64::max),
        impact_range_m: flight.impact.range_ft * METRES_PER_FOOT,
        impact_time_s: flight.impact.time_s,
        history,
        descent: descent(&deck, &flight, &case.log),
        warnings: flight.warnings.clone(),
        simulated_apogee_agl_m,
        case,
    })
}

/// The deck with every nozzle exit area shrunk to a negligible [`NEGLIGIBLE_EXIT_AREA_FT2`] and
/// Cp_base scaled up to match, so that the power-off drag Cd_on + Cp_base·A_e/S_ref (model §6)
/// is unchanged while the thrust's ambient-pressure term p·A_e (model §5) vanishes.
fn without_pressure_term(deck: &Deck) -> Deck {
    let mut d = deck.clone();
    for s in &mut d.stages {
        if s.nozzle_exit_area_ft2 > 0.0 {
            let k = s.nozzle_exit_area_ft2 / NEGLIGIBLE_EXIT_AREA_FT2;
            for p in &mut s.drag {
                p.cp_base *= k;
            }
            s.nozzle_exit_area_ft2 = NEGLIGIBLE_EXIT_AREA_FT2;
        }
    }
    d
}

/// An exit area whose pressure thrust, 2116 lbf/ft² × 1e-9 ft², is two micro-pounds.
const NEGLIGIBLE_EXIT_AREA_FT2: f64 = 1e-9;

/// Mean absolute apogee error over the flight cases, %, ours and RocketPy's.
pub fn mean_absolute_errors(results: &[CaseResult]) -> (f64, f64) {
    let flights: Vec<&CaseResult> = results
        .iter()
        .filter(|r| r.case.kind == CaseKind::Flight)
        .collect();
    let n = flights.len().max(1) as f64;
    let ours = flights
        .iter()
        .filter_map(|r| r.error_pct)
        .map(f64::abs)
        .sum::<f64>()
        / n;
    let theirs = flights
        .iter()
        .filter_map(|r| r.case.rocketpy_error_pct())
        .map(f64::abs)
        .sum::<f64>()
        / n;
    (ours, theirs)
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or("—".to_owned(), |v| format!("{v:.decimals$}"))
}

fn signed(v: Option<f64>) -> String {
    v.map_or("—".to_owned(), |v| format!("{v:+.1}"))
}

/// The start of [`markdown`]'s table, by which the output policy knows an earlier one.
pub const MARKDOWN_HEADER: &str = "| Case | Measured apogee, m |";

/// The report as a Markdown table (docs/validation.md), one row per case and the means.
pub fn markdown(results: &[CaseResult]) -> String {
    let mut s = String::from(MARKDOWN_HEADER);
    s.push_str(
        " Simulated apogee, m | Error, % | RocketPy apogee, m | \
         RocketPy error, % | Time to apogee, s (sim / log) | +10 °C day, % | No p·A_e term, % |\n\
         | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for r in results {
        let c = &r.case;
        let measured = match (c.measured_apogee_agl_m, c.reference_apogee_agl_m) {
            (Some(m), _) => format!("{m:.0}"),
            (None, Some(reference)) => format!("({reference:.0}: {})", c.reference),
            (None, None) => "—".to_owned(),
        };
        s.push_str(&format!(
            "| {} | {} | {:.0} | {} | {} | {} | {:.1} / {} | {:+.1} | {:+.1} |\n",
            c.name,
            measured,
            r.simulated_apogee_agl_m,
            signed(r.error_pct),
            opt(c.rocketpy_apogee_agl_m, 0),
            signed(c.rocketpy_error_pct()),
            r.apogee_time_s,
            opt(r.measured_apogee_time_s, 1),
            r.hot_day_change_pct,
            r.no_pressure_term_change_pct,
        ));
    }
    let (ours, theirs) = mean_absolute_errors(results);
    s.push_str(&format!(
        "\nMean absolute apogee error over the flights: skyaero {ours:.1} %, RocketPy {theirs:.1} %.\n"
    ));
    s
}

/// The start of [`descent_markdown`]'s table.
pub const DESCENT_MARKDOWN_HEADER: &str = "| Case | Chute |";

/// The descent of every logged flight as a Markdown table: per chute phase, the simulated
/// deployment, the band its steady rate is measured over, the rates of the simulation and the
/// log over that band, the deck's Cd·S and the Cd·S the log's rate implies; then the landing
/// times (docs/validation.md, "The descent").
pub fn descent_markdown(results: &[CaseResult]) -> String {
    let mut s = String::from(DESCENT_MARKDOWN_HEADER);
    s.push_str(
        " Deployed, s / m AGL (sim) | Band, m AGL | Descent rate, m/s (sim / log) | \
         Cd·S, m² (deck / log implies) | Landing, s (sim / log) |\n\
         | --- | --- | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for r in results.iter().filter(|r| !r.case.log.is_empty()) {
        let d = &r.descent;
        let landing = match (d.log_landing_s, d.log_end) {
            (Some(t), _) => format!("{:.0} / {t:.0}", d.simulated_landing_s),
            (None, Some((t, h))) => format!(
                "{:.0} / — (log ends at {h:.0} m, {t:.0} s)",
                d.simulated_landing_s
            ),
            (None, None) => format!("{:.0} / —", d.simulated_landing_s),
        };
        if d.rates.is_empty() {
            s.push_str(&format!(
                "| {} | (none) | — | — | — | — | {landing} |\n",
                r.case.name
            ));
        }
        for x in &d.rates {
            let band = if x.simulated_rate_mps.is_finite() {
                format!("{:.0}–{:.0}", x.band_top_agl_m, x.band_bottom_agl_m)
            } else {
                "(too short)".to_owned()
            };
            let sim_rate = if x.simulated_rate_mps.is_finite() {
                format!("{:.1}", x.simulated_rate_mps)
            } else {
                "—".to_owned()
            };
            s.push_str(&format!(
                "| {} | {} | {:.1} / {:.0} | {band} | {sim_rate} / {} | {:.2} / {} | {landing} |\n",
                r.case.name,
                x.chute,
                x.deployed_s,
                x.deployed_agl_m,
                opt(x.log_rate_mps, 1),
                x.cd_area_m2,
                opt(x.log_implied_cd_area_m2, 2),
            ));
        }
    }
    s
}

/// The column headers of the report's Summary sheet.
const SUMMARY: [&str; 15] = [
    "Case",
    "Kind",
    "Measured apogee AGL, m",
    "Simulated apogee AGL, m",
    "Error, %",
    "RocketPy apogee AGL, m",
    "RocketPy error, %",
    "Reference apogee AGL, m",
    "Reference",
    "Simulated time to apogee, s",
    "Log time to apogee, s",
    "Apogee change, +10 °C day, %",
    "Max Mach",
    "Impact range, m",
    "Apogee change without the p·A_e thrust term, %",
];

/// Writes the report workbook: a Summary sheet, a History sheet of simulated and measured
/// altitudes, and a Charts sheet with one chart per logged flight. Never overwrites `inputs`.
pub fn write_report_workbook(
    output: &Path,
    inputs: &[&Path],
    results: &[CaseResult],
) -> Result<(), WriteError> {
    let mut wb = report_workbook(results).map_err(|source| WriteError::Workbook {
        path: output.to_path_buf(),
        source,
    })?;
    wb.set_properties(&crate::workbook::mark::result_properties(
        crate::workbook::mark::ResultKind::Validation,
    ));
    crate::workbook::atomic::save_workbook(&mut wb, output, inputs)
}

fn report_workbook(results: &[CaseResult]) -> Result<Workbook, XlsxError> {
    let mut wb = Workbook::new();
    let bold = Format::new().set_bold().set_text_wrap();
    let one = Format::new().set_num_format("0.0");
    let none = Format::new().set_num_format("0");
    let summary = wb.add_worksheet();
    summary.set_name("Summary")?;
    summary.set_landscape().set_print_fit_to_pages(1, 0);
    summary.set_row_height(0, 45)?;
    summary.set_column_width(0, 16)?;
    summary.set_column_width(8, 40)?;
    for (c, h) in (0u16..).zip(SUMMARY) {
        summary.write_string_with_format(0, c, h, &bold)?;
        if c != 0 && c != 8 {
            summary.set_column_width(c, 13)?;
        }
    }
    for (r, x) in (1u32..).zip(results) {
        let c = &x.case;
        summary.write_string(r, 0, &c.name)?;
        summary.write_string(
            r,
            1,
            if c.kind == CaseKind::Flight {
                "flight"
            } else {
                "published"
            },
        )?;
        let cells = [
            (2, c.measured_apogee_agl_m, &none),
            (3, Some(x.simulated_apogee_agl_m), &none),
            (4, x.error_pct, &one),
            (5, c.rocketpy_apogee_agl_m, &none),
            (6, c.rocketpy_error_pct(), &one),
            (7, c.reference_apogee_agl_m, &none),
            (9, Some(x.apogee_time_s), &one),
            (10, x.measured_apogee_time_s, &one),
            (11, Some(x.hot_day_change_pct), &one),
            (12, Some(x.max_mach), &Format::new().set_num_format("0.00")),
            (13, Some(x.impact_range_m), &none),
            (14, Some(x.no_pressure_term_change_pct), &one),
        ];
        for (col, v, f) in cells {
            if let Some(v) = v {
                summary.write_number_with_format(r, col, v, f)?;
            }
        }
        summary.write_string(r, 8, &c.reference)?;
    }
    let (ours, theirs) = mean_absolute_errors(results);
    let n = u32::try_from(results.len()).unwrap_or(0) + 2;
    summary.write_string_with_format(
        n,
        0,
        "Mean absolute error over the flights, %",
        &Format::new().set_bold(),
    )?;
    summary.write_number_with_format(n, 4, ours, &one)?;
    summary.write_number_with_format(n, 6, theirs, &one)?;

    // History: per logged case four columns (log time, log altitude, sim time, sim altitude).
    let logged: Vec<&CaseResult> = results.iter().filter(|r| !r.case.log.is_empty()).collect();
    let history = wb.add_worksheet();
    history.set_name("History")?;
    history.set_landscape().set_print_fit_to_pages(1, 0);
    let mut series = Vec::new();
    for (i, x) in logged.iter().enumerate() {
        let col = u16::try_from(i * 5).unwrap_or(0);
        history.write_string_with_format(0, col, &x.case.name, &bold)?;
        let heads = [
            "Log time, s",
            "Log altitude AGL, m",
            "Simulated time, s",
            "Simulated altitude AGL, m",
        ];
        for (k, h) in (0u16..).zip(heads) {
            history.write_string_with_format(1, col + k, h, &bold)?;
            history.set_column_width(col + k, 12)?;
        }
        for (r, p) in (2u32..).zip(&x.case.log) {
            history.write_number(r, col, p.time_s)?;
            history.write_number(r, col + 1, p.altitude_agl_m)?;
        }
        for (r, p) in (2u32..).zip(&x.history) {
            history.write_number(r, col + 2, p.time_s)?;
            history.write_number(r, col + 3, p.altitude_agl_m)?;
        }
        let last = |n: usize| u32::try_from(n + 1).unwrap_or(2);
        series.push((
            x.case.name.clone(),
            col,
            last(x.case.log.len()),
            last(x.history.len()),
        ));
    }
    let charts = wb.add_worksheet();
    charts.set_name("Charts")?;
    charts.set_landscape().set_print_fit_to_pages(1, 0);
    for (i, (name, col, log_last, sim_last)) in series.iter().enumerate() {
        let mut chart = Chart::new(ChartType::ScatterStraight);
        chart
            .title()
            .set_name(&format!("{name}: altitude above the pad"))
            .set_font(ChartFont::new().set_size(12));
        chart.legend().set_position(ChartLegendPosition::Bottom);
        chart.x_axis().set_name("Time after lift-off, s");
        chart.y_axis().set_name("Altitude AGL, m");
        chart
            .add_series()
            .set_name("measured (flight log)")
            .set_categories(("History", 2, *col, *log_last, *col))
            .set_values(("History", 2, *col + 1, *log_last, *col + 1));
        chart
            .add_series()
            .set_name("skyaero (standard day, no wind)")
            .set_categories(("History", 2, *col + 2, *sim_last, *col + 2))
            .set_values(("History", 2, *col + 3, *sim_last, *col + 3));
        chart.set_width(600).set_height(360);
        let row = u32::try_from(i / 2 * 19).unwrap_or(0);
        let c = if i % 2 == 0 { 0 } else { 10 };
        charts.insert_chart(row, c, &chart)?;
    }
    Ok(wb)
}
