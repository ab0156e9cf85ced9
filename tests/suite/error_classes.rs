//! One test per row of the README's error table: every class of bad input or refused
//! output gets a message that says what, where and what to do, in one or two lines, and its
//! exit status — 2 unusable input or refused output, 1 a run that fails physically, 0 with
//! warnings for questionable-but-usable input.

use crate::support::{s, skyaero, text};

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Output;

/// Run a deck or workbook into a scratch output; return the result.
fn run(input: &Path) -> Output {
    let out = input.with_extension("out.xlsx");
    skyaero(&["run", s(input), "-o", s(&out), "--force"])
}

/// The error lines: every line of stderr that is not a warning.
fn error_lines(o: &Output) -> Vec<String> {
    String::from_utf8_lossy(&o.stderr)
        .lines()
        .filter(|l| !l.trim_start().starts_with("warning"))
        .map(str::to_string)
        .collect()
}

/// Exit `code`, and every `needle` in the message; no panic, no repeated text.
fn expect(o: &Output, code: i32, needles: &[&str]) {
    let t = text(o);
    assert_eq!(o.status.code(), Some(code), "{t}");
    for n in needles {
        assert!(t.contains(n), "expected {n:?} in:\n{t}");
    }
    assert!(
        !t.contains("panicked") && !t.contains("RUST_BACKTRACE"),
        "{t}"
    );
    if code != 0 {
        let first = error_lines(o).join("\n");
        assert!(first.starts_with("error: "), "{t}");
        // Said once: no sentence of the message appears twice.
        let sentences: Vec<&str> = first
            .split([':', '\n'])
            .map(str::trim)
            .filter(|p| p.len() > 24)
            .collect();
        for (i, a) in sentences.iter().enumerate() {
            assert!(
                !sentences[i + 1..].contains(a),
                "{a:?} is repeated in:\n{first}"
            );
        }
    }
}

/// An edit of the manual's example deck, and the field it breaks.
type Case = (&'static str, fn(&mut skyaero::Deck));

fn deck_file(dir: &Path, name: &str, edit: impl FnOnce(&mut skyaero::Deck)) -> PathBuf {
    let mut d = skyaero::example::manual_single_stage();
    edit(&mut d);
    let p = dir.join(format!("{name}.json"));
    std::fs::write(&p, d.to_json()).unwrap();
    p
}

/// The template with cells of its Input sheet replaced by raw sheet XML (`None` removes it).
fn template_with(dir: &Path, name: &str, cells: &[(&str, Option<&str>)]) -> PathBuf {
    let mut zip =
        zip::ZipArchive::new(std::fs::File::open("templates/skyaero-template.xlsx").unwrap())
            .unwrap();
    let p = dir.join(format!("{name}.xlsx"));
    let mut out = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
    for i in 0..zip.len() {
        let mut part = zip.by_index(i).unwrap();
        let part_name = part.name().unwrap().to_string();
        let mut data = String::new();
        part.read_to_string(&mut data).unwrap();
        if part_name == "xl/worksheets/sheet1.xml" {
            for (at, xml) in cells {
                let start = data.find(&format!("<c r=\"{at}\"")).expect("cell exists");
                let tail = &data[start..];
                let open_end = tail.find('>').unwrap();
                let len = if tail[..open_end].ends_with('/') {
                    open_end + 1
                } else {
                    tail.find("</c>").unwrap() + 4
                };
                data.replace_range(start..start + len, xml.unwrap_or(""));
            }
        }
        out.start_file(part_name, zip::write::SimpleFileOptions::default())
            .unwrap();
        out.write_all(data.as_bytes()).unwrap();
    }
    out.finish().unwrap();
    p
}

// ---- unusable input: exit 2 ----

#[test]
fn a_missing_file() {
    let o = skyaero(&["run", "no/such/rocket.xlsx"]);
    expect(&o, 2, &["no/such/rocket.xlsx", "No such file"]);
}

#[test]
fn a_truncated_workbook() {
    let dir = tempfile::tempdir().unwrap();
    let bytes = std::fs::read("templates/skyaero-template.xlsx").unwrap();
    let p = dir.path().join("truncated.xlsx");
    std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
    expect(
        &run(&p),
        2,
        &["truncated.xlsx", "cannot read", "save it again"],
    );
}

#[test]
fn a_password_protected_workbook_says_what_to_do() {
    let o = run(Path::new("tests/data/workbooks/password-protected.xlsx"));
    expect(&o, 2, &["password", "save a copy without"]);
}

#[test]
fn a_file_that_is_not_a_spreadsheet() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("report.xlsx");
    std::fs::write(&p, b"%PDF-1.4 this is a PDF renamed").unwrap();
    expect(&run(&p), 2, &["report.xlsx", "not a workbook"]);
    let p = dir.path().join("notes.txt");
    std::fs::write(&p, b"QE 85").unwrap();
    expect(&run(&p), 2, &["notes.txt", "unknown file type", ".xlsx"]);
}

