//! Warnings: what a user should know about a run that still flies. Each has a stable code, so a
//! script can pick out one kind (`run --json` gives `code` and `message`) without parsing the
//! text, and the cells it concerns, so a report can point at them.
//!
//! A deck may acknowledge a code with a reason (the Input sheet's "Acknowledged Warnings"
//! table, the deck's `acknowledged_warnings`): a warning the user has looked at and accepted
//! still appears in every report, marked acknowledged, but a terminal shows all of them as one
//! line, so the warnings that are new stand out.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The kinds of warning, each with a stable code ([`WarningCode::as_str`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(into = "&'static str", try_from = "String")]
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
    /// A chute with a trigger (apogee, a descent altitude) did not open by it: the phase
    /// schedule opened it first, a later chute opened first and skipped it, or its trigger
    /// altitude lies above the apogee.
    ChuteTrigger,
}

impl WarningCode {
    /// Every code, in the order of the enum.
    pub const ALL: [WarningCode; 15] = [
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
        WarningCode::ChuteTrigger,
    ];

    /// The code a text spells (any case, spaces or underscores for the dashes), if any.
    pub fn parse(text: &str) -> Option<WarningCode> {
        let t: String = text
            .trim()
            .to_ascii_lowercase()
            .chars()
            .map(|c| if c == '_' || c == ' ' { '-' } else { c })
            .collect();
        WarningCode::ALL.into_iter().find(|c| c.as_str() == t)
    }

    /// Every code, comma-separated, for messages.
    pub fn list() -> String {
        let all: Vec<&str> = WarningCode::ALL.iter().map(|c| c.as_str()).collect();
        all.join(", ")
    }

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
            WarningCode::ChuteTrigger => "chute-trigger",
        }
    }
}

impl From<WarningCode> for &'static str {
    fn from(c: WarningCode) -> Self {
        c.as_str()
    }
}

impl TryFrom<String> for WarningCode {
    type Error = String;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        WarningCode::parse(&s).ok_or_else(|| {
            format!(
                "{s:?} is not a warning code; the codes are {}",
                WarningCode::list()
            )
        })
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

/// A deck's acknowledgement of a warning code: the user has looked at every warning of that
/// kind and accepts it, for the reason given.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Acknowledgement {
    /// The warning code acknowledged.
    pub code: WarningCode,
    /// Why the warning is accepted (shown beside it).
    pub reason: String,
}

/// A warning as a report gives it: with whether the deck acknowledges its code, and why.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub struct ReportedWarning {
    /// The warning.
    #[serde(flatten)]
    pub warning: Warning,
    /// True when the deck acknowledges the warning's code.
    pub acknowledged: bool,
    /// The deck's reason, when acknowledged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

/// A run's warnings against a deck's acknowledgements.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct Acknowledged {
    /// Every warning, in order, each marked.
    pub warnings: Vec<ReportedWarning>,
    /// Acknowledgements of codes no warning of the run has: stale, or meant for another run.
    pub unraised: Vec<Acknowledgement>,
}

impl Acknowledged {
    /// Mark each warning whose code the deck acknowledges (the first acknowledgement of a code
    /// gives the reason), and list the acknowledgements that match no warning.
    pub fn new(warnings: &[Warning], acks: &[Acknowledgement]) -> Acknowledged {
        let reported = warnings
            .iter()
            .map(|w| {
                let ack = acks.iter().find(|a| a.code == w.code);
                ReportedWarning {
                    warning: w.clone(),
                    acknowledged: ack.is_some(),
                    reason: ack.map(|a| a.reason.clone()),
                }
            })
            .collect();
        let unraised = acks
            .iter()
            .filter(|a| !warnings.iter().any(|w| w.code == a.code))
            .cloned()
            .collect();
        Acknowledged {
            warnings: reported,
            unraised,
        }
    }

    /// The warnings the deck does not acknowledge.
    pub fn open(&self) -> impl Iterator<Item = &Warning> {
        self.warnings
            .iter()
            .filter(|w| !w.acknowledged)
            .map(|w| &w.warning)
    }

