//! A command fails whole, even under faults: a write that fails leaves none of its outputs, an
//! interrupt leaves no temporary file, a hard link to the input is the input, and the exit
//! status holds when standard error is a closed pipe.

use crate::support::{s, skyaero, text};

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const SAMPLE: &str = "samples/manual-single-stage.xlsx";

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn deck_in(dir: &Path) -> PathBuf {
    let p = dir.join("m.xlsx");
    std::fs::copy(SAMPLE, &p).unwrap();
    p
}

/// A small file system that is full, mounted at `dir/full` while the guard lives; `None` where
/// mounting is not allowed (not root, or no tmpfs), and the test says so.
struct Full(PathBuf);

impl Full {
    fn mount(dir: &Path) -> Option<Full> {
        let at = dir.join("full");
        std::fs::create_dir(&at).unwrap();
        let mounted = Command::new("mount")
            .args(["-t", "tmpfs", "-o", "size=16k", "tmpfs", s(&at)])
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|st| st.success());
        if !mounted {
            eprintln!("skipped: cannot mount a small tmpfs here (needs root on Linux)");
            return None;
        }
        let full = Full(at);
        // Fill it: a write that fails for space is the point.
        let filler = full.0.join("filler");
        let _ = std::fs::write(&filler, vec![0u8; 64 * 1024]);
        Some(full)
    }
}

impl Drop for Full {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg("-l").arg(&self.0).status();
    }
}

#[test]
fn a_run_whose_json_cannot_be_written_leaves_no_workbook() {
    let dir = tempfile::tempdir().unwrap();
    let deck = deck_in(dir.path());
    let Some(full) = Full::mount(dir.path()) else {
        return;
    };
    let ok = dir.path().join("ok.xlsx");
    let json = full.0.join("o.json");
    let o = skyaero(&["run", s(&deck), "-o", s(&ok), "--json", s(&json)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(!ok.exists(), "the workbook was written: {}", text(&o));
    assert!(text(&o).contains(s(&json)), "names the file: {}", text(&o));
    assert_eq!(names(dir.path()), ["full", "m.xlsx"]);
    assert_eq!(names(&full.0), ["filler"]);
}

#[test]
fn a_dispersion_whose_json_cannot_be_written_leaves_no_workbook_or_runs_file() {
    let dir = tempfile::tempdir().unwrap();
    let deck = deck_in(dir.path());
    let Some(full) = Full::mount(dir.path()) else {
        return;
    };
    let ok = dir.path().join("ok.xlsx");
    let json = full.0.join("o.json");
    let u = "samples/manual-uncertainties.toml";
    let o = skyaero(&[
        "dispersion",
        s(&deck),
        "--runs",
        "8",
        "--uncertainties",
        u,
        "-o",
        s(&ok),
        "--json",
        s(&json),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains(s(&json)), "names the file: {}", text(&o));
    assert_eq!(names(dir.path()), ["full", "m.xlsx"], "{}", text(&o));
}

#[test]
fn run_csv_into_a_new_folder_on_a_full_disk_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let deck = deck_in(dir.path());
    let Some(full) = Full::mount(dir.path()) else {
        return;
    };
    let ok = dir.path().join("ok.xlsx");
    let csv = full.0.join("csv");
    let o = skyaero(&["run", s(&deck), "-o", s(&ok), "--csv", s(&csv)]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("solution.csv"), "{}", text(&o));
    assert!(!ok.exists());
    assert_eq!(
        names(&full.0),
        ["filler"],
        "the created folder is removed too"
    );
}

#[test]
fn a_hard_link_to_the_input_is_refused_as_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let deck = deck_in(dir.path());
    let hard = dir.path().join("hard.xlsx");
    if std::fs::hard_link(&deck, &hard).is_err() {
        eprintln!("skipped: no hard links on this file system");
        return;
    }
    let before = std::fs::read(&deck).unwrap();
    let o = skyaero(&["run", s(&deck), "-o", s(&hard), "--force"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("input"), "{}", text(&o));
    assert_eq!(std::fs::read(&deck).unwrap(), before);
    assert_eq!(std::fs::read(&hard).unwrap(), before);
}

#[test]
fn a_missing_file_exits_2_when_stderr_is_a_closed_pipe() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let st = Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(["run", "no-such-file.xlsx"])
        .stdout(Stdio::null())
        .stderr(writer)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(2));
}

#[test]
fn a_run_exits_0_when_stdout_and_stderr_are_closed_pipes() {
    let dir = tempfile::tempdir().unwrap();
    let deck = deck_in(dir.path());
    let (r1, w1) = std::io::pipe().unwrap();
    let (r2, w2) = std::io::pipe().unwrap();
    drop((r1, r2));
    let st = Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(["run", s(&deck), "-o", s(&dir.path().join("o.xlsx"))])
        .stdout(w1)
        .stderr(w2)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    assert!(dir.path().join("o.xlsx").exists());
}

