//! Warnings: what a user should know about a run that still flies. Each has a stable code, so a
//! script can pick out one kind (`run --json` gives `code` and `message`) without parsing the
//! text, and the cells it concerns, so a report can point at them.

use serde::Serialize;
use std::fmt;

/// The kinds of warning, each with a stable code ([`WarningCode::as_str`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(into = "&'static str")]
#[non_exhaustive]
pub enum WarningCode {
    /// The reader met something it resolved but the user should check: a repeated label, an
    /// ignored stage block, an unreadable white cell, a blank wind selector.
    Workbook,
    /// A computed (white) cell the workbook carries differs from the value skyaero computes.
    CarriedCellDiffers,
    /// A powered phase is longer or shorter than its thrust table.
    PoweredPhaseSchedule,
    /// A stage's thrust table or propellant weight is not the motor its name says.
    MotorMismatch,
    /// The title names a motor that no stage flies.
    TitleMotor,
    /// An enabled phase never flew (the impact came first): a chute that never opened.
    PhaseNeverFlown,
    /// The flight went beyond the drag table's Mach numbers (its end values were held).
    BeyondDragTable,
    /// The flight went above the wind table (its top value was held).
    BeyondWindTable,
    /// A descent under a chute was faster than the ascent.
    FastChuteDescent,
    /// A chute opened above the dynamic-pressure limit.
    ChuteOpeningLoad,
    /// The velocity was constrained to a virtual launcher at an air-launch ignition.
    VelocityConstrained,
    /// The vertical velocity never changed sign in free flight.
    NoApogee,
    /// The desired impact altitude lies well below a ground launch's site.
    ImpactAltitude,
    /// A dispersion uncertainty varies an input the deck does not fly (a wind scale with no
    /// wind, a chute that never opens, a σ of 0): every run flies it at its nominal value.
    UncertaintyChangesNothing,
}

impl WarningCode {
    /// The stable code, as `run --json` writes it.
    pub fn as_str(self) -> &'static str {
        match self {
            WarningCode::Workbook => "workbook",
            WarningCode::CarriedCellDiffers => "carried-cell-differs",
            WarningCode::PoweredPhaseSchedule => "powered-phase-schedule",
            WarningCode::MotorMismatch => "motor-mismatch",
            WarningCode::TitleMotor => "title-motor",
            WarningCode::PhaseNeverFlown => "phase-never-flown",
            WarningCode::BeyondDragTable => "beyond-drag-table",
            WarningCode::BeyondWindTable => "beyond-wind-table",
            WarningCode::FastChuteDescent => "fast-chute-descent",
            WarningCode::ChuteOpeningLoad => "chute-opening-load",
            WarningCode::VelocityConstrained => "velocity-constrained",
            WarningCode::NoApogee => "no-apogee",
            WarningCode::ImpactAltitude => "impact-altitude",
            WarningCode::UncertaintyChangesNothing => "uncertainty-changes-nothing",
        }
    }
}

impl From<WarningCode> for &'static str {
    fn from(c: WarningCode) -> Self {
        c.as_str()
    }
}

impl fmt::Display for WarningCode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One warning: its code, the cells (or deck fields) it concerns, and the message, which names
/// them too and says what to change.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub struct Warning {
    /// The kind.
    pub code: WarningCode,
    /// The cells (`Input!D50`) or deck fields involved; may be empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub cells: Vec<String>,
    /// What is wrong and what to change.
    pub message: String,
}

impl Warning {
    /// A warning that names no cell apart from its text.
    pub fn new(code: WarningCode, message: impl Into<String>) -> Warning {
        Warning {
            code,
            cells: Vec::new(),
            message: message.into(),
        }
    }

    /// A warning concerning `cells`.
    pub fn at(code: WarningCode, cells: Vec<String>, message: impl Into<String>) -> Warning {
        Warning {
            code,
            cells,
            message: message.into(),
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_stable_kebab_case_and_distinct() {
        let all = [
            WarningCode::Workbook,
            WarningCode::CarriedCellDiffers,
            WarningCode::PoweredPhaseSchedule,
            WarningCode::MotorMismatch,
            WarningCode::TitleMotor,
            WarningCode::PhaseNeverFlown,
            WarningCode::BeyondDragTable,
            WarningCode::BeyondWindTable,
            WarningCode::FastChuteDescent,
            WarningCode::ChuteOpeningLoad,
            WarningCode::VelocityConstrained,
            WarningCode::NoApogee,
            WarningCode::ImpactAltitude,
            WarningCode::UncertaintyChangesNothing,
        ];
        let mut codes: Vec<&str> = all.iter().map(|c| c.as_str()).collect();
        assert!(codes
            .iter()
            .all(|c| c.chars().all(|ch| ch.is_ascii_lowercase() || ch == '-')));
        codes.sort_unstable();
        codes.dedup();
        assert_eq!(codes.len(), all.len());
        let json = serde_json::to_string(&Warning::new(WarningCode::NoApogee, "x")).unwrap();
        assert_eq!(json, r#"{"code":"no-apogee","message":"x"}"#);
    }
}
