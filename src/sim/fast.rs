//! The dispersion fast path: the same engine, events and physics as `run`, minus what a Monte
//! Carlo impact study does not need and paid for at every step —
//!
//! * no Solution rows (events, apogee, impact and the maxima are still recorded);
//! * no warnings: the before- and after-flight checks and the cached-cell comparison only
//!   word what a report shows (the study reports the nominal deck's once);
//! * the troposphere's power law from a table (within 1e-12 relative, `physics::power_table`);
//! * under a parachute, steps sized by the dynamics instead of SKYAERO's fixed chute and
//!   general steps (4,300 of the manual flight's 4,900 steps are its descent): each step keeps
//!   h·λ ≤ `stiffness` where λ = 2D/(m·V) is the drag's velocity relaxation rate, keeps the
//!   chute area's change within `inflation_change` of full while it inflates, and stays between
//!   the phase's own step and `max_s`. Powered, launcher and coasting flight are flown exactly
//!   as `run` flies them: larger coast steps (0.1 s) moved the apogee by up to 6e-7 relative
//!   across the Mach table's kinks, too close to the bound.
//!
//! The apogee moves by 1e-10 relative (6e-8 when the drogue opens before apogee), the impact
//! by a few hundredths of a foot (tested on every sample, windy and VBA-compatible variants
//! against `run`: 1e-6 relative on apogee, 1 ft on impact). `run` itself never takes this path.

use super::engine::RunError;
use super::flight::Flight;
use super::model::{Config, Model, State};
use super::prepare::Prepared;
use super::wind_runs::{fly_winds_with, WindFlights};
use crate::deck::Deck;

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
pub struct FastSteps {
    /// Largest h·λ, λ = 2D/(m·V) (RK4 is stable to 2.78 and accurate to ~1 % of a decaying
    /// transient per step at 1).
    pub stiffness: f64,
    /// Largest change of the chute's open fraction per step.
    pub inflation_change: f64,
    /// Largest step under a chute, s.
    pub max_s: f64,
    /// Steps flown before the step is sized again.
    pub steps_per_segment: f64,
}

impl FastSteps {
    /// The fast path's settings.
    pub const DISPERSION: FastSteps = FastSteps {
        stiffness: 1.0,
        inflation_change: 0.05,
        max_s: 2.0,
        steps_per_segment: 16.0,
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
        if lambda > 0.0 {
            h = h.min(self.stiffness / lambda);
        }
        let tau = cfg.inflation_time_constant_s;
        for c in cfg.chutes.iter().flatten() {
            // d(open fraction)/dt = exp(−s/τ)/τ.
            let s = (t - c.deployed_s).max(0.0);
            if tau > 0.0 {
                h = h.min(self.inflation_change * tau * (s / tau).exp());
            }
        }
        let h = h.max(phase_step_s);
        (h, (t + self.steps_per_segment * h).min(end))
    }
}

/// The fast path's mode.
const FAST: FlyMode = FlyMode {
    record_rows: false,
    steps: Some(FastSteps::DISPERSION),
    warnings: false,
};

impl Prepared {
    /// Fly for apogee and impact only, fast (see the module documentation): a `Flight` with
    /// no Solution rows and no warnings whose apogee and impact agree with
    /// [`Prepared::fly`]'s to 1e-6 relative and 1 ft.
    pub fn fly_fast(&self) -> Result<Flight, RunError> {
        let mut model = self.model().clone();
        model.atmosphere.tabulate_troposphere();
        self.fly_in(&model, &FAST)
    }

    /// [`Prepared::fly_fast`] of a run flown once: its own model takes the table, uncloned.
    fn fly_fast_once(mut self) -> Result<Flight, RunError> {
        self.model_mut().atmosphere.tabulate_troposphere();
        self.fly_in(self.model(), &FAST)
    }
}

/// [`super::wind_runs::fly_winds`] on the fast path: the runs the deck's wind selector asks for,
/// each flown by [`Prepared::fly_fast`], combined exactly as `fly_winds` combines them. Each
/// run is within the fast path's bounds of `run`'s (tested: the combined impact within 1 ft).
pub fn fly_winds_fast(deck: &Deck) -> Result<WindFlights, RunError> {
    fly_winds_with(deck, |d| Prepared::new(d)?.fly_fast_once())
}
