//! `skyaero template`: the input workbook pre-filled with the manual's example rocket, or the same
//! deck as JSON or TOML (the format follows the output's extension).

use anyhow::Result;
use skyaero::outputs::{Format, Kind, OutputPlan};
use std::path::PathBuf;

/// Arguments of `skyaero template`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  skyaero template -o my-rocket.xlsx\n  skyaero template -o my-rocket.toml"
)]
pub struct Args {
    /// Where to write the template: .xlsx (a workbook), .json or .toml (a deck).
    #[arg(short, long, default_value = "skyaero-template.xlsx")]
    output: PathBuf,
    /// Replace an existing file (a template is yours once written, so it is never replaced
    /// without this).
    #[arg(long)]
    force: bool,
}

/// Run the subcommand.
pub fn run(args: Args) -> Result<()> {
    let no_inputs: [&std::path::Path; 0] = [];
    let format = OutputPlan::new(&no_inputs, args.force).file(
        &args.output,
        Kind::UserFile,
        &[Format::Xlsx, Format::Json, Format::Toml],
    )?;
    super::deck_file::write(
        &args.output,
        format,
        &[],
        &skyaero::example::manual_single_stage(),
    )?;
    println!("wrote {}", args.output.display());
    Ok(())
}
