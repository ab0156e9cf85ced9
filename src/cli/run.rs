//! `skyaero run`: read a deck, fly it, write the output workbook (and JSON / CSV on request).

use anyhow::{Context, Result};
use skyaero::deck::{Acknowledged, EventMode, FlightModel};
use skyaero::outputs::{Format, Kind, OutputPlan, OutputSet};
use skyaero::{Fidelity, WindComponent};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `skyaero run`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  skyaero run samples/manual-single-stage.xlsx\n  \
skyaero run my-rocket.xlsm -o results.xlsx --json - --csv out/\n  \
skyaero run old-vba-run.xlsx --vba-compatible"
)]
pub struct Args {
    /// Input: .xlsx, .xlsm, .xls, .ods workbook, or a .json/.toml deck.
    input: PathBuf,
    /// Output workbook [default: <input stem>.skyaero.xlsx beside the input].
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also write the JSON summary to FILE, or to standard output with "-".
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
    /// Also write solution.csv and events.csv into DIR.
    #[arg(long, value_name = "DIR")]
    csv: Option<PathBuf>,
    /// Time events as SKYAERO's VBA does (end of step, the slides' estimates, two-layer air).
    #[arg(long)]
    vba_compatible: bool,
    /// Replace existing output files even when they are not skyaero results.
    #[arg(long)]
    force: bool,
    /// Which wind runs to fly [default: the workbook's wind selector]: both (in-plane and
    /// cross-plane runs combined into one impact point), in-plane, cross or none.
    #[arg(long, value_name = "WIND")]
    wind: Option<WindArg>,
    /// A label map (TOML: "deck key" = "cell or label") placing inputs of a customised
    /// workbook; `skyaero inspect WORKBOOK --labels-template` writes a starting one.
    #[arg(long, value_name = "FILE")]
    labels: Option<PathBuf>,
    #[arg(long, value_name = "FILE", help = super::maps::HELP)]
    map: Vec<PathBuf>,
    /// The equations of motion [default: the deck's `options.model`, planar]: planar (SKYAERO's
    /// superposed wind runs), 3d (one flight with the whole wind vector and the Earth's
    /// rotation), or both (the planar outputs, and the two impact points compared).
    #[arg(long, value_name = "MODEL")]
    model: Option<ModelArg>,
}

/// The `--model` choices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModelArg {
    /// SKYAERO's planar point mass, wind runs superposed.
    Planar,
    /// The three-dimensional point mass.
    #[value(name = "3d")]
    ThreeD,
    /// Both: the planar run's outputs with the 3-D impact point beside it.
    Both,
}

/// The `--wind` choices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum WindArg {
    /// The in-plane and the cross-plane runs, combined.
    Both,
    /// The in-plane component (the selector's TRUE).
    InPlane,
    /// The cross-plane component (FALSE).
    Cross,
    /// No wind.
    None,
}

impl From<WindArg> for WindComponent {
    fn from(w: WindArg) -> Self {
        match w {
            WindArg::Both => WindComponent::Both,
            WindArg::InPlane => WindComponent::InPlane,
            WindArg::Cross => WindComponent::CrossPlane,
            WindArg::None => WindComponent::None,
        }
    }
}

/// The selector as the workbook writes it.
pub fn wind_name(w: WindComponent) -> &'static str {
    match w {
        WindComponent::Both => "both components",
        WindComponent::InPlane => "in-plane",
        WindComponent::CrossPlane => "cross-plane",
        WindComponent::None => "no",
    }
}

/// `<stem>.skyaero.xlsx` beside the input.
pub fn default_output(input: &Path) -> PathBuf {
    let stem = input
        .file_stem()
        .map_or_else(|| "skyaero".into(), |s| s.to_string_lossy().into_owned());
    input.with_file_name(format!("{stem}.skyaero.xlsx"))
}

