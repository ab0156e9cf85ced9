//! Native Excel charts of the important histories ("some important graphs have already been
//! done", manual §3.2; model §12 "Outputs"): straight-line scatter charts that read the
//! `Chart Data` sheet, laid out two to a row on a `Charts` sheet that prints two rows of charts
//! to a landscape page.

use crate::sim::{Event, Quantity};
use rust_xlsxwriter::{
    Chart, ChartAxisLabelPosition, ChartDataLabel, ChartDataLabelPosition, ChartFont, ChartFormat,
    ChartLegendPosition, ChartLine, ChartLineDashType, ChartMarker, ChartMarkerType,
    ChartSolidFill, ChartType, ColNum, RowNum, Workbook, Worksheet, XlsxError,
};

/// Name of the sheet the charts read from.
pub const CHART_DATA_SHEET: &str = "Chart Data";

/// Name of the sheet holding the charts.
pub const CHARTS_SHEET: &str = "Charts";

/// The columns of `Chart Data`, in order: what the charts plot.
pub const CHART_DATA_COLUMNS: [Quantity; 11] = [
    Quantity::Talo,
    Quantity::Altitude,
    Quantity::Range,
    Quantity::Velocity,
    Quantity::Mach,
    Quantity::DynamicPressure,
    Quantity::Acceleration,
    Quantity::Thrust,
    Quantity::Drag,
    Quantity::WindPhysical,
    Quantity::WindSimulated,
];

/// The event-marker table of `Chart Data`: event name, then these columns, one row per marked
/// event. It sits right of the history, below the sheet's note.
pub const MARKER_COLUMNS: [Quantity; 4] = [
    Quantity::Talo,
    Quantity::Altitude,
    Quantity::Range,
    Quantity::Velocity,
];
/// Header row of the marker table (its data follows).
pub const MARKER_HEADER_ROW: RowNum = 2;
/// Column of the marker table's event names (the quantities follow): right of the note and
/// of the ground-track and wind tables (`write/wind.rs`, nine columns from the history's + 3).
pub const MARKER_FIRST_COL: ColNum = CHART_DATA_COLUMNS.len() as ColNum + 13;

/// Whether an event gets a marker on the altitude and velocity charts: the moments a user
/// reads a trajectory by (launcher exit, burnouts, separations, apogee, chute openings,
/// impact). Lift-off and ignition sit on launcher exit; the maxima have their own rows.
pub fn is_marked(event: Event) -> bool {
    matches!(
        event,
        Event::LauncherExit
            | Event::Burnout(_)
            | Event::Separation(_)
            | Event::Apogee
            | Event::PreIgnitionChute
            | Event::DrogueDeploy
            | Event::MainDeploy
            | Event::Impact
    )
}

/// Where the charts find their data on `Chart Data` (data from row 1, below the header).
#[derive(Debug, Clone, PartialEq)]
pub struct ChartData {
    /// Number of data rows.
    pub rows: RowNum,
    /// Number of data rows up to and including apogee.
    pub ascent_rows: RowNum,
    /// TALO of the last row, s (NaN leaves the time axes automatic).
    pub end_time_s: f64,
    /// TALO of apogee, s, where the ascent charts end (NaN: automatic).
    pub apogee_time_s: f64,
    /// Whether any wind was flown; the wind chart says so when not.
    pub has_wind: bool,
    /// Whether a descent maximum (`max_q_descent`) is reported: the q chart then covers the
    /// whole flight, as the table does.
    pub q_beyond_ascent: bool,
    /// The marked events, in the order of the marker table's rows: their data labels.
    pub markers: Vec<Event>,
}

/// One curve: x and y columns, whether it uses the secondary y axis, and a dashed line (so a
/// curve that falls on another one, like Mach on velocity, stays visible).
struct Curve {
    x: Quantity,
    y: Quantity,
    secondary: bool,
    dashed: bool,
}

impl Curve {
    /// The column whose header names the curve in the legend: the one it does not share with
    /// the chart's other curves (the y column, except for the wind profiles vs altitude).
    fn label(&self) -> Quantity {
        if self.y == Quantity::Altitude && self.x != Quantity::Range {
            self.x
        } else {
            self.y
        }
    }
}

