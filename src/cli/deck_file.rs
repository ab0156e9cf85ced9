//! Writing a deck in the format its file name asks for: an .xlsx input workbook in the
//! template layout, or a .json / .toml deck. `template` and `convert --into` share it.

use anyhow::{Context, Result};
use skyaero::files::write_atomically;
use skyaero::outputs::Format;
use skyaero::Deck;
use std::path::Path;

/// Write `deck` to `path` atomically as `format` (never over one of `inputs`).
pub fn write(path: &Path, format: Format, inputs: &[&Path], deck: &Deck) -> Result<()> {
    let bytes = match format {
        Format::Xlsx => skyaero::files::input_workbook(deck)?
            .save_to_buffer()
            .with_context(|| format!("could not assemble the workbook for {}", path.display()))?,
        Format::Json => (deck.to_json() + "\n").into_bytes(),
        Format::Toml => deck
            .to_toml()
            .with_context(|| format!("could not write the deck as TOML for {}", path.display()))?
            .into_bytes(),
        Format::Csv | Format::Markdown | Format::Png | Format::Kml | Format::GeoJson => {
            anyhow::bail!(
                "{}: a deck is written as .xlsx, .json or .toml",
                path.display()
            )
        }
    };
    Ok(write_atomically(path, inputs, &bytes)?)
}
