//! The failure cases range safety asks for: each a transform of the deck before it is prepared
//! (the failed chute's drag turned off), so the engine flies a failure exactly as it flies any
//! deck. A failed chute keeps its phase and schedule, so the other chute still opens where its
//! own trigger or the phase table puts it; only the failed canopy adds no drag (Cd = 0).

use crate::deck::Deck;
use serde::{Deserialize, Serialize};

/// One failure case of a study (`--scenario`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Scenario {
    /// The deck as given.
    #[default]
    Nominal,
    /// The drogue never opens; the main still opens on its trigger.
    DrogueFails,
    /// The main never opens; the drogue flies to the ground.
    MainFails,
    /// No recovery chute opens: the worst-case footprint.
    Ballistic,
}

impl Scenario {
    /// Every scenario, in the order the study reports them.
    pub const ALL: [Scenario; 4] = [
        Scenario::Nominal,
        Scenario::DrogueFails,
        Scenario::MainFails,
        Scenario::Ballistic,
    ];

    /// The name the command line, the runs file and the reports use.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Nominal => "nominal",
            Scenario::DrogueFails => "drogue-fails",
            Scenario::MainFails => "main-fails",
            Scenario::Ballistic => "ballistic",
        }
    }

    /// The scenario of a name (as [`Scenario::name`] gives it).
    pub fn from_name(name: &str) -> Option<Scenario> {
        Scenario::ALL.into_iter().find(|s| s.name() == name.trim())
    }

    /// The deck of this scenario: the failed chutes' drag coefficients set to 0. The phases and
    /// deployment times stay, so a surviving chute opens when it would have.
    pub fn apply(self, deck: &mut Deck) {
        let (drogue, main) = match self {
            Scenario::Nominal => (false, false),
            Scenario::DrogueFails => (true, false),
            Scenario::MainFails => (false, true),
            Scenario::Ballistic => (true, true),
        };
        if drogue {
            deck.chutes.drogue.cd = 0.0;
        }
        if main {
            deck.chutes.main.cd = 0.0;
        }
    }
}

impl std::fmt::Display for Scenario {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_transforms_turn_off_the_failed_chutes() {
        for s in Scenario::ALL {
            assert_eq!(Scenario::from_name(s.name()), Some(s));
            let json = serde_json::to_string(&s).unwrap();
            assert_eq!(json, format!("\"{}\"", s.name()));
        }
        assert_eq!(Scenario::from_name("parachute"), None);
        let nominal = crate::deck::example::manual_single_stage();
        let mut d = nominal.clone();
        Scenario::Nominal.apply(&mut d);
        assert_eq!(d, nominal);
        Scenario::DrogueFails.apply(&mut d);
        assert_eq!(d.chutes.drogue.cd, 0.0);
        assert_eq!(d.chutes.main, nominal.chutes.main);
        assert_eq!(d.phases, nominal.phases);
        let mut b = nominal.clone();
        Scenario::Ballistic.apply(&mut b);
        assert_eq!((b.chutes.drogue.cd, b.chutes.main.cd), (0.0, 0.0));
    }
}
