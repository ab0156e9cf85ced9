//! The result of a run: the Solution rows, the critical events, the phase weight/mass summary
//! (manual Figure 12), the derived constants (the workbook's white cells), the off-line Coriolis
//! corrections and warnings (model §12, architecture.md "Flight").

use super::event::Event;
use crate::deck::{EventMode, Warning};
use crate::physics::coriolis::CoriolisCorrections;
use crate::physics::coriolis_online::{CoriolisPerturbation, OnlineCoriolis};
use crate::physics::wind::ResolvedWind;
use serde::Serialize;

/// One row of the Solution sheet: the state vector and what acts on it at one TALO (M3.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct SolutionRow {
    /// Time after lift-off (from the start of the first phase), s.
    pub talo_s: f64,
    /// Phase number 1..=13.
    pub phase: u8,
    /// Vertical velocity Vz, ft/s.
    pub vz_fps: f64,
    /// Inertial horizontal velocity Vx, ft/s.
    pub vx_fps: f64,
    /// Air-relative horizontal velocity Vx − W, ft/s.
    pub vxr_fps: f64,
    /// Range x, ft.
    pub range_ft: f64,
    /// Mass, slug.
    pub mass_slug: f64,
    /// Altitude h, ft MSL.
    pub altitude_ft: f64,
    /// Physical wind of the flown component, ft/s.
    pub wind_physical_fps: f64,
    /// Finite-inertia wind factor F(σ) (1 on descent), model §8.
    pub wind_factor: f64,
    /// Simulated wind F·W, ft/s.
    pub wind_simulated_fps: f64,
    /// Flight path angle γ above horizontal, deg (air-relative).
    pub flight_path_deg: f64,
    /// Acceleration along the flight path dV/dt, ft/s².
    pub acceleration_fps2: f64,
    /// Thrust at altitude, lbf.
    pub thrust_lbf: f64,
    /// Drag (body plus chutes), lbf.
    pub drag_lbf: f64,
    /// Air-relative speed V, ft/s.
    pub velocity_fps: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure q = ½ρV², lbf/ft².
    pub dynamic_pressure_psf: f64,
    /// To the right of the trajectory plane, ft: the three-dimensional model's (model §13);
    /// `None` in the planar model, whose rows leave these columns out.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crossrange_ft: Option<f64>,
    /// Velocity to the right of the plane, ft/s (three-dimensional model).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vy_fps: Option<f64>,
    /// East of the launcher, ft (three-dimensional model).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub east_ft: Option<f64>,
    /// North of the launcher, ft (three-dimensional model).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub north_ft: Option<f64>,
    /// Above the launcher, ft (three-dimensional model).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub up_ft: Option<f64>,
}

/// One column of the Solution sheet (manual §3.2): the state vector elements, the wind, and the
/// quantities the user checks the phases by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// Time after lift-off.
    Talo,
    /// Phase number 1..=13.
    Phase,
    /// Vertical velocity.
    Vz,
    /// Inertial horizontal velocity.
    VxInertial,
    /// Air-relative horizontal velocity.
    VxRelative,
    /// Range.
    Range,
    /// Mass.
    Mass,
    /// Altitude MSL.
    Altitude,
    /// Physical wind of the flown component.
    WindPhysical,
    /// Finite-inertia wind correction factor F (model §8).
    WindFactor,
    /// Simulated wind F·W.
    WindSimulated,
    /// Flight path angle.
    FlightPath,
    /// Acceleration along the path.
    Acceleration,
    /// Thrust at altitude.
    Thrust,
    /// Drag, body plus chutes.
    Drag,
    /// Air-relative speed.
    Velocity,
    /// Mach number.
    Mach,
    /// Dynamic pressure.
    DynamicPressure,
    /// Crossrange (three-dimensional model).
    Crossrange,
    /// Crossrange velocity (three-dimensional model).
    Vy,
    /// East of the launcher (three-dimensional model).
    East,
    /// North of the launcher (three-dimensional model).
    North,
    /// Above the launcher (three-dimensional model).
    Up,
}

