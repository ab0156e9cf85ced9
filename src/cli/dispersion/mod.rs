//! `skyaero dispersion`: a Monte Carlo impact dispersion study, or one shard of it, and
//! `skyaero dispersion merge`, which combines shards into exactly the single study's results.

mod outputs;
mod report;

use super::progress::{bar, pool};
use anyhow::{bail, Context, Result};
use outputs::{plan_outputs, Drawn, RangeBoundary};
use report::{Finish, Flown};
use skyaero::dispersion::{
    read_dispersion_table, shard_range, HazardOptions, RunsReader, Scenario, Study, StudyHeader,
    Uncertainties,
};
use skyaero::outputs::OutputSet;
use std::fs::File;
use std::io::{BufReader, Write};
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
skyaero dispersion merge shard-1.runs.csv shard-2.runs.csv -o study.xlsx --json study.json\n  \
skyaero dispersion merge shard-*.xlsx -o study.xlsx --deck rocket.xlsx --map study.kml --plot study.png"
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
    /// The input workbook or deck the shards flew: the launch site and azimuth that --map,
    /// --boundary and --plot need.
    #[arg(long, value_name = "WORKBOOK")]
    deck: Option<PathBuf>,
    #[arg(long, value_name = "FILE", help = super::maps::HELP)]
    map: Vec<PathBuf>,
    /// The range as GeoJSON polygons (longitude, latitude): count the merged impacts outside
    /// it and flag them in the runs file, on the map and the plot. Needs --deck.
    #[arg(long, value_name = "FILE.geojson")]
    boundary: Option<PathBuf>,
    /// Also draw a map of the merged study as a PNG. Needs --deck.
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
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
    let boundary = read_boundary(a.boundary.as_deref())?;
    let drawn = Drawn {
        maps: &a.map,
        plot: a.plot.as_deref(),
        boundary: boundary.as_ref(),
    };
    plan_outputs(&inputs, &output, a.json.as_deref(), &drawn, a.force)?;
    let map = super::inspect::label_map(a.labels.as_deref())?;
    let read = skyaero::read_deck_with_labels(&input, &map)
        .with_context(|| format!("cannot read {}", input.display()))?;
    super::maps::need_site(&drawn.needs_site(), &read.deck, &input)?;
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
        boundary: boundary.is_some(),
    };
    let range = shard_range(runs, shard, shards);
    let per_run = study.scenarios().len() as u64;
    let progress = bar((range.end - range.start) * per_run, "runs");
    let mut set = OutputSet::new(&inputs);
    let outputs = outputs::Study {
        output: &output,
        inputs: &inputs,
        header: &header,
        hazard: &hazard,
        nominal: Some(&study.nominal),
        drawn,
    };
    let (stats, outside) = pool(a.jobs)?.install(|| {
        outputs.write(&mut set, |sink| {
            study.fly_range(range.clone(), |r| {
                progress.inc(1);
                sink(r)
            })
        })
    })?;
    progress.finish_and_clear();
    Finish {
        header: &header,
        hazard: &hazard,
        flown: Some(Flown {
            flights_per_run: study.flights_per_run(),
            nominal: &nominal,
            boosters: &nominal_boosters,
            uncertainty_warnings: &inert,
        }),
        study: &stats,
        output: &output,
        json: a.json.as_deref(),
        started,
        boundary: outside.as_ref(),
    }
    .commit(set)?;
    wrote(a.json.as_deref(), &a.map, a.plot.as_deref())?;
    Ok(stats.failed())
}

/// `OUT.xlsx` → `OUT.runs.csv`.
fn runs_path(output: &Path) -> PathBuf {
    output.with_extension("runs.csv")
}

/// The range boundary of `--boundary`, read.
fn read_boundary(path: Option<&Path>) -> Result<Option<RangeBoundary>> {
    path.map(|p| {
        Ok(RangeBoundary {
            path: p.to_path_buf(),
            boundary: skyaero::geodesy::boundary::Boundary::read(p)?,
        })
    })
    .transpose()
}

/// Name the maps and the plot written, where the summary goes.
fn wrote(json: Option<&Path>, maps: &[PathBuf], plot: Option<&Path>) -> Result<()> {
    let mut out: Box<dyn Write> = if json == Some(Path::new("-")) {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout())
    };
    for m in maps.iter().map(PathBuf::as_path).chain(plot) {
        writeln!(out, "  wrote {}", m.display())?;
    }
    Ok(())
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
    inputs.extend(m.deck.as_deref());
    inputs.extend(m.boundary.as_deref());
    let boundary = read_boundary(m.boundary.as_deref())?;
    let drawn = Drawn {
        maps: &m.map,
        plot: m.plot.as_deref(),
        boundary: boundary.as_ref(),
    };
    plan_outputs(&inputs, &m.output, m.json.as_deref(), &drawn, m.force)?;
    if drawn.needs_deck() && m.deck.is_none() {
        bail!(
            "--map, --boundary and --plot need the study's launch site and azimuth: give \
             --deck WORKBOOK, the input the shards flew"
        );
    }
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
    let nominal = m
        .deck
        .as_deref()
        .map(|d| study_deck(d, &first, &files[0]))
        .transpose()?;
    if let (Some(deck), Some(path)) = (&nominal, &m.deck) {
        super::maps::need_site(&drawn.needs_site(), deck, path)?;
    }
    // The merged runs are flagged against the merge's own boundary, or none.
    let header = StudyHeader {
        shard: 0,
        shards: 1,
        boundary: boundary.is_some(),
        ..first.clone()
    };
    let hazard = m.hazard.options()?;
    let mut set = OutputSet::new(&inputs);
    let outputs = outputs::Study {
        output: &m.output,
        inputs: &inputs,
        header: &header,
        hazard: &hazard,
        nominal: nominal.as_ref(),
        drawn,
    };
    let (stats, outside) = outputs.write(&mut set, |sink| {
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
    })?;
    let failed = Finish {
        header: &header,
        hazard: &hazard,
        flown: None,
        study: &stats,
        output: &m.output,
        json: m.json.as_deref(),
        started,
        boundary: outside.as_ref(),
    }
    .commit(set)?;
    wrote(m.json.as_deref(), &m.map, m.plot.as_deref())?;
    Ok(failed)
}

/// The nominal deck of the study a merge's shards flew, read from `path` with the shards'
/// wind selector, and refused unless it is the deck they flew (its hash in their study line).
fn study_deck(path: &Path, study: &StudyHeader, shard: &Path) -> Result<skyaero::Deck> {
    super::input_file(path, "name the workbook or deck the shards flew")?;
    let mut deck = skyaero::read_deck(path)
        .with_context(|| format!("cannot read {}", path.display()))?
        .deck;
    deck.wind.component = study.wind;
    if skyaero::dispersion::deck_hash(&deck) != study.deck_hash {
        bail!(
            "{} is not the deck {} was flown from (\"{}\"): give --deck the study's own input",
            path.display(),
            shard.display(),
            study.title
        );
    }
    Ok(deck)
}
