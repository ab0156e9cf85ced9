//! The output policy end to end: what a new user met, each as a test. No command
//! destroys a user's file; every output's format follows its extension; a command fails whole
//! (exit 2, nothing written) or succeeds whole.

use crate::support::{s, skyaero, text};

use std::path::{Path, PathBuf};
use std::process::Output;

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn refused(o: &Output, needle: &str) {
    assert_eq!(o.status.code(), Some(2), "{}", text(o));
    assert!(
        text(o).contains(needle),
        "expected {needle:?} in: {}",
        text(o)
    );
    assert!(!text(o).contains("panicked"), "{}", text(o));
}

/// A workbook the user filled in: the template with a changed title cell.
fn users_workbook(dir: &Path, name: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::copy("samples/two-stage-dart.xlsx", &p).unwrap();
    p
}

#[test]
fn template_onto_an_existing_workbook_is_refused_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let mine = users_workbook(dir.path(), "my-rocket.xlsx");
    let before = std::fs::read(&mine).unwrap();
    let o = skyaero(&["template", "-o", s(&mine)]);
    refused(&o, "--force");
    assert!(text(&o).contains("my-rocket.xlsx"), "{}", text(&o));
    assert_eq!(
        std::fs::read(&mine).unwrap(),
        before,
        "the user's inputs survive"
    );
    let o = skyaero(&["template", "-o", s(&mine), "--force"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_ne!(std::fs::read(&mine).unwrap(), before);
}

#[test]
fn a_template_is_written_in_the_format_its_name_says_or_refused() {
    let dir = tempfile::tempdir().unwrap();
    for bad in ["x.ods", "x.xls", "x.xlsm", "x.csv", "x"] {
        let p = dir.path().join(bad);
        let o = skyaero(&["template", "-o", s(&p)]);
        refused(&o, "cannot write");
        assert!(
            text(&o).contains(".xlsx"),
            "names the format to use: {}",
            text(&o)
        );
    }
    assert!(files(dir.path()).is_empty(), "{:?}", files(dir.path()));
    // .json and .toml templates are decks that run.
    for deck in ["t.json", "t.toml"] {
        let p = dir.path().join(deck);
        let o = skyaero(&["template", "-o", s(&p)]);
        assert!(o.status.success(), "{}", text(&o));
        let out = dir.path().join(format!("{deck}.xlsx"));
        let o = skyaero(&["run", s(&p), "-o", s(&out)]);
        assert!(o.status.success(), "{deck}: {}", text(&o));
    }
}

#[test]
fn run_json_onto_a_deck_is_refused_and_onto_its_own_summary_replaces_it() {
    let dir = tempfile::tempdir().unwrap();
    let other_deck = dir.path().join("deck.json");
    let o = skyaero(&["template", "-o", s(&other_deck)]);
    assert!(o.status.success(), "{}", text(&o));
    let before = std::fs::read(&other_deck).unwrap();
    let input = users_workbook(dir.path(), "r.xlsx");
    let o = skyaero(&["run", s(&input), "--json", s(&other_deck)]);
    refused(&o, "not a skyaero JSON summary");
    assert_eq!(std::fs::read(&other_deck).unwrap(), before);
    assert_eq!(
        files(dir.path()),
        vec!["deck.json", "r.xlsx"],
        "nothing written"
    );

    let summary = dir.path().join("summary.json");
    for _ in 0..2 {
        let o = skyaero(&["run", s(&input), "--json", s(&summary)]);
        assert!(
            o.status.success(),
            "a re-run replaces its own results: {}",
            text(&o)
        );
    }
    let o = skyaero(&["run", s(&input), "--json", s(&other_deck), "--force"]);
    assert!(o.status.success(), "{}", text(&o));
}

#[test]
fn run_csv_onto_the_input_fails_whole_before_writing_anything() {
    let dir = tempfile::tempdir().unwrap();
    let input = users_workbook(dir.path(), "r.xlsx");
    let before = std::fs::read(&input).unwrap();
    let o = skyaero(&["run", s(&input), "--csv", s(&input)]);
    refused(&o, "r.xlsx");
    assert!(
        !text(&o).contains("apogee"),
        "no work was done: {}",
        text(&o)
    );
    assert_eq!(
        files(dir.path()),
        vec!["r.xlsx"],
        "not even the output workbook"
    );
    assert_eq!(std::fs::read(&input).unwrap(), before);
}

#[test]
fn convert_into_a_json_deck_writes_a_json_deck_that_runs() {
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("deck.json");
    assert!(skyaero(&["template", "-o", s(&deck)]).status.success());
    let new = dir.path().join("new.json");
    let o = skyaero(&[
        "convert",
        "thrust",
        "tests/data/AeroTech_K1000T.eng",
        "--into",
        s(&deck),
        "--stage",
        "1",
        "-o",
        s(&new),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let written = skyaero::Deck::from_json(&std::fs::read_to_string(&new).unwrap())
        .expect("new.json is a JSON deck");
    assert!(
        written.stages[0].motor_name.contains("K1000"),
        "{}",
        written.stages[0].motor_name
    );
    let o = skyaero(&["run", s(&new), "-o", s(&dir.path().join("new.xlsx"))]);
    assert!(o.status.success(), "{}", text(&o));
    // The output is the user's deck from now on: a second conversion onto it is refused.
    let o = skyaero(&[
        "convert",
        "thrust",
        "tests/data/AeroTech_K1000T.eng",
        "--into",
        s(&deck),
        "--stage",
        "1",
        "-o",
        s(&new),
    ]);
    refused(&o, "--force");
}

#[test]
fn convert_output_in_a_format_it_cannot_write_is_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let deck = dir.path().join("deck.xlsx");
    assert!(skyaero(&["template", "-o", s(&deck)]).status.success());
    let out = dir.path().join("new.ods");
    let o = skyaero(&[
        "convert",
        "drag",
        "tests/data/calisto_powerOnDragCurve.csv",
        "--cp-base",
        "0.15",
        "--into",
        s(&deck),
        "--stage",
        "1",
        "-o",
        s(&out),
    ]);
    refused(&o, "a .ods file");
    assert!(
        !text(&o).contains("rows, Mach"),
        "refused before converting: {}",
        text(&o)
    );
    assert!(!out.exists());
}

#[test]
fn compare_onto_its_own_input_refuses_before_printing() {
    let dir = tempfile::tempdir().unwrap();
    let input = users_workbook(dir.path(), "a.xlsx");
    let out = dir.path().join("a.skyaero.xlsx");
    assert!(
        skyaero(&["run", s(&input), "--vba-compatible", "-o", s(&out)])
            .status
            .success()
    );
    let before = std::fs::read(&out).unwrap();
    let o = skyaero(&["compare", s(&out), "--ours", s(&out), "-o", s(&out)]);
    refused(&o, "it is the input");
    assert!(o.stdout.is_empty(), "nothing printed: {}", text(&o));
    assert_eq!(std::fs::read(&out).unwrap(), before);
}

#[test]
fn a_rerun_replaces_its_own_result_but_not_a_users_file_of_that_name() {
    let dir = tempfile::tempdir().unwrap();
    let input = users_workbook(dir.path(), "rocket.xlsx");
    for _ in 0..2 {
        let o = skyaero(&["run", s(&input)]);
        assert!(o.status.success(), "{}", text(&o));
    }
    let default = dir.path().join("rocket.skyaero.xlsx");
    // A workbook of the user's that happens to carry the result's name.
    std::fs::copy("samples/rockoon.xlsx", &default).unwrap();
    let before = std::fs::read(&default).unwrap();
    let o = skyaero(&["run", s(&input)]);
    refused(&o, "not a skyaero result");
    assert_eq!(std::fs::read(&default).unwrap(), before);
    let o = skyaero(&["run", s(&input), "--force"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_ne!(std::fs::read(&default).unwrap(), before);
}

#[test]
fn a_comparison_replaces_an_earlier_comparison() {
    let dir = tempfile::tempdir().unwrap();
    let input = users_workbook(dir.path(), "a.xlsx");
    let ran = dir.path().join("a.skyaero.xlsx");
    assert!(
        skyaero(&["run", s(&input), "--vba-compatible", "-o", s(&ran)])
            .status
            .success()
    );
    let cmp = dir.path().join("cmp.xlsx");
    for _ in 0..2 {
        let o = skyaero(&["compare", s(&ran), "-o", s(&cmp)]);
        assert_ne!(o.status.code(), Some(2), "{}", text(&o));
        assert!(cmp.exists());
    }
}

#[test]
fn a_missing_or_unwritable_output_directory_is_refused_before_work() {
    let dir = tempfile::tempdir().unwrap();
    let input = users_workbook(dir.path(), "r.xlsx");
    let missing = dir.path().join("no-such-dir").join("out.xlsx");
    let o = skyaero(&["run", s(&input), "-o", s(&missing)]);
    refused(&o, "does not exist");
    assert!(!text(&o).contains("apogee"), "{}", text(&o));

    // A directory this process cannot write: permission bits for an ordinary user; root ignores
    // them, so it gets a kernel file system that refuses new files.
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    let mut perms = std::fs::metadata(&ro).unwrap().permissions();
    perms.set_readonly(true);
    std::fs::set_permissions(&ro, perms).unwrap();
    let unwritable = if std::fs::File::create(ro.join("probe")).is_ok() {
        PathBuf::from("/sys")
    } else {
        ro.clone()
    };
    let o = skyaero(&["run", s(&input), "-o", s(&unwritable.join("out.xlsx"))]);
    refused(&o, "not writable");
    let mut perms = std::fs::metadata(&ro).unwrap().permissions();
    #[allow(clippy::permissions_set_readonly_false)]
    perms.set_readonly(false);
    std::fs::set_permissions(&ro, perms).unwrap();
}

#[test]
fn an_output_that_is_a_directory_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let input = users_workbook(dir.path(), "r.xlsx");
    let d = dir.path().join("d.xlsx");
    std::fs::create_dir(&d).unwrap();
    let o = skyaero(&["run", s(&input), "-o", s(&d)]);
    refused(&o, "is a directory");
}

#[test]
fn validate_replaces_its_report_saved_into_the_set_and_does_not_fly_it() {
    let dir = tempfile::tempdir().unwrap();
    for case in ["andromeda.xlsx", "published_rx450.xlsx"] {
        std::fs::copy(
            Path::new("samples/validation").join(case),
            dir.path().join(case),
        )
        .unwrap();
    }
    // A user's file beside the plot where a temporary file was once put.
    let keep = dir.path().join("p.tmp.png");
    std::fs::write(&keep, b"mine").unwrap();
    let report = dir.path().join("report.xlsx");
    let table = dir.path().join("t.md");
    let plot = dir.path().join("p.png");
    for force in [false, true] {
        let mut args = vec![
            "validate",
            s(dir.path()),
            "-o",
            s(&report),
            "--markdown",
            s(&table),
            "--plot",
            s(&plot),
        ];
        // The PNG carries no mark: the second run replaces it only with --force.
        if force {
            args.push("--force");
        }
        let o = skyaero(&args);
        assert!(o.status.success(), "{}", text(&o));
        assert!(
            text(&o).contains("2 cases"),
            "the report is no case: {}",
            text(&o)
        );
    }
    assert_eq!(std::fs::read(&keep).unwrap(), b"mine");
    assert_eq!(
        files(dir.path()),
        vec![
            "andromeda.xlsx",
            "p.png",
            "p.tmp.png",
            "published_rx450.xlsx",
            "report.xlsx",
            "t.md"
        ]
    );
    // A case of the set is still an input.
    let o = skyaero(&[
        "validate",
        s(dir.path()),
        "-o",
        s(&dir.path().join("andromeda.xlsx")),
        "--force",
    ]);
    refused(&o, "it is the input");
}

#[test]
fn convert_output_without_into_is_an_error_not_ignored() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("new.xlsx");
    for args in [
        vec![
            "convert",
            "thrust",
            "tests/data/AeroTech_K1000T.eng",
            "-o",
            s(&out),
        ],
        vec![
            "convert",
            "drag",
            "tests/data/calisto_powerOnDragCurve.csv",
            "--cp-base",
            "0.15",
            "-o",
            s(&out),
        ],
        vec![
            "convert",
            "wind",
            "--power-law",
            "--speed",
            "10",
            "--from-deg",
            "270",
            "-o",
            s(&out),
        ],
    ] {
        let o = skyaero(&args);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains("--into"), "{}", text(&o));
        assert!(o.stdout.is_empty(), "no table printed: {}", text(&o));
    }
    assert!(files(dir.path()).is_empty());
}
