//! skyaero: runs SKYAERO sounding-rocket trajectory workbooks natively.
//!
//! A workbook goes in, a workbook comes out, and the physics never sees a cell
//! (docs/architecture.md). There is one way through:
//!
//! 1. **read**: [`read_deck`] finds every input of a workbook (`.xlsx`, `.xlsm`, `.xls`,
//!    `.ods`) by its label, or reads a deck file (`.json`, `.toml`), and returns a
//!    [`ReadResult`]: the [`Deck`] (plain data in SKYAERO's English units, yours to change) and
//!    its [`Provenance`] (which cell each input came from);
//! 2. **prepare**: [`ReadResult::prepare`] (or [`Deck::prepare`] for a deck built in code)
//!    validates the deck once and decides everything that does not depend on the flight,
//!    giving a [`Prepared`] run;
//! 3. **fly**: [`Prepared::fly`] flies every wind run the deck's selector asks for and returns
//!    one [`Run`]: the primary [`Flight`] (its Solution rows and critical events), the
//!    cross-plane and reference flights where flown, the predicted [`ImpactPoint`] and the
//!    [`Warning`]s. [`Fidelity::Fast`] flies the same run for apogee and impact only, for
//!    Monte Carlo studies;
//! 4. **write**: [`write_output`] saves the output workbook (Solution, Critical Events, Phases,
//!    charts), [`summary_json`], [`solution_csv`] and [`events_csv`] give the text outputs.
//!
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use std::path::Path;
//! let input = Path::new("samples/manual-single-stage.xlsx");
//! let read = skyaero::read_deck(input)?;
//! let run = read.prepare()?.fly(skyaero::Fidelity::Full)?;
//! assert!(run.apogee().altitude_ft > 10_000.0);
//! let dir = tempfile::tempdir()?;
//! let output = dir.path().join("manual.skyaero.xlsx");
//! skyaero::write_output(&output, &[input], &run)?;
//! assert!(output.exists());
//! # Ok(())
//! # }
//! ```
//!
//! For many variants of one deck (a QE sweep, a dispersion study), change a copy of the deck,
//! prepare it and fly: a [`Prepared`] is `Send + Sync` and [`Prepared::fly`] takes `&self`.
//! The feature modules hold the rest: [`deck`] (the deck's parts), [`flight`] (what a flight
//! records), [`angles`] (launcher settings for an impact point), [`report`] (the JSON summary and
//! the CSV tables), [`files`] (atomic writing, workbook ranges, templates), [`convert`] (motor, drag and
//! wind files), [`dispersion`], [`batch`], [`validation`], [`compare`] and [`outputs`] (where a
//! command may write).
#![warn(missing_docs)]

// The command line names the library by its crate name, from the binary and from here alike.
extern crate self as skyaero;

pub mod batch;
/// The command line, shared by the `skyaero` binary and the Python package's `skyaero` command
/// (`cli::main_with`); not a library interface.
/// Its doc comments are the commands' help text (clap), written for a terminal, not rustdoc.
#[cfg(feature = "cli")]
#[doc(hidden)]
#[allow(missing_docs, rustdoc::all)]
pub mod cli;
pub mod compare;
pub mod convert;
pub mod deck;
pub mod dispersion;
pub mod geodesy;
mod label;
mod layout;
pub mod map;
mod message;
pub mod outputs;
mod physics;
pub mod report;
mod sim;
pub mod validation;
mod workbook;

pub use deck::{example, Deck, DeckError, Provenance, Warning, WarningCode, WindComponent};
pub use report::{events_csv, solution_csv, summary_json};
pub use sim::{
    Fidelity, Flight, GroundPoint, ImpactPoint, ModelComparison, Prepared, Run, RunError,
};
pub use workbook::read::{
    read_deck_file as read_deck, read_deck_file_with_labels as read_deck_with_labels, ReadError,
    ReadResult,
};
pub use workbook::{output_workbook, write_output, WriteError};

/// What a flight records: the Solution rows, the critical events, the phase and weight
/// summary, the derived constants (the Input sheet's white cells) and the corrections.
pub mod flight {
    pub use crate::sim::{booster_deck, BoosterImpact, Separation};
    pub use crate::sim::{
        CoriolisApplied, CoriolisCorrections, CriticalEvent, Derived, Event, EventPoint,
        OnlineCoriolis, PhaseSummary, Quantity, ResolvedWind, SolutionRow, StageDerived,
        SOLUTION_COLUMNS, SPACE_COLUMNS,
    };
}

/// Launcher settings for a desired impact point: the manual's Figure 15 procedure with its own
/// runs, then refined in a closed loop (`skyaero angles`).
pub mod angles {
    pub use crate::physics::launcher_angles::bearing_deg;
    pub use crate::report::{angles_json, angles_summary, AnglesSummary, SweepPoint};
    pub use crate::sim::{
        launcher_settings, AnglesError, AnglesIteration, AnglesRequest, AnglesSolution,
        LauncherAngles, LauncherAnglesInput,
    };
    pub use crate::workbook::write_angles_output;
}

/// Files: writing them atomically and never over an input, reading a workbook range, the input
/// template, deck files with their provenance, and what the reader found where.
pub mod files {
    pub use crate::message::with_causes as error_with_causes;
    pub use crate::workbook::atomic::{save_workbook, write_atomically, write_atomically_with};
    pub use crate::workbook::guard::install_quiet_hook;
    pub use crate::workbook::limits::LimitError;
    pub use crate::workbook::open::OpenError;
    pub use crate::workbook::range::{read_range, RangeError};
    pub use crate::workbook::read::{
        deck_file_json, FoundInput, InputProblem, LabelCandidate, LabelMap, LabelMapError,
        LabelPlace,
    };
    pub use crate::workbook::template::{input_workbook, write_template};
    pub use crate::workbook::write_input_workbook;
}
