//! The output policy on the many-run commands: `dispersion`, `dispersion merge` and
//! `batch`. Every output — workbook, runs CSV, summary, JSON, per-file workbooks — is checked
//! before the first flight: a user's file at any of them is refused (exit 2) and left byte for
//! byte, and nothing else is written; `--force` replaces it; the command's own earlier results
//! are replaced without it; an output naming an input is refused even with `--force`.

use crate::support::{s, skyaero, text};

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Output;

const UNCERTAINTIES: &str = "samples/manual-uncertainties.toml";

/// Every file of a directory (recursively) with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(p.clone(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", text(o));
}

/// Exit 2, the file named, no panic, and — the work was never started — no statistics printed.
fn refused(o: &Output, needles: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "{}", text(o));
    for n in needles {
        assert!(text(o).contains(n), "expected {n:?} in: {}", text(o));
    }
    assert!(!text(o).contains("panicked"), "{}", text(o));
    assert!(!text(o).contains("ellipse"), "nothing flown: {}", text(o));
    assert!(!text(o).contains(" flew"), "nothing flown: {}", text(o));
}

/// Files a user made that sit where a result of each format would go.
fn users_file(path: &Path) {
    let ext = path.extension().unwrap().to_str().unwrap();
    match ext {
        "xlsx" => {
            std::fs::copy("samples/rockoon.xlsx", path).unwrap();
        }
        // A user's table that happens to carry an apogee column is not ours.
        "csv" => std::fs::write(path, "run,apogee_ft\n1,17000\n").unwrap(),
        "json" => std::fs::write(path, "{\"apogee\": 17000, \"runs\": 3}\n").unwrap(),
        _ => unreachable!("{ext}"),
    }
}

/// A directory with the user's workbook `r.xlsx`.
fn workspace() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("r.xlsx");
    std::fs::copy("samples/manual-single-stage.xlsx", &input).unwrap();
    (dir, input)
}

fn study(input: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "dispersion",
        s(input),
        "--runs",
        "4",
        "--uncertainties",
        UNCERTAINTIES,
        "-j",
        "1",
    ];
    args.extend_from_slice(extra);
    skyaero(&args)
}

#[test]
fn dispersion_refuses_a_users_file_at_each_output_and_force_replaces_it() {
    for name in ["r.dispersion.xlsx", "r.dispersion.runs.csv", "r.json"] {
        let (dir, input) = workspace();
        let json = dir.path().join("r.json");
        let target = dir.path().join(name);
        users_file(&target);
        let before = snapshot(dir.path());
        let o = study(&input, &["--json", s(&json)]);
        refused(&o, &[name, "--force"]);
        assert_eq!(snapshot(dir.path()), before, "{name}: nothing written");

        let o = study(&input, &["--json", s(&json), "--force"]);
        ok(&o);
        assert_ne!(std::fs::read(&target).unwrap(), before[&target], "{name}");
        // Now it is our result: the next run replaces it without --force.
        ok(&study(&input, &["--json", s(&json)]));
    }
}

#[test]
fn dispersion_replaces_its_own_results_without_force() {
    let (dir, input) = workspace();
    let json = dir.path().join("study.json");
    let out = dir.path().join("study.xlsx");
    ok(&study(&input, &["-o", s(&out), "--json", s(&json)]));
    let first = snapshot(dir.path());
    assert!(first.contains_key(&dir.path().join("study.runs.csv")));
    let o = study(&input, &["-o", s(&out), "--json", s(&json), "--seed", "2"]);
    ok(&o);
    let second = snapshot(dir.path());
    assert_eq!(
        first.keys().collect::<Vec<_>>(),
        second.keys().collect::<Vec<_>>()
    );
    assert_ne!(first[&json], second[&json], "the new seed's statistics");
}

