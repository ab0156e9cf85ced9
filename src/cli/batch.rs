//! `skyaero batch`: fly many workbooks in parallel (rayon), with a progress bar on a terminal,
//! past failing files, into one summary; the exit status says whether every file flew.

use super::progress::{bar, pool};
use anyhow::{bail, Result};
use rayon::prelude::*;
use skyaero::batch::{collect, fly_file_with_labels, summary_csv, summary_workbook, BatchRow};
use skyaero::files::save_workbook;
use skyaero::outputs::{Format, Kind, OutputPlan, OutputSet};
use skyaero::{Run, WriteError};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;

/// Arguments of `skyaero batch`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  skyaero batch samples/\n  \
skyaero batch designs/*.xlsx -j 2 --summary summary.xlsx --json -")]
pub struct Args {
    /// Workbooks or decks, and directories searched (recursively) for them.
    #[arg(required = true, value_name = "FILES_OR_DIRS")]
    inputs: Vec<PathBuf>,
    /// Worker threads [default: one per core].
    #[arg(short = 'j', long, value_name = "N")]
    jobs: Option<usize>,
    /// Write one row per file to an .xlsx or .csv summary.
    #[arg(long, value_name = "FILE")]
    summary: Option<PathBuf>,
    /// Write the rows as JSON to FILE, or to standard output with "-".
    #[arg(long, value_name = "FILE|-")]
    json: Option<PathBuf>,
    /// Also write each file's output workbook (<stem>.skyaero.xlsx beside it), as `run` does.
    #[arg(long)]
    outputs: bool,
    /// Replace existing output files even when they are not skyaero results.
    #[arg(long)]
    force: bool,
    /// A label map (TOML: "deck key" = "cell or label") placing inputs of customised
    /// workbooks, applied to every workbook of the batch.
    #[arg(long, value_name = "FILE")]
    labels: Option<PathBuf>,
}

/// Run the subcommand: 0 when every file flew, 1 when any failed, 2 when the batch itself could
/// not run (bad arguments, a refused or unwritable output).
pub fn run(args: Args) -> ExitCode {
    match batch(&args) {
        Ok(rows) if rows.iter().all(BatchRow::ok) => ExitCode::SUCCESS,
        Ok(_) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {}", super::errors::render(&e));
            ExitCode::from(super::errors::UNUSABLE)
        }
    }
}

fn batch(args: &Args) -> Result<Vec<BatchRow>> {
    let collected = collect(&args.inputs);
    for skipped in &collected.skipped {
        eprintln!(
            "note: skipped {}: {}",
            skipped.path.display(),
            super::errors::capped(&skipped.reason)
        );
    }
    let files = collected.files;
    let map = super::inspect::label_map(args.labels.as_deref())?;
    if files.is_empty() {
        bail!("no workbooks or decks found in the given directories");
    }
    // Every output — the summary, the JSON, each file's workbook — is declared before the first
    // flight, so the batch fails whole (nothing written) or succeeds whole.
    let mut plan = OutputPlan::new(&files, args.force);
    let summary = match &args.summary {
        Some(path) => Some((
            path,
            plan.file(path, Kind::Result, &[Format::Xlsx, Format::Csv])?,
        )),
        None => None,
    };
    let to_stdout = args.json.as_deref() == Some(Path::new("-"));
    if let (Some(json), false) = (&args.json, to_stdout) {
        plan.file(json, Kind::Result, &[Format::Json])?;
    }
    // A file that does not exist gets no workbook: flying it reports it.
    let outputs = files
        .iter()
        .map(|f| {
            if !(args.outputs && f.is_file()) {
                return Ok(None);
            }
            let out = super::run::default_output(f);
            plan.file(&out, Kind::Result, &[Format::Xlsx])?;
            Ok(Some(out))
        })
        .collect::<Result<Vec<Option<PathBuf>>>>()?;
    // Every output is staged in one set and renamed into place only when all are complete: a
    // failure to write any of them leaves none (the flights' own failures are rows).
    let inputs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    let set = Mutex::new(OutputSet::new(&inputs));
    let write_failure: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    let progress = bar(files.len() as u64, "flights");
    let rows: Vec<BatchRow> = pool(args.jobs)?.install(|| {
        files
            .par_iter()
            .zip(&outputs)
            .map(|(f, out)| {
                let row = fly_file_with_labels(f, &map, |run| match out {
                    Some(out) => stage_output(&set, out, run).inspect_err(|e| {
                        let mut first = lock(&write_failure);
                        if first.is_none() {
                            *first = Some(anyhow::anyhow!(
                                "cannot write {}: {}",
                                out.display(),
                                skyaero::files::error_with_causes(e)
                            ));
                        }
                    }),
                    None => Ok(()),
                });
                progress.inc(1);
                row
            })
            .collect()
    });
    progress.finish_and_clear();
    if let Some(e) = lock(&write_failure).take() {
        return Err(e);
    }
    let mut set = set.into_inner().unwrap_or_else(|p| p.into_inner());
    match summary {
        Some((path, Format::Csv)) => {
            set.stage(path, summary_csv(&rows)?.as_bytes())?;
        }
        Some((path, _)) => {
            let mut wb = summary_workbook(&rows)?;
            set.stage_with(path, |temp| save_workbook(&mut wb, temp, &inputs))?;
        }
        None => {}
    }
    let text = match &args.json {
        Some(_) => Some(serde_json::to_string_pretty(&rows)?),
        None => None,
    };
    if let (Some(json), Some(text), false) = (&args.json, &text, to_stdout) {
        set.stage(json, text.as_bytes())?;
    }
    set.commit()?;
    if let (Some(text), true) = (&text, to_stdout) {
        writeln!(std::io::stdout().lock(), "{text}")?;
    }
    report(&rows, to_stdout)?;
    Ok(rows)
}

/// Build a flown file's output workbook (in parallel with the others) and stage its bytes in
/// the batch's set.
fn stage_output(set: &Mutex<OutputSet>, out: &Path, run: &Run) -> Result<(), WriteError> {
    let bytes = skyaero::output_workbook(run)
        .and_then(|mut wb| wb.save_to_buffer())
        .map_err(|source| WriteError::Workbook {
            path: out.to_path_buf(),
            source,
        })?;
    lock(set).stage(out, &bytes).map(|_| ())
}

/// A lock that a panicking holder did not spoil (the set's staged files stay listed).
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// One line per failed file and a count, on stderr when stdout carries the JSON.
fn report(rows: &[BatchRow], to_stderr: bool) -> Result<()> {
    let mut out: Box<dyn Write> = if to_stderr {
        Box::new(std::io::stderr())
    } else {
        Box::new(std::io::stdout())
    };
    let failed: Vec<&BatchRow> = rows.iter().filter(|r| !r.ok()).collect();
    for r in &failed {
        writeln!(
            out,
            "failed: {}: {}",
            r.file,
            super::errors::capped(&r.error)
        )?;
    }
    let files = match rows.len() {
        1 => "1 file".to_string(),
        n => format!("{n} files"),
    };
    writeln!(
        out,
        "{files}: {} flew, {} failed",
        rows.len() - failed.len(),
        failed.len()
    )?;
    Ok(())
}
