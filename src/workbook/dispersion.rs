//! The dispersion workbook: a `Dispersion` sheet with the study, the statistics, the
//! uncertainties and a scatter chart of the impacts with the 1σ/2σ/3σ ellipses, and a `Runs`
//! sheet with every run. `Runs` is a constant-memory sheet written as the runs arrive, so the
//! workbook costs the same memory for any number of runs.

use crate::dispersion::{RunRecord, Statistics, StudyHeader};
use rust_xlsxwriter::{
    Chart, ChartFormat, ChartLine, ChartMarker, ChartMarkerType, ChartSolidFill, ChartType, Format,
    Workbook, Worksheet, XlsxError,
};

/// Excel's last row: runs beyond it are only in the runs CSV.
const MAX_SHEET_RUNS: u32 = 1_048_575;

/// Columns of the `Runs` sheet before the draws.
const RUN_COLUMNS: [&str; 7] = [
    "run",
    "status",
    "apogee_ft",
    "apogee_time_s",
    "impact_downrange_ft",
    "impact_crossrange_ft",
    "impact_time_s",
];

/// Points per ellipse outline.
const OUTLINE_POINTS: usize = 72;

/// A dispersion workbook being written.
pub struct DispersionWorkbook {
    wb: Workbook,
    header: StudyHeader,
    rows: u32,
    runs: u64,
    number: Format,
}

impl DispersionWorkbook {
    /// Start the workbook of a study (or shard, or merge).
    pub fn new(header: &StudyHeader) -> Result<DispersionWorkbook, XlsxError> {
        let mut wb = Workbook::new();
        wb.set_properties(&super::mark::result_properties(
            super::mark::ResultKind::Dispersion,
        ));
        wb.add_worksheet().set_name("Dispersion")?;
        let runs = wb.add_worksheet_with_constant_memory();
        runs.set_name("Runs")?;
        let bold = Format::new().set_bold();
        let columns = RUN_COLUMNS
            .iter()
            .map(|s| s.to_string())
            .chain(header.uncertainties.uncertainty.iter().map(|u| u.column()))
            .chain(["error".to_string()]);
        for (c, h) in columns.enumerate() {
            runs.write_string_with_format(0, c as u16, h, &bold)?;
            runs.set_column_width(c as u16, 18)?;
        }
        runs.set_freeze_panes(1, 0)?;
        Ok(DispersionWorkbook {
            wb,
            header: header.clone(),
            rows: 0,
            runs: 0,
            number: Format::new().set_num_format("0.000"),
        })
    }

    /// One run's row (runs in index order).
    pub fn push(&mut self, r: &RunRecord) -> Result<(), XlsxError> {
        self.runs += 1;
        if self.rows >= MAX_SHEET_RUNS {
            return Ok(());
        }
        self.rows += 1;
        let row = self.rows;
        let n = &self.number;
        let ws = self.wb.worksheet_from_index(1)?;
        ws.write_number(row, 0, r.run as f64)?;
        let draws = 7u16;
        match &r.outcome {
            Ok(o) => {
                ws.write_string(row, 1, "ok")?;
                for (k, v) in [
                    o.apogee_ft,
                    o.apogee_time_s,
                    o.downrange_ft,
                    o.crossrange_ft,
                    o.impact_time_s,
                ]
                .into_iter()
                .enumerate()
                {
                    if v.is_finite() {
                        ws.write_number_with_format(row, 2 + k as u16, v, n)?;
                    }
                }
            }
            Err(_) => {
                ws.write_string(row, 1, "failed")?;
            }
        }
        for (j, d) in r.deltas.iter().enumerate() {
            ws.write_number(row, draws + j as u16, *d)?;
        }
        if let Err(e) = &r.outcome {
            ws.write_string(row, draws + r.deltas.len() as u16, e)?;
        }
        Ok(())
    }

    /// Fill in the statistics and the chart; the workbook is then ready to save.
    pub fn finish(mut self, stats: &Statistics) -> Result<Workbook, XlsxError> {
        let rows = self.rows;
        let runs = self.runs;
        let header = self.header.clone();
        let ws = self.wb.worksheet_from_index(0)?;
        let outline_col = write_summary(ws, &header, stats, runs, rows)?;
        let chart = impact_chart(stats, rows, outline_col);
        let ws = self.wb.worksheet_from_index(0)?;
        ws.insert_chart(1, 5, &chart)?;
        Ok(self.wb)
    }
}

/// The statistics and uncertainties at A1, the ellipse outlines in columns from `R`; returns
/// the first outline column.
fn write_summary(
    ws: &mut Worksheet,
    h: &StudyHeader,
    s: &Statistics,
    runs: u64,
    rows: u32,
) -> Result<u16, XlsxError> {
    let bold = Format::new().set_bold();
    let title = Format::new().set_bold().set_font_size(14);
    let num = Format::new().set_num_format("#,##0.000");
    ws.set_column_width(0, 34)?;
    ws.set_column_width(1, 18)?;
    ws.set_column_width(2, 14)?;
    ws.set_column_width(3, 14)?;
    ws.write_string_with_format(0, 0, format!("Impact dispersion: {}", h.title), &title)?;
    let mut r = 2u32;
    let mut line = |ws: &mut Worksheet, label: &str, v: f64| -> Result<(), XlsxError> {
        ws.write_string(r, 0, label)?;
        if v.is_finite() {
            ws.write_number_with_format(r, 1, v, &num)?;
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
    Ok(c0)
}

/// Impacts as markers (crossrange across, downrange up, as seen from above looking down the
/// azimuth), the ellipses as lines and the mean impact.
fn impact_chart(s: &Statistics, rows: u32, c0: u16) -> Chart {
    let mut chart = Chart::new(ChartType::Scatter);
    chart
        .title()
        .set_name("Impact points and 1σ/2σ/3σ ellipses");
    chart.x_axis().set_name("crossrange, ft");
    chart.y_axis().set_name("downrange, ft");
    chart.set_width(720).set_height(560);
    let last = rows.max(1);
    chart
        .add_series()
        .set_name("impacts")
        .set_categories(("Runs", 1, 5, last, 5))
        .set_values(("Runs", 1, 4, last, 4))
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
        .set_marker(ChartMarker::new().set_type(ChartMarkerType::X).set_size(9))
        .set_format(ChartFormat::new().set_line(ChartLine::new().set_hidden(true)));
    chart
}
