//! The prepared run: a deck plus everything worked out from it before flight, decided once — the
//! model, the white cells, the stage facts, the phase and weight schedule, the resolved wind and
//! the simulation launcher length (model §3–§9, §12). The engine flies a `Prepared`; `inspect`,
//! `compare` and the Input-sheet writer print its values rather than computing their own.
//!
//! Building one is cheap (a few small tables) and flying one takes `&self`, so a dispersion
//! study can share one across threads or build thousands of variants a second.

use super::checks::{before_flight, Checked};
use super::derived::{cached_differences, computed_cells, derive, launcher_length};
use super::flight::{Derived, PhaseSummary, StageDerived};
use super::model::Model;
use super::plan::{enabled_phases, stack_weight_lb, table_times, weight_summary};
use crate::deck::{
    AtmosphereModel, Deck, DeckError, EventMode, PhaseId, Provenance, Warning, WindComponent,
    PHASE_COUNT,
};
use crate::physics::aero::power_off_cd;
use crate::physics::launcher_angles::{launcher_angles, LauncherAngles, LauncherAnglesInput};
use crate::physics::propulsion::vacuum_thrust_lbf;
use crate::physics::wind::{resolved_table, ResolvedWind};
use std::sync::{Arc, OnceLock};

/// A deck ready to fly (see the module documentation). Build it with [`Deck::prepare`] (or
/// `ReadResult::prepare`, which keeps the workbook's cells for the messages), fly it with
/// [`Prepared::fly`](Prepared::fly).
#[derive(Debug, Clone)]
pub struct Prepared {
    deck: Deck,
    /// Where the deck's values came from: only messages use it, and the wind runs of one deck
    /// share it.
    provenance: Arc<Provenance>,
    validated: bool,
    model: Model,
    derived: Derived,
    stages: Vec<StageDerived>,
    enabled: Vec<PhaseId>,
    stack_weight_lb: [f64; 3],
    weights: Vec<PhaseSummary>,
    table_times: [(f64, f64); PHASE_COUNT],
    wind_table: Vec<ResolvedWind>,
    /// Worked out on first use: only a report shows them, and a dispersion run, which reports
    /// apogee and impact alone, should not pay for their texts (or the motor catalogue lookup
    /// of the before-flight checks) thousands of times a second.
    warnings: OnceLock<Vec<Warning>>,
}

impl Deck {
    /// Validate the deck and work out everything the run decides before flight.
    pub fn prepare(&self) -> Result<Prepared, DeckError> {
        Prepared::new(self.clone())
    }
}

impl Prepared {
    /// Validate `deck` and prepare it.
    pub fn new(deck: Deck) -> Result<Prepared, DeckError> {
        Prepared::with_provenance(deck, Provenance::default())
    }

    /// Validate `deck` and prepare it, naming the cells of `provenance` in its errors and
    /// warnings.
    pub fn with_provenance(deck: Deck, provenance: Provenance) -> Result<Prepared, DeckError> {
        deck.validate().map_err(|e| e.locate(&provenance))?;
        Ok(Prepared::build(deck, Arc::new(provenance), true))
    }

    /// The prepared values of a deck that may not validate yet, for showing it (`inspect`, the
    /// Input sheet `convert --into` writes for a deck still being filled in). Flying it
    /// validates first.
    pub fn unvalidated(deck: Deck, provenance: Provenance) -> Prepared {
        Prepared::build(deck, Arc::new(provenance), false)
    }

    /// The same deck flying wind component `component`: the deck is not validated again (the
    /// selector cannot make it invalid) and the provenance is shared.
    pub(crate) fn for_component(&self, component: WindComponent) -> Prepared {
        let mut deck = self.deck.clone();
        deck.wind.component = component;
        Prepared::build(deck, Arc::clone(&self.provenance), self.validated)
    }

    /// The same deck flown by the equations of motion `model` (model §13): not validated again,
    /// the provenance shared.
    pub(crate) fn for_model(&self, model: crate::deck::FlightModel) -> Prepared {
        let mut deck = self.deck.clone();
        deck.options.model = model;
        Prepared::build(deck, Arc::clone(&self.provenance), self.validated)
    }

    fn build(deck: Deck, provenance: Arc<Provenance>, validated: bool) -> Prepared {
        let vba = deck.options.event_mode == EventMode::VbaCompatible;
        // VBA-compatible mode flies SKYAERO's own two-layer air (model §4).
        let atmosphere = if vba {
            AtmosphereModel::TwoLayer
        } else {
            deck.options.atmosphere
        };
        let model = Model::new(&deck, atmosphere);
        let derived = derive(&model, launcher_length(&deck, vba));
        let stages = model
            .motors
            .iter()
            .enumerate()
            .map(|(i, m)| StageDerived {
                stage: i + 1,
                total_impulse_lbf_s: m.as_ref().map_or(0.0, |m| m.total_impulse_lbf_s()),
                vacuum_isp_s: m.as_ref().map_or(0.0, |m| m.vacuum_isp_s()),
                burn_time_s: m.as_ref().map_or(0.0, |m| m.burn_time_s()),
            })
            .collect();
        Prepared {
            provenance,
            validated,
            derived,
            stages,
            enabled: enabled_phases(&deck),
            stack_weight_lb: [1, 2, 3].map(|n| stack_weight_lb(&deck, n)),
            weights: weight_summary(&deck),
            table_times: table_times(&deck),
            wind_table: resolved_table(&deck.wind, deck.initial.azimuth_deg),
            warnings: OnceLock::new(),
            model,
            deck,
        }
    }

    /// True when the deck passed validation.
    pub fn is_validated(&self) -> bool {
        self.validated
    }

