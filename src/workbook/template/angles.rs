//! The "launcher angles" sheet (manual Figure 15, model §11) and `skyaero angles`' closed-loop
//! refinement below it.

use super::cells::{class_format, value_format, CellValue};
use crate::layout::{CellRef, Class, Layout};
use crate::physics::launcher_angles::bearing_deg;
use crate::sim::{AnglesSolution, LauncherAnglesInput, Prepared};
use rust_xlsxwriter::{Format, Formula, Worksheet, XlsxError};

/// The header of the trajectory azimuth the angles were solved along (the sheet's own cell).
const TRAJECTORY_AZIMUTH: &str = "Trajectory azimuth aimed along, ° clockwise from north";

/// The header of the launcher's azimuth: a true bearing, not an offset from the trajectory's.
const LAUNCHER_AZIMUTH: &str = "True launcher azimuth, ° clockwise from north (absolute)";

/// The "launcher angles" sheet (manual Figure 15, model §11): the inputs in light blue, the
/// settings as formulas with `launcher_angles`' values cached. The template shows the manual's
/// example, its launcher azimuth the Input sheet's trajectory azimuth plus the tilt's
/// direction; `skyaero angles` the tables it flew and its closed-loop refinement below them,
/// every azimuth a true bearing in [0, 360) and the trajectory azimuth a cell of the sheet.
pub(super) fn write_launcher_angles(
    ws: &mut Worksheet,
    l: &Layout,
    prepared: &Prepared,
    sheet: &LauncherAnglesInput,
    refinement: Option<&AnglesSolution>,
) -> Result<(), XlsxError> {
    let la = &l.launcher_angles;
    for (c, w) in (0u16..).zip(&la.widths) {
        ws.set_column_width(c, *w)?;
    }
    ws.write_string_with_format(0, 0, &la.title, &class_format(l, Class::Title))?;
    let guidance = match refinement {
        None => la.guidance.clone(),
        Some(_) => "Flown by skyaero angles (manual §3.3): D_c at QE = 90° with the cross wind, \
                    the zero-wind and in-plane-wind sweeps, then the closed-loop refinement \
                    below (both wind components and Coriolis applied). Every azimuth is a true \
                    bearing, 0–360° clockwise from north; the launcher's is absolute (the \
                    trajectory azimuth plus the tilt's direction, already added), and the Input \
                    sheet holds the deck at the launcher's setting."
            .to_string(),
    };
    // The guidance is a paragraph: wrapped across the sheet's columns, its row tall enough.
    let last = la.widths.len().saturating_sub(1) as u16;
    let per_line: f64 = la.widths.iter().sum::<f64>() * 0.95;
    let lines = (guidance.chars().count() as f64 / per_line).ceil().max(1.0);
    let wrapped = class_format(l, Class::Guidance).set_text_wrap();
    ws.merge_range(1, 0, 1, last, &guidance, &wrapped)?;
    ws.set_row_height(1, 15.0 * lines)?;
    // As `skyaero angles` writes it, the Input sheet holds the deck at the launcher's setting,
    // so its azimuth is the launcher's, not the trajectory's: the sheet carries the trajectory
    // azimuth it aimed along in a cell of its own, and says which azimuth is which.
    let mut cross_groups = la.cross_groups.clone();
    let mut cross_headers = la.cross_headers.clone();
    let mut in_plane_headers = la.in_plane_headers.clone();
    if refinement.is_some() {
        cross_groups.push("from the deck".to_string());
        cross_headers.push(TRAJECTORY_AZIMUTH.to_string());
        if let Some(last) = in_plane_headers.last_mut() {
            *last = LAUNCHER_AZIMUTH.to_string();
        }
        let widest = la.widths.iter().copied().fold(0.0, f64::max);
        ws.set_column_width(la.widths.len() as u16, widest)?;
    }
    write_headers(ws, l, la.cross_at, &cross_groups, &cross_headers)?;
    // The in-plane table goes below the zero-wind table, however long the sweep.
    let below = la.cross_at.row + 1 + sheet.zero_wind.len() as u32 + 2;
    let in_plane_at = CellRef {
        row: la.in_plane_at.row.max(below),
        col: la.in_plane_at.col,
    };
    write_headers(ws, l, in_plane_at, &la.in_plane_groups, &in_plane_headers)?;
    // Ranges to a tenth of a foot and tilts to the thousandth of a degree, as the manual
    // prints them (Figure 15); the cells keep the full values.
    let input = value_format(l, Class::Input, Some("0.0"));
    let tilt = value_format(l, Class::Input, Some("0.0##"));
    let computed = value_format(l, Class::Computed, Some("0.000000000"));
    let c0 = la.cross_at.down(1);
    ws.write_number_with_format(c0.row, c0.col, sheet.cross_displacement_ft, &input)?;
    ws.write_number_with_format(c0.row, c0.col + 3, sheet.desired_in_plane_ft, &input)?;
    ws.write_number_with_format(c0.row, c0.col + 4, sheet.desired_cross_plane_ft, &input)?;
    write_pairs(ws, c0.right(1), &sheet.zero_wind, (&input, &tilt))?;
    let i0 = in_plane_at.down(1);
    write_pairs(ws, i0, &sheet.in_plane_wind, (&input, &tilt))?;
    // `skyaero angles` solved about the trajectory azimuth its sheet carries; the prepared
    // deck it writes flies the launcher's setting, whose azimuth would count the tilt twice.
    let a = match refinement {
        Some(r) => r.manual,
        None => prepared.launcher_angles(sheet.clone()),
    };
    let zero_range = column_range(c0.right(1), sheet.zero_wind.len());
    let zero_tilt = column_range(c0.right(2), sheet.zero_wind.len());
    let wind_range = column_range(i0, sheet.in_plane_wind.len());
    let wind_tilt = column_range(i0.right(1), sheet.in_plane_wind.len());
    let excess = format!("({}-{})", c0, c0.right(4));
    let x = format!("ABS{excess}");
    let tc = c0.right(5);
    let ti = i0.right(2);
    let trajectory_az = c0.right(6);
    let az = match refinement {
        Some(_) => {
            let f = value_format(l, Class::Input, Some("0.0###"));
            ws.write_number_with_format(
                trajectory_az.row,
                trajectory_az.col,
                bearing_deg(sheet.azimuth_deg),
                &f,
            )?;
            trajectory_az.to_string()
        }
        None => l.row("initial.azimuth_deg").map_or_else(
            || "0".to_string(),
            |r| format!("'{}'!{}", l.sheet, r.value_at()),
        ),
    };
    let cells = [
        (
            tc,
            format!(
                "-SIGN{excess}*{}",
                interpolation(&x, &zero_range, &zero_tilt)
            ),
            a.cross_tilt_deg,
        ),
        (
            ti,
            interpolation(&c0.right(3).to_string(), &wind_range, &wind_tilt),
            a.in_plane_tilt_deg,
        ),
        (
            i0.right(3),
            format!("SQRT({tc}^2+{ti}^2)"),
            a.total_tilt_deg,
        ),
        (
            i0.right(4),
            format!("90-{}", i0.right(3)),
            a.quadrant_elevation_deg,
        ),
        match refinement {
            // A true bearing, 0–360° clockwise from north.
            Some(_) => (
                i0.right(5),
                format!("MOD({az}+DEGREES(ATAN2({ti},{tc})),360)"),
                bearing_deg(a.launcher_azimuth_deg),
            ),
            None => (
                i0.right(5),
                format!("{az}+DEGREES(ATAN2({ti},{tc}))"),
                a.launcher_azimuth_deg,
            ),
        },
    ];
    for (at, formula, value) in cells {
        let f = Formula::new(formula).set_result(CellValue::Number(value).as_result());
        ws.write_formula_with_format(at.row, at.col, f, &computed)?;
    }
    if let Some(r) = refinement {
        let at = i0.down(sheet.in_plane_wind.len() as u32 + 2);
        write_refinement(ws, l, at, r)?;
    }
    Ok(())
}

