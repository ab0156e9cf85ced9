//! The dispersion workbook: a `Dispersion` sheet with the study, the statistics, the
//! uncertainties and a scatter chart of the impacts with the 1σ/2σ/3σ ellipses, and a `Runs`
//! sheet with every run. The workbook never holds the runs: `Runs` is a constant-memory
//! worksheet (rust_xlsxwriter keeps one row in memory and the rest in a temporary file), its
//! rows written from the runs file as they are read, so the workbook costs the same memory for
//! any number of runs.

// The `Runs` sheet's columns before the draws are the runs file's.
use super::runs_file::RunsFileError;
use super::runs_file::FIXED as RUN_COLUMNS;
use super::{RunRecord, Statistics, StudyHeader};
use crate::deck::WindComponent;
use crate::workbook::atomic::{write_atomically_with, WriteError};
use rust_xlsxwriter::{
    Chart, ChartAxisCrossing, ChartAxisLabelPosition, ChartFormat, ChartLegendPosition, ChartLine,
    ChartMarker, ChartMarkerType, ChartSolidFill, ChartType, Format, Workbook, Worksheet,
    XlsxError,
};
use std::io::{Read, Seek, Write};
use std::path::Path;

/// Why a dispersion workbook could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SaveError {
    /// rust_xlsxwriter rejected the workbook or could not write it.
    #[error("could not assemble the workbook")]
    Xlsx(#[from] XlsxError),
    /// The saved package could not be read back or the output not be written.
    #[error("could not assemble the workbook package")]
    Zip(#[from] zip::result::ZipError),
    /// Writing a file failed.
    #[error("could not write the workbook")]
    Io(#[from] std::io::Error),
    /// The output could not be put in place (or would overwrite an input).
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The impact chart rust_xlsxwriter saved is not as `widen_impact_series` expects.
    #[error("the workbook package's {0} is not as expected")]
    Edit(String),
    /// The rows could not be read from the runs file.
    #[error(transparent)]
    Rows(#[from] RunsFileError),
    /// The runs file holds another number of runs than the statistics counted.
    #[error("the runs file holds {written} runs where the statistics counted {counted}")]
    RunCount {
        /// Runs read from the file.
        written: u32,
        /// Runs the statistics counted.
        counted: u32,
    },
}

/// Excel's last row: runs beyond it are only in the runs CSV.
const MAX_SHEET_RUNS: u32 = 1_048_575;

/// The impact chart's part (the workbook's only chart).
const CHART_PART: &str = "xl/charts/chart1.xml";

/// The `Runs` columns the impact chart plots: crossrange across, downrange up.
const CHART_X_COL: u16 = 5;
const CHART_Y_COL: u16 = 4;

/// The outcome columns (apogee to impact energy in J), shown to 0.001.
const OUTCOME_COLUMNS: std::ops::RangeInclusive<u16> = 2..=11;

/// Points per ellipse outline.
const OUTLINE_POINTS: usize = 72;

/// The chart's top-left column (F) and the rows it covers (at the default row height).
const CHART_COL: u16 = 5;
const CHART_ROWS: u32 = 34;
/// The chart's size, px: square, so that with equal axis spans a circle looks round.
const CHART_PX: u32 = 640;

/// The package's deflate level. The study's serial tail is mostly the Runs sheet's
/// compression: for 20,000 runs level 3 took 0.63 s against level 6's 1.0–1.2 s (the default)
/// for a workbook 4 % larger (5.8 MB against 5.5 MB); level 1 saved little more and was 50 %
/// larger.
const COMPRESSION_LEVEL: u8 = 3;

/// A dispersion workbook being written.
pub struct DispersionWorkbook {
    wb: Workbook,
    header: StudyHeader,
    study: Option<super::StudyStatistics>,
}

impl DispersionWorkbook {
    /// Start the workbook of a study (or shard, or merge).
    pub fn new(header: &StudyHeader) -> Result<DispersionWorkbook, XlsxError> {
        let mut wb = Workbook::new();
        wb.set_properties(&crate::workbook::mark::result_properties(
            crate::workbook::mark::ResultKind::Dispersion,
        ));
        wb.set_zip_compression_level(COMPRESSION_LEVEL);
        wb.add_worksheet().set_name("Dispersion")?;
        Ok(DispersionWorkbook {
            wb,
            header: header.clone(),
            study: None,
        })
    }

    /// Give the statistics of every scenario and booster: the sheet's hazard table shows them,
    /// and the Runs sheet holds every scenario's rows.
    pub fn set_study(&mut self, study: super::StudyStatistics) {
        self.study = Some(study);
    }

    /// Fill in the runs, the statistics and the chart, and save the workbook atomically to
    /// `output` (never over one of `inputs`) with the `Runs` rows read from `runs` (the runs
    /// file read back, in index order; `stats.runs.total` of them).
    pub fn save<I>(
        mut self,
        stats: &Statistics,
        runs: I,
        output: &Path,
        inputs: &[&Path],
    ) -> Result<(), SaveError>
    where
        I: IntoIterator<Item = Result<RunRecord, RunsFileError>>,
    {
        let total = self.study.as_ref().map_or(stats.runs.total, |s| s.rows());
        let rows = u32::try_from(total).unwrap_or(u32::MAX).min(MAX_SHEET_RUNS);
        let header = self.header.clone();
        let columns = super::runs_file::columns(&header);
        // ZIP64 only when the sheet may pass 4 GiB: LibreOffice refuses a workbook whose small
        // parts carry ZIP64 fields. A number cell is at most ~70 bytes of XML; an error message
        // a few hundred.
        let size_bound = u64::from(rows) * (70 * columns.len() as u64 + 1024);
        self.wb
            .use_zip_large_file(size_bound >= u64::from(u32::MAX));
        // The rows wait on disk beside the output, where there is room for them, rather than
        // in the system's temporary directory, which may be memory.
        let dir = output
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        self.wb.set_tempdir(dir)?;
        let runs_ws = self.wb.add_worksheet_with_constant_memory()?;
        runs_ws.set_name("Runs")?;
        write_runs_header(runs_ws, &columns)?;
        let written = write_runs(runs_ws, runs.into_iter().take(rows as usize))?;
        if written != rows {
            return Err(SaveError::RunCount {
                written,
                counted: rows,
            });
        }
        crate::workbook::print::whole_sheet(runs_ws, true, Some((0, 0)))?;
        let ws = self.wb.worksheet_from_index(0)?;
        let (summary_rows, outline_col) = write_summary(ws, &header, stats, total, rows)?;
        let summary_rows = match &self.study {
            Some(study) => {
                super::hazard_sheet::write_hazard(ws, summary_rows.max(CHART_ROWS) + 2, study)?
            }
            None => summary_rows,
        };
        let chart = impact_chart(stats, outline_col);
        ws.insert_chart(1, CHART_COL, &chart)?;
        // The statistics and the chart on one landscape page; the outline data to the right
        // of the chart stay on screen.
        ws.set_print_area(0, 0, summary_rows.max(CHART_ROWS), outline_col - 1)?;
        crate::workbook::print::whole_sheet(ws, true, None)?;
        ws.set_print_fit_to_pages(1, 1);
        // Saved once to an unnamed temporary file, then copied into the output with the chart
        // widened to every run (the copy takes the compressed parts as they are).
        let mut package = tempfile::tempfile_in(dir)?;
        self.wb.save_to_writer(&mut package)?;
        package.rewind()?;
        let last = rows.max(1);
        write_atomically_with(output, inputs, |temp| {
            copy_widening_chart(&mut package, temp, last)
        })
    }
}

/// The `Runs` header row, column widths and formats (a number cell takes its column's format).
fn write_runs_header(runs: &mut Worksheet, columns: &[String]) -> Result<(), XlsxError> {
    let bold = Format::new().set_bold();
    let number = Format::new().set_num_format("0.000");
    let draw = Format::new().set_num_format("0.0000");
    for (c, h) in columns.iter().enumerate() {
        let c = c as u16;
        runs.set_column_width(c, 18)?;
        if OUTCOME_COLUMNS.contains(&c) {
            runs.set_column_format(c, &number)?;
        } else if c >= RUN_COLUMNS.len() as u16 && (c as usize) < columns.len() - 1 {
            runs.set_column_format(c, &draw)?;
        }
        runs.write_string_with_format(0, c, h, &bold)?;
    }
    runs.set_freeze_panes(1, 0)?;
    Ok(())
}

/// One `Runs` row per run, from row 1 (under the header), in row order as a constant-memory
/// sheet needs them; returns how many. A non-finite number leaves its cell blank (the xlsx
/// format has no NaN).
fn write_runs(
    ws: &mut Worksheet,
    runs: impl Iterator<Item = Result<RunRecord, RunsFileError>>,
) -> Result<u32, SaveError> {
    let mut written = 0u32;
    let number = |ws: &mut Worksheet, row: u32, col: u16, v: f64| -> Result<(), XlsxError> {
        if v.is_finite() {
            ws.write_number(row, col, v)?;
        }
        Ok(())
    };
    for r in runs {
        let r = r?;
        let row = 1 + written;
        number(ws, row, 0, r.run as f64)?;
        match &r.outcome {
            Ok(o) => {
                ws.write_string(row, 1, "ok")?;
                for (c, v) in OUTCOME_COLUMNS.zip(super::runs_file::outcome_values(o)) {
                    number(ws, row, c, v)?;
                }
            }
            Err(_) => {
                ws.write_string(row, 1, "failed")?;
            }
        }
        ws.write_string(row, *OUTCOME_COLUMNS.end() + 1, r.scenario.name())?;
        let draws = RUN_COLUMNS.len() as u16;
        for (j, d) in r.deltas.iter().enumerate() {
            number(ws, row, draws + j as u16, *d)?;
        }
        let mut c = draws + r.deltas.len() as u16;
        for b in &r.boosters {
            if let Ok(b) = b {
                for (k, v) in super::runs_file::booster_values(b).into_iter().enumerate() {
                    number(ws, row, c + k as u16, v)?;
                }
            }
            c += super::runs_file::BOOSTER.len() as u16;
        }
        let error = r
            .outcome
            .as_ref()
            .err()
            .or(r.boosters.iter().find_map(|b| b.as_ref().err()));
        if let Some(e) = error {
            ws.write_string(row, c, e)?;
        }
        written += 1;
    }
    Ok(written)
}

/// Copy the saved `package` into `dest`, its chart widened to runs 1..=`last`
/// ([`widen_impact_series`]) and every other part copied compressed as it is.
fn copy_widening_chart(
    package: &mut (impl Read + Seek),
    dest: &Path,
    last: u32,
) -> Result<(), SaveError> {
    let mut zip = zip::ZipArchive::new(package)?;
    if zip.index_for_name(CHART_PART).is_none() {
        return Err(SaveError::Edit(CHART_PART.into()));
    }
    let file = std::fs::File::create(dest)?;
    let mut out = zip::ZipWriter::new(std::io::BufWriter::new(file));
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i)?;
        if entry.name()? != CHART_PART {
            out.raw_copy_file(entry)?;
            continue;
        }
        drop(entry);
        let mut old = String::new();
        zip.by_index(i)?.read_to_string(&mut old)?;
        let new =
            widen_impact_series(&old, last).ok_or_else(|| SaveError::Edit(CHART_PART.into()))?;
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        out.start_file(CHART_PART, options)?;
        out.write_all(new.as_bytes())?;
    }
    let mut file = out.finish()?;
    file.flush()?;
    file.get_ref().sync_all()?;
    Ok(())
}

/// The statistics and uncertainties at A1, the ellipse outlines in columns from `R`; returns
/// the last row written in the first columns and the first outline column.
fn write_summary(
    ws: &mut Worksheet,
    h: &StudyHeader,
    s: &Statistics,
    runs: u64,
    rows: u32,
) -> Result<(u32, u16), XlsxError> {
    let bold = Format::new().set_bold();
    let title = Format::new().set_bold().set_font_size(14);
    let num = Format::new().set_num_format("#,##0.000");
    ws.set_column_width(0, 34)?;
    ws.set_column_width(1, 18)?;
    ws.set_column_width(2, 14)?;
    ws.set_column_width(3, 14)?;
    ws.set_column_width(4, 16)?;
    ws.write_string_with_format(0, 0, format!("Impact dispersion: {}", h.title), &title)?;
    ws.write_string(2, 0, "flown per run")?;
    ws.write_string(2, 1, wind_runs(h.wind))?;
    let mut r = 3u32;
    let count = Format::new().set_num_format("#,##0");
    // A line whose label carries no unit is a count (seed, runs, a run number).
    let mut line = |ws: &mut Worksheet, label: &str, v: f64| -> Result<(), XlsxError> {
        ws.write_string(r, 0, label)?;
        let f = if label.ends_with("_ft") || label.ends_with("_ft2") {
            &num
        } else {
            &count
        };
        if v.is_finite() {
            ws.write_number_with_format(r, 1, v, f)?;
        } else {
            ws.write_string(r, 1, "#N/A")?;
        }
        r += 1;
        Ok(())
    };
    line(ws, "seed", h.seed as f64)?;
    line(ws, "runs of the study", h.runs as f64)?;
    line(ws, "runs in this workbook", runs as f64)?;
    line(ws, "runs that flew", s.runs.ok as f64)?;
    line(ws, "runs that failed", s.runs.failed as f64)?;
    line(ws, "mean impact downrange_ft", s.mean_impact.downrange_ft)?;
    line(ws, "mean impact crossrange_ft", s.mean_impact.crossrange_ft)?;
    line(
        ws,
        "var downrange_ft2",
        s.covariance_ft2.downrange_downrange,
    )?;
    line(
        ws,
        "cov downrange crossrange_ft2",
        s.covariance_ft2.downrange_crossrange,
    )?;
    line(
        ws,
        "var crossrange_ft2",
        s.covariance_ft2.crossrange_crossrange,
    )?;
    let f = s.farthest_impact;
    line(
        ws,
        "farthest impact run",
        f.map_or(f64::NAN, |f| f.run as f64),
    )?;
    line(
        ws,
        "farthest impact downrange_ft",
        f.map_or(f64::NAN, |f| f.downrange_ft),
    )?;
    line(
        ws,
        "farthest impact crossrange_ft",
        f.map_or(f64::NAN, |f| f.crossrange_ft),
    )?;
    line(
        ws,
        "farthest impact distance_ft",
        f.map_or(f64::NAN, |f| f.distance_ft),
    )?;
    line(ws, "apogee mean_ft", s.apogee_mean_ft)?;
    let p = s.apogee_percentiles;
    for (label, v) in [
        ("apogee min_ft", p.min_ft),
        ("apogee p1_ft", p.p1_ft),
        ("apogee p5_ft", p.p5_ft),
        ("apogee p10_ft", p.p10_ft),
        ("apogee p50_ft", p.p50_ft),
        ("apogee p90_ft", p.p90_ft),
        ("apogee p95_ft", p.p95_ft),
        ("apogee p99_ft", p.p99_ft),
        ("apogee max_ft", p.max_ft),
    ] {
        line(ws, label, v)?;
    }
    r += 1;
    for (c, head) in [
        "ellipse",
        "probability",
        "semi_major_ft",
        "semi_minor_ft",
        "orientation_deg",
    ]
    .iter()
    .enumerate()
    {
        ws.write_string_with_format(r, c as u16, *head, &bold)?;
    }
    for e in &s.ellipses {
        r += 1;
        ws.write_string(r, 0, format!("{}σ", e.sigma))?;
        for (c, v) in [
            e.probability,
            e.semi_major_ft,
            e.semi_minor_ft,
            e.orientation_deg,
        ]
        .into_iter()
        .enumerate()
        {
            if v.is_finite() {
                ws.write_number_with_format(r, 1 + c as u16, v, &num)?;
            }
        }
    }
    r += 2;
    for (c, head) in ["uncertainty", "distribution", "sigma"].iter().enumerate() {
        ws.write_string_with_format(r, c as u16, *head, &bold)?;
    }
    for u in &h.uncertainties.uncertainty {
        r += 1;
        ws.write_string(r, 0, u.column())?;
        ws.write_string(r, 1, format!("{:?}", u.distribution).to_lowercase())?;
        ws.write_number(r, 2, u.sigma)?;
    }
    if runs > u64::from(rows) {
        r += 2;
        ws.write_string(
            r,
            0,
            format!("Runs holds the first {rows} runs (Excel's row limit); the runs CSV has all."),
        )?;
    }
    if !s.failures.is_empty() {
        r += 2;
        ws.write_string_with_format(r, 0, "first failed runs", &bold)?;
        for fl in &s.failures {
            r += 1;
            ws.write_number(r, 0, fl.run as f64)?;
            ws.write_string(r, 1, &fl.error)?;
        }
    }
    let last_row = r;
    // Ellipse outlines and the mean, for the chart.
    let c0: u16 = 17;
    ws.write_string_with_format(0, c0, "mean downrange_ft", &bold)?;
    ws.write_string_with_format(0, c0 + 1, "mean crossrange_ft", &bold)?;
    if s.mean_impact.downrange_ft.is_finite() {
        ws.write_number(1, c0, s.mean_impact.downrange_ft)?;
        ws.write_number(1, c0 + 1, s.mean_impact.crossrange_ft)?;
    }
    for (k, e) in s.ellipses.iter().enumerate() {
        let c = c0 + 2 + 2 * k as u16;
        ws.write_string_with_format(0, c, format!("{}σ downrange_ft", e.sigma), &bold)?;
        ws.write_string_with_format(0, c + 1, format!("{}σ crossrange_ft", e.sigma), &bold)?;
        if e.semi_major_ft.is_finite() {
            for (i, (x, y)) in e
                .outline(s.mean_impact, OUTLINE_POINTS)
                .into_iter()
                .enumerate()
            {
                ws.write_number(1 + i as u32, c, x)?;
                ws.write_number(1 + i as u32, c + 1, y)?;
            }
        }
    }
    Ok((last_row, c0))
}

/// The runs each study run flies for wind selector `w`, as the sheet and the terminal say it.
pub fn wind_runs(w: WindComponent) -> &'static str {
    match w {
        WindComponent::Both => "in-plane, cross-plane and no-wind runs, combined",
        WindComponent::InPlane => "the in-plane wind run",
        WindComponent::CrossPlane => "cross-plane and no-wind runs, combined",
        WindComponent::None => "the no-wind run",
    }
}

