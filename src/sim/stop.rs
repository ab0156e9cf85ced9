//! What stops a segment of integration, checked after each step in this order: the bounds
//! (divergence, the simulated-time bound), then the adaptive events inside the step (lift-off,
//! launcher exit, impact, the chute triggers; the earliest wins, the first listed on a tie),
//! then, once the step is accepted, a rocket that will never leave the launcher. The segment's
//! end time and the fast path's kinks end the step itself (`segment`).

use super::error::RunError;
use super::event::Event;
use super::events::StopReason;
use super::machine::{nominal, Sim, Triggers};
use super::model::{Eval, State, H, VX, VZ};
use super::step::{Segment, Step, CROSSING_TOLERANCE_S};
use super::stepper::find_crossing;
use crate::deck::DeployTrigger;

/// A stopping event inside a step: τ s from its start, and why.
#[derive(Debug, Clone, Copy)]
pub(super) struct Stop {
    tau: f64,
    reason: StopReason,
}

/// Keep the earlier of `first` and an event at τ (the one already kept on a tie).
#[inline]
fn earliest(first: &mut Option<Stop>, tau: Option<f64>, reason: StopReason) {
    if let Some(tau) = tau {
        if first.as_ref().is_none_or(|s| tau < s.tau) {
            *first = Some(Stop { tau, reason });
        }
    }
}

impl Sim<'_> {
    /// The step's end state is finite and within the simulated-time bound.
    #[inline]
    pub(super) fn check_bounds(&self, seg: &Segment, s: &Step) -> Result<(), RunError> {
        let past_bound = s.t_next > self.deck.options.max_time_s;
        if s.is_finite() && !past_bound {
            Ok(())
        } else {
            Err(self.out_of_bounds(seg, s))
        }
    }

    /// Why step `s` is out of bounds: divergence first, then the time bound.
    #[cold]
    fn out_of_bounds(&self, seg: &Segment, s: &Step) -> RunError {
        if !s.is_finite() {
            return RunError::Diverged {
                time_s: s.t_next,
                phase: seg.cfg.phase.0,
                state: s.y1,
            };
        }
        RunError::no_impact(
            self.deck.options.max_time_s,
            s.y1[H],
            self.deck.initial.impact_altitude_ft,
        )
    }

    /// The adaptive events of step `s`: the first stop lands the run there (recorded) and is
    /// returned; the apogee is recorded when it lies before it.
    #[inline]
    pub(super) fn stop_in_step(
        &mut self,
        seg: &Segment,
        s: &Step,
        triggers: &Triggers,
    ) -> Option<StopReason> {
        let mut first = self.liftoff(seg, s);
        if let Some(rail) = seg.cfg.rail {
            let exit = self.crossing(seg, s, |y| rail.travelled_ft(y) - rail.length_ft);
            earliest(&mut first, exit, StopReason::RailExit);
        } else {
            self.free_flight_stops(seg, s, triggers, &mut first);
        }
        if seg.cfg.rail.is_none() && s.y0[VZ] > 0.0 && s.y1[VZ] <= 0.0 {
            let stop_tau = first.as_ref().map_or(s.h, |f| f.tau);
            self.timing.record_apogee(&mut self.rec, seg, s, stop_tau);
        }
        first.map(|stop| self.land(seg, s, stop))
    }

    /// Impact and the chute triggers (apogee, an altitude on the way down).
    #[inline]
    fn free_flight_stops(
        &self,
        seg: &Segment,
        s: &Step,
        triggers: &Triggers,
        first: &mut Option<Stop>,
    ) {
        let ground = self.deck.initial.impact_altitude_ft;
        earliest(
            first,
            self.crossing(seg, s, |y| ground - y[H]),
            StopReason::Impact,
        );
        for &(j, trigger) in triggers {
            let tau = match trigger {
                DeployTrigger::Apogee => self.crossing(seg, s, |y| -y[VZ]),
                DeployTrigger::DescentAltitude { altitude_agl_ft } if s.y1[VZ] < 0.0 => {
                    self.crossing(seg, s, |y| ground + altitude_agl_ft - y[H])
                }
                _ => None,
            };
            earliest(first, tau, StopReason::Trigger(j));
        }
    }

    /// Where in the step `g` turns from negative to ≥ 0, if it does.
    #[inline]
    fn crossing(&self, seg: &Segment, s: &Step, g: impl Fn(&State) -> f64) -> Option<f64> {
        let (g0, g1) = (g(&s.y0), g(&s.y1));
        (g0 < 0.0 && g1 >= 0.0).then(|| self.timing.lands_at(s.h, || s.locate(seg, g, g0, g1)))
    }

    /// Lift-off on the rail: when thrust overcomes weight at the step's start it is recorded
    /// there; inside the step it stops the step, or (VBA) is recorded at its end.
    #[inline]
    fn liftoff(&mut self, seg: &Segment, s: &Step) -> Option<Stop> {
        if seg.cfg.rail.is_none() || self.rec.lifted {
            return None;
        }
        let drive = |t: f64| seg.evaluate(t, &s.y0).rail_drive_fps2;
        let d0 = drive(s.t);
        if d0 > 0.0 {
            self.rec
                .event(Event::Liftoff, seg.model, &seg.cfg, s.t, &s.y0);
            return None;
        }
        let d1 = drive(s.t_next);
        if d1 > 0.0 {
            if self.timing.stops_at_liftoff() {
                let tau = find_crossing(|tau| drive(s.t + tau), d0, s.h, d1, CROSSING_TOLERANCE_S);
                return Some(Stop {
                    tau,
                    reason: StopReason::Liftoff,
                });
            }
            self.rec
                .event(Event::Liftoff, seg.model, &seg.cfg, s.t_next, &s.y1);
        }
        None
    }

    /// Move the run to the stop and record it there.
    fn land(&mut self, seg: &Segment, s: &Step, stop: Stop) -> StopReason {
        let (model, cfg) = (seg.model, &seg.cfg);
        let (t, y) = self.timing.landing(seg, s, stop.tau);
        self.t = t;
        self.y = y;
        match stop.reason {
            StopReason::Impact => {
                if !model.is_space() {
                    let e = seg.evaluate(t, &y);
                    self.coriolis.sample(nominal(t, &y, &e, false));
                }
                let ev = self.timing.impact(&self.rec, model, cfg, (t, &y), &s.y0);
                self.rec.impact(ev, model, cfg, t, &y);
            }
            StopReason::Liftoff => self.rec.event(Event::Liftoff, model, cfg, t, &y),
            _ => self.rec.row(model, cfg, t, &y, true),
        }
        stop.reason
    }

    /// Past burnout, at rest on the rail and not driven: the rocket will never leave it.
    #[inline]
    pub(super) fn never_leaves_launcher(
        &self,
        seg: &Segment,
        s: &Step,
        e1: &Eval,
    ) -> Result<(), RunError> {
        let (Some(rail), Some(burn_end)) = (seg.cfg.rail, seg.burn_end_s) else {
            return Ok(());
        };
        let y1 = &s.y1;
        if s.t_next > burn_end
            && (y1[VX] * rail.cos + y1[VZ] * rail.sin) <= 0.0
            && e1.acceleration_fps2 <= 0.0
        {
            return Err(RunError::NeverLeftLauncher {
                time_s: s.t_next,
                travelled_ft: rail.travelled_ft(y1),
                length_ft: rail.length_ft,
            });
        }
        Ok(())
    }
}
