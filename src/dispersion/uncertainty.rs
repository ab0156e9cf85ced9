//! The uncertainty model of a dispersion study: which deck inputs vary, by how much (1 σ) and
//! with which distribution. Read from a `--uncertainties` TOML/JSON file or a `Dispersion` table
//! on the input sheet (see `sheet`), checked before any flight.

use crate::deck::{Deck, PhaseId, PhaseKind, Warning, WarningCode, WindComponent};
use serde::{Deserialize, Serialize};

/// A deck input a study varies. Scale parameters are fractions (σ = 0.02 is 2 %); the others
/// are in the deck's units (lb, deg, °F, s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// Every thrust table value × (1 + δ): total impulse changes with it.
    ThrustScale,
    /// Thrust table times × (1 + δ) and thrust ÷ (1 + δ), total impulse kept; the stage's
    /// powered-phase schedule stretches with it (burnout stays at the end of the table).
    BurnTimeScale,
    /// Propellant weight W_p + δ, lb.
    PropellantWeight,
    /// Structure weight W_s + δ, lb.
    StructureWeight,
    /// Power-on Cd and Cp_base of the stage's drag table × (1 + δ).
    CdScale,
    /// Launcher quadrant elevation QE + δ, deg.
    QuadrantElevation,
    /// Trajectory azimuth + δ, deg: rotates the impact about the launcher and changes the wind
    /// component flown.
    Azimuth,
    /// Launch site temperature + δ, °F.
    LaunchTemperature,
    /// Every wind profile speed × (1 + δ).
    WindSpeedScale,
    /// Every wind profile vector turned δ degrees clockwise (the direction it blows towards).
    WindDirection,
    /// The chute's Cd × (1 + δ) (`chute` = drogue, main or pre_ignition).
    ChuteCdScale,
    /// The chute opens δ seconds later: its deployment time, the end of the phase before it, or
    /// (a chute on a trigger) its delay after the trigger fires.
    DeploymentDelay,
    /// The stage separates δ seconds later (the coast phase after the stage's burn is longer).
    SeparationDelay,
}

impl Parameter {
    /// Every parameter, in declaration order (for messages).
    pub const ALL: [Parameter; 13] = [
        Parameter::ThrustScale,
        Parameter::BurnTimeScale,
        Parameter::PropellantWeight,
        Parameter::StructureWeight,
        Parameter::CdScale,
        Parameter::QuadrantElevation,
        Parameter::Azimuth,
        Parameter::LaunchTemperature,
        Parameter::WindSpeedScale,
        Parameter::WindDirection,
        Parameter::ChuteCdScale,
        Parameter::DeploymentDelay,
        Parameter::SeparationDelay,
    ];

    /// The snake-case name used in files, tables and column headers.
    pub fn name(self) -> &'static str {
        match self {
            Parameter::ThrustScale => "thrust_scale",
            Parameter::BurnTimeScale => "burn_time_scale",
            Parameter::PropellantWeight => "propellant_weight",
            Parameter::StructureWeight => "structure_weight",
            Parameter::CdScale => "cd_scale",
            Parameter::QuadrantElevation => "quadrant_elevation",
            Parameter::Azimuth => "azimuth",
            Parameter::LaunchTemperature => "launch_temperature",
            Parameter::WindSpeedScale => "wind_speed_scale",
            Parameter::WindDirection => "wind_direction",
            Parameter::ChuteCdScale => "chute_cd_scale",
            Parameter::DeploymentDelay => "deployment_delay",
            Parameter::SeparationDelay => "separation_delay",
        }
    }

    /// The unit of σ and of the drawn δ.
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::ThrustScale
            | Parameter::BurnTimeScale
            | Parameter::CdScale
            | Parameter::WindSpeedScale
            | Parameter::ChuteCdScale => "fraction",
            Parameter::PropellantWeight | Parameter::StructureWeight => "lb",
            Parameter::QuadrantElevation | Parameter::Azimuth | Parameter::WindDirection => "deg",
            Parameter::LaunchTemperature => "degF",
            Parameter::DeploymentDelay | Parameter::SeparationDelay => "s",
        }
    }

    /// True when the parameter belongs to a stage (`stage` may select one; default all).
    pub fn per_stage(self) -> bool {
        matches!(
            self,
            Parameter::ThrustScale
                | Parameter::BurnTimeScale
                | Parameter::PropellantWeight
                | Parameter::StructureWeight
                | Parameter::CdScale
                | Parameter::SeparationDelay
        )
    }

    /// True when the parameter belongs to a chute (`chute` is required).
    pub fn per_chute(self) -> bool {
        matches!(self, Parameter::ChuteCdScale | Parameter::DeploymentDelay)
    }
}

