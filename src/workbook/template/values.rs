//! What each cell of the Input sheet holds: the deck's inputs as their row kinds write them,
//! and the prepared run's computed (white) cells — the engine's values, never recomputed here.

use super::cells::CellValue;
use crate::deck::{Deck, DragPoint, PhaseId, Stage, ThrustPoint, WindPoint};
use crate::layout::{Kind, Layout, Row, Table};
use crate::sim::{Prepared, ResolvedWind};
use rust_xlsxwriter::XlsxError;
use serde_json::Value as Json;

/// The deck (as JSON, laid out like the layout's keys) and its prepared run.
pub(super) struct Values<'a> {
    layout: &'a Layout,
    prepared: &'a Prepared,
    deck: &'a Deck,
    json: Json,
}

impl<'a> Values<'a> {
    pub(super) fn new(layout: &'a Layout, prepared: &'a Prepared) -> Result<Values<'a>, XlsxError> {
        let deck = prepared.deck();
        // The scalars by their layout keys; the long tables are read from the deck itself
        // (`table_rows`), so a table of any length costs no JSON tree.
        let mut scalars = deck.clone();
        scalars.wind.profile = Vec::new();
        for s in &mut scalars.stages {
            s.thrust = Vec::new();
            s.drag = Vec::new();
        }
        let mut json = serde_json::to_value(&scalars)
            .map_err(|e| XlsxError::ParameterError(format!("the deck does not serialise: {e}")))?;
        // A deck file leaves the planar model implied; the Flight Model cell states it, so the
        // sheet says which equations fly it.
        if let Some(options) = json.get_mut("options").and_then(Json::as_object_mut) {
            options.insert("model".into(), Json::from(deck.options.model.name()));
        }
        Ok(Values {
            layout,
            prepared,
            deck,
            json,
        })
    }

    /// The deck's value of an input row, as its kind writes it.
    pub(super) fn input_value(&self, r: &Row, stage: Option<usize>) -> CellValue {
        let node = match stage {
            Some(i) => self.json.get("stages").and_then(|s| s.get(i)),
            None => Some(&self.json),
        };
        let Some(node) = node else {
            return CellValue::Blank;
        };
        let v = json_path(node, &r.key);
        match (r.kind, v) {
            (Kind::NumberOrFalse, None | Some(Json::Null)) => CellValue::FalseOrNumber,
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

    /// The deck's rows of a table, empty for a stage the deck does not have: the deck's own
    /// thrust, drag and wind tables, any other table's rows by its key.
    pub(super) fn table_rows(&self, t: &Table, stage: Option<usize>) -> TableRows<'a> {
        let stage_of = |i: usize| self.deck.stages.get(i);
        match (t.key.as_str(), stage) {
            ("thrust", Some(i)) => TableRows::Thrust(stage_of(i).map_or(&[], |s| &s.thrust)),
            ("drag", Some(i)) => TableRows::Drag(stage_of(i).map_or(&[], |s| &s.drag)),
            ("wind.profile", None) => TableRows::Wind(&self.deck.wind.profile),
            _ => {
                let node = match stage {
                    Some(i) => self.json.get("stages").and_then(|s| s.get(i)),
                    None => Some(&self.json),
                };
                TableRows::Json(
                    node.and_then(|n| json_path(n, &t.key))
                        .and_then(Json::as_array)
                        .cloned()
                        .unwrap_or_default(),
                )
            }
        }
    }

    /// The engine's value of a computed scalar (model §3–§8).
    pub(super) fn computed_scalar(&self, key: &str, stage: Option<usize>) -> CellValue {
        match stage {
            Some(i) => match self.deck.stages.get(i) {
                Some(s) => self.stage_value(key, i, s),
                None => CellValue::Blank,
            },
            None => self.global_value(key),
        }
    }

    /// The engine's value of a computed table cell.
    pub(super) fn computed_table_cell(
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
    fn stage_value(&self, key: &str, i: usize, s: &Stage) -> CellValue {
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

    /// Time+ignition, vacuum thrust and power-off Cd (manual Figure 10, model §5–§6).
    fn stage_table_cell(
        &self,
        key: &str,
        column: &str,
        i: usize,
        s: &Stage,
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

/// A table's input rows: the deck's typed rows, or JSON objects for the short tables.
pub(super) enum TableRows<'a> {
    Thrust(&'a [ThrustPoint]),
    Drag(&'a [DragPoint]),
    Wind(&'a [WindPoint]),
    Json(Vec<Json>),
}

impl TableRows<'_> {
    pub(super) fn len(&self) -> usize {
        match self {
            TableRows::Thrust(r) => r.len(),
            TableRows::Drag(r) => r.len(),
            TableRows::Wind(r) => r.len(),
            TableRows::Json(r) => r.len(),
        }
    }

    /// The input cell of `field` in row `row`: what the row's JSON would write (a number, or
    /// blank where JSON has none — a non-finite value), without building it.
    pub(super) fn cell(&self, row: usize, field: &str) -> CellValue {
        let number = |v: Option<f64>| {
            v.filter(|v| v.is_finite())
                .map_or(CellValue::Blank, CellValue::Number)
        };
        match self {
            TableRows::Thrust(r) => number(r.get(row).and_then(|p| match field {
                "time_s" => Some(p.time_s),
                "thrust_lbf" => Some(p.thrust_lbf),
                _ => None,
            })),
            TableRows::Drag(r) => number(r.get(row).and_then(|p| match field {
                "mach" => Some(p.mach),
                "cd_power_on" => Some(p.cd_power_on),
                "cp_base" => Some(p.cp_base),
                _ => None,
            })),
            TableRows::Wind(r) => number(r.get(row).and_then(|p| match field {
                "altitude_agl_ft" => Some(p.altitude_agl_ft),
                "north_fps" => Some(p.north_fps),
                "east_fps" => Some(p.east_fps),
                _ => None,
            })),
            TableRows::Json(r) => r
                .get(row)
                .and_then(|r| r.get(field))
                .map_or(CellValue::Blank, json_cell),
        }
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
pub(super) fn row_label(index: usize) -> String {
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