fn temporaries(dir: &Path) -> Vec<String> {
    names(dir)
        .into_iter()
        .filter(|n| n.contains(".tmp-") || n.contains(".old-"))
        .collect()
}

/// Start a long dispersion, wait for its runs file to be staged, send `signal`, and check that
/// it exits with the interrupt status and leaves nothing behind.
fn interrupt_a_study(signal: &str) {
    let dir = tempfile::tempdir().unwrap();
    let deck = deck_in(dir.path());
    let mut child = Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args([
            "dispersion",
            s(&deck),
            "--runs",
            "100000000",
            "--uncertainties",
            "samples/manual-uncertainties.toml",
            "-j",
            "1",
            "-o",
            s(&dir.path().join("study.xlsx")),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while temporaries(dir.path()).is_empty() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(
        !temporaries(dir.path()).is_empty(),
        "the study never started"
    );
    let sent = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let st = child.wait().unwrap();
    assert_eq!(st.code(), Some(130), "{signal}");
    assert_eq!(names(dir.path()), ["m.xlsx"], "{signal}");
}

#[cfg(unix)]
#[test]
fn sigint_during_a_study_leaves_no_temporary_file() {
    interrupt_a_study("-INT");
}

#[cfg(unix)]
#[test]
fn sigterm_during_a_study_leaves_no_temporary_file() {
    interrupt_a_study("-TERM");
}

#[cfg(target_os = "linux")]
#[test]
fn the_next_run_removes_leftovers_of_ended_processes_only() {
    let dir = tempfile::tempdir().unwrap();
    let deck = deck_in(dir.path());
    // A process that has ended: its id is free (and not reused within the test).
    let mut gone = Command::new("true").spawn().unwrap();
    let dead = gone.id();
    gone.wait().unwrap();
    let old = std::time::SystemTime::now() - Duration::from_secs(3600);
    let leftover = |name: String| {
        let p = dir.path().join(name);
        let f = std::fs::File::create(&p).unwrap();
        f.set_modified(old).unwrap();
        p
    };
    let dead_tmp = leftover(format!(".out.xlsx.tmp-{dead}"));
    let dead_nested = leftover(format!("..out.xlsx.tmp-{dead}.tmp-{dead}"));
    // Process 1 runs on every Linux system: a file of a running process is kept.
    let live_tmp = leftover(".out.xlsx.tmp-1".to_string());
    // Another output's leftover is not this command's to remove.
    let other = leftover(format!(".other.xlsx.tmp-{dead}"));
    let o = skyaero(&["run", s(&deck), "-o", s(&dir.path().join("out.xlsx"))]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!dead_tmp.exists());
    assert!(!dead_nested.exists());
    assert!(live_tmp.exists());
    assert!(other.exists());
}

#[test]
fn a_batch_whose_json_cannot_be_written_leaves_no_summary_or_output_workbooks() {
    let dir = tempfile::tempdir().unwrap();
    let deck = deck_in(dir.path());
    let Some(full) = Full::mount(dir.path()) else {
        return;
    };
    let summary = dir.path().join("summary.xlsx");
    let json = full.0.join("rows.json");
    let o = skyaero(&[
        "batch",
        s(&deck),
        "--outputs",
        "--summary",
        s(&summary),
        "--json",
        s(&json),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains(s(&json)), "names the file: {}", text(&o));
    // Neither the summary nor m.skyaero.xlsx, nor a temporary of either.
    assert_eq!(names(dir.path()), ["full", "m.xlsx"]);
    assert_eq!(names(&full.0), ["filler"]);
}

#[test]
fn a_validate_whose_plot_cannot_be_written_leaves_no_report_or_table() {
    let dir = tempfile::tempdir().unwrap();
    let Some(full) = Full::mount(dir.path()) else {
        return;
    };
    let report = dir.path().join("report.xlsx");
    let table = dir.path().join("table.md");
    let plot = full.0.join("altitude.png");
    let o = skyaero(&[
        "validate",
        "samples/validation",
        "-o",
        s(&report),
        "--markdown",
        s(&table),
        "--plot",
        s(&plot),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains(s(&plot)), "names the file: {}", text(&o));
    assert_eq!(names(dir.path()), ["full"]);
    assert_eq!(names(&full.0), ["filler"]);
}

#[test]
fn a_validate_writes_its_report_table_and_plot_together() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report.xlsx");
    let table = dir.path().join("table.md");
    let plot = dir.path().join("altitude.png");
    let o = skyaero(&[
        "validate",
        "samples/validation",
        "-o",
        s(&report),
        "--markdown",
        s(&table),
        "--plot",
        s(&plot),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        names(dir.path()),
        ["altitude.png", "report.xlsx", "table.md"]
    );
    assert!(std::fs::read(&plot).unwrap().starts_with(b"\x89PNG"));
}