/// How δ is drawn for a given 1 σ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    /// δ = σ·z with z standard normal.
    #[default]
    Normal,
    /// δ uniform on [−√3 σ, √3 σ], the interval whose standard deviation is σ.
    Uniform,
}

/// Which parachute a chute parameter varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChuteId {
    /// The drogue (phase 12).
    Drogue,
    /// The main (phase 13).
    Main,
    /// The pre-ignition (stabilisation) chute (phase 2).
    PreIgnition,
}

impl ChuteId {
    /// The snake-case name.
    pub fn name(self) -> &'static str {
        match self {
            ChuteId::Drogue => "drogue",
            ChuteId::Main => "main",
            ChuteId::PreIgnition => "pre_ignition",
        }
    }
}

/// One varied input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uncertainty {
    /// What varies.
    pub parameter: Parameter,
    /// One standard deviation, in the parameter's unit.
    pub sigma: f64,
    /// Normal (default) or uniform.
    #[serde(default)]
    pub distribution: Distribution,
    /// For stage parameters: the stage 1..=3 (default: every stage, with one shared draw).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stage: Option<usize>,
    /// For chute parameters: which chute.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chute: Option<ChuteId>,
}

impl Uncertainty {
    /// The column name of this uncertainty's δ in the runs table, e.g. `cd_scale_stage1`,
    /// `deployment_delay_drogue_s`.
    pub fn column(&self) -> String {
        let mut name = self.parameter.name().to_string();
        if let Some(n) = self.stage {
            name.push_str(&format!("_stage{n}"));
        }
        if let Some(c) = self.chute {
            name.push('_');
            name.push_str(c.name());
        }
        match self.parameter.unit() {
            "fraction" => name,
            unit => format!("{name}_{unit}"),
        }
    }
}

/// The whole model: `[[uncertainty]]` entries in TOML, `{"uncertainty": [...]}` in JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Uncertainties {
    /// The varied inputs, drawn in this order for every run.
    #[serde(default)]
    pub uncertainty: Vec<Uncertainty>,
}

/// Why an uncertainty model cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UncertaintyError {
    /// A file that is not valid TOML/JSON for the model.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// What the parser said.
        message: String,
    },
    /// A model that varies nothing: every run would fly the nominal deck.
    #[error(
        "no uncertainty is given, so every run would fly the nominal deck and the ellipses \
         would be 0 × 0 ft: add [[uncertainty]] entries (parameter and sigma, as in \
         samples/manual-uncertainties.toml)"
    )]
    Empty,
    /// An entry that makes no sense for the deck.
    #[error("uncertainty {index} ({column}): {message}")]
    Entry {
        /// 1-based entry number.
        index: usize,
        /// Its column name.
        column: String,
        /// What is wrong.
        message: String,
    },
}

impl Uncertainties {
    /// Read TOML or JSON text (JSON when it starts with `{`).
    pub fn parse(text: &str, path: &str) -> Result<Uncertainties, UncertaintyError> {
        let parsed = if text.trim_start().starts_with('{') {
            serde_json::from_str(text).map_err(|e| e.to_string())
        } else {
            toml::from_str(text).map_err(|e| e.to_string())
        };
        parsed.map_err(|message| UncertaintyError::Parse {
            path: path.to_string(),
            message,
        })
    }

