//! The output sheets of a run (model §12 "Outputs (M3.2)"; manual §3.2 and Figure 12):
//! `Solution` (the state vector and what acts on it vs TALO, with the values at critical events
//! at the far right, as SKYAERO lays it out), `Critical Events` (events, apogee and impact, the
//! off-line Coriolis corrections, the computed cells and the warnings), `Phases` (Figure 12 and
//! the phases as flown), `Chart Data` (the Solution thinned for the charts) and the `Charts`.
//!
//! Every header carries its unit; number formats are set once per column, not per cell, so the
//! sheets of a 2,500-row flight are built in a few milliseconds (compressing the package takes
//! most of the save). Excel has no NaN or infinity, so a non-finite value (an event that did not
//! happen) is written as an empty cell.

mod boosters;
mod models;
mod wind;

use super::charts::{
    self, is_marked, ChartData, CHART_DATA_COLUMNS, CHART_DATA_SHEET, MARKER_COLUMNS,
    MARKER_FIRST_COL, MARKER_HEADER_ROW,
};
use super::print;
use crate::deck::{Deck, EventMode, Provenance, Warning};
use crate::sim::{
    CriticalEvent, Event, EventPoint, Flight, PhaseSummary, Quantity, Run, SolutionRow,
    SOLUTION_COLUMNS, SPACE_COLUMNS,
};
use rust_xlsxwriter::{
    ColNum, Color, Format, FormatAlign, FormatBorder, Formula, RowNum, Workbook, Worksheet,
    XlsxError,
};

/// Name of the sheet with the full solution (manual §3.2).
pub const SOLUTION_SHEET: &str = "Solution";
/// Name of the sheet with the critical events and the run's summary.
pub const EVENTS_SHEET: &str = "Critical Events";
/// Name of the sheet with the phase weight/mass summary (manual Figure 12).
pub const PHASES_SHEET: &str = "Phases";
/// Evenly spaced rows kept in `Chart Data`, besides the event rows: about two points per pixel
/// of a chart's plot area, so the curves look as smooth as the full Solution's. Every kept row
/// is stored again in the cache of each chart that plots it, and compressing the package
/// dominates the save, so more rows would only make saving slower (2,000 rows: ~85 ms for the
/// manual flight; 1,000: ~60 ms).
pub const CHART_DATA_MAX_ROWS: usize = 1000;

impl Quantity {
    /// The column header, with its unit, as SKYAERO users read it.
    pub fn header(self) -> &'static str {
        match self {
            Quantity::Talo => "TALO, s",
            Quantity::Phase => "Phase",
            Quantity::Vz => "Vz, ft/s",
            Quantity::VxInertial => "Vx (inertial), ft/s",
            Quantity::VxRelative => "Vx (relative), ft/s",
            Quantity::Range => "Range, ft",
            Quantity::Mass => "Mass, sl",
            Quantity::Altitude => "Altitude, ft",
            Quantity::WindPhysical => "Wind (physical), ft/s",
            Quantity::WindFactor => "Wind correction factor F",
            Quantity::WindSimulated => "Wind (simulated), ft/s",
            Quantity::FlightPath => "Flight path angle, deg",
            Quantity::Acceleration => "Acceleration, ft/s²",
            Quantity::Thrust => "Thrust, lbf",
            Quantity::Drag => "Drag, lbf",
            Quantity::Velocity => "Velocity, ft/s",
            Quantity::Mach => "Mach",
            Quantity::DynamicPressure => "Dynamic pressure, lbf/ft²",
            Quantity::Crossrange => "Crossrange, ft (+ right)",
            Quantity::Vy => "Vy (crossrange), ft/s",
            Quantity::East => "East of launcher, ft",
            Quantity::North => "North of launcher, ft",
            Quantity::Up => "Up (above launcher), ft",
        }
    }

    /// Excel number format: four decimals for time, mass and dimensionless ratios (the manual
    /// prints TALO and masses so), two for lengths, speeds and forces.
    pub fn num_format(self) -> &'static str {
        match self {
            Quantity::Talo | Quantity::Mass | Quantity::WindFactor | Quantity::Mach => "0.0000",
            Quantity::Phase => "0",
            Quantity::FlightPath => "0.000",
            _ => "0.00",
        }
    }

    /// Column width in characters, wide enough for the numbers (headers wrap).
    fn width(self) -> f64 {
        match self {
            Quantity::Phase => 7.0,
            Quantity::Talo | Quantity::Mass | Quantity::Mach => 10.0,
            _ => 12.0,
        }
    }
}