/// Which rows a chart plots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Span {
    /// Lift-off to impact.
    Flight,
    /// Lift-off to apogee: where q, thrust and drag matter and where the finite-inertia wind
    /// correction applies (model §8); over the whole flight the burn would be a sliver.
    Ascent,
    /// The ascent, or the whole flight when a maximum lies on the descent, so the chart shows
    /// every maximum the Critical Events table reports.
    Maxima,
}

/// One chart: its title, axis titles (with units) and curves.
struct Plot {
    title: &'static str,
    x_title: &'static str,
    y_title: &'static str,
    y2_title: Option<&'static str>,
    curves: &'static [Curve],
    span: Span,
    /// The event markers' (x, y), when the chart carries them.
    markers: Option<(Quantity, Quantity)>,
}

impl Plot {
    /// True when the x axis is time, so it can end where the span ends.
    fn is_time_plot(&self) -> bool {
        self.curves.iter().all(|c| c.x == Quantity::Talo)
    }

    /// True for the wind profile chart.
    fn is_wind_plot(&self) -> bool {
        self.curves.iter().any(|c| c.x == Quantity::WindPhysical)
    }
}

/// A solid curve of `y` against TALO on the primary axis.
const fn vs_time(y: Quantity) -> Curve {
    Curve {
        x: Quantity::Talo,
        y,
        secondary: false,
        dashed: false,
    }
}

/// A solid curve of altitude against `x`.
const fn altitude_vs(x: Quantity) -> Curve {
    Curve {
        x,
        y: Quantity::Altitude,
        secondary: false,
        dashed: false,
    }
}

/// The charts in reading order, two to a row.
const PLOTS: [Plot; 7] = [
    Plot {
        title: "Altitude vs range",
        x_title: "Range, ft",
        y_title: "Altitude, ft",
        y2_title: None,
        curves: &[altitude_vs(Quantity::Range)],
        span: Span::Flight,
        markers: Some((Quantity::Range, Quantity::Altitude)),
    },
    Plot {
        title: "Altitude vs time",
        x_title: "TALO, s",
        y_title: "Altitude, ft",
        y2_title: None,
        curves: &[vs_time(Quantity::Altitude)],
        span: Span::Flight,
        markers: Some((Quantity::Talo, Quantity::Altitude)),
    },
    Plot {
        title: "Velocity and Mach vs time",
        x_title: "TALO, s",
        y_title: "Velocity, ft/s",
        y2_title: Some("Mach"),
        curves: &[
            vs_time(Quantity::Velocity),
            Curve {
                x: Quantity::Talo,
                y: Quantity::Mach,
                secondary: true,
                dashed: true,
            },
        ],
        span: Span::Flight,
        markers: Some((Quantity::Talo, Quantity::Velocity)),
    },
    Plot {
        title: "Acceleration vs time",
        x_title: "TALO, s",
        y_title: "Acceleration, ft/s²",
        y2_title: None,
        curves: &[vs_time(Quantity::Acceleration)],
        span: Span::Flight,
        markers: None,
    },
    Plot {
        title: "Dynamic pressure vs time",
        x_title: "TALO, s",
        y_title: "Dynamic pressure, lbf/ft²",
        y2_title: None,
        curves: &[vs_time(Quantity::DynamicPressure)],
        span: Span::Maxima,
        markers: None,
    },
    Plot {
        title: "Thrust and drag vs time",
        x_title: "TALO, s",
        y_title: "Force, lbf",
        y2_title: None,
        curves: &[vs_time(Quantity::Thrust), vs_time(Quantity::Drag)],
        span: Span::Ascent,
        markers: None,
    },
    Plot {
        title: "Physical vs simulated wind",
        x_title: "Wind, ft/s",
        y_title: "Altitude, ft",
        y2_title: None,
        curves: &[
            altitude_vs(Quantity::WindPhysical),
            Curve {
                x: Quantity::WindSimulated,
                y: Quantity::Altitude,
                secondary: false,
                dashed: true,
            },
        ],
        span: Span::Ascent,
        markers: None,
    },
];

