//! Drag tables in SKYAERO's form — Mach, power-on Cd, base pressure coefficient — and the
//! power-on/power-off relation between them (model §6):
//!
//! ```text
//! Cd_off = Cd_on + Cp_base · A_e / S_ref
//! ```

use serde::Serialize;

use super::error::ConvertError;

/// One row of a SKYAERO drag table: the deck's own type.
pub use crate::deck::DragPoint;

/// A drag table sorted by strictly increasing Mach, ready for SKYAERO's interpolation.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct DragCurve {
    /// The rows, sorted by Mach with no Mach repeated.
    pub points: Vec<DragPoint>,
    /// Oddities that did not stop the conversion but that a user should see, such as a Mach
    /// number repeated with a different Cd (the first row was kept).
    pub warnings: Vec<String>,
}

/// Which drag coefficient a single-Cd table holds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub enum CdKind {
    /// Cd with the motor burning (the plume fills the base): SKYAERO's table column.
    #[default]
    PowerOn,
    /// Cd with the motor off, as most tools report it; converting it needs Cp_base, A_e and
    /// S_ref.
    PowerOff,
}

/// The areas of model §6's relation, in ft².
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BaseGeometry {
    /// Nozzle exit area A_e, ft².
    pub exit_area_ft2: f64,
    /// Reference area S_ref of the drag table, ft².
    pub sref_ft2: f64,
}

/// How to read the drag coefficients of a file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct DragOptions {
    /// What an unnamed Cd column (`Cd`, `CD`, `Drag coefficient`, or the second column of a
    /// headerless table) holds. Columns named power-on or power-off are read as named.
    pub kind: CdKind,
    /// Base pressure coefficient for every row of a file that has no Cp_base column.
    pub cp_base: Option<f64>,
    /// Nozzle exit and reference areas: needed to convert power-off Cd, and to derive Cp_base
    /// from a file with both power-on and power-off columns.
    pub geometry: Option<BaseGeometry>,
}

/// The power-on Cd that, with `cp_base`, gives back `cd_off` by model §6 — so a power-off
/// table from another tool can fill SKYAERO's power-on column.
pub fn power_on_from_power_off(
    cd_off: f64,
    cp_base: f64,
    exit_area_ft2: f64,
    sref_ft2: f64,
) -> f64 {
    cd_off - cp_base * exit_area_ft2 / sref_ft2
}

/// The drag coefficients one row of a source file gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum SourceCd {
    /// One coefficient, of the kind its column names, or unnamed (`None`).
    Single(f64, Option<CdKind>),
    /// Both coefficients, as RASAero II exports them.
    Pair {
        /// Power-on Cd.
        on: f64,
        /// Power-off Cd.
        off: f64,
    },
}

/// One row of a drag source, before conversion to SKYAERO's form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SourceRow {
    /// 1-based line in the file.
    pub line: usize,
    /// Mach number.
    pub mach: f64,
    /// Drag coefficient(s).
    pub cd: SourceCd,
    /// Cp_base from the file's own column.
    pub cp_base: Option<f64>,
}

/// Converts rows sorted by strictly increasing Mach to SKYAERO's form.
pub(super) fn to_points(
    rows: &[SourceRow],
    options: &DragOptions,
    source: &str,
) -> Result<Vec<DragPoint>, ConvertError> {
    rows.iter()
        .map(|row| {
            let (cd_power_on, cp_base) = match row.cd {
                SourceCd::Pair { on, off } => {
                    let g = geometry(
                        options,
                        source,
                        "derive Cp_base from power-on and power-off Cd",
                    )?;
                    if g.exit_area_ft2 <= 0.0 {
                        return Err(ConvertError::unsupported(
                            source,
                            format!(
                                "deriving Cp_base from power-on and power-off Cd needs a \
                                 positive nozzle exit area, got {} ft²",
                                g.exit_area_ft2
                            ),
                        ));
                    }
                    (on, (off - on) * g.sref_ft2 / g.exit_area_ft2)
                }
                SourceCd::Single(cd, kind) => {
                    let cp_base = row.cp_base.or(options.cp_base);
                    match kind.unwrap_or(options.kind) {
                        CdKind::PowerOn => (cd, cp_base.unwrap_or(0.0)),
                        CdKind::PowerOff => {
                            let g = geometry(options, source, "convert power-off Cd")?;
                            let Some(cp_base) = cp_base else {
                                return Err(ConvertError::unsupported(
                                    source,
                                    "converting power-off Cd to power-on needs a base pressure \
                                     coefficient: a Cp_base column, --cp-base CP, or the \
                                     power-on curve too (--power-on ON.csv --power-off OFF.csv)",
                                ));
                            };
                            let on =
                                power_on_from_power_off(cd, cp_base, g.exit_area_ft2, g.sref_ft2);
                            if on < 0.0 {
                                return Err(ConvertError::value(
                                    source,
                                    Some(row.line),
                                    format!(
                                        "power-off Cd {cd} with Cp_base {cp_base} gives a \
                                         negative power-on Cd ({on})"
                                    ),
                                ));
                            }
                            (on, cp_base)
                        }
                    }
                }
            };
            finite_point(
                DragPoint {
                    mach: row.mach,
                    cd_power_on,
                    cp_base,
                },
                source,
                Some(row.line),
            )
        })
        .collect()
}