/// The chart's axes: crossrange and downrange (min, max) and the tick, ft.
struct Axes {
    crossrange_ft: (f64, f64),
    downrange_ft: (f64, f64),
    tick_ft: f64,
}

/// Equal spans for both axes, in whole ticks, holding every impact and the 3σ ellipse, so the
/// ellipses keep their shape.
fn square_axes(s: &Statistics) -> Option<Axes> {
    let e = s.impact_extent?;
    let (mut x0, mut x1) = (e.min_crossrange_ft, e.max_crossrange_ft);
    let (mut y0, mut y1) = (e.min_downrange_ft, e.max_downrange_ft);
    if let Some(outer) = s.ellipses.last().filter(|o| o.semi_major_ft.is_finite()) {
        for (d, c) in outer.outline(s.mean_impact, OUTLINE_POINTS) {
            (x0, x1) = (x0.min(c), x1.max(c));
            (y0, y1) = (y0.min(d), y1.max(d));
        }
    }
    let span = (x1 - x0).max(y1 - y0).max(1.0);
    // A 1-2-5 tick giving 6 to 12 ticks across.
    let raw = span / 6.0;
    let decade = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * decade)
        .find(|&t| t >= raw)
        .unwrap_or(10.0 * decade);
    let ticks =
        ((x1 / step).ceil() - (x0 / step).floor()).max((y1 / step).ceil() - (y0 / step).floor());
    let axis = |lo: f64, hi: f64| {
        // Centre the data in `ticks` whole ticks.
        let n = (hi / step).ceil() - (lo / step).floor();
        let start = ((lo / step).floor() - ((ticks - n) / 2.0).floor()) * step;
        (start, start + ticks * step)
    };
    Some(Axes {
        crossrange_ft: axis(x0, x1),
        downrange_ft: axis(y0, y1),
        tick_ft: step,
    })
}

