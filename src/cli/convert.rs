//! `skyaero convert thrust|drag` (and `wind`, in `convert_wind`): motor and drag files (or a table inside an old workbook) into
//! SKYAERO tables, printed as CSV or put into a stage of a workbook.

use anyhow::{bail, Context, Result};
use skyaero::convert::{
    combine_power_on_off, drag_table_csv, parse_drag_csv, parse_thrust_csv, read_drag_file,
    read_thrust_file, select_motor, thrust_table_csv, BaseGeometry, CdKind, DragCurve, DragOptions,
    ForceUnit, ThrustCurve, ThrustUnits, TimeUnit,
};
use skyaero::outputs::{Format, Kind, OutputPlan};
use skyaero::read_deck;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The two converters.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// A thrust curve (.eng, .rse, .csv, or a workbook table with --from) into lbf.
    #[command(
        after_help = "Examples:\n  skyaero convert thrust AeroTech_M1939W.eng\n  \
skyaero convert thrust motors.eng --motor K1000T --into my-rocket.xlsx --stage 1 -o my-rocket-k1000.xlsx\n  \
skyaero convert thrust bench.csv --unit N --time-unit s\n  \
skyaero convert thrust old.xls --from 'Motor!A1:B40'"
    )]
    Thrust(ThrustArgs),
    /// A drag curve (plain, RASAero II or OpenRocket CSV, or a workbook table) into Mach, Cd, Cp_base.
    #[command(
        after_help = "Examples:\n  skyaero convert drag rasaero-export.csv\n  \
skyaero convert drag cd.csv --into my-rocket.xlsx --stage 1 -o my-rocket-new-drag.xlsx\n  \
skyaero convert drag --power-on on.csv --power-off off.csv --exit-area-ft2 0.0147 --sref-ft2 0.0553\n  \
skyaero convert drag 'DRAG COEFFICIENT3.2.xls' --from 'Output!A5:C60'"
    )]
    Drag(DragArgs),
    /// A wind table (CSV of altitude/speed/direction, a sounding, or a 1/7 power law) into N-S, E-W components.
    Wind(super::convert_wind::WindArgs),
}

/// Where a converted table goes, shared by both converters.
#[derive(Debug, clap::Args)]
pub struct Target {
    /// Put the table into this workbook (or deck) instead of printing CSV.
    #[arg(long, requires_all = ["stage", "output"])]
    into: Option<PathBuf>,
    /// Stage number 1..=3 for --into.
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=3))]
    stage: Option<u8>,
    /// The new workbook (.xlsx) or deck (.json, .toml) for --into; never the --into file itself.
    /// Without --into the table is printed, so -o alone is an error rather than ignored.
    #[arg(short, long, requires = "into")]
    output: Option<PathBuf>,
    /// Replace an existing -o file (it is never replaced without this).
    #[arg(long)]
    force: bool,
    /// Take the table from a workbook range ('Sheet!A1:C40') or a whole sheet ('Sheet').
    #[arg(long, value_name = "SHEET!RANGE")]
    from: Option<String>,
}

/// Arguments of `convert thrust`.
#[derive(Debug, clap::Args)]
pub struct ThrustArgs {
    /// The motor file.
    file: PathBuf,
    /// Which motor of a multi-motor file.
    #[arg(long)]
    motor: Option<String>,
    /// Thrust unit of a table whose header states none: N, kN, lbf or kgf (never guessed).
    #[arg(long, value_name = "N|kN|lbf|kgf")]
    unit: Option<ForceUnit>,
    /// Time unit of a table whose header states none: s or ms (never guessed).
    #[arg(long, value_name = "s|ms")]
    time_unit: Option<TimeUnit>,
    /// The curve is sea-level thrust (manufacturers' data; the default).
    #[arg(long, conflicts_with = "vacuum")]
    sea_level: bool,
    /// The curve is vacuum thrust.
    #[arg(long)]
    vacuum: bool,
    #[command(flatten)]
    target: Target,
}

