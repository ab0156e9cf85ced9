//! The two models side by side (model §13): the same deck flown by SKYAERO's planar method
//! (one wind component per run, superposed, Coriolis as a perturbation) and by the
//! three-dimensional point mass, and how far apart their impact points are.

use super::error::RunError;
use super::prepare::Prepared;
use super::run::{Fidelity, ModelComparison, Run};
use crate::deck::FlightModel;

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
