//! Recording the flight as it is flown: Solution rows at the print interval and at events, the
//! critical events and maxima (model §7); the VBA's apogee and impact estimates are worked out in
//! `timing`.
//!
//! `max_q` and `max_mach` are the ascent's (lift-off to apogee): the values SKYAERO users size
//! structures and pick drag tables with. A descent that exceeds them (a ballistic body falling
//! into denser air) is reported as well, as `max_q_descent` / `max_mach_descent`, so a table
//! never hides either.

use super::event::Event;
use super::flight::{CriticalEvent, SolutionRow};
use super::model::{Config, Eval, Model, State, H, VX, VY, VZ, X, Y};
use crate::deck::Deck;
use crate::deck::{PhaseId, Warning, PHASE_COUNT};

/// Why a segment of integration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// It reached its end time.
    Time,
    /// The rocket left the (real or virtual) launcher.
    RailExit,
    /// Thrust overcame weight on the rail: the rocket starts to move.
    Liftoff,
    /// A trigger opens the chute phase at this index of the enabled list.
    Trigger(usize),
    /// The altitude returned to the desired impact altitude.
    Impact,
    /// The fast path ended the step where a table's kink was crossed (`fast::first_kink`);
    /// the phase goes on.
    Kink,
}

/// A state worth remembering, kept as plain numbers so tracking the maxima never allocates.
#[derive(Debug, Clone, Copy)]
struct Moment {
    phase: PhaseId,
    t: f64,
    y: State,
    e: Eval,
}

impl Moment {
    fn event(&self, name: Event, space: Option<&SpaceFrame>) -> CriticalEvent {
        event_from(name, self.phase, self.t, &self.y, &self.e, space)
    }
}

/// How a three-dimensional flight's state places the rocket relative to the launcher
/// (model §13): the trajectory azimuth and the launcher's range and altitude.
#[derive(Debug, Clone, Copy)]
pub struct SpaceFrame {
    sin_az: f64,
    cos_az: f64,
    origin_range_ft: f64,
    origin_altitude_ft: f64,
}

impl SpaceFrame {
    /// The frame of a deck's launcher.
    pub fn of(deck: &Deck) -> SpaceFrame {
        let (sin_az, cos_az) = deck.initial.azimuth_deg.to_radians().sin_cos();
        SpaceFrame {
            sin_az,
            cos_az,
            origin_range_ft: deck.initial.range_ft,
            origin_altitude_ft: deck.initial.altitude_ft,
        }
    }

    /// Put the three-dimensional columns into a row.
    fn place(&self, row: &mut SolutionRow, y: &State) {
        let (d, c) = (y[X] - self.origin_range_ft, y[Y]);
        row.crossrange_ft = Some(c);
        row.vy_fps = Some(y[VY]);
        row.north_ft = Some(d * self.cos_az - c * self.sin_az);
        row.east_ft = Some(d * self.sin_az + c * self.cos_az);
        row.up_ft = Some(y[H] - self.origin_altitude_ft);
    }
}

/// What a run recorded, in time order: the raw material of a [`Flight`](super::Flight).
pub struct Record {
    /// The Solution rows (with the rows of max q and max Mach).
    pub rows: Vec<SolutionRow>,
    /// Every critical event, sorted by time.
    pub events: Vec<CriticalEvent>,
    /// The apogee, if the vertical velocity changed sign in free flight.
    pub apogee: Option<CriticalEvent>,
    /// The impact, if reached.
    pub impact: Option<CriticalEvent>,
    /// What the user should know about the flight itself.
    pub warnings: Vec<Warning>,
    /// Start and end TALO of every flown phase.
    pub phase_times: [Option<(f64, f64)>; PHASE_COUNT],
    /// Every separation's state.
    pub separations: Vec<super::flight::Separation>,
}

/// Collects the output of a run while it flies; it only records, deciding nothing.
pub struct Recorder {
    pub(crate) rows: Vec<SolutionRow>,
    events: Vec<CriticalEvent>,
    pub(crate) warnings: Vec<Warning>,
    pub(crate) lifted: bool,
    pub(crate) phase_times: [Option<(f64, f64)>; PHASE_COUNT],
    pub(crate) separations: Vec<super::flight::Separation>,
    apogee: Option<CriticalEvent>,
    impact: Option<CriticalEvent>,
    max_q: Option<Moment>,
    max_mach: Option<Moment>,
    /// The maxima up to the highest apogee, taken when that apogee is recorded.
    ascent_max_q: Option<Moment>,
    ascent_max_mach: Option<Moment>,
    print_interval_s: f64,
    next_print_s: f64,
    print_count: u64,
    record_rows: bool,
    /// The three-dimensional model's frame, whose rows and events carry the crossrange.
    space: Option<SpaceFrame>,
}

