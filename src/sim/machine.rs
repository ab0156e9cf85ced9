//! The flight in progress: the state the phase/event machine (`engine`), the stepper
//! (`segment`) and the stop conditions (`stop`) share, each adding its own methods.

use super::events::Recorder;
use super::fast::FlyMode;
use super::model::{Config, Eval, Model, State, VX, VZ};
use super::prepare::Prepared;
use super::timing::EventTiming;
use crate::deck::{Deck, DeployTrigger};
use crate::physics::coriolis_online::{CoriolisPerturbation, NominalSample};

/// The nominal flight at (t, y) as the on-line Coriolis perturbation needs it.
pub(super) fn nominal(t: f64, y: &State, e: &Eval, on_rail: bool) -> NominalSample {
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

/// The adaptive triggers of the later chute phases: (index in the enabled list, trigger).
pub(super) type Triggers = [(usize, DeployTrigger)];

/// The mutable state of one run.
pub(super) struct Sim<'p> {
    pub p: &'p Prepared,
    pub deck: &'p Deck,
    pub model: &'p Model,
    pub mode: &'p FlyMode,
    /// When events happen inside a step: precisely, or as SKYAERO's VBA times them.
    pub timing: EventTiming,
    pub rec: Recorder,
    pub cfg: Config,
    /// The on-line Coriolis perturbation carried with the flight.
    pub coriolis: CoriolisPerturbation,
    pub t: f64,
    pub y: State,
    /// The evaluation at the end of the last segment, for the next one to start from.
    pub memo: Option<Memo>,
}

/// An evaluation of the equations of motion and where it was made.
#[derive(Clone, Copy)]
pub(super) struct Memo {
    pub cfg: Config,
    pub t: f64,
    pub y: State,
    pub e: Eval,
}
