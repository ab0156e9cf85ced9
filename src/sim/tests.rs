//! The engine's flights checked against independent physics: closed forms (parabola, rocket
//! equation, terminal descent), a 3-D point-mass integration for Coriolis, and wind resolution.
//! They compare with the physics tables directly, so they live inside the crate.

mod coriolis;
mod engine;
mod wind;
