//! The committed sample workbooks are exactly what the code writes for the sample decks
//! (`SKYAERO_BLESS=1 cargo test --test suite samples::` regenerates them), each reads back to its deck,
//! and each flies.

use crate::support::fly_deck;
use skyaero::example::samples;
use skyaero::files::input_workbook;
use skyaero::read_deck;
use std::path::PathBuf;

#[test]
fn committed_samples_are_what_the_code_writes_and_they_fly() {
    let bless = std::env::var_os("SKYAERO_BLESS").is_some();
    for (stem, deck) in samples() {
        let path = PathBuf::from(format!("samples/{stem}.xlsx"));
        let bytes = input_workbook(&deck).unwrap().save_to_buffer().unwrap();
        if bless {
            std::fs::write(&path, &bytes).unwrap();
        }
        let committed = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            committed == bytes,
            "{} is stale: run SKYAERO_BLESS=1 cargo test --test suite samples::",
            path.display()
        );
        let mut read = read_deck(&path).unwrap().deck;
        read.initial.workbook_launcher_length_ft = None;
        assert_eq!(read, deck, "{stem} does not read back to its deck");
        let f = fly_deck(&read).unwrap();
        assert!(f.impact.time_s.is_finite(), "{stem}");
    }
}