/// The columns a three-dimensional flight's Solution adds after SKYAERO's (model §13).
pub const SPACE_COLUMNS: [Quantity; 5] = [
    Quantity::Crossrange,
    Quantity::Vy,
    Quantity::East,
    Quantity::North,
    Quantity::Up,
];

/// The Solution sheet's columns, in SKYAERO's order (manual §3.2).
pub const SOLUTION_COLUMNS: [Quantity; 18] = [
    Quantity::Talo,
    Quantity::Phase,
    Quantity::Vz,
    Quantity::VxInertial,
    Quantity::VxRelative,
    Quantity::Range,
    Quantity::Mass,
    Quantity::Altitude,
    Quantity::WindPhysical,
    Quantity::WindFactor,
    Quantity::WindSimulated,
    Quantity::FlightPath,
    Quantity::Acceleration,
    Quantity::Thrust,
    Quantity::Drag,
    Quantity::Velocity,
    Quantity::Mach,
    Quantity::DynamicPressure,
];

impl Quantity {
    /// The stable snake-case name: the `SolutionRow` field, the CSV and JSON column.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Talo => "talo_s",
            Quantity::Phase => "phase",
            Quantity::Vz => "vz_fps",
            Quantity::VxInertial => "vx_fps",
            Quantity::VxRelative => "vxr_fps",
            Quantity::Range => "range_ft",
            Quantity::Mass => "mass_slug",
            Quantity::Altitude => "altitude_ft",
            Quantity::WindPhysical => "wind_physical_fps",
            Quantity::WindFactor => "wind_factor",
            Quantity::WindSimulated => "wind_simulated_fps",
            Quantity::FlightPath => "flight_path_deg",
            Quantity::Acceleration => "acceleration_fps2",
            Quantity::Thrust => "thrust_lbf",
            Quantity::Drag => "drag_lbf",
            Quantity::Velocity => "velocity_fps",
            Quantity::Mach => "mach",
            Quantity::DynamicPressure => "dynamic_pressure_psf",
            Quantity::Crossrange => "crossrange_ft",
            Quantity::Vy => "vy_fps",
            Quantity::East => "east_ft",
            Quantity::North => "north_ft",
            Quantity::Up => "up_ft",
        }
    }

    /// The quantity's value in a Solution row.
    pub fn value(self, row: &SolutionRow) -> f64 {
        match self {
            Quantity::Talo => row.talo_s,
            Quantity::Phase => f64::from(row.phase),
            Quantity::Vz => row.vz_fps,
            Quantity::VxInertial => row.vx_fps,
            Quantity::VxRelative => row.vxr_fps,
            Quantity::Range => row.range_ft,
            Quantity::Mass => row.mass_slug,
            Quantity::Altitude => row.altitude_ft,
            Quantity::WindPhysical => row.wind_physical_fps,
            Quantity::WindFactor => row.wind_factor,
            Quantity::WindSimulated => row.wind_simulated_fps,
            Quantity::FlightPath => row.flight_path_deg,
            Quantity::Acceleration => row.acceleration_fps2,
            Quantity::Thrust => row.thrust_lbf,
            Quantity::Drag => row.drag_lbf,
            Quantity::Velocity => row.velocity_fps,
            Quantity::Mach => row.mach,
            Quantity::DynamicPressure => row.dynamic_pressure_psf,
            Quantity::Crossrange => row.crossrange_ft.unwrap_or(0.0),
            Quantity::Vy => row.vy_fps.unwrap_or(0.0),
            Quantity::East => row.east_ft.unwrap_or(f64::NAN),
            Quantity::North => row.north_ft.unwrap_or(f64::NAN),
            Quantity::Up => row.up_ft.unwrap_or(f64::NAN),
        }
    }
}

