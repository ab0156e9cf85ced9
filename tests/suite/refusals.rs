//! Input that cannot give a meaningful result is refused (exit 2) with a message naming what to
//! change, and the small things a user reads are right: counts, the last line, the shard that
//! is to blame.

use crate::support::{s, skyaero, text};

use std::path::Path;

const SAMPLE: &str = "samples/manual-single-stage.xlsx";
const UNCERTAINTIES: &str = "samples/manual-uncertainties.toml";

#[test]
fn an_empty_uncertainties_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (name, body) in [("u.toml", ""), ("u.json", "{}"), ("c.toml", "# nothing\n")] {
        let u = dir.path().join(name);
        std::fs::write(&u, body).unwrap();
        let out = dir.path().join("d.xlsx");
        let o = skyaero(&[
            "dispersion",
            SAMPLE,
            "--runs",
            "4",
            "--uncertainties",
            s(&u),
            "-o",
            s(&out),
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", text(&o));
        assert!(text(&o).contains("no uncertainty is given"), "{}", text(&o));
        assert!(text(&o).contains(name), "names the file: {}", text(&o));
        assert!(!out.exists());
    }
}

#[test]
fn a_compare_tolerance_that_cannot_be_met_is_refused() {
    for tol in ["NaN", "-1", "inf", "abc"] {
        let o = skyaero(&["compare", SAMPLE, &format!("--tol-rel={tol}")]);
        assert_eq!(o.status.code(), Some(2), "{tol}: {}", text(&o));
        assert!(text(&o).contains("--tol-rel"), "{tol}: {}", text(&o));
    }
}

/// Fly a study of `runs` runs in `shards` shards into `dir`; the shards' runs files.
fn shards(dir: &Path, runs: u32, shards: u32) -> Vec<String> {
    (0..shards)
        .map(|k| {
            let out = dir.join(format!("part{k}.xlsx"));
            let o = skyaero(&[
                "dispersion",
                SAMPLE,
                "--uncertainties",
                UNCERTAINTIES,
                "--runs",
                &runs.to_string(),
                "--shard",
                &format!("{k}/{shards}"),
                "-o",
                s(&out),
            ]);
            assert!(o.status.success(), "{}", text(&o));
            s(&dir.join(format!("part{k}.runs.csv"))).to_string()
        })
        .collect()
}

#[test]
fn merge_names_the_short_shard_not_its_neighbour() {
    let dir = tempfile::tempdir().unwrap();
    let parts = shards(dir.path(), 9, 3);
    // Shard 1 loses its last run (a copy cut short).
    let text1 = std::fs::read_to_string(&parts[1]).unwrap();
    let mut lines: Vec<&str> = text1.lines().collect();
    lines.pop();
    std::fs::write(&parts[1], lines.join("\n") + "\n").unwrap();
    // Given out of order: the message must still name the right file.
    for order in [[0, 1, 2], [2, 0, 1]] {
        let out = dir.path().join("all.xlsx");
        let mut args = vec!["dispersion", "merge"];
        args.extend(order.iter().map(|&k| parts[k].as_str()));
        args.extend(["-o", s(&out)]);
        let o = skyaero(&args);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        let said = text(&o);
        assert!(said.contains("part1.runs.csv"), "{said}");
        assert!(!said.contains("part2.runs.csv"), "{said}");
        assert!(!said.contains("part0.runs.csv"), "{said}");
        assert!(said.contains("short"), "{said}");
        assert!(!out.exists());
    }
}

#[test]
fn merge_reports_no_rate_for_runs_it_did_not_fly() {
    let dir = tempfile::tempdir().unwrap();
    let parts = shards(dir.path(), 4, 2);
    let out = dir.path().join("all.xlsx");
    let o = skyaero(&["dispersion", "merge", &parts[0], &parts[1], "-o", s(&out)]);
    assert!(o.status.success(), "{}", text(&o));
    // No rate (the impact speed's ft/s is no rate).
    assert!(!text(&o).contains("runs/s"), "{}", text(&o));
    assert!(!text(&o).contains("flights/s"), "{}", text(&o));
    assert!(text(&o).contains("4 runs"), "{}", text(&o));
}

#[test]
fn one_run_and_one_file_are_singular() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d.xlsx");
    let o = skyaero(&[
        "dispersion",
        SAMPLE,
        "--uncertainties",
        UNCERTAINTIES,
        "--runs",
        "1",
        "-o",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains(": 1 run ("), "{}", text(&o));
    let o = skyaero(&["batch", SAMPLE]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("1 file:"), "{}", text(&o));
    assert!(!text(&o).contains("1 files"), "{}", text(&o));
}

#[test]
fn angles_ends_on_a_line_that_says_what_its_time_is() {
    let o = skyaero(&["angles", "samples/manual-wind.xlsx", "--downrange", "1500"]);
    assert!(o.status.success(), "{}", text(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let last = stdout.lines().last().unwrap();
    assert!(last.trim_start().starts_with("solved in "), "{last}");
    assert!(
        !stdout
            .lines()
            .any(|l| l.trim().ends_with(" ms") && l.trim().split(' ').count() == 2),
        "{stdout}"
    );
}

#[test]
fn a_folder_given_as_the_input_is_called_a_folder() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("decks.xlsx");
    std::fs::create_dir(&folder).unwrap();
    let o = skyaero(&["run", s(&folder)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("is a folder"), "{}", text(&o));
    assert!(text(&o).contains("skyaero batch"), "{}", text(&o));
    assert!(!text(&o).contains("Invalid argument"), "{}", text(&o));
    for cmd in [
        vec!["inspect", s(&folder)],
        vec!["dispersion", s(&folder), "--runs", "2"],
    ] {
        let o = skyaero(&cmd);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o));
        assert!(text(&o).contains("is a folder"), "{cmd:?}: {}", text(&o));
    }
}

#[test]
fn an_error_about_random_bytes_echoes_little_of_them() {
    let dir = tempfile::tempdir().unwrap();
    let junk = dir.path().join("junk.toml");
    // One long line of printable junk, as a binary file's base64 would be.
    let line: String = (0..20_000u32)
        .map(|i| char::from(b'A' + (i * 7 % 26) as u8))
        .collect();
    std::fs::write(&junk, line).unwrap();
    let o = skyaero(&["run", s(&junk), "-o", s(&dir.path().join("o.xlsx"))]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(o.stderr.len() < 2_000, "{} bytes", o.stderr.len());
    assert!(text(&o).contains("junk.toml"), "{}", text(&o));
}
