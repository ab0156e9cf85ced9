//! Drag tables from CSV: plain Mach–Cd tables, RASAero II's aerodynamics export and
//! OpenRocket's simulation export, told apart by their headers.

use std::collections::{BTreeMap, BTreeSet};

use super::drag::{
    combine_power_on_off, to_points, CdKind, DragCurve, DragOptions, SourceCd, SourceRow,
};
use super::error::ConvertError;
use super::table::{Row, Table};
use super::template::{template_header, TemplateColumn};
use crate::label::squash_name;

/// Width of the Mach bins an OpenRocket time series is averaged into.
const MACH_BIN: f64 = 0.01;

/// Reads a drag table from delimited text; `source` names the file in errors.
///
/// Recognised layouts (delimiter comma, semicolon or tab; header cells compared without case,
/// blanks, punctuation or bracketed units):
///
/// - **Plain**: `Mach,Cd` or `Mach,Cd,Cp_base`, with or without a header (`Mach`/`Mach number`;
///   `Cd`/`CD`/`Drag coefficient`, or `CD Power-On`/`CD Power-Off`, or the template's own
///   `Power-on Cd`; `Cp_base`/`Base pressure coefficient`; the template's computed `Power-off
///   Cd` is skipped). Rows out of Mach order are sorted and repeated Mach numbers merged, with
///   warnings (see `tidy`).
/// - **RASAero II export**: a header with `Mach`, `Alpha`, `CD Power-Off`, `CD Power-On` and
///   more columns. Only rows at Alpha = 0 are read. With both power-on and power-off columns,
///   Cd is the power-on column and Cp_base = (Cd_off − Cd_on)·S_ref/A_e, which needs
///   [`DragOptions::geometry`]. Rows are sorted and repeats merged as in a plain table.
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
/// A Cd column that does not name its kind is of [`DragOptions::kind`]. Rows with an empty, NaN
/// or negative Mach or Cd, or a zero Cd, are dropped with one warning. Non-numeric fields, rows
/// of the wrong width and tables without data are errors naming the line.
pub fn parse_drag_csv(
    text: &str,
    source: &str,
    options: &DragOptions,
) -> Result<DragCurve, ConvertError> {
    let table = Table::read(text, source)?;
    let (layout, data) = Layout::find(&table)?;
    let mut rows = Vec::new();
    let mut bad = Vec::new();
    let mut apogee: Option<(f64, usize)> = None;
    let mut burning = BTreeSet::new();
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
            if let Some(index) = layout.thrust {
                if table
                    .optional_number(row, index, "thrust")?
                    .is_some_and(|t| t > 0.0)
                {
                    burning.insert(row.line);
                }
            }
            if let Some(index) = layout.altitude {
                if let Some(altitude) = table.optional_number(row, index, "altitude")? {
                    if apogee.is_none_or(|(highest, _)| altitude > highest) {
                        apogee = Some((altitude, row.line));
                    }
                }
            }
        }
        match layout.read_row(&table, row)? {
            Read::Row(sample) => rows.push(sample),
            Read::Bad => bad.push(row.line),
            Read::Skipped => {}
        }
    }
    let mut warnings = Vec::new();
    if let Some(first) = bad.first() {
        warnings.push(format!(
            "{} row(s) with a Mach or Cd that is empty, NaN, negative or (Cd) zero dropped \
             (first on line {first})",
            bad.len()
        ));
    }
    let rows = match layout.format {
        Format::Plain | Format::Export => tidy(rows, &mut warnings),
        Format::TimeSeries => {
            let last_line = apogee.map_or(usize::MAX, |(_, line)| line);
            let (rows, descent): (Vec<SourceRow>, Vec<SourceRow>) =
                rows.into_iter().partition(|r| r.line <= last_line);
            if let Some(first) = descent.first() {
                warnings.push(format!(
                    "{} row(s) after apogee (line {last_line}) dropped, from line {}: the \
                     descent under parachutes says nothing about the vehicle's drag",
                    descent.len(),
                    first.line
                ));
            }
            note_order(&rows, &mut warnings);
            let (burn, coast): (Vec<SourceRow>, Vec<SourceRow>) =
                rows.into_iter().partition(|r| burning.contains(&r.line));
            if layout.thrust.is_some() && !burn.is_empty() && !coast.is_empty() {
                return split_burn_coast(burn, coast, options, source, warnings);
            }
            if layout.thrust.is_none() {
                warnings.push(
                    "the flight log has no Thrust column, so its burning and coasting rows are \
                     averaged into one curve: export the Thrust column too to take the power-on \
                     Cd from the burn and the power-off Cd from the coast"
                        .to_string(),
                );
            }
            let rows: Vec<SourceRow> = burn.into_iter().chain(coast).collect();
            binned(rows, "", &mut warnings)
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
    /// A time series' thrust column: rows with thrust > 0 are the burn, the rest the coast.
    thrust: Option<usize>,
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
            thrust: None,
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
        let mut thrust = None;
        let mut time = false;
        let mut other = false;
        let template = template_header("drag", &header.fields);
        for (index, cell) in header.fields.iter().enumerate() {
            let name = match template.as_ref().map(|t| t[index]) {
                Some(Some(TemplateColumn::Computed)) => continue,
                Some(Some(TemplateColumn::Input(field))) => field.replace('_', ""),
                _ => squash_name(cell),
            };
            let slot = match name.as_str() {
                name if is_mach(name) => &mut mach,
                "cd" | "dragcoefficient" => &mut cd,
                "cdpoweron" | "cdon" => &mut on,
                "cdpoweroff" | "cdoff" => &mut off,
                "cpbase" | "cpb" | "basepressurecoefficient" => &mut cp_base,
                "alpha" => &mut alpha,
                "altitude" => &mut altitude,
                "thrust" => &mut thrust,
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
            thrust: if format == Format::TimeSeries {
                thrust
            } else {
                None
            },
        })
    }

    /// One data row; a row this layout skips (Alpha ≠ 0, or an OpenRocket row without Mach
    /// or Cd); or an obviously bad row (a Mach or Cd that is empty, NaN or negative, a Cd of
    /// zero), which real exports and flight logs contain and which is dropped with a warning.
    /// A word where a number belongs stays an error: the file is not what it seems.
    fn read_row(&self, table: &Table, row: &Row) -> Result<Read, ConvertError> {
        if let Some(index) = self.alpha {
            if table.number(row, index, "Alpha")?.abs() > 1e-9 {
                return Ok(Read::Skipped);
            }
        }
        let time_series = self.format == Format::TimeSeries;
        // In a time series an undefined Mach or Cd is normal (OpenRocket writes NaN before
        // lift-off and after burnout of the data), so such rows are skipped without a word.
        let missing = if time_series {
            Read::Skipped
        } else {
            Read::Bad
        };
        let Some(mach) = table.optional_number(row, self.mach, "Mach")? else {
            return Ok(missing);
        };
        let cd = |index: usize, what: &str| -> Result<Option<f64>, ConvertError> {
            Ok(table
                .optional_number(row, index, what)?
                .filter(|cd| *cd > 0.0))
        };
        let cd = match self.cd {
            CdColumns::Single(index, kind) => cd(index, "Cd")?.map(|cd| SourceCd::Single(cd, kind)),
            CdColumns::Pair { on, off } => match (cd(on, "power-on Cd")?, cd(off, "power-off Cd")?)
            {
                (Some(on), Some(off)) => Some(SourceCd::Pair { on, off }),
                _ => None,
            },
        };
        let (Some(cd), true) = (cd, mach >= 0.0) else {
            return Ok(missing);
        };
        let cp_base = match self.cp_base {
            Some(index) => Some(table.number(row, index, "Cp_base")?),
            None => None,
        };
        Ok(Read::Row(SourceRow {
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

/// What reading one data row gave.
enum Read {
    /// A usable row.
    Row(SourceRow),
    /// A row the layout does not use.
    Skipped,
    /// An obviously bad row, dropped with a warning.
    Bad,
}

/// Rows in strictly increasing Mach, as SKYAERO's table needs (model §6), with a warning for
/// each repair.
///
/// Rows out of order (a flight-log export runs up in Mach and back down) are sorted, stably. An
/// exact repeat of a row is dropped. Rows sharing a Mach with different values are merged into
/// one whose Cd and Cp_base are their means. RocketPy keeps every row of such a table
/// (`np.argsort`) and interpolates by bisection, so at a repeated Mach its curve steps from one
/// row's Cd to the other's over zero width; the mean is the middle of that step, and no Mach
/// away from the repeat is affected.
fn tidy(mut rows: Vec<SourceRow>, warnings: &mut Vec<String>) -> Vec<SourceRow> {
    if let Some(pair) = rows.windows(2).find(|w| w[1].mach < w[0].mach) {
        warnings.push(format!(
            "rows are not in increasing Mach order (line {} has Mach {} after Mach {} on line \
             {}); sorted by Mach",
            pair[1].line, pair[1].mach, pair[0].mach, pair[0].line
        ));
        rows.sort_by(|a, b| a.mach.total_cmp(&b.mach));
    }
    let mut exact = Vec::new();
    let mut merged = Vec::new();
    let mut kept: Vec<Vec<SourceRow>> = Vec::with_capacity(rows.len());
    for row in rows {
        match kept.last_mut() {
            Some(group) if group[0].mach == row.mach => {
                if group
                    .iter()
                    .any(|g| (g.cd, g.cp_base) == (row.cd, row.cp_base))
                {
                    exact.push(row.line);
                } else {
                    if group.len() == 1 {
                        merged.push((group[0].line, row.line, row.mach));
                    }
                    group.push(row);
                }
            }
            _ => kept.push(vec![row]),
        }
    }
    if let Some(first) = exact.first() {
        warnings.push(format!(
            "{} row(s) exactly repeating an earlier row dropped (first on line {first})",
            exact.len()
        ));
    }
    for (first, second, mach) in merged {
        warnings.push(format!(
            "line {second}: Mach {mach} repeats line {first} with different values; the rows are \
             merged into their mean"
        ));
    }
    kept.iter().filter_map(|group| mean(group)).collect()
}

/// Rows averaged in Mach bins [`MACH_BIN`] wide, in increasing Mach; each bin's row carries the
/// line of its first member. A warning says how many rows were averaged (`what` names them,
/// e.g. "burn ").
fn binned(rows: Vec<SourceRow>, what: &str, warnings: &mut Vec<String>) -> Vec<SourceRow> {
    let total = rows.len();
    let mut bins: BTreeMap<i64, Vec<SourceRow>> = BTreeMap::new();
    for row in rows {
        // Mach is finite and not negative here, so the cast cannot saturate in practice.
        let key = (row.mach / MACH_BIN).round() as i64;
        bins.entry(key).or_default().push(row);
    }
    let shared = bins.values().filter(|m| m.len() > 1).count();
    if shared > 0 {
        warnings.push(format!(
            "{total} {what}rows averaged into {} Mach bins {MACH_BIN} wide ({shared} of them \
             average several rows, as a time series passes nearly equal Mach numbers more than \
             once)",
            bins.len()
        ));
    }
    bins.into_values()
        .filter_map(|members| mean(&members))
        .collect()
}

/// The warning a table in time order gets when its Mach does not only increase.
fn note_order(rows: &[SourceRow], warnings: &mut Vec<String>) {
    if let Some(pair) = rows.windows(2).find(|w| w[1].mach < w[0].mach) {
        warnings.push(format!(
            "rows are not in increasing Mach order (line {} has Mach {} after Mach {} on line \
             {}); sorted by Mach",
            pair[1].line, pair[1].mach, pair[0].mach, pair[0].line
        ));
    }
}

/// A flight log that carries the thrust: the power-on Cd from the burn rows (thrust > 0) and
/// the power-off Cd from the coast, each binned by Mach; Cp_base = (Cd_off − Cd_on)·S_ref/A_e
/// from the pair, as for a power-on and a power-off file ([`combine_power_on_off`]). Without
/// the geometry the coast rows cannot give Cp_base: the burn rows alone give the power-on Cd
/// (with `--cp-base` or 0), and a warning says what to add.
fn split_burn_coast(
    burn: Vec<SourceRow>,
    coast: Vec<SourceRow>,
    options: &DragOptions,
    source: &str,
    mut warnings: Vec<String>,
) -> Result<DragCurve, ConvertError> {
    let as_power_on = |rows: Vec<SourceRow>| -> Vec<SourceRow> {
        rows.into_iter()
            .map(|r| SourceRow {
                cd: SourceCd::Single(coefficients(r.cd).0, Some(CdKind::PowerOn)),
                cp_base: None,
                ..r
            })
            .collect()
    };
    let burn_lines = line_span(&burn);
    let coast_lines = line_span(&coast);
    warnings.push(format!(
        "the flight log carries the thrust: its burn rows ({burn_lines}) give the power-on Cd, \
         its coast rows ({coast_lines}) the power-off Cd"
    ));
    let burn = binned(as_power_on(burn), "burn ", &mut warnings);
    let coast = binned(as_power_on(coast), "coast ", &mut warnings);
    let plain = DragOptions::default();
    let on = DragCurve {
        points: to_points(&burn, &plain, source)?,
        warnings: Vec::new(),
    };
    if options.geometry.is_none() {
        let cp_base = options.cp_base.unwrap_or(0.0);
        warnings.push(format!(
            "the coast rows are not used: deriving Cp_base from them needs the nozzle exit area \
             and the reference area (--exit-area-ft2 and --sref-ft2, or --into a deck with \
             --stage); Cp_base is {cp_base} at every Mach"
        ));
        let points = on
            .points
            .into_iter()
            .map(|p| super::drag::DragPoint { cp_base, ..p })
            .collect();
        return Ok(DragCurve { points, warnings });
    }
    let off = DragCurve {
        points: to_points(&coast, &plain, source)?,
        warnings: Vec::new(),
    };
    let combined = combine_power_on_off(
        (&on, "the burn rows"),
        (&off, "the coast rows"),
        options.geometry,
    )?;
    warnings.extend(combined.warnings);
    Ok(DragCurve {
        points: combined.points,
        warnings,
    })
}

/// "lines 9–13" for rows in file order.
fn line_span(rows: &[SourceRow]) -> String {
    let first = rows.iter().map(|r| r.line).min().unwrap_or(0);
    let last = rows.iter().map(|r| r.line).max().unwrap_or(0);
    if first == last {
        format!("line {first}")
    } else {
        format!("lines {first}–{last}")
    }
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
    fn openrocket_export_is_cut_at_apogee_and_its_burn_gives_the_power_on_cd() {
        let curve = parse(OPENROCKET, &DragOptions::default());
        assert!(strictly_increasing(&curve.points));
        // The burn rows (thrust 520 N, lines 9–13) alone, Cp_base 0 without the geometry.
        let got: Vec<(f64, f64, f64)> = curve
            .points
            .iter()
            .map(|p| (p.mach, p.cd_power_on, p.cp_base))
            .collect();
        assert_eq!(
            got,
            [
                (0.041, 0.6701, 0.0),
                (0.148, 0.4211, 0.0),
                (0.303, 0.4246, 0.0),
                (0.462, 0.4307, 0.0),
                (0.618, 0.4391, 0.0)
            ]
        );
        let said = curve.warnings.join("\n");
        assert!(said.contains("after apogee"), "{said}");
        assert!(said.contains("sorted by Mach"), "{said}");
        assert!(said.contains("--exit-area-ft2"), "{said}");
    }

    #[test]
    fn openrocket_export_with_the_geometry_takes_cp_base_from_the_coast() {
        let options = DragOptions {
            geometry: Some(GEOMETRY),
            ..DragOptions::default()
        };
        let curve = parse(OPENROCKET, &options);
        assert!(strictly_increasing(&curve.points));
        // The parachute's Cd 1.9 (after apogee) is in neither curve.
        assert!(curve.points.iter().all(|p| p.cd_power_on < 1.0));
        // Mach 0.4645 is a coast row (Cd 0.4309); the burn curve there is the line from
        // (0.462, 0.4307) to (0.618, 0.4391); Cp_base = (Cd_off − Cd_on)·S_ref/A_e.
        let p = curve
            .points
            .iter()
            .find(|p| p.mach == 0.4645)
            .expect("the coast Mach is on the grid");
        let on = 0.4307 + (0.4645 - 0.462) / (0.618 - 0.462) * (0.4391 - 0.4307);
        assert!((p.cd_power_on - on).abs() < 1e-12, "{p:?}");
        let cp_base = (0.4309 - on) * GEOMETRY.sref_ft2 / GEOMETRY.exit_area_ft2;
        assert!((p.cp_base - cp_base).abs() < 1e-12, "{p:?}");
        // At a burn row's Mach the power-on Cd is the burn row's own.
        let burn = curve.points.iter().find(|p| p.mach == 0.303).unwrap();
        assert_eq!(burn.cd_power_on, 0.4246);
        let said = curve.warnings.join("\n");
        assert!(said.contains("burn rows (lines 9–13)"), "{said}");
    }

    #[test]
    fn a_flight_log_without_thrust_is_averaged_with_warnings() {
        // The same log without its Thrust column: burning and coasting rows share bins.
        let text: String = OPENROCKET
            .lines()
            .map(|l| match l.rsplit_once(',') {
                Some((rest, _)) if !l.starts_with("# Event") => format!("{rest}\n"),
                _ => format!("{l}\n"),
            })
            .collect();
        let curve = parse(&text, &DragOptions::default());
        assert_eq!(curve.points.len(), 14, "{:?}", curve.points);
        // Mach 0.462 (boost) and 0.4645 (coast) share the 0.46 bin and are averaged.
        let bin = curve
            .points
            .iter()
            .find(|p| (p.mach - 0.46).abs() < 0.005)
            .unwrap();
        assert!((bin.mach - 0.46325).abs() < 1e-12, "{bin:?}");
        assert!((bin.cd_power_on - 0.4308).abs() < 1e-12, "{bin:?}");
        let said = curve.warnings.join("\n");
        assert!(said.contains("no Thrust column"), "{said}");
        assert!(said.contains("averaged into 14 Mach bins"), "{said}");
        assert!(said.contains("sorted by Mach"), "{said}");
        assert!(said.contains("after apogee"), "{said}");
    }

    #[test]
    fn converted_tables_carry_no_float_noise() {
        let curve = parse(
            "Mach,Cd\n0.5,1.051\n0.5,1.0510000000000004\n",
            &DragOptions::default(),
        );
        assert_eq!(
            super::super::drag::drag_table_csv(&curve),
            "mach,cd_power_on,cp_base\n0.5,1.051,0\n"
        );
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
        // Line 5 repeats line 4 exactly: dropped, with the one warning both converters give.
        assert_eq!(curve.warnings.len(), 1, "{:?}", curve.warnings);
        assert!(
            curve.warnings[0].contains("(first on line 5)"),
            "{:?}",
            curve.warnings
        );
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
    fn a_repeated_mach_is_merged_into_the_mean_and_exact_repeats_dropped() {
        let curve = parse(
            "0.1,0.5\n0.2,0.6\n0.2,0.7\n0.2,0.6\n0.3,0.6\n",
            &DragOptions::default(),
        );
        assert_eq!(curve.points.len(), 3);
        assert!((curve.points[1].cd_power_on - 0.65).abs() < 1e-12);
        assert_eq!(curve.warnings.len(), 2, "{:?}", curve.warnings);
        assert!(
            curve.warnings[0]
                .starts_with("1 row(s) exactly repeating an earlier row dropped (first on line 4)"),
            "{:?}",
            curve.warnings
        );
        assert!(
            curve.warnings[1].starts_with("line 3: Mach 0.2 repeats line 2"),
            "{:?}",
            curve.warnings
        );
    }

    #[test]
    fn descending_tables_are_sorted_and_bad_rows_dropped_with_warnings() {
        let curve = parse(
            "0.3,0.6\n0.2,NaN\n0.2,0.7\n0.15,0\n0.1,-0.5\n-0.1,0.5\n0.05,0.4\n",
            &DragOptions::default(),
        );
        let got: Vec<(f64, f64)> = curve
            .points
            .iter()
            .map(|p| (p.mach, p.cd_power_on))
            .collect();
        assert_eq!(got, [(0.05, 0.4), (0.2, 0.7), (0.3, 0.6)]);
        assert_eq!(curve.warnings.len(), 2, "{:?}", curve.warnings);
        assert!(
            curve.warnings[0].starts_with("4 row(s) with a Mach or Cd"),
            "{:?}",
            curve.warnings
        );
        assert!(
            curve.warnings[0].contains("first on line 2"),
            "{:?}",
            curve.warnings
        );
        assert!(
            curve.warnings[1].contains("sorted by Mach"),
            "{:?}",
            curve.warnings
        );
    }

    #[test]
    fn real_flight_log_exports_are_sorted_and_merged() {
        // Andromeda (Aristotle Space and Aeronautics Team): Mach up and back down, Cd ≈ 0 below
        // Mach 0.05. Astra (Faraday Rocketry UPV): descending, with two repeated Mach numbers.
        for (file, text, rows, merged) in [
            (
                "andromeda_drag_coefficient.csv",
                include_str!("../../tests/data/andromeda_drag_coefficient.csv"),
                534,
                0,
            ),
            (
                "astra_drag_coefficient.csv",
                include_str!("../../tests/data/astra_drag_coefficient.csv"),
                1270,
                2,
            ),
        ] {
            let curve = parse_drag_csv(text, file, &DragOptions::default()).unwrap();
            // Astra's two repeated Mach numbers are exact repeats of their rows.
            let repeats = curve
                .warnings
                .iter()
                .any(|w| w.starts_with(&format!("{merged} row(s) exactly repeating")));
            assert!(merged == 0 || repeats, "{file}: {:?}", curve.warnings);
            let curve = parse_drag_csv(text, file, &DragOptions::default()).unwrap();
            assert!(strictly_increasing(&curve.points), "{file}");
            assert_eq!(curve.points.len(), rows - merged, "{file}");
            assert!(
                curve.warnings.iter().any(|w| w.contains("sorted by Mach")),
                "{file}"
            );
            // Every Cd of the file is still there at its Mach (the merged ones as means).
            let lines: Vec<(f64, f64)> = text
                .lines()
                .map(|l| {
                    let (m, c) = l.split_once(',').unwrap();
                    (m.parse().unwrap(), c.parse().unwrap())
                })
                .collect();
            let max = lines.iter().map(|l| l.0).fold(0.0, f64::max);
            assert_eq!(curve.points.last().unwrap().mach, max, "{file}");
        }
    }

    #[test]
    fn the_templates_own_drag_table_round_trips() {
        // What `--from 'Input!V21:Y40'` gives, computed power-off column and spare rows included.
        let text = "Mach,Power-on Cd,Base pressure coefficient,Power-off Cd\n\
                    0.1,0.4,0.15,0.43\n1.0,0.6,0.15,0.63\n,,,\n";
        let curve = parse(text, &DragOptions::default());
        assert_eq!(
            curve.points,
            [
                DragPoint {
                    mach: 0.1,
                    cd_power_on: 0.4,
                    cp_base: 0.15
                },
                DragPoint {
                    mach: 1.0,
                    cd_power_on: 0.6,
                    cp_base: 0.15
                },
            ]
        );
        assert!(curve.warnings.is_empty(), "{:?}", curve.warnings);
    }

    fn error(text: &str) -> ConvertError {
        parse_drag_csv(text, "bad.csv", &DragOptions::default()).unwrap_err()
    }

    #[test]
    fn malformed_tables_name_file_and_line() {
        let cases = [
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
            ("0.1,0.5,inf\n", Some(1), "not a finite number"),
            ("-0.1,0.5\n0.1,0\n", None, "no drag data"),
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
