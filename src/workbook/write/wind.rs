//! The wind runs on the output sheets (model §9): the predicted impact point on
//! Critical Events (before Coriolis, the correction applied, after), and on Chart Data the
//! ground track (east vs north), the predicted impact point and the cross-plane run's wind,
//! with their charts.

use super::{num, put, put_fmt, write_headers, write_section, Styles, CHART_DATA_SHEET};
use super::{CHART_DATA_COLUMNS, EVENTS_VALUE_COL};
use crate::deck::WindComponent;
use crate::sim::{GroundPoint, Run};
use rust_xlsxwriter::{
    Chart, ChartAxisLabelPosition, ChartFormat, ChartLayout, ChartLegendPosition, ChartLine,
    ChartLineDashType, ChartMarker, ChartMarkerType, ChartSolidFill, ChartType, ColNum, Color,
    RowNum, Worksheet, XlsxError,
};

/// The cross-plane run's Solution sheet.
pub const CROSS_SOLUTION_SHEET: &str = "Solution (cross-plane)";

/// First Chart Data column of the wind runs' columns: past the Solution columns and the note.
const FIRST_COL: ColNum = CHART_DATA_COLUMNS.len() as ColNum + 3;
/// Ground track: north, east.
const TRACK_NORTH: ColNum = FIRST_COL;
const TRACK_EAST: ColNum = FIRST_COL + 1;
/// The predicted impact point (one row), north and east.
const IMPACT_NORTH: ColNum = FIRST_COL + 3;
const IMPACT_EAST: ColNum = FIRST_COL + 4;
/// The cross-plane run's ascent: altitude, physical and simulated wind.
const CROSS_ALTITUDE: ColNum = FIRST_COL + 6;
const CROSS_PHYSICAL: ColNum = FIRST_COL + 7;
const CROSS_SIMULATED: ColNum = FIRST_COL + 8;
/// The in-plane (primary) wind columns of Chart Data.
fn primary_col(q: crate::sim::Quantity) -> ColNum {
    CHART_DATA_COLUMNS.iter().position(|c| *c == q).unwrap_or(0) as ColNum
}

fn wind_label(w: WindComponent) -> &'static str {
    match w {
        WindComponent::Both => "both components (in-plane and cross-plane runs)",
        WindComponent::InPlane => "in-plane component only",
        WindComponent::CrossPlane => "cross-plane component only",
        WindComponent::None => "none",
    }
}

/// The wind a run flew, as the impact block names it: the selector's, or the whole vector in
/// one three-dimensional flight.
fn wind_flown(run: &Run) -> &'static str {
    match (run.model().is_planar(), run.impact().wind) {
        (_, WindComponent::None) => "none",
        (false, _) => "the whole wind vector in one 3-D flight",
        (true, w) => wind_label(w),
    }
}

