//! `skyaero dispersion`: a Monte Carlo impact dispersion study, or one shard of it, and
//! `skyaero dispersion merge`, which combines shards into exactly the single study's results.

use super::progress::{bar, pool};
use anyhow::{bail, Context, Result};
use skyaero::dispersion::DispersionWorkbook;
use skyaero::dispersion::{
    read_dispersion_table, runs_for_bound, shard_range, Exceedance, HazardOptions, RunRecord,
    RunsReader, RunsWriter, Scenario, Statistics, Study, StudyAccumulator, StudyHeader,
    StudyStatistics, Uncertainties,
};
use skyaero::outputs::{Format, Kind, OutputPlan, OutputSet};
use skyaero::Run;
use std::fs::File;
use std::io::{BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `skyaero dispersion`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
#[command(
    after_help = "Examples:\n  skyaero dispersion rocket.xlsx --runs 20000 --seed 7\n  \
skyaero dispersion rocket.xlsx --uncertainties u.toml --runs 100000 --shard 3/8 -o shard-3.xlsx\n  \
skyaero dispersion rocket.xlsx --runs 40000 --scenario nominal,ballistic --radius 5000,2km --ceiling-ft 49000\n  \
skyaero dispersion merge shard-*.xlsx -o study.xlsx --json -"
)]
pub struct Args {
    #[command(subcommand)]
    merge: Option<Merge>,
    #[command(flatten)]
    study: StudyArgs,
}

#[derive(Debug, clap::Subcommand)]
enum Merge {
    /// Combine shard outputs (their .xlsx or .runs.csv) into the whole study's statistics.
    #[command(
        after_help = "Examples:\n  skyaero dispersion merge shard-*.xlsx -o study.xlsx\n  \
skyaero dispersion merge shard-1.runs.csv shard-2.runs.csv -o study.xlsx --json study.json"
    )]
    Merge(MergeArgs),
}

#[derive(Debug, clap::Args)]
struct StudyArgs {
    /// Input workbook or deck.
    #[arg(required = true)]
    input: Option<PathBuf>,
    /// Runs of the whole study (all shards).
    #[arg(long, required = true)]
    runs: Option<u64>,
    /// Seed: the same seed gives the same runs on any machine, thread count or sharding.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads [default: one per core].
    #[arg(short = 'j', long, value_name = "N")]
    jobs: Option<usize>,
    /// Fly only shard K of M (K = 0..M-1), e.g. --shard $SLURM_ARRAY_TASK_ID/8.
    #[arg(long, value_name = "K/M")]
    shard: Option<String>,
    /// The uncertainties as TOML or JSON (default: the input sheet's Dispersion table).
    #[arg(long, value_name = "FILE")]
    uncertainties: Option<PathBuf>,
    /// Output workbook [default: <input stem>.dispersion.xlsx]; the runs go to <OUT stem>.runs.csv.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Also write the statistics as JSON to FILE, or to standard output with "-".
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
    /// Fly every run exactly as `run` does (slower) instead of the fast path, which agrees with
    /// it to 1e-6 relative on apogee and 1 ft on impact.
    #[arg(long)]
    exact: bool,
    /// Replace existing output files even when they are not skyaero results.
    #[arg(long)]
    force: bool,
    /// Which wind runs each run flies [default: the workbook's wind selector]: both (in-plane
    /// and cross-plane runs and a no-wind reference, combined into one impact point as `run`
    /// does), in-plane, cross or none.
    #[arg(long, value_name = "WIND")]
    wind: Option<super::run::WindArg>,
    /// The equations of motion every run flies [default: the deck's, planar]: planar or 3d.
    #[arg(long, value_name = "MODEL")]
    model: Option<super::run::ModelArg>,
    /// The failure cases each run flies with the same draws, each with its own statistics:
    /// nominal, drogue-fails, main-fails, ballistic (no chute opens); repeat or separate by
    /// commas [default: nominal].
    #[arg(long, value_name = "CASE", value_delimiter = ',')]
    scenario: Vec<String>,
    #[command(flatten)]
    hazard: HazardArgs,
    #[arg(long, value_name = "FILE", help = super::maps::HELP)]
    map: Vec<PathBuf>,
    /// The range as GeoJSON polygons (longitude, latitude): count the impacts outside it and
    /// show them on the map and the plot. Needs the launch site's longitude.
    #[arg(long, value_name = "FILE.geojson")]
    boundary: Option<PathBuf>,
    /// Also draw a map of the study as a PNG (impacts, ellipses, mean, launcher, boundary).
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
    /// A label map (TOML: "deck key" = "cell or label") placing inputs of a customised
    /// workbook; `skyaero inspect WORKBOOK --labels-template` writes a starting one.
    #[arg(long, value_name = "FILE")]
    labels: Option<PathBuf>,
}

