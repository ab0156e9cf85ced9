//! `dispersion --plot`: a map of the study as a PNG for reports, drawn with plotters — north up,
//! east to the right, equal scales, feet from the launcher: the boundary, the impacts (streamed
//! from the runs file, one point at a time), the 1/2/3σ ellipses, the mean impact and the
//! launcher, drawn in that order so that the ellipses and the mean lie above the impacts.

use super::content::DispersionMap;
use crate::dispersion::{records_of, RunRecord};
use crate::geodesy::LaunchSite;
use crate::sim::GroundPoint;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// DejaVu Sans Mono (free licence, assets/fonts/DejaVu-LICENSE.txt), embedded so that the plot
/// renders the same on every machine.
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSansMono.ttf");

/// The plot area's side, px (square, so that equal spans give equal scales).
const PLOT_PX: u32 = 860;
/// Room for the title, the axis labels and the margin, px.
const TITLE_PX: u32 = 40;
const X_LABELS_PX: u32 = 50;
const Y_LABELS_PX: u32 = 80;
const MARGIN_PX: u32 = 16;

/// Why the plot could not be drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The embedded font did not load (a build defect).
    #[error("the plot's font does not load")]
    Font,
    /// plotters failed.
    #[error("cannot draw the plot: {0}")]
    Draw(String),
    /// The runs could not be read back.
    #[error("cannot read the study's runs for the plot: {0}")]
    Runs(String),
    /// The drawn file could not be moved into place.
    #[error("cannot move the plot into place: {0}")]
    Io(#[from] std::io::Error),
}

fn draw_err(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// Draw the study's map into `output` (a staged temporary file: drawn beside it under a `.png`
/// name, which the encoder needs, then moved onto it). `runs()` gives the study's records
/// afresh: one pass per scenario.
pub fn write_dispersion_png<I, E>(
    output: &Path,
    m: &DispersionMap,
    runs: impl FnMut() -> Result<I, E>,
) -> Result<(), PlotError>
where
    I: IntoIterator<Item = Result<RunRecord, E>>,
    E: std::fmt::Display,
{
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| PlotError::Font)?;
    let mut name = output.as_os_str().to_owned();
    name.push(".png");
    let png = std::path::PathBuf::from(name);
    let drawn = draw(&png, m, runs);
    if drawn.is_err() {
        let _ = std::fs::remove_file(&png);
        return drawn;
    }
    std::fs::rename(&png, output).map_err(|e| {
        let _ = std::fs::remove_file(&png);
        PlotError::Io(e)
    })
}

/// North/east of a study point (nominal launcher frame).
fn north_east(m: &DispersionMap, downrange_ft: f64, crossrange_ft: f64) -> (f64, f64) {
    let g =
        GroundPoint::from_trajectory(downrange_ft, crossrange_ft, m.nominal.initial.azimuth_deg);
    (g.east_ft, g.north_ft)
}

/// The boundary's rings as (east, north) ft from the launcher.
fn boundary_rings(m: &DispersionMap) -> Vec<Vec<(f64, f64)>> {
    let (Some(b), Some(site)) = (m.boundary, LaunchSite::of(m.nominal)) else {
        return Vec::new();
    };
    b.rings()
        .into_iter()
        .map(|r| {
            r.into_iter()
                .map(|p| {
                    let (n, e) = site.offset_of(p);
                    (e, n)
                })
                .collect()
        })
        .collect()
}

/// A scenario's colours: its impacts' and its lines' (ellipses, mean, keep-out circle). A
/// study of one scenario keeps the blue impacts and the red-to-brown ellipses.
struct Colours {
    impacts: RGBColor,
    lines: RGBColor,
}

/// One colour pair per scenario, in the study's order.
const SCENARIO_COLOURS: [(RGBColor, RGBColor); 4] = [
    (RGBColor(0x44, 0x72, 0xC4), RGBColor(0x1F, 0x3A, 0x80)),
    (RGBColor(0xF4, 0xA4, 0x60), RGBColor(0xB0, 0x4A, 0x00)),
    (RGBColor(0x70, 0xC0, 0x70), RGBColor(0x1E, 0x6E, 0x1E)),
    (RGBColor(0xB0, 0x90, 0xD8), RGBColor(0x5A, 0x2A, 0x8A)),
];

/// One scenario's ellipse outlines, (east, north) ft, with their σ.
type Outlines = Vec<(f64, Vec<(f64, f64)>)>;

fn ellipse_outlines(m: &DispersionMap, s: &crate::dispersion::Statistics) -> Outlines {
    s.ellipses
        .iter()
        .filter(|e| e.semi_major_ft.is_finite() && s.runs.ok > 0)
        .map(|e| {
            let ring = e
                .outline(s.mean_impact, 72)
                .into_iter()
                .map(|(d, c)| north_east(m, d, c))
                .collect();
            (e.sigma, ring)
        })
        .collect()
}

