//! `skyaero validate`: flies the validation set (samples/validation by default) and reports each
//! case against its measured apogee and RocketPy's published result (docs/validation.md).

use anyhow::{Context, Result};
use skyaero::outputs::{Format, Kind, OutputPlan};
use skyaero::validation::{
    case_files, markdown, mean_absolute_errors, validate, write_altitude_png, write_report_workbook,
};
use std::path::PathBuf;

/// Arguments of `validate`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  skyaero validate\n  \
skyaero validate samples/validation -o validation-report.xlsx --markdown table.md --plot altitude.png")]
pub struct Args {
    /// Folder of validation workbooks (input workbooks with a Validation sheet).
    #[arg(default_value = "samples/validation")]
    dir: PathBuf,
    /// Write the report workbook (Summary, History and Charts sheets).
    #[arg(short, long, value_name = "REPORT.xlsx")]
    output: Option<PathBuf>,
    /// Write the summary table as Markdown.
    #[arg(long, value_name = "FILE.md")]
    markdown: Option<PathBuf>,
    /// Draw the altitude histories (flight log against skyaero) as a PNG.
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
    /// Replace existing output files even when they are not skyaero results.
    #[arg(long)]
    force: bool,
}

/// Run the validation set and report.
pub fn run(a: Args) -> Result<()> {
    // Every output is checked before any work (issue 9); the inputs are the set's workbooks.
    let workbooks = case_files(&a.dir)?;
    let mut plan = OutputPlan::new(&workbooks, a.force);
    if let Some(out) = &a.output {
        plan.file(out, Kind::Result, &[Format::Xlsx])?;
    }
    if let Some(md) = &a.markdown {
        plan.file(md, Kind::Result, &[Format::Markdown])?;
    }
    if let Some(png) = &a.plot {
        plan.file(png, Kind::Result, &[Format::Png])?;
    }
    let results = validate(&a.dir)?;
    let table = markdown(&results);
    print!("{table}");
    let (ours, rocketpy) = mean_absolute_errors(&results);
    eprintln!(
        "{} cases from {}; mean absolute apogee error over the flights {ours:.1} % (RocketPy {rocketpy:.1} %)",
        results.len(),
        a.dir.display()
    );
    let inputs: Vec<PathBuf> = results.iter().map(|r| r.file.clone()).collect();
    let inputs: Vec<&std::path::Path> = inputs.iter().map(PathBuf::as_path).collect();
    if let Some(out) = &a.output {
        write_report_workbook(out, &inputs, &results)?;
        eprintln!("wrote {}", out.display());
    }
    if let Some(md) = &a.markdown {
        skyaero::files::write_atomically(md, &inputs, table.as_bytes())
            .with_context(|| format!("cannot write {}", md.display()))?;
        eprintln!("wrote {}", md.display());
    }
    if let Some(png) = &a.plot {
        write_altitude_png(png, &results, 1200, 720)?;
        eprintln!("wrote {}", png.display());
    }
    Ok(())
}