#[test]
fn dispersion_output_naming_an_input_is_refused_even_with_force() {
    let (dir, input) = workspace();
    // Uncertainties as JSON: the one input the --json report could name.
    let u = dir.path().join("u.json");
    std::fs::write(
        &u,
        r#"{"uncertainty": [{"parameter": "azimuth", "sigma": 1.0}]}"#,
    )
    .unwrap();
    let before = snapshot(dir.path());
    let o = study(&input, &["-o", s(&input), "--force"]);
    refused(&o, &["it is the input", "r.xlsx"]);
    let o = skyaero(&[
        "dispersion",
        s(&input),
        "--runs",
        "4",
        "--uncertainties",
        s(&u),
        "--json",
        s(&u),
        "--force",
    ]);
    refused(&o, &["it is the input", "u.json"]);
    assert_eq!(snapshot(dir.path()), before);
    // The same file as an uncertainties input and a report elsewhere is fine.
    let o = skyaero(&[
        "dispersion",
        s(&input),
        "--runs",
        "4",
        "--uncertainties",
        s(&u),
        "--json",
        s(&dir.path().join("report.json")),
    ]);
    ok(&o);
}

#[test]
fn dispersion_into_a_missing_directory_is_refused_before_flying() {
    let (dir, input) = workspace();
    let before = snapshot(dir.path());
    let missing = dir.path().join("no-such").join("out.xlsx");
    let o = study(&input, &["-o", s(&missing)]);
    refused(&o, &["does not exist"]);
    let o = study(
        &input,
        &["--json", s(&dir.path().join("nope").join("s.json"))],
    );
    refused(&o, &["does not exist"]);
    assert_eq!(snapshot(dir.path()), before);
}

/// Two shards of a study of `input`, their workbooks returned.
fn shards(input: &Path) -> [PathBuf; 2] {
    for k in ["0/2", "1/2"] {
        ok(&study(input, &["--shard", k]));
    }
    ["0", "1"].map(|k| input.with_file_name(format!("r.dispersion-{k}-of-2.xlsx")))
}

fn merge(shards: &[PathBuf], extra: &[&str]) -> Output {
    let mut args = vec!["dispersion", "merge"];
    args.extend(shards.iter().map(|p| s(p)));
    args.extend_from_slice(extra);
    skyaero(&args)
}

#[test]
fn merge_refuses_a_users_file_at_each_output_and_force_replaces_it() {
    for name in ["m.xlsx", "m.runs.csv", "m.json"] {
        let (dir, input) = workspace();
        let parts = shards(&input);
        let (out, json) = (dir.path().join("m.xlsx"), dir.path().join("m.json"));
        let target = dir.path().join(name);
        users_file(&target);
        let before = snapshot(dir.path());
        let o = merge(&parts, &["-o", s(&out), "--json", s(&json)]);
        refused(&o, &[name, "--force"]);
        assert_eq!(snapshot(dir.path()), before, "{name}: nothing written");
        ok(&merge(
            &parts,
            &["-o", s(&out), "--json", s(&json), "--force"],
        ));
        assert_ne!(std::fs::read(&target).unwrap(), before[&target]);
        ok(&merge(&parts, &["-o", s(&out), "--json", s(&json)]));
    }
}

#[test]
fn merge_onto_a_shard_or_into_a_missing_directory_is_refused() {
    let (dir, input) = workspace();
    let parts = shards(&input);
    let before = snapshot(dir.path());
    let o = merge(&parts, &["-o", s(&parts[0]), "--force"]);
    refused(&o, &["it is the input"]);
    // The merged runs file would be the shard's own runs file.
    let runs = parts[1].with_extension("runs.csv");
    let o = merge(&[parts[0].clone(), runs], &["-o", s(&parts[1]), "--force"]);
    refused(&o, &["it is the input"]);
    let o = merge(&parts, &["-o", s(&dir.path().join("none").join("m.xlsx"))]);
    refused(&o, &["does not exist"]);
    assert_eq!(snapshot(dir.path()), before);
}

/// A folder of two of the user's decks to batch: `a.xlsx` and `b.json`.
fn batch_folder() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        "samples/manual-single-stage.xlsx",
        dir.path().join("a.xlsx"),
    )
    .unwrap();
    let deck = skyaero::example::manual_single_stage();
    std::fs::write(dir.path().join("b.json"), deck.to_json()).unwrap();
    dir
}

