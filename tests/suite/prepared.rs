//! The prepared run: what a run decides before flight is decided once, flying it is repeatable
//! and shareable, and every consumer (flight, Input sheet) shows the same prepared values.

use crate::support::fly_deck;
use skyaero::deck::EventMode;
use skyaero::example::{manual_single_stage, samples};
use skyaero::files::input_workbook;
use skyaero::read_deck;
use skyaero::{Fidelity, Prepared};

#[test]
fn flying_a_prepared_run_is_the_run_and_repeatable() {
    for (stem, deck) in samples() {
        let prepared = deck.prepare().unwrap();
        let a = prepared.fly(Fidelity::Full).unwrap().primary().clone();
        let b = prepared.fly(Fidelity::Full).unwrap().primary().clone();
        assert_eq!(a, b, "{stem}: a second flight differs");
        assert_eq!(a, fly_deck(&deck).unwrap(), "{stem}");
        // The flight carries the prepared values unchanged.
        assert_eq!(&a.derived, prepared.derived(), "{stem}");
        assert_eq!(a.stages, prepared.stages(), "{stem}");
        assert_eq!(a.wind_table, prepared.wind_table(), "{stem}");
        for (flown, planned) in a.phases.iter().zip(prepared.weights()) {
            assert_eq!(flown.initial_weight_lb, planned.initial_weight_lb, "{stem}");
            assert_eq!(flown.final_weight_lb, planned.final_weight_lb, "{stem}");
        }
    }
}

#[test]
fn one_prepared_run_flies_on_many_threads() {
    let prepared = manual_single_stage().prepare().unwrap();
    let fly = || prepared.fly(Fidelity::Full).map(|r| r.primary().clone());
    let alone = fly().unwrap();
    let flights: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4).map(|_| s.spawn(fly)).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for f in flights {
        assert_eq!(f.unwrap(), alone);
    }
}

#[test]
fn the_input_sheet_shows_the_launcher_length_that_flies() {
    // One rule (model §8): in VBA-compatible mode the workbook's cached simulation launcher
    // length is flown, and the Input sheet written for that deck must show that length too.
    let mut deck = manual_single_stage();
    deck.options.event_mode = EventMode::VbaCompatible;
    deck.initial.workbook_launcher_length_ft = Some(23.5362);
    let flown = fly_deck(&deck)
        .unwrap()
        .derived
        .simulation_launcher_length_ft;
    assert_eq!(flown, 23.5362);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("vba.xlsx");
    let bytes = input_workbook(&deck).unwrap().save_to_buffer().unwrap();
    std::fs::write(&path, bytes).unwrap();
    let read = read_deck(&path).unwrap().deck;
    assert_eq!(read.initial.workbook_launcher_length_ft, Some(flown));
    // In precise mode the exact Φ(λL)/λ flies and is shown, whatever the workbook carried.
    deck.options.event_mode = EventMode::Precise;
    let exact = Prepared::new(deck).unwrap().launcher_length_ft();
    assert!((exact - 23.5362).abs() > 0.05, "{exact}");
}
