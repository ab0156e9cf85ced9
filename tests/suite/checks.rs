//! Never silently wrong: a run that looks odd says so in its warnings, naming the
//! cells involved and what to change. Each case is one a new user met.

use calamine::{open_workbook, Data, Reader, Xlsx};
use skyaero::example::{manual_single_stage, rockoon};
use skyaero::read_deck;

use skyaero::deck::{DeployTrigger, ThrustPoint, WindPoint};
use skyaero::{Warning, WindComponent};
use std::path::Path;

use crate::support::fly_deck;
use crate::support::skyaero;

fn has(warnings: &[Warning], all: &[&str]) -> bool {
    warnings
        .iter()
        .any(|w| all.iter().all(|s| w.message.contains(s)))
}

/// The checks of a deck before it flies: the prepared run's warnings.
fn before_flight(deck: &skyaero::Deck) -> Vec<Warning> {
    deck.prepare().unwrap().warnings().to_vec()
}

/// The K1000T's RASP points (samples/motors/AeroTech_K1000T.eng) in lbf: its burn ends at
/// 2.5 s, the manual deck's schedule at 6.95 s.
fn k1000_table() -> Vec<ThrustPoint> {
    let text = std::fs::read_to_string("samples/motors/AeroTech_K1000T.eng").unwrap();
    let mut points = vec![ThrustPoint {
        time_s: 0.0,
        thrust_lbf: 0.0,
    }];
    for line in text.lines().filter(|l| !l.starts_with(';')).skip(1) {
        let v: Vec<f64> = line
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        if let [t, n] = v[..] {
            points.push(ThrustPoint {
                time_s: t,
                thrust_lbf: n / 4.448_221_615_260_5,
            });
        }
    }
    points
}

#[test]
fn a_powered_phase_outlasting_the_thrust_table_is_named_with_both_times() {
    let mut deck = manual_single_stage();
    deck.stages[0].thrust = k1000_table();
    let f = fly_deck(&deck).unwrap();
    assert!(
        has(
            &f.warnings,
            &[
                "powered phase",
                "6.950 s",
                "2.500 s",
                "phases[3].duration_s",
                "stages[0].thrust"
            ]
        ),
        "{:#?}",
        f.warnings
    );
    // The motor name still says M1939: the table is not that motor.
    assert!(
        has(&f.warnings, &["not the M1939W", "stages[0].motor_name"]),
        "{:#?}",
        f.warnings
    );
    // A schedule that ends the burn early cuts the table off, and says how much impulse.
    let mut deck = manual_single_stage();
    let n = deck.stages[0].thrust.len();
    let cut_at = deck.stages[0].thrust[n - 4].time_s;
    deck.phases[3].duration_s = cut_at;
    let found = before_flight(&deck);
    let cut = found
        .iter()
        .find(|f| f.message.contains("cuts off"))
        .expect("cut-off warning");
    assert!(cut.cells.contains(&"phases[3].duration_s".to_string()));
    let table = &deck.stages[0].thrust;
    let lost: f64 = table
        .windows(2)
        .filter(|w| w[0].time_s >= cut_at)
        .map(|w| 0.5 * (w[0].thrust_lbf + w[1].thrust_lbf) * (w[1].time_s - w[0].time_s))
        .sum();
    assert!(
        cut.message.contains(&format!("cuts off {lost:.1}")),
        "{} vs {lost}",
        cut.message
    );
    // The manual deck itself fits its table.
    assert!(!before_flight(&manual_single_stage())
        .iter()
        .any(|f| f.message.contains("powered phase")));
}

