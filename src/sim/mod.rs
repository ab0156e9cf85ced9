//! The simulation: the phase/event machine, the RK4 stepper and the flight record
//! (architecture.md). Pure functions of a deck; no I/O.

pub mod checks;
mod derived;
mod engine;
mod events;
pub mod flight;
pub mod model;
mod plan;
pub mod stepper;

pub use derived::{cached_differences, derived_constants};
pub use engine::{run, RunError};
pub use flight::{
    CriticalEvent, Derived, EventPoint, Flight, PhaseSummary, Quantity, SolutionRow, StageDerived,
    SOLUTION_COLUMNS,
};
pub use plan::{enabled_phases, stack_weight_lb, weight_summary};
