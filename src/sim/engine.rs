//! The phase/event machine (model §7): flies the enabled phases in order with RK4 (model §2),
//! switching the vehicle configuration at each event, locating adaptive events precisely or
//! timing them to the end of the step as SKYAERO's VBA does.

use super::assemble::assemble;
use super::error::RunError;
use super::event::Event;
use super::events::{Recorder, SpaceFrame, StopReason};
use super::fast::FlyMode;
use super::flight::{Flight, Separation};
use super::machine::{Sim, Triggers};
use super::model::{Burn, Config, Model, OpenChute, Rail, H, VX, VY, VZ, X};
use super::prepare::Prepared;
use super::timing::EventTiming;
use crate::deck::{DeployTrigger, PhaseId, PhaseKind, StepKind, Warning, WarningCode};
use crate::physics::coriolis_online::CoriolisPerturbation;

impl Prepared {
    /// Fly this deck's one wind component with `model` (this run's, or a variant of it) the way
    /// `mode` says: a pure, deterministic function of the deck. `Prepared::fly` flies every
    /// component the deck's selector asks for through here (`sim::run`). A `start` (a dropped
    /// stage's separation) replaces the deck's initial state at TALO 0: the one entry point a
    /// body released in flight needs (`sim::booster`).
    pub(super) fn fly_from(
        &self,
        model: &Model,
        mode: &FlyMode,
        start: Option<&Separation>,
    ) -> Result<Flight, RunError> {
        if !self.is_validated() {
            self.deck()
                .validate()
                .map_err(|e| e.locate(self.provenance()))?;
        }
        let mut sim = Sim::new(self, model, mode);
        if let Some(s) = start {
            sim.t = s.time_s;
            sim.y = s.state;
            sim.coriolis = s.coriolis;
        }
        sim.fly().map_err(|e| e.locate(self.provenance()))?;
        let coriolis_online = sim.coriolis.impact_correction();
        let mut flight = assemble(self, sim.rec.finish(), mode.warnings);
        flight.coriolis_online = coriolis_online;
        if mode.warnings {
            flight
                .warnings
                .extend(super::checks::after_flight(&self.checked(), &flight));
        }
        Ok(flight)
    }
}

/// How a phase ended.
enum PhaseEnd {
    /// At its scheduled time (or a later phase's deployment time, or a delayed trigger's
    /// opening): go to the next phase `fly_phase_to_its_end` names.
    Scheduled,
    /// By launcher exit (phase 3).
    LauncherExit,
    /// A trigger opened a later chute phase: index into the enabled list.
    Trigger(usize),
    /// Impact: the flight is over.
    Impact,
}