/// A scenario's keep-out radius, when it has one to draw.
fn keep_out_ft(s: &crate::dispersion::Statistics) -> Option<f64> {
    let r = s.hazard.containment.radius_ft;
    (s.runs.ok > 0 && r.is_finite() && r > 0.0).then_some(r)
}

fn draw<I, E>(
    path: &Path,
    m: &DispersionMap,
    mut runs: impl FnMut() -> Result<I, E>,
) -> Result<(), PlotError>
where
    I: IntoIterator<Item = Result<RunRecord, E>>,
    E: std::fmt::Display,
{
    let scenarios = &m.study.scenarios;
    let several = scenarios.len() > 1;
    // Every point drawn fits: the impacts' boxes, the outer ellipses, the launcher, the
    // boundary and the keep-out circles; then the spans are made equal.
    let mut pts: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    let outlines: Vec<Outlines> = scenarios
        .iter()
        .map(|sc| ellipse_outlines(m, &sc.statistics))
        .collect();
    for sc in scenarios {
        let s = &sc.statistics;
        if let Some(x) = s.impact_extent {
            for d in [x.min_downrange_ft, x.max_downrange_ft] {
                for c in [x.min_crossrange_ft, x.max_crossrange_ft] {
                    pts.push(north_east(m, d, c));
                }
            }
        }
        if let Some(r) = keep_out_ft(s) {
            pts.extend([(r, r), (-r, -r)]);
        }
    }
    let rings = boundary_rings(m);
    pts.extend(
        outlines
            .iter()
            .flatten()
            .flat_map(|(_, r)| r.iter().copied()),
    );
    pts.extend(rings.iter().flatten().copied());
    let pts: Vec<(f64, f64)> = pts
        .into_iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in &pts {
        (x0, x1, y0, y1) = (x0.min(*x), x1.max(*x), y0.min(*y), y1.max(*y));
    }
    let half = ((x1 - x0).max(y1 - y0).max(10.0)) * 0.55;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let width = PLOT_PX + Y_LABELS_PX + 2 * MARGIN_PX;
    let height = TITLE_PX + PLOT_PX + X_LABELS_PX + 2 * MARGIN_PX;
    let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let (top, body) = root.split_vertically(TITLE_PX);
    let mut title: String = m.nominal.title.chars().take(60).collect();
    if title.len() < m.nominal.title.len() {
        title.push('…');
    }
    let impacts: u64 = scenarios.iter().map(|sc| sc.statistics.runs.ok).sum();
    let heading = if several {
        format!(
            "{title}: {impacts} impacts in {} scenarios",
            scenarios.len()
        )
    } else {
        format!("{title}: {impacts} impacts")
    };
    top.titled(&heading, ("sans-serif", 18)).map_err(draw_err)?;
    let mut chart = ChartBuilder::on(&body)
        .margin(MARGIN_PX)
        .x_label_area_size(X_LABELS_PX)
        .y_label_area_size(Y_LABELS_PX)
        .build_cartesian_2d((cx - half)..(cx + half), (cy - half)..(cy + half))
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc("east of the launcher, ft")
        .y_desc("north of the launcher, ft")
        .label_style(("sans-serif", 14))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()
        .map_err(draw_err)?;
    for (i, ring) in rings.iter().enumerate() {
        let series = chart
            .draw_series(LineSeries::new(ring.iter().copied(), GREEN.stroke_width(2)))
            .map_err(draw_err)?;
        if i == 0 {
            series
                .label("range boundary")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], GREEN.stroke_width(2)));
        }
    }
    let colours = |k: usize| {
        let (impacts, lines) = SCENARIO_COLOURS[k % SCENARIO_COLOURS.len()];
        Colours { impacts, lines }
    };
    // Every scenario's impacts first, streamed (each point drawn as it is read, in batches),
    // so that every ellipse, mean and circle lies above every impact.
    let mut outside_drawn = false;
    for (k, sc) in scenarios.iter().enumerate() {
        let c = colours(k);
        let records = runs().map_err(|e| PlotError::Runs(e.to_string()))?;
        outside_drawn |= impacts_of(&mut chart, m, records, sc.scenario, c.impacts)?;
        let label = if several {
            format!("{} impacts", sc.scenario)
        } else {
            "impacts".into()
        };
        let fill = c.impacts;
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(draw_err)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, fill.filled()));
    }
    if outside_drawn {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(draw_err)?
            .label("outside the boundary")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, RED.filled()));
    }
    let single = [
        RGBColor(0xC0, 0, 0),
        RGBColor(0xED, 0x7D, 0x31),
        RGBColor(0x7F, 0x60, 0),
    ];
    for (k, sc) in scenarios.iter().enumerate() {
        let s = &sc.statistics;
        let line = colours(k).lines;
        if let Some(r) = keep_out_ft(s) {
            let keep = if several { line } else { RED };
            let share = crate::dispersion::percent(s.hazard.containment.share);
            let label = if several {
                format!("{}: keep-out {r:.0} ft ({share} %)", sc.scenario)
            } else {
                format!("keep-out radius {r:.0} ft ({share} % of impacts)")
            };
            chart
                .draw_series(DashedLineSeries::new(
                    (0..=144).map(|i| {
                        let t = std::f64::consts::TAU * i as f64 / 144.0;
                        (r * t.sin(), r * t.cos())
                    }),
                    8,
                    5,
                    keep.stroke_width(2),
                ))
                .map_err(draw_err)?
                .label(label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 8, y)], keep.stroke_width(2)));
        }
        for (j, (sigma, ring)) in outlines[k].iter().enumerate() {
            // One scenario: the ellipses in three colours; several: each scenario's in its own
            // colour, the 1σ widest, with one legend entry for the three.
            let (c, width) = if several {
                (line, 3 - j.min(2) as u32)
            } else {
                (single[j % single.len()], 3)
            };
            let series = chart
                .draw_series(LineSeries::new(ring.iter().copied(), c.stroke_width(width)))
                .map_err(draw_err)?;
            if !several {
                series
                    .label(format!("{sigma}σ ellipse"))
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], c.stroke_width(3))
                    });
            } else if j == 0 {
                series
                    .label(format!("{}: 1σ/2σ/3σ ellipses", sc.scenario))
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], c.stroke_width(3))
                    });
            }
        }
        if s.runs.ok > 0 {
            let mean = north_east(m, s.mean_impact.downrange_ft, s.mean_impact.crossrange_ft);
            let c = if several { line } else { BLACK };
            chart
                .draw_series(std::iter::once(Cross::new(mean, 8, c.stroke_width(3))))
                .map_err(draw_err)?
                .label(if several {
                    format!("{}: mean impact", sc.scenario)
                } else {
                    "mean impact".into()
                })
                .legend(move |(x, y)| Cross::new((x + 10, y), 6, c.stroke_width(2)));
        }
    }
    chart
        .draw_series(std::iter::once(TriangleMarker::new(
            (0.0, 0.0),
            10,
            BLACK.filled(),
        )))
        .map_err(draw_err)?
        .label("launcher")
        .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, BLACK.filled()));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(draw_err)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// The plot's chart: feet east and north of the launcher.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draw one scenario's impacts from `records` (those of other scenarios skipped), in batches
