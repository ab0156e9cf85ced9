//! Drag tables from CSV: plain Mach–Cd tables, RASAero II's aerodynamics export and
//! OpenRocket's simulation export, told apart by their headers.

use std::collections::BTreeMap;

use super::drag::{to_points, CdKind, DragCurve, DragOptions, SourceCd, SourceRow};
use super::error::ConvertError;
use super::table::{Row, Table};
use crate::label::squash_name;

/// Width of the Mach bins an OpenRocket time series is averaged into.
const MACH_BIN: f64 = 0.01;

/// Reads a drag table from delimited text; `source` names the file in errors.
///
/// Recognised layouts (delimiter comma, semicolon or tab; header cells compared without case,
/// blanks, punctuation or bracketed units):
///
/// - **Plain**: `Mach,Cd` or `Mach,Cd,Cp_base`, with or without a header (`Mach`/`Mach number`;
///   `Cd`/`CD`/`Drag coefficient`, or `CD Power-On`/`CD Power-Off`; `Cp_base`/`Base pressure
///   coefficient`). Mach must not decrease from line to line; a repeated Mach keeps its first
///   row (with a warning if the Cd differs).
/// - **RASAero II export**: a header with `Mach`, `Alpha`, `CD Power-Off`, `CD Power-On` and
///   more columns. Only rows at Alpha = 0 are read. With both power-on and power-off columns,
///   Cd is the power-on column and Cp_base = (Cd_off − Cd_on)·S_ref/A_e, which needs
///   [`DragOptions::geometry`]. Rows are sorted by Mach; a repeated Mach keeps its first row.
/// - **OpenRocket export**: `#` comment lines, the last of which before the data with a Mach
///   column is the header (`# Time (s),…,Mach number (​),…,Drag coefficient (​),…`), or any
///   header with a `Time` column. Rows with an empty or `NaN` Mach or Cd are skipped; with an
///   `Altitude` column, rows after apogee are dropped (descent under parachutes says nothing
///   about the vehicle's drag). The rest are averaged in Mach bins 0.01 wide, each giving the
///   mean Mach and mean Cd of its rows, because a time series passes through nearly equal Mach
///   numbers many times. The series mixes burning and coasting rows in the same bins; its one
///   Cd column is read as [`DragOptions::kind`] says.
///
/// Any other header with a Mach and a Cd column is read like a RASAero export without Alpha.
/// A Cd column that does not name its kind is of [`DragOptions::kind`]. Negative Mach or Cd,
/// non-numeric fields, rows of the wrong width and tables without data are errors naming the
/// line.
pub fn parse_drag_csv(
    text: &str,
    source: &str,
    options: &DragOptions,
) -> Result<DragCurve, ConvertError> {
    let table = Table::read(text, source)?;
    let (layout, data) = Layout::find(&table)?;
    let mut rows = Vec::new();
    let mut apogee: Option<(f64, usize)> = None;
    for row in data {
        if row.fields.len() != layout.width {
            return Err(ConvertError::syntax(
                source,
                Some(row.line),
                format!(
                    "expected {} fields ({}), found {}",
                    layout.width,
                    layout.describe(),
                    row.fields.len()
                ),
            ));
        }
        if layout.format == Format::TimeSeries {
            if let Some(index) = layout.altitude {
                if let Some(altitude) = table.optional_number(row, index, "altitude")? {
                    if apogee.is_none_or(|(highest, _)| altitude > highest) {
                        apogee = Some((altitude, row.line));
                    }
                }
            }
        }
        if let Some(sample) = layout.read_row(&table, row)? {
            rows.push(sample);
        }
    }
    let mut warnings = Vec::new();
    let rows = match layout.format {
        Format::Plain => in_file_order(rows, source, &mut warnings)?,
        Format::Export => sorted(rows, &mut warnings),
        Format::TimeSeries => {
            let last_line = apogee.map_or(usize::MAX, |(_, line)| line);
            binned(rows.into_iter().filter(|r| r.line <= last_line))
        }
    };
    if rows.is_empty() {
        let hint = if layout.alpha.is_some() {
            " (only rows at Alpha = 0 are read)"
        } else {
            ""
        };
        return Err(ConvertError::value(
            source,
            layout.header_line,
            format!("no drag data: expected rows of Mach and Cd{hint}"),
        ));
    }
    Ok(DragCurve {
        points: to_points(&rows, options, source)?,
        warnings,
    })
}