/// The hazard figures asked of a study or merge.
#[derive(Debug, clap::Args)]
struct HazardArgs {
    /// The share of impacts the keep-out radius holds.
    #[arg(long, value_name = "SHARE", default_value_t = 0.997)]
    containment: f64,
    /// Report P(landing beyond R) from the launcher, with its 95 % interval, for each radius:
    /// feet, or with a unit (ft, m, km, mi, nmi), e.g. --radius 3000,1.5km.
    #[arg(long, value_name = "R,...", value_delimiter = ',')]
    radius: Vec<String>,
    /// Report P(apogee above H ft MSL), with its 95 % interval.
    #[arg(long, value_name = "H")]
    ceiling_ft: Option<f64>,
}

impl HazardArgs {
    fn options(&self) -> Result<HazardOptions> {
        if !(self.containment > 0.0 && self.containment <= 1.0) {
            bail!(
                "--containment {}: expected a share of the impacts in (0, 1], e.g. 0.997",
                self.containment
            );
        }
        let radii_ft = self
            .radius
            .iter()
            .map(|r| parse_length_ft(r))
            .collect::<Result<Vec<f64>>>()?;
        if let Some(h) = self.ceiling_ft.filter(|h| !h.is_finite()) {
            bail!("--ceiling-ft {h}: expected an altitude in ft MSL, e.g. 49000");
        }
        Ok(HazardOptions {
            containment: self.containment,
            radii_ft,
            ceiling_ft: self.ceiling_ft,
            ..HazardOptions::default()
        })
    }
}

/// A distance in feet from "3000", "3000ft", "900 m", "1.5km", "2mi" or "1nmi".
fn parse_length_ft(s: &str) -> Result<f64> {
    let t = s.trim();
    let split = t.find(|c: char| c.is_ascii_alphabetic()).unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let factor = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "ft" => 1.0,
        "m" => 1.0 / 0.3048,
        "km" => 1000.0 / 0.3048,
        "mi" => 5280.0,
        "nmi" => 1852.0 / 0.3048,
        other => bail!("--radius {s:?}: unknown unit {other:?} (use ft, m, km, mi or nmi)"),
    };
    let v: f64 = number.trim().parse().map_err(|_| {
        anyhow::anyhow!("--radius {s:?}: expected a distance such as 3000 or 1.5km")
    })?;
    if !(v.is_finite() && v >= 0.0) {
        bail!("--radius {s:?}: expected a distance ≥ 0");
    }
    Ok(v * factor)
}

/// The scenarios named on the command line, in order, each once.
fn parse_scenarios(names: &[String]) -> Result<Vec<Scenario>> {
    let mut out = Vec::new();
    for n in names.iter().filter(|n| !n.trim().is_empty()) {
        let s = Scenario::from_name(n).with_context(|| {
            format!(
                "--scenario {n:?}: expected one of {}",
                Scenario::ALL.map(Scenario::name).join(", ")
            )
        })?;
        if !out.contains(&s) {
            out.push(s);
        }
    }
    Ok(out)
}

#[derive(Debug, clap::Args)]
struct MergeArgs {
    /// The shards' workbooks or runs files, every shard of one study.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Output workbook; the merged runs go to <OUT stem>.runs.csv.
    #[arg(short, long, required = true)]
    output: PathBuf,
    /// Also write the statistics as JSON to FILE, or to standard output with "-".
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
    /// Replace existing output files even when they are not skyaero results.
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    hazard: HazardArgs,
}

/// The `--json` document.
#[derive(serde::Serialize)]
struct Report<'a> {
    study: StudyInfo<'a>,
    /// The nominal deck flown as `run` flies it (a study that flew its runs; not a merge).
    #[serde(skip_serializing_if = "Option::is_none")]
    nominal: Option<Nominal<'a>>,
    /// The uncertainties that change nothing in the nominal deck.
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    uncertainty_warnings: &'a [skyaero::Warning],
    /// The first scenario's flight statistics, at the top level as a one-scenario study has
    /// always had them.
    #[serde(flatten)]
    statistics: &'a Statistics,
    /// Every scenario's statistics, each with its boosters'.
    scenarios: &'a [skyaero::dispersion::ScenarioStatistics],
    workbook: String,
    runs_csv: String,
    /// The impacts outside `--boundary`.
    #[serde(skip_serializing_if = "Option::is_none")]
    boundary: Option<&'a BoundaryReport>,
}

/// How many impacts landed outside the range boundary: the first scenario's at the top level,
/// as the study's other figures are, and every scenario's in `scenarios`.
#[derive(serde::Serialize)]
struct BoundaryReport {
    file: String,
    #[serde(flatten)]
    first: BoundaryCount,
    scenarios: Vec<BoundaryCount>,
}

/// One scenario's impacts outside the boundary, with the exact 95 % interval of the share.
#[derive(Clone, Copy, serde::Serialize)]
struct BoundaryCount {
    scenario: Scenario,
    outside: u64,
    runs: u64,
    share_outside: f64,
    /// Clopper–Pearson, as the study's other probabilities.
    share_outside_interval: (f64, f64),
}

