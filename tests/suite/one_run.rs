//! One run, one result: every front door flies a deck the same way. `run`, `batch` and a
//! dispersion study's nominal flight report the same predicted impact point for every sample,
//! `batch --outputs` writes the workbook `run` writes, and a study says what its nominal flight
//! says and fails when its runs fail.

use calamine::{open_workbook_auto, Data, Reader};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;

use crate::support::skyaero;

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The sample workbooks, copied into `dir` (outputs are written beside their inputs).
fn samples(dir: &Path) -> Vec<PathBuf> {
    skyaero::example::samples()
        .into_iter()
        .map(|(stem, _)| {
            let to = dir.join(format!("{stem}.xlsx"));
            std::fs::copy(format!("samples/{stem}.xlsx"), &to).unwrap();
            to
        })
        .collect()
}

const KEYS: [&str; 4] = ["downrange_ft", "crossrange_ft", "north_ft", "east_ft"];

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-9, "{what}: {a} vs {b}");
}

#[test]
fn run_batch_and_the_dispersion_nominal_report_the_same_impact_for_every_sample() {
    let dir = tempfile::tempdir().unwrap();
    let inputs = samples(dir.path());
    let batch_json = dir.path().join("batch.json");
    let mut args = vec!["batch", "--json", s(&batch_json)];
    args.extend(inputs.iter().map(|p| s(p)));
    let o = skyaero(&args);
    assert!(o.status.success(), "{}", text(&o));
    let rows = json(&batch_json);
    // One uncertainty of σ = 0: every run is the nominal deck.
    let zero = dir.path().join("zero.toml");
    std::fs::write(
        &zero,
        "[[uncertainty]]\nparameter = \"quadrant_elevation\"\nsigma = 0.0\n",
    )
    .unwrap();
    for (k, input) in inputs.iter().enumerate() {
        let run_json = dir.path().join(format!("run-{k}.json"));
        let o = skyaero(&["run", s(input), "--json", s(&run_json)]);
        assert!(o.status.success(), "{}", text(&o));
        let run = json(&run_json);
        let predicted = &run["impact"];
        let row = &rows[k];
        assert_eq!(row["status"], "ok", "{row}");
        assert_eq!(row["wind"], predicted["wind"], "{}", input.display());
        for key in KEYS {
            let what = format!("{} batch {key}", input.display());
            close(
                row[format!("impact_{key}")].as_f64().unwrap(),
                predicted[key].as_f64().unwrap(),
                &what,
            );
        }
        assert_eq!(
            row["warnings"].as_u64().unwrap() as usize,
            run["warnings"].as_array().unwrap().len()
        );
        close(
            row["apogee_msl_ft"].as_f64().unwrap(),
            run["apogee"]["altitude_ft"].as_f64().unwrap(),
            "apogee",
        );
        let study_json = dir.path().join(format!("study-{k}.json"));
        let out = dir.path().join(format!("study-{k}.xlsx"));
        let o = skyaero(&[
            "dispersion",
            s(input),
            "--runs",
            "1",
            "--exact",
            "--uncertainties",
            s(&zero),
            "-o",
            s(&out),
            "--json",
            s(&study_json),
        ]);
        assert!(o.status.success(), "{}", text(&o));
        let study = json(&study_json);
        let nominal = &study["nominal"]["impact"];
        for key in KEYS {
            let what = format!("{} dispersion nominal {key}", input.display());
            close(
                nominal[key].as_f64().unwrap(),
                predicted[key].as_f64().unwrap(),
                &what,
            );
        }
        // The one exact run with σ = 0 is the nominal flight, in the nominal launcher frame.
        for key in ["downrange_ft", "crossrange_ft"] {
            close(
                study["mean_impact"][key].as_f64().unwrap(),
                predicted[key].as_f64().unwrap(),
                &format!("{} the σ = 0 run's {key}", input.display()),
            );
        }
        // The study prints what the nominal flight warns about, as `run` does: in full, or as
        // the one line of the deck's acknowledgements.
        for w in run["warnings"].as_array().unwrap() {
            let message = w["message"].as_str().unwrap();
            let code = w["code"].as_str().unwrap();
            let said = text(&o);
            if w["acknowledged"].as_bool().unwrap() {
                assert!(
                    said.lines()
                        .any(|l| l.contains("acknowledged in the deck") && l.contains(code)),
                    "{}: the study does not acknowledge {code}: {said}",
                    input.display()
                );
                assert!(!said.contains(message), "{}: {said}", input.display());
            } else {
                assert!(
                    said.contains(message),
                    "{}: the study does not print {message}",
                    input.display()
                );
            }
        }
    }
}

/// Every sheet of a workbook: its name and its cells as text.
fn cells(path: &Path) -> Vec<(String, Vec<Vec<String>>)> {
    let mut wb = open_workbook_auto(path).unwrap();
    let names = wb.sheet_names().to_vec();
    names
        .into_iter()
        .map(|name| {
            let range = wb.worksheet_range(&name).unwrap();
            let rows = range
                .rows()
                .map(|r| {
                    r.iter()
                        .map(|c| match c {
                            Data::Float(f) => format!("{:e}", f),
                            other => other.to_string(),
                        })
                        .collect()
                })
                .collect();
            (name, rows)
        })
        .collect()
}

