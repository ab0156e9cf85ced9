//! `dispersion --plot`: a map of the study as a PNG for reports, drawn with plotters — north up,
//! east to the right, equal scales, feet from the launcher: the boundary, the impacts (streamed
//! from the runs file, one point at a time), the 1/2/3σ ellipses, the mean impact and the
//! launcher, drawn in that order so that the ellipses and the mean lie above the impacts.

use super::content::DispersionMap;
use crate::dispersion::RunRecord;
use crate::geodesy::LaunchSite;
use crate::sim::GroundPoint;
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
/// name, which the encoder needs, then moved onto it).
pub fn write_dispersion_png<E: std::fmt::Display>(
    output: &Path,
    m: &DispersionMap,
    records: impl IntoIterator<Item = Result<RunRecord, E>>,
) -> Result<(), PlotError> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
        .map_err(|_| PlotError::Font)?;
    let mut name = output.as_os_str().to_owned();
    name.push(".png");
    let png = std::path::PathBuf::from(name);
    let drawn = draw(&png, m, records);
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

fn draw<E: std::fmt::Display>(
    path: &Path,
    m: &DispersionMap,
    records: impl IntoIterator<Item = Result<RunRecord, E>>,
) -> Result<(), PlotError> {
    let s = m.statistics;
    // Every point drawn fits: the impacts' box, the outer ellipse, the launcher, the boundary
    // and the keep-out circles; then the spans are made equal.
    let mut pts: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    if let Some(x) = s.impact_extent {
        for d in [x.min_downrange_ft, x.max_downrange_ft] {
            for c in [x.min_crossrange_ft, x.max_crossrange_ft] {
                pts.push(north_east(m, d, c));
            }
        }
    }
    let outlines: Vec<(f64, Vec<(f64, f64)>)> = s
        .ellipses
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
        .collect();
    let rings = boundary_rings(m);
    pts.extend(outlines.iter().flat_map(|(_, r)| r.iter().copied()));
    pts.extend(rings.iter().flatten().copied());
    for &r in m.keep_out_ft {
        pts.extend([(r, r), (-r, -r)]);
    }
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
    top.titled(
        &format!("{title}: {} impacts", s.runs.ok),
        ("sans-serif", 18),
    )
    .map_err(draw_err)?;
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
    for &r in m.keep_out_ft {
        chart
            .draw_series(LineSeries::new(
                (0..=72).map(|i| {
                    let t = std::f64::consts::TAU * i as f64 / 72.0;
                    (r * t.sin(), r * t.cos())
                }),
                RED.stroke_width(1),
            ))
            .map_err(draw_err)?;
    }
    // The impacts, streamed: each point is drawn as it is read.
    let mut failed: Option<String> = None;
    let mut outside_drawn = false;
    let site = LaunchSite::of(m.nominal);
    let blue = RGBColor(0x44, 0x72, 0xC4);
    let mut inside_points = Vec::with_capacity(1024);
    let mut outside_points = Vec::new();
    let flush = |chart: &mut ChartContext<_, _>,
                 inside: &mut Vec<(f64, f64)>,
                 outside: &mut Vec<(f64, f64)>|
     -> Result<(), PlotError> {
        chart
            .draw_series(inside.drain(..).map(|p| Circle::new(p, 2, blue.filled())))
            .map_err(draw_err)?;
        chart
            .draw_series(outside.drain(..).map(|p| Circle::new(p, 3, RED.filled())))
            .map_err(draw_err)?;
        Ok(())
    };
    for rec in records {
        let rec = match rec {
            Ok(r) => r,
            Err(e) => {
                failed = Some(e.to_string());
                break;
            }
        };
        let Ok(o) = &rec.outcome else { continue };
        let p = north_east(m, o.downrange_ft, o.crossrange_ft);
        let out = match (m.boundary, site) {
            (Some(b), Some(site)) => !b.contains(site.place(p.1, p.0)),
            _ => false,
        };
        if out {
            outside_drawn = true;
            outside_points.push(p);
        } else {
            inside_points.push(p);
        }
        if inside_points.len() >= 1024 {
            flush(&mut chart, &mut inside_points, &mut outside_points)?;
        }
    }
    flush(&mut chart, &mut inside_points, &mut outside_points)?;
    if let Some(e) = failed {
        return Err(PlotError::Runs(e));
    }
    // Legend entries for the impacts (their points are drawn above, in batches).
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
        .map_err(draw_err)?
        .label("impacts")
        .legend(move |(x, y)| Circle::new((x + 10, y), 3, blue.filled()));
    if outside_drawn {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(draw_err)?
            .label("outside the boundary")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, RED.filled()));
    }
    let colours = [
        RGBColor(0xC0, 0, 0),
        RGBColor(0xED, 0x7D, 0x31),
        RGBColor(0x7F, 0x60, 0),
    ];
    for (k, (sigma, ring)) in outlines.iter().enumerate() {
        let c = colours[k % colours.len()];
        chart
            .draw_series(LineSeries::new(ring.iter().copied(), c.stroke_width(3)))
            .map_err(draw_err)?
            .label(format!("{sigma}σ ellipse"))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], c.stroke_width(3)));
    }
    if s.runs.ok > 0 {
        let mean = north_east(m, s.mean_impact.downrange_ft, s.mean_impact.crossrange_ft);
        chart
            .draw_series(std::iter::once(Cross::new(mean, 8, BLACK.stroke_width(3))))
            .map_err(draw_err)?
            .label("mean impact")
            .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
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
