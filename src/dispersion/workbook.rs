//! The dispersion workbook: a `Dispersion` sheet with the study, the statistics, the
//! uncertainties and a scatter chart of the impacts with the 1σ/2σ/3σ ellipses, and a `Runs`
//! sheet with every run. The workbook never holds the runs: `Runs` is a constant-memory
//! worksheet (rust_xlsxwriter keeps one row in memory and the rest in a temporary file), its
//! rows written from the runs file as they are read, so the workbook costs the same memory for
//! any number of runs.

// The `Runs` sheet's columns before the draws are the runs file's.
use super::runs_file::RunsFileError;
use super::runs_file::FIXED as RUN_COLUMNS;
use super::{RunRecord, Scenario, Statistics, StudyHeader};
use crate::deck::WindComponent;
use crate::workbook::atomic::{write_atomically_with, WriteError};
use rust_xlsxwriter::{
    Chart, ChartAxisCrossing, ChartAxisLabelPosition, ChartEmptyCells, ChartFormat, ChartLayout,
    ChartLegendPosition, ChartLine, ChartLineDashType, ChartMarker, ChartMarkerType,
    ChartSolidFill, ChartType, Format, Workbook, Worksheet, XlsxError,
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
const CHART_ROWS: u32 = 39;
/// The chart's size, px: taller than wide, for the title above and the legend below a square
/// plot area, so that with equal axis spans a circle looks round.
const CHART_WIDTH_PX: u32 = 640;
const CHART_HEIGHT_PX: u32 = 760;
/// The square plot area (inside the axes): its side and its top-left corner, px.
const PLOT_SIDE_PX: u32 = 490;
const PLOT_LEFT_PX: u32 = 100;
const PLOT_TOP_PX: u32 = 92;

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
    outlines: Vec<Outline>,
}

/// A closed line drawn on the impact chart besides the ellipses (a range boundary, a keep-out
/// circle): its name and its (downrange, crossrange) points, ft, in the nominal launcher frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// The legend's name.
    pub name: String,
    /// (downrange, crossrange), ft.
    pub points: Vec<(f64, f64)>,
}

/// The Dispersion sheet's first column of the chart's data (R): each scenario's block of
/// [`SCENARIO_COLUMNS`] (its mean, its three ellipses, its keep-out circle), then the launcher
/// point, then the outlines.
const CHART_DATA_COL: u16 = 17;
/// A scenario's chart columns: (downrange, crossrange) of its mean, its ellipses and its
/// keep-out circle.
const SCENARIO_COLUMNS: u16 = 6;
/// The ellipses' and the keep-out circle's columns in a scenario's block.
const ELLIPSES_OFFSET: u16 = 2;
const KEEP_OUT_OFFSET: u16 = 4;
/// The sheet rows (0-based) of ellipse `j` (0 for 1σ) in its columns: a blank row between
/// two, where a line through the three breaks.
fn ellipse_rows(j: usize) -> (u32, u32) {
    let first = 1 + j as u32 * (OUTLINE_POINTS as u32 + 2);
    (first, first + OUTLINE_POINTS as u32)
}

