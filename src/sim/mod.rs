//! The simulation: the prepared run, the phase/event machine, the RK4 stepper and the flight
//! record (architecture.md). Pure functions of a deck; no I/O.

mod angles;
mod assemble;
pub mod checks;
mod derived;
mod engine;
mod event;
mod events;
mod fast;
pub mod flight;
pub mod model;
mod plan;
mod prepare;
mod segment;
pub mod stepper;
mod stop;
mod timing;
mod wind_runs;

pub use crate::physics::coriolis::CoriolisCorrections;
pub use crate::physics::coriolis_online::OnlineCoriolis;
pub use crate::physics::launcher_angles::{LauncherAngles, LauncherAnglesInput};
pub use crate::physics::wind::ResolvedWind;
pub use angles::{launcher_settings, AnglesError, AnglesIteration, AnglesRequest, AnglesSolution};
pub use engine::{run, RunError};
pub use event::Event;
pub use fast::{fly_winds_fast, FastSteps};
pub use flight::{
    CriticalEvent, Derived, EventPoint, Flight, PhaseSummary, Quantity, SolutionRow, StageDerived,
    SOLUTION_COLUMNS,
};
pub use prepare::Prepared;
pub use wind_runs::{
    flights_per_impact, fly_winds, range_at, with_component, CoriolisApplied, GroundPoint,
    ImpactPoint, WindFlights,
};

#[cfg(test)]
mod tests;