/// The nominal flight in the study's JSON: what `run --json` reports for the deck.
#[derive(serde::Serialize)]
struct Nominal<'a> {
    apogee: &'a skyaero::flight::EventPoint,
    impact: &'a skyaero::ImpactPoint,
    impact_speed_fps: f64,
    warnings: &'a [skyaero::Warning],
    /// The stages the nominal flight drops, each flown to the ground.
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    boosters: &'a [skyaero::flight::BoosterImpact],
}

impl<'a> Nominal<'a> {
    fn of(run: &'a Run, boosters: &'a [skyaero::flight::BoosterImpact]) -> Nominal<'a> {
        Nominal {
            apogee: run.apogee(),
            impact: run.impact(),
            impact_speed_fps: run.primary().impact.velocity_fps,
            warnings: run.warnings(),
            boosters,
        }
    }
}

#[derive(serde::Serialize)]
struct StudyInfo<'a> {
    title: &'a str,
    seed: u64,
    runs: u64,
    shard: u64,
    shards: u64,
    wind: skyaero::WindComponent,
    scenarios: Vec<Scenario>,
    boosters: &'a [u8],
    hazard: &'a HazardOptions,
}

/// Run the subcommand: exit 1 when any run of the study failed (the runs are listed), 0 when
/// every run flew.
pub fn run(args: Args) -> Result<ExitCode> {
    let failed = match args.merge {
        Some(Merge::Merge(m)) => merge(m)?,
        None => study(args.study)?,
    };
    Ok(if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// `OUT.xlsx` → `OUT.runs.csv`.
fn runs_path(output: &Path) -> PathBuf {
    output.with_extension("runs.csv")
}

/// Every output of a study or merge — the workbook, its runs CSV, the JSON report — checked
/// before any run is flown or read, so the command fails whole or succeeds whole.
fn plan_outputs(
    inputs: &[&Path],
    output: &Path,
    json: Option<&Path>,
    force: bool,
) -> Result<OutputPlan> {
    let mut plan = OutputPlan::new(inputs, force);
    plan.file(output, Kind::Result, &[Format::Xlsx])?;
    plan.file(&runs_path(output), Kind::Result, &[Format::Csv])?;
    if let Some(json) = json.filter(|j| *j != Path::new("-")) {
        plan.file(json, Kind::Result, &[Format::Json])?;
    }
    Ok(plan)
}

fn parse_shard(s: &str) -> Result<(u64, u64)> {
    let bad = || format!("--shard {s:?}: expected K/M with 0 ≤ K < M, e.g. 0/4");
    let (k, m) = s.split_once('/').with_context(bad)?;
    let (k, m): (u64, u64) = (
        k.trim().parse().with_context(bad)?,
        m.trim().parse().with_context(bad)?,
    );
    if m == 0 || k >= m {
        bail!(bad());
    }
    Ok((k, m))
}

/// Fly a study (or a shard); returns how many of its runs failed.
fn study(a: StudyArgs) -> Result<u64> {
    let started = Instant::now();
    let (Some(input), Some(runs)) = (a.input.clone(), a.runs) else {
        bail!("give the input and --runs");
    };
    if runs == 0 {
        bail!("--runs 0: a study needs at least one run (e.g. --runs 1000)");
    }
    let (shard, shards) = a
        .shard
        .as_deref()
        .map(parse_shard)
        .transpose()?
        .unwrap_or((0, 1));
    // A missing input is named as such, before its default output's directory is looked at.
    super::input_file(&input, "name the workbook or deck of the study")?;
    let output = a.output.clone().unwrap_or_else(|| {
        let stem = input
            .file_stem()
            .map_or("skyaero".into(), |s| s.to_string_lossy().into_owned());
        let name = if shards > 1 {
            format!("{stem}.dispersion-{shard}-of-{shards}.xlsx")
        } else {
            format!("{stem}.dispersion.xlsx")
        };
        input.with_file_name(name)
    });
    let mut inputs = vec![input.as_path()];
    inputs.extend(a.uncertainties.as_deref());
    inputs.extend(a.boundary.as_deref());
    let mut plan = plan_outputs(&inputs, &output, a.json.as_deref(), a.force)?;
    super::maps::plan(&mut plan, &a.map)?;
    if let Some(png) = &a.plot {
        plan.file(png, Kind::Result, &[Format::Png])?;
    }
    let boundary = a
        .boundary
        .as_deref()
        .map(skyaero::geodesy::boundary::Boundary::read)
        .transpose()?;
    let map = super::inspect::label_map(a.labels.as_deref())?;
    let read = skyaero::read_deck_with_labels(&input, &map)
        .with_context(|| format!("cannot read {}", input.display()))?;
    let mut need_site = a.map.clone();
    need_site.extend(a.boundary.clone());
    super::maps::need_site(&need_site, &read.deck, &input)?;
    let mut deck = read.deck;
    if let Some(w) = a.wind {
        deck.wind.component = w.into();
    }
    match a.model {
        Some(super::run::ModelArg::Planar) => {
            deck.options.model = skyaero::deck::FlightModel::Planar
        }
        Some(super::run::ModelArg::ThreeD) => {
            deck.options.model = skyaero::deck::FlightModel::ThreeD
        }
        Some(super::run::ModelArg::Both) => bail!(
            "a dispersion study flies one model: give --model planar or --model 3d (`skyaero run \
             --model both` compares the two)"
        ),
        None => {}
    }
    let uncertainties = match &a.uncertainties {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            Uncertainties::parse(&text, &path.display().to_string())?
        }
        None => read_dispersion_table(&input)?.with_context(|| {
                format!(
                    "{} has no Dispersion table on its input sheet: add one or give --uncertainties FILE",
                    input.display()
                )
            })?,
    };
    uncertainties.check(deck.stages.len()).with_context(|| {
        format!(
            "cannot use the uncertainties of {}",
            a.uncertainties.as_deref().unwrap_or(&input).display()
        )
    })?;
    let hazard = a.hazard.options()?;
    let scenarios = parse_scenarios(&a.scenario)?;
    // An uncertainty the deck does not fly is not an error, but the study would not show the
    // spread the user meant: say so in the report and the JSON.
    let inert = uncertainties.inert(&deck);
    let mut study = Study {
        nominal: deck,
        provenance: read.provenance,
        uncertainties,
        seed: a.seed,
        runs,
        exact: a.exact,
        scenarios,
        boosters: Vec::new(),
    };
    // Every run starts from the nominal deck: one that cannot fly is refused before any run
    // (its error is the deck's, not a flight's, so the exit status says "unusable input").
    let nominal = study.fly_nominal().map_err(|e| {
        anyhow::anyhow!(
            "{}: the nominal deck does not fly, so no run of the study can start from it: {}",
            input.display(),
            skyaero::files::error_with_causes(&e)
        )
    })?;
    let nominal_boosters = nominal.boosters().map_err(|e| {
        anyhow::anyhow!(
            "{}: a stage the nominal flight drops does not fly to the ground: {}",
            input.display(),
            skyaero::files::error_with_causes(&e)
        )
    })?;
    study.boosters = Study::boosters_of(&nominal);
    let header = StudyHeader {
        title: study.nominal.title.clone(),
        deck_hash: skyaero::dispersion::deck_hash(&study.nominal),
        seed: a.seed,
        runs,
        shard,
        shards,
        exact: a.exact,
        wind: study.nominal.wind.component,
        uncertainties: study.uncertainties.clone(),
        scenarios: study.scenarios.clone(),
        boosters: study.boosters.clone(),
    };
    let range = shard_range(runs, shard, shards);
    let per_run = study.scenarios().len() as u64;
    let progress = bar((range.end - range.start) * per_run, "runs");
    let mut set = OutputSet::new(&inputs);
    let stats = pool(a.jobs)?.install(|| {
        let outlines = skyaero::map::chart_outlines(&study.nominal, boundary.as_ref(), &[]);
        write_outputs(
            &mut set,
            &output,
            &inputs,
            &header,
            &hazard,
            outlines,
            |sink| {
                study.fly_range(range.clone(), |r| {
                    progress.inc(1);
                    sink(r)
                })
            },
        )
    })?;
    progress.finish_and_clear();
    let csv_temp = set
        .staged(&runs_path(&output))
        .map(Path::to_path_buf)
        .context("the runs file was not staged")?;
    let outside = match (&boundary, &a.boundary) {
        (Some(b), Some(path)) => Some(count_outside(
            &study.nominal,
            b,
            &study.scenarios(),
            hazard.confidence,
            &csv_temp,
            path,
        )?),
        _ => None,
    };
    let first = stats.first().context("the study has no scenario")?;
    let keep_out_ft = [first.hazard.containment.radius_ft];
    let view = skyaero::map::DispersionMap {
        nominal: &study.nominal,
        statistics: first,
        keep_out_ft: &keep_out_ft,
        boundary: boundary.as_ref(),
    };
    // The map and the plot show the first scenario's impacts, as the top-level statistics do.
    let first_scenario = study.scenarios()[0];
    let first_only = |path: &Path| -> Result<_> {
        Ok(open_runs(path)?
            .filter(move |r| r.as_ref().map_or(true, |r| r.scenario == first_scenario)))
    };
    for m in &a.map {
        let runs = first_only(&csv_temp)?;
        super::maps::stage(&mut set, m, |w, f| {
            skyaero::map::write_dispersion_map(w, f, &view, runs)
        })?;
    }
    if let Some(png) = &a.plot {
        let runs = first_only(&csv_temp)?;
        set.stage_with(png, |temp| {
            skyaero::map::plot::write_dispersion_png(temp, &view, runs)
                .with_context(|| format!("cannot draw {}", png.display()))
        })?;
    }
    finish(
        set,
        &header,
        &hazard,
        Some((study.flights_per_run(), &nominal, &nominal_boosters, &inert)),
        &stats,
        &output,
        a.json.as_deref(),
        started,
        outside.as_ref(),
    )?;
    let mut out: Box<dyn Write> = if a.json.as_deref() == Some(Path::new("-")) {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout())
    };
    for m in a.map.iter().chain(&a.plot) {
        writeln!(out, "  wrote {}", m.display())?;
    }
    Ok(stats.failed())
}