/// Run the subcommand.
pub fn run(args: Args) -> Result<()> {
    let started = std::time::Instant::now();
    // Every output is checked before any work: the command fails whole or succeeds whole.
    // A missing input is named as such, before its default output's directory is looked at.
    super::input_file(
        &args.input,
        &format!(
            "name a file in it, or fly every deck in it with `skyaero batch {}`",
            args.input.display()
        ),
    )?;
    let mut plan = OutputPlan::new(&[&args.input], args.force);
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.input));
    plan.file(&output, Kind::Result, &[Format::Xlsx])?;
    let to_stdout = args.json.as_deref() == Some(Path::new("-"));
    if let (Some(json), false) = (&args.json, to_stdout) {
        plan.file(json, Kind::Result, &[Format::Json])?;
    }
    let csv = match &args.csv {
        Some(dir) => Some(plan.directory(dir, &["solution.csv", "events.csv"], Kind::Result)?),
        None => None,
    };
    super::maps::plan(&mut plan, &args.map)?;
    let map = super::inspect::label_map(args.labels.as_deref())?;
    let read = skyaero::read_deck_with_labels(&args.input, &map)
        .with_context(|| format!("cannot read {}", args.input.display()))?;
    let mut deck = read.deck;
    if args.vba_compatible {
        deck.options.event_mode = EventMode::VbaCompatible;
    }
    if let Some(w) = args.wind {
        deck.wind.component = w.into();
    }
    match args.model {
        Some(ModelArg::Planar) => deck.options.model = FlightModel::Planar,
        Some(ModelArg::ThreeD) => deck.options.model = FlightModel::ThreeD,
        Some(ModelArg::Both) | None => {}
    }
    super::maps::need_site(&args.map, &deck, &args.input)?;
    let prepared = skyaero::Prepared::with_provenance(deck, read.provenance)
        .with_context(|| format!("cannot read {}", args.input.display()))?;
    let run = match args.model {
        Some(ModelArg::Both) => prepared.fly_both_models(Fidelity::Full).map(|(p, _)| p),
        _ => prepared.fly(Fidelity::Full),
    }
    .with_context(|| format!("cannot fly {}", args.input.display()))?;
    let flight = run.primary();
    let deck = run.deck();
    // Text outputs are assembled before the first file is written.
    let solution = skyaero::solution_csv(&run)?;
    let events = skyaero::events_csv(&run)?;
    // Every file is staged and renamed into place only when all are complete: a failure
    // (a full disk) leaves none of them.
    let mut set = OutputSet::new(&[&args.input]);
    set.stage_with(&output, |temp| {
        skyaero::write_output(temp, &[&args.input], &run)
            .with_context(|| format!("cannot write {}", output.display()))
    })?;
    let summary = args.json.as_ref().map(|_| skyaero::summary_json(&run));
    if let (Some(json), Some(text), false) = (&args.json, &summary, to_stdout) {
        set.stage(json, text.as_bytes())?;
    }
    let boosters = skyaero::report::booster_summaries(&run);
    for m in &args.map {
        super::maps::stage(&mut set, m, |w, f| {
            skyaero::map::write_run_map(w, f, &run, &boosters)
        })?;
    }
    let mut created = None;
    if let (Some(dir), Some(files)) = (&args.csv, &csv) {
        if !dir.exists() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create the directory {}", dir.display()))?;
            created = Some(dir);
        }
        let staged = set
            .stage(&files[0], solution.as_bytes())
            .and_then(|_| set.stage(&files[1], events.as_bytes()));
        if let Err(e) = staged {
            remove_created(created);
            return Err(e.into());
        }
    }
    if let Err(e) = set.commit() {
        remove_created(created);
        return Err(e.into());
    }
    if let (Some(text), true) = (&summary, to_stdout) {
        writeln!(std::io::stdout().lock(), "{text}")?;
    }
    let mut out: Box<dyn Write> = if to_stdout {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout())
    };
    let a = &flight.apogee;
    let i = &flight.impact;
    writeln!(out, "{}: {}", args.input.display(), deck.title)?;
    writeln!(
        out,
        "  apogee {:.1} ft MSL at {:.3} s, range {:.1} ft",
        a.altitude_ft, a.time_s, a.range_ft
    )?;
    writeln!(
        out,
        "  impact at {:.3} s, range {:.1} ft, {:.1} ft/s",
        i.time_s, i.range_ft, i.velocity_fps
    )?;
    let p = run.impact();
    if !run.model().is_planar() {
        writeln!(
            out,
            "  predicted impact (3-D model: the whole wind vector and the Earth's rotation in \
             one flight): {:.1} ft downrange, {:.1} ft crossrange (trajectory azimuth {:.1}° \
             clockwise from north); {} of the launcher",
            p.point.downrange_ft,
            p.point.crossrange_ft,
            super::directions::bearing(p.azimuth_deg),
            super::directions::compass(p.point.north_ft, p.point.east_ft)
        )?;
    } else if p.wind != WindComponent::None {
        writeln!(
            out,
            "  predicted impact ({} wind, Coriolis applied): {:.1} ft downrange, {:.1} ft \
             crossrange (trajectory azimuth {:.1}° clockwise from north); {} of the launcher",
            wind_name(p.wind),
            p.point.downrange_ft,
            p.point.crossrange_ft,
            super::directions::bearing(p.azimuth_deg),
            super::directions::compass(p.point.north_ft, p.point.east_ft)
        )?;
    } else {
        writeln!(
            out,
            "  predicted impact (Coriolis applied): {} of the launcher",
            super::directions::compass(p.point.north_ft, p.point.east_ft)
        )?;
    }
    if let Some(c) = run.model_comparison() {
        writeln!(
            out,
            "  3-D model: impact {:.1} ft downrange, {:.1} ft crossrange; {:.1} ft from the \
             planar impact point ({:+.1} ft downrange, {:+.1} ft crossrange), {:.2} % of the range",
            c.three_d.downrange_ft,
            c.three_d.crossrange_ft,
            c.difference_ft,
            c.downrange_difference_ft,
            c.crossrange_difference_ft,
            100.0 * c.share_of_range
        )?;
    }
    if let Some(site) = skyaero::geodesy::LaunchSite::of(deck) {
        let g = site.place(p.point.north_ft, p.point.east_ft);
        writeln!(
            out,
            "  predicted impact at {:.6}° {}, {:.6}° {} (WGS-84)",
            g.latitude_deg.abs(),
            if g.latitude_deg < 0.0 { "S" } else { "N" },
            g.longitude_deg.abs(),
            if g.longitude_deg < 0.0 { "W" } else { "E" }
        )?;
    }
    for b in &boosters {
        match &b.error {
            None => writeln!(
                out,
                "  stage {} booster ({:.1} lb, dropped at {:.3} s): impact at {:.3} s, {:.1} ft \
                 downrange, {:.1} ft crossrange, {:.1} ft/s; {} of the launcher",
                b.stage,
                b.weight_lb,
                b.separation_time_s,
                b.time_s,
                b.downrange_ft,
                b.crossrange_ft,
                b.impact_speed_fps,
                super::directions::compass(b.north_ft, b.east_ft)
            )?,
            Some(e) => writeln!(
                out,
                "  stage {} booster (dropped at {:.3} s): not flown to the ground: {e}",
                b.stage, b.separation_time_s
            )?,
        }
    }
    let acknowledged = Acknowledged::new(run.warnings(), &run.deck().acknowledged_warnings);
    for w in acknowledged.open() {
        writeln!(out, "  warning: {w}")?;
    }
    if let Some(line) = acknowledged.summary_line() {
        writeln!(out, "  {line}")?;
    }
    for note in acknowledged.unraised_notes() {
        writeln!(out, "  note: {note}")?;
    }
    for m in &args.map {
        writeln!(out, "  wrote the map {}", m.display())?;
    }
    writeln!(
        out,
        "  wrote {} ({} Solution rows) in {:.1} ms",
        output.display(),
        flight.rows.len(),
        started.elapsed().as_secs_f64() * 1e3
    )?;
    Ok(())
}

/// Remove the `--csv` directory this command created, when the outputs it was made for were not
/// written (it is empty then: its files were only staged).
fn remove_created(dir: Option<&PathBuf>) {
    if let Some(d) = dir {
        let _ = std::fs::remove_dir(d);
    }
}