/// The closed-loop refinement: one row per flight at a setting, the sheet's own first.
fn write_refinement(
    ws: &mut Worksheet,
    l: &Layout,
    at: CellRef,
    r: &AnglesSolution,
) -> Result<(), XlsxError> {
    let groups = [
        "Closed loop (skyaero)".to_string(),
        String::new(),
        String::new(),
        "achieved, both winds + Coriolis".to_string(),
        String::new(),
        String::new(),
    ];
    let headers = [
        "Flight".to_string(),
        "QE, deg".to_string(),
        LAUNCHER_AZIMUTH.to_string(),
        "Achieved In-Plane Impact Point Component, ft".to_string(),
        "Achieved Cross-Plane Impact Point Component, ft".to_string(),
        "Miss Distance, ft".to_string(),
    ];
    write_headers(ws, l, at, &groups, &headers)?;
    // The azimuth's header wraps to five lines in its narrow column.
    ws.set_row_height(at.row, 75.0)?;
    let computed = value_format(l, Class::Computed, Some("0.000000"));
    let whole = value_format(l, Class::Computed, Some("0"));
    let ft = value_format(l, Class::Computed, Some("0.00"));
    for (k, it) in (1u32..).zip(&r.iterations) {
        let row = at.row + k;
        ws.write_number_with_format(row, at.col, it.iteration as f64, &whole)?;
        ws.write_number_with_format(row, at.col + 1, it.qe_deg, &computed)?;
        let az = bearing_deg(it.launcher_azimuth_deg);
        ws.write_number_with_format(row, at.col + 2, az, &computed)?;
        ws.write_number_with_format(row, at.col + 3, it.achieved_downrange_ft, &ft)?;
        ws.write_number_with_format(row, at.col + 4, it.achieved_crossrange_ft, &ft)?;
        ws.write_number_with_format(row, at.col + 5, it.miss_ft, &ft)?;
    }
    let last = r.last();
    let note_row = at.row + r.iterations.len() as u32 + 2;
    ws.write_string_with_format(
        note_row,
        at.col,
        format!(
            "Flight 0 is the sheet's setting above; each later flight corrects QE and azimuth by \
             a Newton step on the tilt. Set the launcher to QE {:.4}° and true azimuth {:.4}° \
             clockwise from north: the impact is {:.1} ft from the target.",
            last.qe_deg,
            bearing_deg(last.launcher_azimuth_deg),
            last.miss_ft
        ),
        &class_format(l, Class::Guidance),
    )?;
    Ok(())
}