/// The impacts of a study's runs file outside the boundary, counted per scenario (in the
/// study's order).
fn count_outside(
    nominal: &skyaero::Deck,
    boundary: &skyaero::geodesy::boundary::Boundary,
    scenarios: &[Scenario],
    confidence: f64,
    runs: &Path,
    shown: &Path,
) -> Result<BoundaryReport> {
    let site = skyaero::geodesy::site_of(nominal)?;
    let mut counts = vec![skyaero::geodesy::boundary::OutsideCount::default(); scenarios.len()];
    for r in open_runs(runs)? {
        let r = r?;
        let Some(k) = scenarios.iter().position(|s| *s == r.scenario) else {
            continue;
        };
        if let Some(p) = r.impact() {
            counts[k].push(skyaero::map::outside(
                site,
                nominal.initial.azimuth_deg,
                boundary,
                p.downrange_ft,
                p.crossrange_ft,
            ));
        }
    }
    let per: Vec<BoundaryCount> = scenarios
        .iter()
        .zip(counts)
        .map(|(&scenario, c)| BoundaryCount {
            scenario,
            outside: c.outside,
            runs: c.n,
            share_outside: c.share(),
            share_outside_interval: skyaero::dispersion::clopper_pearson(
                c.outside, c.n, confidence,
            ),
        })
        .collect();
    let first = *per.first().context("the study has no scenario")?;
    Ok(BoundaryReport {
        file: shown.display().to_string(),
        first,
        scenarios: per,
    })
}