impl<'p> Sim<'p> {
    /// A run of `p` with `model` the way `mode` says, at its initial state.
    pub fn new(p: &'p Prepared, model: &'p Model, mode: &'p FlyMode) -> Sim<'p> {
        let deck = p.deck();
        let first = p.enabled_phases().first().copied().unwrap_or(PhaseId(1));
        Sim {
            p,
            deck,
            model,
            mode,
            timing: EventTiming::of(p.is_vba_compatible()),
            rec: Recorder::new(deck.options.print_interval_s, mode.record_rows)
                .in_space(model.space.as_ref().map(|_| SpaceFrame::of(deck))),
            cfg: Config {
                phase: first,
                stage_index: 0,
                weight_lb: p.stack_weight_lb(1),
                burn: None,
                rail: None,
                chutes: [None, None],
                inflation_time_constant_s: deck.chutes.inflation_time_constant_s,
            },
            coriolis: CoriolisPerturbation::new(deck.site.latitude_deg, deck.initial.azimuth_deg),
            t: 0.0,
            y: [
                deck.initial.altitude_ft,
                deck.initial.vz_fps,
                deck.initial.range_ft,
                deck.initial.vx_fps,
                0.0,
                0.0,
            ],
            memo: None,
        }
    }

    /// Fly the enabled phases in order until impact.
    pub fn fly(&mut self) -> Result<(), RunError> {
        let enabled = self.p.enabled_phases();
        let mut i = 0;
        let mut launcher_start: Option<f64> = None;
        while let Some(&p) = enabled.get(i) {
            let start = self.t;
            self.enter_phase(p, i == 0);
            if i == 0 && p.kind() != PhaseKind::Launcher {
                // Released in flight (air or balloon launch): lift-off is the release.
                self.rec.lifted = true;
                self.rec
                    .event(Event::Liftoff, self.model, &self.cfg, self.t, &self.y);
            }
            if p.kind() == PhaseKind::Launcher {
                launcher_start = Some(start);
            }
            let (outcome, next) = self.fly_phase_to_its_end(i, start, launcher_start)?;
            self.rec.phase_times[p.index()] = Some((start, self.t));
            i = match outcome {
                PhaseEnd::Scheduled => next,
                PhaseEnd::LauncherExit => i + 1,
                PhaseEnd::Trigger(j) => j,
                PhaseEnd::Impact => return Ok(()),
            };
            if i >= enabled.len() {
                // Only reachable when a scheduled end jumped past the last phase.
                break;
            }
        }
        Err(RunError::no_impact(
            self.deck.options.max_time_s,
            self.y[H],
            self.deck.initial.impact_altitude_ft,
        ))
    }

    /// Fly the `i`th enabled phase, started at `start`, until its scheduled end, an adaptive
    /// event or a trigger. A trigger with a delay (`chutes.*_trigger_delay_s`) does not end the
    /// phase: the phase flies on, the later chutes' triggers still armed, until the delay has
    /// passed and the chute opens — or until the schedule ends the phase first (model §7).
    /// Returns how the phase ended and, when by the schedule, the index of the phase that
    /// follows.
    fn fly_phase_to_its_end(
        &mut self,
        i: usize,
        start: f64,
        launcher_start: Option<f64>,
    ) -> Result<(PhaseEnd, usize), RunError> {
        let p = self.p.enabled_phases()[i];
        let (mut end, mut next) = self.scheduled_end(i, start, launcher_start);
        let mut triggers = self.triggers_after(i);
        let fine_until = self.fine_step_until(p, end);
        loop {
            // A delayed opening may end the phase before its fine-step window would.
            let outcome = self.fly_phase(p, end, fine_until.min(end), &triggers)?;
            let PhaseEnd::Trigger(j) = outcome else {
                return Ok((outcome, next));
            };
            let delay = self.trigger_delay(self.p.enabled_phases()[j]);
            if delay <= 0.0 {
                return Ok((outcome, next));
            }
            let opens = self.t + delay;
            if opens < end {
                end = opens;
                next = j;
            }
            triggers = self.triggers_after(j);
        }
    }

    /// The delay after a triggered chute phase's trigger fires before it opens, s (0: none).
    fn trigger_delay(&self, q: PhaseId) -> f64 {
        let c = &self.deck.chutes;
        let delay = match q.kind() {
            PhaseKind::Drogue => c.drogue_trigger_delay_s,
            PhaseKind::Main => c.main_trigger_delay_s,
            _ => None,
        };
        delay.unwrap_or(0.0)
    }

    /// When the `i`th enabled phase, started at `start`, ends by the schedule, and the index of
    /// the phase that follows it then. A later chute phase with a deployment time overrides
    /// the schedule (model §7).
    fn scheduled_end(&self, i: usize, start: f64, launcher_start: Option<f64>) -> (f64, usize) {
        let enabled = self.p.enabled_phases();
        let p = enabled[i];
        let last = i + 1 == enabled.len();
        let duration = self.deck.phase(p).duration_s;
        let mut end = match (p.kind(), launcher_start) {
            (PhaseKind::Launcher, _) => f64::INFINITY,
            _ if last => f64::INFINITY,
            // The powered phase after the launcher keeps the schedule: burnout at ignition +
            // the launcher and powered durations (model §7).
            (PhaseKind::Powered, Some(ls)) if p == PhaseId::FIRST_STAGE_FREE_POWERED => {
                ls + self.deck.phase(PhaseId::LAUNCHER).duration_s + duration
            }
            _ => start + duration,
        }
        .max(start);
        let mut next = i + 1;
        for (j, &q) in enabled.iter().enumerate().skip(i + 1) {
            if let Some(tq) = self.deploy_time(q) {
                let tq = tq.max(start);
                if tq < end {
                    end = tq;
                    next = j;
                }
            }
        }
        (end, next)
    }

    /// The adaptive triggers of the phases after the `i`th enabled one.
    fn triggers_after(&self, i: usize) -> Vec<(usize, DeployTrigger)> {
        self.p
            .enabled_phases()
            .iter()
            .enumerate()
            .skip(i + 1)
            .filter_map(|(j, &q)| self.trigger(q).map(|t| (j, t)))
            .collect()
    }

    /// The deployment time (TALO) a chute phase carries, if given (DT_DC, DT_MC, Dt1).
    fn deploy_time(&self, q: PhaseId) -> Option<f64> {
        let c = &self.deck.chutes;
        match q.kind() {
            PhaseKind::PreIgnitionChute => c.pre_ignition.deploy_time_s,
            PhaseKind::Drogue if c.drogue_trigger == DeployTrigger::Schedule => {
                c.drogue.deploy_time_s
            }
            PhaseKind::Main if c.main_trigger == DeployTrigger::Schedule => c.main.deploy_time_s,
            _ => None,
        }
    }

    /// The adaptive trigger of a chute phase, beyond SKYAERO's times.
    fn trigger(&self, q: PhaseId) -> Option<DeployTrigger> {
        let t = match q.kind() {
            PhaseKind::Drogue => self.deck.chutes.drogue_trigger,
            PhaseKind::Main => self.deck.chutes.main_trigger,
            _ => return None,
        };
        (t != DeployTrigger::Schedule).then_some(t)
    }

    /// Switch the vehicle configuration at the start of phase `p`, recording the events that
    /// the switch is (burnout, separation, ignition, deployments) and a row.
    fn enter_phase(&mut self, p: PhaseId, first: bool) {
        let prev = self.cfg;
        let t = self.t;
        let change = self.change_stage(p, first, &prev);
        let cfg = self.config_for(p, &prev, change);
        self.cfg = cfg;
        if cfg.burn.is_some() && !change.continuing_burn {
            let ignition = Event::Ignition(stage_number(cfg.stage_index));
            self.rec.event(ignition, self.model, &cfg, t, &self.y);
        }
        if let Some(rail) = cfg.rail {
            self.put_on_rail(&rail);
        }
        let deployment = match p.kind() {
            PhaseKind::PreIgnitionChute => Some(Event::PreIgnitionChute),
            PhaseKind::Drogue => Some(Event::DrogueDeploy),
            PhaseKind::Main => Some(Event::MainDeploy),
            _ => None,
        };
        if let Some(name) = deployment {
            self.rec.event(name, self.model, &cfg, t, &self.y);
        }
        self.rec.row(self.model, &cfg, t, &self.y, true);
    }

    /// The stage and weight phase `p` starts with after the configuration `prev`, recording
    /// the burnout of a motor that stops and the separation of a stage dropped.
    fn change_stage(&mut self, p: PhaseId, first: bool, prev: &Config) -> StageChange {
        let t = self.t;
        let stage_index = p.stage().map_or(prev.stage_index, |n| n - 1);
        let powered = matches!(p.kind(), PhaseKind::Launcher | PhaseKind::Powered);
        let continuing_burn = powered && prev.burn.map(|b| b.stage_index) == Some(stage_index);
        let mut weight_lb = prev.weight_lb - self.model.burned_lb(prev, t);
        if let Some(b) = prev.burn {
            if !continuing_burn {
                let burnout = Event::Burnout(stage_number(b.stage_index));
                self.rec.event(burnout, self.model, prev, t, &self.y);
            }
        }
        if !first && stage_index != prev.stage_index {
            let flying_on = self.p.stack_weight_lb(stage_index + 1);
            self.rec.separations.push(Separation {
                stage: stage_number(prev.stage_index),
                time_s: t,
                state: self.y,
                weight_lb: weight_lb - flying_on,
                coriolis: self.coriolis,
            });
            weight_lb = flying_on;
            let separation = Event::Separation(stage_number(prev.stage_index));
            self.rec.event(separation, self.model, prev, t, &self.y);
        }
        StageChange {
            stage_index,
            weight_lb,
            powered,
            continuing_burn,
        }
    }

    /// The configuration of phase `p` entered now from `prev`: its burn, rail and chutes.
    fn config_for(&self, p: PhaseId, prev: &Config, change: StageChange) -> Config {
        let t = self.t;
        let mut cfg = Config {
            phase: p,
            stage_index: change.stage_index,
            weight_lb: change.weight_lb,
            burn: None,
            rail: None,
            chutes: [None, None],
            inflation_time_constant_s: prev.inflation_time_constant_s,
        };
        if change.continuing_burn {
            cfg.burn = prev.burn;
            cfg.weight_lb = prev.weight_lb;
        } else if change.powered {
            cfg.burn = Some(Burn {
                stage_index: change.stage_index,
                ignition_s: t,
            });
        }
        let virtual_launcher = p == PhaseId::FIRST_STAGE_FREE_POWERED
            && !change.continuing_burn
            && !self.deck.phase(PhaseId::LAUNCHER).enabled;
        if p.kind() == PhaseKind::Launcher || virtual_launcher {
            cfg.rail = Some(self.rail_here());
        }
        let chutes = &self.deck.chutes;
        let open = |c: &crate::deck::Chute| OpenChute {
            cd_area_ft2: c.cd * c.area_ft2(),
            deployed_s: t,
        };
        match p.kind() {
            PhaseKind::PreIgnitionChute => cfg.chutes[0] = Some(open(&chutes.pre_ignition)),
            PhaseKind::Drogue => cfg.chutes[0] = Some(open(&chutes.drogue)),
            PhaseKind::Main => {
                cfg.chutes[0] = Some(open(&chutes.main));
                if prev.phase.kind() == PhaseKind::Drogue {
                    cfg.chutes[1] = prev.chutes[0];
                }
            }
            _ => {}
        }
        cfg
    }

    /// A rail of the simulation launcher length from the current position at QE.
    fn rail_here(&self) -> Rail {
        let (sin, cos) = self
            .deck
            .initial
            .quadrant_elevation_deg
            .to_radians()
            .sin_cos();
        Rail {
            origin_ft: (self.y[X], self.y[H]),
            cos,
            sin,
            length_ft: self.p.launcher_length_ft(),
        }
    }

    /// Constrain the velocity to the rail: keep its component along the rail (never backwards).
    fn put_on_rail(&mut self, rail: &Rail) {
        let (vx, vz, vy) = (self.y[VX], self.y[VZ], self.y[VY]);
        let along = (vx * rail.cos + vz * rail.sin).max(0.0);
        // Across the plane only in three dimensions; zero (and adding nothing) in the plane.
        let lost =
            ((vx - along * rail.cos).powi(2) + vy * vy + (vz - along * rail.sin).powi(2)).sqrt();
        if lost > 1.0 {
            let qe_cell = self
                .p
                .provenance()
                .cell_of("initial.quadrant_elevation_deg");
            self.rec.warnings.push(Warning::at(
                WarningCode::VelocityConstrained,
                vec![qe_cell.clone()],
                format!(
                    "at {:.3} s the velocity ({vx:.2}, {vz:.2}) ft/s (Vx, Vz) was constrained to \
                     the launcher direction (QE {:.2}°, {qe_cell}), discarding {lost:.2} ft/s \
                     across it",
                    self.t, self.deck.initial.quadrant_elevation_deg
                ),
            ));
        }
        self.y[VX] = along * rail.cos;
        self.y[VZ] = along * rail.sin;
        self.y[VY] = 0.0;
    }

    /// The integration step of a phase.
    fn step_of(&self, p: PhaseId) -> f64 {
        let s = &self.deck.steps;
        match p.step_kind() {
            StepKind::General => s.general_s,
            StepKind::Drogue => s.drogue_s,
            StepKind::Main => s.main_s,
        }
    }

    /// Until when phase `p`, entered now and scheduled to end at `end`, flies its own step.
    fn fine_step_until(&self, p: PhaseId, end: f64) -> f64 {
        let window = self.deck.options.chute_fine_step_time_constants
            * self.deck.chutes.inflation_time_constant_s;
        self.timing
            .fine_step_until(p.is_chute(), self.t, window, end)
    }

    /// Fly phase `p` until `end` (scheduled) or an adaptive event, segment by segment, with
    /// its own step until `fine_until`.
    fn fly_phase(
        &mut self,
        p: PhaseId,
        end: f64,
        fine_until: f64,
        triggers: &Triggers,
    ) -> Result<PhaseEnd, RunError> {
        loop {
            // A rail no longer than the distance already travelled (L_sim = 0) is left at once.
            if let Some(rail) = self.cfg.rail {
                if rail.travelled_ft(&self.y) >= rail.length_ft {
                    self.rec
                        .event(Event::Liftoff, self.model, &self.cfg, self.t, &self.y);
                    if let Some(left) = self.leave_rail(p) {
                        return Ok(left);
                    }
                }
            }
            let (dt, seg_end) = self.next_segment(p, end, fine_until);
            match self.fly_segment(dt, seg_end, triggers)? {
                StopReason::Time if seg_end >= end => return Ok(PhaseEnd::Scheduled),
                StopReason::Time | StopReason::Liftoff | StopReason::Kink => {}
                StopReason::RailExit => {
                    if let Some(left) = self.leave_rail(p) {
                        return Ok(left);
                    }
                }
                StopReason::Trigger(j) => return Ok(PhaseEnd::Trigger(j)),
                StopReason::Impact => return Ok(PhaseEnd::Impact),
            }
        }
    }

    /// Record launcher exit: it ends the launcher phase; a virtual launcher just goes.
    fn leave_rail(&mut self, p: PhaseId) -> Option<PhaseEnd> {
        self.rec
            .event(Event::LauncherExit, self.model, &self.cfg, self.t, &self.y);
        if p.kind() == PhaseKind::Launcher {
            return Some(PhaseEnd::LauncherExit);
        }
        self.cfg.rail = None;
        None
    }

    /// The step and the end of the next segment of phase `p` (which ends at `end` and flies its
    /// own step until `fine_until`): the fast path's steps sized by the dynamics, else the
    /// phase's step, then the general one; precise mode ends it on the next thrust point.
    fn next_segment(&self, p: PhaseId, end: f64, fine_until: f64) -> (f64, f64) {
        let adaptive = self.mode.steps.filter(|_| self.timing.adapts_steps());
        let (dt, seg_end) = match adaptive {
            Some(d) if p.is_chute() => {
                d.segment(self.model, &self.cfg, self.t, &self.y, self.step_of(p), end)
            }
            Some(d) if p.kind() == PhaseKind::Coast => (d.coast_s.max(self.step_of(p)), end),
            _ if self.t < fine_until => (self.step_of(p), fine_until),
            _ => (self.deck.steps.general_s, end),
        };
        let thrust_point = self
            .timing
            .lands_on_thrust_points()
            .then(|| self.next_thrust_point())
            .flatten();
        (dt, thrust_point.map_or(seg_end, |k| seg_end.min(k)))
    }

    /// TALO of the burning motor's next thrust table point after now, if any.
    fn next_thrust_point(&self) -> Option<f64> {
        let burn = self.cfg.burn?;
        let ign = burn.ignition_s;
        self.model
            .motor(burn)?
            .point_after(self.t - ign + 1e-9)
            .map(|k| ign + k)
    }
}

/// What a phase's start does to the stack.
#[derive(Clone, Copy)]
struct StageChange {
    /// The lowest attached stage, 0-based.
    stage_index: usize,
    /// The stack's weight before this phase's burn, lb.
    weight_lb: f64,
    /// The phase is powered.
    powered: bool,
    /// The motor burning in the last phase goes on burning.
    continuing_burn: bool,
}

/// The 1-based stage number of a 0-based stage index (at most 3 stages).
fn stage_number(stage_index: usize) -> u8 {
    u8::try_from(stage_index + 1).unwrap_or(u8::MAX)
}
