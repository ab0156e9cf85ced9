//! Why a run could not produce a flight: an invalid deck, or a flight that failed physically.

use super::model::State;
use crate::deck::{DeckError, Provenance};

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
         desired impact altitude {impact_altitude_ft:.1} ft at {impact_altitude_cell}): the \
         last phase never returns to the desired impact altitude; check it against the launch \
         altitude ({launch_altitude_cell}) and the apogee, and the phase durations, or raise \
         options.max_time_s"
    )]
    NoImpact {
        /// The bound, s.
        max_time_s: f64,
        /// Altitude when the run stopped, ft.
        altitude_ft: f64,
        /// Desired impact altitude, ft.
        impact_altitude_ft: f64,
        /// Where the desired impact altitude came from: its cell, or its deck field.
        impact_altitude_cell: String,
        /// Where the launch altitude came from: its cell, or its deck field.
        launch_altitude_cell: String,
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

impl RunError {
    /// The failure of a flight whose impact altitude is never reached, naming the two inputs
    /// to check by their deck fields (see [`RunError::locate`] for their cells).
    pub(super) fn no_impact(
        max_time_s: f64,
        altitude_ft: f64,
        impact_altitude_ft: f64,
    ) -> RunError {
        RunError::NoImpact {
            max_time_s,
            altitude_ft,
            impact_altitude_ft,
            impact_altitude_cell: "initial.impact_altitude_ft".into(),
            launch_altitude_cell: "initial.altitude_ft".into(),
        }
    }

    /// The error with the inputs it names placed by `cells` (a workbook's cells).
    pub(super) fn locate(self, cells: &Provenance) -> RunError {
        match self {
            RunError::NoImpact {
                max_time_s,
                altitude_ft,
                impact_altitude_ft,
                impact_altitude_cell,
                launch_altitude_cell,
            } => RunError::NoImpact {
                max_time_s,
                altitude_ft,
                impact_altitude_ft,
                impact_altitude_cell: cells.cell_of(&impact_altitude_cell),
                launch_altitude_cell: cells.cell_of(&launch_altitude_cell),
            },
            e => e,
        }
    }
}