impl Recorder {
    /// An empty recorder for a print interval, s; without `record_rows` it keeps the events
    /// and maxima but no Solution rows (the dispersion fast path).
    pub fn new(print_interval_s: f64, record_rows: bool) -> Recorder {
        let p = print_interval_s;
        // Room for the rows of a typical flight; growth beyond is amortised.
        let capacity = match (record_rows, p > 0.0) {
            (false, _) => 0,
            (true, true) => 4096,
            (true, false) => 16_384,
        };
        Recorder {
            rows: Vec::with_capacity(capacity),
            events: Vec::with_capacity(32),
            warnings: Vec::new(),
            lifted: false,
            phase_times: [None; PHASE_COUNT],
            separations: Vec::new(),
            apogee: None,
            impact: None,
            max_q: None,
            max_mach: None,
            ascent_max_q: None,
            ascent_max_mach: None,
            print_interval_s: p,
            next_print_s: 0.0,
            print_count: 0,
            record_rows,
            space: None,
        }
    }

    /// The recorder of a three-dimensional flight in `frame` (or of a planar one, `None`).
    pub fn in_space(mut self, frame: Option<SpaceFrame>) -> Recorder {
        self.space = frame;
        self
    }

    /// The critical-event view of a state.
    pub fn snapshot(
        &self,
        name: Event,
        model: &Model,
        cfg: &Config,
        t: f64,
        y: &State,
    ) -> CriticalEvent {
        let e = model.evaluate(cfg, t, y);
        event_from(name, cfg.phase, t, y, &e, self.space.as_ref())
    }

    /// Record a named event at (t, y) with a Solution row.
    pub fn event(&mut self, name: Event, model: &Model, cfg: &Config, t: f64, y: &State) {
        if name == Event::Liftoff {
            if self.events.iter().any(|e| e.event == Event::Liftoff) {
                return;
            }
            self.lifted = true;
        }
        let ev = self.snapshot(name, model, cfg, t, y);
        self.events.push(ev);
        self.row(model, cfg, t, y, true);
    }

    /// Record the apogee located inside a step (precise mode) with its row; the highest
    /// apogee wins.
    pub fn apogee(&mut self, model: &Model, cfg: &Config, t: f64, y: &State) {
        let ev = self.snapshot(Event::Apogee, model, cfg, t, y);
        // The row first: the apogee's state counts in the ascent's maxima.
        self.row(model, cfg, t, y, true);
        self.offer_apogee(ev);
    }

    /// Keep `ev` as the apogee if it is the highest yet (an estimate records no row).
    pub fn offer_apogee(&mut self, ev: CriticalEvent) {
        if self
            .apogee
            .as_ref()
            .is_none_or(|a| ev.altitude_ft > a.altitude_ft)
        {
            self.apogee = Some(ev);
            self.close_ascent();
        }
    }

    /// The ascent ends at the highest apogee: its maxima are the running maxima now.
    fn close_ascent(&mut self) {
        self.ascent_max_q = self.max_q;
        self.ascent_max_mach = self.max_mach;
    }

    /// Record the impact `ev` at (t, y) with its row.
    pub fn impact(&mut self, ev: CriticalEvent, model: &Model, cfg: &Config, t: f64, y: &State) {
        self.impact = Some(ev);
        self.row(model, cfg, t, y, true);
    }

    /// A Solution row at (t, y) when the print interval says so, or always when `force`; the
    /// maxima are updated at every accepted state.
    pub fn row(&mut self, model: &Model, cfg: &Config, t: f64, y: &State, force: bool) {
        let e = model.evaluate(cfg, t, y);
        self.row_eval(cfg, t, y, &e, force);
    }

    /// `row` with the state already evaluated.
    pub fn row_eval(&mut self, cfg: &Config, t: f64, y: &State, e: &Eval, force: bool) {
        let due = self.print_interval_s <= 0.0 || t >= self.next_print_s - 1e-9;
        self.update_maxima(cfg, t, y, e);
        if !(due || force) || !self.record_rows {
            return;
        }
        if due && self.print_interval_s > 0.0 {
            // The next print time from an integer count, never by accumulation (model §2).
            while self.next_print_s <= t + 1e-9 {
                self.print_count += 1;
                self.next_print_s = self.print_count as f64 * self.print_interval_s;
            }
        }
        if let Some(last) = self.rows.last() {
            if last.talo_s == t && last.phase == cfg.phase.0 {
                return;
            }
        }
        self.rows
            .push(solution_row(cfg.phase, t, y, e, self.space.as_ref()));
    }

