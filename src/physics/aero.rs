//! Drag and parachutes (model §6): Cd vs Mach by linear interpolation clamped at the table ends,
//! the power-on/power-off bookkeeping of the nozzle exit-plane pressure, and chutes that inflate
//! exponentially with one time constant.

use super::table::{interpolate_indexed, SegmentIndex};
use crate::deck::Stage;

/// A stage's drag curves, prepared for the integration loop.
#[derive(Debug, Clone, PartialEq)]
pub struct DragModel {
    mach: Vec<f64>,
    mach_index: SegmentIndex,
    cd_power_on: Vec<f64>,
    cd_power_off: Vec<f64>,
    /// Reference area S_ref, ft².
    pub reference_area_ft2: f64,
}

/// Cd_off = Cd_on + Cp_base·A_e/S_ref (model §6): while coasting the base pressure integral is
/// booked as drag; while burning it is part of the thrust.
pub fn power_off_cd(cd_power_on: f64, cp_base: f64, exit_area_ft2: f64, sref_ft2: f64) -> f64 {
    cd_power_on + cp_base * exit_area_ft2 / sref_ft2
}

impl DragModel {
    /// The drag model of a stage.
    pub fn from_stage(stage: &Stage) -> DragModel {
        let mach: Vec<f64> = stage.drag.iter().map(|p| p.mach).collect();
        DragModel {
            mach_index: SegmentIndex::new(&mach),
            mach,
            cd_power_on: stage.drag.iter().map(|p| p.cd_power_on).collect(),
            cd_power_off: stage
                .drag
                .iter()
                .map(|p| {
                    power_off_cd(
                        p.cd_power_on,
                        p.cp_base,
                        stage.nozzle_exit_area_ft2,
                        stage.reference_area_ft2,
                    )
                })
                .collect(),
            reference_area_ft2: stage.reference_area_ft2,
        }
    }

    /// The Mach numbers of the drag table: where Cd(M) has its kinks.
    pub fn mach_nodes(&self) -> &[f64] {
        &self.mach
    }

    /// Body drag coefficient at a Mach number, power on (motor burning) or off.
    pub fn cd(&self, mach: f64, power_on: bool) -> f64 {
        let ys = if power_on {
            &self.cd_power_on
        } else {
            &self.cd_power_off
        };
        interpolate_indexed(&self.mach, ys, &self.mach_index, mach)
    }
}

/// Fraction of a chute's full area open `elapsed_s` after deployment:
/// 1 − exp(−elapsed/τ), zero before deployment (model §6).
pub fn inflation_fraction(elapsed_s: f64, time_constant_s: f64) -> f64 {
    let x = elapsed_s / time_constant_s;
    if elapsed_s <= 0.0 {
        0.0
    } else if x > FULLY_OPEN_TIME_CONSTANTS {
        // exp(−x) < 2⁻⁵⁴ here, so 1 − exp(−x) rounds to exactly 1: the same value without the
        // `exp` that every derivative evaluation of a long descent would pay.
        1.0
    } else {
        1.0 - (-x).exp()
    }
}

/// Time constants after which 1 − exp(−x) is 1 in double precision (exp(−38) ≈ 3.1e-17 < 2⁻⁵⁴).
const FULLY_OPEN_TIME_CONSTANTS: f64 = 38.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;
    use crate::deck::Chute;

    #[test]
    fn chute_area() {
        // ✔ model §6: 78.5398 ft² for D = 10 ft.
        let c = Chute {
            diameter_ft: 10.0,
            cd: 0.89,
            deploy_time_s: None,
        };
        assert_eq!((c.area_ft2() * 1e4).round() / 1e4, 78.5398);
    }

    #[test]
    fn power_off_adds_base_pressure_drag() {
        let deck = manual_single_stage();
        let s = &deck.stages[0];
        let d = DragModel::from_stage(s);
        let m = 0.5;
        let expected = d.cd(m, true) + 0.15 * s.nozzle_exit_area_ft2 / s.reference_area_ft2;
        assert!((d.cd(m, false) - expected).abs() < 1e-12);
        // Clamped at the ends.
        assert_eq!(d.cd(0.0, true), s.drag[0].cd_power_on);
        assert_eq!(d.cd(9.0, true), s.drag.last().unwrap().cd_power_on);
    }

    #[test]
    fn a_canopy_open_for_38_time_constants_is_exactly_full() {
        // The shortcut gives what the formula gives, bit for bit, either side of it.
        for tau in [0.1, 2.0, 7.3] {
            for k in 0..2000 {
                let x = 30.0 + k as f64 * 0.01;
                assert_eq!(
                    inflation_fraction(x * tau, tau).to_bits(),
                    (1.0 - (-(x * tau) / tau).exp()).to_bits(),
                    "{x} τ"
                );
            }
        }
    }

    #[test]
    fn inflation_is_exponential() {
        assert_eq!(inflation_fraction(-1.0, 2.0), 0.0);
        assert!((inflation_fraction(2.0, 2.0) - (1.0 - (-1.0f64).exp())).abs() < 1e-15);
        assert!(inflation_fraction(100.0, 2.0) > 0.999_999);
    }
}
