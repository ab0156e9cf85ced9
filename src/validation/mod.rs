//! The validation set: SKYAERO input workbooks of real flights and published cases, each carrying
//! what it is checked against (measured apogee, RocketPy's published simulation, a flight log),
//! and the report that runs them all (`skyaero validate`, docs/validation.md).
//!
//! The manual asks that a trajectory tool be validated "with a simple test case … from published
//! data or a conducted flight test" (M4); these workbooks are that validation, shipped with the
//! tool so that anyone can re-run it. Each workbook is an ordinary input workbook (the template's
//! sheets) plus a `Validation` sheet written and read here, so the case's reference data and the
//! judgement its inputs needed travel with its inputs.

mod case;
mod descent;
mod error;
#[cfg(feature = "cli")]
mod plot;
mod report;

pub use case::{add_case_sheet, read_case, Case, CaseKind, LogPoint};
pub use descent::{Descent, DescentRate, GLITCH_RATE_MPS, LANDED_AGL_M, MIN_BAND_M, SETTLE_S};
pub use error::ValidationError;
#[cfg(feature = "cli")]
pub use plot::{draw_altitude_png, write_altitude_png};
pub use report::{
    case_files, descent_markdown, markdown, mean_absolute_errors, validate, validate_with_labels,
    write_report_workbook, CaseResult, HOT_DAY_DELTA_F, MARKDOWN_HEADER,
};

/// Metres in one foot (exact): the flights are reported in metres, the engine flies feet.
pub const METRES_PER_FOOT: f64 = 0.3048;

/// The sheet of a validation workbook that holds the case's reference data; the case reads and
/// writes it and the errors name it, so it lives in the folder's own file, which both import.
pub const CASE_SHEET: &str = "Validation";