/// How to read one value off a critical event.
type EventValue = fn(&CriticalEvent) -> f64;

/// The values SKYAERO shows at each critical event ("values at critical events", manual §3.2),
/// with the Solution column each one corresponds to (for its header and format).
const EVENT_VALUES: [(Quantity, EventValue); 7] = [
    (Quantity::Talo, |e| e.time_s),
    (Quantity::Altitude, |e| e.altitude_ft),
    (Quantity::Range, |e| e.range_ft),
    (Quantity::Velocity, |e| e.velocity_fps),
    (Quantity::Mach, |e| e.mach),
    (Quantity::FlightPath, |e| e.flight_path_deg),
    (Quantity::DynamicPressure, |e| e.dynamic_pressure_psf),
];

/// Add the output sheets of a run after whatever sheets `wb` already has (normally the Input
/// sheet): Solution (and the cross-plane run's Solution after it when both components were
/// flown), Critical Events with the predicted impact point, Phases, Chart Data with the ground
/// track (and the cross-plane run's wind), and Charts, in that order.
pub fn add_run_sheets(wb: &mut Workbook, run: &Run) -> Result<(), XlsxError> {
    let flight = run.primary();
    let styles = Styles::new();
    write_solution(wb.add_worksheet(), SOLUTION_SHEET, flight, &styles)?;
    if let Some(cross) = run.cross() {
        write_solution(
            wb.add_worksheet(),
            wind::CROSS_SOLUTION_SHEET,
            cross,
            &styles,
        )?;
    }
    write_events_sheet(wb.add_worksheet(), run, &styles)?;
    write_phases(wb.add_worksheet(), &flight.phases, &styles)?;
    let kept = chart_rows(&flight.rows, &flight.events, CHART_DATA_MAX_ROWS);
    let ws = wb.add_worksheet();
    write_chart_data(ws, flight, &kept, &styles)?;
    let extra = wind::write_chart_columns(ws, run, &kept, &styles)?;
    charts::add_charts_sheet(wb, &chart_data(flight, &kept), extra)?;
    if let Some(c) = run.model_comparison() {
        models::write_comparison(wb.add_worksheet(), c, &styles)?;
    }
    Ok(())
}

/// The few cell styles of the output sheets, built once: SKYAERO's green headers and orange
/// section titles (model §12 colours), bold titles and grey notes.
struct Styles {
    title: Format,
    section: Format,
    header: Format,
    note: Format,
    /// Long texts (warnings, notes) wrapped across the sheet.
    wrapped: Format,
    wrapped_note: Format,
}

impl Styles {
    fn new() -> Styles {
        Styles {
            title: Format::new().set_bold().set_font_size(14),
            section: Format::new()
                .set_bold()
                .set_background_color(Color::RGB(0xFC_D5B4)),
            header: Format::new()
                .set_bold()
                .set_text_wrap()
                .set_align(FormatAlign::Center)
                .set_align(FormatAlign::VerticalCenter)
                .set_background_color(Color::RGB(0xD8_E4BC))
                .set_border(FormatBorder::Thin),
            note: Format::new()
                .set_italic()
                .set_font_color(Color::RGB(0x59_5959)),
            wrapped: Format::new().set_text_wrap().set_align(FormatAlign::Top),
            wrapped_note: Format::new()
                .set_italic()
                .set_font_color(Color::RGB(0x59_5959))
                .set_text_wrap()
                .set_align(FormatAlign::Top),
        }
    }
}

/// A number format for explicitly formatted cells.
fn num(format: &str) -> Format {
    Format::new().set_num_format(format)
}

/// Write a number, or an empty cell for NaN/infinity, which Excel cannot hold. The cell takes
/// its column's format.
fn put(ws: &mut Worksheet, row: RowNum, col: ColNum, value: f64) -> Result<(), XlsxError> {
    if value.is_finite() {
        ws.write_number(row, col, value)?;
    }
    Ok(())
}

/// Like [`put`], with an explicit format (sheets whose columns change meaning between sections).
fn put_fmt(
    ws: &mut Worksheet,
    row: RowNum,
    col: ColNum,
    value: f64,
    format: &Format,
) -> Result<(), XlsxError> {
    if value.is_finite() {
        ws.write_number_with_format(row, col, value, format)?;
    }
    Ok(())
}

