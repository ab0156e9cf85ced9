//! Converters from the motor and drag files other rocketry tools write to SKYAERO's tables.
//!
//! Thrust curves come from RASP `.eng` files (ThrustCurve.org, OpenRocket, RocketPy), RockSim
//! `.rse` files and CSV tables; drag curves from plain Mach–Cd CSV tables and the CSV exports of
//! RASAero II and OpenRocket; wind profiles from CSV tables and radiosonde soundings.
//! Everything is converted to SKYAERO's English units (s, lbf, lb,
//! in) and validated, and every error names the file and, where one line is to blame, the line.
//! The parsers take text and a source name, so they serve files, tests and pasted input alike;
//! [`read_thrust_file`] and [`read_drag_file`] read from disk.

mod catalogue;
mod drag;
mod drag_csv;
mod eng;
mod error;
mod files;
mod rse;
mod table;
mod template;
mod thrust;
mod thrust_csv;
mod units;
mod wind;

pub use catalogue::{designations, known_motor, KnownMotor};
pub use drag::{
    combine_power_on_off, drag_table_csv, power_on_from_power_off, BaseGeometry, CdKind, DragCurve,
    DragOptions, DragPoint,
};
pub use drag_csv::parse_drag_csv;
pub use eng::parse_eng;
pub use error::ConvertError;
pub use files::{read_drag_file, read_thrust_file};
pub use rse::parse_rse;
pub use thrust::{
    select_motor, thrust_table_csv, CurveSummary, MotorFacts, ThrustCurve, ThrustPoint,
};
pub use thrust_csv::parse_thrust_csv;
pub use units::{
    ForceUnit, ThrustUnits, TimeUnit, KILOGRAMS_PER_LB, MILLIMETRES_PER_INCH, NEWTONS_PER_KGF,
    NEWTONS_PER_LBF,
};
pub use wind::{
    components_from, is_sounding, parse_sounding, parse_wind_csv, wind_table_csv, AltitudeDatum,
    AltitudeUnit, SpeedUnit, WindCsvOptions, WindTable, MAX_WIND_MPS,
};