/// Arguments of `convert drag`.
#[derive(Debug, clap::Args)]
pub struct DragArgs {
    /// The drag file (or give --power-on and/or --power-off files).
    #[arg(required_unless_present_any = ["power_on", "power_off"])]
    file: Option<PathBuf>,
    /// A power-on Cd file, combined with --power-off OFF.csv into Cd and Cp_base (model §6).
    #[arg(long, value_name = "ON.csv", conflicts_with = "file")]
    power_on: Option<PathBuf>,
    /// A power-off Cd file; alone (or as a bare flag after FILE) its Cd is converted with
    /// --cp-base and A_e, S_ref; with --power-on the two are combined.
    #[arg(long, value_name = "OFF.csv", num_args = 0..=1)]
    power_off: Option<Option<PathBuf>>,
    /// Base pressure coefficient for every row when the file has none.
    #[arg(long)]
    cp_base: Option<f64>,
    /// Nozzle exit area, ft² (for power-off conversion without --into).
    #[arg(long)]
    exit_area_ft2: Option<f64>,
    /// Reference area, ft² (for power-off conversion without --into).
    #[arg(long)]
    sref_ft2: Option<f64>,
    #[command(flatten)]
    target: Target,
}

/// Run a converter.
pub fn run(cmd: Command) -> Result<()> {
    match cmd {
        Command::Thrust(a) => thrust(a),
        Command::Drag(a) => drag(a),
        Command::Wind(a) => super::convert_wind::run(a),
    }
}

fn thrust(a: ThrustArgs) -> Result<()> {
    let units = ThrustUnits {
        time: a.time_unit,
        thrust: a.unit,
    };
    let planned = plan_output(&[&a.file], &a.target)?;
    let curves = match &a.target.from {
        Some(spec) => vec![parse_thrust_csv(
            &range_csv(&a.file, spec)?,
            &source(&a.file, spec),
            &units,
        )?],
        None => read_thrust_file(&a.file, &units)?,
    };
    let curve = select_motor(curves, a.motor.as_deref())?;
    report_motor(&curve, a.vacuum);
    let Some(into) = &a.target.into else {
        std::io::stdout()
            .lock()
            .write_all(thrust_table_csv(&curve).as_bytes())?;
        return Ok(());
    };
    let Some((stage, output, format)) = planned else {
        bail!("--into needs --stage N and -o OUTPUT");
    };
    let mut deck = read_deck(into)
        .with_context(|| format!("cannot read {}", into.display()))?
        .deck;
    let s = stage_mut(&mut deck, stage)?;
    s.thrust = curve.points.clone();
    if s.motor_name != curve.motor_name {
        eprintln!(
            "stage {stage} motor name: \"{}\" → \"{}\"",
            s.motor_name, curve.motor_name
        );
    }
    let motor_changed = s.motor_name != curve.motor_name;
    s.motor_name = curve.motor_name.clone();
    s.thrust_is_vacuum = a.vacuum;
    if let Some(wp) = curve.stated.propellant_weight_lb {
        if (wp - s.propellant_weight_lb).abs() > 0.01 * wp {
            eprintln!(
                "warning: the motor file states {wp:.3} lb of propellant but stage {stage} has W_p = {:.3} lb; \
                 Isp is ∫T dt / W_p, so check W_p",
                s.propellant_weight_lb
            );
        }
    }
    if motor_changed {
        // An acknowledgement of the old motor's disagreements says nothing about the new one.
        use skyaero::WarningCode::{MotorMismatch, TitleMotor};
        deck.acknowledged_warnings.retain(|a| {
            let stale = matches!(a.code, MotorMismatch | TitleMotor);
            if stale {
                eprintln!(
                    "dropped the acknowledgement of {} (\"{}\"): it was given for the old motor",
                    a.code.as_str(),
                    a.reason
                );
            }
            !stale
        });
    }
    let burn = curve.points.last().map_or(0.0, |p| p.time_s);
    if let Some((phase, old, new)) = skyaero::deck::fit_powered_phase(&mut deck, stage, burn) {
        eprintln!(
            "phase {phase} duration: {old:.3} s → {new:.3} s, so burnout_{stage} falls at the new \
             motor's burn time ({burn:.3} s); later phases keep their durations"
        );
    }
    write_deck(&output, format, &[&a.file, into], &deck, stage, "thrust")
}