/// An optional value: the number, or `#N/A` as SKYAERO's Figure 12 shows a phase that does not
/// apply. Written as the formula `=NA()` (cached result `#N/A`), exactly what the workbook's
/// cells hold: Excel shows a genuine #N/A error that ISNA() recognises and charts skip, and
/// readers that do not evaluate formulas see the text `#N/A`.
fn put_or_na(
    ws: &mut Worksheet,
    row: RowNum,
    col: ColNum,
    value: Option<f64>,
    format: &Format,
) -> Result<(), XlsxError> {
    match value.filter(|v| v.is_finite()) {
        Some(v) => ws.write_number_with_format(row, col, v, format)?,
        None => ws.write_formula_with_format(
            row,
            col,
            Formula::new("=NA()").set_result("#N/A"),
            format,
        )?,
    };
    Ok(())
}

/// A header row of wrapped, unit-carrying titles starting at (`row`, `col`).
fn write_headers<'a>(
    ws: &mut Worksheet,
    row: RowNum,
    col: ColNum,
    headers: impl IntoIterator<Item = &'a str>,
    styles: &Styles,
) -> Result<(), XlsxError> {
    for (k, header) in headers.into_iter().enumerate() {
        ws.write_string_with_format(row, col + k as ColNum, header, &styles.header)?;
    }
    Ok(())
}

/// Header, column widths and formats, and one row per Solution row: the layout shared by
/// `Solution` and `Chart Data`.
fn write_table<'a>(
    ws: &mut Worksheet,
    columns: &[Quantity],
    rows: impl Iterator<Item = &'a SolutionRow>,
    styles: &Styles,
) -> Result<(), XlsxError> {
    write_headers(ws, 0, 0, columns.iter().map(|q| q.header()), styles)?;
    ws.set_row_height(0, 45)?;
    for (c, q) in columns.iter().enumerate() {
        let c = c as ColNum;
        ws.set_column_width(c, q.width())?;
        ws.set_column_format(c, &num(q.num_format()))?;
    }
    for (r, row) in rows.enumerate() {
        for (c, q) in columns.iter().enumerate() {
            put(ws, 1 + r as RowNum, c as ColNum, q.value(row))?;
        }
    }
    Ok(())
}

/// The Solution sheet (manual §3.2): every row, headers frozen along with the TALO column, and
/// the values at critical events in a small table at the far right, as SKYAERO has them.
fn write_solution(
    ws: &mut Worksheet,
    name: &str,
    flight: &Flight,
    styles: &Styles,
) -> Result<(), XlsxError> {
    ws.set_name(name)?;
    // A three-dimensional flight adds its crossrange and east/north/up columns (model §13).
    let mut columns = SOLUTION_COLUMNS.to_vec();
    if flight
        .rows
        .first()
        .is_some_and(|r| r.crossrange_ft.is_some())
    {
        columns.extend(SPACE_COLUMNS);
    }
    write_table(ws, &columns, flight.rows.iter(), styles)?;
    write_event_values(ws, columns.len() as ColNum + 1, &flight.events, styles)?;
    ws.set_freeze_panes(1, 1)?;
    let last_col = columns.len() as ColNum - 1;
    ws.set_print_area(0, 0, flight.rows.len() as RowNum, last_col)?;
    print::whole_sheet(ws, true, Some((0, 0)))?;
    Ok(())
}

/// "Values at critical events": event name, then TALO, altitude, range, velocity, Mach, flight
/// path angle and dynamic pressure, one row per event, starting at column `col`.
fn write_event_values(
    ws: &mut Worksheet,
    col: ColNum,
    events: &[CriticalEvent],
    styles: &Styles,
) -> Result<(), XlsxError> {
    let headers =
        std::iter::once("Critical event").chain(EVENT_VALUES.iter().map(|v| v.0.header()));
    write_headers(ws, 0, col, headers, styles)?;
    ws.set_column_width(col, 16)?;
    for (k, (q, _)) in EVENT_VALUES.iter().enumerate() {
        let c = col + 1 + k as ColNum;
        ws.set_column_width(c, q.width())?;
        ws.set_column_format(c, &num(q.num_format()))?;
    }
    for (r, event) in events.iter().enumerate() {
        let row = 1 + r as RowNum;
        ws.write_string(row, col, event.event.name())?;
        for (k, (_, value)) in EVENT_VALUES.iter().enumerate() {
            put(ws, row, col + 1 + k as ColNum, value(event))?;
        }
    }
    Ok(())
}

