//! One segment of integration: a fixed step from the current time to an end or the first
//! stopping event. The loop reads: take a step, check the stops (`stop`), accept and record.

use super::error::RunError;
use super::events::StopReason;
use super::fast::first_kink;
use super::machine::{nominal, Memo, Sim, Triggers};
use super::model::{Config, Eval, State, H};
use super::step::{Segment, Step, CROSSING_TOLERANCE_S};
use super::stepper::find_crossing;
use crate::deck::PhaseKind;

impl<'m> Segment<'m> {
    /// The segment from the run's current time to `t_end` with step `dt`.
    pub(super) fn new(sim: &Sim<'m>, dt: f64, t_end: f64) -> Segment<'m> {
        let (model, cfg) = (sim.model, sim.cfg);
        Segment {
            model,
            cfg,
            t0: sim.t,
            dt,
            t_end,
            kinks: sim.mode.steps.is_some()
                && sim.timing.adapts_steps()
                && cfg.rail.is_none()
                && cfg.phase.kind() == PhaseKind::Coast,
            cutoff: sim.timing.lands_on_thrust_points()
                && cfg
                    .burn
                    .and_then(|b| model.motor(b))
                    .is_some_and(|m| m.exit_area_ft2() > 0.0),
            burn_end_s: cfg
                .burn
                .and_then(|b| Some(b.ignition_s + model.motor(b)?.burn_time_s())),
        }
    }
}

impl Sim<'_> {
    /// Integrate with step `dt` from the current time to `t_end` or the first stopping event.
    pub(super) fn fly_segment(
        &mut self,
        dt: f64,
        t_end: f64,
        triggers: &Triggers,
    ) -> Result<StopReason, RunError> {
        if t_end <= self.t {
            return Ok(StopReason::Time);
        }
        let seg = Segment::new(self, dt, t_end);
        let (t, y) = (self.t, self.y);
        let mut e0 = self.evaluate(&seg.cfg, t, &y);
        let mut n: u64 = 0;
        loop {
            // The evaluation at the step's end when the step made it (to look for a kink).
            let mut e1 = None;
            let s = self.step(&seg, n, &e0, &mut e1);
            self.check_bounds(&seg, &s)?;
            if let Some(reason) = self.stop_in_step(&seg, &s, triggers) {
                return Ok(reason);
            }
            let end = s.end;
            let next = self.accept(&seg, &s, e1)?;
            e0 = next;
            if let Some(end) = end {
                self.remember(seg.cfg, self.t, self.y, e0);
                return Ok(end);
            }
            n += 1;
        }
    }

    /// Step `n` of the segment from the current state, evaluated there as `e0`: RK4 to the
    /// next grid time (or the segment's end), split at the first kink on the fast coast path.
    #[inline]
    fn step<'e>(&mut self, seg: &Segment, n: u64, e0: &'e Eval, e1: &mut Option<Eval>) -> Step<'e> {
        // Time from an integer step count, never by repeated addition (model §2).
        let t = seg.t0 + n as f64 * seg.dt;
        let on_grid = seg.t0 + (n + 1) as f64 * seg.dt;
        let last = on_grid >= seg.t_end - 1e-9 * seg.dt;
        let t_next = if last {
            self.timing.segment_end(on_grid, seg.t_end)
        } else {
            on_grid
        };
        let y0 = self.y;
        // The three-dimensional model has the rotation in its equations (model §13).
        if !seg.model.is_space() {
            self.coriolis
                .sample(nominal(t, &y0, e0, seg.cfg.rail.is_some()));
        }
        let h = t_next - t;
        let mut s = Step {
            t,
            t_next,
            h,
            y0,
            e0,
            y1: seg.rk4(t, &y0, &e0.deriv, h),
            end: last.then_some(StopReason::Time),
        };
        if seg.kinks && s.is_finite() {
            split_at_kink(seg, &mut s, e1);
        }
        if seg.cutoff && s.is_finite() {
            split_at_cutoff(seg, &mut s, e1);
        }
        s
    }

    /// Move the run to the step's end and record it (a Solution row when the print interval
    /// says so, the maxima always); the evaluation there (`e1`, when the step made it) is
    /// returned for the next step.
    #[inline]
    fn accept(&mut self, seg: &Segment, s: &Step, e1: Option<Eval>) -> Result<Eval, RunError> {
        self.t = s.t_next;
        self.y = s.y1;
        let e1 = match e1 {
            Some(e) => e,
            None => seg.evaluate(s.t_next, &s.y1),
        };
        self.never_leaves_launcher(seg, s, &e1)?;
        self.rec.row_eval(&seg.cfg, s.t_next, &s.y1, &e1, false);
        Ok(e1)
    }

    /// The equations of motion at (t, y): the remembered evaluation when it was made there
    /// (evaluation is pure, so this is bit for bit), else a new one.
    pub(super) fn evaluate(&mut self, cfg: &Config, t: f64, y: &State) -> Eval {
        match self.memo.take() {
            Some(m) if m.cfg == *cfg && m.t == t && m.y == *y => m.e,
            _ => self.model.evaluate(cfg, t, y),
        }
    }

    /// Remember the evaluation at an accepted state for the next segment to start from.
    fn remember(&mut self, cfg: Config, t: f64, y: State, e: Eval) {
        self.memo = Some(Memo { cfg, t, y, e });
    }
}