/// Stream the records `fly` produces into the runs CSV and the statistics, then find the apogee
/// percentiles from the runs file and save the workbook with its Runs sheet streamed from the
/// runs file: nothing per run is held in memory. Both files are staged in `set`, to be renamed
/// into place with the JSON report.
fn write_outputs(
    set: &mut OutputSet,
    output: &Path,
    inputs: &[&Path],
    header: &StudyHeader,
    hazard: &HazardOptions,
    outlines: Vec<skyaero::dispersion::Outline>,
    fly: impl FnOnce(&mut (dyn FnMut(RunRecord) -> Result<()> + Send)) -> Result<()>,
) -> Result<StudyStatistics> {
    let csv_path = runs_path(output);
    let mut acc = StudyAccumulator::new(header, hazard);
    let mut book = DispersionWorkbook::new(header)?;
    for o in outlines {
        book.add_outline(o);
    }
    let mut stats = None;
    let cannot = || format!("cannot write {}", csv_path.display());
    let csv_temp = set.stage_with(&csv_path, |temp| {
        let file = File::create(temp).with_context(cannot)?;
        let mut runs = RunsWriter::new(BufWriter::new(file), header).with_context(cannot)?;
        fly(&mut |r: RunRecord| {
            runs.push(&r).with_context(cannot)?;
            acc.push(&r);
            Ok(())
        })?;
        let mut file = runs.finish().with_context(cannot)?;
        file.flush().with_context(cannot)?;
        file.get_ref().sync_all().with_context(cannot)?;
        stats = Some(acc.finish(|f: &mut dyn FnMut(&RunRecord)| -> Result<()> {
            for r in open_runs(temp)? {
                f(&r?);
            }
            Ok(())
        })?);
        Ok::<(), anyhow::Error>(())
    })?;
    let stats = stats.context("no statistics")?;
    let first = stats.first().context("no scenario")?.clone();
    book.set_study(stats.clone());
    set.stage_with(output, |temp| {
        book.save(&first, open_runs(&csv_temp)?, temp, inputs)
            .with_context(|| format!("cannot write {}", output.display()))
    })?;
    Ok(stats)
}

/// The runs file at `path`, read back.
fn open_runs(path: &Path) -> Result<RunsReader<BufReader<File>>> {
    let file = File::open(path).with_context(|| format!("cannot reopen {}", path.display()))?;
    RunsReader::new(BufReader::new(file), &path.display().to_string()).map_err(Into::into)
}