/// Group labels above a header row, and the headers.
fn write_headers(
    ws: &mut Worksheet,
    l: &Layout,
    at: CellRef,
    groups: &[String],
    headers: &[String],
) -> Result<(), XlsxError> {
    let title = class_format(l, Class::Title);
    let header = class_format(l, Class::Header);
    for (k, g) in (0u16..).zip(groups) {
        if !g.is_empty() && at.row > 0 {
            ws.write_string_with_format(at.row - 1, at.col + k, g, &title)?;
        }
    }
    for (k, h) in (0u16..).zip(headers) {
        ws.write_string_with_format(at.row, at.col + k, h, &header)?;
    }
    ws.set_row_height(at.row, l.launcher_angles.header_height)?;
    Ok(())
}

/// (range, tilt) pairs down two columns from `at`.
fn write_pairs(
    ws: &mut Worksheet,
    at: CellRef,
    pairs: &[(f64, f64)],
    (range_fmt, tilt_fmt): (&Format, &Format),
) -> Result<(), XlsxError> {
    for (k, (range, tilt)) in (0u32..).zip(pairs) {
        ws.write_number_with_format(at.row + k, at.col, *range, range_fmt)?;
        ws.write_number_with_format(at.row + k, at.col + 1, *tilt, tilt_fmt)?;
    }
    Ok(())
}

/// "B5:B9": `n` cells down from `at`.
fn column_range(at: CellRef, n: usize) -> String {
    let last = at.down(u32::try_from(n.saturating_sub(1)).unwrap_or(0));
    format!("{at}:{last}")
}

/// Linear interpolation of `ys` at `x` in ascending `xs`, clamped at the ends, as
/// `interpolate_clamped` does (model §11).
fn interpolation(x: &str, xs: &str, ys: &str) -> String {
    let seg = format!("MATCH({x},{xs},1)-1");
    format!(
        "IF({x}<=INDEX({xs},1),INDEX({ys},1),IF({x}>=INDEX({xs},ROWS({xs})),INDEX({ys},ROWS({ys})),\
         FORECAST({x},OFFSET(INDEX({ys},1),{seg},0,2),OFFSET(INDEX({xs},1),{seg},0,2))))"
    )
}