    fn update_maxima(&mut self, cfg: &Config, t: f64, y: &State, e: &Eval) {
        let now = Moment {
            phase: cfg.phase,
            t,
            y: *y,
            e: *e,
        };
        if self
            .max_q
            .is_none_or(|m| e.dynamic_pressure_psf > m.e.dynamic_pressure_psf)
        {
            self.max_q = Some(now);
        }
        if self.max_mach.is_none_or(|m| e.mach > m.e.mach) {
            self.max_mach = Some(now);
        }
    }

    /// The record: the rows of the maxima (found at step ends between print times) put in
    /// place, and every event in time order. Without an apogee the whole flight is the ascent.
    pub fn finish(mut self) -> Record {
        let ascent_q = self.ascent_max_q.or(self.max_q);
        let ascent_mach = self.ascent_max_mach.or(self.max_mach);
        let beyond = |whole: Option<Moment>, ascent: Option<Moment>, value: fn(&Eval) -> f64| {
            whole.filter(|w| ascent.is_some_and(|a| value(&w.e) > value(&a.e)))
        };
        let descent_q = beyond(self.max_q, ascent_q, |e| e.dynamic_pressure_psf);
        let descent_mach = beyond(self.max_mach, ascent_mach, |e| e.mach);
        for m in [ascent_q, ascent_mach, descent_q, descent_mach]
            .into_iter()
            .flatten()
            .filter(|_| self.record_rows)
        {
            let at = self.rows.partition_point(|r| r.talo_s <= m.t);
            if !self.rows.iter().any(|r| r.talo_s == m.t) {
                let row = solution_row(m.phase, m.t, &m.y, &m.e, self.space.as_ref());
                self.rows.insert(at, row);
            }
        }
        let mut events = std::mem::take(&mut self.events);
        events.extend(self.apogee.clone());
        let space = self.space.as_ref();
        events.extend(ascent_q.map(|m| m.event(Event::MaxQ, space)));
        events.extend(ascent_mach.map(|m| m.event(Event::MaxMach, space)));
        events.extend(descent_q.map(|m| m.event(Event::MaxQDescent, space)));
        events.extend(descent_mach.map(|m| m.event(Event::MaxMachDescent, space)));
        events.extend(self.impact.clone());
        events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        Record {
            rows: self.rows,
            events,
            apogee: self.apogee,
            impact: self.impact,
            warnings: self.warnings,
            phase_times: self.phase_times,
            separations: self.separations,
        }
    }
}

/// A Solution row from an evaluated state.
fn solution_row(
    phase: PhaseId,
    t: f64,
    y: &State,
    e: &Eval,
    space: Option<&SpaceFrame>,
) -> SolutionRow {
    let mut row = SolutionRow {
        talo_s: t,
        phase: phase.0,
        vz_fps: y[VZ],
        vx_fps: y[VX],
        vxr_fps: e.vxr_fps,
        range_ft: y[X],
        mass_slug: e.mass_slug,
        altitude_ft: y[H],
        wind_physical_fps: e.wind_physical_fps,
        wind_factor: e.wind_factor,
        wind_simulated_fps: e.wind_simulated_fps,
        flight_path_deg: e.flight_path_rad().to_degrees(),
        acceleration_fps2: e.acceleration_fps2,
        thrust_lbf: e.thrust_lbf,
        drag_lbf: e.drag_lbf,
        velocity_fps: e.velocity_fps,
        mach: e.mach,
        dynamic_pressure_psf: e.dynamic_pressure_psf,
        crossrange_ft: None,
        vy_fps: None,
        east_ft: None,
        north_ft: None,
        up_ft: None,
    };
    if let Some(frame) = space {
        frame.place(&mut row, y);
    }
    row
}

/// A critical event from an evaluated state.
fn event_from(
    name: Event,
    phase: PhaseId,
    t: f64,
    y: &State,
    e: &Eval,
    space: Option<&SpaceFrame>,
) -> CriticalEvent {
    CriticalEvent {
        event: name,
        time_s: t,
        altitude_ft: y[H],
        range_ft: y[X],
        velocity_fps: e.velocity_fps,
        mach: e.mach,
        flight_path_deg: e.flight_path_rad().to_degrees(),
        dynamic_pressure_psf: e.dynamic_pressure_psf,
        phase: phase.0,
        crossrange_ft: space.map(|_| y[Y]),
    }
}