/// Stage the JSON, rename every output into place, and print the summary; `flown` (the
/// flights per run, the nominal run and its boosters) is given when the runs were flown, not
/// merged. Returns how many runs failed (over every scenario).
#[allow(clippy::too_many_arguments)]
fn finish(
    mut set: OutputSet,
    header: &StudyHeader,
    hazard: &HazardOptions,
    flown: Option<(
        u64,
        &Run,
        &[skyaero::flight::BoosterImpact],
        &[skyaero::Warning],
    )>,
    study: &StudyStatistics,
    output: &Path,
    json: Option<&Path>,
    started: Instant,
    boundary: Option<&BoundaryReport>,
) -> Result<u64> {
    let flights_per_run = flown.map(|(k, _, _, _)| k);
    let nominal = flown.map(|(_, run, b, _)| (run, b));
    let uncertainty_warnings = flown.map_or(&[][..], |(_, _, _, w)| w);
    let stats = study.first().context("no scenario")?;
    let to_stdout = json == Some(Path::new("-"));
    if let Some(json) = json {
        let report = Report {
            study: StudyInfo {
                title: &header.title,
                seed: header.seed,
                runs: header.runs,
                shard: header.shard,
                shards: header.shards,
                wind: header.wind,
                scenarios: header.scenarios(),
                boosters: &header.boosters,
                hazard,
            },
            nominal: nominal.map(|(run, b)| Nominal::of(run, b)),
            uncertainty_warnings,
            statistics: stats,
            scenarios: &study.scenarios,
            workbook: output.display().to_string(),
            runs_csv: runs_path(output).display().to_string(),
            boundary,
        };
        let text = serde_json::to_string_pretty(&report)?;
        if !to_stdout {
            set.stage(json, text.as_bytes())?;
        }
        set.commit()?;
        if to_stdout {
            writeln!(std::io::stdout().lock(), "{text}")?;
        }
    } else {
        set.commit()?;
    }
    let mut out: Box<dyn Write> = if to_stdout {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout())
    };
    let secs = started.elapsed().as_secs_f64();
    let s = stats;
    let rate = s.runs.total as f64 / secs;
    // A merge flew nothing: it reports no rate.
    let done = match flights_per_run {
        Some(k) => {
            let scenarios = header.scenarios().len();
            let bodies = 1 + header.boosters.len();
            let mut what = skyaero::dispersion::wind_runs(header.wind).to_string();
            if scenarios > 1 {
                what += &format!(", in {scenarios} scenarios");
            }
            if bodies > 1 {
                what += &format!(
                    ", for the rocket and {}",
                    count(bodies as u64 - 1, "booster")
                );
            }
            format!(
                "in {secs:.2} s, {rate:.0} runs/s, {:.0} flights/s ({k} per run: {what})",
                rate * k as f64,
            )
        }
        None => format!("merged in {secs:.2} s"),
    };
    writeln!(
        out,
        "{}: {} ({} flew, {} failed) {done}",
        header.title,
        count(s.runs.total, "run"),
        s.runs.ok,
        s.runs.failed,
    )?;
    if let Some((n, boosters)) = nominal {
        let p = n.impact().point;
        writeln!(
            out,
            "  nominal: apogee {:.1} ft MSL, impact {} ft downrange, {} ft crossrange at {:.1} ft/s",
            n.apogee().altitude_ft,
            tenths(p.downrange_ft),
            tenths(p.crossrange_ft),
            n.primary().impact.velocity_fps
        )?;
        for b in boosters {
            let q = b.impact.point;
            writeln!(
                out,
                "  nominal stage {} booster ({:.1} lb, dropped at {:.2} s): impact {} ft downrange, {} ft crossrange at {:.1} s, {:.1} ft/s",
                b.stage,
                b.weight_lb,
                b.separation_time_s,
                tenths(q.downrange_ft),
                tenths(q.crossrange_ft),
                b.impact.predicted_time_s,
                b.impact_speed_fps
            )?;
        }
        let acknowledged =
            skyaero::deck::Acknowledged::new(n.warnings(), &n.deck().acknowledged_warnings);
        for w in acknowledged.open() {
            writeln!(out, "  nominal warning: {w}")?;
        }
        if let Some(line) = acknowledged.summary_line() {
            writeln!(out, "  nominal: {line}")?;
        }
    }
    for w in uncertainty_warnings {
        writeln!(out, "  uncertainty warning: {w}")?;
    }
    let several = study.scenarios.len() > 1;
    for sc in &study.scenarios {
        let indent = if several {
            writeln!(
                out,
                "  scenario {}: {} flew, {} failed",
                sc.scenario, sc.statistics.runs.ok, sc.statistics.runs.failed
            )?;
            "    "
        } else {
            "  "
        };
        body(&mut out, indent, &sc.statistics, true)?;
        for b in &sc.boosters {
            writeln!(
                out,
                "{indent}stage {} booster: {} landed, {} failed",
                b.stage, b.statistics.runs.ok, b.statistics.runs.failed
            )?;
            body(&mut out, &format!("{indent}  "), &b.statistics, false)?;
        }
    }
    let n = s.runs.ok;
    if n > 0 && !hazard.radii_ft.is_empty() || hazard.ceiling_ft.is_some() {
        writeln!(
            out,
            "  intervals are exact (Clopper–Pearson) at 95 %; with none of {n} runs beyond, the upper bound is {}: a bound of 1e-4 needs {} runs",
            sig(s.hazard.upper_bound_with_none_beyond),
            thousands(runs_for_bound(1e-4, hazard.confidence))
        )?;
    }
    let failed = study.failed();
    for sc in &study.scenarios {
        for f in &sc.statistics.failures {
            if several {
                writeln!(out, "  failed run {} ({}): {}", f.run, sc.scenario, f.error)?;
            } else {
                writeln!(out, "  failed run {}: {}", f.run, f.error)?;
            }
        }
    }
    if let Some(b) = boundary {
        for c in &b.scenarios {
            let (lo, hi) = c.share_outside_interval;
            writeln!(
                out,
                "  outside the boundary {}{}: {} of {} impacts ({:.2} %, 95 % interval {:.2}–{:.2} %)",
                b.file,
                if several {
                    format!(" ({})", c.scenario)
                } else {
                    String::new()
                },
                c.outside,
                c.runs,
                100.0 * c.share_outside,
                100.0 * lo,
                100.0 * hi
            )?;
        }
    }
    let listed: u64 = study
        .scenarios
        .iter()
        .map(|sc| sc.statistics.failures.len() as u64)
        .sum();
    if failed > listed {
        writeln!(
            out,
            "  … and {} more failed runs (status \"failed\" in {})",
            failed - listed,
            runs_path(output).display()
        )?;
    }
    writeln!(
        out,
        "  wrote {} and {}",
        output.display(),
        runs_path(output).display()
    )?;
    Ok(failed)
}

