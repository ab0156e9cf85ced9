//! The deck: the typed, validated input of one SKYAERO run (model §12), in SKYAERO's English
//! units. A deck is plain data — cheap to clone and vary for batch and dispersion runs — and
//! (de)serialises to JSON and TOML. Where each value came from (the workbook cell) is kept
//! beside it, in a [`Provenance`], so validation errors can point the user at `Input!C12`
//! without the deck carrying the strings.

pub mod boundary_layer;
mod phase;
mod provenance;
mod validate;
mod warning;

pub use phase::{PhaseId, PhaseKind, StepKind, PHASE_COUNT, PHASE_NAMES};
pub use provenance::Provenance;
pub use validate::{DeckError, Issue};
pub use warning::{Acknowledged, Acknowledgement, ReportedWarning, Warning, WarningCode};

use serde::{Deserialize, Serialize};

/// One complete run. Field groups follow the workbook's input tables (model §12).
///
/// A deck is plain data: vary a copy and prepare it again.
///
/// ```
/// let mut deck = skyaero::example::manual_single_stage();
/// deck.initial.quadrant_elevation_deg = 80.0;
/// let prepared = deck.prepare().expect("a valid deck");
/// assert_eq!(prepared.deck().initial.quadrant_elevation_deg, 80.0);
/// let json = deck.to_json();
/// assert_eq!(skyaero::Deck::from_json(&json).unwrap(), deck);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Deck {
    /// Free text naming the run (the workbook file or rocket).
    #[serde(default)]
    pub title: String,
    /// Launch site and atmosphere (manual Figure 2, Figure 5).
    pub site: Site,
    /// Initial and final conditions (manual Figure 5).
    pub initial: InitialConditions,
    /// The thirteen phases: enabled flag and duration (manual Figure 6).
    pub phases: Vec<PhaseSetting>,
    /// Integration time steps (manual Figure 7).
    #[serde(default)]
    pub steps: TimeSteps,
    /// Parachutes (manual Figure 8).
    #[serde(default)]
    pub chutes: Parachutes,
    /// Stages 1..=3, bottom first (manual Figures 9–10).
    pub stages: Vec<Stage>,
    /// Wind profile and which component to fly (manual Figure 3).
    #[serde(default)]
    pub wind: Wind,
    /// Engine options that SKYAERO does not have as cells.
    #[serde(default)]
    pub options: Options,
    /// Warning codes the user has looked at and accepts, each with the reason: reports mark
    /// those warnings acknowledged and a terminal shows them as one line.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub acknowledged_warnings: Vec<Acknowledgement>,
}

/// Launch site inputs (model §3, §4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Site {
    /// Launch site temperature, °F, measured about 6 ft above ground (manual Figure 2).
    pub launch_temperature_f: f64,
    /// Geodetic latitude, degrees north.
    pub latitude_deg: f64,
    /// Longitude of the launcher, degrees east (WGS-84); only the map outputs use it, so it
    /// may be left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub longitude_deg: Option<f64>,
}

/// Initial and final conditions (manual Figure 5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialConditions {
    /// Initial altitude, ft MSL: the launch site, or the drop altitude of an air launch.
    pub altitude_ft: f64,
    /// Initial range, ft.
    #[serde(default)]
    pub range_ft: f64,
    /// Initial inertial horizontal velocity, ft/s (aircraft speed for an air launch).
    #[serde(default)]
    pub vx_fps: f64,
    /// Initial vertical velocity, ft/s.
    #[serde(default)]
    pub vz_fps: f64,
    /// Launcher quadrant elevation QE, degrees above horizontal.
    pub quadrant_elevation_deg: f64,
    /// Physical launcher (rail) length, ft; about 0.25 ft for air and balloon launches (M3.4).
    pub physical_launcher_length_ft: f64,
    /// Initial pitch/yaw wavelength, ft; λ = 2π / wavelength (model §8).
    pub yaw_wavelength_ft: f64,
    /// Desired impact altitude, ft MSL: the ground at the impact point.
    pub impact_altitude_ft: f64,
    /// Desired trajectory azimuth, degrees clockwise from north.
    #[serde(default)]
    pub azimuth_deg: f64,
    /// A given simulation launcher length, ft, overriding the exact Φ(λL)/λ (model §8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulation_launcher_length_ft: Option<f64>,
    /// The Simulation Launcher Length the workbook carries as a computed (white) cell: what
    /// SKYAERO's VBA flies, so VBA-compatible mode flies it too (model §8); `run` computes its
    /// own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workbook_launcher_length_ft: Option<f64>,
}