#[test]
fn batch_outputs_are_the_workbooks_run_writes() {
    let dir = tempfile::tempdir().unwrap();
    let one = dir.path().join("one");
    let two = dir.path().join("two");
    for d in [&one, &two] {
        std::fs::create_dir(d).unwrap();
    }
    for stem in ["manual-wind", "two-stage-dart"] {
        let a = one.join(format!("{stem}.xlsx"));
        let b = two.join(format!("{stem}.xlsx"));
        std::fs::copy(format!("samples/{stem}.xlsx"), &a).unwrap();
        std::fs::copy(format!("samples/{stem}.xlsx"), &b).unwrap();
        let o = skyaero(&["run", s(&a)]);
        assert!(o.status.success(), "{}", text(&o));
        let o = skyaero(&["batch", "--outputs", s(&b)]);
        assert!(o.status.success(), "{}", text(&o));
        let ran = cells(&one.join(format!("{stem}.skyaero.xlsx")));
        let batched = cells(&two.join(format!("{stem}.skyaero.xlsx")));
        let names = |w: &[(String, Vec<Vec<String>>)]| -> Vec<String> {
            w.iter().map(|(n, _)| n.clone()).collect()
        };
        assert_eq!(names(&ran), names(&batched), "{stem}");
        for ((name, a), (_, b)) in ran.iter().zip(&batched) {
            assert_eq!(a, b, "{stem}: sheet {name} differs");
        }
    }
}

#[test]
fn a_study_whose_runs_fail_exits_one_and_lists_them() {
    let dir = tempfile::tempdir().unwrap();
    let u = dir.path().join("hot.toml");
    // Launch temperatures uniform over ±1.7 million °F: validation refuses all but a few in a
    // million (it takes −150 to 200 °F), so every one of these ten runs fails.
    std::fs::write(
        &u,
        "[[uncertainty]]\nparameter = \"launch_temperature\"\nsigma = 1e6\ndistribution = \"uniform\"\n",
    )
    .unwrap();
    let out = dir.path().join("hot.xlsx");
    let json_path = dir.path().join("hot.json");
    let o = skyaero(&[
        "dispersion",
        "samples/manual-single-stage.xlsx",
        "--runs",
        "10",
        "--uncertainties",
        s(&u),
        "-o",
        s(&out),
        "--json",
        s(&json_path),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let report = json(&json_path);
    assert_eq!(report["runs"]["failed"], 10, "{report}");
    for run in 0..10 {
        assert!(
            text(&o).contains(&format!("failed run {run}: ")),
            "run {run} is not listed: {}",
            text(&o)
        );
    }
    // The runs that failed are in the runs file, with their errors naming the cell.
    let runs = std::fs::read_to_string(dir.path().join("hot.runs.csv")).unwrap();
    assert_eq!(runs.matches(",failed,").count(), 10);
    assert!(runs.contains("Input!"), "{runs}");
}

#[test]
fn a_study_that_must_fail_is_refused_before_flying() {
    let dir = tempfile::tempdir().unwrap();
    // A deck whose motor cannot lift it: every run starts from it.
    let mut deck = skyaero::example::manual_single_stage();
    deck.stages[0].structure_weight_lb = 5_000.0;
    let input = dir.path().join("heavy.json");
    std::fs::write(&input, deck.to_json()).unwrap();
    let u = dir.path().join("u.toml");
    std::fs::write(
        &u,
        "[[uncertainty]]\nparameter = \"quadrant_elevation\"\nsigma = 0.5\n",
    )
    .unwrap();
    let out = dir.path().join("heavy.xlsx");
    let o = skyaero(&[
        "dispersion",
        s(&input),
        "--runs",
        "100",
        "--uncertainties",
        s(&u),
        "-o",
        s(&out),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("nominal deck does not fly"),
        "{}",
        text(&o)
    );
    assert!(!out.exists() && !dir.path().join("heavy.runs.csv").exists());
    // No runs at all is refused as well.
    let o = skyaero(&[
        "dispersion",
        "samples/manual-single-stage.xlsx",
        "--runs",
        "0",
        "--uncertainties",
        s(&u),
        "-o",
        s(&dir.path().join("none.xlsx")),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--runs 0"), "{}", text(&o));
}

#[test]
fn the_runs_file_carries_each_runs_impact_speed() {
    let dir = tempfile::tempdir().unwrap();
    let u = dir.path().join("u.toml");
    std::fs::write(
        &u,
        "[[uncertainty]]\nparameter = \"cd_scale\"\nsigma = 0.05\n",
    )
    .unwrap();
    let out = dir.path().join("s.xlsx");
    let o = skyaero(&[
        "dispersion",
        "samples/manual-single-stage.xlsx",
        "--runs",
        "5",
        "--uncertainties",
        s(&u),
        "-o",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let runs = std::fs::read_to_string(dir.path().join("s.runs.csv")).unwrap();
    let mut lines = runs.lines().skip(1);
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "impact_speed_fps")
        .unwrap();
    for line in lines {
        let v: f64 = line.split(',').nth(col).unwrap().parse().unwrap();
        // Under drogue and main the manual rocket lands at a few tens of ft/s.
        assert!(v > 5.0 && v < 200.0, "{line}");
    }
}