    /// Check every entry against the deck it will vary: σ finite and ≥ 0, a stage that exists,
    /// a chute named where one is needed and nowhere else, no entry given twice; and at least
    /// one entry.
    pub fn check(&self, stages: usize) -> Result<(), UncertaintyError> {
        if self.uncertainty.is_empty() {
            return Err(UncertaintyError::Empty);
        }
        for (i, u) in self.uncertainty.iter().enumerate() {
            let fail = |message: String| UncertaintyError::Entry {
                index: i + 1,
                column: u.column(),
                message,
            };
            if !(u.sigma.is_finite() && u.sigma >= 0.0) {
                return Err(fail(format!(
                    "sigma must be a finite number ≥ 0, got {}",
                    u.sigma
                )));
            }
            match (u.parameter.per_stage(), u.stage) {
                (false, Some(_)) => return Err(fail("this parameter takes no stage".into())),
                (true, Some(n)) if n == 0 || n > stages => {
                    return Err(fail(format!(
                        "stage {n} does not exist (the deck has {stages})"
                    )))
                }
                _ => {}
            }
            match (u.parameter.per_chute(), u.chute) {
                (true, None) => {
                    return Err(fail("name the chute: drogue, main or pre_ignition".into()))
                }
                (false, Some(_)) => return Err(fail("this parameter takes no chute".into())),
                _ => {}
            }
            if self.uncertainty[..i]
                .iter()
                .any(|o| o.column() == u.column())
            {
                return Err(fail("given twice".into()));
            }
        }
        Ok(())
    }

    /// The entries that change nothing in `deck`, each as a warning naming the entry and why:
    /// a σ of 0, a wind scale or direction on a deck that flies no wind, a chute's Cd or delay
    /// when that chute's phase is off, a burn or thrust scale on stages without a motor, a
    /// separation delay whose coast phase is off. Such a study is not wrong, but its ellipses
    /// do not show the spread the user meant to study.
    pub fn inert(&self, deck: &Deck) -> Vec<Warning> {
        let stages = |u: &Uncertainty| -> Vec<usize> {
            match u.stage {
                Some(n) => vec![n - 1],
                None => (0..deck.stages.len()).collect(),
            }
        };
        let enabled = |p: u8| deck.phase(PhaseId(p)).enabled;
        let no_wind = deck.wind.component == WindComponent::None
            || deck
                .wind
                .profile
                .iter()
                .all(|p| p.north_fps == 0.0 && p.east_fps == 0.0);
        let mut out = Vec::new();
        for (i, u) in self.uncertainty.iter().enumerate() {
            let why = match u.parameter {
                _ if u.sigma == 0.0 => Some("its sigma is 0".to_string()),
                Parameter::WindSpeedScale | Parameter::WindDirection if no_wind => Some(
                    "the deck flies no wind (the wind selector is none or every wind in its \
                     table is 0)"
                        .to_string(),
                ),
                Parameter::ChuteCdScale | Parameter::DeploymentDelay => {
                    let kind = match u.chute {
                        Some(ChuteId::Drogue) => PhaseKind::Drogue,
                        Some(ChuteId::Main) => PhaseKind::Main,
                        _ => PhaseKind::PreIgnitionChute,
                    };
                    let opens = PhaseId::all().any(|p| p.kind() == kind && deck.phase(p).enabled);
                    (!opens).then(|| {
                        format!(
                            "the deck has no {} chute (its phase is off)",
                            u.chute.map_or("", ChuteId::name)
                        )
                    })
                }
                Parameter::ThrustScale | Parameter::BurnTimeScale
                    if stages(u)
                        .iter()
                        .all(|&k| deck.stages.get(k).is_none_or(|s| !s.has_motor())) =>
                {
                    Some("no stage it varies has a motor".to_string())
                }
                Parameter::SeparationDelay
                    if stages(u)
                        .iter()
                        .all(|&k| [5u8, 8].get(k).is_none_or(|&p| !enabled(p))) =>
                {
                    Some("no coast phase after a stage it varies is on (phases 5 and 8)".into())
                }
                _ => None,
            };
            if let Some(why) = why {
                out.push(Warning::new(
                    WarningCode::UncertaintyChangesNothing,
                    format!(
                        "uncertainty {} ({}) changes nothing: {why}, so every run flies it at \
                         its nominal value; remove it or fix the deck",
                        i + 1,
                        u.column()
                    ),
                ));
            }
        }
        out
    }

