//! Helpers shared by the integration tests: running the built `skyaero` binary as a user would
//! (here), reading an output workbook's package (`package`), reading a workbook that must or
//! must not read (`reading`).

pub mod package;
pub mod reading;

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

/// The primary flight of a deck, flown in full as `skyaero run` flies it.
pub fn fly_deck(deck: &skyaero::Deck) -> Result<skyaero::Flight, skyaero::RunError> {
    Ok(deck
        .prepare()?
        .fly(skyaero::Fidelity::Full)?
        .primary()
        .clone())
}

/// A deck's run, flown in full as `skyaero run` flies it.
pub fn fly_run(deck: &skyaero::Deck) -> skyaero::Run {
    deck.prepare()
        .unwrap()
        .fly(skyaero::Fidelity::Full)
        .unwrap()
}
