//! `skyaero inspect`: every input found (key, label, cell, value), the derived constants and the
//! warnings — or the deck itself as JSON, which `run` accepts.

use anyhow::{Context, Result};
use skyaero::files::LabelMap;
use std::io::Write;
use std::path::{Path, PathBuf};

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
    /// A label map (TOML: "deck key" = "cell or label") placing inputs of a customised
    /// workbook.
    #[arg(long, value_name = "FILE")]
    labels: Option<PathBuf>,
    /// Print a starting label map (TOML) of every input found, to edit and give to --labels.
    #[arg(long, conflicts_with_all = ["json", "deck"])]
    labels_template: bool,
}

/// The label map of a --labels option (empty without one).
pub fn label_map(path: Option<&Path>) -> Result<LabelMap> {
    let Some(path) = path else {
        return Ok(LabelMap::default());
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the label map {}", path.display()))?;
    LabelMap::from_toml(&text).with_context(|| format!("{}", path.display()))
}

/// Run the subcommand.
pub fn run(args: Args) -> Result<()> {
    super::input_file(&args.input, "name a workbook or deck in it")?;
    let map = label_map(args.labels.as_deref())?;
    let read = skyaero::read_deck_with_labels(&args.input, &map)
        .with_context(|| format!("cannot read {}", args.input.display()))?;
    let mut out = std::io::stdout().lock();
    if args.labels_template {
        write!(out, "{}", LabelMap::template(&read.found))?;
        return Ok(());
    }
    if args.deck {
        writeln!(
            out,
            "{}",
            skyaero::files::deck_file_json(&read.deck, &read.provenance)
        )?;
        return Ok(());
    }
    let prepared = skyaero::Prepared::unvalidated(read.deck, read.provenance);
    let derived = prepared.derived();
    // Before flying, only the reader's and the deck's warnings are known: an acknowledgement
    // of a flight warning is not yet stale here.
    let acknowledged = skyaero::deck::Acknowledged::new(
        prepared.warnings(),
        &prepared.deck().acknowledged_warnings,
    );
    let warnings = &acknowledged.warnings;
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
    for w in acknowledged.open() {
        writeln!(out, "warning: {w}")?;
    }
    if let Some(line) = acknowledged.summary_line() {
        writeln!(out, "{line}")?;
    }
    Ok(())
}

/// A found input's value as JSON of its type: the deck's own number, boolean or text at the
/// input's key (`initial.altitude_ft` → 1898.0), `false` for an option the workbook leaves
/// FALSE, and the reader's description ("27 rows") for a table.
fn typed(deck: &serde_json::Value, key: &str, shown: &str) -> serde_json::Value {
    use serde_json::Value;
    // A carried white cell is a number, beside the deck rather than in it.
    if key.starts_with("cached.") {
        if let Ok(v) = shown.parse::<f64>() {
            return serde_json::json!(v);
        }
    }
    let pointer = format!("/{}", key.replace(['.', '['], "/").replace(']', ""));
    match deck.pointer(&pointer) {
        Some(v @ (Value::Number(_) | Value::Bool(_) | Value::String(_))) => v.clone(),
        Some(Value::Array(_) | Value::Object(_)) => Value::String(shown.to_string()),
        Some(Value::Null) | None if shown == "FALSE" => Value::Bool(false),
        _ => Value::String(shown.to_string()),
    }
}