/// The kinds of table, which differ in how their rows are ordered and de-duplicated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    /// A hand-made table: its order is checked, not repaired.
    Plain,
    /// A tool's table with more columns than SKYAERO needs: sorted.
    Export,
    /// A simulation's time history: binned by Mach.
    TimeSeries,
}

/// The Cd columns of a layout.
#[derive(Debug, Clone, Copy)]
enum CdColumns {
    Single(usize, Option<CdKind>),
    Pair { on: usize, off: usize },
}

/// Which field holds what.
#[derive(Debug, Clone, Copy)]
struct Layout {
    format: Format,
    header_line: Option<usize>,
    width: usize,
    mach: usize,
    cd: CdColumns,
    cp_base: Option<usize>,
    alpha: Option<usize>,
    altitude: Option<usize>,
}

impl Layout {
    /// The layout of `table` and the rows holding its data.
    fn find<'t>(table: &'t Table) -> Result<(Self, &'t [Row]), ConvertError> {
        let source = table.source();
        let Some(first) = table.rows.first() else {
            return Err(ConvertError::value(
                source,
                table.leading_comments.last().map(|c| c.line),
                "no drag data: expected rows of Mach and Cd",
            ));
        };
        if !table.starts_with_number(first) {
            let layout = Self::from_header(first, false, source)?;
            return Ok((layout, table.rows.get(1..).unwrap_or_default()));
        }
        let comment_header = table
            .leading_comments
            .iter()
            .rev()
            .find(|c| c.fields.iter().any(|f| is_mach(&squash_name(f))));
        if let Some(header) = comment_header {
            let layout = Self::from_header(header, true, source)?;
            return Ok((layout, table.rows.as_slice()));
        }
        let width = first.fields.len();
        if !(2..=3).contains(&width) {
            return Err(ConvertError::syntax(
                source,
                Some(first.line),
                format!(
                    "expected 2 or 3 columns (Mach, Cd[, Cp_base]) in a table without a \
                     header, found {width}"
                ),
            ));
        }
        let layout = Self {
            format: Format::Plain,
            header_line: None,
            width,
            mach: 0,
            cd: CdColumns::Single(1, None),
            cp_base: (width == 3).then_some(2),
            alpha: None,
            altitude: None,
        };
        Ok((layout, table.rows.as_slice()))
    }

    fn from_header(header: &Row, in_comment: bool, source: &str) -> Result<Self, ConvertError> {
        let mut mach = None;
        let mut cd = None;
        let mut on = None;
        let mut off = None;
        let mut cp_base = None;
        let mut alpha = None;
        let mut altitude = None;
        let mut time = false;
        let mut other = false;
        for (index, cell) in header.fields.iter().enumerate() {
            let slot = match squash_name(cell).as_str() {
                name if is_mach(name) => &mut mach,
                "cd" | "dragcoefficient" => &mut cd,
                "cdpoweron" | "cdon" => &mut on,
                "cdpoweroff" | "cdoff" => &mut off,
                "cpbase" | "cpb" | "basepressurecoefficient" => &mut cp_base,
                "alpha" => &mut alpha,
                "altitude" => &mut altitude,
                "time" => {
                    time = true;
                    continue;
                }
                _ => {
                    other = true;
                    continue;
                }
            };
            slot.get_or_insert(index);
        }
        let fail = |message: &str| {
            Err(ConvertError::syntax(
                source,
                Some(header.line),
                format!("{message}, found header {:?}", header.fields.join(",")),
            ))
        };
        let Some(mach) = mach else {
            return fail("expected a Mach column (\"Mach\" or \"Mach number\")");
        };
        let cd = match (on, off, cd) {
            (Some(on), Some(off), _) => CdColumns::Pair { on, off },
            (Some(on), None, _) => CdColumns::Single(on, Some(CdKind::PowerOn)),
            (None, Some(off), _) => CdColumns::Single(off, Some(CdKind::PowerOff)),
            (None, None, Some(cd)) => CdColumns::Single(cd, None),
            (None, None, None) => {
                return fail(
                    "expected a drag coefficient column (\"Cd\", \"CD Power-On\", \
                     \"CD Power-Off\" or \"Drag coefficient\")",
                )
            }
        };
        let format = if in_comment || time {
            Format::TimeSeries
        } else if other || alpha.is_some() || altitude.is_some() {
            Format::Export
        } else {
            Format::Plain
        };
        Ok(Self {
            format,
            header_line: Some(header.line),
            width: header.fields.len(),
            mach,
            cd,
            cp_base,
            alpha,
            altitude,
        })
    }

    /// One data row, or `None` for a row this layout skips (Alpha ≠ 0, or an OpenRocket row
    /// without Mach or Cd).
    fn read_row(&self, table: &Table, row: &Row) -> Result<Option<SourceRow>, ConvertError> {
        if let Some(index) = self.alpha {
            if table.number(row, index, "Alpha")?.abs() > 1e-9 {
                return Ok(None);
            }
        }
        let number = |index: usize, what: &str| -> Result<Option<f64>, ConvertError> {
            let value = if self.format == Format::TimeSeries {
                table.optional_number(row, index, what)?
            } else {
                Some(table.number(row, index, what)?)
            };
            match value {
                Some(v) if v < 0.0 => Err(ConvertError::value(
                    table.source(),
                    Some(row.line),
                    format!("{what} {v} is negative"),
                )),
                _ => Ok(value),
            }
        };
        let Some(mach) = number(self.mach, "Mach")? else {
            return Ok(None);
        };
        let cd = match self.cd {
            CdColumns::Single(index, kind) => {
                number(index, "Cd")?.map(|cd| SourceCd::Single(cd, kind))
            }
            CdColumns::Pair { on, off } => {
                match (number(on, "power-on Cd")?, number(off, "power-off Cd")?) {
                    (Some(on), Some(off)) => Some(SourceCd::Pair { on, off }),
                    _ => None,
                }
            }
        };
        let Some(cd) = cd else {
            return Ok(None);
        };
        let cp_base = match self.cp_base {
            Some(index) => Some(table.number(row, index, "Cp_base")?),
            None => None,
        };
        Ok(Some(SourceRow {
            line: row.line,
            mach,
            cd,
            cp_base,
        }))
    }

    fn describe(&self) -> String {
        match (self.header_line, self.width) {
            (Some(line), _) => format!("as in the header on line {line}"),
            (None, 2) => "Mach, Cd".to_owned(),
            (None, _) => "Mach, Cd, Cp_base".to_owned(),
        }
    }
}

