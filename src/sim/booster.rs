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
        let deck = booster_deck(parent, sep).ok_or_else(|| {
            RunError::no_impact(
                parent.options.max_time_s,
                sep.state[0],
                parent.initial.impact_altitude_ft,
            )
            .locate(self.prepared().provenance())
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::gravity::Gravity;
    use crate::sim::Fidelity;

    /// The two-stage dart with a drag-free booster: after separation only gravity acts on it.
    fn drag_free_booster() -> Deck {
        let mut d = crate::deck::example::two_stage_dart();
        for p in &mut d.stages[0].drag {
            p.cd_power_on = 0.0;
            p.cp_base = 0.0;
        }
        d
    }

    #[test]
    fn a_drag_free_booster_flies_the_vacuum_ballistic_path() {
        let deck = drag_free_booster();
        let run = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
        let sep = run.primary().separations[0];
        assert_eq!(sep.stage, 1);
        // The booster burned out before separating: it drops its structure alone.
        assert!((sep.weight_lb - 30.0).abs() < 1e-9, "{}", sep.weight_lb);
        let boosters = run.boosters().unwrap();
        assert_eq!(boosters.len(), 1);
        let b = boosters[0];
        let [h, vz, x, vx, ..] = sep.state;
        let flight_s =
            b.impact.predicted_time_s - b.impact.coriolis_applied.time_change_s - sep.time_s;
        // Horizontally nothing acts: x = x_sep + Vx·t.
        let downrange = b.impact.before_coriolis.downrange_ft;
        let want = x - deck.initial.range_ft + vx * flight_s;
        assert!((downrange - want).abs() < 0.01, "{downrange} vs {want}");
        // Vertically the inverse-square law conserves ½V² − μ/r (model §3).
        let g = Gravity::new(deck.site.latitude_deg);
        let (g0, r) = (g.sea_level_fps2, g.earth_radius_ft);
        let h1 = deck.initial.impact_altitude_ft;
        let v2 = vx * vx + vz * vz + 2.0 * g0 * r * r * (1.0 / (r + h1) - 1.0 / (r + h));
        assert!(
            (b.impact_speed_fps - v2.sqrt()).abs() < 1e-3,
            "{} vs {}",
            b.impact_speed_fps,
            v2.sqrt()
        );
        // And the time of flight is the constant-gravity formula's to the change in g over
        // the fall (2h/R, a few parts in a thousand).
        let gs = g0 * (r / (r + h)).powi(2);
        let t_flat = (vz + (vz * vz + 2.0 * gs * (h - h1)).sqrt()) / gs;
        assert!(
            (flight_s / t_flat - 1.0).abs() < 3e-3,
            "{flight_s} vs {t_flat}"
        );
        // No drag and no wind: the booster's own apogee is the vacuum one.
        let apogee = h + vz * vz / (2.0 * gs);
        assert!(
            (b.apogee_ft - apogee).abs() / apogee < 1e-3,
            "{} vs {apogee}",
            b.apogee_ft
        );
    }

    #[test]
    fn flying_the_boosters_leaves_the_main_flight_as_it_was() {
        let deck = crate::deck::example::two_stage_dart();
        let run = deck.prepare().unwrap().fly(Fidelity::Full).unwrap();
        let before = run.primary().clone();
        let b = run.boosters().unwrap();
        assert_eq!(run.primary(), &before);
        // The booster, heavier per area than nothing, lands short of the dart but downrange.
        assert!(b[0].impact.point.downrange_ft > 0.0);
        assert!(b[0].impact.point.downrange_ft < run.impact().point.downrange_ft);
        // A single stage drops nothing.
        let single = crate::deck::example::manual_single_stage()
            .prepare()
            .unwrap()
            .fly(Fidelity::Fast)
            .unwrap();
        assert!(single.boosters().unwrap().is_empty());
    }

    #[test]
    fn each_wind_run_flies_its_own_booster() {
        let mut deck = crate::deck::example::two_stage_dart();
        deck.wind = crate::deck::example::manual_with_wind().wind;
        deck.wind.component = WindComponent::Both;
        let run = deck.prepare().unwrap().fly(Fidelity::Fast).unwrap();
        let b = run.boosters().unwrap()[0];
        // A cross wind carries the booster off the plane the way it carries the dart.
        let (bc, dc) = (
            b.impact.point.crossrange_ft,
            run.impact().point.crossrange_ft,
        );
        assert!(bc.abs() > 1.0 && bc.signum() == dc.signum(), "{bc} vs {dc}");
    }
}
