//! The template writer: the "Input" sheet laid out from `templates/layout.toml` with a deck's
//! values, and the "launcher angles" sheet (manual Figure 15). Reading the sheet back gives the
//! same deck, so an output workbook can be run again and flies the same flight (model §12).
//!
//! Inputs are written at full precision. Computed (white) cells are Excel formulas with the
//! engine's values cached, so Excel, LibreOffice and calamine all see numbers; where a formula is
//! impractical (the exact simulation launcher length, the Figure 12 weights) the value is written.

use super::layout::{layout, CellRef, Class, Column, Kind, Layout, Row, Table};
use crate::deck::example::manual_single_stage;
use crate::deck::{Deck, PhaseId};
use crate::sim::{AnglesSolution, LauncherAnglesInput, Prepared, ResolvedWind};
use rust_xlsxwriter::{
    Color, DocProperties, ExcelDateTime, Format, FormatBorder, Formula, Workbook, Worksheet,
    XlsxError,
};
use serde_json::Value as Json;
use std::collections::HashMap;
use std::path::Path;

/// A cell's content before it is written.
#[derive(Debug, Clone, PartialEq)]
enum CellValue {
    Number(f64),
    Bool(bool),
    Text(String),
    /// Excel's #N/A: a Figure 12 row of a phase that is not flown.
    NotAvailable,
    Blank,
}

impl CellValue {
    /// The cached result text of a formula cell.
    fn as_result(&self) -> String {
        match self {
            CellValue::Number(v) if v.is_finite() => v.to_string(),
            CellValue::Number(_) => "#NUM!".into(),
            CellValue::Bool(true) => "TRUE".into(),
            CellValue::Bool(false) => "FALSE".into(),
            CellValue::Text(t) => t.clone(),
            CellValue::NotAvailable => "#N/A".into(),
            CellValue::Blank => String::new(),
        }
    }
}

/// Add the "Input" and "launcher angles" sheets for a deck to a workbook; the launcher angles
/// sheet shows the manual's example (Figure 15).
pub fn add_input_sheets(wb: &mut Workbook, deck: &Deck) -> Result<(), XlsxError> {
    let l = layout();
    let la = &l.launcher_angles;
    let example = LauncherAnglesInput {
        cross_displacement_ft: la.cross_displacement_ft,
        zero_wind: la.zero_wind.clone(),
        in_plane_wind: la.in_plane_wind.clone(),
        desired_in_plane_ft: la.desired_in_plane_ft,
        desired_cross_plane_ft: la.desired_cross_plane_ft,
        azimuth_deg: deck.initial.azimuth_deg,
    };
    add_sheets(wb, deck, &example, None)
}

/// Add the "Input" sheet and the "launcher angles" sheet that `skyaero angles` flew, with its
/// closed-loop refinement.
pub fn add_angles_sheets(
    wb: &mut Workbook,
    deck: &Deck,
    solution: &AnglesSolution,
) -> Result<(), XlsxError> {
    add_sheets(wb, deck, &solution.sheet, Some(solution))
}

fn add_sheets(
    wb: &mut Workbook,
    deck: &Deck,
    sheet: &LauncherAnglesInput,
    refinement: Option<&AnglesSolution>,
) -> Result<(), XlsxError> {
    let l = layout();
    let prepared = Prepared::unvalidated(deck.clone());
    let plan = Plan::new(l, &prepared)?;
    let ws = wb.add_worksheet();
    ws.set_name(&l.sheet)?;
    plan.write_input(ws)?;
    super::print::input_sheet(ws, l)?;
    let ws = wb.add_worksheet();
    ws.set_name(&l.launcher_angles.sheet)?;
    write_launcher_angles(ws, l, &prepared, sheet, refinement)?;
    super::print::whole_sheet(ws, true, None)
}

/// A workbook holding only a deck's Input sheets, with fixed document properties so the file
/// is byte-for-byte reproducible (the committed template and samples are tested against it).
pub fn input_workbook(deck: &Deck) -> Result<Workbook, XlsxError> {
    let mut wb = Workbook::new();
    wb.set_properties(&template_properties());
    add_input_sheets(&mut wb, deck)?;
    Ok(wb)
}