/// An ellipse's major axis as a direction in [0°, 180°) clockwise from downrange: an axis
/// has no sense, so −62.7° and 117.3° are the same line, and −0.0 prints as 0.0.
fn axis_deg(orientation_deg: f64) -> f64 {
    let a = orientation_deg.rem_euclid(180.0);
    if a == 0.0 || a >= 179.95 {
        0.0
    } else {
        a
    }
}

/// The statistics of one body of one scenario, each line after `indent`; `flight` adds the
/// apogee, which a dropped stage's report leaves out.
fn body(out: &mut dyn Write, indent: &str, s: &Statistics, flight: bool) -> Result<()> {
    writeln!(
        out,
        "{indent}mean impact {} ft downrange, {} ft crossrange",
        tenths(s.mean_impact.downrange_ft),
        tenths(s.mean_impact.crossrange_ft)
    )?;
    for e in &s.ellipses {
        writeln!(
            out,
            "{indent}{}σ ellipse: semi-axes {:.1} × {:.1} ft, major axis {:.1}° clockwise from downrange",
            e.sigma,
            e.semi_major_ft,
            e.semi_minor_ft,
            axis_deg(e.orientation_deg)
        )?;
    }
    if let Some(f) = s.farthest_impact {
        writeln!(
            out,
            "{indent}farthest impact: run {} at {:.1} ft",
            f.run, f.distance_ft
        )?;
    }
    if flight {
        let p = s.apogee_percentiles;
        writeln!(
            out,
            "{indent}apogee p1 {:.1}, p50 {:.1}, p99 {:.1} ft",
            p.p1_ft, p.p50_ft, p.p99_ft
        )?;
    }
    let h = &s.hazard;
    let d = h.impact_distance;
    writeln!(
        out,
        "{indent}impact distance from the launcher p50 {:.1}, p90 {:.1}, p99 {:.1}, p99.9 {:.1}, max {:.1} ft; keep-out radius {:.1} ft holds {} % of impacts",
        d.p50_ft,
        d.p90_ft,
        d.p99_ft,
        d.p99_9_ft,
        d.max_ft,
        h.containment.radius_ft,
        100.0 * h.containment.share
    )?;
    for e in &h.beyond_radius {
        writeln!(
            out,
            "{indent}P(beyond {:.0} ft) = {}",
            e.limit_ft,
            exceedance(e)
        )?;
    }
    if let Some(e) = &h.above_ceiling {
        writeln!(
            out,
            "{indent}P(apogee above {:.0} ft) = {}",
            e.limit_ft,
            exceedance(e)
        )?;
    }
    let v = h.impact_speed;
    let k = h.impact_energy;
    writeln!(
        out,
        "{indent}impact speed p50 {:.1}, p99 {:.1}, max {:.1} ft/s ({:.1}, {:.1}, {:.1} m/s); energy p50 {}, p99 {}, max {} ft·lbf ({}, {}, {} J)",
        v.p50_fps, v.p99_fps, v.max_fps, v.p50_mps, v.p99_mps, v.max_mps,
        sig(k.p50_ftlbf), sig(k.p99_ftlbf), sig(k.max_ftlbf),
        sig(k.p50_j), sig(k.p99_j), sig(k.max_j)
    )?;
    Ok(())
}

