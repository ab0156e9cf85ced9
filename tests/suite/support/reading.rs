//! Reading a workbook in a test: a path in the repository, a deck without its workbook
//! bookkeeping, a read that must succeed or fail.

use skyaero::{read_deck, Deck, ReadResult};
use std::path::{Path, PathBuf};

/// A path in the repository, wherever the test runs from.
pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A deck without the launcher length the workbook carries as a white cell, for comparisons
/// with a deck built in code.
pub fn bare(mut d: Deck) -> Deck {
    d.initial.workbook_launcher_length_ft = None;
    d
}

/// The read of a workbook that must read.
pub fn read_ok(path: &Path) -> ReadResult {
    match read_deck(path) {
        Ok(r) => r,
        Err(e) => panic!("{} should read: {e}", path.display()),
    }
}

/// The error of a workbook that must not read.
pub fn read_err(path: &Path) -> String {
    match read_deck(path) {
        Ok(_) => panic!("{} should not read", path.display()),
        Err(e) => e.to_string(),
    }
}