/// The template: the Input sheets with the manual's example rocket.
pub fn template_workbook() -> Result<Workbook, XlsxError> {
    input_workbook(&manual_single_stage())
}

/// Write the template to `path` atomically (temporary sibling file, then rename).
pub fn write_template(path: &Path) -> Result<(), super::WriteError> {
    let bytes = template_workbook()
        .and_then(|mut wb| wb.save_to_buffer())
        .map_err(|source| super::WriteError::Workbook {
            path: path.to_path_buf(),
            source,
        })?;
    super::atomic::write_atomically(path, &[], &bytes)
}

/// Document properties with a fixed creation date, for a reproducible template.
fn template_properties() -> DocProperties {
    let created = ExcelDateTime::from_ymd(2024, 1, 1).unwrap_or_default();
    DocProperties::new()
        .set_title("SKYAERO input template")
        .set_subject("SKYAERO 2-DOF sounding-rocket trajectory input")
        .set_author("skyaero")
        .set_creation_datetime(&created)
}

/// A fill in a class colour with a thin border.
fn class_format(l: &Layout, class: Class) -> Format {
    let base = Format::new()
        .set_background_color(Color::from(l.colours.of(class)))
        .set_border(FormatBorder::Thin);
    match class {
        Class::Title => base.set_bold().set_font_size(12),
        Class::Header => base.set_bold().set_text_wrap(),
        Class::Guidance => base.set_italic(),
        _ => base,
    }
}

/// The value-cell format of a class and optional number format.
fn value_format(l: &Layout, class: Class, num_format: Option<&str>) -> Format {
    let f = class_format(l, class);
    match (num_format, class) {
        (Some(n), _) => f.set_num_format(n),
        (None, Class::Computed) => f.set_num_format("0.0000"),
        _ => f,
    }
}

/// A deck's values at layout positions: everything the Input sheet needs, resolved once.
struct Plan<'a> {
    layout: &'a Layout,
    prepared: &'a Prepared,
    deck: &'a Deck,
    json: Json,
    /// Value cell of every scalar: global keys, and `stages[i].<key>` for stage rows.
    cells: HashMap<String, CellRef>,
}

/// Where a formula is evaluated: the stage block and the table row, if any.
#[derive(Clone, Copy)]
struct Scope<'t> {
    stage: Option<usize>,
    table: Option<TableScope<'t>>,
}

/// A data row of a table being written.
#[derive(Clone, Copy)]
struct TableScope<'t> {
    table: &'t Table,
    /// The header row's first cell, absolute.
    at: CellRef,
    row: usize,
    count: usize,
}