    /// The model with every σ multiplied by `k` (0 gives the nominal deck every run).
    pub fn scaled(&self, k: f64) -> Uncertainties {
        Uncertainties {
            uncertainty: self
                .uncertainty
                .iter()
                .map(|u| Uncertainty {
                    sigma: u.sigma * k,
                    ..*u
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_and_json_read_the_same_model() {
        let toml = r#"
            [[uncertainty]]
            parameter = "thrust_scale"
            sigma = 0.02
            [[uncertainty]]
            parameter = "deployment_delay"
            chute = "drogue"
            sigma = 0.5
            distribution = "uniform"
        "#;
        let json = r#"{"uncertainty": [
            {"parameter": "thrust_scale", "sigma": 0.02},
            {"parameter": "deployment_delay", "chute": "drogue", "sigma": 0.5,
             "distribution": "uniform"}]}"#;
        let a = Uncertainties::parse(toml, "u.toml").unwrap();
        let b = Uncertainties::parse(json, "u.json").unwrap();
        assert_eq!(a, b);
        assert_eq!(a.uncertainty[1].column(), "deployment_delay_drogue_s");
        a.check(1).unwrap();
    }

    #[test]
    fn uncertainties_that_change_nothing_in_the_deck_are_warned_about_and_no_others() {
        use crate::deck::example::manual_single_stage;
        let deck = manual_single_stage();
        let model = Uncertainties::parse(
            r#"
            [[uncertainty]]
            parameter = "wind_speed_scale"
            sigma = 0.1
            [[uncertainty]]
            parameter = "wind_direction"
            sigma = 5
            [[uncertainty]]
            parameter = "deployment_delay"
            chute = "pre_ignition"
            sigma = 0.5
            [[uncertainty]]
            parameter = "chute_cd_scale"
            chute = "drogue"
            sigma = 0.1
            [[uncertainty]]
            parameter = "thrust_scale"
            sigma = 0
            [[uncertainty]]
            parameter = "quadrant_elevation"
            sigma = 0.5
            "#,
            "u.toml",
        )
        .unwrap();
        assert_eq!(deck.wind.component, WindComponent::None);
        assert!(!deck.phase(PhaseId(2)).enabled && deck.phase(PhaseId(12)).enabled);
        let w = model.inert(&deck);
        let named: Vec<&str> = w
            .iter()
            .map(|w| {
                assert_eq!(w.code, WarningCode::UncertaintyChangesNothing);
                w.message.split(')').next().unwrap()
            })
            .collect();
        assert_eq!(
            named,
            [
                "uncertainty 1 (wind_speed_scale",
                "uncertainty 2 (wind_direction_deg",
                "uncertainty 3 (deployment_delay_pre_ignition_s",
                "uncertainty 5 (thrust_scale",
            ]
        );
        assert!(w[0].message.contains("no wind"), "{}", w[0].message);
        assert!(w[3].message.contains("sigma is 0"), "{}", w[3].message);
    }

    #[test]
    fn bad_entries_are_named() {
        let bad = |text: &str| {
            Uncertainties::parse(text, "u.toml")
                .and_then(|u| u.check(1).map(|()| u))
                .unwrap_err()
                .to_string()
        };
        assert!(
            bad("[[uncertainty]]\nparameter = \"cd_scale\"\nstage = 2\nsigma = 0.1")
                .contains("stage 2 does not exist")
        );
        assert!(
            bad("[[uncertainty]]\nparameter = \"chute_cd_scale\"\nsigma = 0.1")
                .contains("name the chute")
        );
        assert!(bad("[[uncertainty]]\nparameter = \"azimuth\"\nsigma = -1").contains("sigma"));
        assert!(bad("[[uncertainty]]\nparameter = \"colour\"\nsigma = 1").contains("u.toml"));
        assert!(bad("[[uncertainty]]\nparameter = \"azimuth\"\nsigma = 1\n\
             [[uncertainty]]\nparameter = \"azimuth\"\nsigma = 2")
        .contains("given twice"));
        assert!(bad("").contains("no uncertainty is given"));
        assert!(bad("{}").contains("no uncertainty is given"));
    }
}
