//! Exact conversion factors from the metric units motor files use to SKYAERO's English units.

/// Newtons in one pound-force (exact by definition: 0.45359237 kg × 9.80665 m/s²).
pub const NEWTONS_PER_LBF: f64 = 4.448_221_615_260_5;

/// Kilograms in one pound (exact by definition).
pub const KILOGRAMS_PER_LB: f64 = 0.453_592_37;

/// Millimetres in one inch (exact by definition).
pub const MILLIMETRES_PER_INCH: f64 = 25.4;

/// Grams in one pound, for RockSim's masses.
pub(super) const GRAMS_PER_LB: f64 = KILOGRAMS_PER_LB * 1000.0;

/// Newtons in one kilogram-force (exact by definition: standard gravity 9.80665 m/s²).
pub const NEWTONS_PER_KGF: f64 = 9.806_65;

/// A unit a thrust column may be in: what `--unit` names and a header may state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ForceUnit {
    /// Newtons, RASP's and RocketPy's unit.
    Newton,
    /// Kilonewtons.
    Kilonewton,
    /// Pound-force, SKYAERO's unit.
    PoundForce,
    /// Kilogram-force, common on test stands.
    KilogramForce,
}

impl ForceUnit {
    /// Pounds-force in one of this unit.
    pub fn lbf_per_unit(self) -> f64 {
        match self {
            Self::Newton => 1.0 / NEWTONS_PER_LBF,
            Self::Kilonewton => 1e3 / NEWTONS_PER_LBF,
            Self::PoundForce => 1.0,
            Self::KilogramForce => NEWTONS_PER_KGF / NEWTONS_PER_LBF,
        }
    }

    /// The unit a header word or `--unit` value names (`N`, `newtons`, `kN`, `lbf`, `lb`,
    /// `lbs`, `kgf`, `kp`), compared without case.
    pub fn from_word(word: &str) -> Option<Self> {
        match word.to_ascii_lowercase().as_str() {
            "n" | "newton" | "newtons" => Some(Self::Newton),
            "kn" | "kilonewton" | "kilonewtons" => Some(Self::Kilonewton),
            "lbf" | "lb" | "lbs" => Some(Self::PoundForce),
            "kgf" | "kp" => Some(Self::KilogramForce),
            _ => None,
        }
    }
}

impl std::str::FromStr for ForceUnit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::from_word(s)
            .ok_or_else(|| format!("unknown thrust unit {s:?}: expected N, kN, lbf or kgf"))
    }
}

/// A unit a time column may be in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum TimeUnit {
    /// Seconds.
    Second,
    /// Milliseconds, as some data loggers write.
    Millisecond,
}

impl TimeUnit {
    /// Seconds in one of this unit.
    pub fn seconds_per_unit(self) -> f64 {
        match self {
            Self::Second => 1.0,
            Self::Millisecond => 1e-3,
        }
    }

    /// The unit a header word or `--time-unit` value names (`s`, `sec`, `seconds`, `ms`,
    /// `msec`, `milliseconds`), compared without case.
    pub fn from_word(word: &str) -> Option<Self> {
        match word.to_ascii_lowercase().as_str() {
            "s" | "sec" | "secs" | "second" | "seconds" => Some(Self::Second),
            "ms" | "msec" | "millisecond" | "milliseconds" => Some(Self::Millisecond),
            _ => None,
        }
    }
}

impl std::str::FromStr for TimeUnit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::from_word(s).ok_or_else(|| format!("unknown time unit {s:?}: expected s or ms"))
    }
}

/// Units the user states for a thrust table whose header does not (`--unit`, `--time-unit`):
/// the converters never guess a unit (a newton read as a pound-force is a 4.4× error).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct ThrustUnits {
    /// The time unit, for a time column whose header states none.
    pub time: Option<TimeUnit>,
    /// The thrust unit, for a thrust column whose header states none.
    pub thrust: Option<ForceUnit>,
}

impl ThrustUnits {
    /// Seconds and newtons, the units RocketPy's CSV thrust curves are in.
    pub const SECONDS_NEWTONS: Self = Self {
        time: Some(TimeUnit::Second),
        thrust: Some(ForceUnit::Newton),
    };
}