impl<'a> Plan<'a> {
    fn new(layout: &'a Layout, prepared: &'a Prepared) -> Result<Plan<'a>, XlsxError> {
        let deck = prepared.deck();
        let json = serde_json::to_value(deck)
            .map_err(|e| XlsxError::ParameterError(format!("the deck does not serialise: {e}")))?;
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
        Ok(Plan {
            layout,
            prepared,
            deck,
            json,
            cells,
        })
    }

    fn write_input(&self, ws: &mut Worksheet) -> Result<(), XlsxError> {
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
        for t in [&l.phases, &l.weights, &l.wind] {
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
                let value = self.input_value(r, scope.stage);
                write_value(ws, v, &value, &fmt)?;
            }
            _ => {
                let value = match r.value {
                    Some(c) => CellValue::Number(c),
                    None => self.computed_scalar(&r.key, scope.stage),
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
        let resolved = formula.and_then(|f| self.resolve(f, scope));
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

    /// The deck's value of an input row, as its kind writes it.
    fn input_value(&self, r: &Row, stage: Option<usize>) -> CellValue {
        let node = match stage {
            Some(i) => self.json.get("stages").and_then(|s| s.get(i)),
            None => Some(&self.json),
        };
        let Some(node) = node else {
            return CellValue::Blank;
        };
        let v = json_path(node, &r.key);
        match (r.kind, v) {
            (Kind::NumberOrFalse, None | Some(Json::Null)) => CellValue::Bool(false),
            (Kind::WindSelector, Some(Json::String(s))) => match s.as_str() {
                "in_plane" => CellValue::Bool(true),
                "cross_plane" => CellValue::Bool(false),
                "both" => CellValue::Text("both".into()),
                _ => CellValue::Text("none".into()),
            },
            (_, Some(v)) => json_cell(v),
            (_, None) => CellValue::Blank,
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
        let rows = self.table_rows(t, stage);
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
                self.write_table_cell(ws, (k, c), rows.get(row), stage, here, &fmt)?;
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
        row: Option<&Json>,
        stage: Option<usize>,
        here: TableScope,
        fmt: &Format,
    ) -> Result<(), XlsxError> {
        let index = here.row;
        let cell = here.at.right(k).down(1 + index as u32);
        match (c.class, &c.field) {
            (Class::Input, Some(field)) => {
                let v = row
                    .and_then(|r| r.get(field.as_str()))
                    .map_or(CellValue::Blank, json_cell);
                write_value(ws, cell, &v, fmt)
            }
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
                let value = self.computed_table_cell(&here.table.key, &c.id, stage, index);
                let formula = c.formula_for_row(index, here.count);
                let scope = Scope {
                    stage,
                    table: Some(here),
                };
                self.write_computed(ws, cell, formula, &value, scope, fmt)
            }
        }
    }

    /// The deck's rows of a table (JSON objects), empty for a stage the deck does not have.
    fn table_rows(&self, t: &Table, stage: Option<usize>) -> Vec<Json> {
        let node = match stage {
            Some(i) => self.json.get("stages").and_then(|s| s.get(i)),
            None => Some(&self.json),
        };
        node.and_then(|n| json_path(n, &t.key))
            .and_then(Json::as_array)
            .cloned()
            .unwrap_or_default()
    }

    /// Replace a formula's placeholders by cell references; `None` if one points at no cell.
    fn resolve(&self, formula: &str, scope: Scope) -> Option<String> {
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
        let n = self.table_rows(t, Some(stage)).len() as u32;
        if n < 2 {
            return None;
        }
        let origin = self.layout.stages.origins.get(stage)?.offset(t.at);
        let (k, _) = t.column(id)?;
        let first = origin.right(k).down(if tail { 2 } else { 1 });
        let last = origin.right(k).down(if tail { n } else { n - 1 });
        Some(format!("{first}:{last}"))
    }

    /// The engine's value of a computed scalar (model §3–§8).
    fn computed_scalar(&self, key: &str, stage: Option<usize>) -> CellValue {
        match stage {
            Some(i) => match self.deck.stages.get(i) {
                Some(s) => self.stage_value(key, i, s),
                None => CellValue::Blank,
            },
            None => self.global_value(key),
        }
    }

    /// A global computed cell: a constant, or one of the prepared run's computed cells.
    fn global_value(&self, key: &str) -> CellValue {
        let v = match key {
            "constant.pi" => std::f64::consts::PI,
            "constant.deg_to_rad" => std::f64::consts::PI / 180.0,
            _ => {
                let Some(key) = key.strip_prefix("cached.") else {
                    return CellValue::Blank;
                };
                match self.prepared.computed_cells().find(|c| c.0 == key) {
                    Some((_, v)) => v,
                    None => return CellValue::Blank,
                }
            }
        };
        CellValue::Number(v)
    }

    /// Figure 9's white cells and the thrust table's sums (manual §2.6, model §5).
    fn stage_value(&self, key: &str, i: usize, s: &crate::deck::Stage) -> CellValue {
        let flown = |n: u8| self.deck.phase(PhaseId(n)).enabled;
        let duration = |n: u8| {
            let p = self.deck.phase(PhaseId(n));
            if p.enabled {
                p.duration_s
            } else {
                0.0
            }
        };
        let times = self.prepared.phase_table_times();
        let end = |n: u8| times.get(usize::from(n) - 1).map_or(0.0, |e| e.1);
        let impulse = self
            .prepared
            .stages()
            .get(i)
            .map_or(0.0, |f| f.total_impulse_lbf_s);
        let v = match (key, i) {
            ("display.burn_time_s", _) => {
                let roles = &self.layout.stages.phase_roles;
                roles.phase("powered", i).map_or(0.0, duration)
            }
            ("display.delay_s", 0) => duration(1) + duration(2),
            ("display.delay_s", 1) => duration(6),
            ("display.delay_s", _) => duration(9),
            ("display.separation_s", 0) if (6..=8).any(flown) => end(5),
            ("display.separation_s", 1) if (9..=11).any(flown) => end(8),
            ("display.separation_s", _) => return CellValue::Bool(false),
            ("display.total_impulse_lbf_s", _) => impulse,
            ("display.vacuum_isp_s", _) if s.propellant_weight_lb > 0.0 => {
                impulse / s.propellant_weight_lb
            }
            ("display.vacuum_isp_s", _) => 0.0,
            _ => return CellValue::Blank,
        };
        CellValue::Number(v)
    }

    /// The engine's value of a computed table cell.
    fn computed_table_cell(
        &self,
        table: &str,
        column: &str,
        stage: Option<usize>,
        row: usize,
    ) -> CellValue {
        let number = |v: Option<f64>| v.map_or(CellValue::Blank, CellValue::Number);
        match (table, stage) {
            ("phases", _) => {
                let e = self.prepared.phase_table_times().get(row);
                number(e.map(|e| if column == "start" { e.0 } else { e.1 }))
            }
            ("display.weights", _) => self.weight_cell(column, row),
            ("wind.profile", _) => number(
                self.prepared
                    .wind_table()
                    .get(row)
                    .and_then(|w| wind_cell(w, column)),
            ),
            (key, Some(i)) => match self.deck.stages.get(i) {
                Some(s) => number(self.stage_table_cell(key, column, i, s, row)),
                None => CellValue::Blank,
            },
            _ => CellValue::Blank,
        }
    }

    /// Time+ignition, vacuum thrust and power-off Cd (manual Figure 10, model §5–§6).
    fn stage_table_cell(
        &self,
        key: &str,
        column: &str,
        i: usize,
        s: &crate::deck::Stage,
        row: usize,
    ) -> Option<f64> {
        match (key, column) {
            ("thrust", "time_plus_ignition") => {
                let powered = self.layout.stages.phase_roles.phase("powered", i)?;
                let start = self
                    .prepared
                    .phase_table_times()
                    .get(usize::from(powered) - 1)?
                    .0;
                Some(s.thrust.get(row)?.time_s + start)
            }
            ("thrust", "vacuum") => self.prepared.vacuum_thrust_lbf(i, row),
            ("drag", "cd_power_off") => self.prepared.power_off_cd(i, row),
            _ => None,
        }
    }

    /// A Figure 12 cell: #N/A for a phase that is not flown.
    fn weight_cell(&self, column: &str, row: usize) -> CellValue {
        let Some(w) = self.prepared.weights().get(row) else {
            return CellValue::Blank;
        };
        let v = match column {
            "initial_weight" => w.initial_weight_lb,
            "initial_mass" => w.initial_mass_slug,
            "final_weight" => w.final_weight_lb,
            _ => return CellValue::Blank,
        };
        v.map_or(CellValue::NotAvailable, CellValue::Number)
    }
}

/// Resolved wind cells (manual Figure 3a).
fn wind_cell(w: &ResolvedWind, column: &str) -> Option<f64> {
    match column {
        "resolved_altitude" => Some(w.altitude_agl_ft),
        "in_plane" => Some(w.in_plane_fps),
        "cross_plane" => Some(w.cross_plane_fps),
        "gradient" => Some(w.gradient_per_s),
        _ => None,
    }
}

/// "3 - First Stage Powered Flight on launcher": the label of phase row `index` (Figure 12).
fn row_label(index: usize) -> String {
    u8::try_from(index + 1).map_or_else(|_| String::new(), |n| PhaseId(n).to_string())
}

/// A JSON node by a dotted path.
fn json_path<'j>(node: &'j Json, path: &str) -> Option<&'j Json> {
    path.split('.').try_fold(node, |n, part| n.get(part))
}

