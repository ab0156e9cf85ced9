//! The uncertainty model of a dispersion study: which deck inputs vary, by how much (1 σ) and
//! with which distribution. Read from a `--uncertainties` TOML/JSON file or a `Dispersion` table
//! on the input sheet (see `sheet`), checked before any flight.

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
    /// The chute opens δ seconds later (its deployment time, or the end of the phase before it).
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