fn is_mach(name: &str) -> bool {
    matches!(name, "mach" | "machnumber")
}

/// A plain table's rows, which must already be sorted: a decreasing Mach is an error naming its
/// line, and a repeated Mach keeps the first row.
fn in_file_order(
    rows: Vec<SourceRow>,
    source: &str,
    warnings: &mut Vec<String>,
) -> Result<Vec<SourceRow>, ConvertError> {
    for pair in rows.windows(2) {
        if let [before, after] = pair {
            if after.mach < before.mach {
                return Err(ConvertError::value(
                    source,
                    Some(after.line),
                    format!(
                        "Mach {} is less than Mach {} on line {}: a Mach–Cd table must be \
                         sorted by increasing Mach",
                        after.mach, before.mach, before.line
                    ),
                ));
            }
        }
    }
    Ok(without_repeats(rows, warnings))
}

/// An export's rows sorted by Mach (stably, so file order decides among equal Mach numbers),
/// a repeated Mach keeping its first row.
fn sorted(mut rows: Vec<SourceRow>, warnings: &mut Vec<String>) -> Vec<SourceRow> {
    rows.sort_by(|a, b| a.mach.total_cmp(&b.mach));
    without_repeats(rows, warnings)
}

/// Sorted rows with each Mach once: the first row of a run of equal Mach numbers is kept, and a
/// warning names any later row of the run whose values differ.
fn without_repeats(rows: Vec<SourceRow>, warnings: &mut Vec<String>) -> Vec<SourceRow> {
    let mut kept: Vec<SourceRow> = Vec::with_capacity(rows.len());
    for row in rows {
        match kept.last() {
            Some(first) if first.mach == row.mach => {
                if (first.cd, first.cp_base) != (row.cd, row.cp_base) {
                    warnings.push(format!(
                        "line {}: Mach {} repeats line {} with different values; line {} kept",
                        row.line, row.mach, first.line, first.line
                    ));
                }
            }
            _ => kept.push(row),
        }
    }
    kept
}

/// Rows averaged in Mach bins [`MACH_BIN`] wide, in increasing Mach; each bin's row carries the
/// line of its first member.
fn binned(rows: impl Iterator<Item = SourceRow>) -> Vec<SourceRow> {
    let mut bins: BTreeMap<i64, Vec<SourceRow>> = BTreeMap::new();
    for row in rows {
        // Mach is finite and not negative here, so the cast cannot saturate in practice.
        let key = (row.mach / MACH_BIN).round() as i64;
        bins.entry(key).or_default().push(row);
    }
    bins.into_values()
        .filter_map(|members| mean(&members))
        .collect()
}

