//! skyaero: runs SKYAERO sounding-rocket trajectory workbooks natively.
//!
//! A workbook goes in, a workbook comes out, and the physics never sees a cell
//! (docs/architecture.md): [`read_deck`] → [`Deck::prepare`] → [`Prepared::fly`] → [`Flight`] →
//! [`write_output`] (or [`summary_json`], [`solution_csv`], [`events_csv`]).
//!
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use std::path::Path;
//! let input = Path::new("samples/manual-single-stage.xlsx");
//! let read = skyaero::read_deck(input)?;
//! let flight = skyaero::run(&read.deck)?;
//! assert!(flight.apogee.altitude_ft > 10_000.0);
//! let dir = tempfile::tempdir()?;
//! let output = dir.path().join("manual.skyaero.xlsx");
//! skyaero::write_output(&output, &[input], &read.deck, &flight)?;
//! assert!(output.exists());
//! # Ok(())
//! # }
//! ```
//!
//! For many variants of one deck (dispersion, launcher-angle sweeps), prepare once per variant
//! and fly: a [`Prepared`] is `Send + Sync` and [`Prepared::fly`] takes `&self`.
#![warn(missing_docs)]

// The crate names itself in its tests as the integration tests name it, so the test helpers in
// `tests/support/` serve both.
#[cfg(test)]
extern crate self as skyaero;

pub mod batch;
pub mod compare;
pub mod convert;
mod deck;
pub mod dispersion;
mod label;
mod layout;
mod message;
pub mod outputs;
mod physics;
mod report;
mod sim;
pub mod validation;
mod workbook;

pub use deck::boundary_layer::PowerLawProfile;
pub use deck::example;
pub use deck::{
    AtmosphereModel, Chute, Deck, DeckError, DeployTrigger, DragPoint, EventMode,
    InitialConditions, Issue, Options, Parachutes, PhaseId, PhaseKind, PhaseSetting, Site, Stage,
    StepKind, ThrustPoint, TimeSteps, Wind, WindComponent, WindPoint, PHASE_COUNT, PHASE_NAMES,
};
pub use message::with_causes as error_with_causes;
pub use report::{
    angles_json, angles_summary, events_csv, solution_csv, summary, summary_json, winds_summary,
    winds_summary_json, AnglesSummary, ImpactSummary, Summary, SweepPoint,
};
pub use sim::checks::{after_flight, before_flight, fit_powered_phase, Finding};
pub use sim::{
    flights_per_impact, fly_winds, fly_winds_fast, launcher_settings, range_at, run,
    with_component, AnglesError, AnglesIteration, AnglesRequest, AnglesSolution, CoriolisApplied,
    CoriolisCorrections, CriticalEvent, Derived, Event, EventPoint, FastSteps, Flight, GroundPoint,
    ImpactPoint, LauncherAngles, LauncherAnglesInput, OnlineCoriolis, PhaseSummary, Prepared,
    Quantity, ResolvedWind, RunError, SolutionRow, StageDerived, WindFlights, SOLUTION_COLUMNS,
};
pub use workbook::atomic::{save_workbook, write_atomically, write_atomically_with};
pub use workbook::guard::install_quiet_hook;
pub use workbook::limits::LimitError;
pub use workbook::open::OpenError;
pub use workbook::range::{read_range, RangeError};
pub use workbook::read::{
    read_deck_file as read_deck, read_deck_file_with_labels as read_deck_with_labels, FoundInput,
    InputProblem, LabelCandidate, LabelMap, LabelMapError, LabelPlace, ReadError, ReadResult,
};
pub use workbook::template::{input_workbook, write_template};
pub use workbook::{
    write_angles_output, write_input_workbook, write_output, write_wind_output, WriteError,
};
