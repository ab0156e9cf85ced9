use super::*;
use crate::deck::example::manual_single_stage;

fn flight() -> crate::sim::Run {
    crate::sim::fly_run(&manual_single_stage()).unwrap()
}

#[test]
fn formats_follow_extensions_in_any_case() {
    assert_eq!(Format::of(Path::new("a/b.XLSX")), Some(Format::Xlsx));
    assert_eq!(Format::of(Path::new("b.json")), Some(Format::Json));
    assert_eq!(Format::of(Path::new("b.Toml")), Some(Format::Toml));
    assert_eq!(Format::of(Path::new("b.csv")), Some(Format::Csv));
    for name in ["b.ods", "b.xls", "b.xlsm", "b", "b.txt"] {
        assert_eq!(Format::of(Path::new(name)), None, "{name}");
    }
}

#[test]
fn our_summary_and_tables_are_recognised_and_a_deck_is_not() {
    let dir = tempfile::tempdir().unwrap();
    let f = flight();
    let summary = dir.path().join("s.json");
    std::fs::write(&summary, crate::report::summary_json(&f)).unwrap();
    let solution = dir.path().join("solution.csv");
    std::fs::write(&solution, crate::report::solution_csv(&f).unwrap()).unwrap();
    let events = dir.path().join("events.csv");
    std::fs::write(&events, crate::report::events_csv(&f).unwrap()).unwrap();
    assert!(is_skyaero_result(&summary, Format::Json));
    assert!(is_skyaero_result(&solution, Format::Csv));
    assert!(is_skyaero_result(&events, Format::Csv));

    let deck = dir.path().join("deck.json");
    std::fs::write(&deck, manual_single_stage().to_json()).unwrap();
    assert!(!is_skyaero_result(&deck, Format::Json));
    let thrust = dir.path().join("thrust.csv");
    std::fs::write(&thrust, "time_s,thrust_lbf\n0,0\n").unwrap();
    assert!(!is_skyaero_result(&thrust, Format::Csv));
    let toml = dir.path().join("d.toml");
    std::fs::write(&toml, manual_single_stage().to_toml().unwrap()).unwrap();
    assert!(!is_skyaero_result(&toml, Format::Toml));
}

#[test]
fn one_file_cannot_be_two_outputs_even_by_another_spelling() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("out.json");
    let b = dir.path().join(".").join("out.json");
    let none: [&Path; 0] = [];
    let mut plan = OutputPlan::new(&none, false);
    plan.file(&a, Kind::Result, &[Format::Json]).unwrap();
    let e = plan.file(&b, Kind::Result, &[Format::Json]).unwrap_err();
    assert!(matches!(e, OutputError::Twice { .. }), "{e}");
}

#[test]
fn a_result_replaces_a_result_but_a_user_file_replaces_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let summary = dir.path().join("s.json");
    std::fs::write(&summary, crate::report::summary_json(&flight())).unwrap();
    let none: [&Path; 0] = [];
    assert!(OutputPlan::new(&none, false)
        .file(&summary, Kind::Result, &[Format::Json])
        .is_ok());
    let e = OutputPlan::new(&none, false)
        .file(&summary, Kind::UserFile, &[Format::Json])
        .unwrap_err();
    assert!(e.to_string().contains("--force"), "{e}");
    assert!(OutputPlan::new(&none, true)
        .file(&summary, Kind::UserFile, &[Format::Json])
        .is_ok());
}

#[test]
fn a_csv_directory_may_be_new_but_not_a_file_or_under_a_missing_parent() {
    let dir = tempfile::tempdir().unwrap();
    let none: [&Path; 0] = [];
    let new = dir.path().join("new");
    let files = OutputPlan::new(&none, false)
        .directory(&new, &["a.csv", "b.csv"], Kind::Result)
        .unwrap();
    assert_eq!(files, vec![new.join("a.csv"), new.join("b.csv")]);
    assert!(!new.exists(), "declaring writes nothing");
    let file = dir.path().join("file.xlsx");
    std::fs::write(&file, b"x").unwrap();
    let e = OutputPlan::new(&none, false)
        .directory(&file, &["a.csv"], Kind::Result)
        .unwrap_err();
    assert!(matches!(e, OutputError::WrongType { .. }), "{e}");
    let deep = dir.path().join("no").join("such");
    let e = OutputPlan::new(&none, false)
        .directory(&deep, &["a.csv"], Kind::Result)
        .unwrap_err();
    assert!(matches!(e, OutputError::MissingDirectory { .. }), "{e}");
}