#[test]
fn convert_into_updates_the_motor_name_and_schedule_and_the_run_says_what_still_disagrees() {
    let dir = tempfile::tempdir().unwrap();
    let k = dir.path().join("k.xlsx");
    let o = skyaero(&[
        "convert",
        "thrust",
        "samples/motors/AeroTech_K1000T.eng",
        "--into",
        "samples/manual-single-stage.xlsx",
        "--stage",
        "1",
        "-o",
        k.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stderr);
    assert!(said.contains("\"AeroTech M1939\" → \"K1000T-P\""), "{said}");
    assert!(said.contains("6.950 s → 2.500 s"), "{said}");
    let deck = read_deck(&k).unwrap().deck;
    assert_eq!(deck.stages[0].motor_name, "K1000T-P");
    assert_eq!(deck.phases[3].duration_s, 2.5);

    let out = dir.path().join("k.skyaero.xlsx");
    let json = dir.path().join("k.json");
    let o = skyaero(&[
        "run",
        k.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let terminal = String::from_utf8_lossy(&o.stdout);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let warnings: Vec<String> = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| {
            assert!(w["code"].is_string(), "{w}");
            w["message"].as_str().unwrap().to_string()
        })
        .collect();
    let has = |warnings: &[String], all: &[&str]| {
        warnings.iter().any(|w| all.iter().all(|s| w.contains(s)))
    };
    let impact = summary["impact"]["time_s"].as_f64().unwrap();
    // The K1000 lifts the rocket a few thousand feet: it is down long before the drogue's
    // scheduled start, burnout (2.5 s) + the coast's 23.4 s.
    assert!(impact < 25.9);
    let expected: [&[&str]; 3] = [
        &["title (Input!C87)", "M1939", "K1000T-P"],
        &["drogue parachute never opened", "25.900 s", "Input!D51"],
        &["W_p (Input!R7)", "2.606 lb"],
    ];
    for words in expected {
        assert!(has(&warnings, words), "{words:?} in {warnings:#?}");
        let first = warnings
            .iter()
            .find(|w| words.iter().all(|s| w.contains(s)))
            .unwrap();
        assert!(
            terminal.contains(first.as_str()),
            "not on the terminal: {first}"
        );
    }
    assert!(!has(&warnings, &["powered phase"]), "{warnings:#?}");
    // The Critical Events sheet lists the same warnings.
    let mut xlsx: Xlsx<_> = open_workbook(&out).unwrap();
    let sheet = xlsx.worksheet_range("Critical Events").unwrap();
    let cells: Vec<String> = sheet
        .rows()
        .filter_map(|r| match r.first() {
            Some(Data::String(s)) => Some(s.clone()),
            _ => None,
        })
        .collect();
    for w in &warnings {
        assert!(cells.contains(w), "{w} not on the sheet");
    }
}

#[test]
fn mach_beyond_the_drag_table_says_how_far_and_that_cd_was_held() {
    // A drag table that stops at Mach 0.8, as the ASTG file does; the manual rocket flies faster.
    let mut deck = manual_single_stage();
    deck.stages[0].drag.retain(|p| p.mach <= 0.8 + 1e-12);
    let last = *deck.stages[0].drag.last().unwrap();
    assert!((last.mach - 0.8).abs() < 1e-12);
    let f = fly_deck(&deck).unwrap();
    let peak = f.event("max_mach").unwrap().mach;
    assert!(peak > 0.85, "the test needs a faster flight: {peak}");
    let beyond = format!("{:.3} Mach beyond", peak - 0.8);
    assert!(
        has(
            &f.warnings,
            &[
                &format!("Mach {peak:.3}"),
                "ends at Mach 0.800",
                "held",
                &beyond,
                &format!("Cd {:.4}", last.cd_power_on)
            ]
        ),
        "{:#?}",
        f.warnings
    );
    assert!(!has(
        &fly_deck(&manual_single_stage()).unwrap().warnings,
        &["drag table"]
    ));
}

#[test]
fn altitude_above_the_wind_profile_says_how_far_and_that_the_wind_was_held() {
    let mut deck = manual_single_stage();
    deck.wind.component = WindComponent::InPlane;
    deck.wind.profile = vec![
        WindPoint {
            altitude_agl_ft: 0.0,
            north_fps: 5.0,
            east_fps: 0.0,
        },
        WindPoint {
            altitude_agl_ft: 5000.0,
            north_fps: 20.0,
            east_fps: 3.0,
        },
    ];
    let f = fly_deck(&deck).unwrap();
    let agl = f.apogee.altitude_ft - deck.initial.impact_altitude_ft;
    let words = [
        format!("{agl:.0} ft AGL"),
        "ends at 5000 ft".to_string(),
        "20.00 ft/s north, 3.00 ft/s east".to_string(),
        format!("held for the {:.0} ft above", agl - 5000.0),
        "wind.profile".to_string(),
    ];
    let words: Vec<&str> = words.iter().map(String::as_str).collect();
    assert!(has(&f.warnings, &words), "{:#?}", f.warnings);
    // No wind flown, no warning about its table.
    deck.wind.component = WindComponent::None;
    assert!(!has(&fly_deck(&deck).unwrap().warnings, &["wind profile"]));
}

#[test]
fn a_chute_opening_above_the_dynamic_pressure_limit_is_warned_about() {
    // The drogue deployed 5 s after lift-off, in the burn.
    let mut deck = manual_single_stage();
    deck.chutes.drogue.deploy_time_s = Some(5.0);
    let f = fly_deck(&deck).unwrap();
    let q = f.event("drogue_deploy").unwrap().dynamic_pressure_psf;
    // The main still opens by the schedule after the drogue: 5 s + the drogue phase's 135 s.
    assert!(
        has(&f.warnings, &["main parachute never opened", "140.000 s"]),
        "{:#?}",
        f.warnings
    );
    assert!(
        !has(&f.warnings, &["phase(s) 5"]),
        "the coast was skipped, not cut off"
    );
    assert!(q > deck.options.chute_opening_limit_psf);
    assert!(
        has(
            &f.warnings,
            &[
                "drogue chute opens at",
                &format!("{q:.1} lbf/ft²"),
                "deployment time 5.000 s (chutes.drogue.deploy_time_s)",
                "limit of 100.0 lbf/ft² (options.chute_opening_limit_psf)"
            ]
        ),
        "{:#?}",
        f.warnings
    );
    // A stated limit above it: no warning. The manual's own openings are far below the limit.
    deck.options.chute_opening_limit_psf = q + 1.0;
    assert!(!has(&fly_deck(&deck).unwrap().warnings, &["opening limit"]));
    assert!(!has(
        &fly_deck(&manual_single_stage()).unwrap().warnings,
        &["opening limit"]
    ));
}

#[test]
fn a_descent_under_a_chute_faster_than_the_ascent_is_warned_about() {
    // The rockoon falls from 85,000 ft through thin air: a drogue a tenth of a foot across,
    // opened at apogee, does not stop it exceeding the ascent's speed.
    let mut deck = rockoon();
    deck.phases[11].enabled = true;
    deck.phases[11].duration_s = 9999.0;
    deck.chutes.drogue_trigger = DeployTrigger::Apogee;
    deck.chutes.drogue.diameter_ft = 0.1;
    let f = fly_deck(&deck).unwrap();
    let apogee = f.apogee.time_s;
    let ascent = f
        .rows
        .iter()
        .filter(|r| r.talo_s <= apogee)
        .map(|r| r.velocity_fps)
        .fold(0.0, f64::max);
    let descent = f
        .rows
        .iter()
        .filter(|r| r.phase == 12)
        .map(|r| r.velocity_fps)
        .fold(0.0, f64::max);
    assert!(
        descent > ascent,
        "the case needs a fast descent: {descent} vs {ascent}"
    );
    assert!(
        has(
            &f.warnings,
            &[
                "under the drogue chute",
                &format!("{descent:.1} ft/s"),
                &format!("{ascent:.1} ft/s"),
                "chutes.drogue.diameter_ft"
            ]
        ),
        "{:#?}",
        f.warnings
    );
    // A real drogue: no warning.
    deck.chutes.drogue.diameter_ft = 3.0;
    assert!(!has(
        &fly_deck(&deck).unwrap().warnings,
        &["under the drogue"]
    ));
}

#[test]
fn findings_name_cells_and_the_samples_raise_none_but_the_known_motor_weight() {
    for (stem, deck) in skyaero::example::samples() {
        let path = format!("samples/{stem}.xlsx");
        let r = read_deck(Path::new(&path)).unwrap();
        let run = r.prepare().unwrap().fly(skyaero::Fidelity::Full).unwrap();
        let (read, f) = (run.deck(), run.primary());
        let found = run.warnings();
        for finding in found {
            assert!(!finding.cells.is_empty(), "{stem}: {}", finding.message);
            for cell in &finding.cells {
                assert!(
                    cell.starts_with("Input!"),
                    "{stem}: {cell} in {}",
                    finding.message
                );
                assert!(
                    finding.message.contains(cell.as_str()),
                    "{stem}: {}",
                    finding.message
                );
            }
        }
        // The samples fly the manual's W_p = 10 lb with the M1939, whose file states 12.47 lb;
        // nothing else in them disagrees.
        // A sample whose wind profile stops below its apogee is told so, truly.
        let above_profile = read.wind.component != WindComponent::None
            && read.wind.profile.last().is_some_and(|top| {
                f.apogee.altitude_ft - read.initial.impact_altitude_ft > top.altitude_agl_ft
            });
        let others: Vec<_> = found
            .iter()
            .filter(|f| !f.message.contains("propellant weight W_p"))
            .filter(|f| !(above_profile && f.message.contains("wind profile")))
            // An air or balloon launch projects its velocity onto the virtual launcher at
            // ignition, and says so.
            .filter(|f| f.code != skyaero::WarningCode::VelocityConstrained)
            .collect();
        assert!(others.is_empty(), "{stem}: {others:#?}");
        assert_eq!(read, &deck_with_carried(deck, &r.deck), "{stem}");
    }
}

/// A sample's deck as its workbook reads: with the launcher length the workbook carries.
fn deck_with_carried(mut deck: skyaero::Deck, read: &skyaero::Deck) -> skyaero::Deck {
    deck.initial.workbook_launcher_length_ft = read.initial.workbook_launcher_length_ft;
    deck
}

#[test]
fn an_impact_altitude_below_a_moved_launch_site_is_named_with_both_cells() {
    let mut deck = manual_single_stage();
    // The site moved up to 2,700 ft; the impact altitude stayed at the old site's 1,898 ft.
    deck.initial.altitude_ft = 2_700.0;
    let found = before_flight(&deck);
    let w = found
        .iter()
        .find(|w| w.code == skyaero::WarningCode::ImpactAltitude)
        .expect("an impact-altitude warning");
    assert!(w.message.contains("802 ft below"), "{}", w.message);
    assert!(w.cells.contains(&"initial.altitude_ft".to_string()));
    assert!(w.cells.contains(&"initial.impact_altitude_ft".to_string()));
    // The sample itself, impact at its own site, says nothing of the kind.
    assert!(!before_flight(&manual_single_stage())
        .iter()
        .any(|w| w.code == skyaero::WarningCode::ImpactAltitude));
    // An impact altitude above a ground launch's site is refused outright, not flown.
    let mut high = manual_single_stage();
    high.initial.impact_altitude_ft = 30_000.0;
    assert!(high.prepare().is_err());
}

#[test]
fn an_air_launch_whose_impact_altitude_lies_above_its_apogee_fails_naming_both_cells() {
    // A balloon launch released at 60,000 ft with the impact altitude typed above anything it
    // reaches: the flight never comes back down to it, so it has no impact. The error names
    // the impact altitude's cell and the launch altitude's, the two inputs to check.
    let mut deck = rockoon();
    deck.initial.impact_altitude_ft = 400_000.0;
    deck.options.max_time_s = 2_000.0;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("high-impact.xlsx");
    skyaero::files::input_workbook(&deck)
        .unwrap()
        .save(&path)
        .unwrap();
    let read = read_deck(&path).unwrap();
    let (impact_cell, launch_cell) = (
        read.provenance.cell_of("initial.impact_altitude_ft"),
        read.provenance.cell_of("initial.altitude_ft"),
    );
    assert!(impact_cell.starts_with("Input!"), "{impact_cell}");
    let e = read
        .prepare()
        .unwrap()
        .fly(skyaero::Fidelity::Full)
        .unwrap_err();
    let said = e.to_string();
    assert!(said.contains("no impact within 2000 s"), "{said}");
    assert!(said.contains(&impact_cell), "{said}");
    assert!(said.contains(&launch_cell), "{said}");
}
