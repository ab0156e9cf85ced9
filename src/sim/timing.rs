//! When things happen inside a step: the one place where the precise engine and SKYAERO's VBA
//! differ (model §7, S9–S10). Both fly the same equations with the same RK4; the VBA times every
//! event to the end of the step that crosses it, estimates apogee and impact from the rows
//! around them with the slides' formulas, and flies a chute phase at its own step throughout.
//! The precise engine locates each crossing inside the step, lands steps on the kinks of the
//! right-hand side it knows of (a segment's end, the thrust table's points, the back-pressure
//! cut-off, lift-off) and, on
//! the fast path, sizes steps by the dynamics.

use super::events::Recorder;
use super::flight::CriticalEvent;
use super::model::{Config, Model, State, H, VX, VY, VZ, X, Y};
use super::step::{Segment, Step};
use super::Event;

/// How events are timed (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum EventTiming {
    /// Located inside the step; steps land on the kinks the engine knows of.
    Precise,
    /// At the end of the step, as SKYAERO's VBA does.
    VbaCompatible,
}

impl EventTiming {
    /// The timing of a run in VBA-compatible mode or not.
    pub fn of(vba_compatible: bool) -> EventTiming {
        if vba_compatible {
            EventTiming::VbaCompatible
        } else {
            EventTiming::Precise
        }
    }

    /// Where the step that reaches a segment's end `t_end` ends, given where the time grid
    /// puts it (`on_grid`): precise mode shortens it to land on the end; the VBA's grid runs on.
    #[inline]
    pub fn segment_end(self, on_grid: f64, t_end: f64) -> f64 {
        match self {
            EventTiming::Precise => t_end,
            EventTiming::VbaCompatible => on_grid,
        }
    }

    /// Whether segments of powered flight end on the thrust table's points, where the thrust
    /// has kinks that would cost RK4 its order.
    pub fn lands_on_thrust_points(self) -> bool {
        self == EventTiming::Precise
    }

    /// Whether the fast path may size steps by the dynamics (chute and coast steps, kink
    /// splits); the VBA's fixed steps are part of what it reproduces.
    pub fn adapts_steps(self) -> bool {
        self == EventTiming::Precise
    }

    /// Until when a phase starting at `t` flies its own step rather than the general one. A
    /// chute phase (`chute`) in precise mode does so for the inflation `window` (s) only,
    /// while the canopy opens and the drag changes fast; the VBA flies the chute step
    /// throughout; other phases have one step.
    pub fn fine_step_until(self, chute: bool, t: f64, window: f64, end: f64) -> f64 {
        if self == EventTiming::Precise && chute && window > 0.0 {
            (t + window).min(end)
        } else {
            end
        }
    }

    /// Whether lift-off stops the step, so that RK4 never straddles the rail's "sits until
    /// thrust > weight" kink; the VBA records it at the end of the step and flies on.
    pub fn stops_at_liftoff(self) -> bool {
        self == EventTiming::Precise
    }

    /// Where, as τ from the step's start, an event crossed inside a step of `h` s lands:
    /// where `locate` finds it, or at the step's end.
    #[inline]
    pub fn lands_at(self, h: f64, locate: impl FnOnce() -> f64) -> f64 {
        match self {
            EventTiming::Precise => locate(),
            EventTiming::VbaCompatible => h,
        }
    }

    /// The time and state a run stopped by an event τ into step `s` goes on from.
    #[inline]
    pub fn landing(self, seg: &Segment, s: &Step, tau: f64) -> (f64, State) {
        match self {
            EventTiming::Precise => (s.t + tau, s.at(seg, tau)),
            EventTiming::VbaCompatible => (s.t_next, s.y1),
        }
    }

    /// Record the apogee of step `s`, in which Vz changes sign, unless it lies beyond the
    /// step's first stop (at τ = `stop_tau`).
    pub fn record_apogee(self, rec: &mut Recorder, seg: &Segment, s: &Step, stop_tau: f64) {
        let (model, cfg) = (seg.model, &seg.cfg);
        match self {
            EventTiming::VbaCompatible => rec.offer_apogee(apogee_estimate(model, cfg, s.t, &s.y0)),
            EventTiming::Precise => {
                let tau = s.locate(seg, |y| -y[VZ], -s.y0[VZ], -s.y1[VZ]);
                if tau <= stop_tau {
                    rec.apogee(model, cfg, s.t + tau, &s.at(seg, tau));
                }
            }
        }
    }

    /// The impact event at (t, y), reached from `before` at the step's start. The VBA takes the
    /// step's end as the impact time, the desired impact altitude as its altitude and the mean
    /// of the two rows around it as its range, R = ½(R_j + R_j+1) (S10).
    pub fn impact(
        self,
        rec: &Recorder,
        model: &Model,
        cfg: &Config,
        (t, y): (f64, &State),
        before: &State,
    ) -> CriticalEvent {
        let mut ev = rec.snapshot(Event::Impact, model, cfg, t, y);
        if self == EventTiming::VbaCompatible {
            ev.range_ft = 0.5 * (before[X] + y[X]);
            ev.crossrange_ft = ev.crossrange_ft.map(|_| 0.5 * (before[Y] + y[Y]));
            ev.altitude_ft = model.ground_altitude_ft;
        }
        ev
    }
}

/// SKYAERO's apogee estimate from the last row before Vz changes sign (S9):
/// dt = Vz_i/g, H = H_i + Vz_i²/(2g), and γ advanced by dγ/dt = −g·cos γ / V (S10).
fn apogee_estimate(model: &Model, cfg: &Config, t: f64, y: &State) -> CriticalEvent {
    let e = model.evaluate(cfg, t, y);
    let g = e.gravity_fps2;
    let vz = y[VZ];
    let dt = vz / g;
    let altitude = y[H] + vz * vz / (2.0 * g);
    let gamma_rate = if e.velocity_fps > 0.0 {
        -g * e.cos_gamma / e.velocity_fps
    } else {
        0.0
    };
    let air = model.atmosphere.at(altitude);
    let v = e.vxr_fps.abs();
    CriticalEvent {
        event: Event::Apogee,
        time_s: t + dt,
        altitude_ft: altitude,
        range_ft: y[X] + y[VX] * dt,
        velocity_fps: v,
        mach: v / air.speed_of_sound_fps,
        flight_path_deg: (e.flight_path_rad() + gamma_rate * dt).to_degrees(),
        dynamic_pressure_psf: 0.5 * air.density_slug_ft3 * v * v,
        phase: cfg.phase.0,
        crossrange_ft: model.is_space().then(|| y[Y] + y[VY] * dt),
    }
}
