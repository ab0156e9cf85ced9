//! `skyaero batch`: fly many workbooks in parallel (rayon), with a progress bar on a terminal,
//! past failing files, into one summary; the exit status says whether every file flew.

use super::progress::{bar, pool};
use anyhow::{bail, Result};
use rayon::prelude::*;
use skyaero::batch::{collect_inputs, fly_file, summary_csv, summary_workbook, BatchRow};
use skyaero::workbook::atomic::{save_workbook, write_atomically};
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
}

/// Run the subcommand: 0 when every file flew, 1 when any failed, 2 when the batch itself could
/// not run (bad arguments, unwritable summary).
pub fn run(args: Args) -> ExitCode {
    match batch(&args) {
        Ok(rows) if rows.iter().all(BatchRow::ok) => ExitCode::SUCCESS,
        Ok(_) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn batch(args: &Args) -> Result<Vec<BatchRow>> {
    let summary_kind = args.summary.as_deref().map(summary_kind).transpose()?;
    let files = collect_inputs(&args.inputs);
    if files.is_empty() {
        bail!("no workbooks or decks found in the given directories");
    }
    let progress = bar(files.len() as u64, "flights");
    let write_outputs = args.outputs;
    let rows: Vec<BatchRow> = pool(args.jobs)?.install(|| {
        files
            .par_iter()
            .map(|f| {
                let row = fly_file(f, |deck, flight| {
                    if !write_outputs {
                        return Ok(());
                    }
                    let out = super::run::default_output(f);
                    skyaero::workbook::write_output(&out, &[f.as_path()], deck, flight)
                        .map_err(|e| format!("cannot write {}: {e:#}", out.display()))
                });
                progress.inc(1);
                row
            })
            .collect()
    });
    progress.finish_and_clear();
    let inputs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    if let (Some(path), Some(kind)) = (&args.summary, summary_kind) {
        match kind {
            SummaryKind::Xlsx => save_workbook(&mut summary_workbook(&rows)?, path, &inputs)?,
            SummaryKind::Csv => write_atomically(path, &inputs, summary_csv(&rows)?.as_bytes())?,
        }
    }
    let to_stdout = args.json.as_deref() == Some(Path::new("-"));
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
        writeln!(out, "failed: {}: {}", r.file, r.error)?;
    }
    writeln!(
        out,
        "{} files: {} flew, {} failed",
        rows.len(),
        rows.len() - failed.len(),
        failed.len()
    )?;
    Ok(())
}

#[derive(Debug, Clone, Copy)]
enum SummaryKind {
    Xlsx,
    Csv,
}

fn summary_kind(path: &Path) -> Result<SummaryKind> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("xlsx") => Ok(SummaryKind::Xlsx),
        Some("csv") => Ok(SummaryKind::Csv),
        _ => bail!(
            "the summary must be an .xlsx or .csv file, got {}",
            path.display()
        ),
    }
}