/// One row of the phase table (manual Figure 6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseSetting {
    /// TRUE/FALSE in the workbook.
    pub enabled: bool,
    /// Duration, s. The launcher phase ends by launcher exit and counts 0 towards the schedule;
    /// the last enabled phase runs until impact whatever its duration (model §7).
    pub duration_s: f64,
}

/// Integration time steps per phase type (manual Figure 7, model §2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSteps {
    /// General step, s (launcher, powered and coasting phases).
    pub general_s: f64,
    /// Step for the pre-ignition chute and drogue phases, s.
    pub drogue_s: f64,
    /// Step for the main-chute phase, s.
    pub main_s: f64,
}

impl Default for TimeSteps {
    fn default() -> Self {
        TimeSteps {
            general_s: 0.05,
            drogue_s: 0.001,
            main_s: 0.001,
        }
    }
}

/// One parachute: diameter, drag coefficient and an optional deployment time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Chute {
    /// Nominal diameter D, ft; S = πD²/4.
    pub diameter_ft: f64,
    /// Drag coefficient on S.
    pub cd: f64,
    /// Deployment time, s TALO (DT_MC, DT_DC, Dt1); `None` is the workbook's FALSE: the chute
    /// opens when its phase starts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deploy_time_s: Option<f64>,
}

impl Chute {
    /// Full reference area S = πD²/4, ft² (model §6, ✔ 78.5398 ft² for D = 10 ft).
    pub fn area_ft2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_ft * self.diameter_ft / 4.0
    }
}

/// When a modern dual-deploy recovery opens a chute; SKYAERO itself only has times (model §7).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case", tag = "at")]
pub enum DeployTrigger {
    /// Where the phase table (or a deployment time) puts it.
    #[default]
    Schedule,
    /// At apogee.
    Apogee,
    /// On descent, when the altitude above the impact altitude falls to `altitude_agl_ft`.
    DescentAltitude {
        /// Trigger altitude above the desired impact altitude, ft.
        altitude_agl_ft: f64,
    },
}

/// The three parachutes and their shared inflation time constant (manual Figure 8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parachutes {
    /// Main chute (D_MC, DT_MC).
    pub main: Chute,
    /// Drogue chute (D_DC, DT_DC).
    pub drogue: Chute,
    /// Pre-ignition (stabilisation) chute for air and balloon launches (D_D, Dt1).
    pub pre_ignition: Chute,
    /// Inflation time constant τ, s: S(t) = S_full·(1 − exp(−(t − t_deploy)/τ)).
    pub inflation_time_constant_s: f64,
    /// Drogue trigger beyond SKYAERO's times.
    #[serde(default)]
    pub drogue_trigger: DeployTrigger,
    /// Main trigger beyond SKYAERO's times.
    #[serde(default)]
    pub main_trigger: DeployTrigger,
    /// Seconds after the drogue's trigger (apogee or a descent altitude) fires that the drogue
    /// opens, as a recovery timer counts them; none or 0 opens it at the trigger (model §7).
    /// A scheduled drogue's delay is its deployment time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drogue_trigger_delay_s: Option<f64>,
    /// Seconds after the main's trigger fires that the main opens (as the drogue's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub main_trigger_delay_s: Option<f64>,
}

impl Default for Parachutes {
    fn default() -> Self {
        Parachutes {
            main: Chute {
                diameter_ft: 10.0,
                cd: 0.89,
                deploy_time_s: None,
            },
            drogue: Chute {
                diameter_ft: 3.0,
                cd: 0.87,
                deploy_time_s: None,
            },
            pre_ignition: Chute {
                diameter_ft: 3.5,
                cd: 1.0,
                deploy_time_s: None,
            },
            inflation_time_constant_s: 2.0,
            drogue_trigger: DeployTrigger::Schedule,
            main_trigger: DeployTrigger::Schedule,
            drogue_trigger_delay_s: None,
            main_trigger_delay_s: None,
        }
    }
}

/// One point of a thrust table: time from ignition and thrust as input (sea level or vacuum).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrustPoint {
    /// Time from ignition, s.
    pub time_s: f64,
    /// Thrust, lbf, sea-level or vacuum as the stage's flag says.
    pub thrust_lbf: f64,
}

/// One point of a drag table (manual Figure 10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragPoint {
    /// Mach number.
    pub mach: f64,
    /// Power-on drag coefficient.
    pub cd_power_on: f64,
    /// Base pressure coefficient; Cd_off = Cd_on + Cp_base·A_e/S_ref (model §6).
    #[serde(default)]
    pub cp_base: f64,
}