/// Chart size, px: 6 × 3.65 inches on screen, large enough for axis titles and tick labels, and
/// small enough that two rows of two fit a landscape A4 or Letter page at about 80 %.
pub(crate) const CHART_WIDTH: u32 = 576;
pub(crate) const CHART_HEIGHT: u32 = 350;
/// Gaps between charts, px. The vertical gap is two rows, so a page break can fall in its
/// middle with a clear row on either side (a frame anchored on the break row bleeds onto the
/// page above in LibreOffice).
const GAP_X: u32 = 32;
const GAP_Y: u32 = 2 * CELL_HEIGHT;
/// Space above the first row of charts for the sheet's title, px.
const TOP: u32 = 40;
/// Default cell size, px (Excel's 8.43-character column, 15-point row).
const CELL_WIDTH: u32 = 64;
const CELL_HEIGHT: u32 = 20;
/// Charts per row, and rows of charts per printed page.
const PER_ROW: usize = 2;
const ROWS_PER_PAGE: usize = 2;

/// Add the `Charts` sheet with one chart per `PLOTS` entry, each reading `Chart Data`, and then
/// `extra` charts in the same grid and at the same size (the wind runs' ground track and wind
/// components).
pub fn add_charts_sheet(
    wb: &mut Workbook,
    data: &ChartData,
    extra: Vec<Chart>,
) -> Result<(), XlsxError> {
    let ws = wb.add_worksheet();
    ws.set_name(CHARTS_SHEET)?;
    let title = if data.rows == 0 {
        "No Solution rows: nothing to chart."
    } else {
        "Charts of the important histories (manual §3.2), plotted from the Chart Data sheet."
    };
    ws.write_string(0, 0, title)?;
    if data.rows == 0 {
        return Ok(());
    }
    for (k, plot) in PLOTS.iter().enumerate() {
        let chart = build_chart(plot, data)?;
        let (row, col, dx, dy) = cell_at(position(k));
        ws.insert_chart_with_offset(row, col, &chart, dx, dy)?;
    }
    let count = PLOTS.len() + extra.len();
    for (k, mut chart) in extra.into_iter().enumerate() {
        chart.set_width(CHART_WIDTH).set_height(CHART_HEIGHT);
        let (row, col, dx, dy) = cell_at(position(PLOTS.len() + k));
        ws.insert_chart_with_offset(row, col, &chart, dx, dy)?;
    }
    set_print_layout(ws, count)
}

/// Top-left pixel of chart `k` in the grid.
fn position(k: usize) -> (u32, u32) {
    let (grid_row, grid_col) = ((k / PER_ROW) as u32, (k % PER_ROW) as u32);
    (
        grid_col * (CHART_WIDTH + GAP_X),
        TOP + grid_row * (CHART_HEIGHT + GAP_Y),
    )
}

/// The cell holding a pixel position and the offset within it: (row, col, x offset, y offset).
fn cell_at((x, y): (u32, u32)) -> (RowNum, ColNum, u32, u32) {
    (
        y / CELL_HEIGHT,
        (x / CELL_WIDTH) as ColNum,
        x % CELL_WIDTH,
        y % CELL_HEIGHT,
    )
}

/// Landscape, one page wide, a page break after every [`ROWS_PER_PAGE`] rows of charts, and the
/// print area around the grid, so each chart prints at about 80 % of its screen size.
fn set_print_layout(ws: &mut Worksheet, count: usize) -> Result<(), XlsxError> {
    let grid_rows = count.div_ceil(PER_ROW);
    let breaks: Vec<RowNum> = (ROWS_PER_PAGE..grid_rows)
        .step_by(ROWS_PER_PAGE)
        .map(|r| (position(r * PER_ROW).1 - GAP_Y / 2) / CELL_HEIGHT)
        .collect();
    let (right, bottom) = (
        position(PER_ROW - 1).0 + CHART_WIDTH,
        position((grid_rows - 1) * PER_ROW).1 + CHART_HEIGHT,
    );
    ws.set_landscape();
    ws.set_margins(0.4, 0.4, 0.5, 0.5, 0.3, 0.3);
    ws.set_print_fit_to_pages(1, 0);
    ws.set_print_center_horizontally(true);
    ws.set_page_breaks(&breaks)?;
    ws.set_print_area(0, 0, bottom / CELL_HEIGHT, (right / CELL_WIDTH) as ColNum)?;
    Ok(())
}