/// `point`, unless a conversion overflowed (a Cd near 1e308 divided by a small area ratio):
/// nothing non-finite leaves a converter.
fn finite_point(
    point: DragPoint,
    source: &str,
    line: Option<usize>,
) -> Result<DragPoint, ConvertError> {
    if point.cd_power_on.is_finite() && point.cp_base.is_finite() {
        return Ok(point);
    }
    let at = match line {
        Some(_) => String::new(),
        None => format!(" at Mach {}", point.mach),
    };
    Err(ConvertError::value(
        source,
        line,
        format!(
            "the converted power-on Cd {:?} and Cp_base {:?}{at} are not finite numbers: the \
             file's Cd is far beyond any real drag coefficient",
            point.cd_power_on, point.cp_base
        ),
    ))
}

/// The geometry the conversion `purpose` needs, validated.
fn geometry(
    options: &DragOptions,
    source: &str,
    purpose: &str,
) -> Result<BaseGeometry, ConvertError> {
    geometry_for(options.geometry, source, purpose)
}

/// `geometry`, present and valid, or an error naming how to give it: the command line's
/// `--exit-area-ft2` and `--sref-ft2`, or a workbook stage (`--into`, `--stage`) holding A_e and
/// S_ref.
fn geometry_for(
    geometry: Option<BaseGeometry>,
    source: &str,
    purpose: &str,
) -> Result<BaseGeometry, ConvertError> {
    let Some(g) = geometry else {
        return Err(ConvertError::unsupported(
            source,
            format!(
                "to {purpose}, the nozzle exit area A_e and reference area S_ref must be given: \
                 --exit-area-ft2 A_E --sref-ft2 S_REF, or --into WORKBOOK --stage N to take them \
                 from that stage"
            ),
        ));
    };
    let valid = g.exit_area_ft2.is_finite()
        && g.exit_area_ft2 >= 0.0
        && g.sref_ft2.is_finite()
        && g.sref_ft2 > 0.0;
    if !valid {
        return Err(ConvertError::unsupported(
            source,
            format!(
                "to {purpose}, the reference area must be positive and the exit area not \
                 negative; got S_ref = {} ft², A_e = {} ft²",
                g.sref_ft2, g.exit_area_ft2
            ),
        ));
    }
    Ok(g)
}

/// One SKYAERO table from a power-on and a power-off curve stored apart (how RocketPy and many
/// teams keep them): on the union of both Mach grids, Cd is the power-on curve and
/// Cp_base = (Cd_off − Cd_on)·S_ref/A_e, so that model §6 gives back the power-off curve.
///
/// Each curve is read at every Mach of the union by linear interpolation, held constant beyond
/// its ends as SKYAERO and RocketPy do; a warning says when one curve covers a shorter Mach range
/// than the other. `on` and `off` are taken as plain Mach–Cd curves (their `cd_power_on` column
/// holds the file's Cd, their Cp_base is ignored). The warnings of both are kept, prefixed by
/// their file names.
pub fn combine_power_on_off(
    on: (&DragCurve, &str),
    off: (&DragCurve, &str),
    geometry: Option<BaseGeometry>,
) -> Result<DragCurve, ConvertError> {
    let (on, on_name) = on;
    let (off, off_name) = off;
    let source = format!("{on_name} + {off_name}");
    let g = geometry_for(geometry, &source, "combine power-on and power-off Cd")?;
    if g.exit_area_ft2 <= 0.0 {
        return Err(ConvertError::unsupported(
            &source,
            format!(
                "combining power-on and power-off Cd needs a positive nozzle exit area, got {} ft²",
                g.exit_area_ft2
            ),
        ));
    }
    for (curve, name) in [(on, on_name), (off, off_name)] {
        if curve.points.is_empty() {
            return Err(ConvertError::value(name, None, "no drag data"));
        }
    }
    let mut warnings: Vec<String> = on
        .warnings
        .iter()
        .map(|w| format!("{on_name}: {w}"))
        .chain(off.warnings.iter().map(|w| format!("{off_name}: {w}")))
        .collect();
    let range = |c: &DragCurve| {
        (
            c.points.first().map_or(0.0, |p| p.mach),
            c.points.last().map_or(0.0, |p| p.mach),
        )
    };
    let (on_range, off_range) = (range(on), range(off));
    if on_range != off_range {
        warnings.push(format!(
            "the power-on curve covers Mach {} to {} and the power-off curve Mach {} to {}; each \
             is held at its end value beyond its range",
            on_range.0, on_range.1, off_range.0, off_range.1
        ));
    }
    let mut grid: Vec<f64> = on
        .points
        .iter()
        .chain(&off.points)
        .map(|p| p.mach)
        .collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let cd = |c: &DragCurve, mach: f64| {
        let xs: Vec<f64> = c.points.iter().map(|p| p.mach).collect();
        let ys: Vec<f64> = c.points.iter().map(|p| p.cd_power_on).collect();
        crate::physics::table::interpolate_clamped(&xs, &ys, mach)
    };
    let points = grid
        .into_iter()
        .map(|mach| {
            let (cd_on, cd_off) = (cd(on, mach), cd(off, mach));
            let point = DragPoint {
                mach,
                cd_power_on: cd_on,
                cp_base: (cd_off - cd_on) * g.sref_ft2 / g.exit_area_ft2,
            };
            finite_point(point, &source, None)
        })
        .collect::<Result<_, _>>()?;
    Ok(DragCurve { points, warnings })
}