/// The chart's colours of scenario k: its impacts' and its lines' (ellipses, mean, keep-out).
/// A study of one scenario keeps the blue impacts and the red-to-brown ellipses.
const SCENARIO_COLOURS: [(&str, &str); 4] = [
    ("#4472C4", "#1F3A80"),
    ("#F4A460", "#B04A00"),
    ("#70C070", "#1E6E1E"),
    ("#B090D8", "#5A2A8A"),
];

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
            outlines: Vec::new(),
        })
    }

    /// Give the statistics of every scenario and booster: the sheet's hazard table shows them,
    /// and the Runs sheet holds every scenario's rows.
    pub fn set_study(&mut self, study: super::StudyStatistics) {
        self.study = Some(study);
    }

    /// Draw an outline (a range boundary, a keep-out circle) on the impact chart.
    pub fn add_outline(&mut self, outline: Outline) {
        self.outlines.push(outline);
    }

    /// Fill in the runs, the statistics and the chart, and save the workbook atomically to
    /// `output` (never over one of `inputs`). The `Runs` rows are read from `runs()` (the runs
    /// file read back, in index order), once per scenario: the sheet holds each scenario's rows
    /// together, in the study's order, so that the chart plots each as its own series.
    pub fn save<I, F>(
        mut self,
        stats: &Statistics,
        mut runs: F,
        output: &Path,
        inputs: &[&Path],
    ) -> Result<(), SaveError>
    where
        I: IntoIterator<Item = Result<RunRecord, RunsFileError>>,
        F: FnMut() -> Result<I, RunsFileError>,
    {
        let header = self.header.clone();
        let layers: Vec<(Scenario, Statistics)> = match &self.study {
            Some(study) => study
                .scenarios
                .iter()
                .map(|sc| (sc.scenario, sc.statistics.clone()))
                .collect(),
            None => vec![(header.scenarios()[0], stats.clone())],
        };
        let total = self.study.as_ref().map_or(stats.runs.total, |s| s.rows());
        // Every scenario has a row for every run: as many rows each, as many as fit.
        let per_scenario = u32::try_from(layers[0].1.runs.total)
            .unwrap_or(u32::MAX)
            .min(MAX_SHEET_RUNS / layers.len() as u32);
        let rows = per_scenario * layers.len() as u32;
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
        let mut written = 0;
        for (scenario, _) in &layers {
            let records = super::records_of(runs()?, *scenario).take(per_scenario as usize);
            written += write_runs(runs_ws, 1 + written, records, header.boundary)?;
        }
        if written != rows {
            return Err(SaveError::RunCount {
                written,
                counted: rows,
            });
        }
        crate::workbook::print::whole_sheet(runs_ws, true, Some((0, 0)))?;
        let ws = self.wb.worksheet_from_index(0)?;
        let (summary_rows, data_col) = write_summary(ws, &header, stats, total, rows)?;
        let summary_rows = match &self.study {
            Some(study) => {
                super::hazard_sheet::write_hazard(ws, summary_rows.max(CHART_ROWS) + 2, study)?
            }
            None => summary_rows,
        };
        let chart_data = ChartData {
            col: data_col,
            layers: &layers,
            outlines: &self.outlines,
            rows_per_scenario: per_scenario,
        };
        chart_data.write(ws)?;
        ws.insert_chart(1, CHART_COL, &chart_data.chart())?;
        // The statistics and the chart on one landscape page; the outline data to the right
        // of the chart stay on screen.
        ws.set_print_area(0, 0, summary_rows.max(CHART_ROWS), data_col - 1)?;
        crate::workbook::print::whole_sheet(ws, true, None)?;
        ws.set_print_fit_to_pages(1, 1);
        // Saved once to an unnamed temporary file, then copied into the output with the chart
        // widened to every run (the copy takes the compressed parts as they are).
        let mut package = tempfile::tempfile_in(dir)?;
        self.wb.save_to_writer(&mut package)?;
        package.rewind()?;
        let spans = chart_data.impact_rows();
        let names = chart_data.impact_names();
        write_atomically_with(output, inputs, |temp| {
            copy_widening_chart(&mut package, temp, &spans, &names)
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

/// One `Runs` row per run, from `first_row`, in row order as a constant-memory sheet needs
/// them; returns how many. A non-finite number leaves its cell blank (the xlsx
/// format has no NaN).
fn write_runs(
    ws: &mut Worksheet,
    first_row: u32,
    runs: impl Iterator<Item = Result<RunRecord, RunsFileError>>,
    flagged: bool,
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
        let row = first_row + written;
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
        if flagged {
            if let Some(out) = r.outside_boundary {
                ws.write_boolean(row, c, out)?;
            }
            c += 1;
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

/// Copy the saved `package` into `dest`, its chart's impact series widened to their `spans`
/// of sheet rows ([`widen_impact_series`]) and drawn first (`names`, [`impacts_drawn_first`]),
/// and every other part copied compressed as it is.
fn copy_widening_chart(
    package: &mut (impl Read + Seek),
    dest: &Path,
    spans: &[(u32, u32)],
    names: &[String],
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
        let new = widen_impact_series(&old, spans)
            .and_then(|x| impacts_drawn_first(&x, names))
            .ok_or_else(|| SaveError::Edit(CHART_PART.into()))?;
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

/// The statistics and uncertainties at A1; returns the last row written and the first column
/// of the chart's data.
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
    Ok((r, CHART_DATA_COL))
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

/// The impact chart and the Dispersion sheet's columns it draws from: each scenario's mean,
/// ellipses and keep-out circle, the launcher, and the outlines (a range boundary).
struct ChartData<'a> {
    /// The first column (the first scenario's mean downrange).
    col: u16,
    /// Every scenario's statistics, in the study's order (and the Runs sheet's).
    layers: &'a [(Scenario, Statistics)],
    outlines: &'a [Outline],
    /// The Runs rows of each scenario (the same for every scenario).
    rows_per_scenario: u32,
}

impl ChartData<'_> {
    fn several(&self) -> bool {
        self.layers.len() > 1
    }

    /// A series' name: a scenario's own prefixed by its name when the study has several.
    fn name(&self, scenario: Scenario, what: &str) -> String {
        if self.several() {
            format!("{scenario} {what}")
        } else {
            what.to_string()
        }
    }

    fn block(&self, k: usize) -> u16 {
        self.col + SCENARIO_COLUMNS * k as u16
    }

    fn launcher_col(&self) -> u16 {
        self.block(self.layers.len())
    }

    fn outline_col(&self, k: usize) -> u16 {
        self.launcher_col() + 2 + 2 * k as u16
    }

    /// The sheet rows (1-based, inclusive) of each scenario's impacts on the Runs sheet; a
    /// scenario without rows keeps a row of its own, so that every series is found.
    fn impact_rows(&self) -> Vec<(u32, u32)> {
        let n = self.rows_per_scenario.max(1);
        (0..self.layers.len() as u32)
            .map(|k| (2 + k * n, 1 + (k + 1) * n))
            .collect()
    }

    fn impact_names(&self) -> Vec<String> {
        self.layers
            .iter()
            .map(|(s, _)| self.name(*s, "impacts"))
            .collect()
    }

    /// Each scenario's keep-out radius, when it has one to draw.
    fn keep_out_ft(s: &Statistics) -> Option<f64> {
        let r = s.hazard.containment.radius_ft;
        (s.runs.ok > 0 && r.is_finite() && r > 0.0).then_some(r)
    }

    /// The chart's points in their columns.
    fn write(&self, ws: &mut Worksheet) -> Result<(), XlsxError> {
        let bold = Format::new().set_bold();
        let pair = |ws: &mut Worksheet,
                    c: u16,
                    name: &str,
                    points: &mut dyn Iterator<Item = (f64, f64)>|
         -> Result<(), XlsxError> {
            ws.write_string_with_format(0, c, format!("{name} downrange_ft"), &bold)?;
            ws.write_string_with_format(0, c + 1, format!("{name} crossrange_ft"), &bold)?;
            for (i, (d, x)) in points.enumerate() {
                if d.is_finite() && x.is_finite() {
                    ws.write_number(1 + i as u32, c, d)?;
                    ws.write_number(1 + i as u32, c + 1, x)?;
                }
            }
            Ok(())
        };
        for (k, (scenario, s)) in self.layers.iter().enumerate() {
            let c = self.block(k);
            let mean = s.mean_impact;
            pair(
                ws,
                c,
                &self.name(*scenario, "mean"),
                &mut std::iter::once((mean.downrange_ft, mean.crossrange_ft)),
            )?;
            let name = self.name(*scenario, "1σ/2σ/3σ");
            let ce = c + ELLIPSES_OFFSET;
            pair(ws, ce, &name, &mut std::iter::empty())?;
            for (j, e) in s.ellipses.iter().enumerate() {
                if !e.semi_major_ft.is_finite() {
                    continue;
                }
                let (first, _) = ellipse_rows(j);
                for (i, (d, x)) in e.outline(mean, OUTLINE_POINTS).into_iter().enumerate() {
                    if d.is_finite() && x.is_finite() {
                        ws.write_number(first + i as u32, ce, d)?;
                        ws.write_number(first + i as u32, ce + 1, x)?;
                    }
                }
            }
            let circle = Self::keep_out_ft(s).map(circle).unwrap_or_default();
            let name = self.name(*scenario, "keep-out");
            pair(ws, c + KEEP_OUT_OFFSET, &name, &mut circle.into_iter())?;
        }
        pair(
            ws,
            self.launcher_col(),
            "launcher",
            &mut std::iter::once((0.0, 0.0)),
        )?;
        for (k, o) in self.outlines.iter().enumerate() {
            pair(
                ws,
                self.outline_col(k),
                &o.name,
                &mut o.points.iter().copied(),
            )?;
        }
        Ok(())
    }

    /// Every point the chart shows: the impacts' boxes, the outer ellipses, the keep-out
    /// circles, the outlines and the launcher.
    fn extent(&self) -> Vec<(f64, f64)> {
        let mut pts = vec![(0.0, 0.0)];
        for (_, s) in self.layers {
            if let Some(e) = s.impact_extent {
                pts.push((e.min_downrange_ft, e.min_crossrange_ft));
                pts.push((e.max_downrange_ft, e.max_crossrange_ft));
            }
            if let Some(outer) = s.ellipses.last().filter(|o| o.semi_major_ft.is_finite()) {
                pts.extend(outer.outline(s.mean_impact, OUTLINE_POINTS));
            }
            if let Some(r) = Self::keep_out_ft(s) {
                pts.extend([(r, r), (-r, -r)]);
            }
        }
        pts.extend(self.outlines.iter().flat_map(|o| o.points.iter().copied()));
        pts
    }

    /// Each scenario's impacts as markers (crossrange across, downrange up, as seen from above
    /// looking down the azimuth), then the outlines, each scenario's ellipses, keep-out circle
    /// and mean, and the launcher, so that those lie above every impact. Each impact series
    /// covers the scenario's first row; [`widen_impact_series`] gives it every row when the
    /// package is copied into the output.
    fn chart(&self) -> Chart {
        let mut chart = Chart::new(ChartType::Scatter);
        chart.title().set_name(if self.several() {
            "Impact points and 1σ/2σ/3σ ellipses by scenario"
        } else {
            "Impact points and 1σ/2σ/3σ ellipses"
        });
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
        if let Some(a) = square_axes(&self.extent()) {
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
        chart
            .set_width(CHART_WIDTH_PX)
            .set_height(CHART_HEIGHT_PX)
            .show_empty_cells_as(ChartEmptyCells::Gaps);
        let (w, h) = (f64::from(CHART_WIDTH_PX), f64::from(CHART_HEIGHT_PX));
        chart.plot_area().set_layout(
            &ChartLayout::new()
                .set_offset(f64::from(PLOT_LEFT_PX) / w, f64::from(PLOT_TOP_PX) / h)
                .set_dimensions(f64::from(PLOT_SIDE_PX) / w, f64::from(PLOT_SIDE_PX) / h),
        );
        let colours = |k: usize| SCENARIO_COLOURS[k % SCENARIO_COLOURS.len()];
        let hidden_line = || {
            let mut f = ChartFormat::new();
            f.set_line(ChartLine::new().set_hidden(true));
            f
        };
        let line = |colour: &str, width: f64| {
            let mut f = ChartFormat::new();
            f.set_line(ChartLine::new().set_color(colour).set_width(width));
            f
        };
        let rows = self.impact_rows();
        for (k, (scenario, _)) in self.layers.iter().enumerate() {
            let first = rows[k].0 - 1;
            chart
                .add_series()
                .set_name(&self.name(*scenario, "impacts"))
                .set_categories(("Runs", first, CHART_X_COL, first, CHART_X_COL))
                .set_values(("Runs", first, CHART_Y_COL, first, CHART_Y_COL))
                .set_marker(
                    ChartMarker::new()
                        .set_type(ChartMarkerType::Circle)
                        .set_size(3)
                        .set_format(
                            ChartFormat::new()
                                .set_solid_fill(ChartSolidFill::new().set_color(colours(k).0))
                                .set_border(ChartLine::new().set_hidden(true)),
                        ),
                )
                .set_format(&mut hidden_line());
        }
        for (k, o) in self.outlines.iter().enumerate() {
            let c = self.outline_col(k);
            let last = o.points.len().max(1) as u32;
            chart
                .add_series()
                .set_name(&o.name)
                .set_categories(("Dispersion", 1, c + 1, last, c + 1))
                .set_values(("Dispersion", 1, c, last, c))
                .set_marker(ChartMarker::new().set_none())
                .set_format(&mut line("#00A040", 2.0));
        }
        // One scenario: its ellipses in three colours, each in the legend. Several: each
        // scenario's three as one line in its own colour (broken at the blank rows between
        // them), one legend entry each.
        let single = ["#C00000", "#ED7D31", "#7F6000"];
        for (k, (scenario, s)) in self.layers.iter().enumerate() {
            let c0 = self.block(k);
            let colour = colours(k).1;
            let c = c0 + ELLIPSES_OFFSET;
            let mut add = |name: String, (first, last): (u32, u32), mut format: ChartFormat| {
                chart
                    .add_series()
                    .set_name(&name)
                    .set_categories(("Dispersion", first, c + 1, last, c + 1))
                    .set_values(("Dispersion", first, c, last, c))
                    .set_marker(ChartMarker::new().set_none())
                    .set_format(&mut format);
            };
            if self.several() {
                let n = s.ellipses.len().max(1);
                let last = ellipse_rows(n - 1).1;
                add(
                    format!("{scenario} 1σ/2σ/3σ ellipses"),
                    (1, last),
                    line(colour, 1.75),
                );
            } else {
                for (j, e) in s.ellipses.iter().enumerate() {
                    add(
                        format!("{}σ ellipse", e.sigma),
                        ellipse_rows(j),
                        line(single[j % single.len()], 1.5),
                    );
                }
            }
            if let Some(r) = Self::keep_out_ft(s) {
                let c = c0 + KEEP_OUT_OFFSET;
                let share = crate::dispersion::percent(s.hazard.containment.share);
                let colour = if self.several() { colour } else { "#C00000" };
                chart
                    .add_series()
                    .set_name(&self.name(*scenario, &format!("keep-out {r:.0} ft ({share} %)")))
                    .set_categories(("Dispersion", 1, c + 1, OUTLINE_POINTS as u32 + 1, c + 1))
                    .set_values(("Dispersion", 1, c, OUTLINE_POINTS as u32 + 1, c))
                    .set_marker(ChartMarker::new().set_none())
                    .set_format(
                        ChartFormat::new().set_line(
                            ChartLine::new()
                                .set_color(colour)
                                .set_width(1.5)
                                .set_dash_type(ChartLineDashType::Dash),
                        ),
                    );
            }
            let c = c0;
            let fill = if self.several() { colour } else { "#000000" };
            chart
                .add_series()
                .set_name(&self.name(*scenario, "mean impact"))
                .set_categories(("Dispersion", 1, c + 1, 1, c + 1))
                .set_values(("Dispersion", 1, c, 1, c))
                .set_marker(
                    ChartMarker::new()
                        .set_type(ChartMarkerType::Diamond)
                        .set_size(10)
                        .set_format(
                            ChartFormat::new()
                                .set_solid_fill(ChartSolidFill::new().set_color(fill))
                                .set_border(ChartLine::new().set_color("#FFFFFF")),
                        ),
                )
                .set_format(&mut hidden_line());
        }
        let l = self.launcher_col();
        chart
            .add_series()
            .set_name("launcher")
            .set_categories(("Dispersion", 1, l + 1, 1, l + 1))
            .set_values(("Dispersion", 1, l, 1, l))
            .set_marker(
                ChartMarker::new()
                    .set_type(ChartMarkerType::Triangle)
                    .set_size(11)
                    .set_format(
                        ChartFormat::new()
                            .set_solid_fill(ChartSolidFill::new().set_color("#000000"))
                            .set_border(ChartLine::new().set_color("#FFFFFF")),
                    ),
            )
            .set_format(&mut hidden_line());
        chart
    }
}

/// A keep-out circle of radius `r` about the launcher, (downrange, crossrange) ft.
fn circle(r: f64) -> Vec<(f64, f64)> {
    (0..=OUTLINE_POINTS)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / OUTLINE_POINTS as f64;
            (r * t.cos(), r * t.sin())
        })
        .collect()
}

/// The chart's axes: crossrange and downrange (min, max) and the tick, ft.
struct Axes {
    crossrange_ft: (f64, f64),
    downrange_ft: (f64, f64),
    tick_ft: f64,
}

/// Equal spans for both axes, in whole ticks, holding every point of `points` (downrange,
/// crossrange), so the ellipses and circles keep their shape.
fn square_axes(points: &[(f64, f64)]) -> Option<Axes> {
    let finite = || {
        points
            .iter()
            .filter(|(d, c)| d.is_finite() && c.is_finite())
    };
    finite().next()?;
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(d, c) in finite() {
        (x0, x1) = (x0.min(c), x1.max(c));
        (y0, y1) = (y0.min(d), y1.max(d));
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

/// An impact series' reference over sheet rows `first..=last`, `Runs!$F$2:$F$20001`.
fn runs_ref(col: u16, (first, last): (u32, u32)) -> String {
    let c = crate::layout::column_name(col);
    format!("Runs!${c}${first}:${c}${last}")
}

/// The saved chart's XML with each impact series widened from its first row to its span of
/// sheet rows (`spans`, one per series, 1-based and inclusive). rust_xlsxwriter builds a cache
/// entry for every row of a series' range (for a constant-memory sheet, an empty point per
/// row: memory growing with the runs), so the chart is saved over one row each and widened
/// here; the series' cache is dropped, which the schema allows, and Excel and LibreOffice read
/// the points from the sheet. `None` unless every series is found exactly once.
fn widen_impact_series(xml: &str, spans: &[(u32, u32)]) -> Option<String> {
    let mut out = xml.to_string();
    for &span in spans {
        for col in [CHART_X_COL, CHART_Y_COL] {
            // rust_xlsxwriter writes a one-cell range as the cell.
            let c = crate::layout::column_name(col);
            let one = format!("<c:f>Runs!${c}${}</c:f>", span.0);
            if out.matches(&one).count() != 1 {
                return None;
            }
            let at = out.find(&one)?;
            let mut end = at + one.len();
            if out[end..].starts_with("<c:numCache>") {
                end += out[end..].find("</c:numCache>")? + "</c:numCache>".len();
            }
            out.replace_range(at..end, &format!("<c:f>{}</c:f>", runs_ref(col, span)));
        }
    }
    Some(out)
}

/// The chart's XML with the impact series named `names` (their `c:order` kept, so first in the
/// legend and, in Excel, painted first) moved after every other series, in their order:
/// LibreOffice paints the series in the reverse of their order in the file, so only there last
/// they lie under the ellipses, the means and the launcher in both. `None` unless each series
/// is found exactly once.
fn impacts_drawn_first(xml: &str, names: &[String]) -> Option<String> {
    let mut out = xml.to_string();
    let mut moved = String::new();
    for n in names {
        let name = format!("<c:tx><c:v>{n}</c:v></c:tx>");
        if out.matches(&name).count() != 1 {
            return None;
        }
        let at = out.find(&name)?;
        let start = out[..at].rfind("<c:ser>")?;
        let end = start + out[start..].find("</c:ser>")? + "</c:ser>".len();
        moved.push_str(&out[start..end]);
        out.replace_range(start..end, "");
    }
    let last = out.rfind("</c:ser>")? + "</c:ser>".len();
    out.insert_str(last, &moved);
    Some(out)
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
        let wide = widen_impact_series(&xml, &[(2, 100_001)]).unwrap();
        assert_eq!(
            wide,
            "<c:xVal><c:numRef><c:f>Runs!$F$2:$F$100001</c:f></c:numRef></c:xVal>\
             <c:yVal><c:numRef><c:f>Runs!$E$2:$E$100001</c:f></c:numRef></c:yVal>"
        );
    }

    #[test]
    fn the_impacts_move_after_every_other_series_keeping_their_order() {
        let ser = |order: u32, name: &str| {
            format!("<c:ser><c:idx val=\"{order}\"/><c:order val=\"{order}\"/><c:tx><c:v>{name}</c:v></c:tx></c:ser>")
        };
        let xml = format!(
            "<c:scatterChart>{}{}{}<c:axId/></c:scatterChart>",
            ser(0, "impacts"),
            ser(1, "1σ ellipse"),
            ser(2, "mean impact")
        );
        let moved = impacts_drawn_first(&xml, &["impacts".into()]).unwrap();
        assert_eq!(
            moved,
            format!(
                "<c:scatterChart>{}{}{}<c:axId/></c:scatterChart>",
                ser(1, "1σ ellipse"),
                ser(2, "mean impact"),
                ser(0, "impacts")
            )
        );
        assert_eq!(
            impacts_drawn_first(&ser(1, "mean impact"), &["impacts".into()]),
            None
        );
    }

    #[test]
    fn each_scenario_series_is_widened_to_its_own_rows_and_drawn_first() {
        let one = |row: u32| {
            format!(
                "<c:xVal><c:numRef><c:f>Runs!$F${row}</c:f></c:numRef></c:xVal>\
                 <c:yVal><c:numRef><c:f>Runs!$E${row}</c:f></c:numRef></c:yVal>"
            )
        };
        let xml = format!("{}{}", one(2), one(12));
        let wide = widen_impact_series(&xml, &[(2, 11), (12, 21)]).unwrap();
        assert!(wide.contains("Runs!$F$2:$F$11") && wide.contains("Runs!$E$2:$E$11"));
        assert!(wide.contains("Runs!$F$12:$F$21") && wide.contains("Runs!$E$12:$E$21"));
        let ser = |name: &str| format!("<c:ser><c:tx><c:v>{name}</c:v></c:tx></c:ser>");
        let xml = format!(
            "{}{}{}{}",
            ser("nominal impacts"),
            ser("ballistic impacts"),
            ser("nominal 1σ/2σ/3σ ellipses"),
            ser("launcher")
        );
        let names = ["nominal impacts".into(), "ballistic impacts".into()];
        assert_eq!(
            impacts_drawn_first(&xml, &names).unwrap(),
            format!(
                "{}{}{}{}",
                ser("nominal 1σ/2σ/3σ ellipses"),
                ser("launcher"),
                ser("nominal impacts"),
                ser("ballistic impacts")
            )
        );
    }

    #[test]
    fn a_chart_not_as_expected_is_refused() {
        // A series missing, or found twice, is an error rather than a chart of one run.
        assert_eq!(widen_impact_series(&series("F"), &[(2, 11)]), None);
        let twice = format!("{}{}{}", series("F"), series("F"), series("E"));
        assert_eq!(widen_impact_series(&twice, &[(2, 11)]), None);
    }
}