#[test]
fn nothing_is_left_behind_by_the_checks() {
    let dir = tempfile::tempdir().unwrap();
    let none: [&Path; 0] = [];
    OutputPlan::new(&none, false)
        .file(&dir.path().join("x.xlsx"), Kind::Result, &[Format::Xlsx])
        .unwrap();
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_validation_table_is_recognised_and_other_markdown_and_pngs_are_not() {
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("t.md");
    std::fs::write(&table, crate::validation::markdown(&[])).unwrap();
    assert!(is_skyaero_result(&table, Format::Markdown));
    let notes = dir.path().join("notes.md");
    std::fs::write(&notes, "# My notes\n| Case | x |\n").unwrap();
    assert!(!is_skyaero_result(&notes, Format::Markdown));
    let png = dir.path().join("p.png");
    std::fs::write(&png, b"\x89PNG\r\n\x1a\n").unwrap();
    assert!(!is_skyaero_result(&png, Format::Png));
    assert_eq!(Format::of(Path::new("a.MD")), Some(Format::Markdown));
    assert_eq!(Format::of(Path::new("a.png")), Some(Format::Png));
}

#[test]
fn our_batch_summaries_and_runs_files_are_recognised_and_lookalikes_are_not() {
    use crate::dispersion::{RunsWriter, StudyHeader, Uncertainties};
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, bytes: &[u8]| {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    };
    let rows = vec![crate::batch::fly_file(
        &dir.path().join("missing.xlsx"),
        |_| Ok::<(), std::convert::Infallible>(()),
    )];
    let csv = write(
        "sum.csv",
        crate::batch::summary_csv(&rows).unwrap().as_bytes(),
    );
    let json = write("rows.json", &serde_json::to_vec_pretty(&rows).unwrap());
    let header = StudyHeader {
        title: "t".into(),
        deck_hash: "0123456789abcdef".into(),
        seed: 1,
        runs: 0,
        shard: 0,
        shards: 1,
        exact: false,
        wind: crate::deck::WindComponent::InPlane,
        uncertainties: Uncertainties::default(),
        scenarios: Vec::new(),
        boosters: Vec::new(),
        boundary: false,
    };
    let runs = write(
        "r.runs.csv",
        &RunsWriter::new(Vec::new(), &header)
            .unwrap()
            .finish()
            .unwrap(),
    );
    assert!(is_skyaero_result(&csv, Format::Csv));
    assert!(is_skyaero_result(&json, Format::Json));
    assert!(is_skyaero_result(&runs, Format::Csv));

    // A user's tables and lists that look a little like ours.
    for (name, text) in [
        ("apogee.csv", "run,apogee_ft\n1,17000\n"),
        ("more.csv", "file,status,apogee_ft,notes\na,ok,1,\n"),
        ("fake.csv", "# skyaero-dispersion not json\nrun\n"),
        (
            "comment.csv",
            "# skyaero-dispersion {\"title\": \"t\"}\nrun\n",
        ),
    ] {
        assert!(
            !is_skyaero_result(&write(name, text.as_bytes()), Format::Csv),
            "{name}"
        );
    }
    for (name, text) in [
        ("empty.json", "[]"),
        ("list.json", "[{\"file\": \"a\", \"apogee_ft\": 1}]"),
        ("numbers.json", "[1, 2]"),
        ("report.json", "{\"study\": 1, \"runs\": 2}"),
    ] {
        assert!(
            !is_skyaero_result(&write(name, text.as_bytes()), Format::Json),
            "{name}"
        );
    }
}
