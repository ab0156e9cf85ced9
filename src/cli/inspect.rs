//! `skyaero inspect`: every input found (key, label, cell, value), the derived constants and the
//! warnings — or the deck itself as JSON, which `run` accepts.

use anyhow::{Context, Result};
use skyaero::read_deck;
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `skyaero inspect`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  skyaero inspect samples/manual-single-stage.xlsx\n  \
skyaero inspect my-rocket.xlsx --deck > my-rocket.json && skyaero run my-rocket.json"
)]
pub struct Args {
    /// Input workbook or deck.
    input: PathBuf,
    /// Print as JSON.
    #[arg(long, conflicts_with = "deck")]
    json: bool,
    /// Print the deck as JSON (which `skyaero run` accepts).
    #[arg(long)]
    deck: bool,
}

/// Run the subcommand.
pub fn run(args: Args) -> Result<()> {
    super::input_file(&args.input, "name a workbook or deck in it")?;
    let read =
        read_deck(&args.input).with_context(|| format!("cannot read {}", args.input.display()))?;
    let mut out = std::io::stdout().lock();
    if args.deck {
        writeln!(out, "{}", read.deck.to_json())?;
        return Ok(());
    }
    let prepared = skyaero::Prepared::unvalidated(read.deck);
    let derived = prepared.derived();
    let mut warnings = read.warnings.clone();
    warnings.extend(prepared.warnings().iter().cloned());
    if args.json {
        let deck = serde_json::to_value(prepared.deck())?;
        let inputs: Vec<_> = read
            .found
            .iter()
            .map(|f| serde_json::json!({"key": f.key, "label": f.label, "cell": f.cell, "value": typed(&deck, &f.key, &f.value)}))
            .collect();
        let doc = serde_json::json!({"inputs": inputs, "derived": derived, "warnings": warnings});
        writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        return Ok(());
    }
    writeln!(out, "{:<44} {:<46} {:<12} value", "key", "label", "cell")?;
    for f in &read.found {
        writeln!(
            out,
            "{:<44} {:<46} {:<12} {}",
            f.key, f.label, f.cell, f.value
        )?;
    }
    writeln!(out, "\nderived constants:")?;
    let v = serde_json::to_value(derived)?;
    if let Some(map) = v.as_object() {
        for (k, v) in map {
            writeln!(out, "  {k:<36} {v}")?;
        }
    }
    for w in &warnings {
        writeln!(out, "warning: {w}")?;
    }
    Ok(())
}

/// A found input's value as JSON of its type: the deck's own number, boolean or text at the
/// input's key (`initial.altitude_ft` → 1898.0), `false` for an option the workbook leaves
/// FALSE, and the reader's description ("27 rows") for a table.
fn typed(deck: &serde_json::Value, key: &str, shown: &str) -> serde_json::Value {
    use serde_json::Value;
    let pointer = format!("/{}", key.replace(['.', '['], "/").replace(']', ""));
    match deck.pointer(&pointer) {
        Some(v @ (Value::Number(_) | Value::Bool(_) | Value::String(_))) => v.clone(),
        Some(Value::Array(_) | Value::Object(_)) => Value::String(shown.to_string()),
        Some(Value::Null) | None if shown == "FALSE" => Value::Bool(false),
        _ => Value::String(shown.to_string()),
    }
}
