//! `skyaero compare`: exit 0 within tolerance, 1 outside, 2 on unreadable input.

use skyaero::compare::compare_workbook;
use skyaero::outputs::{Format, Kind, OutputPlan};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `skyaero compare`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  skyaero compare vba-run.xlsm\n  \
skyaero compare vba-run.xlsm --ours vba-run.skyaero.xlsx --tol-rel 1e-2 --json\n  \
skyaero compare vba-run.xlsm -o comparison.xlsx\n\n\
Exit status: 0 within tolerance, 1 outside, 2 unreadable input.")]
pub struct Args {
    /// A workbook SKYAERO's VBA has run: its Input and Solution sheets.
    vba_workbook: PathBuf,
    /// Compare with this skyaero output instead of flying the inputs in VBA-compatible mode.
    #[arg(long)]
    ours: Option<PathBuf>,
    /// Relative tolerance: a finite number ≥ 0.
    #[arg(long, default_value_t = 1e-3, value_parser = tolerance)]
    tol_rel: f64,
    /// Print the comparison as JSON.
    #[arg(long)]
    json: bool,
    /// Also write the comparison as a workbook sheet (.xlsx).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Replace an existing -o file even when it is not a skyaero result.
    #[arg(long)]
    force: bool,
}

/// A tolerance that can be met: NaN is met by nothing (identical columns would fail) and a
/// negative one by no difference at all.
fn tolerance(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t >= 0.0 => Ok(t),
        Ok(t) => Err(format!(
            "{t} is no tolerance: give a finite number ≥ 0, e.g. 1e-3"
        )),
        Err(_) => Err(format!("expected a number, e.g. 1e-3, found {s:?}")),
    }
}

/// Run the subcommand.
pub fn run(a: Args) -> ExitCode {
    let mut inputs = vec![a.vba_workbook.as_path()];
    if let Some(o) = &a.ours {
        inputs.push(o);
    }
    // The output is checked before anything is compared or printed.
    if let Some(out) = &a.output {
        if let Err(e) = OutputPlan::new(&inputs, a.force).file(out, Kind::Result, &[Format::Xlsx]) {
            eprintln!("error: {}", super::errors::render(&e.into()));
            return ExitCode::from(super::errors::UNUSABLE);
        }
    }
    let c = match compare_workbook(&a.vba_workbook, a.ours.as_deref(), a.tol_rel) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {}", super::errors::render(&e.into()));
            return ExitCode::from(super::errors::UNUSABLE);
        }
    };
    let text = if a.json {
        serde_json::to_string_pretty(&c).unwrap_or_default() + "\n"
    } else {
        c.render()
    };
    // A closed pipe is the reader's choice; the exit status still reports the comparison.
    let _ = std::io::Write::write_all(&mut std::io::stdout().lock(), text.as_bytes());
    if let Some(out) = &a.output {
        if let Err(e) = skyaero::compare::write_comparison(out, &inputs, &c) {
            eprintln!("error: {}", super::errors::render(&e.into()));
            return ExitCode::from(super::errors::UNUSABLE);
        }
        eprintln!("wrote {}", out.display());
    }
    if c.ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