#[test]
fn a_crafted_workbook_too_large_to_load() {
    // An .ods whose one cell is repeated a billion times: refused before calamine allocates.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("huge.ods");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
    zip.start_file("content.xml", zip::write::SimpleFileOptions::default())
        .unwrap();
    zip.write_all(
        b"<office:document-content><office:body><office:spreadsheet><table:table \
          table:name=\"Input\"><table:table-row><table:table-cell \
          table:number-columns-repeated=\"1000000000\" office:value-type=\"float\" \
          office:value=\"1\"/></table:table-row></table:table></office:spreadsheet>\
          </office:body></office:document-content>",
    )
    .unwrap();
    zip.finish().unwrap();
    expect(&run(&p), 2, &["huge.ods", "cells"]);
}

#[test]
fn a_workbook_without_an_input_sheet() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("other.xlsx");
    let mut wb = rust_xlsxwriter::Workbook::new();
    wb.add_worksheet().write_string(0, 0, "budget").unwrap();
    wb.save(&p).unwrap();
    expect(&run(&p), 2, &["no input sheet", "Input"]);
}

#[test]
fn a_missing_label() {
    let dir = tempfile::tempdir().unwrap();
    let p = template_with(dir.path(), "no-label", &[("B30", None)]);
    expect(&run(&p), 2, &["Initial Altitude", "Input"]);
}

#[test]
fn text_where_a_number_belongs() {
    let dir = tempfile::tempdir().unwrap();
    let p = template_with(
        dir.path(),
        "text",
        &[(
            "C30",
            Some("<c r=\"C30\" t=\"inlineStr\"><is><t>about 1900</t></is></c>"),
        )],
    );
    expect(
        &run(&p),
        2,
        &["Input!C30", "Initial Altitude", "\"about 1900\"", "number"],
    );
}

#[test]
fn excel_error_cells() {
    let dir = tempfile::tempdir().unwrap();
    for (code, formula) in [("#N/A", "NA()"), ("#DIV/0!", "1/0"), ("#VALUE!", "\"a\"+1")] {
        let xml = format!("<c r=\"C30\" t=\"e\"><f>{formula}</f><v>{code}</v></c>");
        let p = template_with(dir.path(), "errors", &[("C30", Some(&xml))]);
        expect(&run(&p), 2, &["Input!C30", code]);
    }
}

#[test]
fn empty_or_one_row_tables() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "empty-drag", |d| d.stages[0].drag.clear());
    expect(&run(&p), 2, &["stages[0].drag", "empty"]);
    let p = deck_file(dir.path(), "one-row-thrust", |d| {
        d.stages[0].thrust.truncate(1)
    });
    expect(&run(&p), 2, &["stages[0].thrust", "thrust"]);
}

#[test]
fn time_or_mach_not_increasing() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "time", |d| d.stages[0].thrust[3].time_s = 0.0);
    expect(&run(&p), 2, &["stages[0].thrust[3]", "increase"]);
    let p = deck_file(dir.path(), "mach", |d| d.stages[0].drag[3].mach = 0.0);
    expect(&run(&p), 2, &["stages[0].drag[3]", "increase"]);
}

#[test]
fn negative_or_zero_weights_areas_diameters_steps() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [Case; 4] = [
        ("stages[0].structure_weight_lb", |d| {
            d.stages[0].structure_weight_lb = -5.0
        }),
        ("stages[0].reference_area_ft2", |d| {
            d.stages[0].reference_area_ft2 = 0.0
        }),
        ("chutes.main.diameter_ft", |d| {
            d.chutes.main.diameter_ft = 0.0
        }),
        ("steps.general_s", |d| d.steps.general_s = 0.0),
    ];
    for (field, edit) in cases {
        let p = deck_file(dir.path(), "bad", edit);
        expect(&run(&p), 2, &[field]);
    }
}