fn batch(dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["batch", s(dir), "-j", "1"];
    args.extend_from_slice(extra);
    skyaero(&args)
}

#[test]
fn batch_refuses_a_users_file_at_each_output_and_force_replaces_it() {
    for name in ["sum.xlsx", "sum.csv", "rows.json", "a.skyaero.xlsx"] {
        let dir = batch_folder();
        let out = tempfile::tempdir().unwrap();
        let (d, o_dir) = (dir.path(), out.path());
        let summary = o_dir.join(if name == "sum.csv" { name } else { "sum.xlsx" });
        let json = o_dir.join("rows.json");
        let args = ["--summary", s(&summary), "--json", s(&json), "--outputs"];
        // --outputs writes each input's workbook beside it; the rest go to their own folder.
        let target = if name == "a.skyaero.xlsx" {
            d.join(name)
        } else {
            o_dir.join(name)
        };
        users_file(&target);
        let users = std::fs::read(&target).unwrap();
        let before = (snapshot(d), snapshot(o_dir));
        let o = batch(d, &args);
        refused(&o, &[name, "--force"]);
        assert_eq!(
            (snapshot(d), snapshot(o_dir)),
            before,
            "{name}: nothing written"
        );

        let mut forced = args.to_vec();
        forced.push("--force");
        ok(&batch(d, &forced));
        assert_ne!(std::fs::read(&target).unwrap(), users, "{name}");
        ok(&batch(d, &args));
    }
}

#[test]
fn batch_replaces_its_own_results_in_the_folder_it_walks_without_flying_them() {
    let dir = batch_folder();
    let d = dir.path();
    let json = d.join("rows.json");
    for summary in ["sum.xlsx", "sum.csv"] {
        let summary = d.join(summary);
        let args = ["--summary", s(&summary), "--json", s(&json), "--outputs"];
        for _ in 0..2 {
            let o = batch(d, &args);
            ok(&o);
            assert!(text(&o).contains("2 files: 2 flew"), "{}", text(&o));
        }
    }
    let rows: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("rows.json")).unwrap()).unwrap();
    assert_eq!(rows.as_array().unwrap().len(), 2);
}

#[test]
fn batch_output_naming_an_input_is_refused_even_with_force() {
    let dir = batch_folder();
    let d = dir.path();
    let before = snapshot(d);
    let a = d.join("a.xlsx");
    let b = d.join("b.json");
    for args in [
        vec!["--summary", s(&a), "--force"],
        vec!["--json", s(&b), "--force"],
    ] {
        refused(&batch(d, &args), &["it is the input"]);
    }
    // A user's workbook inside the folder being batched is one of its inputs.
    std::fs::copy("samples/rockoon.xlsx", d.join("sum.xlsx")).unwrap();
    let o = batch(d, &["--summary", s(&d.join("sum.xlsx")), "--force"]);
    refused(&o, &["it is the input"]);
    std::fs::remove_file(d.join("sum.xlsx")).unwrap();
    // Two inputs whose workbooks would be one file.
    std::fs::copy(&a, d.join("b.xlsx")).unwrap();
    let o = skyaero(&["batch", s(&b), s(&d.join("b.xlsx")), "--outputs", "--force"]);
    refused(&o, &["b.skyaero.xlsx", "two outputs"]);
    std::fs::remove_file(d.join("b.xlsx")).unwrap();
    assert_eq!(snapshot(d), before);
}

#[test]
fn batch_into_a_missing_directory_is_refused_before_flying() {
    let dir = batch_folder();
    let d = dir.path();
    let before = snapshot(d);
    let missing = d.join("none");
    for args in [
        vec!["--summary", s(&missing.join("s.xlsx"))],
        vec!["--json", s(&missing.join("s.json")), "--outputs"],
    ] {
        refused(&batch(d, &args), &["does not exist"]);
    }
    assert_eq!(snapshot(d), before);
}
