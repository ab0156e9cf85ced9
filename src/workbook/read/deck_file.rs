//! A deck file (.json, .toml): the deck's fields, and optionally its provenance beside them as
//! `origins` (field path → "Input!C12 (label)") and `cached` (white cell → value), the way
//! `inspect --deck` writes a workbook's deck, so a deck saved from a workbook still names the
//! workbook's cells in its messages and VBA-compatible mode still flies the carried launcher
//! length.

use crate::deck::{Deck, Provenance};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The deck file's layout: the deck's fields flattened, its provenance beside them.
#[derive(Serialize, Deserialize)]
struct DeckFile {
    #[serde(flatten)]
    deck: serde_json::Value,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    origins: BTreeMap<String, String>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    cached: BTreeMap<String, f64>,
}

impl DeckFile {
    fn split(self) -> Result<(Deck, Provenance), serde_json::Error> {
        let mut deck: Deck = serde_json::from_value(self.deck)?;
        if deck.initial.workbook_launcher_length_ft.is_none() {
            deck.initial.workbook_launcher_length_ft =
                self.cached.get("simulation_launcher_length_ft").copied();
        }
        let provenance = Provenance {
            origins: self.origins,
            cached: self.cached,
            warnings: Vec::new(),
        };
        Ok((deck, provenance))
    }
}

/// Why a deck file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum DeckFileError {
    /// Not JSON, or not a deck.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// Not TOML.
    #[error(transparent)]
    Toml(#[from] toml::de::Error),
}

/// A deck and its provenance from JSON text.
pub fn from_json(text: &str) -> Result<(Deck, Provenance), DeckFileError> {
    let file: DeckFile = serde_json::from_str(text)?;
    Ok(file.split()?)
}

/// A deck and its provenance from TOML text.
pub fn from_toml(text: &str) -> Result<(Deck, Provenance), DeckFileError> {
    let file: DeckFile = toml::from_str(text)?;
    Ok(file.split()?)
}

/// The deck with its provenance as pretty JSON (what `inspect --deck` prints).
pub fn to_json(deck: &Deck, provenance: &Provenance) -> String {
    let file = DeckFile {
        deck: serde_json::to_value(deck).unwrap_or_default(),
        origins: provenance.origins.clone(),
        cached: provenance.cached.clone(),
    };
    serde_json::to_string_pretty(&file).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;

    #[test]
    fn a_deck_file_keeps_its_provenance_beside_the_deck() {
        let deck = manual_single_stage();
        let mut p = Provenance::default();
        p.origins
            .insert("site.latitude_deg".into(), "Input!C31 (Latitude)".into());
        p.cached
            .insert("simulation_launcher_length_ft".into(), 23.5);
        let (back, q) = from_json(&to_json(&deck, &p)).unwrap();
        assert_eq!(q.origins, p.origins);
        assert_eq!(q.cached, p.cached);
        // The carried launcher length is the deck's input for VBA-compatible mode.
        assert_eq!(back.initial.workbook_launcher_length_ft, Some(23.5));
        let mut expected = deck.clone();
        expected.initial.workbook_launcher_length_ft = Some(23.5);
        assert_eq!(back, expected);
        // A plain deck has no provenance.
        let (plain, none) = from_json(&deck.to_json()).unwrap();
        assert_eq!(plain, deck);
        assert_eq!(none, Provenance::default());
    }

    #[test]
    fn an_unknown_key_is_still_refused() {
        let mut v: serde_json::Value =
            serde_json::from_str(&manual_single_stage().to_json()).unwrap();
        v["qe"] = serde_json::json!(80);
        assert!(from_json(&v.to_string()).is_err());
    }
}