/// The predicted impact point block: one row per coordinate, before Coriolis, the applied
/// correction and after.
pub(super) fn write_impact_point(
    ws: &mut Worksheet,
    row: RowNum,
    winds: &Run,
    styles: &Styles,
) -> Result<RowNum, XlsxError> {
    let p = &winds.impact();
    write_section(ws, row, "Predicted impact point", styles)?;
    ws.write_string(
        row + 1,
        0,
        format!(
            "Wind flown: {}; trajectory azimuth {:.3}° from north.",
            wind_flown(winds),
            p.azimuth_deg
        ),
    )?;
    let space = !winds.model().is_planar();
    let headers = if space {
        [
            "Before Coriolis",
            "Coriolis (in the 3-D equations)",
            "Predicted impact",
        ]
    } else {
        ["Before Coriolis", "Coriolis (on line)", "Predicted impact"]
    };
    write_headers(ws, row + 2, 0, ["Coordinate"], styles)?;
    write_headers(ws, row + 2, EVENTS_VALUE_COL, headers, styles)?;
    ws.set_row_height(row + 2, 30)?;
    let c = &p.coriolis_applied;
    let b = &p.before_coriolis;
    let a = &p.point;
    let lines: [(&str, f64, f64, f64); 4] = [
        (
            "Downrange, ft (along the azimuth)",
            b.downrange_ft,
            c.downrange_change_ft,
            a.downrange_ft,
        ),
        (
            "Crossrange, ft (+ right of the plane)",
            b.crossrange_ft,
            c.crossrange_change_ft,
            a.crossrange_ft,
        ),
        (
            "North of the launcher, ft",
            b.north_ft,
            c.north_change_ft,
            a.north_ft,
        ),
        (
            "East of the launcher, ft",
            b.east_ft,
            c.east_change_ft,
            a.east_ft,
        ),
    ];
    let f = num("0.00");
    let mut r = row + 3;
    for (label, before, change, after) in lines {
        ws.write_string(r, 0, label)?;
        put_fmt(ws, r, EVENTS_VALUE_COL, before, &f)?;
        put_fmt(ws, r, EVENTS_VALUE_COL + 1, change, &f)?;
        put_fmt(ws, r, EVENTS_VALUE_COL + 2, after, &f)?;
        r += 1;
    }
    ws.write_string(r, 0, "Impact TALO, s")?;
    let t = num("0.0000");
    put_fmt(
        ws,
        r,
        EVENTS_VALUE_COL,
        p.predicted_time_s - c.time_change_s,
        &t,
    )?;
    put_fmt(ws, r, EVENTS_VALUE_COL + 1, c.time_change_s, &t)?;
    put_fmt(ws, r, EVENTS_VALUE_COL + 2, p.predicted_time_s, &t)?;
    let note = if space {
        "One three-dimensional flight with the whole wind vector; the Earth's rotation (−2Ω×v \
         and the centrifugal term) is in its equations of motion, so nothing is added to its \
         impact point (model §13)."
    } else {
        "Downrange from the in-plane run; crossrange from the cross-plane run less a run without \
         wind (SKYAERO flies the cross component in the plane, model §9). Coriolis: −2Ω×v \
         integrated along the flight with drag acting on the perturbation."
    };
    ws.write_string_with_format(r + 1, 0, note, &styles.note)?;
    Ok(r + 2)
}