/// A JSON leaf as a cell.
fn json_cell(v: &Json) -> CellValue {
    match v {
        Json::Number(n) => n.as_f64().map_or(CellValue::Blank, CellValue::Number),
        Json::Bool(b) => CellValue::Bool(*b),
        Json::String(s) => CellValue::Text(s.clone()),
        _ => CellValue::Blank,
    }
}

/// A plain value into a cell.
fn write_value(
    ws: &mut Worksheet,
    at: CellRef,
    v: &CellValue,
    fmt: &Format,
) -> Result<(), XlsxError> {
    match v {
        CellValue::Number(n) => ws.write_number_with_format(at.row, at.col, *n, fmt),
        // Excel shows booleans as TRUE/FALSE whatever the format; LibreOffice stores them as
        // numbers and needs the format to show TRUE/FALSE rather than 1/0 (a FALSE deployment
        // time would otherwise read as "0 s").
        CellValue::Bool(b) => {
            let f = fmt.clone().set_num_format("\"TRUE\";\"TRUE\";\"FALSE\"");
            ws.write_boolean_with_format(at.row, at.col, *b, &f)
        }
        CellValue::Text(t) => ws.write_string_with_format(at.row, at.col, t, fmt),
        CellValue::NotAvailable => {
            let f = Formula::new("NA()").set_result("#N/A");
            ws.write_formula_with_format(at.row, at.col, f, fmt)
        }
        CellValue::Blank => ws.write_blank(at.row, at.col, fmt),
    }
    .map(|_| ())
}

