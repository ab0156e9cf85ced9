//! Helpers shared by the integration tests that drive the `skyaero` binary as a user would.
// Each test crate uses its own subset of these.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// Run the built binary with `args`.
pub fn skyaero(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skyaero"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Standard output and standard error together, as a terminal shows them.
pub fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A path as a command-line argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