fn drag(a: DragArgs) -> Result<()> {
    // Which file holds what: FILE (its Cd power-off with a bare --power-off), --power-off
    // OFF.csv alone, or --power-on ON.csv with or without --power-off OFF.csv.
    let (file, off_file, power_off) = match (&a.file, &a.power_on, &a.power_off) {
        (Some(f), None, None) => (f.clone(), None, false),
        (Some(f), None, Some(None)) => (f.clone(), None, true),
        (None, Some(on), None) => (on.clone(), None, false),
        (None, Some(on), Some(Some(off))) => (on.clone(), Some(off.clone()), false),
        (None, None, Some(Some(off))) => (off.clone(), None, true),
        _ => bail!(
            "give one drag FILE (with a bare --power-off if its Cd is power-off), \
             --power-off OFF.csv alone, or --power-on ON.csv --power-off OFF.csv"
        ),
    };
    if off_file.is_some() && a.target.from.is_some() {
        bail!("--from reads one table; it cannot be combined with --power-on/--power-off files");
    }
    let mut planned_inputs: Vec<&Path> = vec![&file];
    if let Some(off) = &off_file {
        planned_inputs.push(off);
    }
    let planned = plan_output(&planned_inputs, &a.target)?;
    let mut options = DragOptions {
        kind: if power_off {
            CdKind::PowerOff
        } else {
            CdKind::PowerOn
        },
        cp_base: a.cp_base,
        geometry: match (a.exit_area_ft2, a.sref_ft2) {
            (Some(e), Some(s)) => Some(BaseGeometry {
                exit_area_ft2: e,
                sref_ft2: s,
            }),
            _ => None,
        },
    };
    let deck = match &a.target.into {
        Some(into) => Some(
            read_deck(into)
                .with_context(|| format!("cannot read {}", into.display()))?
                .deck,
        ),
        None => None,
    };
    if let (Some(deck), Some(n), None) = (&deck, a.target.stage, options.geometry) {
        if let Some(s) = deck.stage(usize::from(n)) {
            options.geometry = Some(BaseGeometry {
                exit_area_ft2: s.nozzle_exit_area_ft2,
                sref_ft2: s.reference_area_ft2,
            });
        }
    }
    let curve: DragCurve = match (&a.target.from, &off_file) {
        (Some(spec), _) => {
            parse_drag_csv(&range_csv(&file, spec)?, &source(&file, spec), &options)?
        }
        (None, None) => read_drag_file(&file, &options)?,
        (None, Some(off)) => {
            // Each file is a plain Mach–Cd curve here; the pair gives Cp_base.
            let plain = DragOptions::default();
            let on_curve = read_drag_file(&file, &plain)?;
            let off_curve = read_drag_file(off, &plain)?;
            combine_power_on_off(
                (&on_curve, &file.display().to_string()),
                (&off_curve, &off.display().to_string()),
                options.geometry,
            )?
        }
    };
    for w in &curve.warnings {
        eprintln!("warning: {w}");
    }
    let shown = match &off_file {
        Some(off) => format!("{} + {}", file.display(), off.display()),
        None => file.display().to_string(),
    };
    eprintln!(
        "{shown}: {} rows, Mach {:.3} to {:.3}",
        curve.points.len(),
        curve.points.first().map_or(f64::NAN, |p| p.mach),
        curve.points.last().map_or(f64::NAN, |p| p.mach)
    );
    let (Some(mut deck), Some(into)) = (deck, &a.target.into) else {
        std::io::stdout()
            .lock()
            .write_all(drag_table_csv(&curve).as_bytes())?;
        return Ok(());
    };
    let Some((stage, output, format)) = planned else {
        bail!("--into needs --stage N and -o OUTPUT");
    };
    stage_mut(&mut deck, stage)?.drag = curve.points.clone();
    let mut inputs: Vec<&Path> = vec![&file, into];
    if let Some(off) = &off_file {
        inputs.push(off);
    }
    write_deck(&output, format, &inputs, &deck, stage, "drag")
}