/// The `Chart Data` column of a quantity.
fn column(q: Quantity) -> Result<ColNum, XlsxError> {
    CHART_DATA_COLUMNS
        .iter()
        .position(|c| *c == q)
        .map(|c| c as ColNum)
        .ok_or_else(|| XlsxError::ParameterError(format!("{} is not in Chart Data", q.header())))
}

/// One straight-line scatter chart (no markers), with a legend only when it has several curves.
fn build_chart(plot: &Plot, data: &ChartData) -> Result<Chart, XlsxError> {
    let mut chart = Chart::new(ChartType::ScatterStraight);
    let ascent = is_ascent(plot.span, data);
    let (last_row, end_s) = if ascent {
        (data.ascent_rows.max(1), data.apogee_time_s)
    } else {
        (data.rows, data.end_time_s)
    };
    for curve in plot.curves {
        let (x, y) = (column(curve.x)?, column(curve.y)?);
        let mut line = ChartLine::new();
        line.set_width(1.5);
        if curve.dashed {
            line.set_dash_type(ChartLineDashType::Dash);
        }
        chart
            .add_series()
            .set_name((CHART_DATA_SHEET, 0, column(curve.label())?))
            .set_categories((CHART_DATA_SHEET, 1, x, last_row, x))
            .set_values((CHART_DATA_SHEET, 1, y, last_row, y))
            .set_secondary_axis(curve.secondary)
            .set_format(ChartFormat::new().set_line(&line));
    }
    if let Some((x, y)) = plot.markers.filter(|_| !data.markers.is_empty()) {
        add_markers(&mut chart, data, x, y)?;
    }
    chart.title().set_name(title(plot, data).as_str());
    chart.set_width(CHART_WIDTH).set_height(CHART_HEIGHT);
    // Tick labels at the low end, so they stay clear of curves that go negative.
    chart
        .x_axis()
        .set_name(plot.x_title)
        .set_major_gridlines(true)
        .set_label_position(ChartAxisLabelPosition::Low);
    chart
        .y_axis()
        .set_name(plot.y_title)
        .set_label_position(ChartAxisLabelPosition::Low);
    if let Some(y2) = plot.y2_title {
        chart.y2_axis().set_name(y2);
    }
    if plot.is_time_plot() && end_s.is_finite() && end_s > 0.0 {
        // Secondary curves have their own (hidden) x axis: give it the same scale.
        chart.x_axis().set_min(0.0).set_max(end_s);
        chart.x2_axis().set_min(0.0).set_max(end_s);
    }
    if plot.curves.len() > 1 {
        chart.legend().set_position(ChartLegendPosition::Bottom);
    } else {
        chart.legend().set_hidden();
    }
    Ok(chart)
}

/// Whether a chart plots the ascent only.
fn is_ascent(span: Span, data: &ChartData) -> bool {
    match span {
        Span::Flight => false,
        Span::Ascent => true,
        Span::Maxima => !data.q_beyond_ascent,
    }
}

/// The event markers: a series of diamonds without a line, one per row of the marker table,
/// each labelled with its event name (the names of the Critical Events sheet and the JSON).
fn add_markers(
    chart: &mut Chart,
    data: &ChartData,
    x: Quantity,
    y: Quantity,
) -> Result<(), XlsxError> {
    let col = |q: Quantity| {
        MARKER_COLUMNS
            .iter()
            .position(|c| *c == q)
            .map(|k| MARKER_FIRST_COL + 1 + k as ColNum)
            .ok_or_else(|| {
                XlsxError::ParameterError(format!("{} has no marker column", q.header()))
            })
    };
    let (xc, yc) = (col(x)?, col(y)?);
    let first = MARKER_HEADER_ROW + 1;
    let last = MARKER_HEADER_ROW + data.markers.len() as RowNum;
    let labels: Vec<ChartDataLabel> = data
        .markers
        .iter()
        .map(|&event| {
            ChartDataLabel::new()
                .set_value(event.name())
                .set_position(label_position(event))
                .set_font(ChartFont::new().set_size(7))
                .to_custom()
        })
        .collect();
    chart
        .add_series()
        .set_name("Critical events")
        .set_categories((CHART_DATA_SHEET, first, xc, last, xc))
        .set_values((CHART_DATA_SHEET, first, yc, last, yc))
        .set_format(ChartFormat::new().set_no_line())
        .set_marker(
            ChartMarker::new()
                .set_type(ChartMarkerType::Diamond)
                .set_size(6)
                .set_format(
                    ChartFormat::new()
                        .set_solid_fill(ChartSolidFill::new().set_color("#C00000"))
                        .set_no_line(),
                ),
        )
        .set_custom_data_labels(&labels);
    Ok(())
}

