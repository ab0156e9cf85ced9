//! A chute on a trigger (apogee, a descent altitude) opens its delay after the trigger fires,
//! as a recovery timer counts it (model §7); a study's deployment-delay uncertainty varies that
//! delay; decks without a delay fly as they did.

use crate::support::fly_deck;
use skyaero::deck::DeployTrigger;
use skyaero::dispersion::{apply, draw, Uncertainties};
use skyaero::example::manual_single_stage;
use skyaero::{Deck, Flight, WarningCode};

/// The manual rocket recovered by triggers alone: its coast and drogue phases last until a
/// trigger ends them (the schedule would otherwise open the chutes first).
fn by_triggers() -> Deck {
    let mut deck = manual_single_stage();
    for p in [5, 12] {
        deck.phases[p - 1].duration_s = 1e4;
    }
    deck
}

fn apogee_drogue(delay_s: Option<f64>) -> Deck {
    let mut deck = by_triggers();
    deck.chutes.drogue_trigger = DeployTrigger::Apogee;
    deck.chutes.drogue_trigger_delay_s = delay_s;
    deck
}

fn time_of(f: &Flight, name: &str) -> f64 {
    f.event(name)
        .unwrap_or_else(|| panic!("no {name} event"))
        .time_s
}

#[test]
fn an_apogee_drogue_with_a_delay_opens_that_long_after_apogee() {
    let at_apogee = fly_deck(&apogee_drogue(None)).unwrap();
    let t_apogee = time_of(&at_apogee, "apogee");
    // Without a delay the trigger opens the drogue at apogee itself.
    let fired = time_of(&at_apogee, "drogue_deploy");
    assert!((fired - t_apogee).abs() < 1e-9, "{fired} vs {t_apogee}");
    for d in [0.5, 3.0, 7.25] {
        let f = fly_deck(&apogee_drogue(Some(d))).unwrap();
        // The flight is the same up to apogee, so the apogee is too.
        assert_eq!(time_of(&f, "apogee"), t_apogee, "delay {d}");
        let opened = time_of(&f, "drogue_deploy");
        assert!(
            (opened - (t_apogee + d)).abs() < 1e-9,
            "delay {d}: opened at {opened}, apogee at {t_apogee}"
        );
        // Falling longer before the drogue opens, it opens lower and faster.
        let at = f.event("drogue_deploy").unwrap();
        let nominal = at_apogee.event("drogue_deploy").unwrap();
        assert!(at.altitude_ft < nominal.altitude_ft && at.velocity_fps > nominal.velocity_fps);
    }
}

#[test]
fn a_descent_altitude_main_with_a_delay_opens_that_long_after_the_altitude_is_reached() {
    let mut deck = apogee_drogue(None);
    deck.chutes.main_trigger = DeployTrigger::DescentAltitude {
        altitude_agl_ft: 1500.0,
    };
    let at_trigger = fly_deck(&deck).unwrap();
    let fired = time_of(&at_trigger, "main_deploy");
    deck.chutes.main_trigger_delay_s = Some(2.0);
    let f = fly_deck(&deck).unwrap();
    assert!((time_of(&f, "main_deploy") - (fired + 2.0)).abs() < 1e-9);
}

#[test]
fn no_delay_and_a_zero_delay_fly_bit_for_bit_alike() {
    let none = fly_deck(&apogee_drogue(None)).unwrap();
    let zero = fly_deck(&apogee_drogue(Some(0.0))).unwrap();
    assert_eq!(none.rows, zero.rows);
    assert_eq!(none.events, zero.events);
}

#[test]
fn a_negative_delay_is_refused_naming_its_field() {
    let err = apogee_drogue(Some(-1.0)).prepare().unwrap_err().to_string();
    assert!(err.contains("chutes.drogue_trigger_delay_s"), "{err}");
}

#[test]
fn a_deployment_delay_uncertainty_spreads_an_apogee_drogue_by_its_draws() {
    let nominal = apogee_drogue(Some(1.0));
    let model = Uncertainties::parse(
        "[[uncertainty]]\nparameter = \"deployment_delay\"\nchute = \"drogue\"\nsigma = 0.8\n",
        "u.toml",
    )
    .unwrap();
    assert!(model.inert(&nominal).is_empty());
    let mut after_apogee = Vec::new();
    for run in 0..12 {
        let deltas = draw(&model, 5, run);
        let f = fly_deck(&apply(&nominal, &model, &deltas).unwrap()).unwrap();
        let waited = time_of(&f, "drogue_deploy") - time_of(&f, "apogee");
        // The drawn delay, counted after the trigger, and never before it.
        let expected = (1.0 + deltas[0]).max(0.0);
        assert!(
            (waited - expected).abs() < 1e-9,
            "run {run}: {waited} vs {expected}"
        );
        after_apogee.push(waited);
    }
    let (lo, hi) = after_apogee
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    assert!(hi - lo > 0.5, "no spread: {after_apogee:?}");
}