/// The wind runs' columns of Chart Data, and the charts that read them.
pub(super) fn write_chart_columns(
    ws: &mut Worksheet,
    winds: &Run,
    kept: &[usize],
    styles: &Styles,
) -> Result<Vec<Chart>, XlsxError> {
    // The ground track at the Chart Data rows of the primary run.
    let rows: Vec<_> = kept
        .iter()
        .filter_map(|&i| winds.primary().rows.get(i))
        .copied()
        .collect();
    let track = winds.ground_track(&rows);
    write_headers(
        ws,
        0,
        TRACK_NORTH,
        ["Ground track: North, ft", "Ground track: East, ft"],
        styles,
    )?;
    write_headers(
        ws,
        0,
        IMPACT_NORTH,
        ["Predicted impact: North, ft", "Predicted impact: East, ft"],
        styles,
    )?;
    for c in [TRACK_NORTH, TRACK_EAST, IMPACT_NORTH, IMPACT_EAST] {
        ws.set_column_width(c, 12)?;
        ws.set_column_format(c, &num("0.00"))?;
    }
    for (
        k,
        GroundPoint {
            north_ft, east_ft, ..
        },
    ) in track.iter().enumerate()
    {
        put(ws, 1 + k as RowNum, TRACK_NORTH, *north_ft)?;
        put(ws, 1 + k as RowNum, TRACK_EAST, *east_ft)?;
    }
    put(ws, 1, IMPACT_NORTH, winds.impact().point.north_ft)?;
    put(ws, 1, IMPACT_EAST, winds.impact().point.east_ft)?;
    let mut extent: Vec<(f64, f64)> = track.iter().map(|g| (g.east_ft, g.north_ft)).collect();
    extent.push((winds.impact().point.east_ft, winds.impact().point.north_ft));
    extent.push((0.0, 0.0));
    let mut charts = vec![ground_track_chart(
        track.len() as RowNum,
        equal_axes(&extent),
    )];
    if let Some(cross) = winds.cross() {
        let apogee = cross.apogee.time_s;
        let ascent: Vec<_> = cross
            .rows
            .iter()
            .filter(|r| !apogee.is_finite() || r.talo_s <= apogee)
            .collect();
        // Thin to about the Chart Data's density.
        let stride = ascent.len().div_ceil(super::CHART_DATA_MAX_ROWS).max(1);
        let thinned: Vec<_> = ascent.iter().step_by(stride).collect();
        write_headers(
            ws,
            0,
            CROSS_ALTITUDE,
            [
                "Cross-plane run (ascent): Altitude, ft",
                "Cross-plane wind (physical), ft/s",
                "Cross-plane wind (simulated), ft/s",
            ],
            styles,
        )?;
        for c in [CROSS_ALTITUDE, CROSS_PHYSICAL, CROSS_SIMULATED] {
            ws.set_column_width(c, 14)?;
            ws.set_column_format(c, &num("0.00"))?;
        }
        for (k, r) in thinned.iter().enumerate() {
            let row = 1 + k as RowNum;
            put(ws, row, CROSS_ALTITUDE, r.altitude_ft)?;
            put(ws, row, CROSS_PHYSICAL, r.wind_physical_fps)?;
            put(ws, row, CROSS_SIMULATED, r.wind_simulated_fps)?;
        }
        let primary_ascent = {
            let a = winds.primary().apogee.time_s;
            rows.iter()
                .filter(|r| !a.is_finite() || r.talo_s <= a)
                .count()
        };
        charts.push(both_winds_chart(
            primary_ascent.max(1) as RowNum,
            thinned.len().max(1) as RowNum,
        ));
    }
    Ok(charts)
}

fn line(dashed: bool, color: Option<u32>) -> ChartFormat {
    let mut l = ChartLine::new();
    l.set_width(1.5);
    if dashed {
        l.set_dash_type(ChartLineDashType::Dash);
    }
    if let Some(c) = color {
        l.set_color(Color::RGB(c));
    }
    let mut f = ChartFormat::new();
    f.set_line(&l);
    f
}

/// Axes of equal span, (east min, north min, span, tick) ft, in whole 1-2-5 ticks, holding every
/// point (east, north) with the data centred; `None` without a finite point.
fn equal_axes(points: &[(f64, f64)]) -> Option<(f64, f64, f64, f64)> {
    let finite = points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in finite {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if x0 > x1 {
        return None;
    }
    let span = (x1 - x0).max(y1 - y0).max(10.0);
    let raw = span / 5.0;
    let decade = 10f64.powf(raw.log10().floor());
    let tick = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * decade)
        .find(|&t| t >= raw)
        .unwrap_or(10.0 * decade);
    let ticks = ((x1 / tick).ceil() - (x0 / tick).floor())
        .max((y1 / tick).ceil() - (y0 / tick).floor())
        .max(1.0);
    let start = |lo: f64, hi: f64| {
        let n = (hi / tick).ceil() - (lo / tick).floor();
        ((lo / tick).floor() - ((ticks - n) / 2.0).floor()) * tick
    };
    Some((start(x0, x1), start(y0, y1), ticks * tick, tick))
}