/// Where an event's label goes, so the labels of events that fall close together (launcher
/// exit by the lift-off point, the drogue by apogee) do not overprint each other.
fn label_position(event: Event) -> ChartDataLabelPosition {
    match event {
        Event::LauncherExit | Event::Apogee => ChartDataLabelPosition::Above,
        Event::Separation(_) | Event::PreIgnitionChute => ChartDataLabelPosition::Below,
        Event::Impact => ChartDataLabelPosition::Left,
        _ => ChartDataLabelPosition::Right,
    }
}

/// The chart title: "(ascent)" when it ends at apogee; the wind chart says when the run flew
/// no wind, since its curves then lie on the altitude axis.
fn title(plot: &Plot, data: &ChartData) -> String {
    let mut t = plot.title.to_string();
    if is_ascent(plot.span, data) {
        t.push_str(" (ascent)");
    }
    if plot.is_wind_plot() && !data.has_wind {
        t.push_str(": no wind flown");
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_plotted_quantity_is_in_chart_data() {
        for plot in &PLOTS {
            for c in plot.curves {
                assert!(column(c.x).is_ok() && column(c.y).is_ok(), "{}", plot.title);
            }
        }
    }

    #[test]
    fn charts_do_not_overlap() {
        for a in 0..PLOTS.len() {
            for b in a + 1..PLOTS.len() {
                let ((xa, ya), (xb, yb)) = (position(a), position(b));
                let apart_x = xa + CHART_WIDTH <= xb || xb + CHART_WIDTH <= xa;
                let apart_y = ya + CHART_HEIGHT <= yb || yb + CHART_HEIGHT <= ya;
                assert!(apart_x || apart_y, "charts {a} and {b} overlap");
            }
        }
    }

    #[test]
    fn page_breaks_fall_between_charts_with_a_clear_row_each_side() {
        let grid_rows = PLOTS.len().div_ceil(PER_ROW);
        for r in (ROWS_PER_PAGE..grid_rows).step_by(ROWS_PER_PAGE) {
            let brk = (position(r * PER_ROW).1 - GAP_Y / 2) / CELL_HEIGHT;
            let above_bottom = position((r - 1) * PER_ROW).1 + CHART_HEIGHT;
            let below_top = position(r * PER_ROW).1;
            // The break row starts the next page: the chart above ends at least a row before
            // it, the chart below starts at least a row after it.
            assert!(above_bottom <= (brk - 1) * CELL_HEIGHT, "row {r}");
            assert!(below_top >= (brk + 1) * CELL_HEIGHT, "row {r}");
        }
    }

    #[test]
    fn marked_events_are_the_ones_a_trajectory_is_read_by() {
        use Event::*;
        let marked = [
            LauncherExit,
            Burnout(2),
            Separation(1),
            Apogee,
            DrogueDeploy,
            MainDeploy,
            PreIgnitionChute,
            Impact,
        ];
        for e in marked {
            assert!(is_marked(e), "{e}");
        }
        for e in [Liftoff, Ignition(1), MaxQ, MaxMachDescent] {
            assert!(!is_marked(e), "{e}");
        }
    }

    #[test]
    fn an_empty_flight_gets_a_note_and_no_charts() {
        let mut wb = Workbook::new();
        let data = ChartData {
            rows: 0,
            ascent_rows: 0,
            end_time_s: f64::NAN,
            apogee_time_s: f64::NAN,
            has_wind: false,
            q_beyond_ascent: false,
            markers: Vec::new(),
        };
        add_charts_sheet(&mut wb, &data, Vec::new()).unwrap();
        assert!(wb.save_to_buffer().is_ok());
    }
}
