//! The critical events a flight records (manual §3.3, model §7), typed so the engine never builds
//! or compares event names as text; the names (`burnout_1`, `max_q`...) appear only at the edges,
//! in the JSON summary, the CSV and the Critical Events sheet.

use serde::{Serialize, Serializer};

/// One kind of critical event. Stage numbers are 1-based (1..=3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Event {
    /// The rocket starts to move on the launcher, or is released in flight.
    Liftoff,
    /// It leaves the (real or virtual) launcher.
    LauncherExit,
    /// A stage's motor ignites.
    Ignition(u8),
    /// A stage's motor stops.
    Burnout(u8),
    /// A stage is dropped.
    Separation(u8),
    /// The pre-ignition (stabilisation) chute opens (phase 2).
    PreIgnitionChute,
    /// The drogue opens (phase 12).
    DrogueDeploy,
    /// The main chute opens (phase 13).
    MainDeploy,
    /// Highest point of the trajectory.
    Apogee,
    /// Largest dynamic pressure of the ascent (lift-off to apogee): what structures are sized by.
    MaxQ,
    /// Largest Mach number of the ascent (lift-off to apogee).
    MaxMach,
    /// Largest dynamic pressure of the flight, on the descent, when above the ascent's.
    MaxQDescent,
    /// Largest Mach number of the flight, on the descent, when above the ascent's.
    MaxMachDescent,
    /// Return to the desired impact altitude.
    Impact,
}

impl Event {
    /// The stable snake-case name (`burnout_1`): the JSON and CSV value and the sheets' text.
    pub fn name(self) -> &'static str {
        let staged = |names: [&'static str; 3], n: u8| {
            names
                .get(usize::from(n.saturating_sub(1)))
                .copied()
                .unwrap_or("unknown_stage_event")
        };
        match self {
            Event::Liftoff => "liftoff",
            Event::LauncherExit => "launcher_exit",
            Event::Ignition(n) => staged(["ignition_1", "ignition_2", "ignition_3"], n),
            Event::Burnout(n) => staged(["burnout_1", "burnout_2", "burnout_3"], n),
            Event::Separation(n) => staged(["separation_1", "separation_2", "separation_3"], n),
            Event::PreIgnitionChute => "pre_ignition_chute",
            Event::DrogueDeploy => "drogue_deploy",
            Event::MainDeploy => "main_deploy",
            Event::Apogee => "apogee",
            Event::MaxQ => "max_q",
            Event::MaxMach => "max_mach",
            Event::MaxQDescent => "max_q_descent",
            Event::MaxMachDescent => "max_mach_descent",
            Event::Impact => "impact",
        }
    }
}

impl std::fmt::Display for Event {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Event {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl PartialEq<&str> for Event {
    fn eq(&self, other: &&str) -> bool {
        self.name() == *other
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_documented_ones() {
        assert_eq!(Event::Burnout(1).name(), "burnout_1");
        assert_eq!(Event::Separation(2).to_string(), "separation_2");
        assert_eq!(Event::Ignition(3).name(), "ignition_3");
        assert_eq!(Event::MaxQ.name(), "max_q");
        assert_eq!(
            serde_json::to_string(&Event::PreIgnitionChute).unwrap(),
            "\"pre_ignition_chute\""
        );
    }
}
