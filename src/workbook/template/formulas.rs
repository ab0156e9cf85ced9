//! The layout's formula-placeholder language: `{key}` is the value cell of an input (the stage
//! block's own first), `{col:id}`, `{prev:id}`, `{next:id}` a cell of the current table row,
//! `{head:table.id}` / `{tail:table.id}` rows 1..n−1 / 2..n of a stage table column, and
//! `{phase.N.id}` / `{phase.role.id}` a cell of the phase table. A placeholder that points at no
//! cell makes the whole formula `None`, and the writer writes the value instead.

use super::values::Values;
use crate::layout::{CellRef, Layout, Table};
use std::collections::HashMap;

/// Where a formula is evaluated: the stage block and the table row, if any.
#[derive(Clone, Copy)]
pub(super) struct Scope<'t> {
    pub(super) stage: Option<usize>,
    pub(super) table: Option<TableScope<'t>>,
}

/// A data row of a table being written.
#[derive(Clone, Copy)]
pub(super) struct TableScope<'t> {
    pub(super) table: &'t Table,
    /// The header row's first cell, absolute.
    pub(super) at: CellRef,
    pub(super) row: usize,
    pub(super) count: usize,
}

/// Where every placeholder points on the Input sheet.
pub(super) struct Formulas<'a> {
    layout: &'a Layout,
    values: &'a Values<'a>,
    /// Value cell of every scalar: global keys, and `stages[i].<key>` for stage rows.
    cells: HashMap<String, CellRef>,
}

impl<'a> Formulas<'a> {
    pub(super) fn new(layout: &'a Layout, values: &'a Values<'a>) -> Formulas<'a> {
        let mut cells: HashMap<String, CellRef> = layout
            .rows
            .iter()
            .map(|r| (r.key.clone(), r.value_at()))
            .collect();
        for (i, origin) in layout.stages.origins.iter().enumerate() {
            for r in &layout.stages.rows {
                cells.insert(
                    format!("stages[{i}].{}", r.key),
                    origin.offset(r.value_at()),
                );
            }
        }
        Formulas {
            layout,
            values,
            cells,
        }
    }

    /// Replace a formula's placeholders by cell references; `None` if one points at no cell.
    pub(super) fn resolve(&self, formula: &str, scope: Scope) -> Option<String> {
        let mut out = String::with_capacity(formula.len());
        let mut rest = formula;
        while let Some(open) = rest.find('{') {
            out.push_str(&rest[..open]);
            let close = rest[open..].find('}')? + open;
            out.push_str(&self.placeholder(&rest[open + 1..close], scope)?);
            rest = &rest[close + 1..];
        }
        out.push_str(rest);
        Some(out)
    }

    /// The cell (or range) one placeholder names.
    fn placeholder(&self, name: &str, scope: Scope) -> Option<String> {
        if let Some((kind, id)) = name.split_once(':') {
            return match kind {
                "col" => self.table_cell(scope, id, 0),
                "prev" => self.table_cell(scope, id, -1),
                "next" => self.table_cell(scope, id, 1),
                "head" | "tail" => self.stage_range(scope.stage?, id, kind == "tail"),
                _ => None,
            };
        }
        if let Some(rest) = name.strip_prefix("phase.") {
            return self.phase_cell(rest, scope.stage);
        }
        let stage_key = scope.stage.map(|i| format!("stages[{i}].{name}"));
        stage_key
            .and_then(|k| self.cells.get(&k))
            .or_else(|| self.cells.get(name))
            .map(CellRef::to_string)
    }

    /// A cell of the current table, `delta` rows from the current one.
    fn table_cell(&self, scope: Scope, id: &str, delta: i64) -> Option<String> {
        let s = scope.table?;
        let row = usize::try_from(s.row as i64 + delta).ok()?;
        if row >= s.count {
            return None;
        }
        let (k, _) = s.table.column(id)?;
        Some(s.at.right(k).down(1 + row as u32).to_string())
    }

    /// `{phase.N.id}` or `{phase.role.id}`: a cell of the phase table.
    fn phase_cell(&self, rest: &str, stage: Option<usize>) -> Option<String> {
        let (which, id) = rest.split_once('.')?;
        let number = match which.parse::<u8>() {
            Ok(n) => n,
            Err(_) => self.layout.stages.phase_roles.phase(which, stage?)?,
        };
        let t = &self.layout.phases;
        let (k, _) = t.column(id)?;
        let row = u32::from(number.checked_sub(1)?);
        Some(t.at.right(k).down(1 + row).to_string())
    }

    /// Rows 1..n−1 (`tail` false) or 2..n (`tail` true) of a stage table column; needs n ≥ 2.
    fn stage_range(&self, stage: usize, what: &str, tail: bool) -> Option<String> {
        let (key, id) = what.split_once('.')?;
        let t = self.layout.stages.table(key)?;
        let n = self.values.table_rows(t, Some(stage)).len() as u32;
        if n < 2 {
            return None;
        }
        let origin = self.layout.stages.origins.get(stage)?.offset(t.at);
        let (k, _) = t.column(id)?;
        let first = origin.right(k).down(if tail { 2 } else { 1 });
        let last = origin.right(k).down(if tail { n } else { n - 1 });
        Some(format!("{first}:{last}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::example::manual_single_stage;
    use crate::layout::layout;
    use crate::sim::Prepared;

    #[test]
    fn placeholders_resolve_to_cells() {
        let prepared = Prepared::unvalidated(manual_single_stage(), Default::default());
        let values = Values::new(layout(), &prepared).unwrap();
        let formulas = Formulas::new(layout(), &values);
        let global = Scope {
            stage: None,
            table: None,
        };
        assert_eq!(
            formulas.resolve("2*PI()/{initial.yaw_wavelength_ft}", global),
            Some("2*PI()/C36".into())
        );
        assert_eq!(formulas.resolve("{nope}", global), None);
        let stage = Scope {
            stage: Some(0),
            table: None,
        };
        assert_eq!(
            formulas.resolve("{phase.powered.start}", stage),
            Some("E50".into())
        );
        // The first stage's thrust table has 27 rows from row 22.
        assert_eq!(
            formulas.resolve("{tail:thrust.time}", stage),
            Some("Q23:Q48".into())
        );
        let second = Scope {
            stage: Some(1),
            table: None,
        };
        assert_eq!(formulas.resolve("{head:thrust.time}", second), None);
    }
}
