//! One step's data: the segment being integrated (its model, configuration and step) and the
//! step taken across it, shared by the stepper (`segment`), the stop conditions (`stop`) and
//! the event timing (`timing`).

use super::events::StopReason;
use super::model::{Config, Eval, Model, State};
use super::stepper::{find_crossing, rk4_step_from};

/// How closely a crossing inside a step is located, s.
pub(super) const CROSSING_TOLERANCE_S: f64 = 1e-10;

/// What stays fixed over a segment: the configuration, the step and the end.
pub(super) struct Segment<'m> {
    pub model: &'m Model,
    pub cfg: Config,
    /// Start, s TALO.
    pub t0: f64,
    /// Step, s.
    pub dt: f64,
    /// End, s TALO.
    pub t_end: f64,
    /// End each step at the first kink of the right-hand side it crosses (`fast::first_kink`):
    /// the fast path's long coast steps.
    pub kinks: bool,
    /// End each step at the burning motor's back-pressure cut-off (T = Tvac − p·A_e reaching
    /// zero) when it crosses one: precise mode, a motor with a nozzle exit area.
    pub cutoff: bool,
    /// TALO of the burning motor's burnout, if one burns.
    pub burn_end_s: Option<f64>,
}

impl<'m> Segment<'m> {
    /// The equations of motion at (t, y) in this segment's configuration.
    #[inline]
    pub fn evaluate(&self, t: f64, y: &State) -> Eval {
        self.model.evaluate(&self.cfg, t, y)
    }

    /// One RK4 step of `h` from (t, y), whose derivative is `k1`.
    #[inline]
    pub fn rk4(&self, t: f64, y: &State, k1: &State, h: f64) -> State {
        rk4_step_from(&|t, y: &State| self.evaluate(t, y).deriv, t, y, k1, h)
    }
}

/// One step, as taken: from (t, y0) to (t_next, y1). It borrows the evaluation at its start
/// from the segment's loop, which keeps it in a local: an evaluation is 160 bytes, and copying
/// one into a struct at every step costs a measurable share of the hot loop.
pub(super) struct Step<'e> {
    pub t: f64,
    pub t_next: f64,
    pub h: f64,
    pub y0: State,
    /// The evaluation at (t, y0).
    pub e0: &'e Eval,
    pub y1: State,
    /// Set when this step ends the segment: at its end time, or at a kink.
    pub end: Option<StopReason>,
}

impl Step<'_> {
    /// The state τ (0 ≤ τ ≤ h) into the step, by an RK4 step of τ from its start: where a
    /// crossing is looked for and an event lands.
    #[inline]
    pub fn at(&self, seg: &Segment, tau: f64) -> State {
        seg.rk4(self.t, &self.y0, &self.e0.deriv, tau)
    }

    /// Whether the step's end state is finite.
    pub fn is_finite(&self) -> bool {
        self.y1.iter().all(|v| v.is_finite())
    }

    /// The root of `g` (negative at the step's start, ≥ 0 at its end) τ into the step.
    #[inline]
    pub fn locate(&self, seg: &Segment, g: impl Fn(&State) -> f64, g0: f64, g1: f64) -> f64 {
        let g_at = |tau: f64| g(&self.at(seg, tau));
        find_crossing(g_at, g0, self.h, g1, CROSSING_TOLERANCE_S)
    }
}