/// What an event name means, for readers who do not know the engine's names.
pub fn describe_event(event: Event) -> String {
    match event {
        Event::Ignition(n) => format!("Stage {n} ignition"),
        Event::Burnout(n) => {
            format!(
                "Stage {n} burnout: the end of its powered phase (the phase schedule, model §7)"
            )
        }
        Event::Separation(n) => {
            format!("Stage {n} separation: its structure and payload are dropped")
        }
        Event::Liftoff => {
            "Lift-off: thrust overcomes weight and the rocket moves on the rail".into()
        }
        Event::LauncherExit => {
            "Launcher exit: the simulation launcher length is travelled (model §8)".into()
        }
        Event::PreIgnitionChute => "Pre-ignition (stabilisation) parachute deploys".into(),
        Event::Apogee => "Apogee: the vertical velocity changes sign".into(),
        Event::DrogueDeploy => "Drogue parachute deploys".into(),
        Event::MainDeploy => "Main parachute deploys (the drogue stays attached)".into(),
        Event::MaxQ => "Maximum dynamic pressure of the ascent (lift-off to apogee)".into(),
        Event::MaxMach => "Maximum Mach number of the ascent (lift-off to apogee)".into(),
        Event::MaxQDescent => {
            "Maximum dynamic pressure of the flight, on the descent: above the ascent's".into()
        }
        Event::MaxMachDescent => {
            "Maximum Mach number of the flight, on the descent: above the ascent's".into()
        }
        Event::Impact => "Impact: the altitude returns to the desired impact altitude".into(),
    }
}

/// Column widths of the Critical Events sheet: event, description, phase, then the values.
const EVENTS_SHEET_WIDTHS: [f64; 10] = [16.0, 58.0, 7.0, 15.0, 15.0, 12.0, 12.0, 10.0, 12.0, 12.0];
/// First value column of the Critical Events sheet (after event, description and phase). The
/// label/value sections put their labels in column A (overflowing across the empty B and C) and
/// their values here, so every number on the sheet lines up.
const EVENTS_VALUE_COL: ColNum = 3;

/// The Critical Events sheet: a title, then sections one below the other (no frozen panes:
/// the sections have headers of their own).
fn write_events_sheet(ws: &mut Worksheet, run: &Run, styles: &Styles) -> Result<(), XlsxError> {
    let deck = run.deck();
    let flight = run.primary();
    ws.set_name(EVENTS_SHEET)?;
    for (c, w) in EVENTS_SHEET_WIDTHS.iter().enumerate() {
        ws.set_column_width(c as ColNum, *w)?;
    }
    let title = if deck.title.is_empty() {
        "SKYAERO results".to_string()
    } else {
        format!("SKYAERO results: {}", deck.title)
    };
    ws.write_string_with_format(0, 0, title, &styles.title)?;
    write_wrapped(
        ws,
        1,
        event_mode_note(flight.event_mode),
        &styles.wrapped_note,
    )?;
    let mut row = write_events_table(ws, 3, &flight.events, styles)?;
    row = write_apogee_impact(ws, row + 1, &flight.apogee, &flight.impact, styles)?;
    row = wind::write_impact_point(ws, row + 1, run, styles)?;
    row = write_coriolis(ws, row + 1, flight, styles)?;
    row = write_derived(ws, row + 1, run.prepared().provenance(), flight, styles)?;
    row = write_stages(ws, row + 1, deck, flight, styles)?;
    row = boosters::write_boosters(ws, row, run, styles)?;
    write_warnings(ws, row + 1, run.warnings(), styles)?;
    print::whole_sheet(ws, true, None)?;
    Ok(())
}

/// How the events were timed (model §7), so the reader knows how to compare with a VBA run.
fn event_mode_note(mode: EventMode) -> &'static str {
    match mode {
        EventMode::Precise => {
            "Events timed precisely: organic events on their times, adaptive events (launcher \
             exit, apogee, impact) root-found inside the step (model §7)."
        }
        EventMode::VbaCompatible => {
            "Events timed as SKYAERO's VBA does: at the end of the step, with the slides' apogee \
             and impact estimates (model §7)."
        }
    }
}

/// A long text across the Critical Events sheet's columns, wrapped, its row as tall as its
/// lines (Excel does not grow merged rows by itself).
fn write_wrapped(
    ws: &mut Worksheet,
    row: RowNum,
    text: &str,
    format: &Format,
) -> Result<(), XlsxError> {
    let last = EVENTS_SHEET_WIDTHS.len() as ColNum - 1;
    // Characters per line: the columns' width in characters; proportional text is narrower
    // than the digit widths that count, so this errs towards a spare line.
    let per_line: f64 = EVENTS_SHEET_WIDTHS.iter().sum::<f64>() * 0.95;
    let lines = (text.chars().count() as f64 / per_line).ceil().max(1.0);
    ws.merge_range(row, 0, row, last, text, format)?;
    ws.set_row_height(row, 15.0 * lines)?;
    Ok(())
}