/// One stage: weights, motor and drag (manual Figures 9–10, model §5–§6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stage {
    /// Propellant weight W_p, lb (0 for a dart).
    pub propellant_weight_lb: f64,
    /// Structure weight W_s, lb.
    pub structure_weight_lb: f64,
    /// Payload weight attached to the stage W_PL, lb.
    #[serde(default)]
    pub payload_weight_lb: f64,
    /// Motor name, as text in the workbook.
    #[serde(default)]
    pub motor_name: String,
    /// "Is the Input Vacuum Thrust?": false means sea-level thrust, Tvac = T_SL + p0·A_e.
    #[serde(default)]
    pub thrust_is_vacuum: bool,
    /// Nozzle exit area A_e, ft².
    #[serde(default)]
    pub nozzle_exit_area_ft2: f64,
    /// Thrust table, time from ignition; empty for a stage with no motor.
    #[serde(default)]
    pub thrust: Vec<ThrustPoint>,
    /// Drag table, power-on Cd and Cp_base vs Mach.
    pub drag: Vec<DragPoint>,
    /// Reference area S_ref, ft².
    pub reference_area_ft2: f64,
}

impl Stage {
    /// Gross weight W_p + W_s + W_PL, lb.
    pub fn gross_weight_lb(&self) -> f64 {
        self.propellant_weight_lb + self.structure_weight_lb + self.payload_weight_lb
    }

    /// True when the stage has a motor (a thrust table with some thrust).
    pub fn has_motor(&self) -> bool {
        self.thrust.iter().any(|p| p.thrust_lbf > 0.0)
    }
}

/// One row of the wind input (manual Figure 3b): components as WIND CALCULATOR writes them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindPoint {
    /// Altitude above ground (the desired impact altitude), ft.
    pub altitude_agl_ft: f64,
    /// Wind velocity towards north, ft/s (negative: blowing towards south).
    pub north_fps: f64,
    /// Wind velocity towards east, ft/s.
    pub east_fps: f64,
}

/// Which wind component a run flies (manual Figure 3a: TRUE, FALSE, none).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum WindComponent {
    /// TRUE: the in-plane component, positive blowing downrange along the azimuth.
    InPlane,
    /// FALSE: the cross-plane component, positive blowing to the right of the trajectory
    /// plane, flown in the plane as SKYAERO does; the resulting range is the cross displacement.
    CrossPlane,
    /// none: no wind.
    #[default]
    None,
    /// both: the in-plane and the cross-plane runs, combined into one impact point (model §9;
    /// `Prepared::fly`). A single engine run of such a deck flies the in-plane component, the
    /// first of the pair.
    Both,
}

impl WindComponent {
    /// The name the JSON and the summaries use (`in_plane`, `cross_plane`, `none`, `both`).
    pub fn name(self) -> &'static str {
        match self {
            WindComponent::InPlane => "in_plane",
            WindComponent::CrossPlane => "cross_plane",
            WindComponent::None => "none",
            WindComponent::Both => "both",
        }
    }
}

/// The wind input (model §9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Wind {
    /// Which component to fly.
    #[serde(default)]
    pub component: WindComponent,
    /// The profile, sorted by altitude.
    #[serde(default)]
    pub profile: Vec<WindPoint>,
}

/// Which atmosphere the engine flies (model §4): a user option, so it lives with the deck.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AtmosphereModel {
    /// SKYAERO two-layer model to 20 km geopotential, then the 1976 standard's layers and upper
    /// atmosphere, continuous at every junction: what a 100–500 km apogee needs.
    #[default]
    Extended,
    /// SKYAERO's troposphere and isothermal stratosphere at every altitude, as the VBA computes.
    TwoLayer,
    /// The U.S. Standard Atmosphere 1976 to 1000 km, for comparisons with other tools.
    Us76,
}

/// How events are timed (model §7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum EventMode {
    /// Organic events exactly on their times, adaptive events root-found inside the step.
    #[default]
    Precise,
    /// SKYAERO's own: events at the end of the step, the slides' apogee and impact estimates,
    /// the table's time steps throughout, the pure two-layer atmosphere.
    VbaCompatible,
}

/// Which equations of motion fly the deck (model §13).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum FlightModel {
    /// SKYAERO's: a point mass in the trajectory plane, one wind component per run, the runs
    /// superposed and Coriolis a perturbation about the planar flight.
    #[default]
    #[serde(rename = "planar")]
    Planar,
    /// A point mass in three dimensions: the whole wind vector at once, and the Earth's
    /// rotation (−2Ω×v and the centrifugal term) in the equations.
    #[serde(rename = "3d")]
    ThreeD,
}

impl FlightModel {
    /// True for the default planar model (a deck written out leaves it implied).
    pub fn is_planar(&self) -> bool {
        *self == FlightModel::Planar
    }

    /// The name a deck file and `--model` use.
    pub fn name(self) -> &'static str {
        match self {
            FlightModel::Planar => "planar",
            FlightModel::ThreeD => "3d",
        }
    }
}

