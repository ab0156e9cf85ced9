//! The physics: pure functions and small per-run models, no I/O (architecture.md).

pub mod aero;
pub mod atmosphere;
pub mod coriolis;
pub mod coriolis_online;
pub mod gravity;
pub mod inertia;
pub mod launcher_angles;
pub mod power_table;
pub mod propulsion;
pub mod table;
pub mod wind;