    /// The deck.
    pub fn deck(&self) -> &Deck {
        &self.deck
    }

    /// Where the deck's values came from.
    pub fn provenance(&self) -> &Provenance {
        &self.provenance
    }

    /// The deck with its provenance, as the checks read it.
    pub(crate) fn checked(&self) -> Checked<'_> {
        Checked {
            deck: &self.deck,
            cells: &self.provenance,
        }
    }

    /// True in VBA-compatible event mode (model §7).
    pub fn is_vba_compatible(&self) -> bool {
        self.deck.options.event_mode == EventMode::VbaCompatible
    }

    /// The environment and vehicle tables the equations of motion use.
    pub(crate) fn model(&self) -> &Model {
        &self.model
    }

    /// The model, to change in place (the fast path's tabulated troposphere, `sim::fast`).
    pub(super) fn model_mut(&mut self) -> &mut Model {
        &mut self.model
    }

    /// The white cells (model §3, §4, §8), keyed by [`Derived::entries`].
    pub fn derived(&self) -> &Derived {
        &self.derived
    }

    /// Every computed cell a workbook carries (the white cells and the chutes' Sref), keyed as
    /// `Provenance::cached` and the layout's `cached.*` rows are.
    pub fn computed_cells(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        computed_cells(&self.deck, &self.derived)
    }

    /// The simulation launcher length flown, ft (model §8): a given value, the workbook's cached
    /// value in VBA-compatible mode, or the exact Φ(λL)/λ.
    pub fn launcher_length_ft(&self) -> f64 {
        self.derived.simulation_launcher_length_ft
    }

    /// Per-stage motor facts (manual Figure 10).
    pub fn stages(&self) -> &[StageDerived] {
        &self.stages
    }

    /// The enabled phases in table order: the order they fly in.
    pub fn enabled_phases(&self) -> &[PhaseId] {
        &self.enabled
    }

    /// Weight of the stack whose lowest stage is `stage` (1..=3), lb (model §5).
    pub fn stack_weight_lb(&self, stage: usize) -> f64 {
        stage
            .checked_sub(1)
            .and_then(|i| self.stack_weight_lb.get(i))
            .copied()
            .unwrap_or(0.0)
    }

    /// Figure 12: the weight schedule of the thirteen phases (times not yet flown).
    pub fn weights(&self) -> &[PhaseSummary] {
        &self.weights
    }

    /// Start and end TALO of every phase as the phase table's formulas compute them (model §7):
    /// each starts where the previous one ended and the launcher phase counts 0.
    pub fn phase_table_times(&self) -> &[(f64, f64); PHASE_COUNT] {
        &self.table_times
    }

    /// The resolved wind table (manual Figure 3a, model §9).
    pub fn wind_table(&self) -> &[ResolvedWind] {
        &self.wind_table
    }

    /// What the reader noticed, the carried computed cells that differ from ours (model §12)
    /// and the before-flight checks' findings.
    pub fn warnings(&self) -> &[Warning] {
        self.warnings.get_or_init(|| {
            let p = &self.provenance;
            p.warnings
                .iter()
                .cloned()
                .chain(cached_differences(&self.deck, p, &self.derived))
                .chain(before_flight(&self.checked()))
                .collect()
        })
    }

    /// Vacuum thrust of row `row` of stage `stage_index`'s thrust table, lbf (model §5).
    pub fn vacuum_thrust_lbf(&self, stage_index: usize, row: usize) -> Option<f64> {
        let s = self.deck.stages.get(stage_index)?;
        let p = s.thrust.get(row)?;
        Some(vacuum_thrust_lbf(
            p.thrust_lbf,
            s.thrust_is_vacuum,
            s.nozzle_exit_area_ft2,
        ))
    }

    /// Power-off Cd of row `row` of stage `stage_index`'s drag table (model §6).
    pub fn power_off_cd(&self, stage_index: usize, row: usize) -> Option<f64> {
        let s = self.deck.stages.get(stage_index)?;
        let p = s.drag.get(row)?;
        Some(power_off_cd(
            p.cd_power_on,
            p.cp_base,
            s.nozzle_exit_area_ft2,
            s.reference_area_ft2,
        ))
    }

    /// The launcher settings (manual Figure 15, model §11) for impact-range sweeps, about this
    /// deck's trajectory azimuth (the input's azimuth is replaced by the deck's).
    pub fn launcher_angles(&self, sweeps: LauncherAnglesInput) -> LauncherAngles {
        launcher_angles(&LauncherAnglesInput {
            azimuth_deg: self.deck.initial.azimuth_deg,
            ..sweeps
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;

    #[test]
    fn a_prepared_run_can_be_shared_across_threads() {
        fn shared<T: Send + Sync>() {}
        shared::<Prepared>();
    }

    #[test]
    fn an_invalid_deck_does_not_prepare_but_can_be_shown() {
        let mut deck = manual_single_stage();
        deck.initial.yaw_wavelength_ft = -1.0;
        assert!(deck.prepare().is_err());
        let shown = Prepared::unvalidated(deck, Provenance::default());
        assert!(!shown.is_validated());
        assert!(shown.fly(crate::sim::Fidelity::Full).is_err());
    }

    #[test]
    fn stack_weights_follow_the_stages() {
        // ✔ model §5: the manual rocket is one 61 lb stage.
        let p = manual_single_stage().prepare().unwrap();
        assert_eq!(p.stack_weight_lb(1), 61.0);
        assert_eq!(p.stack_weight_lb(2), 0.0);
        assert_eq!(p.enabled_phases().first(), Some(&PhaseId(3)));
    }
}