#[test]
fn phases_that_cannot_follow_each_other() {
    // A launcher phase after an air launch's coast overlaps it: the launcher is on the ground.
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "overlap", |d| {
        *d = skyaero::example::air_launch();
        d.phases[2].enabled = true;
    });
    expect(&run(&p), 2, &["phase 3", "set phase 3 FALSE"]);
}

#[test]
fn a_stage_enabled_without_thrust_data() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "no-thrust", |d| {
        for t in &mut d.stages[0].thrust {
            t.thrust_lbf = 0.0;
        }
    });
    expect(&run(&p), 2, &["stage 1", "no thrust table"]);
}

#[test]
fn no_enabled_phase() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "no-phase", |d| {
        for ph in &mut d.phases {
            ph.enabled = false;
        }
    });
    expect(&run(&p), 2, &["no phase is enabled"]);
}

#[test]
fn absurd_values() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [Case; 3] = [
        ("site.latitude_deg", |d| d.site.latitude_deg = 120.0),
        ("initial.quadrant_elevation_deg", |d| {
            d.initial.quadrant_elevation_deg = 0.0
        }),
        ("site.launch_temperature_f", |d| {
            d.site.launch_temperature_f = -500.0
        }),
    ];
    for (field, edit) in cases {
        let p = deck_file(dir.path(), "absurd", edit);
        expect(&run(&p), 2, &[field, "must be in"]);
    }
}

// ---- refused outputs: exit 2 ----

#[test]
fn an_output_equal_to_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "deck", |_| {});
    let o = skyaero(&["run", s(&p), "--json", s(&p)]);
    expect(&o, 2, &["refusing", "deck.json", "input"]);
}

#[test]
fn an_output_directory_missing_or_read_only() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "deck", |_| {});
    let o = skyaero(&[
        "run",
        s(&p),
        "-o",
        s(&dir.path().join("nope").join("r.xlsx")),
    ]);
    expect(&o, 2, &["nope", "does not exist"]);
    let o = skyaero(&["run", s(&p), "-o", "/sys/r.xlsx"]);
    expect(&o, 2, &["/sys", "not writable"]);
}

#[test]
fn an_existing_file_that_is_not_a_skyaero_result() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "deck", |_| {});
    let theirs = dir.path().join("budget.xlsx");
    std::fs::copy("templates/skyaero-template.xlsx", &theirs).unwrap();
    let o = skyaero(&["run", s(&p), "-o", s(&theirs)]);
    expect(&o, 2, &["refusing to replace", "budget.xlsx", "--force"]);
}

#[test]
fn an_output_format_skyaero_cannot_write() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "deck", |_| {});
    let o = skyaero(&["run", s(&p), "-o", s(&dir.path().join("r.ods"))]);
    expect(&o, 2, &["r.ods", ".xlsx"]);
}

#[test]
fn two_outputs_naming_one_file() {
    let dir = tempfile::tempdir().unwrap();
    let json = deck_file(dir.path(), "rocket", |_| {});
    let xlsx = dir.path().join("rocket.xlsx");
    std::fs::copy("samples/manual-single-stage.xlsx", &xlsx).unwrap();
    // Both inputs' workbooks would be rocket.skyaero.xlsx.
    let o = skyaero(&["batch", s(&json), s(&xlsx), "--outputs"]);
    expect(
        &o,
        2,
        &["rocket.skyaero.xlsx", "two outputs", "its own file"],
    );
}

#[cfg(unix)]
#[test]
fn a_hard_link_to_the_input_as_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "deck", |_| {});
    let link = dir.path().join("link.json");
    std::fs::hard_link(&p, &link).unwrap();
    let o = skyaero(&["run", s(&p), "--json", s(&link), "--force"]);
    expect(&o, 2, &["refusing", "link.json", "input"]);
}

#[test]
fn a_folder_given_as_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let o = skyaero(&["run", s(dir.path())]);
    expect(&o, 2, &["is a folder", "skyaero batch"]);
}