/// The "launcher angles" sheet (manual Figure 15, model §11): the inputs in light blue, the
/// settings as formulas with `launcher_angles`' values cached. The azimuth adds the Input
/// sheet's trajectory azimuth. The template shows the manual's example; `skyaero angles` the
/// tables it flew and its closed-loop refinement below them.
fn write_launcher_angles(
    ws: &mut Worksheet,
    l: &Layout,
    prepared: &Prepared,
    sheet: &LauncherAnglesInput,
    refinement: Option<&AnglesSolution>,
) -> Result<(), XlsxError> {
    let la = &l.launcher_angles;
    for (c, w) in (0u16..).zip(&la.widths) {
        ws.set_column_width(c, *w)?;
    }
    ws.write_string_with_format(0, 0, &la.title, &class_format(l, Class::Title))?;
    let guidance = match refinement {
        None => la.guidance.clone(),
        Some(_) => "Flown by skyaero angles (manual §3.3): D_c at QE = 90° with the cross wind, \
                    the zero-wind and in-plane-wind sweeps, then the closed-loop refinement \
                    below (both wind components and Coriolis applied)."
            .to_string(),
    };
    // The guidance is a paragraph: wrapped across the sheet's columns, its row tall enough.
    let last = la.widths.len().saturating_sub(1) as u16;
    let per_line: f64 = la.widths.iter().sum::<f64>() * 0.95;
    let lines = (guidance.chars().count() as f64 / per_line).ceil().max(1.0);
    let wrapped = class_format(l, Class::Guidance).set_text_wrap();
    ws.merge_range(1, 0, 1, last, &guidance, &wrapped)?;
    ws.set_row_height(1, 15.0 * lines)?;
    write_headers(ws, l, la.cross_at, &la.cross_groups, &la.cross_headers)?;
    // The in-plane table goes below the zero-wind table, however long the sweep.
    let below = la.cross_at.row + 1 + sheet.zero_wind.len() as u32 + 2;
    let in_plane_at = CellRef {
        row: la.in_plane_at.row.max(below),
        col: la.in_plane_at.col,
    };
    write_headers(
        ws,
        l,
        in_plane_at,
        &la.in_plane_groups,
        &la.in_plane_headers,
    )?;
    // Ranges to a tenth of a foot and tilts to the thousandth of a degree, as the manual
    // prints them (Figure 15); the cells keep the full values.
    let input = value_format(l, Class::Input, Some("0.0"));
    let tilt = value_format(l, Class::Input, Some("0.0##"));
    let computed = value_format(l, Class::Computed, Some("0.000000000"));
    let c0 = la.cross_at.down(1);
    ws.write_number_with_format(c0.row, c0.col, sheet.cross_displacement_ft, &input)?;
    ws.write_number_with_format(c0.row, c0.col + 3, sheet.desired_in_plane_ft, &input)?;
    ws.write_number_with_format(c0.row, c0.col + 4, sheet.desired_cross_plane_ft, &input)?;
    write_pairs(ws, c0.right(1), &sheet.zero_wind, (&input, &tilt))?;
    let i0 = in_plane_at.down(1);
    write_pairs(ws, i0, &sheet.in_plane_wind, (&input, &tilt))?;
    let a = prepared.launcher_angles(sheet.clone());
    let zero_range = column_range(c0.right(1), sheet.zero_wind.len());
    let zero_tilt = column_range(c0.right(2), sheet.zero_wind.len());
    let wind_range = column_range(i0, sheet.in_plane_wind.len());
    let wind_tilt = column_range(i0.right(1), sheet.in_plane_wind.len());
    let excess = format!("({}-{})", c0, c0.right(4));
    let x = format!("ABS{excess}");
    let tc = c0.right(5);
    let ti = i0.right(2);
    let az = l.row("initial.azimuth_deg").map_or_else(
        || "0".to_string(),
        |r| format!("'{}'!{}", l.sheet, r.value_at()),
    );
    let cells = [
        (
            tc,
            format!(
                "-SIGN{excess}*{}",
                interpolation(&x, &zero_range, &zero_tilt)
            ),
            a.cross_tilt_deg,
        ),
        (
            ti,
            interpolation(&c0.right(3).to_string(), &wind_range, &wind_tilt),
            a.in_plane_tilt_deg,
        ),
        (
            i0.right(3),
            format!("SQRT({tc}^2+{ti}^2)"),
            a.total_tilt_deg,
        ),
        (
            i0.right(4),
            format!("90-{}", i0.right(3)),
            a.quadrant_elevation_deg,
        ),
        (
            i0.right(5),
            format!("{az}+DEGREES(ATAN2({ti},{tc}))"),
            a.launcher_azimuth_deg,
        ),
    ];
    for (at, formula, value) in cells {
        let f = Formula::new(formula).set_result(CellValue::Number(value).as_result());
        ws.write_formula_with_format(at.row, at.col, f, &computed)?;
    }
    if let Some(r) = refinement {
        let at = i0.down(sheet.in_plane_wind.len() as u32 + 2);
        write_refinement(ws, l, at, r)?;
    }
    Ok(())
}

