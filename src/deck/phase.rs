//! The thirteen SKYAERO phases (model §7, manual Figure 12) and what each one means for the
//! equations of motion: which stage is the lowest one attached, whether a motor burns, whether the
//! rocket is on the launcher, which parachute is open and which time step applies.

use serde::{Deserialize, Serialize};

/// Number of phases in the SKYAERO phase table (model §7).
pub const PHASE_COUNT: usize = 13;

/// One of the thirteen phases, numbered 1..=13 as in the workbook.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct PhaseId(pub u8);

/// What happens in a phase: the force model the engine applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhaseKind {
    /// Coasting flight of a stack whose lowest stage is `stage`; no thrust.
    Coast,
    /// First-stage coast hanging on the pre-ignition (stabilisation) chute (air/balloon launch).
    PreIgnitionChute,
    /// Powered flight constrained to the launcher rail (phase 3).
    Launcher,
    /// Powered free flight.
    Powered,
    /// Coasting on the drogue parachute (phase 12).
    Drogue,
    /// Coasting on the main parachute (phase 13); the drogue stays attached (model §6).
    Main,
}

/// Which integration time step a phase uses (manual Figure 7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepKind {
    /// The general step (default 0.05 s).
    General,
    /// The drogue-phase step (pre-ignition chute and drogue).
    Drogue,
    /// The main-chute step.
    Main,
}

impl PhaseId {
    /// Phase 3, first-stage powered flight on the launcher.
    pub const LAUNCHER: PhaseId = PhaseId(3);
    /// Phase 4, first-stage powered free flight: it keeps the launcher's burn schedule, and an
    /// air launch that skips phase 3 ignites on a virtual launcher here (model §7).
    pub const FIRST_STAGE_FREE_POWERED: PhaseId = PhaseId(4);

    /// All thirteen phases in table order.
    pub fn all() -> impl Iterator<Item = PhaseId> {
        (1..=PHASE_COUNT as u8).map(PhaseId)
    }

    /// Zero-based index into the phase table.
    pub fn index(self) -> usize {
        usize::from(self.0.saturating_sub(1))
    }

    /// The workbook's name for the phase (manual Figure 12).
    pub fn name(self) -> &'static str {
        PHASE_NAMES
            .get(self.index())
            .copied()
            .unwrap_or("unknown phase")
    }

    /// The force model of the phase.
    pub fn kind(self) -> PhaseKind {
        match self.0 {
            2 => PhaseKind::PreIgnitionChute,
            3 => PhaseKind::Launcher,
            4 | 7 | 10 => PhaseKind::Powered,
            12 => PhaseKind::Drogue,
            13 => PhaseKind::Main,
            _ => PhaseKind::Coast,
        }
    }

    /// The stage whose phases these are (1..=3); `None` for the recovery phases 12 and 13,
    /// which fly whatever stack is left.
    pub fn stage(self) -> Option<usize> {
        match self.0 {
            1..=5 => Some(1),
            6..=8 => Some(2),
            9..=11 => Some(3),
            _ => None,
        }
    }

    /// The time step this phase integrates with.
    pub fn step_kind(self) -> StepKind {
        match self.kind() {
            PhaseKind::PreIgnitionChute | PhaseKind::Drogue => StepKind::Drogue,
            PhaseKind::Main => StepKind::Main,
            _ => StepKind::General,
        }
    }

    /// True when the phase opens a parachute.
    pub fn is_chute(self) -> bool {
        matches!(
            self.kind(),
            PhaseKind::PreIgnitionChute | PhaseKind::Drogue | PhaseKind::Main
        )
    }
}

impl std::fmt::Display for PhaseId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} - {}", self.0, self.name())
    }
}

/// Phase names as the manual's Figure 12 prints them.
pub const PHASE_NAMES: [&str; PHASE_COUNT] = [
    "First Stage Coasting Flight",
    "1st Stage Coasting Stabilization Parachute",
    "First Stage Powered Flight on launcher",
    "First Stage Powered (Free) Flight",
    "First Stage Coasting Flight",
    "Second Stage Coasting Flight (before ignition)",
    "Second Stage Powered Free Flight",
    "Second Stage Coasting Flight",
    "Third Stage Coasting Flight (before ignition)",
    "Third Stage Powered Free Flight",
    "Third Stage Coasting Flight",
    "Coasting on Drogue Parachute",
    "Coasting on Main Parachute",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_and_stages_follow_the_phase_table() {
        assert_eq!(PhaseId(3).kind(), PhaseKind::Launcher);
        assert_eq!(PhaseId(7).kind(), PhaseKind::Powered);
        assert_eq!(PhaseId(6).stage(), Some(2));
        assert_eq!(PhaseId(12).stage(), None);
        assert_eq!(PhaseId(13).step_kind(), StepKind::Main);
        assert_eq!(PhaseId(2).step_kind(), StepKind::Drogue);
        assert_eq!(PhaseId::all().count(), 13);
    }
}
