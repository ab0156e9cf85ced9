//! The two models side by side (model §13): the same deck flown by SKYAERO's planar method
//! (one wind component per run, superposed, Coriolis as a perturbation) and by the
//! three-dimensional point mass, and how far apart their impact points are.

use super::error::RunError;
use super::prepare::Prepared;
use super::run::{Fidelity, GroundPoint, Run};
use crate::deck::FlightModel;
use serde::Serialize;

/// The planar and the three-dimensional impact points of one deck, and their difference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ModelComparison {
    /// The planar method's predicted impact point (superposed wind runs, Coriolis applied).
    pub planar: GroundPoint,
    /// Its impact TALO, s.
    pub planar_time_s: f64,
    /// Its apogee, ft MSL.
    pub planar_apogee_ft: f64,
    /// The three-dimensional flight's impact point.
    pub three_d: GroundPoint,
    /// Its impact TALO, s.
    pub three_d_time_s: f64,
    /// Its apogee, ft MSL.
    pub three_d_apogee_ft: f64,
    /// 3-D less planar, along the azimuth, ft.
    pub downrange_difference_ft: f64,
    /// 3-D less planar, across the plane, ft.
    pub crossrange_difference_ft: f64,
    /// Horizontal distance between the two impact points, ft.
    pub difference_ft: f64,
    /// That distance as a share of the planar impact point's distance from the launcher.
    pub share_of_range: f64,
}

impl ModelComparison {
    /// Compare a planar run with a three-dimensional run of the same deck.
    pub fn of(planar: &Run, three_d: &Run) -> ModelComparison {
        let (p, s) = (planar.impact(), three_d.impact());
        let dd = s.point.downrange_ft - p.point.downrange_ft;
        let dc = s.point.crossrange_ft - p.point.crossrange_ft;
        let difference_ft = dd.hypot(dc);
        let range = p.point.downrange_ft.hypot(p.point.crossrange_ft);
        ModelComparison {
            planar: p.point,
            planar_time_s: p.predicted_time_s,
            planar_apogee_ft: planar.apogee().altitude_ft,
            three_d: s.point,
            three_d_time_s: s.predicted_time_s,
            three_d_apogee_ft: three_d.apogee().altitude_ft,
            downrange_difference_ft: dd,
            crossrange_difference_ft: dc,
            difference_ft,
            share_of_range: if range > 0.0 {
                difference_ft / range
            } else {
                f64::NAN
            },
        }
    }
}

impl Prepared {
    /// This deck flown with `model`: the same prepared run when the deck names it, else a
    /// variant that differs only in its equations of motion.
    pub fn fly_model(&self, model: FlightModel, fidelity: Fidelity) -> Result<Run, RunError> {
        if self.deck().options.model == model {
            return self.fly(fidelity);
        }
        self.for_model(model).fly(fidelity)
    }

    /// Fly the deck both ways (model §13): the planar run, which carries the comparison with
    /// the three-dimensional flight of the same deck (`Run::model_comparison`, written by the
    /// summary and the output workbook).
    pub fn fly_both_models(&self, fidelity: Fidelity) -> Result<(Run, Run), RunError> {
        let mut planar = self.fly_model(FlightModel::Planar, fidelity)?;
        let three_d = self.fly_model(FlightModel::ThreeD, fidelity)?;
        planar.set_model_comparison(ModelComparison::of(&planar, &three_d));
        Ok((planar, three_d))
    }
}