/// East (x) vs north (y): the track and the predicted impact point, at equal scales (equal
/// axis spans over a square plot area), so that directions and distances read true.
fn ground_track_chart(rows: RowNum, axes: Option<(f64, f64, f64, f64)>) -> Chart {
    let mut chart = Chart::new(ChartType::ScatterStraight);
    if let Some((x0, y0, span, tick)) = axes {
        chart
            .x_axis()
            .set_min(x0)
            .set_max(x0 + span)
            .set_major_unit(tick);
        chart
            .y_axis()
            .set_min(y0)
            .set_max(y0 + span)
            .set_major_unit(tick);
        let (w, h) = (
            f64::from(crate::workbook::charts::CHART_WIDTH),
            f64::from(crate::workbook::charts::CHART_HEIGHT),
        );
        let side = 0.55;
        let width = side * h / w;
        chart.plot_area().set_layout(
            &ChartLayout::new()
                .set_offset((1.0 - width) / 2.0, 0.19)
                .set_dimensions(width, side),
        );
    }
    chart
        .add_series()
        .set_name((CHART_DATA_SHEET, 0, TRACK_NORTH))
        .set_categories((CHART_DATA_SHEET, 1, TRACK_EAST, rows.max(1), TRACK_EAST))
        .set_values((CHART_DATA_SHEET, 1, TRACK_NORTH, rows.max(1), TRACK_NORTH))
        .set_format(&mut line(false, None));
    let mut marker = ChartMarker::new();
    marker
        .set_type(ChartMarkerType::Diamond)
        .set_size(9)
        .set_format(
            ChartFormat::new()
                .set_solid_fill(ChartSolidFill::new().set_color(Color::RGB(0xC0_0000))),
        );
    chart
        .add_series()
        .set_name("Predicted impact (Coriolis applied)")
        .set_categories((CHART_DATA_SHEET, 1, IMPACT_EAST, 1, IMPACT_EAST))
        .set_values((CHART_DATA_SHEET, 1, IMPACT_NORTH, 1, IMPACT_NORTH))
        .set_marker(&marker)
        .set_format(ChartFormat::new().set_no_line());
    chart
        .title()
        .set_name("Ground track and predicted impact point");
    chart
        .x_axis()
        .set_name("East of the launcher, ft")
        .set_major_gridlines(true)
        .set_label_position(ChartAxisLabelPosition::Low);
    chart
        .y_axis()
        .set_name("North of the launcher, ft")
        .set_label_position(ChartAxisLabelPosition::Low);
    chart.legend().set_position(ChartLegendPosition::Bottom);
    chart
}

/// Both components' physical and simulated wind against altitude on the ascent.
fn both_winds_chart(primary_rows: RowNum, cross_rows: RowNum) -> Chart {
    use crate::sim::Quantity;
    let alt = primary_col(Quantity::Altitude);
    let mut chart = Chart::new(ChartType::ScatterStraight);
    let series = [
        (
            "In-plane (physical)",
            primary_col(Quantity::WindPhysical),
            alt,
            primary_rows,
            false,
            0x1F_4E79,
        ),
        (
            "In-plane (simulated)",
            primary_col(Quantity::WindSimulated),
            alt,
            primary_rows,
            true,
            0x1F_4E79,
        ),
        (
            "Cross-plane (physical)",
            CROSS_PHYSICAL,
            CROSS_ALTITUDE,
            cross_rows,
            false,
            0xC5_5A11,
        ),
        (
            "Cross-plane (simulated)",
            CROSS_SIMULATED,
            CROSS_ALTITUDE,
            cross_rows,
            true,
            0xC5_5A11,
        ),
    ];
    for (name, x, y, n, dashed, color) in series {
        chart
            .add_series()
            .set_name(name)
            .set_categories((CHART_DATA_SHEET, 1, x, n, x))
            .set_values((CHART_DATA_SHEET, 1, y, n, y))
            .set_format(&mut line(dashed, Some(color)));
    }
    chart
        .title()
        .set_name("Physical vs simulated wind, both components (ascent)");
    chart
        .x_axis()
        .set_name("Wind, ft/s")
        .set_major_gridlines(true)
        .set_label_position(ChartAxisLabelPosition::Low);
    chart
        .y_axis()
        .set_name("Altitude, ft")
        .set_label_position(ChartAxisLabelPosition::Low);
    chart.legend().set_position(ChartLegendPosition::Bottom);
    chart
}
