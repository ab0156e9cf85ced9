//! A batch's walk over a folder takes each deck once and only decks: link loops are walked
//! once, special files never opened, every entry it could not read reported, and a .json/.toml
//! beside the decks flown only when it is a deck.

use crate::support::{s, skyaero, text};

use skyaero::batch::collect;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const SAMPLE: &str = "samples/manual-single-stage.xlsx";

fn folder_with_a_deck() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(SAMPLE, dir.path().join("rocket.xlsx")).unwrap();
    dir
}

#[cfg(unix)]
#[test]
fn symlink_loops_are_walked_once() {
    let dir = folder_with_a_deck();
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    std::fs::copy(SAMPLE, sub.join("other.xlsx")).unwrap();
    // A link to the folder itself, and two links between the folder and its subfolder.
    std::os::unix::fs::symlink(dir.path(), dir.path().join("self")).unwrap();
    std::os::unix::fs::symlink(dir.path(), sub.join("up")).unwrap();
    std::os::unix::fs::symlink(&sub, dir.path().join("down")).unwrap();
    let got = collect(&[dir.path().to_path_buf()]);
    let names: Vec<String> = got
        .files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(sorted, ["other.xlsx", "rocket.xlsx"], "{:?}", got.files);
}

#[cfg(unix)]
#[test]
fn a_fifo_named_like_a_workbook_does_not_block_the_batch() {
    let dir = folder_with_a_deck();
    let fifo = dir.path().join("pipe.xlsx");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|st| st.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(["batch", s(dir.path())])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the batch blocked on the FIFO");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("pipe.xlsx"), "reported: {}", text(&o));
    assert!(text(&o).contains("1 file: 1 flew"), "{}", text(&o));
}

#[cfg(unix)]
#[test]
fn every_entry_that_cannot_be_read_is_reported() {
    let dir = folder_with_a_deck();
    let dangling = dir.path().join("gone.xlsx");
    std::os::unix::fs::symlink(dir.path().join("no-such-file.xlsx"), &dangling).unwrap();
    let looping = dir.path().join("loop.json");
    std::os::unix::fs::symlink(&looping, &looping).unwrap();
    let got = collect(&[dir.path().to_path_buf()]);
    let skipped: Vec<&PathBuf> = got.skipped.iter().map(|k| &k.path).collect();
    assert!(skipped.contains(&&dangling), "{:?}", got.skipped);
    assert!(skipped.contains(&&looping), "{:?}", got.skipped);
    assert_eq!(got.files.len(), 1);
    let o = skyaero(&["batch", s(dir.path())]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("gone.xlsx"), "{}", text(&o));
    assert!(text(&o).contains("loop.json"), "{}", text(&o));
}

fn write(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

#[test]
fn a_walk_takes_only_decks_and_a_named_file_is_always_flown() {
    let dir = folder_with_a_deck();
    let uncertainties = dir.path().join("u.toml");
    std::fs::copy("samples/manual-uncertainties.toml", &uncertainties).unwrap();
    write(dir.path(), "data.json", r#"{"flights": [], "meta": {}}"#);
    write(dir.path(), "list.json", "[1, 2, 3]");
    let deck = dir.path().join("deck.json");
    let o = skyaero(&["template", "-o", s(&deck)]);
    assert!(o.status.success(), "{}", text(&o));
    // A deck with a typo is still a deck: it is flown and its error reported.
    write(
        dir.path(),
        "typo.json",
        r#"{"title": "x", "stages": [{"nonsense": 1}]}"#,
    );
    let o = skyaero(&["batch", s(dir.path())]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let said = text(&o);
    assert!(said.contains("3 files: 2 flew, 1 failed"), "{said}");
    assert!(said.contains("typo.json"), "{said}");
    for skipped in ["u.toml", "data.json", "list.json"] {
        assert!(
            said.lines()
                .any(|l| l.contains(skipped) && l.contains("not a deck")),
            "{skipped}: {said}"
        );
    }
    // The help's own example exits 0.
    let o = skyaero(&["batch", "samples/"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // Named on the command line, the uncertainties file is flown (and fails).
    let o = skyaero(&["batch", s(&uncertainties)]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("1 file: 0 flew, 1 failed"),
        "{}",
        text(&o)
    );
}