/// End the step at the first kink of the right-hand side it crosses, if any; otherwise keep
/// the evaluation at its end (`e1`), made to look for one.
fn split_at_kink(seg: &Segment, s: &mut Step, e1: &mut Option<Eval>) {
    let e = seg.evaluate(s.t_next, &s.y1);
    match first_kink(seg.model, &seg.cfg, s.h, (&s.y0, s.e0), (&s.y1, &e)) {
        Some(theta) => {
            s.h *= theta;
            s.t_next = s.t + s.h;
            s.y1 = seg.rk4(s.t, &s.y0, &s.e0.deriv, s.h);
            s.end = Some(StopReason::Kink);
        }
        None => *e1 = Some(e),
    }
}

/// The shortest step the cut-off ends, s: a crossing closer than that to the step's start
/// leaves a negligible straddle, and a step of a few ulps of t would never move on.
const MIN_CUTOFF_STEP_S: f64 = 1e-9;

/// End the step where the thrust at altitude, T = Tvac − p·A_e, reaches zero inside it (or
/// rises from zero), if it does: there Cd switches between its power-on and power-off values
/// and the thrust has a kink, both of which cost RK4 its order if a step straddles them
/// (model §5, §6). The root is located in time and state together, since Tvac depends on t
/// and p on the altitude the step reaches; the step ends on the far side, thrust off (or on).
/// Otherwise keep the evaluation at the step's end (`e1`), made to look for the crossing.
fn split_at_cutoff(seg: &Segment, s: &mut Step, e1: &mut Option<Eval>) {
    let e = match e1.take() {
        Some(e) => e,
        None => seg.evaluate(s.t_next, &s.y1),
    };
    let on0 = s.e0.thrust_lbf > 0.0;
    if on0 != (e.thrust_lbf > 0.0) {
        let sign = if on0 { -1.0 } else { 1.0 };
        let g = |tau: f64| {
            let h = if tau == s.h {
                s.y1[H]
            } else {
                s.at(seg, tau)[H]
            };
            let margin = seg.model.thrust_margin_lbf(&seg.cfg, s.t + tau, h);
            sign * margin.unwrap_or(0.0)
        };
        let (g0, g1) = (g(0.0), g(s.h));
        if g0 < 0.0 && g1 >= 0.0 {
            let tau = find_crossing(g, g0, s.h, g1, CROSSING_TOLERANCE_S);
            if tau >= MIN_CUTOFF_STEP_S && tau < s.h {
                s.h = tau;
                s.t_next = s.t + tau;
                s.y1 = s.at(seg, tau);
                s.end = Some(StopReason::Kink);
                return;
            }
        }
    }
    *e1 = Some(e);
}