/// "k/n = p (95 % CI lo – hi)".
fn exceedance(e: &Exceedance) -> String {
    format!(
        "{}/{} = {} (95 % interval {} – {})",
        e.runs_beyond,
        e.runs,
        sig(e.probability),
        sig(e.lower),
        sig(e.upper)
    )
}

/// A number to four significant figures, in scientific notation when small or large.
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}

/// 36887 → "36,887".
fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

/// "1 run", "2 runs".
fn count(n: u64, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

/// `v` to 0.1, with a value that rounds to zero shown as 0.0, never -0.0.
fn tenths(v: f64) -> String {
    let s = format!("{v:.1}");
    if s == "-0.0" {
        "0.0".into()
    } else {
        s
    }
}

/// Merge shards into one study; returns how many of its runs failed.
fn merge(m: MergeArgs) -> Result<u64> {
    let started = Instant::now();
    let files: Vec<PathBuf> = m
        .shards
        .iter()
        .map(|p| {
            if p.to_string_lossy()
                .to_ascii_lowercase()
                .ends_with(".runs.csv")
            {
                p.clone()
            } else {
                runs_path(p)
            }
        })
        .collect();
    let mut inputs: Vec<&Path> = m.shards.iter().map(PathBuf::as_path).collect();
    inputs.extend(files.iter().map(PathBuf::as_path));
    plan_outputs(&inputs, &m.output, m.json.as_deref(), m.force)?;
    // Each reader stays paired with its file, so every message names the shard it is about.
    let mut readers = Vec::new();
    for f in &files {
        let file =
            File::open(f).with_context(|| format!("cannot open the runs file {}", f.display()))?;
        readers.push((
            RunsReader::new(BufReader::new(file), &f.display().to_string())?,
            f,
        ));
    }
    let first = readers[0].0.header.clone();
    for (r, f) in &readers {
        if !r.header.same_study(&first) {
            bail!(
                "{} belongs to another study than {} (deck, seed, runs, shard count or uncertainties differ)",
                f.display(),
                files[0].display()
            );
        }
    }
    readers.sort_by_key(|(r, _)| r.header.shard);
    let have: Vec<u64> = readers.iter().map(|(r, _)| r.header.shard).collect();
    let missing: Vec<String> = (0..first.shards)
        .filter(|k| !have.contains(k))
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() || have.len() as u64 != first.shards {
        bail!(
            "the study has {} shards: missing {}{}",
            first.shards,
            if missing.is_empty() {
                "none".into()
            } else {
                missing.join(", ")
            },
            if have.windows(2).any(|w| w[0] == w[1]) {
                "; a shard is given twice"
            } else {
                ""
            }
        );
    }
    let header = StudyHeader {
        shard: 0,
        shards: 1,
        ..first.clone()
    };
    let hazard = m.hazard.options()?;
    let mut set = OutputSet::new(&inputs);
    let stats = write_outputs(
        &mut set,
        &m.output,
        &inputs,
        &header,
        &hazard,
        Vec::new(),
        |sink| {
            let mut next = 0u64;
            // Each run has a row per scenario, in the study's order.
            let scenarios = header.scenarios();
            let mut k = 0usize;
            for (reader, f) in readers {
                let shard = reader.header.shard;
                let range = shard_range(header.runs, shard, first.shards);
                for r in reader {
                    let r = r?;
                    if r.run != next || r.run >= range.end || r.scenario != scenarios[k] {
                        bail!(
                        "{}: run {} ({}) where run {next} ({}) was expected (shard {shard} holds runs {} to {})",
                        f.display(),
                        r.run,
                        r.scenario,
                        scenarios[k],
                        range.start,
                        range.end.saturating_sub(1)
                    );
                    }
                    k += 1;
                    if k == scenarios.len() {
                        k = 0;
                        next += 1;
                    }
                    sink(r)?;
                }
                if next != range.end {
                    bail!(
                    "{} is short: shard {shard} holds {} of its {} runs (runs {} to {}); fly it \
                     again, or copy it whole",
                    f.display(),
                    next - range.start,
                    range.end - range.start,
                    range.start,
                    range.end.saturating_sub(1)
                );
                }
            }
            if next != header.runs {
                bail!("the shards hold {next} runs, the study has {}", header.runs);
            }
            Ok(())
        },
    )?;
    finish(
        set,
        &header,
        &hazard,
        None,
        &stats,
        &m.output,
        m.json.as_deref(),
        started,
        None,
    )
}

#[cfg(test)]
mod axis_tests {
    use super::axis_deg;

    #[test]
    fn an_ellipse_axis_is_a_direction_in_0_to_180_degrees() {
        assert!((axis_deg(-62.7) - 117.3).abs() < 1e-9);
        assert_eq!(axis_deg(-0.0).to_string(), "0");
        assert_eq!(axis_deg(180.0), 0.0);
        assert!((axis_deg(58.6) - 58.6).abs() < 1e-12);
        assert!((axis_deg(-179.99) - 0.0).abs() < 0.02);
    }
}
