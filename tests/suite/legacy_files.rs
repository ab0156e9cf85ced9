//! Legacy files read as they are: workbooks LibreOffice itself wrote from our template,
//! as .xls, .xlsx, .xlsm and .ods (tests/data/workbooks/libreoffice, made by
//! scripts/libreoffice-fixtures.sh), straight and after the hand edits users make — booleans as
//! 1/0 numbers and as TRUE/FALSE text, numbers typed as text, an input given as a formula with its
//! cached result. Each reads to the manual's example deck and flies it.

use crate::support::fly_deck;
use serde_json::Value;
use skyaero::example::manual_single_stage;
use skyaero::read_deck;
use skyaero::Deck;
use std::path::{Path, PathBuf};

const FORMATS: [&str; 4] = ["xls", "xlsx", "xlsm", "ods"];

fn fixture(name: &str, ext: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/workbooks/libreoffice")
        .join(format!("{name}.{ext}"))
}

/// The deck without what only a workbook carries (the white launcher-length cell).
fn bare(mut d: Deck) -> Value {
    d.initial.workbook_launcher_length_ft = None;
    serde_json::to_value(d).unwrap()
}

/// Equal, numbers to `rel` (LibreOffice writes ODS numbers with 15 significant digits).
fn close(a: &Value, b: &Value, rel: f64, at: &str) -> Result<(), String> {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if (x - y).abs() <= rel * x.abs().max(y.abs()) {
                Ok(())
            } else {
                Err(format!("{at}: {x} vs {y}"))
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .try_for_each(|(i, (x, y))| close(x, y, rel, &format!("{at}[{i}]"))),
        (Value::Object(x), Value::Object(y)) if x.len() == y.len() => {
            x.iter().try_for_each(|(k, v)| {
                close(
                    v,
                    y.get(k).ok_or(format!("{at}.{k} missing"))?,
                    rel,
                    &format!("{at}.{k}"),
                )
            })
        }
        _ if a == b => Ok(()),
        _ => Err(format!("{at}: {a} vs {b}")),
    }
}