/// of a fixed size; an impact its record flags outside the boundary is drawn red. Returns
/// whether any was.
fn impacts_of<DB: DrawingBackend, E: std::fmt::Display>(
    chart: &mut Chart<'_, DB>,
    m: &DispersionMap,
    records: impl IntoIterator<Item = Result<RunRecord, E>>,
    scenario: crate::dispersion::Scenario,
    fill: RGBColor,
) -> Result<bool, PlotError> {
    let mut outside_drawn = false;
    let mut inside = Vec::with_capacity(BATCH);
    let mut outside = Vec::new();
    let flush = |chart: &mut Chart<'_, DB>,
                 inside: &mut Vec<(f64, f64)>,
                 outside: &mut Vec<(f64, f64)>|
     -> Result<(), PlotError> {
        chart
            .draw_series(inside.drain(..).map(|p| Circle::new(p, 2, fill.filled())))
            .map_err(draw_err)?;
        chart
            .draw_series(outside.drain(..).map(|p| Circle::new(p, 3, RED.filled())))
            .map_err(draw_err)?;
        Ok(())
    };
    for rec in records_of(records, scenario) {
        let rec = rec.map_err(|e| PlotError::Runs(e.to_string()))?;
        let Ok(o) = &rec.outcome else { continue };
        let p = north_east(m, o.downrange_ft, o.crossrange_ft);
        if rec.outside_boundary == Some(true) {
            outside_drawn = true;
            outside.push(p);
        } else {
            inside.push(p);
        }
        if inside.len() + outside.len() >= BATCH {
            flush(chart, &mut inside, &mut outside)?;
        }
    }
    flush(chart, &mut inside, &mut outside)?;
    Ok(outside_drawn)
}

/// Impacts drawn per batch: a fixed buffer whatever the number of runs.
const BATCH: usize = 1024;
