//! Where a deck's values came from, kept beside the deck rather than inside it: the physics
//! never needs it, and a Monte Carlo study copies the deck thousands of times a second. The
//! reader fills it (each input's cell and label, the computed white cells the workbook carried,
//! what the reader noticed); validation errors and warnings use it to name cells.

use super::warning::Warning;
use std::collections::BTreeMap;

/// The provenance of one deck (see the module documentation). A deck typed by hand or read from
/// a JSON/TOML file without origins has an empty one, and messages then name deck fields.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Provenance {
    /// Where each value came from, keyed by deck field path (`initial.quadrant_elevation_deg`),
    /// e.g. `Input!C12 (initial Quadrant Elevation Angle (QE))`; a carried white cell's key is
    /// `cached.<name>`, as in the layout.
    pub origins: BTreeMap<String, String>,
    /// Computed (white) cells the workbook carried, keyed like the JSON `derived` names; the
    /// prepared run compares them with its own values.
    pub cached: BTreeMap<String, f64>,
    /// What the reader noticed and resolved (repeated labels, ignored blocks).
    pub warnings: Vec<Warning>,
}

impl Provenance {
    /// "Input!C12 (label)" for a field, or the field path itself when it has no origin.
    pub fn origin_of(&self, field: &str) -> String {
        self.origins
            .get(field)
            .cloned()
            .unwrap_or_else(|| field.to_string())
    }

    /// The cell a field came from (`Input!D50`), or the field path when it has no origin.
    pub fn cell_of(&self, field: &str) -> String {
        let origin = self.origin_of(field);
        match origin.split_once(" (") {
            Some((cell, _)) => cell.to_string(),
            None => origin,
        }
    }

    /// The origin of a carried white cell.
    pub fn cached_origin(&self, key: &str) -> String {
        self.origin_of(&format!("cached.{key}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_without_an_origin_is_named_by_its_path() {
        let mut p = Provenance::default();
        assert_eq!(p.cell_of("site.latitude_deg"), "site.latitude_deg");
        p.origins
            .insert("site.latitude_deg".into(), "Input!C31 (Latitude)".into());
        assert_eq!(p.origin_of("site.latitude_deg"), "Input!C31 (Latitude)");
        assert_eq!(p.cell_of("site.latitude_deg"), "Input!C31");
    }
}