/// The mean of rows of one layout (all `Single` of one kind, or all `Pair`).
fn mean(members: &[SourceRow]) -> Option<SourceRow> {
    let first = members.first()?;
    let n = members.len() as f64;
    let average = |f: &dyn Fn(&SourceRow) -> f64| members.iter().map(f).sum::<f64>() / n;
    let cd = match first.cd {
        SourceCd::Single(_, kind) => SourceCd::Single(average(&|r| coefficients(r.cd).0), kind),
        SourceCd::Pair { .. } => SourceCd::Pair {
            on: average(&|r| coefficients(r.cd).0),
            off: average(&|r| coefficients(r.cd).1),
        },
    };
    let cp_base = first
        .cp_base
        .map(|_| average(&|r| r.cp_base.unwrap_or(0.0)));
    Some(SourceRow {
        line: first.line,
        mach: average(&|r| r.mach),
        cd,
        cp_base,
    })
}

/// A row's (power-on or only, power-off or only) drag coefficients.
fn coefficients(cd: SourceCd) -> (f64, f64) {
    match cd {
        SourceCd::Single(cd, _) => (cd, cd),
        SourceCd::Pair { on, off } => (on, off),
    }
}

#[cfg(test)]
mod tests {
    use super::super::drag::{BaseGeometry, DragPoint};
    use super::*;

    /// The real drag curves of the test data: two columns, Mach and Cd, no header.
    const REAL: [(&str, &str); 6] = [
        (
            "valetudo_Cd_PowerOff_RASAero.csv",
            include_str!("../../tests/data/valetudo_Cd_PowerOff_RASAero.csv"),
        ),
        (
            "valetudo_Cd_PowerOn_RASAero.csv",
            include_str!("../../tests/data/valetudo_Cd_PowerOn_RASAero.csv"),
        ),
        (
            "astg_DragCoeffOR_off.csv",
            include_str!("../../tests/data/astg_DragCoeffOR_off.csv"),
        ),
        (
            "astg_DragCoeffOR_on.csv",
            include_str!("../../tests/data/astg_DragCoeffOR_on.csv"),
        ),
        (
            "calisto_powerOffDragCurve.csv",
            include_str!("../../tests/data/calisto_powerOffDragCurve.csv"),
        ),
        (
            "calisto_powerOnDragCurve.csv",
            include_str!("../../tests/data/calisto_powerOnDragCurve.csv"),
        ),
    ];
    const RASAERO: &str = include_str!("../../tests/data/convert/rasaero_export.csv");
    const OPENROCKET: &str = include_str!("../../tests/data/convert/openrocket_export.csv");
    const PLAIN: &str = include_str!("../../tests/data/convert/plain_mach_cd_cpbase.csv");

    const GEOMETRY: BaseGeometry = BaseGeometry {
        exit_area_ft2: 0.02,
        sref_ft2: 0.2,
    };

    fn strictly_increasing(points: &[DragPoint]) -> bool {
        points.windows(2).all(|w| w[0].mach < w[1].mach)
    }

    fn parse(text: &str, options: &DragOptions) -> DragCurve {
        parse_drag_csv(text, "test.csv", options).unwrap()
    }

    #[test]
    fn real_two_column_curves_convert_row_for_row() {
        for (file, text) in REAL {
            let curve = parse_drag_csv(text, file, &DragOptions::default()).unwrap();
            let rows = text.lines().filter(|l| !l.trim().is_empty()).count();
            assert_eq!(curve.points.len(), rows, "{file}");
            assert!(strictly_increasing(&curve.points), "{file}");
            assert!(curve.warnings.is_empty(), "{file}: {:?}", curve.warnings);
            assert!(curve.points.iter().all(|p| p.cp_base == 0.0), "{file}");
        }
        // RASAero writes "01.05" on the second line of the Valetudo power-off curve.
        let valetudo = parse(REAL[0].1, &DragOptions::default());
        assert_eq!(
            valetudo.points[1],
            DragPoint {
                mach: 0.02,
                cd_power_on: 1.05,
                cp_base: 0.0
            }
        );
        let astg = parse(REAL[3].1, &DragOptions::default());
        assert_eq!(astg.points.len(), 5);
        assert_eq!(astg.points[4].cd_power_on, 0.45);
    }

