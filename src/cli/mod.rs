//! The `skyaero` command line (clap): thin subcommands that parse arguments, call the library and
//! report. Every error reaches the user as one clear message and a non-zero exit status.

/// The CLI's messages never panic: a standard error (or output) that is a closed pipe must not
/// turn a command's exit status into a panic's 101. These shadow the standard macros in every
/// subcommand and drop what cannot be written.
macro_rules! eprintln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

macro_rules! println {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

macro_rules! print {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($arg)*);
    }};
}

mod angles;
mod batch;
mod compare;
mod convert;
mod convert_wind;
mod deck_file;
mod directions;
mod dispersion;
mod errors;
mod inspect;
mod maps;
mod progress;
mod run;
mod template;
mod validate;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Run SKYAERO sounding-rocket trajectory workbooks natively.
#[derive(Debug, Parser)]
#[command(name = "skyaero", version, about, long_about = None)]
#[command(
    after_help = "Example:\n  skyaero run samples/manual-single-stage.xlsx\n  skyaero template -o my-rocket.xlsx"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Fly a workbook (or a JSON/TOML deck) and write the Solution, events and charts.
    Run(run::Args),
    /// List every input found in a workbook, the derived constants and warnings.
    Inspect(inspect::Args),
    /// Write the input template pre-filled with the manual's example rocket.
    Template(template::Args),
    /// Convert motor thrust curves, drag curves and wind tables into SKYAERO tables.
    #[command(subcommand)]
    #[command(
        after_help = "Examples:\n  skyaero convert thrust AeroTech_M1939W.eng\n  \
skyaero convert drag rasaero-export.csv\n  skyaero convert wind winds.csv --msl --site-altitude-ft 1898"
    )]
    Convert(convert::Command),
    /// Cross-check against a workbook SKYAERO's VBA has already run.
    Compare(compare::Args),
    /// Fly many workbooks in parallel into one summary (exit 1 if any failed).
    Batch(batch::Args),
    /// Monte Carlo impact dispersion over the deck's uncertainties; `merge` combines shards.
    Dispersion(Box<dispersion::Args>),
    /// Launcher QE and azimuth for a desired impact point (the manual's procedure, then refined).
    Angles(angles::Args),
    /// Fly the validation set of real flights and published cases and report the errors.
    Validate(validate::Args),
}

/// Parse the command line and run it.
pub fn main() -> ExitCode {
    main_with(std::env::args_os())
}

/// Run the command line `args` (the program name first), as `main` runs the process's own.
pub fn main_with<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    skyaero::files::install_quiet_hook();
    on_interrupt_remove_temporaries();
    let cli = Cli::parse_from(args);
    let result = match cli.command {
        Command::Run(a) => run::run(a),
        Command::Inspect(a) => inspect::run(a),
        Command::Template(a) => template::run(a),
        Command::Convert(c) => convert::run(c),
        Command::Compare(a) => return compare::run(a),
        Command::Batch(a) => return batch::run(a),
        Command::Dispersion(a) => match dispersion::run(*a) {
            Ok(code) => return code,
            Err(e) => Err(e),
        },
        Command::Angles(a) => angles::run(a),
        Command::Validate(a) => validate::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A closed pipe (`skyaero inspect x.xlsx | head`) is the reader's choice, not an error.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", errors::render(&e));
            ExitCode::from(errors::code(&e))
        }
    }
}

/// On Ctrl-C (SIGINT) or SIGTERM, remove the temporary files of the outputs being written (a
/// long study's runs file is tens of MB) and exit with the shell's status for an interrupt,
/// 130. A set of outputs being renamed into place finishes first, so none is left half-replaced.
fn on_interrupt_remove_temporaries() {
    let _ = ctrlc::set_handler(|| {
        skyaero::outputs::remove_temporaries();
        eprintln!("\ninterrupted: the unfinished outputs were removed");
        std::process::exit(130);
    });
}

/// An input must be a file: a folder is said to be one (not "Invalid argument" from the zip
/// reader), with `advice` on what to do instead.
fn input_file(path: &std::path::Path, advice: &str) -> anyhow::Result<()> {
    let meta = std::fs::metadata(path)
        .map_err(anyhow::Error::new)
        .map_err(|e| e.context(format!("cannot read {}", path.display())))?;
    if meta.is_dir() {
        anyhow::bail!(
            "{} is a folder, not a workbook or deck: {advice}",
            path.display()
        );
    }
    Ok(())
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