/// The motor's facts as the file states them and as the table integrates them; the impulse
/// says which thrust the table is (the run's Critical Events integrate the vacuum thrust).
fn report_motor(c: &ThrustCurve, vacuum: bool) {
    let i = c.integrated();
    let s = &c.stated;
    let show = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.3}"));
    eprintln!("motor {}", c.motor_name);
    eprintln!("  {:<30} {:>14} {:>14}", "", "file states", "table gives");
    eprintln!(
        "  {:<30} {:>14} {:>14.3}",
        if vacuum {
            "vacuum total impulse, lbf·s"
        } else {
            "sea-level total impulse, lbf·s"
        },
        show(s.total_impulse_lbf_s),
        i.total_impulse_lbf_s
    );
    eprintln!(
        "  {:<30} {:>14} {:>14.3}",
        "burn time, s",
        show(s.burn_time_s),
        i.burn_time_s
    );
    eprintln!(
        "  {:<30} {:>14} {:>14.3}",
        "average thrust, lbf",
        show(s.average_thrust_lbf),
        i.average_thrust_lbf
    );
    eprintln!(
        "  {:<30} {:>14} {:>14.3}",
        "peak thrust, lbf",
        show(s.peak_thrust_lbf),
        i.peak_thrust_lbf
    );
    eprintln!(
        "  {:<30} {:>14} {:>14}",
        "propellant weight, lb",
        show(s.propellant_weight_lb),
        "—"
    );
    for w in &c.warnings {
        eprintln!("warning: {}: {w}", c.motor_name);
    }
    for d in c.discrepancies() {
        eprintln!("warning: {d}");
    }
}

/// With --into: the stage, the output and its format, checked before any work. The
/// output is a deck the user goes on to edit, so an existing file is never replaced without
/// --force; its format follows its extension (a .json --into target may become a .json deck).
fn plan_output(files: &[&Path], t: &Target) -> Result<Option<(usize, PathBuf, Format)>> {
    let Some(into) = &t.into else {
        return Ok(None);
    };
    let (Some(stage), Some(output)) = (t.stage, &t.output) else {
        bail!("--into needs --stage N and -o OUTPUT");
    };
    let mut inputs = files.to_vec();
    inputs.push(into);
    let format = OutputPlan::new(&inputs, t.force).file(
        output,
        Kind::UserFile,
        &[Format::Xlsx, Format::Json, Format::Toml],
    )?;
    Ok(Some((usize::from(stage), output.clone(), format)))
}

fn stage_mut(deck: &mut skyaero::Deck, n: usize) -> Result<&mut skyaero::deck::Stage> {
    let have = deck.stages.len();
    if n > have + 1 {
        bail!(
            "the workbook has {have} stage table(s); fill stage {} first",
            have + 1
        );
    }
    if n == have + 1 {
        let template = deck
            .stages
            .last()
            .cloned()
            .context("the workbook has no stage table")?;
        deck.stages.push(template);
    }
    Ok(&mut deck.stages[n - 1])
}

fn write_deck(
    output: &Path,
    format: Format,
    inputs: &[&Path],
    deck: &skyaero::Deck,
    stage: usize,
    what: &str,
) -> Result<()> {
    super::deck_file::write(output, format, inputs, deck)?;
    eprintln!(
        "wrote {} with the {what} table in stage {stage}",
        output.display()
    );
    Ok(())
}

fn source(file: &Path, spec: &str) -> String {
    format!("{}[{spec}]", file.display())
}

/// A workbook range as CSV text, so the file parsers read it with their own header logic.
fn range_csv(file: &Path, spec: &str) -> Result<String> {
    let rows = skyaero::files::read_range(file, spec)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in rows {
        w.write_record(&row)?;
    }
    Ok(String::from_utf8_lossy(&w.into_inner()?).into_owned())
}