/// A section title in SKYAERO's orange, across the sheet's used columns.
fn write_section(
    ws: &mut Worksheet,
    row: RowNum,
    title: &str,
    styles: &Styles,
) -> Result<(), XlsxError> {
    let last = EVENTS_SHEET_WIDTHS.len() as ColNum - 1;
    ws.merge_range(row, 0, row, last, title, &styles.section)?;
    Ok(())
}

/// One row per critical event: name, description, phase and the state at the event.
fn write_events_table(
    ws: &mut Worksheet,
    row: RowNum,
    events: &[CriticalEvent],
    styles: &Styles,
) -> Result<RowNum, XlsxError> {
    write_section(ws, row, "Critical events", styles)?;
    let headers = ["Event", "Description", "Phase"]
        .into_iter()
        .chain(EVENT_VALUES.iter().map(|v| v.0.header()));
    write_headers(ws, row + 1, 0, headers, styles)?;
    ws.set_row_height(row + 1, 45)?;
    let formats: Vec<Format> = EVENT_VALUES.iter().map(|v| num(v.0.num_format())).collect();
    let phase_format = num(Quantity::Phase.num_format());
    let mut r = row + 2;
    for event in events {
        ws.write_string(r, 0, event.event.name())?;
        ws.write_string(r, 1, describe_event(event.event))?;
        ws.write_number_with_format(r, 2, f64::from(event.phase), &phase_format)?;
        for (k, ((_, value), format)) in EVENT_VALUES.iter().zip(&formats).enumerate() {
            put_fmt(ws, r, EVENTS_VALUE_COL + k as ColNum, value(event), format)?;
        }
        r += 1;
    }
    Ok(r)
}

/// Apogee and impact as the run reports them (in VBA-compatible mode, the slides' estimates,
/// model §7); empty cells if the flight never got there.
fn write_apogee_impact(
    ws: &mut Worksheet,
    row: RowNum,
    apogee: &EventPoint,
    impact: &EventPoint,
    styles: &Styles,
) -> Result<RowNum, XlsxError> {
    write_section(ws, row, "Apogee and impact", styles)?;
    let columns = [
        Quantity::Talo,
        Quantity::Altitude,
        Quantity::Range,
        Quantity::Velocity,
    ];
    let headers = ["Point", "Description", ""]
        .into_iter()
        .chain(columns.iter().map(|q| q.header()));
    write_headers(ws, row + 1, 0, headers, styles)?;
    ws.set_row_height(row + 1, 30)?;
    let formats: Vec<Format> = columns.iter().map(|q| num(q.num_format())).collect();
    let points = [
        ("Apogee", "Highest point of the trajectory", apogee),
        ("Impact", "Return to the desired impact altitude", impact),
    ];
    for (k, (name, description, p)) in points.iter().enumerate() {
        let r = row + 2 + k as RowNum;
        ws.write_string(r, 0, *name)?;
        ws.write_string(r, 1, *description)?;
        let values = [p.time_s, p.altitude_ft, p.range_ft, p.velocity_fps];
        for (c, (v, format)) in values.iter().zip(&formats).enumerate() {
            put_fmt(ws, r, EVENTS_VALUE_COL + c as ColNum, *v, format)?;
        }
    }
    Ok(row + 2 + points.len() as RowNum)
}

/// Rows of a label/value section: a label with its unit, the value and its format.
type LabelledValues<'a> = [(&'a str, f64, &'a str)];

/// A label/value section: header, then one row per value (labels in A, values in D).
fn write_labelled(
    ws: &mut Worksheet,
    row: RowNum,
    values: &LabelledValues,
    styles: &Styles,
) -> Result<RowNum, XlsxError> {
    write_headers(ws, row, 0, ["Quantity"], styles)?;
    write_headers(ws, row, EVENTS_VALUE_COL, ["Value"], styles)?;
    for (k, (label, value, format)) in values.iter().enumerate() {
        let r = row + 1 + k as RowNum;
        ws.write_string(r, 0, *label)?;
        put_fmt(ws, r, EVENTS_VALUE_COL, *value, &num(format))?;
    }
    Ok(row + 1 + values.len() as RowNum)
}