/// A critical event: its name and the flight's state at that moment.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct CriticalEvent {
    /// Which event; serialised as its stable name: `liftoff`, `launcher_exit`, `ignition_N`,
    /// `burnout_N`, `separation_N`, `pre_ignition_chute`, `apogee`, `drogue_deploy`,
    /// `main_deploy`, `max_q`, `max_mach` (both lift-off to apogee), `max_q_descent`,
    /// `max_mach_descent` (only when the descent exceeds the ascent's), `impact`.
    pub event: Event,
    /// TALO, s.
    pub time_s: f64,
    /// Altitude, ft MSL.
    pub altitude_ft: f64,
    /// Range, ft.
    pub range_ft: f64,
    /// Air-relative speed, ft/s.
    pub velocity_fps: f64,
    /// Mach number.
    pub mach: f64,
    /// Flight path angle, deg.
    pub flight_path_deg: f64,
    /// Dynamic pressure, lbf/ft².
    pub dynamic_pressure_psf: f64,
    /// Phase in which the event happened.
    pub phase: u8,
    /// Crossrange, ft, to the right of the plane: the three-dimensional model's (model §13).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crossrange_ft: Option<f64>,
}

/// One row of Figure 12 plus when the phase was actually flown.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct PhaseSummary {
    /// Phase number 1..=13.
    pub number: u8,
    /// Phase name (Figure 12).
    pub name: &'static str,
    /// Whether the phase table enables it.
    pub enabled: bool,
    /// Actual TALO at which the phase started; `None` if it was not flown.
    pub start_s: Option<f64>,
    /// Actual TALO at which it ended.
    pub end_s: Option<f64>,
    /// Figure 12: initial weight, lb (`None` is the workbook's #N/A).
    pub initial_weight_lb: Option<f64>,
    /// Figure 12: initial mass, slug.
    pub initial_mass_slug: Option<f64>,
    /// Figure 12: final weight, lb.
    pub final_weight_lb: Option<f64>,
}

/// The computed (white) cells of the Input sheet.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Derived {
    /// Sea-level temperature T0 of the adapted troposphere, °R.
    pub sea_level_temperature_r: f64,
    /// Tropopause altitude, ft.
    pub tropopause_altitude_ft: f64,
    /// Tropopause temperature, °R.
    pub tropopause_temperature_r: f64,
    /// Tropopause pressure, lbf/ft².
    pub tropopause_pressure_psf: f64,
    /// Sea-level density, slug/ft³.
    pub sea_level_density_slug_ft3: f64,
    /// g at the launch site, ft/s² (sea-level Potsdam value, as the workbook prints it).
    pub launch_site_g_fps2: f64,
    /// Launch site Earth radius, ft.
    pub launch_site_earth_radius_ft: f64,
    /// Pitch/yaw wave number λ, rad/ft.
    pub pitch_yaw_wavenumber_rad_per_ft: f64,
    /// Simulation launcher length flown, ft.
    pub simulation_launcher_length_ft: f64,
}

impl Derived {
    /// Every white cell with its stable key (the JSON `derived` names and `Deck::cached` keys).
    pub fn entries(&self) -> [(&'static str, f64); 9] {
        [
            ("sea_level_temperature_r", self.sea_level_temperature_r),
            ("tropopause_altitude_ft", self.tropopause_altitude_ft),
            ("tropopause_temperature_r", self.tropopause_temperature_r),
            ("tropopause_pressure_psf", self.tropopause_pressure_psf),
            (
                "sea_level_density_slug_ft3",
                self.sea_level_density_slug_ft3,
            ),
            ("launch_site_g_fps2", self.launch_site_g_fps2),
            (
                "launch_site_earth_radius_ft",
                self.launch_site_earth_radius_ft,
            ),
            (
                "pitch_yaw_wavenumber_rad_per_ft",
                self.pitch_yaw_wavenumber_rad_per_ft,
            ),
            (
                "simulation_launcher_length_ft",
                self.simulation_launcher_length_ft,
            ),
        ]
    }
}

/// Per-stage computed cells: total impulse and vacuum Isp under the thrust table (Figure 10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct StageDerived {
    /// Stage number 1..=3.
    pub stage: usize,
    /// Total vacuum impulse, lbf·s (0 without a motor).
    pub total_impulse_lbf_s: f64,
    /// Vacuum Isp, s (0 without a motor).
    pub vacuum_isp_s: f64,
    /// Burn time: last thrust table time, s.
    pub burn_time_s: f64,
}

