//! The phase/event machine (model §7): flies the enabled phases in order with RK4 (model §2),
//! switching the vehicle configuration at each event, locating adaptive events precisely or
//! timing them to the end of the step as SKYAERO's VBA does.

use super::assemble::assemble;
use super::event::Event;
use super::events::{Recorder, StopReason};
use super::fast::FlyMode;
use super::flight::Flight;
use super::model::{Burn, Config, Model, OpenChute, Rail, State, H, VX, VZ, X};
use super::prepare::Prepared;
use super::stepper::{find_crossing, rk4_step, rk4_step_from};
use crate::deck::{
    Deck, DeckError, DeployTrigger, PhaseId, PhaseKind, StepKind, Warning, WarningCode,
};
use crate::physics::coriolis_online::{CoriolisPerturbation, NominalSample};

/// Why a run could not produce a flight.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The deck failed validation.
    #[error(transparent)]
    Deck(#[from] DeckError),
    /// Thrust never overcame weight on the rail, or the motor stopped before launcher exit.
    #[error(
        "the rocket never left the launcher: after {time_s:.3} s TALO it had travelled \
         {travelled_ft:.3} ft of the {length_ft:.3} ft simulation launcher length and the motor \
         has burnt out (thrust never exceeded weight·sin QE long enough); check the thrust \
         table, the weights and QE"
    )]
    NeverLeftLauncher {
        /// TALO at which the run gave up, s.
        time_s: f64,
        /// Distance travelled along the rail, ft.
        travelled_ft: f64,
        /// Simulation launcher length, ft.
        length_ft: f64,
    },
    /// The flight did not reach the impact altitude within the simulated-time bound.
    #[error(
        "no impact within {max_time_s} s of simulated flight (altitude {altitude_ft:.1} ft, \
         impact altitude {impact_altitude_ft:.1} ft): the last phase never returns to the \
         desired impact altitude; check it and the phase durations, or raise options.max_time_s"
    )]
    NoImpact {
        /// The bound, s.
        max_time_s: f64,
        /// Altitude when the run stopped, ft.
        altitude_ft: f64,
        /// Desired impact altitude, ft.
        impact_altitude_ft: f64,
    },
    /// The state became non-finite.
    #[error("the integration diverged at {time_s:.3} s TALO in phase {phase} (state {state:?}); a time step may be too large for a parachute phase")]
    Diverged {
        /// TALO, s.
        time_s: f64,
        /// Phase number.
        phase: u8,
        /// The offending state.
        state: State,
    },
}

