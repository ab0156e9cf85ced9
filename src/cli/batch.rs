//! `skyaero batch`: fly many workbooks in parallel (rayon), with a progress bar on a terminal,
//! past failing files, into one summary; the exit status says whether every file flew.

use super::progress::{bar, pool};
use anyhow::{bail, Result};
use rayon::prelude::*;
use skyaero::batch::{collect, fly_file_with_labels, summary_csv, summary_workbook, BatchRow};
use skyaero::files::{save_workbook, write_atomically};
use skyaero::outputs::{Format, Kind, OutputPlan};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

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
    let progress = bar(files.len() as u64, "flights");
    let rows: Vec<BatchRow> = pool(args.jobs)?.install(|| {
        files
            .par_iter()
            .zip(&outputs)
            .map(|(f, out)| {
                let row = fly_file_with_labels(f, &map, |run| match out {
                    Some(out) => skyaero::write_output(out, &[f.as_path()], run),
                    None => Ok(()),
                });
                progress.inc(1);
                row
            })
            .collect()
    });
    progress.finish_and_clear();
    let inputs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    match summary {
        Some((path, Format::Csv)) => {
            write_atomically(path, &inputs, summary_csv(&rows)?.as_bytes())?
        }
        Some((path, _)) => save_workbook(&mut summary_workbook(&rows)?, path, &inputs)?,
        None => {}
    }
    if let Some(json) = &args.json {
        let text = serde_json::to_string_pretty(&rows)?;
        if to_stdout {
            writeln!(std::io::stdout().lock(), "{text}")?;
        } else {
            write_atomically(json, &inputs, text.as_bytes())?;
        }
    }
    report(&rows, to_stdout)?;
    Ok(rows)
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
