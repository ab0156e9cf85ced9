//! The dispersion fast path: the same engine, events and physics as `run`, minus what a Monte
//! Carlo impact study does not need and paid for at every step —
//!
//! * no Solution rows (events, apogee, impact and the maxima are still recorded);
//! * no warnings: the before- and after-flight checks and the cached-cell comparison only
//!   word what a report shows (the study reports the nominal deck's once);
//! * the troposphere's power law from a table (within 1e-12 relative, `physics::power_table`);
//! * under a parachute, steps sized by the dynamics instead of SKYAERO's fixed chute and
//!   general steps (4,300 of the manual flight's 4,900 steps are its descent): each step keeps
//!   h·λ ≤ `stiffness` (1 while a chute inflates, 2 once all are open) where λ = 2D/(m·V) is
//!   the drag's velocity relaxation rate, keeps the chute area's change within
//!   `inflation_change` of full while it inflates, and stays between the phase's own step and
//!   `max_s`;
//! * coasting, 0.2 s steps instead of the 0.05 s general step (about half of the manual
//!   flight's remaining steps), each ending on the first kink of the right-hand side it would
//!   cross ([`first_kink`]): a drag-table Mach number, an atmosphere corner, a wind-profile
//!   altitude. Without that, 0.1 s steps straddling the kinks moved the apogee by up to 6e-7
//!   relative and 0.2 s steps by 3e-6; with it the 0.2 s steps agree with 0.05 s ones to 5e-8,
//!   more closely than `run`'s own 0.05 s steps, which straddle the kinks, agree with either.
//!
//! Launcher and powered flight are flown exactly as `run` flies them, steps landing on the
//! thrust table's points and on the back-pressure cut-off, where the thrust at altitude falls
//! to zero and Cd jumps from power-on to power-off (`segment`).
//!
//! The apogee moves by up to 2e-7 relative, the impact by a few hundredths of a foot (tested on
//! every sample, windy and VBA-compatible variants, and perturbed runs of the manual rocket,
//! against `run`: 1e-6 relative on apogee, 1 ft on impact). It is `Fidelity::Fast` of
//! `Prepared::fly`; `run` itself never takes this path.

use super::model::{Config, Eval, Model, State, H, VZ};

/// How the engine flies: everything (`run`) or the fast path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FlyMode {
    /// Record Solution rows.
    pub record_rows: bool,
    /// Under a chute and coasting, step by the dynamics.
    pub steps: Option<FastSteps>,
    /// Word the warnings: the prepared run's and the after-flight checks'.
    pub warnings: bool,
}

/// `run`'s mode.
pub(crate) const FULL: FlyMode = FlyMode {
    record_rows: true,
    steps: None,
    warnings: true,
};

/// Step control under a parachute (fast path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FastSteps {
    /// Largest h·λ, λ = 2D/(m·V), while a chute inflates (RK4 is stable to 2.78 and accurate
    /// to ~1 % of a decaying transient per step at 1): λ grows with the canopy within a segment.
    pub stiffness: f64,
    /// Largest h·λ once every chute is 99 % open: λ then changes by well under 1 % per segment
    /// (only with the density the canopy descends through), and RK4 still damps a transient
    /// threefold per step at 2 while the slow descent it follows is smooth.
    pub stiffness_open: f64,
    /// Largest change of the chute's open fraction per step.
    pub inflation_change: f64,
    /// Largest step under a chute, s.
    pub max_s: f64,
    /// Steps flown before the step is sized again.
    pub steps_per_segment: f64,
    /// The step of coasting flight, s (never finer than the phase's own step). Each step that
    /// crosses a kink of the right-hand side ends at the kink (see [`first_kink`]).
    pub coast_s: f64,
}

impl FastSteps {
    /// The fast path's settings.
    pub const DISPERSION: FastSteps = FastSteps {
        stiffness: 1.0,
        stiffness_open: 2.0,
        inflation_change: 0.05,
        max_s: 2.0,
        steps_per_segment: 16.0,
        coast_s: COAST_S,
    };

    /// The step and the end of the next segment at (t, y) in a chute phase whose own step is
    /// `phase_step_s` (never stepped finer) and which ends at `end`.
    pub(super) fn segment(
        &self,
        model: &Model,
        cfg: &Config,
        t: f64,
        y: &State,
        phase_step_s: f64,
        end: f64,
    ) -> (f64, f64) {
        let e = model.evaluate(cfg, t, y);
        let lambda = if e.velocity_fps > 1e-9 {
            2.0 * e.drag_lbf / (e.mass_slug * e.velocity_fps)
        } else {
            0.0
        };
        let mut h = self.max_s;
        let tau = cfg.inflation_time_constant_s;
        let mut open = true;
        for c in cfg.chutes.iter().flatten() {
            // d(open fraction)/dt = exp(−s/τ)/τ.
            let s = (t - c.deployed_s).max(0.0);
            if tau > 0.0 {
                h = h.min(self.inflation_change * tau * (s / tau).exp());
                open &= s >= OPEN_TIME_CONSTANTS * tau;
            }
        }
        if lambda > 0.0 {
            let stiffness = if open {
                self.stiffness_open
            } else {
                self.stiffness
            };
            h = h.min(stiffness / lambda);
        }
        let h = h.max(phase_step_s);
        (h, (t + self.steps_per_segment * h).min(end))
    }
}

