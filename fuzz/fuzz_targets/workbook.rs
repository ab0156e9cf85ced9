//! Workbook bytes → open → deck: the first byte picks the format the reader is told the file has
//! (.xlsx, .xlsm, .xls, .ods), the rest is the file. The reader takes a path (it dispatches on the
//! extension), so the bytes go to a per-process file in /dev/shm (memory, not disk).
//!
//! The reader runs calamine inside a guard by design (`skyaero::files::install_quiet_hook`: a panic in
//! calamine on a corrupted file becomes an error naming the file). libfuzzer-sys's panic hook
//! aborts at the panic, before the guard can catch it, so this target wraps that hook in the
//! guard's quiet hook: a panic the reader catches is the reader working; any other panic still
//! aborts, and libFuzzer reports it as a crash.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;

const EXTENSIONS: [&str; 4] = ["xlsx", "xlsm", "xls", "ods"];

fuzz_target!(
    init: {
        skyaero::files::install_quiet_hook();
    },
    |data: &[u8]| {
        let Some((&pick, bytes)) = data.split_first() else {
            return;
        };
        let ext = EXTENSIONS[usize::from(pick) % EXTENSIONS.len()];
        let dir = if std::path::Path::new("/dev/shm").is_dir() {
            PathBuf::from("/dev/shm")
        } else {
            std::env::temp_dir()
        };
        let path = dir.join(format!("skyaero-fuzz-{}.{ext}", std::process::id()));
        if std::fs::write(&path, bytes).is_err() {
            return;
        }
        let _ = skyaero::read_deck(&path);
    }
);
