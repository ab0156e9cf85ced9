//! What else lands: every stage dropped in flight flown to the ground as its own body (model
//! §5, §6, §9, §10). The body is a derived deck — the dropped weight as the structure of a
//! single stage with no motor, the stage's own reference area and drag table (power-off, since
//! nothing burns), one coasting phase to impact — flown by the same engine from the separation
//! state (position, velocity, TALO and the Coriolis perturbation carried so far), in each wind
//! run of the parent's selector from that run's own separation, and combined as the parent's
//! runs are. The parent's deck keeps its launcher, site, wind, steps and options, so the wind
//! factor, the atmosphere and the on-line Coriolis correction apply as in the main flight.

use super::error::RunError;
use super::flight::{Flight, Separation};
use super::prepare::Prepared;
use super::run::{combine, GroundPoint, ImpactPoint, Run};
use crate::deck::{Deck, PhaseSetting, Stage, WindComponent, PHASE_COUNT};
use serde::Serialize;

/// The impact of a dropped stage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct BoosterImpact {
    /// The stage dropped, 1-based.
    pub stage: u8,
    /// Separation TALO, s.
    pub separation_time_s: f64,
    /// The body's weight, lb.
    pub weight_lb: f64,
    /// Its highest point after separation, ft MSL (NaN when it only falls).
    pub apogee_ft: f64,
    /// Its speed at impact (the downrange run's), ft/s.
    pub impact_speed_fps: f64,
    /// The impact point, Coriolis applied, as the main flight's.
    pub impact: ImpactPoint,
}

impl BoosterImpact {
    /// The impact point with Coriolis applied.
    pub fn point(&self) -> GroundPoint {
        self.impact.point
    }
}

/// The deck of the body stage `sep.stage` of `parent` drops: the parent's site, launcher, wind,
/// steps and options, one stage of the dropped weight with the stage's reference area, nozzle
/// exit area and drag table and no motor, and only phase 1 (a coasting flight that lasts until
/// impact) enabled; chutes stay on the parent.
pub fn booster_deck(parent: &Deck, sep: &Separation) -> Option<Deck> {
    let stage = parent.stage(usize::from(sep.stage))?;
    let mut deck = parent.clone();
    deck.title = format!("{} (stage {} booster)", parent.title, sep.stage);
    deck.stages = vec![Stage {
        propellant_weight_lb: 0.0,
        structure_weight_lb: sep.weight_lb,
        payload_weight_lb: 0.0,
        motor_name: String::new(),
        thrust_is_vacuum: stage.thrust_is_vacuum,
        nozzle_exit_area_ft2: stage.nozzle_exit_area_ft2,
        thrust: Vec::new(),
        drag: stage.drag.clone(),
        reference_area_ft2: stage.reference_area_ft2,
    }];
    deck.phases = (0..PHASE_COUNT)
        .map(|i| PhaseSetting {
            enabled: i == 0,
            duration_s: if i == 0 { 1.0 } else { 0.0 },
        })
        .collect();
    Some(deck)
}

/// The wind component each of a run's flights flew: primary, cross, reference.
fn components(mode: WindComponent) -> [WindComponent; 3] {
    match mode {
        WindComponent::None => [WindComponent::None; 3],
        WindComponent::InPlane | WindComponent::Both => [
            WindComponent::InPlane,
            WindComponent::CrossPlane,
            WindComponent::None,
        ],
        WindComponent::CrossPlane => [
            WindComponent::CrossPlane,
            WindComponent::CrossPlane,
            WindComponent::None,
        ],
    }
}

impl Run {
    /// Every stage this run dropped, flown to the ground as its own body (see the module
    /// comment), in separation order. Flown on demand, with the run's fidelity.
    pub fn boosters(&self) -> Result<Vec<BoosterImpact>, RunError> {
        self.primary()
            .separations
            .iter()
            .map(|sep| self.booster(sep))
            .collect()
    }

    fn booster(&self, sep: &Separation) -> Result<BoosterImpact, RunError> {
        let parent = self.deck();
        let deck = booster_deck(parent, sep).ok_or(RunError::NoImpact {
            max_time_s: parent.options.max_time_s,
            altitude_ft: sep.state[0],
            impact_altitude_ft: parent.initial.impact_altitude_ft,
        })?;
        let prepared = Prepared::new(deck)?;
        let fidelity = self.fidelity();
        let [c_primary, c_cross, c_reference] = components(parent.wind.component);
        let leg = |flight: &Flight, c: WindComponent| -> Result<Flight, RunError> {
            // The same stage's separation in this wind run (its own state and time).
            let start = flight
                .separations
                .iter()
                .find(|s| s.stage == sep.stage)
                .unwrap_or(sep);
            prepared.fly_component_from(c, fidelity, Some(start))
        };
        let primary = leg(self.primary(), c_primary)?;
        let cross = self.cross().map(|f| leg(f, c_cross)).transpose()?;
        let reference = self.reference().map(|f| leg(f, c_reference)).transpose()?;
        let impact = combine(
            prepared.deck(),
            &primary,
            cross.as_ref(),
            reference.as_ref(),
        );
        Ok(BoosterImpact {
            stage: sep.stage,
            separation_time_s: sep.time_s,
            weight_lb: sep.weight_lb,
            apogee_ft: primary.apogee.altitude_ft,
            impact_speed_fps: primary.impact.velocity_fps,
            impact,
        })
    }
}