/// The fast path's mode.
pub(crate) const FAST: FlyMode = FlyMode {
    record_rows: false,
    steps: Some(FastSteps::DISPERSION),
    warnings: false,
};

/// Time constants after deployment when a canopy is 99 % open (1 − e^−4.61 = 0.99).
const OPEN_TIME_CONSTANTS: f64 = 4.61;

/// The fast path's coast step, s.
const COAST_S: f64 = 0.2;

/// The shortest step a kink ends, s: a split shorter than that leaves a negligible straddle,
/// and a step of a few ulps of t would never move on.
const MIN_KINK_STEP_S: f64 = 1e-6;

/// Steps that cross a kink this close to either end (as a fraction of the step) are kept: a
/// kink at θ·h from an end costs RK4 about θ times the error of one mid-step (a margin of 2 %
/// still moved the apogee by 4e-7 relative at 0.2 s steps).
const KINK_MARGIN: f64 = 1e-6;

/// Where in a free-flight step of `h` s from (y0, e0) to (y1, e1) the first kink of the
/// right-hand side lies, as a fraction θ of the step, if one lies inside (`KINK_MARGIN`,
/// 1 − `KINK_MARGIN`) and at least `MIN_KINK_STEP_S` from the start. The kinks are the drag
/// table's Mach numbers (Cd is linear between them, model §6), the atmosphere's corners (where
/// the lapse rate changes, model §4), the wind profile's altitudes (model §9) and, under a
/// wind, the apogee, where the finite-inertia factor of the ascending leg stops applying
/// (model §8) and the simulated wind jumps; θ is interpolated linearly between the step's ends.
/// RK4 loses its order across a kink (the error of a step that straddles one grows as h², not
/// h⁵), so the fast path's long coast steps end there and the next step starts on it.
pub(super) fn first_kink(
    model: &Model,
    cfg: &Config,
    h: f64,
    (y0, e0): (&State, &Eval),
    (y1, e1): (&State, &Eval),
) -> Option<f64> {
    let windy = e0.wind_physical_fps != 0.0 || e1.wind_physical_fps != 0.0;
    let ground = model.ground_altitude_ft;
    let wind_node = || {
        let nodes = model.wind.altitude_nodes_agl_ft();
        crossing(nodes, y0[H] - ground, y1[H] - ground)
    };
    let apogee = || (y0[VZ] > 0.0 && y1[VZ] <= 0.0).then(|| y0[VZ] / (y0[VZ] - y1[VZ]));
    [
        crossing(model.drags[cfg.stage_index].mach_nodes(), e0.mach, e1.mach),
        crossing(model.atmosphere.corner_altitudes_ft(), y0[H], y1[H]),
        windy.then(wind_node).flatten(),
        windy.then(apogee).flatten(),
    ]
    .into_iter()
    .flatten()
    .min_by(f64::total_cmp)
    .filter(|&th| th > KINK_MARGIN && th < 1.0 - KINK_MARGIN && th * h >= MIN_KINK_STEP_S)
}

/// The fraction of the way from `a` to `b` at which the first node of the sorted `nodes`
/// strictly between them lies.
fn crossing(nodes: &[f64], a: f64, b: f64) -> Option<f64> {
    let node = if b > a {
        let i = nodes.partition_point(|&v| v <= a);
        nodes.get(i).copied().filter(|&x| x < b)?
    } else if b < a {
        let i = nodes.partition_point(|&v| v < a);
        i.checked_sub(1).map(|i| nodes[i]).filter(|&x| x > b)?
    } else {
        return None;
    };
    Some((node - a) / (b - a))
}

#[cfg(test)]
mod tests {
    use super::crossing;

    #[test]
    fn the_first_node_crossed_is_found_either_way() {
        let nodes = [0.0, 0.5, 0.9, 1.2];
        // Up from 0.4 to 1.0 crosses 0.5 first, a sixth of the way.
        assert_eq!(crossing(&nodes, 0.4, 1.0), Some((0.5 - 0.4) / 0.6));
        // Down from 1.0 to 0.4 crosses 0.9 first.
        assert_eq!(crossing(&nodes, 1.0, 0.4), Some((0.9 - 1.0) / -0.6));
        // Starting on a node is not crossing it; ending on one is not either (the next step
        // starts there).
        assert_eq!(crossing(&nodes, 0.5, 0.8), None);
        assert_eq!(crossing(&nodes, 0.8, 0.5), None);
        assert_eq!(crossing(&nodes, 0.6, 0.6), None);
        // Outside the table, and an empty table.
        assert_eq!(crossing(&nodes, 1.3, 2.0), None);
        assert_eq!(crossing(&[], 0.0, 1.0), None);
    }
}