fn reads_to_the_manual_deck(name: &str) {
    let want = bare(manual_single_stage());
    for ext in FORMATS {
        let path = fixture(name, ext);
        let read = read_deck(&path).unwrap_or_else(|e| panic!("{name}.{ext}: {e}"));
        close(
            &bare(read.deck.clone()),
            &want,
            1e-14,
            &format!("{name}.{ext}"),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let f = fly_deck(&read.deck).unwrap();
        let reference = fly_deck(&manual_single_stage()).unwrap();
        assert!(
            (f.apogee.altitude_ft - reference.apogee.altitude_ft).abs() < 1e-6,
            "{name}.{ext}: apogee {} vs {}",
            f.apogee.altitude_ft,
            reference.apogee.altitude_ft
        );
    }
}

#[test]
fn the_template_libreoffice_saved_in_every_format_reads_as_written() {
    // Its TRUE()/FALSE() booleans come back as the numbers 1/0 in .xls/.xlsx/.xlsm.
    reads_to_the_manual_deck("skyaero-template");
}

#[test]
fn hand_edits_saved_by_libreoffice_read_as_the_user_meant() {
    reads_to_the_manual_deck("hand-edits");
}

#[test]
fn hand_edited_cells_are_found_where_the_user_typed_them() {
    for ext in FORMATS {
        let read = read_deck(&fixture("hand-edits", ext)).unwrap();
        let cell = |key: &str| {
            read.found
                .iter()
                .find(|f| f.key == key)
                .unwrap_or_else(|| panic!("{ext}: {key} not found"))
                .clone()
        };
        // Text "100", a formula =1000+898, text " 12 ".
        assert_eq!(cell("site.launch_temperature_f").cell, "Input!C21", "{ext}");
        assert_eq!(cell("initial.altitude_ft").cell, "Input!C30", "{ext}");
        assert_eq!(
            cell("initial.physical_launcher_length_ft").cell,
            "Input!C35",
            "{ext}"
        );
        let d = &read.deck;
        assert_eq!(d.site.launch_temperature_f, 100.0, "{ext}");
        assert_eq!(d.initial.altitude_ft, 1898.0, "{ext}");
        assert_eq!(d.initial.physical_launcher_length_ft, 12.0, "{ext}");
        // Phases 1–5 typed as the number 0, "false", "TRUE ", the number 1, "TRUE".
        let flags: Vec<bool> = d.phases.iter().take(5).map(|p| p.enabled).collect();
        assert_eq!(flags, [false, false, true, true, true], "{ext}");
    }
}

#[test]
fn a_number_typed_over_a_false_stays_a_number_in_every_format() {
    // DT_MC (C70) held FALSE; a user typed 60 over it and LibreOffice saved the workbook. Under
    // a TRUE/FALSE number format LibreOffice kept it as an .ods boolean shown as TRUE, and the
    // schedule was flown instead of a 60 s main deployment.
    let mut want = manual_single_stage();
    want.chutes.main.deploy_time_s = Some(60.0);
    let reference = fly_deck(&want).unwrap();
    let schedule = fly_deck(&manual_single_stage()).unwrap();
    assert!(
        (reference.impact.time_s - schedule.impact.time_s).abs() > 1.0,
        "the case must tell a 60 s main deployment from the schedule"
    );
    // The last: an .ods LibreOffice saved under the TRUE/FALSE format, whose C70 is
    // `boolean-value="60"`; the reader takes the number the cell holds.
    for (name, ext) in [
        ("typed-number", "xls"),
        ("typed-number", "xlsx"),
        ("typed-number", "ods"),
        ("typed-number-boolean-format", "ods"),
    ] {
        let path = fixture(name, ext);
        let read = read_deck(&path).unwrap_or_else(|e| panic!("{name}.{ext}: {e}"));
        assert_eq!(read.deck.chutes.main.deploy_time_s, Some(60.0), "{ext}");
        close(&bare(read.deck.clone()), &bare(want.clone()), 1e-14, ext)
            .unwrap_or_else(|e| panic!("{e}"));
        let f = fly_deck(&read.deck).unwrap();
        assert!(
            (f.impact.time_s - reference.impact.time_s).abs() < 1e-6,
            "{ext}: impact at {} s, not {} s",
            f.impact.time_s,
            reference.impact.time_s
        );
    }
}

#[test]
fn trigger_delays_typed_into_their_cells_survive_libreoffice_in_every_format() {
    // The template with the drogue on apogee 2.5 s later, the main at 1,500 ft AGL 1 s later
    // (C93-C98), the coast and drogue phases left to the triggers (D51, D58: 9999 s), saved by
    // LibreOffice: each delay reads back and flies.
    let mut want = manual_single_stage();
    want.phases[4].duration_s = 9999.0;
    want.phases[11].duration_s = 9999.0;
    want.chutes.drogue_trigger = skyaero::deck::DeployTrigger::Apogee;
    want.chutes.drogue_trigger_delay_s = Some(2.5);
    want.chutes.main_trigger = skyaero::deck::DeployTrigger::DescentAltitude {
        altitude_agl_ft: 1500.0,
    };
    want.chutes.main_trigger_delay_s = Some(1.0);
    let reference = fly_deck(&want).unwrap();
    let mut undelayed = want.clone();
    undelayed.chutes.main_trigger_delay_s = None;
    assert!(
        (fly_deck(&undelayed).unwrap().impact.time_s - reference.impact.time_s).abs() > 0.1,
        "the case must tell the main's delay from none"
    );
    for ext in ["xls", "xlsx", "ods"] {
        let path = fixture("trigger-delays", ext);
        let read = read_deck(&path).unwrap_or_else(|e| panic!("trigger-delays.{ext}: {e}"));
        assert_eq!(read.deck.chutes.drogue_trigger_delay_s, Some(2.5), "{ext}");
        assert_eq!(read.deck.chutes.main_trigger_delay_s, Some(1.0), "{ext}");
        close(&bare(read.deck.clone()), &bare(want.clone()), 1e-14, ext)
            .unwrap_or_else(|e| panic!("{e}"));
        let f = fly_deck(&read.deck).unwrap();
        assert!(
            (f.impact.time_s - reference.impact.time_s).abs() < 1e-6,
            "{ext}: impact at {} s, not {} s",
            f.impact.time_s,
            reference.impact.time_s
        );
    }
}