/// The closed-loop refinement: one row per flight at a setting, the sheet's own first.
fn write_refinement(
    ws: &mut Worksheet,
    l: &Layout,
    at: CellRef,
    r: &AnglesSolution,
) -> Result<(), XlsxError> {
    let groups = [
        "Closed loop (skyaero)".to_string(),
        String::new(),
        String::new(),
        "achieved, both winds + Coriolis".to_string(),
        String::new(),
        String::new(),
    ];
    let headers = [
        "Flight".to_string(),
        "QE, deg".to_string(),
        "Launcher Azimuth, deg".to_string(),
        "Achieved In-Plane Impact Point Component, ft".to_string(),
        "Achieved Cross-Plane Impact Point Component, ft".to_string(),
        "Miss Distance, ft".to_string(),
    ];
    write_headers(ws, l, at, &groups, &headers)?;
    let computed = value_format(l, Class::Computed, Some("0.000000"));
    let whole = value_format(l, Class::Computed, Some("0"));
    let ft = value_format(l, Class::Computed, Some("0.00"));
    for (k, it) in (1u32..).zip(&r.iterations) {
        let row = at.row + k;
        ws.write_number_with_format(row, at.col, it.iteration as f64, &whole)?;
        ws.write_number_with_format(row, at.col + 1, it.qe_deg, &computed)?;
        ws.write_number_with_format(row, at.col + 2, it.launcher_azimuth_deg, &computed)?;
        ws.write_number_with_format(row, at.col + 3, it.achieved_downrange_ft, &ft)?;
        ws.write_number_with_format(row, at.col + 4, it.achieved_crossrange_ft, &ft)?;
        ws.write_number_with_format(row, at.col + 5, it.miss_ft, &ft)?;
    }
    let last = r.last();
    let note_row = at.row + r.iterations.len() as u32 + 2;
    ws.write_string_with_format(
        note_row,
        at.col,
        format!(
            "Flight 0 is the sheet's setting above; each later flight corrects QE and azimuth by \
             a Newton step on the tilt. Set the launcher to QE {:.4}° and azimuth {:.4}°: the \
             impact is {:.1} ft from the target.",
            last.qe_deg, last.launcher_azimuth_deg, last.miss_ft
        ),
        &class_format(l, Class::Guidance),
    )?;
    Ok(())
}