    #[test]
    fn a_power_off_curve_is_converted_with_cp_base_and_geometry() {
        let options = DragOptions {
            kind: CdKind::PowerOff,
            cp_base: Some(0.3),
            geometry: Some(GEOMETRY),
        };
        let off = parse(REAL[4].1, &DragOptions::default());
        let on = parse(REAL[4].1, &options);
        for (off, on) in off.points.iter().zip(&on.points) {
            assert!((on.cd_power_on - (off.cd_power_on - 0.3 * 0.1)).abs() < 1e-12);
            assert_eq!(on.cp_base, 0.3);
        }
        let e = parse_drag_csv(
            REAL[4].1,
            "calisto.csv",
            &DragOptions {
                kind: CdKind::PowerOff,
                ..DragOptions::default()
            },
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("calisto.csv: to convert power-off Cd"),
            "{e}"
        );
    }

    #[test]
    fn rasaero_export_keeps_alpha_zero_and_derives_cp_base() {
        let options = DragOptions {
            geometry: Some(GEOMETRY),
            ..DragOptions::default()
        };
        let curve = parse(RASAERO, &options);
        assert_eq!(curve.points.len(), 31);
        assert!(strictly_increasing(&curve.points));
        let first = curve.points[0];
        assert_eq!((first.mach, first.cd_power_on), (0.01, 0.3597));
        // Cp_base = (Cd_off − Cd_on)·S_ref/A_e = (0.4797 − 0.3597)·0.2/0.02.
        assert!((first.cp_base - 1.2).abs() < 1e-9, "{}", first.cp_base);
        let last = curve.points[30];
        assert_eq!(last.mach, 3.0);
        // Without the areas, Cp_base cannot be derived.
        let e = parse_drag_csv(RASAERO, "r.csv", &DragOptions::default()).unwrap_err();
        assert!(matches!(e, ConvertError::Unsupported { .. }), "{e}");
    }

    #[test]
    fn rasaero_columns_are_found_in_any_order_and_rows_sorted() {
        let text = "Alpha;CD Power-On;Mach;Reynolds Number\n0;0,50;1,0;1e7\n2;0,55;0,5;9e6\n\
                    0;0,40;0,5;9e6\n0;0,45;0,8;9e6\n";
        let curve = parse(text, &DragOptions::default());
        let got: Vec<(f64, f64)> = curve
            .points
            .iter()
            .map(|p| (p.mach, p.cd_power_on))
            .collect();
        assert_eq!(got, [(0.5, 0.4), (0.8, 0.45), (1.0, 0.5)]);
        let no_zero = "Mach,Alpha,CD\n0.5,2,0.4\n";
        let e = parse_drag_csv(no_zero, "r.csv", &DragOptions::default()).unwrap_err();
        assert_eq!(e.line(), Some(1));
        assert!(e.to_string().contains("Alpha = 0"), "{e}");
    }

    #[test]
    fn openrocket_export_is_cut_at_apogee_and_binned() {
        let curve = parse(OPENROCKET, &DragOptions::default());
        assert!(strictly_increasing(&curve.points));
        assert_eq!(curve.points.len(), 14, "{:?}", curve.points);
        // The descent rows under the parachute (Cd 1.9) come after apogee.
        assert!(curve.points.iter().all(|p| p.cd_power_on < 1.0));
        // Mach 0.462 (boost) and 0.4645 (coast) share the 0.46 bin and are averaged.
        let bin = curve
            .points
            .iter()
            .find(|p| (p.mach - 0.46).abs() < 0.005)
            .unwrap();
        assert!((bin.mach - 0.46325).abs() < 1e-12, "{bin:?}");
        assert!((bin.cd_power_on - 0.4308).abs() < 1e-12, "{bin:?}");
        assert_eq!(curve.points[0].mach, 0.032);
    }

    #[test]
    fn openrocket_export_without_comments_or_with_semicolons() {
        let text = "Time (s);Mach number ();Drag coefficient ()\n0;0;NaN\n0,5;0,3;0,41\n1;0,6;\n";
        let curve = parse(text, &DragOptions::default());
        assert_eq!(
            curve.points,
            [DragPoint {
                mach: 0.3,
                cd_power_on: 0.41,
                cp_base: 0.0
            }]
        );
    }