/// Engine options beyond SKYAERO's cells.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Options {
    /// Atmosphere model (model §4); the default extends the two-layer model with US76.
    #[serde(default)]
    pub atmosphere: AtmosphereModel,
    /// Event timing.
    #[serde(default)]
    pub event_mode: EventMode,
    /// Solution rows are printed at this TALO interval, s (event rows always); 0 prints every step.
    #[serde(default = "default_print_interval")]
    pub print_interval_s: f64,
    /// The simulation stops with an error past this TALO, s, so no deck can run forever.
    #[serde(default = "default_max_time")]
    pub max_time_s: f64,
    /// In precise mode, return to the general step this many inflation time constants after a
    /// chute opens (model §2); 0 keeps the chute step throughout, as VBA does.
    #[serde(default = "default_fine_window")]
    pub chute_fine_step_time_constants: f64,
    /// A chute opening at a dynamic pressure above this, lbf/ft², is warned about;
    /// state the chute's rated opening load here.
    #[serde(default = "default_opening_limit")]
    pub chute_opening_limit_psf: f64,
    /// The equations of motion (model §13): `"planar"` (the default) or `"3d"`, from a deck
    /// file, the Input sheet's Flight Model cell, or `run --model`.
    #[serde(default, skip_serializing_if = "FlightModel::is_planar")]
    pub model: FlightModel,
}

fn default_print_interval() -> f64 {
    0.1
}
fn default_max_time() -> f64 {
    100_000.0
}
fn default_fine_window() -> f64 {
    0.25
}
/// 100 lbf/ft² (4.8 kPa): about 290 ft/s at sea level, beyond what sport and most sounding
/// rocket recovery chutes are rated to open at.
fn default_opening_limit() -> f64 {
    100.0
}

impl Default for Options {
    fn default() -> Self {
        Options {
            atmosphere: AtmosphereModel::default(),
            event_mode: EventMode::default(),
            print_interval_s: default_print_interval(),
            max_time_s: default_max_time(),
            chute_fine_step_time_constants: default_fine_window(),
            chute_opening_limit_psf: default_opening_limit(),
            model: FlightModel::default(),
        }
    }
}

impl Deck {
    /// The setting of one phase.
    pub fn phase(&self, id: PhaseId) -> PhaseSetting {
        self.phases
            .get(id.index())
            .copied()
            .unwrap_or(PhaseSetting {
                enabled: false,
                duration_s: 0.0,
            })
    }

    /// The stage with 1-based number `n`, if the deck has it.
    pub fn stage(&self, n: usize) -> Option<&Stage> {
        n.checked_sub(1).and_then(|i| self.stages.get(i))
    }

    /// Pitch/yaw wave number λ = 2π / wavelength, rad/ft (model §8, ✔ 0.0180 for 350 ft).
    pub fn wavenumber_rad_per_ft(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.initial.yaw_wavelength_ft
    }

    /// Read a deck from JSON text.
    pub fn from_json(text: &str) -> Result<Deck, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// Read a deck from TOML text.
    pub fn from_toml(text: &str) -> Result<Deck, toml::de::Error> {
        toml::from_str(text)
    }

    /// The deck as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// The deck as TOML.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string_pretty(self)
    }
}

/// The powered phase of stage `i` (0-based) and the phases whose durations make its schedule
/// from ignition: the launcher phase counts for stage 1 (model §7).
pub(crate) fn powered_phases(i: usize) -> (PhaseId, Vec<PhaseId>) {
    match i {
        0 => (PhaseId(4), vec![PhaseId(3), PhaseId(4)]),
        1 => (PhaseId(7), vec![PhaseId(7)]),
        _ => (PhaseId(10), vec![PhaseId(10)]),
    }
}

/// Set stage `n`'s (1-based) powered phase so the burn lasts `burn_time_s` from ignition, as
/// the schedule needs when a new motor goes in (model §7: the schedule, not the table, ends the
/// powered phase). Returns the phase and its old and new durations, or `None` when the deck has
/// no such stage or the duration already fits.
pub fn fit_powered_phase(
    deck: &mut Deck,
    n: usize,
    burn_time_s: f64,
) -> Option<(PhaseId, f64, f64)> {
    let (powered, counted) = powered_phases(n.checked_sub(1)?);
    let before: f64 = counted
        .iter()
        .filter(|&&p| p != powered && deck.phase(p).enabled)
        .map(|&p| deck.phase(p).duration_s)
        .sum();
    let setting = deck.phases.get_mut(powered.index())?;
    let new = (burn_time_s - before).max(0.0);
    let old = setting.duration_s;
    ((old - new).abs() > 1e-9).then(|| {
        setting.duration_s = new;
        (powered, old, new)
    })
}

pub mod example;