/// The off-line Coriolis corrections (model §10), with the note that they are not in the
/// Solution: SKYAERO computes them after the run, for a drag-free parabola (slide S38).
fn write_coriolis(
    ws: &mut Worksheet,
    row: RowNum,
    flight: &Flight,
    styles: &Styles,
) -> Result<RowNum, XlsxError> {
    write_section(ws, row, "Coriolis corrections (off line)", styles)?;
    let c = &flight.coriolis;
    let values = [
        (
            "Apogee altitude change ΔH, ft",
            c.apogee_altitude_change_ft,
            "0.00",
        ),
        ("Impact time change Δt, s", c.impact_time_change_s, "0.0000"),
        (
            "Northward impact change ΔN, ft",
            c.impact_north_change_ft,
            "0.00",
        ),
        (
            "Eastward impact change ΔE, ft",
            c.impact_east_change_ft,
            "0.00",
        ),
    ];
    let next = write_labelled(ws, row + 1, &values, styles)?;
    write_wrapped(
        ws,
        next,
        "Off-line corrections (model §10, slide S38): a regular perturbation of a drag-free \
         parabola through this apogee and impact, kept for comparison with SKYAERO. They are not \
         applied: the predicted impact point applies the correction integrated along the flight.",
        &styles.wrapped_note,
    )?;
    Ok(next + 1)
}

/// The computed (white) cells of the Input sheet with their units, and the value the input
/// workbook carried where it had one (differences are also in the warnings, model §12).
fn write_derived(
    ws: &mut Worksheet,
    row: RowNum,
    carried: &Provenance,
    flight: &Flight,
    styles: &Styles,
) -> Result<RowNum, XlsxError> {
    write_section(
        ws,
        row,
        "Derived constants (the Input sheet's white cells)",
        styles,
    )?;
    let values: Vec<(&str, f64, &str, &str)> = flight
        .derived
        .entries()
        .into_iter()
        .map(|(key, value)| {
            let (label, format) = derived_label(key);
            (label, value, format, key)
        })
        .collect();
    let labelled: Vec<(&str, f64, &str)> = values.iter().map(|v| (v.0, v.1, v.2)).collect();
    let next = write_labelled(ws, row + 1, &labelled, styles)?;
    write_headers(
        ws,
        row + 1,
        EVENTS_VALUE_COL + 1,
        ["Input workbook value"],
        styles,
    )?;
    ws.set_row_height(row + 1, 30)?;
    for (k, (_, _, format, key)) in values.iter().enumerate() {
        if let Some(&theirs) = carried.cached.get(*key) {
            put_fmt(
                ws,
                row + 2 + k as RowNum,
                EVENTS_VALUE_COL + 1,
                theirs,
                &num(format),
            )?;
        }
    }
    Ok(next)
}

/// The Critical Events sheet's label and number format of a white cell (keys of
/// [`Derived::entries`](crate::sim::Derived::entries)).
fn derived_label(key: &str) -> (&'static str, &'static str) {
    match key {
        "sea_level_temperature_r" => ("Sea Level Temperature, deg R", "0.0000"),
        "tropopause_altitude_ft" => ("Tropopause Altitude, ft", "0.000"),
        "tropopause_temperature_r" => ("Tropopause Temperature, deg R", "0.0000"),
        "tropopause_pressure_psf" => ("Tropopause Pressure, lbf/ft²", "0.0000"),
        "sea_level_density_slug_ft3" => ("Sea Level Density, sl/ft³", "0.0000000"),
        "launch_site_g_fps2" => ("Launch Site g, ft/s²", "0.0000"),
        "launch_site_earth_radius_ft" => ("Launch Site Earth Radius, ft", "#,##0.000"),
        "pitch_yaw_wavenumber_rad_per_ft" => ("Pitch/Yaw Wavenumber, rad/ft", "0.000000"),
        "simulation_launcher_length_ft" => ("Simulation Launcher Length, ft", "0.0000"),
        _ => ("", "0.0000"),
    }
}

/// Per-stage computed cells under the thrust table (Figure 10).
fn write_stages(
    ws: &mut Worksheet,
    row: RowNum,
    deck: &Deck,
    flight: &Flight,
    styles: &Styles,
) -> Result<RowNum, XlsxError> {
    write_section(ws, row, "Stages", styles)?;
    write_headers(ws, row + 1, 0, ["Stage", "Motor"], styles)?;
    // The impulse is always the vacuum one (Tvac = T_SL + p0·A_e, model §5), whatever the
    // table holds: the label says so, since `convert` reports the table's own integral.
    let headers = [
        "Total vacuum impulse, lbf·s",
        "Vacuum Isp, s",
        "Burn time, s",
    ];
    write_headers(ws, row + 1, EVENTS_VALUE_COL, headers, styles)?;
    ws.set_row_height(row + 1, 30)?;
    let formats = [num("0.00"), num("0.00"), num("0.000")];
    let stage_format = num("0").set_align(FormatAlign::Center);
    let mut r = row + 2;
    for s in &flight.stages {
        ws.write_number_with_format(r, 0, s.stage as f64, &stage_format)?;
        let motor = deck.stage(s.stage).map_or("", |st| st.motor_name.as_str());
        ws.write_string(r, 1, motor)?;
        let values = [s.total_impulse_lbf_s, s.vacuum_isp_s, s.burn_time_s];
        for (k, (v, format)) in values.iter().zip(&formats).enumerate() {
            put_fmt(ws, r, EVENTS_VALUE_COL + k as ColNum, *v, format)?;
        }
        r += 1;
    }
    Ok(r)
}