/// Group labels above a header row, and the headers.
fn write_headers(
    ws: &mut Worksheet,
    l: &Layout,
    at: CellRef,
    groups: &[String],
    headers: &[String],
) -> Result<(), XlsxError> {
    let title = class_format(l, Class::Title);
    let header = class_format(l, Class::Header);
    for (k, g) in (0u16..).zip(groups) {
        if !g.is_empty() && at.row > 0 {
            ws.write_string_with_format(at.row - 1, at.col + k, g, &title)?;
        }
    }
    for (k, h) in (0u16..).zip(headers) {
        ws.write_string_with_format(at.row, at.col + k, h, &header)?;
    }
    ws.set_row_height(at.row, l.launcher_angles.header_height)?;
    Ok(())
}

/// (range, tilt) pairs down two columns from `at`.
fn write_pairs(
    ws: &mut Worksheet,
    at: CellRef,
    pairs: &[(f64, f64)],
    (range_fmt, tilt_fmt): (&Format, &Format),
) -> Result<(), XlsxError> {
    for (k, (range, tilt)) in (0u32..).zip(pairs) {
        ws.write_number_with_format(at.row + k, at.col, *range, range_fmt)?;
        ws.write_number_with_format(at.row + k, at.col + 1, *tilt, tilt_fmt)?;
    }
    Ok(())
}

/// "B5:B9": `n` cells down from `at`.
fn column_range(at: CellRef, n: usize) -> String {
    let last = at.down(u32::try_from(n.saturating_sub(1)).unwrap_or(0));
    format!("{at}:{last}")
}

/// Linear interpolation of `ys` at `x` in ascending `xs`, clamped at the ends, as
/// `interpolate_clamped` does (model §11).
fn interpolation(x: &str, xs: &str, ys: &str) -> String {
    let seg = format!("MATCH({x},{xs},1)-1");
    format!(
        "IF({x}<=INDEX({xs},1),INDEX({ys},1),IF({x}>=INDEX({xs},ROWS({xs})),INDEX({ys},ROWS({ys})),\
         FORECAST({x},OFFSET(INDEX({ys},1),{seg},0,2),OFFSET(INDEX({xs},1),{seg},0,2))))"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placeholders_resolve_to_cells() {
        let prepared = Prepared::unvalidated(manual_single_stage());
        let plan = Plan::new(layout(), &prepared).unwrap();
        let global = Scope {
            stage: None,
            table: None,
        };
        assert_eq!(
            plan.resolve("2*PI()/{initial.yaw_wavelength_ft}", global),
            Some("2*PI()/C36".into())
        );
        assert_eq!(plan.resolve("{nope}", global), None);
        let stage = Scope {
            stage: Some(0),
            table: None,
        };
        assert_eq!(
            plan.resolve("{phase.powered.start}", stage),
            Some("E50".into())
        );
        // The first stage's thrust table has 27 rows from row 22.
        assert_eq!(
            plan.resolve("{tail:thrust.time}", stage),
            Some("Q23:Q48".into())
        );
        let second = Scope {
            stage: Some(1),
            table: None,
        };
        assert_eq!(plan.resolve("{head:thrust.time}", second), None);
    }

    #[test]
    fn the_template_builds() {
        let mut wb = template_workbook().unwrap();
        let bytes = wb.save_to_buffer().unwrap();
        assert!(bytes.starts_with(b"PK"));
    }
}