/// The `chute-trigger` warnings of a deck's run.
fn trigger_warnings(deck: &Deck) -> Vec<String> {
    crate::support::fly_run(deck)
        .warnings()
        .iter()
        .filter(|w| w.code == WarningCode::ChuteTrigger)
        .map(|w| w.message.clone())
        .collect()
}

#[test]
fn a_drogue_left_to_its_triggers_schedule_is_not_warned_about() {
    assert_eq!(trigger_warnings(&apogee_drogue(None)), Vec::<String>::new());
    assert_eq!(
        trigger_warnings(&apogee_drogue(Some(3.0))),
        Vec::<String>::new()
    );
}

#[test]
fn an_apogee_drogue_the_coast_phase_opens_before_apogee_is_warned_about() {
    let mut deck = apogee_drogue(None);
    // The coast ends by its duration 10 s after burnout, long before apogee.
    deck.phases[4].duration_s = 10.0;
    let f = fly_deck(&deck).unwrap();
    let opened = time_of(&f, "drogue_deploy");
    assert!(opened < time_of(&f, "apogee") - 5.0, "{opened}");
    let w = trigger_warnings(&deck);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("by the phase schedule")
            && w[0].contains("phases[4].duration_s")
            && w[0].contains("phase 5"),
        "{}",
        w[0]
    );
}

#[test]
fn a_delay_the_schedule_cuts_short_is_warned_about() {
    let f = fly_deck(&apogee_drogue(None)).unwrap();
    let apogee = time_of(&f, "apogee");
    let burnout = time_of(&f, "burnout_1");
    let mut deck = apogee_drogue(Some(8.0));
    // The coast ends 3 s after apogee: the drogue opens 5 s before its delay has passed.
    deck.phases[4].duration_s = apogee + 3.0 - burnout;
    let w = trigger_warnings(&deck);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("chutes.drogue_trigger_delay_s") && w[0].contains("8.000 s"),
        "{}",
        w[0]
    );
}

#[test]
fn a_trigger_altitude_above_the_apogee_is_warned_about() {
    let mut deck = by_triggers();
    let f = fly_deck(&deck).unwrap();
    let apogee_agl = f.apogee.altitude_ft - deck.initial.impact_altitude_ft;
    deck.chutes.drogue_trigger = DeployTrigger::DescentAltitude {
        altitude_agl_ft: apogee_agl + 1000.0,
    };
    let w = trigger_warnings(&deck);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("above the apogee") && w[0].contains("chutes.drogue_trigger.altitude_agl_ft"),
        "{}",
        w[0]
    );
}

#[test]
fn a_drogue_the_mains_trigger_skips_is_warned_about() {
    let mut deck = by_triggers();
    deck.chutes.drogue_trigger = DeployTrigger::DescentAltitude {
        altitude_agl_ft: 500.0,
    };
    deck.chutes.main_trigger = DeployTrigger::DescentAltitude {
        altitude_agl_ft: 1500.0,
    };
    let f = fly_deck(&deck).unwrap();
    assert!(f.event("drogue_deploy").is_none() && f.event("main_deploy").is_some());
    let w = trigger_warnings(&deck);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("drogue chute never opened") && w[0].contains("main chute opened first"),
        "{}",
        w[0]
    );
}

#[test]
fn the_chute_trigger_warning_can_be_acknowledged() {
    let mut deck = apogee_drogue(None);
    deck.phases[4].duration_s = 10.0;
    deck.acknowledged_warnings
        .push(skyaero::deck::Acknowledgement {
            code: WarningCode::parse("chute-trigger").unwrap(),
            reason: "the timer fires at the coast's end".into(),
        });
    let run = crate::support::fly_run(&deck);
    let marked = skyaero::deck::Acknowledged::new(run.warnings(), &deck.acknowledged_warnings);
    let ours: Vec<_> = marked
        .warnings
        .iter()
        .filter(|w| w.warning.code == WarningCode::ChuteTrigger)
        .collect();
    assert_eq!(ours.len(), 1);
    assert!(ours[0].acknowledged);
    assert!(marked.open().all(|w| w.code != WarningCode::ChuteTrigger));
}
