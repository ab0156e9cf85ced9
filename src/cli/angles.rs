//! `skyaero angles`: launcher QE and azimuth for a desired impact point (model §11, manual
//! §3.3), by the manual's procedure with runs of its own, then refined in a closed loop until
//! the full two-component flight lands within the tolerance of the target.

use super::directions::bearing;
use anyhow::{Context, Result};
use skyaero::angles::{launcher_settings, AnglesRequest};
use skyaero::outputs::{Format, Kind, OutputPlan, OutputSet};
use skyaero::read_deck_with_labels;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `skyaero angles`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  skyaero angles samples/manual-wind.xlsx --downrange 1500\n  \
skyaero angles my-rocket.xlsx --downrange 2000 --crossrange -300 --tilts 0,2,4,6,8,10 -o angles.xlsx --json -"
)]
pub struct Args {
    /// Input: a workbook (or JSON/TOML deck) with its wind table.
    input: PathBuf,
    /// Desired impact downrange along the trajectory azimuth, ft.
    #[arg(long, value_name = "FT", allow_negative_numbers = true)]
    downrange: f64,
    /// Desired impact crossrange, ft (positive to the right of the trajectory plane).
    #[arg(
        long,
        value_name = "FT",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    crossrange: f64,
    /// Tilts (90° − QE) of the sweeps, deg.
    #[arg(long, value_delimiter = ',', default_value = "0,2,4,6,8")]
    tilts: Vec<f64>,
    /// Stop when the achieved impact is this close to the target, ft.
    #[arg(long, value_name = "FT", default_value_t = 10.0)]
    tolerance: f64,
    /// Write the launcher angles workbook (Input and the Figure 15 sheet as flown).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also write the JSON summary to FILE, or to standard output with "-".
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
    /// Replace existing output files even when they are not skyaero results.
    #[arg(long)]
    force: bool,
    #[arg(long, value_name = "FILE", help = super::maps::HELP)]
    map: Vec<PathBuf>,
    /// A label map (TOML: "deck key" = "cell or label") placing inputs of a customised
    /// workbook; `skyaero inspect WORKBOOK --labels-template` writes a starting one.
    #[arg(long, value_name = "FILE")]
    labels: Option<PathBuf>,
}

/// Run the subcommand.
pub fn run(args: Args) -> Result<()> {
    let started = std::time::Instant::now();
    // Every output is checked before any work.
    let mut plan = OutputPlan::new(&[&args.input], args.force);
    if let Some(out) = &args.output {
        plan.file(out, Kind::Result, &[Format::Xlsx])?;
    }
    if let Some(json) = args.json.as_deref().filter(|j| *j != Path::new("-")) {
        plan.file(json, Kind::Result, &[Format::Json])?;
    }
    super::maps::plan(&mut plan, &args.map)?;
    super::input_file(&args.input, "name a workbook or deck in it")?;
    let labels = super::inspect::label_map(args.labels.as_deref())?;
    let prepared = read_deck_with_labels(&args.input, &labels)
        .and_then(|r| r.prepare())
        .with_context(|| format!("cannot read {}", args.input.display()))?;
    let deck = prepared.deck();
    super::maps::need_site(&args.map, deck, &args.input)?;
    if deck.wind.profile.is_empty() {
        eprintln!("note: the deck has no wind table; the procedure flies without wind");
    }
    let request = AnglesRequest {
        downrange_ft: args.downrange,
        crossrange_ft: args.crossrange,
        tilts_deg: args.tilts.clone(),
        tolerance_ft: args.tolerance,
        ..AnglesRequest::default()
    };
    let s = launcher_settings(&prepared, &request)
        .with_context(|| format!("no launcher setting for {}", args.input.display()))?;
    // Both outputs are renamed into place together, or neither is.
    let mut set = OutputSet::new(&[&args.input]);
    if let Some(out) = &args.output {
        set.stage_with(out, |temp| {
            skyaero::angles::write_angles_output(temp, &[&args.input], &s)
                .with_context(|| format!("cannot write {}", out.display()))
        })?;
    }
    for m in &args.map {
        super::maps::stage(&mut set, m, |w, f| {
            skyaero::map::write_angles_map(w, f, &s, args.downrange, args.crossrange)
        })?;
    }
    let to_stdout = args.json.as_deref() == Some(Path::new("-"));
    let text = args.json.as_ref().map(|_| skyaero::angles::angles_json(&s));
    if let (Some(json), Some(text), false) = (&args.json, &text, to_stdout) {
        set.stage(json, text.as_bytes())?;
    }
    set.commit()?;
    if let (Some(text), true) = (&text, to_stdout) {
        writeln!(std::io::stdout().lock(), "{text}")?;
    }
    let mut out: Box<dyn Write> = if to_stdout {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout())
    };
    let m = &s.manual;
    writeln!(out, "{}: {}", args.input.display(), deck.title)?;
    writeln!(
        out,
        "  target {:.1} ft downrange, {:.1} ft crossrange (trajectory azimuth {:.1}° clockwise \
         from north); launcher azimuths below are true bearings, clockwise from north",
        args.downrange,
        args.crossrange,
        bearing(deck.initial.azimuth_deg)
    )?;
    writeln!(
        out,
        "  manual procedure (Figure 15): D_c {:.1} ft, T_C {:.4}°, T_I {:.4}°, T_T {:.4}° -> QE {:.4}°, azimuth {:.4}°",
        s.sheet.cross_displacement_ft,
        m.cross_tilt_deg,
        m.in_plane_tilt_deg,
        m.total_tilt_deg,
        m.quadrant_elevation_deg,
        bearing(m.launcher_azimuth_deg)
    )?;
    for it in &s.iterations {
        writeln!(
            out,
            "  flight {}: QE {:.4}°, azimuth {:.4}° -> {:.1} ft downrange, {:.1} ft crossrange, miss {:.1} ft",
            it.iteration,
            it.qe_deg,
            bearing(it.launcher_azimuth_deg),
            it.achieved_downrange_ft,
            it.achieved_crossrange_ft,
            it.miss_ft
        )?;
    }
    let last = s.last();
    writeln!(
        out,
        "  set the launcher to QE {:.4}° and azimuth {:.4}° (within {:.1} ft of the target)",
        last.qe_deg,
        bearing(last.launcher_azimuth_deg),
        last.miss_ft
    )?;
    for m in &args.map {
        writeln!(out, "  wrote the map {}", m.display())?;
    }
    let ms = started.elapsed().as_secs_f64() * 1e3;
    match &args.output {
        Some(o) => writeln!(out, "  wrote {} in {ms:.0} ms", o.display())?,
        None => writeln!(out, "  solved in {ms:.0} ms")?,
    }
    Ok(())
}
