//! The phase plan before flight: which phases fly, and the weight and mass summary of the
//! manual's Figure 12, computed statically from the stage weights as the workbook does (the
//! launcher phase keeps its initial weight; a powered phase ends lighter by W_p).

use super::flight::PhaseSummary;
use crate::deck::{Deck, PhaseId, PhaseKind, PHASE_COUNT};
use crate::physics::atmosphere::STANDARD_GRAVITY_FPS2;

/// The enabled phases in table order.
pub fn enabled_phases(deck: &Deck) -> Vec<PhaseId> {
    PhaseId::all()
        .filter(|&id| deck.phase(id).enabled)
        .collect()
}

/// Weight of the stack whose lowest stage is `stage` (1-based): that stage and every flown stage
/// above it, lb (model §5).
pub fn stack_weight_lb(deck: &Deck, stage: usize) -> f64 {
    deck.stages_flown()
        .into_iter()
        .filter(|&n| n >= stage)
        .filter_map(|n| deck.stage(n))
        .map(|s| s.gross_weight_lb())
        .sum()
}

/// Figure 12: initial weight, initial mass and final weight of every phase (`None` for
/// disabled phases, the workbook's #N/A); start and end are filled in by the flight.
pub fn weight_summary(deck: &Deck) -> Vec<PhaseSummary> {
    let mut carried: Option<f64> = None; // final weight of the previous enabled phase
    let mut out = Vec::with_capacity(PhaseId::all().count());
    for id in PhaseId::all() {
        let setting = deck.phase(id);
        let mut row = PhaseSummary {
            number: id.0,
            name: id.name(),
            enabled: setting.enabled,
            start_s: None,
            end_s: None,
            initial_weight_lb: None,
            initial_mass_slug: None,
            final_weight_lb: None,
        };
        if setting.enabled {
            let initial = match id.stage() {
                // Same stage as before: carry the weight; a new stage: the separated stack.
                Some(n) => match (carried, previous_stage(deck, id)) {
                    (Some(w), Some(prev)) if prev == n => w,
                    _ => stack_weight_lb(deck, n),
                },
                None => carried.unwrap_or_else(|| stack_weight_lb(deck, 1)),
            };
            let burned = match (id.kind(), id.stage().and_then(|n| deck.stage(n))) {
                (PhaseKind::Powered, Some(s)) => s.propellant_weight_lb,
                _ => 0.0,
            };
            let final_w = initial - burned;
            row.initial_weight_lb = Some(initial);
            row.initial_mass_slug = Some(initial / STANDARD_GRAVITY_FPS2);
            row.final_weight_lb = Some(final_w);
            carried = Some(final_w);
        }
        out.push(row);
    }
    out
}

/// Start and end TALO of every phase as the phase table's formulas compute them: each phase
/// starts where the previous one ended, an enabled phase lasts its duration, and the launcher
/// phase counts 0 (model §7).
pub fn table_times(deck: &Deck) -> [(f64, f64); PHASE_COUNT] {
    let mut t = 0.0;
    let mut out = [(0.0, 0.0); PHASE_COUNT];
    for (slot, id) in out.iter_mut().zip(PhaseId::all()) {
        let p = deck.phase(id);
        let start = t;
        let end = match (id.kind(), p.enabled) {
            (PhaseKind::Launcher, _) | (_, false) => start,
            _ => start + p.duration_s,
        };
        t = end;
        *slot = (start, end);
    }
    out
}

/// Stage of the closest enabled phase before `id` (recovery phases inherit it).
fn previous_stage(deck: &Deck, id: PhaseId) -> Option<usize> {
    let mut stage = None;
    for p in PhaseId::all().take_while(|&p| p < id) {
        if deck.phase(p).enabled {
            stage = p.stage().or(stage);
        }
    }
    stage
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;

    #[test]
    fn figure_12_of_the_manual() {
        // ✔ model §5: 61 lb = 1.8959 sl on the launcher, 51 lb = 1.5851 sl after burnout.
        let rows = weight_summary(&manual_single_stage());
        let r = |n: usize| &rows[n - 1];
        assert_eq!(r(3).initial_weight_lb, Some(61.0));
        assert_eq!(r(3).final_weight_lb, Some(61.0));
        assert_eq!(
            (r(3).initial_mass_slug.unwrap() * 1e4).round() / 1e4,
            1.8959
        );
        assert_eq!(r(4).initial_weight_lb, Some(61.0));
        assert_eq!(r(4).final_weight_lb, Some(51.0));
        assert_eq!(r(5).initial_weight_lb, Some(51.0));
        assert_eq!(
            (r(5).initial_mass_slug.unwrap() * 1e4).round() / 1e4,
            1.5851
        );
        assert_eq!(r(12).initial_weight_lb, Some(51.0));
        assert_eq!(r(1).initial_weight_lb, None);
        assert_eq!(r(7).final_weight_lb, None);
    }

    #[test]
    fn the_table_times_follow_the_phase_table() {
        let s = table_times(&manual_single_stage());
        // Phase 3 counts 0, phase 4 burns 6.95 s, phase 5 coasts 23.4 s (manual Figure 6).
        assert_eq!(s[2], (0.0, 0.0));
        assert_eq!(s[3], (0.0, 6.95));
        assert_eq!(s[4], (6.95, 6.95 + 23.4));
        assert_eq!(s[5].0, s[4].1);
        assert_eq!(s[11].1, s[4].1 + 135.0);
    }
}