#[test]
fn a_converter_value_that_overflows() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("big.csv");
    std::fs::write(&csv, "time (s),thrust (kgf)\n0,0\n0.5,1e308\n1,0\n").unwrap();
    let o = skyaero(&["convert", "thrust", s(&csv)]);
    expect(&o, 2, &["big.csv:3", "1e308", "not finite"]);
    assert!(o.stdout.is_empty(), "no table is printed");
}

#[test]
fn a_wind_faster_than_any_real_wind() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("w.csv");
    std::fs::write(
        &csv,
        "altitude_m,speed_kt,direction_deg\n0,10,270\n500,9999,90\n",
    )
    .unwrap();
    let o = skyaero(&["convert", "wind", s(&csv)]);
    expect(&o, 2, &["w.csv:3", "faster than any real wind", "9999"]);
}

#[test]
fn an_uncertainty_model_that_varies_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let u = dir.path().join("u.toml");
    std::fs::write(&u, "").unwrap();
    let o = skyaero(&[
        "dispersion",
        "samples/manual-single-stage.xlsx",
        "--runs",
        "2",
        "--uncertainties",
        s(&u),
        "-o",
        s(&dir.path().join("d.xlsx")),
    ]);
    expect(
        &o,
        2,
        &["u.toml", "no uncertainty is given", "[[uncertainty]]"],
    );
}

#[test]
fn a_compare_tolerance_that_cannot_be_met() {
    let o = skyaero(&[
        "compare",
        "samples/manual-single-stage.xlsx",
        "--tol-rel",
        "NaN",
    ]);
    expect(&o, 2, &["--tol-rel", "finite number ≥ 0"]);
}

#[test]
fn a_shard_cut_short() {
    let dir = tempfile::tempdir().unwrap();
    let mut parts = Vec::new();
    for k in 0..2 {
        let out = dir.path().join(format!("part{k}.xlsx"));
        let o = skyaero(&[
            "dispersion",
            "samples/manual-single-stage.xlsx",
            "--uncertainties",
            "samples/manual-uncertainties.toml",
            "--runs",
            "4",
            "--shard",
            &format!("{k}/2"),
            "-o",
            s(&out),
        ]);
        assert!(o.status.success(), "{}", text(&o));
        parts.push(dir.path().join(format!("part{k}.runs.csv")));
    }
    let runs = std::fs::read_to_string(&parts[0]).unwrap();
    let kept: Vec<&str> = runs.lines().collect();
    std::fs::write(&parts[0], kept[..kept.len() - 1].join("\n") + "\n").unwrap();
    let o = skyaero(&[
        "dispersion",
        "merge",
        s(&parts[0]),
        s(&parts[1]),
        "-o",
        s(&dir.path().join("all.xlsx")),
    ]);
    expect(
        &o,
        2,
        &["part0.runs.csv is short", "shard 0 holds 1 of its 2 runs"],
    );
}

// ---- physical failures: exit 1 ----

#[test]
fn thrust_never_exceeding_weight() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "weak", |d| {
        for t in &mut d.stages[0].thrust {
            t.thrust_lbf *= 0.05;
        }
    });
    expect(
        &run(&p),
        1,
        &["never left the launcher", "check the thrust table"],
    );
}

#[test]
fn the_simulated_time_bound() {
    let dir = tempfile::tempdir().unwrap();
    let p = deck_file(dir.path(), "bound", |d| d.options.max_time_s = 10.0);
    expect(&run(&p), 1, &["no impact within 10 s", "max_time_s"]);
}

// ---- questionable but usable: exit 0 with warnings ----

#[test]
fn questionable_input_runs_with_warnings() {
    // A cached white cell that disagrees with the model's value (here the earth radius the
    // manual prints) is reported, naming the cell, and the run goes on.
    let dir = tempfile::tempdir().unwrap();
    // A deck file carries the workbook's white cells beside the deck, under "cached".
    let p = deck_file(dir.path(), "cached", |_| {});
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    v["cached"] = serde_json::json!({"launch_site_earth_radius_ft": 20_902_678.394});
    std::fs::write(&p, v.to_string()).unwrap();
    let o = run(&p);
    expect(&o, 0, &["warning", "20902678.394"]);
}
