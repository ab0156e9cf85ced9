//! `skyaero dispersion`: a Monte Carlo impact dispersion study, or one shard of it, and
//! `skyaero dispersion merge`, which combines shards into exactly the single study's results.

use super::progress::{bar, pool};
use anyhow::{bail, Context, Result};
use skyaero::dispersion::DispersionWorkbook;
use skyaero::dispersion::{
    order_statistics, percentile_ranks, read_dispersion_table, shard_range, Accumulator, RunRecord,
    RunsReader, RunsWriter, Statistics, Study, StudyHeader, Uncertainties, PERCENTILES,
};
use skyaero::outputs::{Format, Kind, OutputPlan, OutputSet};
use skyaero::{read_deck, Run};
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
    #[arg(long, value_name = "FILE", help = super::maps::HELP)]
    map: Vec<PathBuf>,
    /// The range as GeoJSON polygons (longitude, latitude): count the impacts outside it and
    /// show them on the map and the plot. Needs the launch site's longitude.
    #[arg(long, value_name = "FILE.geojson")]
    boundary: Option<PathBuf>,
    /// Also draw a map of the study as a PNG (impacts, ellipses, mean, launcher, boundary).
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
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
}

/// The `--json` document.
#[derive(serde::Serialize)]
struct Report<'a> {
    study: StudyInfo<'a>,
    /// The nominal deck flown as `run` flies it (a study that flew its runs; not a merge).
    #[serde(skip_serializing_if = "Option::is_none")]
    nominal: Option<Nominal<'a>>,
    #[serde(flatten)]
    statistics: &'a Statistics,
    workbook: String,
    runs_csv: String,
    /// The impacts outside `--boundary`.
    #[serde(skip_serializing_if = "Option::is_none")]
    boundary: Option<&'a BoundaryReport>,
}

/// How many impacts landed outside the range boundary.
#[derive(serde::Serialize)]
struct BoundaryReport {
    file: String,
    outside: u64,
    runs: u64,
    share_outside: f64,
}

/// The nominal flight in the study's JSON: what `run --json` reports for the deck.
#[derive(serde::Serialize)]
struct Nominal<'a> {
    apogee: &'a skyaero::flight::EventPoint,
    impact: &'a skyaero::ImpactPoint,
    impact_speed_fps: f64,
    warnings: &'a [skyaero::Warning],
}

