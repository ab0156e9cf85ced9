//! The Input sheet laid out from the layout: texts, scalar rows, tables and stage blocks, each
//! input with the deck's value and each computed cell with its formula and the engine's value.

use super::cells::{class_format, value_format, write_value, CellValue};
use super::formulas::{Formulas, Scope, TableScope};
use super::values::{row_label, TableRows, Values};
use crate::layout::{CellRef, Class, Column, Layout, Row, Table};
use rust_xlsxwriter::{Format, Formula, Worksheet, XlsxError};

/// The Input sheet of one deck: what each cell holds and where its formulas point.
pub(super) struct InputSheet<'a> {
    layout: &'a Layout,
    values: &'a Values<'a>,
    formulas: Formulas<'a>,
}

impl<'a> InputSheet<'a> {
    pub(super) fn new(layout: &'a Layout, values: &'a Values<'a>) -> InputSheet<'a> {
        InputSheet {
            layout,
            values,
            formulas: Formulas::new(layout, values),
        }
    }

    pub(super) fn write_input(&self, ws: &mut Worksheet) -> Result<(), XlsxError> {
        let l = self.layout;
        for c in &l.columns {
            ws.set_column_width(c.col.0, c.width)?;
        }
        for t in &l.texts {
            ws.write_string_with_format(t.at.row, t.at.col, &t.text, &class_format(l, t.class))?;
        }
        let global = Scope {
            stage: None,
            table: None,
        };
        for r in &l.rows {
            self.write_row(ws, r, r.at, global, r.note.clone())?;
        }
        for t in [&l.phases, &l.weights, &l.wind, &l.acknowledgements] {
            self.write_table(ws, t, t.at, None)?;
        }
        for (i, origin) in l.stages.origins.iter().enumerate() {
            self.write_stage(ws, i, *origin)?;
        }
        Ok(())
    }

    /// One stage block (manual Figures 9–10); an unused stage is laid out empty.
    fn write_stage(&self, ws: &mut Worksheet, i: usize, origin: CellRef) -> Result<(), XlsxError> {
        let s = &self.layout.stages;
        for c in &s.columns {
            ws.set_column_width(origin.col + c.col.0, c.width)?;
        }
        let heading = s.fill(&s.heading, i);
        ws.write_string_with_format(
            origin.row,
            origin.col,
            &heading,
            &class_format(self.layout, Class::Title),
        )?;
        for t in &s.texts {
            let at = origin.offset(t.at);
            let f = class_format(self.layout, t.class);
            ws.write_string_with_format(at.row, at.col, s.fill(&t.text, i), &f)?;
        }
        let scope = Scope {
            stage: Some(i),
            table: None,
        };
        for r in &s.rows {
            self.write_row(ws, r, origin.offset(r.at), scope, s.fill(&r.note, i))?;
        }
        for t in &s.tables {
            self.write_table(ws, t, origin.offset(t.at), Some(i))?;
        }
        Ok(())
    }

    /// Label, value, units and note of one scalar.
    fn write_row(
        &self,
        ws: &mut Worksheet,
        r: &Row,
        at: CellRef,
        scope: Scope,
        note: String,
    ) -> Result<(), XlsxError> {
        let l = self.layout;
        let mut label = class_format(l, Class::Label);
        if let Some(h) = r.height {
            ws.set_row_height(at.row, h)?;
            label = label.set_text_wrap();
        }
        ws.write_string_with_format(at.row, at.col, &r.label, &label)?;
        let v = at.right(1);
        let fmt = value_format(l, r.class, r.format.as_deref());
        let formula = match scope.stage {
            Some(i) => r.formula_for_stage(i),
            None => r.formula.as_deref(),
        };
        match r.class {
            Class::Input => {
                let value = self.values.input_value(r, scope.stage);
                write_value(ws, v, &value, &fmt)?;
            }
            _ => {
                let value = match r.value {
                    Some(c) => CellValue::Number(c),
                    None => self.values.computed_scalar(&r.key, scope.stage),
                };
                self.write_computed(ws, v, formula, &value, scope, &fmt)?;
            }
        }
        if !r.units.is_empty() {
            ws.write_string(at.row, at.col + 2, &r.units)?;
        }
        if !note.is_empty() {
            let cell = at.right(3);
            if r.extension {
                let f = class_format(l, Class::Guidance);
                ws.write_string_with_format(cell.row, cell.col, &note, &f)?;
            } else {
                ws.write_string(cell.row, cell.col, &note)?;
            }
        }
        Ok(())
    }

    /// A computed cell: its formula with the value cached, or the value when the formula points
    /// at no cell (or there is none), blank when there is nothing to compute.
    fn write_computed(
        &self,
        ws: &mut Worksheet,
        at: CellRef,
        formula: Option<&str>,
        value: &CellValue,
        scope: Scope,
        fmt: &Format,
    ) -> Result<(), XlsxError> {
        let resolved = formula.and_then(|f| self.formulas.resolve(f, scope));
        match (resolved, value) {
            (_, CellValue::Blank) => ws.write_blank(at.row, at.col, fmt).map(|_| ()),
            (Some(f), v) => {
                let formula = Formula::new(f).set_result(v.as_result());
                ws.write_formula_with_format(at.row, at.col, formula, fmt)
                    .map(|_| ())
            }
            (None, v) => write_value(ws, at, v, fmt),
        }
    }

    /// A table: header row, data rows, spare rows.
    fn write_table(
        &self,
        ws: &mut Worksheet,
        t: &Table,
        at: CellRef,
        stage: Option<usize>,
    ) -> Result<(), XlsxError> {
        let l = self.layout;
        let header = class_format(l, Class::Header);
        let rows = self.values.table_rows(t, stage);
        let count = t.rows.unwrap_or(rows.len());
        if let Some(h) = t.header_height {
            ws.set_row_height(at.row, h)?;
        }
        for (k, c) in (0u16..).zip(&t.columns) {
            if c.is_spacer() {
                continue;
            }
            let col = at.col + k;
            ws.write_string_with_format(at.row, col, &c.header, &header)?;
            let fmt = value_format(l, c.class, c.format.as_deref());
            for row in 0..count {
                let here = TableScope {
                    table: t,
                    at,
                    row,
                    count,
                };
                self.write_table_cell(ws, (k, c), &rows, stage, here, &fmt)?;
            }
            for spare in 0..t.spare_rows {
                let r = at.row + 1 + count as u32 + spare;
                ws.write_blank(r, col, &fmt)?;
            }
        }
        Ok(())
    }

    /// One data cell of column `k`: an input from the deck's row, a phase label, or a computed
    /// cell (formula and value).
    fn write_table_cell(
        &self,
        ws: &mut Worksheet,
        (k, c): (u16, &Column),
        rows: &TableRows,
        stage: Option<usize>,
        here: TableScope,
        fmt: &Format,
    ) -> Result<(), XlsxError> {
        let index = here.row;
        let cell = here.at.right(k).down(1 + index as u32);
        match (c.class, &c.field) {
            (Class::Input, Some(field)) => write_value(ws, cell, &rows.cell(index, field), fmt),
            (Class::Label, _) => {
                let name = row_label(index);
                write_value(
                    ws,
                    cell,
                    &CellValue::Text(name),
                    &class_format(self.layout, c.class),
                )
            }
            _ => {
                let value = self
                    .values
                    .computed_table_cell(&here.table.key, &c.id, stage, index);
                let formula = c.formula_for_row(index, here.count);
                let scope = Scope {
                    stage,
                    table: Some(here),
                };
                self.write_computed(ws, cell, formula, &value, scope, fmt)
            }
        }
    }
}