/// An impact series' reference over runs 1..=`last`, `Runs!$F$2:$F$20001`.
fn runs_ref(col: u16, last: u32) -> String {
    let c = crate::layout::column_name(col);
    format!("Runs!${c}$2:${c}${}", last + 1)
}

/// The saved chart's XML with the impact series widened from the first run to runs 1..=`last`
/// (sheet rows 2..=last+1). rust_xlsxwriter builds a cache entry for every row of a series'
/// range (for a constant-memory sheet, an empty point per row: memory growing with the runs),
/// so the chart is saved over one row and widened here; the series' cache is dropped, which the
/// schema allows, and Excel and LibreOffice read the points from the sheet. `None` unless both
/// series are found exactly once.
fn widen_impact_series(xml: &str, last: u32) -> Option<String> {
    let mut out = xml.to_string();
    for col in [CHART_X_COL, CHART_Y_COL] {
        // rust_xlsxwriter writes a one-cell range as the cell.
        let c = crate::layout::column_name(col);
        let one = format!("<c:f>Runs!${c}$2</c:f>");
        if out.matches(&one).count() != 1 {
            return None;
        }
        let at = out.find(&one)?;
        let mut end = at + one.len();
        if out[end..].starts_with("<c:numCache>") {
            end += out[end..].find("</c:numCache>")? + "</c:numCache>".len();
        }
        out.replace_range(at..end, &format!("<c:f>{}</c:f>", runs_ref(col, last)));
    }
    Some(out)
}

