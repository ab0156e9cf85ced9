//! Cells as deck values: a scalar input by its row's kind, a table cell by its column's, and the
//! dotted deck paths the values go to.

use super::super::cell::{boolean, number, Cell, CellProblem};
use crate::label::squash;
use crate::layout::{Column, Kind, Row};
use serde_json::{Map, Value as Json};

/// What a row's value should be, for messages.
pub(super) fn expected(r: &Row) -> String {
    let units = if r.units.is_empty() {
        String::new()
    } else {
        format!(" ({})", r.units)
    };
    match r.kind {
        Kind::Number => format!("a number{units}"),
        Kind::Bool => "TRUE or FALSE".into(),
        Kind::NumberOrFalse => format!("a number{units} or FALSE"),
        Kind::OptionalNumber => format!("a number{units}, or a blank cell"),
        Kind::Text => "text".into(),
        Kind::WindSelector => "TRUE (in-plane), FALSE (cross-wind), none or both".into(),
        Kind::Choice => format!("one of {}", r.choices.join(", ")),
    }
}

/// A scalar's value as deck JSON; `Ok(None)` means "not given" (the deck's default applies).
pub(super) fn parse_value(
    r: &Row,
    cell: &Cell,
    warnings: &mut Vec<String>,
) -> Result<Option<Json>, CellProblem> {
    let want = expected(r);
    match r.kind {
        Kind::Number => match number(cell, &want)? {
            Some(v) => Ok(Some(Json::from(v))),
            None => Err(CellProblem::new(&Cell::Blank, want)),
        },
        Kind::Bool => match boolean(cell)? {
            Some(b) => Ok(Some(Json::Bool(b))),
            None => Err(CellProblem::new(&Cell::Blank, want)),
        },
        // 0 is FALSE too: .xls files keep FALSE() as 0, and SKYAERO's VBA, comparing the cell
        // with False (= 0 in VBA), reads a 0 there as "not given" as well.
        Kind::NumberOrFalse => match cell {
            Cell::Bool(false) => Ok(None),
            Cell::Number(v) if *v == 0.0 => Ok(None),
            Cell::Text(t) if squash(t) == "false" => Ok(None),
            _ => Ok(number(cell, &want)?.map(Json::from)),
        },
        Kind::OptionalNumber => Ok(number(cell, &want)?.map(Json::from)),
        Kind::Text => Ok(Some(Json::String(match cell {
            Cell::Blank => String::new(),
            Cell::Number(v) => v.to_string(),
            Cell::Bool(b) => if *b { "TRUE" } else { "FALSE" }.to_string(),
            Cell::Text(t) => t.to_string(),
            Cell::Error(_) => return Err(CellProblem::new(cell, "text")),
        }))),
        Kind::WindSelector => wind_selector(cell, warnings).map(|s| Some(Json::from(s))),
        Kind::Choice => choice(r, cell).map(|s| Some(Json::from(s))),
    }
}

/// TRUE: in-plane, FALSE: cross-wind, none: no wind (manual Figure 3a).
fn wind_selector(cell: &Cell, warnings: &mut Vec<String>) -> Result<&'static str, CellProblem> {
    const WANT: &str = "TRUE (in-plane), FALSE (cross-wind), none or both";
    let word = match cell {
        Cell::Bool(true) => "true".to_string(),
        Cell::Bool(false) => "false".to_string(),
        // TRUE()/FALSE() as .xls and LibreOffice's .xlsx store them.
        Cell::Number(v) if *v == 1.0 => "true".to_string(),
        Cell::Number(v) if *v == 0.0 => "false".to_string(),
        Cell::Text(t) => squash(t),
        Cell::Blank => {
            warnings.push("the wind selector is blank: read as none (no wind)".into());
            return Ok("none");
        }
        other => return Err(CellProblem::new(other, WANT)),
    };
    match word.as_str() {
        "true" | "inplane" => Ok("in_plane"),
        "false" | "crosswind" | "crossplane" => Ok("cross_plane"),
        "none" | "nowind" => Ok("none"),
        "both" | "inplaneandcross" => Ok("both"),
        _ => Err(CellProblem::new(cell, WANT)),
    }
}

/// One of a row's choices, compared like labels ("Two-Layer" = "two_layer").
fn choice(r: &Row, cell: &Cell) -> Result<String, CellProblem> {
    let word = match cell {
        Cell::Text(t) => squash(t),
        other => return Err(CellProblem::new(other, expected(r))),
    };
    r.choices
        .iter()
        .find(|c| squash(c) == word)
        .cloned()
        .ok_or_else(|| CellProblem::new(cell, expected(r)))
}

/// Insert `v` at a dotted path, creating objects on the way.
pub(super) fn set_path(root: &mut Map<String, Json>, path: &str, v: Json) {
    let mut node = root;
    let mut parts = path.split('.').peekable();
    while let Some(part) = parts.next() {
        if parts.peek().is_none() {
            node.insert(part.to_string(), v);
            return;
        }
        let entry = node
            .entry(part.to_string())
            .or_insert_with(|| Json::Object(Map::new()));
        if !entry.is_object() {
            *entry = Json::Object(Map::new());
        }
        match entry {
            Json::Object(m) => node = m,
            _ => return,
        }
    }
}

/// A value for messages and the found list.
pub(super) fn display(v: Option<&Json>) -> String {
    match v {
        None | Some(Json::Null) => "FALSE".into(),
        Some(Json::String(s)) => s.clone(),
        Some(Json::Bool(b)) => if *b { "TRUE" } else { "FALSE" }.into(),
        Some(other) => other.to_string(),
    }
}

/// A table cell as deck JSON: a blank takes the column default or is an error.
pub(super) fn table_value(col: &Column, cell: &Cell) -> Result<Json, CellProblem> {
    let want = match col.kind {
        Kind::Bool => "TRUE or FALSE",
        Kind::Text => "text",
        _ => "a number",
    };
    let parsed = match (col.kind, cell) {
        (Kind::Bool, _) => boolean(cell)?.map(Json::Bool),
        (Kind::Text, Cell::Text(t)) if !t.trim().is_empty() => Some(Json::from(t.trim())),
        (Kind::Text, Cell::Text(_) | Cell::Blank) => None,
        (Kind::Text, other) => return Err(CellProblem::new(other, want)),
        _ => number(cell, want)?.map(Json::from),
    };
    parsed
        .or_else(|| col.default.map(Json::from))
        .ok_or_else(|| CellProblem::new(&Cell::Blank, want))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_build_nested_objects() {
        let mut m = Map::new();
        set_path(&mut m, "chutes.main.cd", Json::from(0.8));
        set_path(&mut m, "chutes.main.diameter_ft", Json::from(10.0));
        assert_eq!(
            Json::Object(m).to_string(),
            r#"{"chutes":{"main":{"cd":0.8,"diameter_ft":10.0}}}"#
        );
    }
}
