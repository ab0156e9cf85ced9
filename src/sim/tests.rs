//! The engine's flights checked against independent physics: closed forms (parabola, rocket
//! equation, terminal descent), a 3-D point-mass integration for Coriolis, wind resolution, and long tables flown like short
//! ones.
//! They compare with the physics tables directly, so they live inside the crate.

mod coriolis;
mod engine;
mod space;
mod tables;
mod wind;