/// The table as CSV with header `mach,cd_power_on,cp_base`, the columns of a workbook's drag
/// table that are inputs (its power-off column is computed from them).
pub fn drag_table_csv(curve: &DragCurve) -> String {
    let mut out = String::from("mach,cd_power_on,cp_base\n");
    for p in &curve.points {
        let n = super::table::shortest;
        out.push_str(&format!(
            "{},{},{}\n",
            n(p.mach),
            n(p.cd_power_on),
            n(p.cp_base)
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(mach: f64, cd: SourceCd, cp_base: Option<f64>) -> SourceRow {
        SourceRow {
            line: 7,
            mach,
            cd,
            cp_base,
        }
    }

    const GEOMETRY: BaseGeometry = BaseGeometry {
        exit_area_ft2: 0.05,
        sref_ft2: 0.2,
    };

    #[test]
    fn power_on_and_off_are_model_section_6() {
        let on = power_on_from_power_off(0.55, 0.4, 0.05, 0.2);
        assert!((on - 0.45).abs() < 1e-12);
        // And back: Cd_off = Cd_on + Cp_base·A_e/S_ref.
        assert!((on + 0.4 * 0.05 / 0.2 - 0.55).abs() < 1e-12);
    }

    #[test]
    fn converts_each_kind_of_row() {
        let options = DragOptions {
            kind: CdKind::PowerOff,
            cp_base: Some(0.4),
            geometry: Some(GEOMETRY),
        };
        let rows = [
            row(0.1, SourceCd::Single(0.55, None), None),
            row(0.2, SourceCd::Single(0.55, None), Some(0.8)),
            row(0.3, SourceCd::Single(0.5, Some(CdKind::PowerOn)), None),
            row(0.4, SourceCd::Pair { on: 0.5, off: 0.6 }, None),
        ];
        let points = to_points(&rows, &options, "f.csv").unwrap();
        let got: Vec<(f64, f64)> = points.iter().map(|p| (p.cd_power_on, p.cp_base)).collect();
        let want = [(0.45, 0.4), (0.35, 0.8), (0.5, 0.4), (0.5, 0.4)];
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g.0 - w.0).abs() < 1e-12 && (g.1 - w.1).abs() < 1e-12,
                "{got:?}"
            );
        }
    }

    #[test]
    fn power_on_without_cp_base_has_zero_cp_base() {
        let rows = [row(0.1, SourceCd::Single(0.5, None), None)];
        let points = to_points(&rows, &DragOptions::default(), "f.csv").unwrap();
        assert_eq!(points[0].cp_base, 0.0);
    }

    #[test]
    fn missing_inputs_for_a_conversion_are_errors() {
        let off = [row(
            0.1,
            SourceCd::Single(0.5, Some(CdKind::PowerOff)),
            None,
        )];
        let pair = [row(0.1, SourceCd::Pair { on: 0.5, off: 0.6 }, None)];
        let no_geometry = DragOptions {
            cp_base: Some(0.4),
            ..DragOptions::default()
        };
        let e = to_points(&off, &no_geometry, "f.csv").unwrap_err();
        assert!(
            e.to_string()
                .contains("must be given: --exit-area-ft2 A_E --sref-ft2 S_REF, or --into"),
            "{e}"
        );
        assert!(to_points(&pair, &no_geometry, "f.csv").is_err());
        let no_cp = DragOptions {
            geometry: Some(GEOMETRY),
            ..DragOptions::default()
        };
        let e = to_points(&off, &no_cp, "f.csv").unwrap_err();
        assert!(e.to_string().contains("base pressure coefficient"), "{e}");
        let zero_exit = DragOptions {
            geometry: Some(BaseGeometry {
                exit_area_ft2: 0.0,
                sref_ft2: 0.2,
            }),
            ..DragOptions::default()
        };
        assert!(to_points(&pair, &zero_exit, "f.csv").is_err());
        let big_cp = DragOptions {
            kind: CdKind::PowerOff,
            cp_base: Some(5.0),
            geometry: Some(GEOMETRY),
        };
        let e = to_points(&off, &big_cp, "f.csv").unwrap_err();
        assert_eq!(e.line(), Some(7));
    }

    fn curve(points: &[(f64, f64)]) -> DragCurve {
        DragCurve {
            points: points
                .iter()
                .map(|&(mach, cd_power_on)| DragPoint {
                    mach,
                    cd_power_on,
                    cp_base: 0.0,
                })
                .collect(),
            warnings: vec!["w".into()],
        }
    }

    #[test]
    fn power_on_and_off_curves_combine_on_the_union_grid() {
        let on = curve(&[(0.0, 0.40), (1.0, 0.60)]);
        let off = curve(&[(0.5, 0.60), (1.0, 0.80), (2.0, 0.70)]);
        let c = combine_power_on_off((&on, "on.csv"), (&off, "off.csv"), Some(GEOMETRY)).unwrap();
        let machs: Vec<f64> = c.points.iter().map(|p| p.mach).collect();
        assert_eq!(machs, [0.0, 0.5, 1.0, 2.0]);
        // At Mach 0.5: on 0.5 (interpolated), off 0.6 → Cp_base = 0.1 · 0.2/0.05 = 0.4.
        assert!((c.points[1].cd_power_on - 0.5).abs() < 1e-12);
        assert!((c.points[1].cp_base - 0.4).abs() < 1e-12);
        // Beyond each curve's range its end value holds: Mach 0 has off 0.6, Mach 2 has on 0.6.
        assert!((c.points[0].cp_base - 0.8).abs() < 1e-12);
        assert!((c.points[3].cd_power_on - 0.6).abs() < 1e-12);
        // Model §6 gives back the power-off curve at every grid Mach.
        for (p, off_cd) in c.points.iter().zip([0.6, 0.6, 0.8, 0.7]) {
            let back = p.cd_power_on + p.cp_base * GEOMETRY.exit_area_ft2 / GEOMETRY.sref_ft2;
            assert!((back - off_cd).abs() < 1e-12, "{p:?}");
        }
        assert_eq!(c.warnings[0], "on.csv: w");
        assert_eq!(c.warnings[1], "off.csv: w");
        assert!(
            c.warnings[2].contains("held at its end value"),
            "{:?}",
            c.warnings
        );
    }

    #[test]
    fn combining_needs_the_areas_and_names_the_options() {
        let on = curve(&[(0.0, 0.4)]);
        let e = combine_power_on_off((&on, "a.csv"), (&on, "b.csv"), None).unwrap_err();
        assert!(
            e.to_string().starts_with("a.csv + b.csv: to combine"),
            "{e}"
        );
        assert!(e.to_string().contains("--exit-area-ft2"), "{e}");
        assert!(e.to_string().contains("--into WORKBOOK --stage N"), "{e}");
        let zero = BaseGeometry {
            exit_area_ft2: 0.0,
            sref_ft2: 1.0,
        };
        assert!(combine_power_on_off((&on, "a"), (&on, "b"), Some(zero)).is_err());
        let empty = DragCurve::default();
        assert!(combine_power_on_off((&on, "a"), (&empty, "b"), Some(GEOMETRY)).is_err());
    }

    #[test]
    fn writes_the_table_with_its_header() {
        let curve = DragCurve {
            points: vec![DragPoint {
                mach: 0.5,
                cd_power_on: 0.42,
                cp_base: 0.1,
            }],
            warnings: Vec::new(),
        };
        assert_eq!(
            drag_table_csv(&curve),
            "mach,cd_power_on,cp_base\n0.5,0.42,0.1\n"
        );
    }
}
