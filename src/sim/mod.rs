//! The simulation: the prepared run, the phase/event machine, the RK4 stepper and the flight
//! record (architecture.md). Pure functions of a deck; no I/O.

mod angles;
mod assemble;
mod booster;
pub mod checks;
mod derived;
mod engine;
mod error;
mod event;
mod events;
mod fast;
pub mod flight;
mod machine;
pub mod model;
mod models;
mod plan;
mod prepare;
mod run;
mod segment;
mod step;
pub mod stepper;
mod stop;
mod timing;

pub use crate::physics::coriolis::CoriolisCorrections;
pub use crate::physics::coriolis_online::OnlineCoriolis;
pub use crate::physics::launcher_angles::{LauncherAngles, LauncherAnglesInput};
pub use crate::physics::wind::ResolvedWind;
pub use angles::{launcher_settings, AnglesError, AnglesIteration, AnglesRequest, AnglesSolution};
pub use booster::{booster_deck, BoosterImpact};
pub use error::RunError;
pub use event::Event;
pub use flight::{
    CriticalEvent, Derived, EventPoint, Flight, PhaseSummary, Quantity, Separation, SolutionRow,
    StageDerived, SOLUTION_COLUMNS, SPACE_COLUMNS,
};
pub use prepare::Prepared;
pub use run::{
    flights_per_impact, CoriolisApplied, Fidelity, GroundPoint, ImpactPoint, ModelComparison, Run,
};

/// The primary flight of a deck flown in full, as the engine's own tests look at it.
#[cfg(test)]
pub(crate) fn fly_primary(deck: &crate::deck::Deck) -> Result<Flight, RunError> {
    Ok(deck.prepare()?.fly(Fidelity::Full)?.primary().clone())
}

/// A deck's run flown in full.
#[cfg(test)]
pub(crate) fn fly_run(deck: &crate::deck::Deck) -> Result<Run, RunError> {
    deck.prepare()?.fly(Fidelity::Full)
}

#[cfg(test)]
mod tests;
