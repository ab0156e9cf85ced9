//! `skyaero validate`: flies the validation set (samples/validation by default) and reports each
//! case against its measured apogee and RocketPy's published result, and each logged flight's
//! descent under each chute and landing against its log (docs/validation.md).

use anyhow::{Context, Result};
use skyaero::outputs::{Format, Kind, OutputPlan, OutputSet};
use skyaero::validation::{
    case_files, descent_markdown, draw_altitude_png, markdown, mean_absolute_errors,
    validate_with_labels, write_report_workbook,
};
use std::path::{Path, PathBuf};

/// Arguments of `validate`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  skyaero validate\n  \
skyaero validate samples/validation -o validation-report.xlsx --markdown table.md --plot altitude.png")]
pub struct Args {
    /// Folder of validation workbooks (input workbooks with a Validation sheet). Default:
    /// samples/validation in the current folder, else the one in the source tree skyaero was
    /// built from.
    dir: Option<PathBuf>,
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
    /// A label map (TOML: "deck key" = "cell or label") placing inputs of customised
    /// workbooks; `skyaero inspect WORKBOOK --labels-template` writes a starting one.
    #[arg(long, value_name = "FILE")]
    labels: Option<PathBuf>,
}

/// Run the validation set and report.
pub fn run(a: Args) -> Result<()> {
    let dir = set_folder(a.dir)?;
    // Every output is checked before any work; the inputs are the set's workbooks.
    let workbooks = case_files(&dir)?;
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
    let labels = super::inspect::label_map(a.labels.as_deref())?;
    let results = validate_with_labels(&dir, &labels)?;
    // The apogee table, then the descent under each chute and the landing against the logs.
    let table = format!("{}\n{}", markdown(&results), descent_markdown(&results));
    print!("{table}");
    let (ours, rocketpy) = mean_absolute_errors(&results);
    eprintln!(
        "{} cases from {}; mean absolute apogee error over the flights {ours:.1} % (RocketPy {rocketpy:.1} %)",
        results.len(),
        dir.display()
    );
    let inputs: Vec<PathBuf> = results.iter().map(|r| r.file.clone()).collect();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    // The report, the table and the plot are renamed into place together, or none is.
    let mut set = OutputSet::new(&inputs);
    if let Some(out) = &a.output {
        set.stage_with(out, |temp| write_report_workbook(temp, &inputs, &results))
            .with_context(|| format!("cannot write {}", out.display()))?;
    }
    if let Some(md) = &a.markdown {
        set.stage(md, table.as_bytes())
            .with_context(|| format!("cannot write {}", md.display()))?;
    }
    if let Some(png) = &a.plot {
        set.stage_as(png, "png", |temp| {
            draw_altitude_png(temp, png, &results, 1200, 720).map_err(anyhow::Error::from)
        })
        .with_context(|| format!("cannot write {}", png.display()))?;
    }
    set.commit()?;
    for written in [&a.output, &a.markdown, &a.plot].into_iter().flatten() {
        eprintln!("wrote {}", written.display());
    }
    Ok(())
}

/// The validation set is part of the source tree, not of the binary: without a folder, the one
/// under the current folder, else the one of the tree the binary was built from; if neither
/// exists, the message says where the set lives and how to name it.
fn set_folder(dir: Option<PathBuf>) -> Result<PathBuf> {
    if let Some(dir) = dir {
        return Ok(dir);
    }
    let here = PathBuf::from("samples/validation");
    if here.is_dir() {
        return Ok(here);
    }
    let built_from = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/samples/validation"));
    if built_from.is_dir() {
        return Ok(built_from);
    }
    anyhow::bail!(
        "no validation set: there is no samples/validation here, nor at {} where skyaero was \
         built; the set is the samples/validation folder of the skyaero source tree: give it as \
         `skyaero validate PATH/TO/skyaero/samples/validation`",
        built_from.display()
    )
}
