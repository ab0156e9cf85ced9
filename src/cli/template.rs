//! `skyaero template`: the input workbook pre-filled with the manual's example rocket.

use anyhow::Result;
use std::path::PathBuf;

/// Arguments of `skyaero template`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Example:\n  skyaero template -o my-rocket.xlsx")]
pub struct Args {
    /// Where to write the template.
    #[arg(short, long, default_value = "skyaero-template.xlsx")]
    output: PathBuf,
}

/// Run the subcommand.
pub fn run(args: Args) -> Result<()> {
    skyaero::workbook::template::write_template(&args.output)?;
    println!("wrote {}", args.output.display());
    Ok(())
}
