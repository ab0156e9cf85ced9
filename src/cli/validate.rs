//! `skyaero validate`: flies the validation set (samples/validation by default) and reports each
//! case against its measured apogee and RocketPy's published result (docs/validation.md).

use anyhow::{Context, Result};
use skyaero::validation::{
    markdown, mean_absolute_errors, validate, write_altitude_png, write_report_workbook,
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
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    /// Draw the altitude histories (flight log against skyaero) as a PNG.
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
}

/// Run the validation set and report.
pub fn run(a: Args) -> Result<()> {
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
        skyaero::workbook::atomic::write_atomically(md, &inputs, table.as_bytes())
            .with_context(|| format!("cannot write {}", md.display()))?;
        eprintln!("wrote {}", md.display());
    }
    if let Some(png) = &a.plot {
        write_altitude_png(png, &results, 1200, 720)?;
        eprintln!("wrote {}", png.display());
    }
    Ok(())
}
