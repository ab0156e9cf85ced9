//! A user's map of where a customised workbook keeps its inputs: deck key → the value's cell or
//! the label's text, for workbooks changed over the years beyond what the reader's labels and
//! words recognise. A map entry replaces the search for that one input; every other input is
//! found as usual.
//!
//! ```toml
//! "site.latitude_deg" = "Input!C22"                  # the value's cell
//! "stages[0].nozzle_exit_area_ft2" = "Exit, engine A" # the label's text
//! ```

use super::FoundInput;
use crate::layout::{layout, CellRef};
use std::collections::BTreeMap;
use std::fmt;

/// Where a map puts one input.
#[derive(Debug, Clone, PartialEq)]
pub enum LabelPlace {
    /// The value's cell, on the input sheet (the sheet's name, when given, must be its name).
    Cell {
        /// The sheet named with the cell, if any.
        sheet: Option<String>,
        /// The cell.
        at: CellRef,
    },
    /// The label's text, matched as the layout's labels are (case, spacing, units aside).
    Label(String),
}

/// A user's label map: deck key → where its value is.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LabelMap {
    entries: BTreeMap<String, LabelPlace>,
}

/// Why a label map cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("label map: {0}")]
pub struct LabelMapError(String);

impl LabelMap {
    /// A map from TOML text: one `"deck key" = "cell or label"` line per input. Keys that name
    /// no input of the layout are refused, so a typing error is not silently ignored.
    pub fn from_toml(text: &str) -> Result<LabelMap, LabelMapError> {
        let table: BTreeMap<String, String> = toml::from_str(text).map_err(|e| {
            LabelMapError(format!(
                "not a table of \"deck key\" = \"cell or label\" lines: {e}"
            ))
        })?;
        let known = input_keys();
        let unknown: Vec<&String> = table.keys().filter(|k| !known.contains(k)).collect();
        if !unknown.is_empty() {
            return Err(LabelMapError(format!(
                "{} name no input (inputs are keys such as \"site.latitude_deg\" or \
                 \"stages[0].nozzle_exit_area_ft2\"; `skyaero inspect --labels-template` \
                 lists them)",
                unknown
                    .iter()
                    .map(|k| format!("{k:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let entries = table
            .into_iter()
            .map(|(k, v)| {
                let place = parse_place(&v)?;
                Ok((k, place))
            })
            .collect::<Result<_, LabelMapError>>()?;
        Ok(LabelMap { entries })
    }

    /// Where the map puts an input, if it does.
    pub fn get(&self, key: &str) -> Option<&LabelPlace> {
        self.entries.get(key)
    }

    /// True when the map has no entry.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// A starting map from what a read found: every scalar input at its value cell, as TOML.
    pub fn template(found: &[FoundInput]) -> String {
        let known = input_keys();
        let mut out = String::from(
            "# skyaero label map: deck key = the value's cell (\"Input!C12\") or the label's \
             text.\n# Use it with `skyaero run WORKBOOK --labels THIS-FILE`; delete the lines \
             you do not need.\n",
        );
        for f in found.iter().filter(|f| known.contains(&f.key)) {
            out.push_str(&format!(
                "{:?} = {:?} # {}\n",
                f.key,
                f.cell,
                f.label.replace('\n', " ")
            ));
        }
        out
    }
}

impl fmt::Display for LabelPlace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LabelPlace::Cell { sheet: Some(s), at } => write!(f, "{s}!{at}"),
            LabelPlace::Cell { sheet: None, at } => write!(f, "{at}"),
            LabelPlace::Label(t) => write!(f, "{t:?}"),
        }
    }
}

/// "Input!C12", "C12" or "'My Input'!C12" → a cell; anything else → a label text.
fn parse_place(text: &str) -> Result<LabelPlace, LabelMapError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(LabelMapError(
            "an entry is empty: give a cell or a label".into(),
        ));
    }
    let (sheet, cell) = match t.rsplit_once('!') {
        Some((s, c)) => (Some(s.trim_matches('\'').to_string()), c),
        None => (None, t),
    };
    match CellRef::parse(&cell.replace('$', "")) {
        Some(at) => Ok(LabelPlace::Cell { sheet, at }),
        None => Ok(LabelPlace::Label(t.to_string())),
    }
}

/// The keys a map may give: every scalar input outside the stage blocks, and every stage
/// input as `stages[i].<key>`.
fn input_keys() -> Vec<String> {
    let l = layout();
    let global = l
        .rows
        .iter()
        .filter(|r| r.class == crate::layout::Class::Input)
        .map(|r| r.key.clone());
    let stage = (0..l.stages.origins.len()).flat_map(|i| {
        l.stages
            .rows
            .iter()
            .filter(|r| r.class == crate::layout::Class::Input)
            .map(move |r| format!("stages[{i}].{}", r.key))
    });
    global.chain(stage).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_map_gives_cells_and_labels_and_refuses_unknown_keys() {
        let m = LabelMap::from_toml(
            "\"site.latitude_deg\" = \"Input!C22\"\n\"stages[0].nozzle_exit_area_ft2\" = \"Exit, engine A\"\n",
        )
        .unwrap();
        assert_eq!(
            m.get("site.latitude_deg"),
            Some(&LabelPlace::Cell {
                sheet: Some("Input".into()),
                at: CellRef::parse("C22").unwrap()
            })
        );
        assert_eq!(
            m.get("stages[0].nozzle_exit_area_ft2"),
            Some(&LabelPlace::Label("Exit, engine A".into()))
        );
        let e = LabelMap::from_toml("\"site.latitude\" = \"C22\"").unwrap_err();
        assert!(
            e.to_string().contains("\"site.latitude\" name no input"),
            "{e}"
        );
        assert!(LabelMap::from_toml("x = 1").is_err());
    }
}