    /// The acknowledged warnings as one line, or none when there are none: "1 warning
    /// acknowledged in the deck: motor-mismatch (the manual's own value)".
    pub fn summary_line(&self) -> Option<String> {
        let acked: Vec<&ReportedWarning> =
            self.warnings.iter().filter(|w| w.acknowledged).collect();
        if acked.is_empty() {
            return None;
        }
        let mut codes: Vec<String> = Vec::new();
        for w in &acked {
            let code = w.warning.code.as_str();
            let item = match acked
                .iter()
                .filter(|o| o.warning.code == w.warning.code)
                .count()
            {
                1 => format!("{code} ({})", w.reason.as_deref().unwrap_or_default()),
                n => format!("{code} ×{n} ({})", w.reason.as_deref().unwrap_or_default()),
            };
            if !codes.contains(&item) {
                codes.push(item);
            }
        }
        let count = match acked.len() {
            1 => "1 warning".to_string(),
            n => format!("{n} warnings"),
        };
        Some(format!(
            "{count} acknowledged in the deck: {}",
            codes.join("; ")
        ))
    }

    /// One note per acknowledgement no warning of the run has.
    pub fn unraised_notes(&self) -> Vec<String> {
        self.unraised
            .iter()
            .map(|a| {
                format!(
                    "the deck acknowledges {} ({}) but the run raised no such warning; remove \
                     the acknowledgement if it no longer applies",
                    a.code, a.reason
                )
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_stable_kebab_case_and_distinct() {
        let all = WarningCode::ALL;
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

    #[test]
    fn every_code_parses_back_and_others_are_refused() {
        for c in WarningCode::ALL {
            assert_eq!(WarningCode::parse(c.as_str()), Some(c));
            let json = serde_json::to_string(&c).unwrap();
            assert_eq!(serde_json::from_str::<WarningCode>(&json).unwrap(), c);
        }
        assert_eq!(
            WarningCode::parse(" Motor_Mismatch "),
            Some(WarningCode::MotorMismatch)
        );
        assert_eq!(WarningCode::parse("motor"), None);
        let e = serde_json::from_str::<WarningCode>("\"w-p\"").unwrap_err();
        assert!(e.to_string().contains("motor-mismatch"), "{e}");
    }

    #[test]
    fn acknowledged_warnings_are_marked_summarised_and_stale_ones_noted() {
        let warnings = [
            Warning::new(WarningCode::MotorMismatch, "W_p differs"),
            Warning::new(WarningCode::NoApogee, "no apogee"),
            Warning::new(WarningCode::MotorMismatch, "thrust differs"),
        ];
        let acks = [
            Acknowledgement {
                code: WarningCode::MotorMismatch,
                reason: "the manual's value".into(),
            },
            Acknowledgement {
                code: WarningCode::BeyondWindTable,
                reason: "old".into(),
            },
        ];
        let a = Acknowledged::new(&warnings, &acks);
        let marks: Vec<bool> = a.warnings.iter().map(|w| w.acknowledged).collect();
        assert_eq!(marks, [true, false, true]);
        let open: Vec<&str> = a.open().map(|w| w.message.as_str()).collect();
        assert_eq!(open, ["no apogee"]);
        assert_eq!(
            a.summary_line().unwrap(),
            "2 warnings acknowledged in the deck: motor-mismatch ×2 (the manual's value)"
        );
        assert_eq!(a.unraised.len(), 1);
        assert!(a.unraised_notes()[0].contains("beyond-wind-table (old)"));
        let json = serde_json::to_value(&a.warnings[0]).unwrap();
        assert_eq!(json["acknowledged"], true);
        assert_eq!(json["reason"], "the manual's value");
        assert_eq!(json["code"], "motor-mismatch");
        let none = Acknowledged::new(&warnings[1..2], &[]);
        assert_eq!(none.summary_line(), None);
        let json = serde_json::to_value(&none.warnings[0]).unwrap();
        assert_eq!(json["acknowledged"], false);
        assert!(json.get("reason").is_none());
    }
}