/// Everything the user should know about the run, one warning a row.
fn write_warnings(
    ws: &mut Worksheet,
    row: RowNum,
    warnings: &[Warning],
    styles: &Styles,
) -> Result<RowNum, XlsxError> {
    write_section(ws, row, "Warnings", styles)?;
    if warnings.is_empty() {
        ws.write_string_with_format(row + 1, 0, "None.", &styles.note)?;
        return Ok(row + 2);
    }
    for (k, w) in warnings.iter().enumerate() {
        write_wrapped(ws, row + 1 + k as RowNum, &w.message, &styles.wrapped)?;
    }
    Ok(row + 1 + warnings.len() as RowNum)
}

/// Header row of the Phases sheet (below its title and note).
const PHASES_HEADER_ROW: RowNum = 3;

/// The Phases sheet: manual Figure 12 (weight and mass at the start and end of each phase, #N/A
/// where a phase does not apply) plus when each phase was actually flown.
fn write_phases(
    ws: &mut Worksheet,
    phases: &[PhaseSummary],
    styles: &Styles,
) -> Result<(), XlsxError> {
    ws.set_name(PHASES_SHEET)?;
    ws.write_string_with_format(
        0,
        0,
        "Phases weight and mass data (manual Figure 12)",
        &styles.title,
    )?;
    ws.write_string_with_format(
        1,
        0,
        "#N/A (an =NA() cell, as in SKYAERO): the phase is disabled or not flown.",
        &styles.note,
    )?;
    let headers = [
        "Phase",
        "Phase name",
        "Enabled",
        "Initial weight, lb",
        "Initial mass, sl",
        "Final weight, lb",
        "Start TALO, s",
        "End TALO, s",
    ];
    write_headers(ws, PHASES_HEADER_ROW, 0, headers, styles)?;
    ws.set_row_height(PHASES_HEADER_ROW, 30)?;
    for (c, w) in [7.0, 44.0, 9.0, 11.0, 11.0, 11.0, 11.0, 11.0]
        .iter()
        .enumerate()
    {
        ws.set_column_width(c as ColNum, *w)?;
    }
    let (whole, weight, mass, time) = (num("0"), num("0.0000"), num("0.0000"), num("0.0000"));
    // Excel shows booleans as TRUE/FALSE whatever the format; the format makes LibreOffice,
    // which stores them as numbers, show the same instead of 1/0.
    let centred = num("\"TRUE\";\"TRUE\";\"FALSE\"").set_align(FormatAlign::Center);
    for (k, p) in phases.iter().enumerate() {
        let r = PHASES_HEADER_ROW + 1 + k as RowNum;
        ws.write_number_with_format(r, 0, f64::from(p.number), &whole)?;
        ws.write_string(r, 1, p.name)?;
        ws.write_boolean_with_format(r, 2, p.enabled, &centred)?;
        put_or_na(ws, r, 3, p.initial_weight_lb, &weight)?;
        put_or_na(ws, r, 4, p.initial_mass_slug, &mass)?;
        put_or_na(ws, r, 5, p.final_weight_lb, &weight)?;
        put_or_na(ws, r, 6, p.start_s, &time)?;
        put_or_na(ws, r, 7, p.end_s, &time)?;
    }
    ws.set_freeze_panes(PHASES_HEADER_ROW + 1, 0)?;
    print::whole_sheet(ws, true, Some((PHASES_HEADER_ROW, PHASES_HEADER_ROW)))?;
    Ok(())
}