    #[test]
    fn plain_table_with_header_and_cp_base() {
        let curve = parse(PLAIN, &DragOptions::default());
        assert_eq!(curve.points.len(), 7);
        assert!(strictly_increasing(&curve.points));
        assert!(curve.warnings.is_empty());
        assert_eq!(
            curve.points[4],
            DragPoint {
                mach: 1.1,
                cd_power_on: 0.688,
                cp_base: 0.25
            }
        );
        let off = DragOptions {
            kind: CdKind::PowerOff,
            geometry: Some(GEOMETRY),
            ..DragOptions::default()
        };
        let converted = parse(PLAIN, &off);
        assert!((converted.points[4].cd_power_on - (0.688 - 0.25 * 0.1)).abs() < 1e-12);
    }

    #[test]
    fn a_named_power_off_column_overrides_the_default_kind() {
        let text = "Mach,CD Power-Off\n0.5,0.5\n";
        let options = DragOptions {
            cp_base: Some(0.2),
            geometry: Some(GEOMETRY),
            ..DragOptions::default()
        };
        let curve = parse(text, &options);
        assert!((curve.points[0].cd_power_on - 0.48).abs() < 1e-12);
    }

    #[test]
    fn a_repeated_mach_keeps_the_first_row_and_warns_when_it_differs() {
        let curve = parse(
            "0.1,0.5\n0.2,0.6\n0.2,0.7\n0.3,0.6\n",
            &DragOptions::default(),
        );
        assert_eq!(curve.points.len(), 3);
        assert_eq!(curve.points[1].cd_power_on, 0.6);
        assert_eq!(curve.warnings.len(), 1);
        assert!(
            curve.warnings[0].starts_with("line 3: Mach 0.2 repeats line 2"),
            "{:?}",
            curve.warnings
        );
    }

    fn error(text: &str) -> ConvertError {
        parse_drag_csv(text, "bad.csv", &DragOptions::default()).unwrap_err()
    }

    #[test]
    fn malformed_tables_name_file_and_line() {
        let cases = [
            (
                "0.1,0.5\n0.3,0.6\n0.2,0.7\n",
                Some(3),
                "Mach 0.2 is less than Mach 0.3 on line 2",
            ),
            (
                "Mach,Cd\n0.1,0.5\n0.2\n",
                Some(3),
                "expected 2 fields (as in the header on line 1), found 1",
            ),
            (
                "0.1,0.5,0.1\n0.2,0.5\n",
                Some(2),
                "expected 3 fields (Mach, Cd, Cp_base), found 2",
            ),
            (
                "0.1,0.5\n0.2,0.5,0.1\n",
                Some(2),
                "expected 2 fields (Mach, Cd), found 3",
            ),
            ("0.1,0.5,0.1,0.2\n", Some(1), "expected 2 or 3 columns"),
            ("0.1\n", Some(1), "expected 2 or 3 columns"),
            (
                "0.1,0.5\n0.2,abc\n",
                Some(2),
                "expected a number for Cd, found \"abc\"",
            ),
            ("0.1,0.5\n0.2,NaN\n", Some(2), "not a finite number"),
            ("0.1,0.5\n0.2,-0.5\n", Some(2), "Cd -0.5 is negative"),
            ("-0.1,0.5\n", Some(1), "Mach -0.1 is negative"),
            ("Mach,Cd\n", Some(1), "no drag data"),
            ("\n\nMach,Cd\n\n", Some(3), "no drag data"),
            ("Speed,Cd\n1,2\n", Some(1), "expected a Mach column"),
            (
                "Mach,CL\n1,2\n",
                Some(1),
                "expected a drag coefficient column",
            ),
            (
                "Mach,Alpha,CD\n0.5,x,0.4\n",
                Some(2),
                "expected a number for Alpha",
            ),
            (
                "# Time (s),Mach number (),Drag coefficient ()\n0.1,0.2\n",
                Some(2),
                "expected 3 fields",
            ),
            (
                "# Time (s),Mach number (),Drag coefficient ()\n",
                Some(1),
                "no drag data",
            ),
        ];
        for (text, line, message) in cases {
            let e = error(text);
            assert_eq!(e.line(), line, "{text:?}: {e}");
            assert_eq!(e.file(), Some("bad.csv"));
            assert!(e.to_string().contains(message), "{e}");
        }
        let empty = error("");
        assert_eq!(empty.line(), None);
        assert!(
            empty.to_string().starts_with("bad.csv: no drag data"),
            "{empty}"
        );
    }
}