impl Prepared {
    /// Fly this deck's one wind component with `model` (this run's, or a variant of it) the way
    /// `mode` says: a pure, deterministic function of the deck. `Prepared::fly` flies every
    /// component the deck's selector asks for through here (`sim::run`).
    pub(super) fn fly_in(&self, model: &Model, mode: &FlyMode) -> Result<Flight, RunError> {
        if !self.is_validated() {
            self.deck().validate()?;
        }
        let deck = self.deck();
        let first = self.enabled_phases().first().copied().unwrap_or(PhaseId(1));
        let mut sim = Sim {
            p: self,
            deck,
            model,
            mode,
            vba: self.is_vba_compatible(),
            rec: Recorder::new(deck.options.print_interval_s, mode.record_rows),
            cfg: Config {
                phase: first,
                stage_index: 0,
                weight_lb: self.stack_weight_lb(1),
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
            ],
            memo: None,
        };
        sim.fly()?;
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

/// The nominal flight at (t, y) as the on-line Coriolis perturbation needs it.
fn nominal(t: f64, y: &State, e: &super::model::Eval, on_rail: bool) -> NominalSample {
    NominalSample {
        time_s: t,
        vx_fps: y[VX],
        vz_fps: y[VZ],
        thrust_lbf: e.thrust_lbf,
        drag_lbf: e.drag_lbf,
        mass_slug: e.mass_slug,
        velocity_fps: e.velocity_fps,
        cos_gamma: e.cos_gamma,
        sin_gamma: e.sin_gamma,
        on_rail,
    }
}

/// How a phase ended.
enum PhaseEnd {
    /// At its scheduled time (or a later phase's deployment time): go to `next`.
    Scheduled,
    /// By launcher exit (phase 3).
    LauncherExit,
    /// A trigger opened a later chute phase: index into the enabled list.
    Trigger(usize),
    /// Impact: the flight is over.
    Impact,
}

/// The mutable state of one run.
struct Sim<'p> {
    p: &'p Prepared,
    deck: &'p Deck,
    model: &'p Model,
    mode: &'p FlyMode,
    vba: bool,
    rec: Recorder,
    cfg: Config,
    /// The on-line Coriolis perturbation carried with the flight.
    coriolis: CoriolisPerturbation,
    t: f64,
    y: State,
    /// The last evaluation at an accepted state, for the next step to start from.
    memo: Option<Memo>,
}

/// An evaluation of the equations of motion and where it was made.
#[derive(Clone, Copy)]
struct Memo {
    cfg: Config,
    t: f64,
    y: State,
    e: super::model::Eval,
}

impl Sim<'_> {
    fn fly(&mut self) -> Result<(), RunError> {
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
            // A later chute phase with a deployment time overrides the schedule (model §7).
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
            let triggers: Vec<(usize, DeployTrigger)> = enabled
                .iter()
                .enumerate()
                .skip(i + 1)
                .filter_map(|(j, &q)| self.trigger(q).map(|t| (j, t)))
                .collect();
            let outcome = self.fly_phase(p, end, &triggers)?;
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
        Err(RunError::NoImpact {
            max_time_s: self.deck.options.max_time_s,
            altitude_ft: self.y[H],
            impact_altitude_ft: self.deck.initial.impact_altitude_ft,
        })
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
    /// the switch is (ignition, burnout, separation, deployments).
    fn enter_phase(&mut self, p: PhaseId, first: bool) {
        let prev = self.cfg;
        let t = self.t;
        let stage_index = p.stage().map_or(prev.stage_index, |n| n - 1);
        let was_burning = prev.burn;
        let mut weight = prev.weight_lb - self.model.burned_lb(&prev, t);
        let powered = matches!(p.kind(), PhaseKind::Launcher | PhaseKind::Powered);
        let continuing_burn = powered && was_burning.map(|b| b.stage_index) == Some(stage_index);
        if let Some(b) = was_burning {
            if !continuing_burn {
                self.rec.event(
                    Event::Burnout(stage_number(b.stage_index)),
                    self.model,
                    &prev,
                    t,
                    &self.y,
                );
            }
        }
        if !first && stage_index != prev.stage_index {
            weight = self.p.stack_weight_lb(stage_index + 1);
            self.rec.event(
                Event::Separation(stage_number(prev.stage_index)),
                self.model,
                &prev,
                t,
                &self.y,
            );
        }
        let mut cfg = Config {
            phase: p,
            stage_index,
            weight_lb: weight,
            burn: None,
            rail: None,
            chutes: [None, None],
            inflation_time_constant_s: prev.inflation_time_constant_s,
        };
        if continuing_burn {
            cfg.burn = was_burning;
            cfg.weight_lb = prev.weight_lb;
        } else if powered {
            cfg.burn = Some(Burn {
                stage_index,
                ignition_s: t,
            });
        }
        let virtual_launcher = p == PhaseId::FIRST_STAGE_FREE_POWERED
            && !continuing_burn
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
        self.cfg = cfg;
        if cfg.burn.is_some() && !continuing_burn {
            self.rec.event(
                Event::Ignition(stage_number(stage_index)),
                self.model,
                &cfg,
                t,
                &self.y,
            );
        }
        if let Some(rail) = cfg.rail {
            self.put_on_rail(&rail);
        }
        let name = match p.kind() {
            PhaseKind::PreIgnitionChute => Some(Event::PreIgnitionChute),
            PhaseKind::Drogue => Some(Event::DrogueDeploy),
            PhaseKind::Main => Some(Event::MainDeploy),
            _ => None,
        };
        if let Some(name) = name {
            self.rec.event(name, self.model, &cfg, t, &self.y);
        }
        self.rec.row(self.model, &cfg, t, &self.y, true);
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
        let (vx, vz) = (self.y[VX], self.y[VZ]);
        let along = (vx * rail.cos + vz * rail.sin).max(0.0);
        let lost = ((vx - along * rail.cos).powi(2) + (vz - along * rail.sin).powi(2)).sqrt();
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
    }

    /// The equations of motion at (t, y): the remembered evaluation when it was made there
    /// (evaluation is pure, so this is bit for bit), else a new one.
    fn evaluate(&mut self, cfg: &Config, t: f64, y: &State) -> super::model::Eval {
        match self.memo.take() {
            Some(m) if m.cfg == *cfg && m.t == t && m.y == *y => m.e,
            _ => self.model.evaluate(cfg, t, y),
        }
    }

    /// Remember the evaluation at an accepted state for the next step to start from.
    fn remember(&mut self, cfg: Config, t: f64, y: State, e: super::model::Eval) {
        self.memo = Some(Memo { cfg, t, y, e });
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

    /// Fly phase `p` until `end` (scheduled) or an adaptive event.
    fn fly_phase(
        &mut self,
        p: PhaseId,
        end: f64,
        triggers: &[(usize, DeployTrigger)],
    ) -> Result<PhaseEnd, RunError> {
        let window = self.deck.options.chute_fine_step_time_constants
            * self.deck.chutes.inflation_time_constant_s;
        let fine_until = if !self.vba && p.is_chute() && window > 0.0 {
            (self.t + window).min(end)
        } else {
            end
        };
        loop {
            // A rail no longer than the distance already travelled (L_sim = 0) is left at once.
            if let Some(rail) = self.cfg.rail {
                if rail.travelled_ft(&self.y) >= rail.length_ft {
                    self.rec
                        .event(Event::Liftoff, self.model, &self.cfg, self.t, &self.y);
                    self.rec
                        .event(Event::LauncherExit, self.model, &self.cfg, self.t, &self.y);
                    if p.kind() == PhaseKind::Launcher {
                        return Ok(PhaseEnd::LauncherExit);
                    }
                    self.cfg.rail = None;
                }
            }
            let (dt, mut seg_end) = match self.mode.steps {
                Some(d) if !self.vba && p.is_chute() => {
                    d.segment(self.model, &self.cfg, self.t, &self.y, self.step_of(p), end)
                }
                Some(d) if !self.vba && p.kind() == PhaseKind::Coast => {
                    (d.coast_s.max(self.step_of(p)), end)
                }
                _ if self.t < fine_until => (self.step_of(p), fine_until),
                _ => (self.deck.steps.general_s, end),
            };
            // Precise mode lands steps on the thrust table's points, where the thrust has kinks
            // that would cost RK4 its order.
            if !self.vba {
                if let Some(k) = self.next_thrust_point() {
                    seg_end = seg_end.min(k);
                }
            }
            match self.fly_segment(dt, seg_end, triggers)? {
                StopReason::Time if seg_end >= end => return Ok(PhaseEnd::Scheduled),
                StopReason::Time | StopReason::Liftoff | StopReason::Kink => {}
                StopReason::RailExit => {
                    self.rec
                        .event(Event::LauncherExit, self.model, &self.cfg, self.t, &self.y);
                    if p.kind() == PhaseKind::Launcher {
                        return Ok(PhaseEnd::LauncherExit);
                    }
                    self.cfg.rail = None;
                }
                StopReason::Trigger(j) => return Ok(PhaseEnd::Trigger(j)),
                StopReason::Impact => return Ok(PhaseEnd::Impact),
            }
        }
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

    /// Integrate with step `dt` from the current time to `t_end` or the first stopping event.
    fn fly_segment(
        &mut self,
        dt: f64,
        t_end: f64,
        triggers: &[(usize, DeployTrigger)],
    ) -> Result<StopReason, RunError> {
        let t0 = self.t;
        if t_end <= t0 {
            return Ok(StopReason::Time);
        }
        let model = self.model;
        let cfg = self.cfg;
        let f = |t: f64, y: &State| model.evaluate(&cfg, t, y).deriv;
        let ground = self.deck.initial.impact_altitude_ft;
        let max_time = self.deck.options.max_time_s;
        let burn_end = cfg
            .burn
            .and_then(|b| Some(b.ignition_s + model.motor(b)?.burn_time_s()));
        // Long fast coast steps end at the kinks of the right-hand side (`fast::first_kink`).
        let kinks = self.mode.steps.is_some()
            && !self.vba
            && cfg.rail.is_none()
            && cfg.phase.kind() == PhaseKind::Coast;
        let mut n: u64 = 0;
        loop {
            // Time from an integer step count, never by repeated addition (model §2).
            let t = t0 + n as f64 * dt;
            let mut t_next = t0 + (n + 1) as f64 * dt;
            let organic_end = t_next >= t_end - 1e-9 * dt;
            if organic_end && !self.vba {
                t_next = t_end;
            }
            let mut h = t_next - t;
            let y0 = self.y;
            let e0 = self.evaluate(&cfg, t, &y0);
            self.coriolis
                .sample(nominal(t, &y0, &e0, cfg.rail.is_some()));
            if n > 0 {
                self.rec.row_eval(&cfg, t, &y0, &e0, false);
            }
            let mut y1 = rk4_step_from(&f, t, &y0, &e0.deriv, h);
            let mut kink = false;
            if kinks && y1.iter().all(|v| v.is_finite()) {
                let e1 = model.evaluate(&cfg, t_next, &y1);
                match super::fast::first_kink(model, &cfg, h, (&y0, &e0), (&y1, &e1)) {
                    Some(theta) => {
                        h *= theta;
                        t_next = t + h;
                        y1 = rk4_step_from(&f, t, &y0, &e0.deriv, h);
                        kink = true;
                    }
                    None => self.remember(cfg, t_next, y1, e1),
                }
            }
            if !y1.iter().all(|v| v.is_finite()) {
                return Err(RunError::Diverged {
                    time_s: t_next,
                    phase: cfg.phase.0,
                    state: y1,
                });
            }
            if t_next > max_time {
                return Err(RunError::NoImpact {
                    max_time_s: max_time,
                    altitude_ft: y1[H],
                    impact_altitude_ft: ground,
                });
            }
            let step = |tau: f64| rk4_step(&f, t, &y0, tau);
            // Stopping events: the earliest in the step wins. Lift-off stops the step in precise
            // mode so that RK4 never straddles the rail's "sits until thrust > weight" kink.
            let mut stop: Option<(f64, StopReason)> = None;
            let mut vba_liftoff = false;
            if cfg.rail.is_some() && !self.rec.lifted {
                let drive = |tt: f64| model.evaluate(&cfg, tt, &y0).rail_drive_fps2;
                let d0 = drive(t);
                if d0 > 0.0 {
                    self.rec.event(Event::Liftoff, model, &cfg, t, &y0);
                } else {
                    let d1 = drive(t_next);
                    if d1 > 0.0 && self.vba {
                        vba_liftoff = true;
                    } else if d1 > 0.0 {
                        let tau = find_crossing(|tau| drive(t + tau), d0, h, d1, 1e-10);
                        stop = Some((tau, StopReason::Liftoff));
                    }
                }
            }
            let mut consider = |g: &dyn Fn(&State) -> f64, reason: StopReason| {
                let (g0, g1) = (g(&y0), g(&y1));
                if g0 < 0.0 && g1 >= 0.0 {
                    let tau = if self.vba {
                        h
                    } else {
                        find_crossing(|tau| g(&step(tau)), g0, h, g1, 1e-10)
                    };
                    if stop.as_ref().is_none_or(|s| tau < s.0) {
                        stop = Some((tau, reason));
                    }
                }
            };
            if let Some(rail) = cfg.rail {
                consider(
                    &|y: &State| rail.travelled_ft(y) - rail.length_ft,
                    StopReason::RailExit,
                );
            } else {
                consider(&|y: &State| ground - y[H], StopReason::Impact);
                for &(j, trig) in triggers {
                    match trig {
                        DeployTrigger::Apogee => {
                            consider(&|y: &State| -y[VZ], StopReason::Trigger(j))
                        }
                        DeployTrigger::DescentAltitude { altitude_agl_ft } => {
                            if y1[VZ] < 0.0 {
                                consider(
                                    &|y: &State| ground + altitude_agl_ft - y[H],
                                    StopReason::Trigger(j),
                                )
                            }
                        }
                        DeployTrigger::Schedule => {}
                    }
                }
            }
            let stop_tau = stop.as_ref().map_or(h, |s| s.0);
            // Recorded events inside the step: apogee in free flight; lift-off in VBA mode.
            if vba_liftoff {
                self.rec.event(Event::Liftoff, model, &cfg, t_next, &y1);
            }
            if cfg.rail.is_none() && y0[VZ] > 0.0 && y1[VZ] <= 0.0 {
                if self.vba {
                    self.rec.apogee_estimate(model, &cfg, t, &y0);
                } else {
                    let tau = find_crossing(|tau| -step(tau)[VZ], -y0[VZ], h, -y1[VZ], 1e-10);
                    if tau <= stop_tau {
                        self.rec.apogee(model, &cfg, t + tau, &step(tau));
                    }
                }
            }
            if let Some((tau, reason)) = stop {
                let (te, ye) = if self.vba {
                    (t_next, y1)
                } else {
                    (t + tau, step(tau))
                };
                self.t = te;
                self.y = ye;
                if matches!(reason, StopReason::Impact) {
                    let e = model.evaluate(&cfg, te, &ye);
                    self.coriolis.sample(nominal(te, &ye, &e, false));
                    self.rec.impact(model, &cfg, te, &ye, &y0, self.vba);
                } else if matches!(reason, StopReason::Liftoff) {
                    self.rec.event(Event::Liftoff, model, &cfg, te, &ye);
                } else {
                    self.rec.row(model, &cfg, te, &ye, true);
                }
                return Ok(reason);
            }
            self.t = t_next;
            self.y = y1;
            if let (Some(rail), Some(be)) = (cfg.rail, burn_end) {
                // Past burnout, at rest and not driven: the rocket will never leave the rail.
                if t_next > be
                    && (y1[VX] * rail.cos + y1[VZ] * rail.sin) <= 0.0
                    && model.evaluate(&cfg, t_next, &y1).acceleration_fps2 <= 0.0
                {
                    return Err(RunError::NeverLeftLauncher {
                        time_s: t_next,
                        travelled_ft: rail.travelled_ft(&y1),
                        length_ft: rail.length_ft,
                    });
                }
            }
            if organic_end || kink {
                let e1 = self.evaluate(&cfg, t_next, &y1);
                self.rec.row_eval(&cfg, t_next, &y1, &e1, false);
                self.remember(cfg, t_next, y1, e1);
                return Ok(if kink {
                    StopReason::Kink
                } else {
                    StopReason::Time
                });
            }
            n += 1;
        }
    }
}

/// The 1-based stage number of a 0-based stage index (at most 3 stages).
fn stage_number(stage_index: usize) -> u8 {
    u8::try_from(stage_index + 1).unwrap_or(u8::MAX)
}