impl<'a> Nominal<'a> {
    fn of(run: &'a Run) -> Nominal<'a> {
        Nominal {
            apogee: run.apogee(),
            impact: run.impact(),
            impact_speed_fps: run.primary().impact.velocity_fps,
            warnings: run.warnings(),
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
    let read = read_deck(&input).with_context(|| format!("cannot read {}", input.display()))?;
    let mut need_site = a.map.clone();
    need_site.extend(a.boundary.clone());
    super::maps::need_site(&need_site, &read.deck, &input)?;
    let mut deck = read.deck;
    if let Some(w) = a.wind {
        deck.wind.component = w.into();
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
    let header = StudyHeader {
        title: deck.title.clone(),
        deck_hash: skyaero::dispersion::deck_hash(&deck),
        seed: a.seed,
        runs,
        shard,
        shards,
        exact: a.exact,
        wind: deck.wind.component,
        uncertainties: uncertainties.clone(),
    };
    let study = Study {
        nominal: deck,
        provenance: read.provenance,
        uncertainties,
        seed: a.seed,
        runs,
        exact: a.exact,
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
    let range = shard_range(runs, shard, shards);
    let progress = bar(range.end - range.start, "runs");
    let mut set = OutputSet::new(&inputs);
    let stats = pool(a.jobs)?.install(|| {
        let outlines = skyaero::map::chart_outlines(&study.nominal, boundary.as_ref(), &[]);
        write_outputs(&mut set, &output, &inputs, &header, outlines, |sink| {
            study.fly_range(range.clone(), |r| {
                progress.inc(1);
                sink(r)
            })
        })
    })?;
    progress.finish_and_clear();
    let csv_temp = set
        .staged(&runs_path(&output))
        .map(Path::to_path_buf)
        .context("the runs file was not staged")?;
    let outside = match (&boundary, &a.boundary) {
        (Some(b), Some(path)) => Some(count_outside(&study.nominal, b, &csv_temp, path)?),
        _ => None,
    };
    let view = skyaero::map::DispersionMap {
        nominal: &study.nominal,
        statistics: &stats,
        keep_out_ft: &[],
        boundary: boundary.as_ref(),
    };
    for m in &a.map {
        let runs = open_runs(&csv_temp)?;
        super::maps::stage(&mut set, m, |w, f| {
            skyaero::map::write_dispersion_map(w, f, &view, runs)
        })?;
    }
    if let Some(png) = &a.plot {
        let runs = open_runs(&csv_temp)?;
        set.stage_with(png, |temp| {
            skyaero::map::plot::write_dispersion_png(temp, &view, runs)
                .with_context(|| format!("cannot draw {}", png.display()))
        })?;
    }
    finish(
        set,
        &header,
        Some((study.flights_per_run(), &nominal, outside.as_ref())),
        &stats,
        &output,
        a.json.as_deref(),
        started,
    )?;
    let mut out: Box<dyn Write> = if a.json.as_deref() == Some(Path::new("-")) {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout())
    };
    for m in a.map.iter().chain(&a.plot) {
        writeln!(out, "  wrote {}", m.display())?;
    }
    Ok(stats.runs.failed)
}

/// The impacts of a study's runs file outside the boundary.
fn count_outside(
    nominal: &skyaero::Deck,
    boundary: &skyaero::geodesy::boundary::Boundary,
    runs: &Path,
    shown: &Path,
) -> Result<BoundaryReport> {
    let site = skyaero::geodesy::site_of(nominal)?;
    let mut count = skyaero::geodesy::boundary::OutsideCount::default();
    for r in open_runs(runs)? {
        if let Ok(o) = r?.outcome {
            count.push(skyaero::map::outside(
                site,
                nominal.initial.azimuth_deg,
                boundary,
                o.downrange_ft,
                o.crossrange_ft,
            ));
        }
    }
    Ok(BoundaryReport {
        file: shown.display().to_string(),
        outside: count.outside,
        runs: count.n,
        share_outside: count.share(),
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
    outlines: Vec<skyaero::dispersion::Outline>,
    fly: impl FnOnce(&mut (dyn FnMut(RunRecord) -> Result<()> + Send)) -> Result<()>,
) -> Result<Statistics> {
    let csv_path = runs_path(output);
    let mut acc = Accumulator::default();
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
            acc.push(r.run, &r.outcome);
            Ok(())
        })?;
        let mut file = runs.finish().with_context(cannot)?;
        file.flush().with_context(cannot)?;
        file.get_ref().sync_all().with_context(cannot)?;
        let ranks = percentile_ranks(&PERCENTILES, acc.apogee_count());
        let percentiles = if acc.apogee_count() > 0 {
            apogees(temp, &ranks)?
        } else {
            Vec::new()
        };
        stats = Some(acc.statistics(&percentiles));
        Ok::<(), anyhow::Error>(())
    })?;
    let stats = stats.context("no statistics")?;
    set.stage_with(output, |temp| {
        book.save(&stats, open_runs(&csv_temp)?, temp, inputs)
            .with_context(|| format!("cannot write {}", output.display()))
    })?;
    Ok(stats)
}

/// The runs file at `path`, read back.
fn open_runs(path: &Path) -> Result<RunsReader<BufReader<File>>> {
    let file = File::open(path).with_context(|| format!("cannot reopen {}", path.display()))?;
    RunsReader::new(BufReader::new(file), &path.display().to_string()).map_err(Into::into)
}

/// The apogee order statistics of a runs file: exact, in fixed memory, by four passes over the
/// file (see `order_statistics`).
fn apogees(path: &Path, ranks: &[u64]) -> Result<Vec<f64>> {
    order_statistics(
        |f: &mut dyn FnMut(f64)| -> Result<()> {
            for apogee in open_runs(path)?.apogees() {
                if let Some(a) = apogee? {
                    f(a);
                }
            }
            Ok(())
        },
        ranks,
    )
}

/// Stage the JSON, rename every output into place, and print the summary; `flown` (the
/// flights per run, the nominal run and the impacts outside the boundary) is given when the
/// runs were flown, not merged. Returns
/// how many runs failed.
fn finish(
    mut set: OutputSet,
    header: &StudyHeader,
    flown: Option<(u64, &Run, Option<&BoundaryReport>)>,
    stats: &Statistics,
    output: &Path,
    json: Option<&Path>,
    started: Instant,
) -> Result<u64> {
    let flights_per_run = flown.map(|(k, _, _)| k);
    let nominal = flown.map(|(_, run, _)| run);
    let boundary = flown.and_then(|(_, _, b)| b);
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
            },
            nominal: nominal.map(Nominal::of),
            statistics: stats,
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
        Some(k) => format!(
            "in {secs:.2} s, {rate:.0} runs/s, {:.0} flights/s ({k} per run: {})",
            rate * k as f64,
            skyaero::dispersion::wind_runs(header.wind)
        ),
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
    if let Some(n) = nominal {
        let p = n.impact().point;
        writeln!(
            out,
            "  nominal: apogee {:.1} ft MSL, impact {} ft downrange, {} ft crossrange at {:.1} ft/s",
            n.apogee().altitude_ft,
            tenths(p.downrange_ft),
            tenths(p.crossrange_ft),
            n.primary().impact.velocity_fps
        )?;
        for w in n.warnings() {
            writeln!(out, "  nominal warning: {w}")?;
        }
    }
    writeln!(
        out,
        "  mean impact {} ft downrange, {} ft crossrange",
        tenths(s.mean_impact.downrange_ft),
        tenths(s.mean_impact.crossrange_ft)
    )?;
    for e in &s.ellipses {
        writeln!(
            out,
            "  {}σ ellipse: semi-axes {:.1} × {:.1} ft, major axis {:.1}° clockwise from downrange",
            e.sigma, e.semi_major_ft, e.semi_minor_ft, e.orientation_deg
        )?;
    }
    if let Some(f) = s.farthest_impact {
        writeln!(
            out,
            "  farthest impact: run {} at {:.1} ft",
            f.run, f.distance_ft
        )?;
    }
    if let Some(b) = boundary {
        writeln!(
            out,
            "  outside the boundary {}: {} of {} impacts ({:.2} %)",
            b.file,
            b.outside,
            b.runs,
            100.0 * b.share_outside
        )?;
    }
    let p = s.apogee_percentiles;
    writeln!(
        out,
        "  apogee p1 {:.1}, p50 {:.1}, p99 {:.1} ft",
        p.p1_ft, p.p50_ft, p.p99_ft
    )?;
    for f in &s.failures {
        writeln!(out, "  failed run {}: {}", f.run, f.error)?;
    }
    let listed = s.failures.len() as u64;
    if s.runs.failed > listed {
        writeln!(
            out,
            "  … and {} more failed runs (status \"failed\" in {})",
            s.runs.failed - listed,
            runs_path(output).display()
        )?;
    }
    writeln!(
        out,
        "  wrote {} and {}",
        output.display(),
        runs_path(output).display()
    )?;
    Ok(s.runs.failed)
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
    let mut set = OutputSet::new(&inputs);
    let stats = write_outputs(&mut set, &m.output, &inputs, &header, Vec::new(), |sink| {
        let mut next = 0u64;
        for (reader, f) in readers {
            let shard = reader.header.shard;
            let range = shard_range(header.runs, shard, first.shards);
            for r in reader {
                let r = r?;
                if r.run != next || r.run >= range.end {
                    bail!(
                        "{}: run {} where run {next} was expected (shard {shard} holds runs {} to {})",
                        f.display(),
                        r.run,
                        range.start,
                        range.end.saturating_sub(1)
                    );
                }
                next += 1;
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
    finish(
        set,
        &header,
        None,
        &stats,
        &m.output,
        m.json.as_deref(),
        started,
    )
}