/// Impacts as markers (crossrange across, downrange up, as seen from above looking down the
/// azimuth), the ellipses as lines and the mean impact. The impact series cover the first run;
/// [`widen_impact_series`] gives them every run when the package is copied into the output.
fn impact_chart(s: &Statistics, c0: u16) -> Chart {
    let mut chart = Chart::new(ChartType::Scatter);
    chart
        .title()
        .set_name("Impact points and 1σ/2σ/3σ ellipses");
    chart
        .x_axis()
        .set_name("crossrange, ft (right of the azimuth)");
    chart.y_axis().set_name("downrange, ft");
    // Labels at the plot's edges, not along the zero lines through the cloud.
    for y in [false, true] {
        let axis = if y { chart.y_axis() } else { chart.x_axis() };
        axis.set_label_position(ChartAxisLabelPosition::Low)
            .set_crossing(ChartAxisCrossing::Min)
            .set_num_format("#,##0");
    }
    if let Some(a) = square_axes(s) {
        let (x0, x1) = a.crossrange_ft;
        let (y0, y1) = a.downrange_ft;
        chart
            .x_axis()
            .set_min(x0)
            .set_max(x1)
            .set_major_unit(a.tick_ft);
        chart
            .y_axis()
            .set_min(y0)
            .set_max(y1)
            .set_major_unit(a.tick_ft);
    }
    chart.legend().set_position(ChartLegendPosition::Bottom);
    chart.set_width(CHART_PX).set_height(CHART_PX);
    chart
        .add_series()
        .set_name("impacts")
        .set_categories(("Runs", 1, CHART_X_COL, 1, CHART_X_COL))
        .set_values(("Runs", 1, CHART_Y_COL, 1, CHART_Y_COL))
        .set_marker(
            ChartMarker::new()
                .set_type(ChartMarkerType::Circle)
                .set_size(3)
                .set_format(
                    ChartFormat::new()
                        .set_solid_fill(ChartSolidFill::new().set_color("#4472C4"))
                        .set_border(ChartLine::new().set_hidden(true)),
                ),
        )
        .set_format(ChartFormat::new().set_line(ChartLine::new().set_hidden(true)));
    let colours = ["#C00000", "#ED7D31", "#7F6000"];
    for (k, e) in s.ellipses.iter().enumerate() {
        let c = c0 + 2 + 2 * k as u16;
        let name = format!("{}σ ellipse", e.sigma);
        chart
            .add_series()
            .set_name(&name)
            .set_categories(("Dispersion", 1, c + 1, OUTLINE_POINTS as u32 + 1, c + 1))
            .set_values(("Dispersion", 1, c, OUTLINE_POINTS as u32 + 1, c))
            .set_marker(ChartMarker::new().set_none())
            .set_format(
                ChartFormat::new().set_line(ChartLine::new().set_color(colours[k]).set_width(1.5)),
            );
    }
    chart
        .add_series()
        .set_name("mean impact")
        .set_categories(("Dispersion", 1, c0 + 1, 1, c0 + 1))
        .set_values(("Dispersion", 1, c0, 1, c0))
        .set_marker(
            ChartMarker::new()
                .set_type(ChartMarkerType::Diamond)
                .set_size(10)
                .set_format(
                    ChartFormat::new()
                        .set_solid_fill(ChartSolidFill::new().set_color("#000000"))
                        .set_border(ChartLine::new().set_color("#FFFFFF")),
                ),
        )
        .set_format(ChartFormat::new().set_line(ChartLine::new().set_hidden(true)));
    chart
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(col: &str) -> String {
        format!(
            "<c:numRef><c:f>Runs!${col}$2</c:f><c:numCache><c:formatCode>General\
             </c:formatCode><c:ptCount val=\"1\"/></c:numCache></c:numRef>"
        )
    }

    #[test]
    fn the_impact_series_are_widened_to_every_run() {
        let xml = format!(
            "<c:xVal>{}</c:xVal><c:yVal>{}</c:yVal>",
            series("F"),
            series("E")
        );
        let wide = widen_impact_series(&xml, 100_000).unwrap();
        assert_eq!(
            wide,
            "<c:xVal><c:numRef><c:f>Runs!$F$2:$F$100001</c:f></c:numRef></c:xVal>\
             <c:yVal><c:numRef><c:f>Runs!$E$2:$E$100001</c:f></c:numRef></c:yVal>"
        );
    }

    #[test]
    fn a_chart_not_as_expected_is_refused() {
        // A series missing, or found twice, is an error rather than a chart of one run.
        assert_eq!(widen_impact_series(&series("F"), 10), None);
        let twice = format!("{}{}{}", series("F"), series("F"), series("E"));
        assert_eq!(widen_impact_series(&twice, 10), None);
    }
}