/// The Chart Data sheet: the rows `kept` of the Solution, in the columns the charts read.
fn write_chart_data(
    ws: &mut Worksheet,
    flight: &Flight,
    kept: &[usize],
    styles: &Styles,
) -> Result<(), XlsxError> {
    ws.set_name(CHART_DATA_SHEET)?;
    let rows = kept.iter().filter_map(|&i| flight.rows.get(i));
    write_table(ws, &CHART_DATA_COLUMNS, rows, styles)?;
    let note = format!(
        "{} of the {} Solution rows: every event row, the first and the last, evenly spaced \
         rows otherwise. The Charts sheet plots these columns.",
        kept.len(),
        flight.rows.len()
    );
    ws.write_string_with_format(
        0,
        CHART_DATA_COLUMNS.len() as ColNum + 1,
        note,
        &styles.note,
    )?;
    write_markers(ws, &flight.events, styles)?;
    ws.set_freeze_panes(1, 1)?;
    ws.set_print_area(
        0,
        0,
        kept.len() as RowNum,
        CHART_DATA_COLUMNS.len() as ColNum - 1,
    )?;
    print::whole_sheet(ws, true, Some((0, 0)))?;
    Ok(())
}

/// The event-marker table the altitude and velocity charts plot: one row per marked event.
fn write_markers(
    ws: &mut Worksheet,
    events: &[CriticalEvent],
    styles: &Styles,
) -> Result<(), XlsxError> {
    let headers = std::iter::once("Event marker").chain(MARKER_COLUMNS.iter().map(|q| q.header()));
    write_headers(ws, MARKER_HEADER_ROW, MARKER_FIRST_COL, headers, styles)?;
    ws.set_column_width(MARKER_FIRST_COL, 18)?;
    let marked = events.iter().filter(|e| is_marked(e.event));
    for (r, e) in marked.enumerate() {
        let row = MARKER_HEADER_ROW + 1 + r as RowNum;
        ws.write_string(row, MARKER_FIRST_COL, e.event.name())?;
        let values = [e.time_s, e.altitude_ft, e.range_ft, e.velocity_fps];
        for (k, (q, v)) in MARKER_COLUMNS.iter().zip(values).enumerate() {
            let c = MARKER_FIRST_COL + 1 + k as ColNum;
            put_fmt(ws, row, c, v, &num(q.num_format()))?;
        }
    }
    Ok(())
}

/// Indices of the Solution rows kept for the charts, ascending: all of them when there are at
/// most `max_rows`; otherwise `max_rows` evenly spaced rows (the first and the last among them)
/// plus every row at an event time (or nearest to it), so that peaks, deployments and phase
/// boundaries survive the thinning. Rows are in time order, as the engine produces them.
pub fn chart_rows(rows: &[SolutionRow], events: &[CriticalEvent], max_rows: usize) -> Vec<usize> {
    let n = rows.len();
    let max_rows = max_rows.max(2);
    if n <= max_rows {
        return (0..n).collect();
    }
    let mut kept: Vec<usize> = (0..max_rows)
        .map(|k| k * (n - 1) / (max_rows - 1))
        .collect();
    for event in events.iter().filter(|e| e.time_s.is_finite()) {
        kept.extend(rows_at(rows, event.time_s));
    }
    kept.sort_unstable();
    kept.dedup();
    kept
}

/// The rows at the time nearest to `t`: more than one where a phase ends and the next begins at
/// the same TALO.
fn rows_at(rows: &[SolutionRow], t: f64) -> std::ops::Range<usize> {
    let after = rows.partition_point(|r| r.talo_s < t);
    let nearest = match (after.checked_sub(1), rows.get(after)) {
        (Some(before), Some(r)) if t - rows[before].talo_s < r.talo_s - t => before,
        (Some(before), None) => before,
        _ => after,
    };
    let time = rows[nearest].talo_s;
    let first = rows.partition_point(|r| r.talo_s < time);
    let end = rows.partition_point(|r| r.talo_s <= time);
    first..end
}

/// Where the charts find their data: the Chart Data rows, how many of them are the ascent, and
/// the times the time axes end at.
fn chart_data(flight: &Flight, kept: &[usize]) -> ChartData {
    let talo = |i: &usize| flight.rows.get(*i).map_or(f64::NAN, |r| r.talo_s);
    let apogee = flight.apogee.time_s;
    let ascent = if apogee.is_finite() {
        kept.iter().filter(|i| talo(i) <= apogee).count()
    } else {
        kept.len()
    };
    let end_time_s = kept.last().map_or(f64::NAN, talo);
    ChartData {
        rows: kept.len() as RowNum,
        ascent_rows: ascent as RowNum,
        end_time_s,
        apogee_time_s: if apogee.is_finite() {
            apogee
        } else {
            end_time_s
        },
        has_wind: flight.rows.iter().any(|r| r.wind_physical_fps != 0.0),
        q_beyond_ascent: flight.event("max_q_descent").is_some(),
        markers: flight
            .events
            .iter()
            .map(|e| e.event)
            .filter(|&e| is_marked(e))
            .collect(),
    }
}

#[cfg(test)]
mod tests;
