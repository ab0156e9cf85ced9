//! Exact conversion factors from the metric units motor files use to SKYAERO's English units.

/// Newtons in one pound-force (exact by definition: 0.45359237 kg × 9.80665 m/s²).
pub const NEWTONS_PER_LBF: f64 = 4.448_221_615_260_5;

/// Kilograms in one pound (exact by definition).
pub const KILOGRAMS_PER_LB: f64 = 0.453_592_37;

/// Millimetres in one inch (exact by definition).
pub const MILLIMETRES_PER_INCH: f64 = 25.4;

/// Grams in one pound, for RockSim's masses.
pub(super) const GRAMS_PER_LB: f64 = KILOGRAMS_PER_LB * 1000.0;