/// Apogee or impact in brief.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct EventPoint {
    /// TALO, s.
    pub time_s: f64,
    /// Altitude, ft MSL.
    pub altitude_ft: f64,
    /// Range, ft.
    pub range_ft: f64,
    /// Air-relative speed, ft/s.
    pub velocity_fps: f64,
    /// Crossrange, ft, to the right of the plane: the three-dimensional model's (model §13).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crossrange_ft: Option<f64>,
}

/// Everything one run produces.
///
/// ```
/// use skyaero::flight::Event;
/// let deck = skyaero::example::manual_single_stage();
/// let run = deck.prepare().unwrap().fly(skyaero::Fidelity::Full).unwrap();
/// let flight = run.primary();
/// let burnout = flight.find(Event::Burnout(1)).expect("the motor burns out");
/// assert_eq!(burnout.event.name(), "burnout_1");
/// assert!(flight.apogee.time_s > burnout.time_s);
/// assert_eq!(flight.event("impact").unwrap().time_s, flight.impact.time_s);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Flight {
    /// How events were timed.
    pub event_mode: EventMode,
    /// The Solution rows, at the print interval and at every event.
    pub rows: Vec<SolutionRow>,
    /// Critical events in time order (max q and max Mach where they fall).
    pub events: Vec<CriticalEvent>,
    /// Figure 12 and the flown phase times.
    pub phases: Vec<PhaseSummary>,
    /// The white cells.
    pub derived: Derived,
    /// Per-stage computed cells.
    pub stages: Vec<StageDerived>,
    /// The resolved wind table (Figure 3a).
    pub wind_table: Vec<ResolvedWind>,
    /// Apogee.
    pub apogee: EventPoint,
    /// Impact.
    pub impact: EventPoint,
    /// Off-line Coriolis corrections for this apogee and impact (model §10).
    pub coriolis: CoriolisCorrections,
    /// The on-line Coriolis correction of the impact point, integrated along this flight with
    /// drag acting on the perturbation (`physics::coriolis_online`).
    pub coriolis_online: OnlineCoriolis,
    /// Everything the user should know about the run.
    pub warnings: Vec<Warning>,
    /// The state of every separation, where the dropped stage's own flight starts
    /// (`Run::boosters`); not part of the summaries.
    #[serde(skip)]
    pub separations: Vec<Separation>,
}

/// A stage dropped in flight: when, the state of the flight then and the weight it dropped.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Separation {
    /// The stage dropped, 1-based.
    pub stage: u8,
    /// TALO, s.
    pub time_s: f64,
    /// Altitude h (ft MSL), vertical velocity Vz (ft/s), range x (ft), inertial horizontal
    /// velocity Vx (ft/s), crossrange y (ft) and Vy (ft/s) at separation (the last two zero in
    /// the planar model).
    pub state: super::model::State,
    /// The weight dropped: the stack's weight then less the stack that flies on, lb (the
    /// stage's structure, its payload and any propellant left).
    pub weight_lb: f64,
    /// The on-line Coriolis perturbation carried to separation.
    pub coriolis: CoriolisPerturbation,
}

impl Flight {
    /// The first event with this stable name (`"burnout_1"`), if it happened.
    pub fn event(&self, name: &str) -> Option<&CriticalEvent> {
        self.events.iter().find(|e| e.event.name() == name)
    }

    /// The first event of this kind, if it happened.
    pub fn find(&self, which: Event) -> Option<&CriticalEvent> {
        self.events.iter().find(|e| e.event == which)
    }
}
