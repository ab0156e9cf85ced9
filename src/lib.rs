//! skyaero: runs SKYAERO sounding-rocket trajectory workbooks natively.
//!
//! A workbook goes in, a workbook comes out, and the physics never sees a cell
//! (`docs` of the repository, architecture): [`deck::Deck`] → [`sim::run`] → [`sim::Flight`].

pub mod batch;
pub mod compare;
pub mod convert;
pub mod deck;
pub mod dispersion;
pub mod physics;
pub mod report;
pub mod sim;
pub mod workbook;

pub use deck::Deck;
pub use sim::{run, Flight, Prepared, RunError};
