//! Deck assembly: every input of the layout looked up on the label-searchable sheet, parsed,
//! recorded (deck JSON, origins, the found list) or reported as a problem; then the deck.

use super::super::cell::{classify, number, shown, Cell, CellProblem};
use super::error::{InputProblem, LabelCandidate};
use super::grid::Grid;
use super::labels::{LabelMap, LabelPlace};
use super::search::{Claimed, Hit, Sheet, TableHit};
use super::value::{display, expected, parse_value, set_path, table_value};
use super::words::Score;
use super::FoundInput;
use crate::deck::{Deck, PhaseId, Provenance, Warning, WarningCode, PHASE_COUNT};
use crate::layout::{CellRef, Class, Column, Layout, Row, Table};
use serde_json::{Map, Value as Json};
use std::collections::{BTreeMap, HashMap};

/// Reads one sheet against the layout.
pub(super) struct SheetReader<'a> {
    pub(super) sheet: Sheet<'a>,
    /// The user's label map: inputs it names are read where it says.
    pub(super) map: &'a LabelMap,
}

/// What one stage block or the whole sheet produced.
#[derive(Default)]
pub(super) struct Collected {
    pub(super) json: Map<String, Json>,
    pub(super) origins: BTreeMap<String, String>,
    /// Key → value cell and label text, for problems found after reading.
    pub(super) cells: HashMap<String, (CellRef, String)>,
    pub(super) found: Vec<FoundInput>,
    pub(super) problems: Vec<InputProblem>,
    pub(super) warnings: Vec<String>,
    /// The tables read, so that numbers outside them can be told apart.
    pub(super) claimed: Vec<Claimed>,
}

impl Collected {
    pub(super) fn absorb(&mut self, other: Collected) {
        self.origins.extend(other.origins);
        self.found.extend(other.found);
        self.problems.extend(other.problems);
        self.warnings.extend(other.warnings);
        self.claimed.extend(other.claimed);
    }
}

type Output = (Deck, Provenance, Vec<FoundInput>);

impl<'a> SheetReader<'a> {
    pub(super) fn new(layout: &'a Layout, grid: &'a Grid, map: &'a LabelMap) -> SheetReader<'a> {
        SheetReader {
            sheet: Sheet::new(layout, grid),
            map,
        }
    }

    /// An input the label map places: at its cell, or at its label's text.
    pub(super) fn read_mapped(&self, r: &Row, place: &LabelPlace, key: String, c: &mut Collected) {
        const FROM_MAP: &str = "from the label map";
        match place {
            LabelPlace::Label(text) => {
                let hits = self.sheet.find_label(std::iter::once(text.as_str()));
                if hits.is_empty() {
                    let label = format!("label {text:?} ({FROM_MAP})");
                    let mut p = self.absent(&key, None, &label, self.missing(r), None);
                    p.candidates = self
                        .sheet
                        .nearest(std::iter::once(text.as_str()), |_| false)
                        .iter()
                        .map(|h| self.candidate(h))
                        .collect();
                    c.problems.push(p);
                } else {
                    self.read_row_at(r, &hits, key, c);
                }
            }
            LabelPlace::Cell { sheet, at } => {
                if let Some(s) = sheet.as_ref().filter(|s| {
                    crate::label::squash(s) != crate::label::squash(&self.sheet.grid.name)
                }) {
                    c.problems.push(self.problem(
                        &key,
                        Some(*at),
                        FROM_MAP,
                        CellProblem {
                            found: format!("a cell on the sheet {s:?}"),
                            expected: format!(
                                "a cell on the input sheet {:?}",
                                self.sheet.grid.name
                            ),
                            fix: None,
                        },
                    ));
                    return;
                }
                let hit = Hit {
                    at: *at,
                    text: FROM_MAP,
                };
                match parse_value(r, &classify(self.sheet.grid.get(*at)), &mut c.warnings) {
                    Ok(v) => self.record(r, &key, &hit, *at, v, c),
                    Err(m) => c.problems.push(self.problem(&key, Some(*at), FROM_MAP, m)),
                }
            }
        }
    }

    /// The whole sheet: scalars, cached white cells, phases, wind, stages; then the deck.
    pub(super) fn read(&self, default_title: &str) -> Result<Output, Vec<InputProblem>> {
        let mut c = Collected::default();
        let mut cached = BTreeMap::new();
        for r in &self.sheet.layout.rows {
            if r.class == Class::Input {
                self.read_row(r, &mut c);
            } else if let Some(name) = r.key.strip_prefix("cached.") {
                self.read_cached(r, name, &mut c, &mut cached);
            } else if r.key.starts_with("constant.") {
                self.check_constant(r, &mut c);
            }
        }
        self.check_triggers(&mut c);
        let flown = self.read_phases(&mut c);
        self.read_wind(&mut c);
        self.read_acknowledgements(&mut c);
        self.read_stages(flown, &mut c);
        self.check_unread_wind(&mut c);
        if !c.json.contains_key("title") {
            c.json.insert("title".into(), Json::from(default_title));
        }
        if !c.problems.is_empty() {
            return Err(c.problems);
        }
        let mut deck: Deck = serde_json::from_value(Json::Object(c.json)).map_err(|e| {
            vec![InputProblem {
                key: String::new(),
                sheet: self.sheet.grid.name.clone(),
                cell: None,
                label: "the layout".into(),
                found: Some(format!("inputs that do not form a deck ({e})")),
                expected: "a deck".into(),
                fix: Some("this is a skyaero bug; please report it with the workbook".into()),
                candidates: Vec::new(),
            }]
        })?;
        deck.initial.workbook_launcher_length_ft =
            cached.get("simulation_launcher_length_ft").copied();
        let provenance = Provenance {
            origins: c.origins,
            cached,
            warnings: c
                .warnings
                .into_iter()
                .map(|w| Warning::new(WarningCode::Workbook, w))
                .collect(),
        };
        Ok((deck, provenance, c.found))
    }

    /// A deployment trigger at a descent altitude needs its altitude; other triggers ignore one
    /// (model §7, the skyaero extension rows).
    fn check_triggers(&self, c: &mut Collected) {
        for name in ["drogue_trigger", "main_trigger"] {
            let at_key = format!("chutes.{name}.at");
            let altitude_key = format!("chutes.{name}.altitude_agl_ft");
            let Some(Json::Object(t)) = c.json.get_mut("chutes").and_then(|ch| ch.get_mut(name))
            else {
                continue;
            };
            let at = t
                .get("at")
                .and_then(Json::as_str)
                .unwrap_or("schedule")
                .to_string();
            let has_altitude = t.contains_key("altitude_agl_ft");
            if at == "descent_altitude" && !has_altitude {
                let (cell, label) = c.cells.get(&at_key).cloned().unwrap_or_default();
                c.problems.push(self.absent(
                    &altitude_key,
                    Some(cell),
                    &label,
                    "a trigger altitude (AGL, ft) in the trigger's altitude row".into(),
                    Some("a descent_altitude trigger deploys at that altitude; give it, or pick another trigger"),
                ));
            } else if at != "descent_altitude" && has_altitude {
                t.remove("altitude_agl_ft");
                let (cell, label) = c.cells.get(&altitude_key).cloned().unwrap_or_default();
                c.warnings.push(format!(
                    "{} ({label}): a trigger altitude is given but the trigger is {at}; it is \
                     ignored",
                    self.sheet.cell_name(cell)
                ));
            }
        }
    }

    /// A cell that does not hold what belongs there.
    pub(super) fn problem(
        &self,
        key: &str,
        at: Option<CellRef>,
        label: &str,
        p: CellProblem,
    ) -> InputProblem {
        self.input_problem(key, at, label, Some(p.found), p.expected, p.fix)
    }

    /// Something not found: a label, a table, a column or a value.
    pub(super) fn absent(
        &self,
        key: &str,
        at: Option<CellRef>,
        label: &str,
        expected: String,
        fix: Option<&str>,
    ) -> InputProblem {
        self.input_problem(key, at, label, None, expected, fix.map(str::to_string))
    }

    /// The problem of `key` on this sheet, at `at` when its label was found.
    fn input_problem(
        &self,
        key: &str,
        at: Option<CellRef>,
        label: &str,
        found: Option<String>,
        expected: String,
        fix: Option<String>,
    ) -> InputProblem {
        InputProblem {
            key: key.to_string(),
            sheet: self.sheet.grid.name.clone(),
            cell: at.map(|a| a.to_string()),
            label: label.to_string(),
            found,
            expected,
            fix,
            candidates: Vec::new(),
        }
    }

    /// A label found by its words: among the cells whose words match the row's label, the one
    /// scoring best with a value of the row's kind beside it; two scoring equally are a tie.
    pub(super) fn place_by_words<'g>(&self, r: &Row, hits: Vec<(Hit<'g>, Score)>) -> Placed<'g> {
        let ok: Vec<(Hit<'g>, Score)> = hits
            .into_iter()
            .filter(|(h, _)| self.holds_value(r, h.at))
            .collect();
        match ok.as_slice() {
            [] => Placed::Nowhere,
            [(h, _)] => Placed::One(*h),
            [(h, a), (_, b), ..] if a > b => Placed::One(*h),
            [(_, a), ..] => {
                Placed::Tie(ok.iter().filter(|(_, s)| s == a).map(|(h, _)| *h).collect())
            }
        }
    }

    /// True when the value cell of a label holds a value of the row's kind, to the label's
    /// right (a note right of a row's value is never taken for its label).
    fn holds_value(&self, r: &Row, label: CellRef) -> bool {
        let at = self.sheet.value_cell(label, &r.units);
        let cell = classify(self.sheet.grid.get(at));
        at.col > label.col
            && !matches!(cell, Cell::Blank)
            && parse_value(r, &cell, &mut Vec::new()).is_ok()
    }

    /// The cells most like a table's column header, for "did you mean" (on the header row
    /// `row`, or anywhere in stage block `stage`, when given).
    pub(super) fn header_candidates(
        &self,
        col: &Column,
        row: Option<u32>,
        stage: Option<usize>,
    ) -> Vec<LabelCandidate> {
        self.sheet
            .nearest(col.headers(), |t| self.sheet.is_known_text(t))
            .into_iter()
            .filter(|h| row.is_none_or(|r| h.at.row == r))
            .filter(|h| stage.is_none_or(|n| self.sheet.in_stage(h.at, n)))
            .map(|h| self.candidate(&h))
            .collect()
    }

    /// Two or more labels matching an input equally by their words: refused, naming them.
    pub(super) fn tie(&self, key: &str, label: &str, r: &Row, hits: &[Hit]) -> InputProblem {
        let mut p = self.input_problem(
            key,
            None,
            label,
            Some(format!(
                "{} labels that match it equally by their words",
                hits.len()
            )),
            format!("one label for it, with {} beside it", expected(r)),
            Some("type the manual's label in the cell that holds it, or rename the other".into()),
        );
        p.candidates = hits.iter().map(|h| self.candidate(h)).collect();
        p
    }

    fn candidate(&self, h: &Hit) -> LabelCandidate {
        LabelCandidate {
            cell: self.sheet.cell_name(h.at),
            text: h.text.to_string(),
        }
    }

    /// The cells most like a missing row's label (in stage block `stage`, when given): texts
    /// that are exactly another input's label are left out.
    pub(super) fn candidates(&self, r: &Row, stage: Option<usize>) -> Vec<LabelCandidate> {
        let this = self.sheet.layout.normalise(&r.label);
        self.sheet
            .nearest(r.labels(), |t| {
                self.sheet.is_label_of_another(&r.key, t)
                    || (stage.is_some() && self.sheet.layout.normalise(t) == this)
            })
            .into_iter()
            .filter(|h| stage.is_none_or(|n| self.sheet.in_stage(h.at, n)))
            .map(|h| self.candidate(&h))
            .collect()
    }

    /// One scalar input outside the stage blocks: find its label (by its words when no cell
    /// spells it as the layout does), then read it.
    fn read_row(&self, r: &Row, c: &mut Collected) {
        if let Some(place) = self.map.get(&r.key) {
            return self.read_mapped(r, place, r.key.clone(), c);
        }
        let hits = self.sheet.find_label(r.labels());
        if hits.is_empty() && r.is_required_input() {
            match self.place_by_words(r, self.sheet.word_hits(r)) {
                Placed::One(h) => return self.read_row_at(r, &[h], r.key.clone(), c),
                Placed::Tie(hs) => return c.problems.push(self.tie(&r.key, &searched(r), r, &hs)),
                Placed::Nowhere => {}
            }
        }
        self.read_row_at(r, &hits, r.key.clone(), c);
    }

    /// One scalar input at its label hits: parse, record. `key` is the full deck path.
    pub(super) fn read_row_at(&self, r: &Row, hits: &[Hit], key: String, c: &mut Collected) {
        let Some(hit) = hits.first() else {
            if r.is_required_input() {
                let mut p = self.absent(&key, None, &searched(r), self.missing(r), None);
                p.candidates = self.candidates(r, stage_of_key(&key));
                c.problems.push(p);
            }
            return;
        };
        if hits.len() > 1 {
            let all: Vec<String> = hits.iter().map(|h| h.at.to_string()).collect();
            c.warnings.push(format!(
                "{}: the label {:?} appears in {}; {} is used",
                self.sheet.grid.name,
                hit.text,
                all.join(", "),
                hit.at
            ));
        }
        let at = self.sheet.value_cell(hit.at, &r.units);
        match parse_value(r, &classify(self.sheet.grid.get(at)), &mut c.warnings) {
            Ok(v) => self.record(r, &key, hit, at, v, c),
            Err(m) => c.problems.push(self.problem(&key, Some(at), hit.text, m)),
        }
    }

    /// What a missing label's row expects, and where.
    fn missing(&self, r: &Row) -> String {
        format!(
            "{} in the cell right of it (or under the block's \"Value\" header)",
            expected(r)
        )
    }

    /// A value read: into the JSON (at the row key, relative to a stage object), origins, found.
    pub(super) fn record(
        &self,
        r: &Row,
        key: &str,
        hit: &Hit,
        at: CellRef,
        v: Option<Json>,
        c: &mut Collected,
    ) {
        c.origins.insert(
            key.to_string(),
            format!("{} ({})", self.sheet.cell_name(at), hit.text),
        );
        c.cells.insert(key.to_string(), (at, hit.text.to_string()));
        c.found.push(FoundInput {
            key: key.to_string(),
            label: hit.text.to_string(),
            cell: self.sheet.cell_name(at),
            value: display(v.as_ref()),
        });
        if let Some(v) = v {
            set_path(&mut c.json, &r.key, v);
        }
    }

    /// A white cell the workbook carries: into `cached` when it holds a number.
    fn read_cached(
        &self,
        r: &Row,
        name: &str,
        c: &mut Collected,
        cached: &mut BTreeMap<String, f64>,
    ) {
        let Some(hit) = self.sheet.find_label(r.labels()).first().copied() else {
            return;
        };
        let at = self.sheet.value_cell(hit.at, &r.units);
        let cell = classify(self.sheet.grid.get(at));
        match number(&cell, "a number") {
            Ok(None) => {}
            Ok(Some(v)) => {
                cached.insert(name.to_string(), v);
                let key = format!("cached.{name}");
                c.origins.insert(
                    key.clone(),
                    format!("{} ({})", self.sheet.cell_name(at), hit.text),
                );
                c.found.push(FoundInput {
                    key,
                    label: hit.text.to_string(),
                    cell: self.sheet.cell_name(at),
                    value: v.to_string(),
                });
            }
            Err(_) => c.warnings.push(format!(
                "{} ({}): the computed cell shows {}; not cross-checked",
                self.sheet.cell_name(at),
                hit.text,
                shown(&cell)
            )),
        }
    }

    /// A physical constant (magenta, manual Figure 2) that a workbook carries with another value
    /// is not applied — the physics uses the model's constants — so say so.
    fn check_constant(&self, r: &Row, c: &mut Collected) {
        let Some(ours) = r.value else {
            return;
        };
        let Some(hit) = self.sheet.find_label(r.labels()).first().copied() else {
            return;
        };
        let at = self.sheet.value_cell(hit.at, &r.units);
        if let Ok(Some(theirs)) = number(&classify(self.sheet.grid.get(at)), "a number") {
            if (theirs - ours).abs() > 1e-6 * ours.abs().max(1e-12) {
                c.warnings.push(format!(
                    "{} ({}): the workbook's constant is {theirs} but skyaero's physics uses \
                     {ours}; an edited constant is not applied",
                    self.sheet.cell_name(at),
                    hit.text
                ));
            }
        }
    }

    /// The phase table (manual Figure 6): 13 rows under its header. Returns which stages fly.
    fn read_phases(&self, c: &mut Collected) -> [bool; 3] {
        let t = &self.sheet.layout.phases;
        let mut flown = [false; 3];
        let by_headers = self.sheet.find_tables(t).into_iter().next();
        let hit = match by_headers {
            Some(h) if t.input_columns().all(|col| h.columns.contains_key(&col.id)) => Some(h),
            other => self.phase_table_by_content(t).or(other),
        };
        let Some(hit) = hit else {
            let mut p = self.absent("phases", None, &table_searched(t), table_missing(t), None);
            if let Some((_, anchor)) = t.anchor_column() {
                p.candidates = self.header_candidates(anchor, None, None);
            }
            c.problems.push(p);
            return flown;
        };
        self.check_phase_numbers(t, &hit, c);
        let rows = self.read_table_rows(t, &hit, "phases", "the phase table", c);
        self.record_table(t, &hit, "phases", rows.len(), c);
        if rows.len() != PHASE_COUNT {
            return flown;
        }
        for (id, row) in PhaseId::all().zip(&rows) {
            let enabled = row.get("enabled").and_then(Json::as_bool).unwrap_or(false);
            if let (true, Some(n)) = (enabled, id.stage()) {
                flown[n - 1] = true;
            }
        }
        c.json.insert(
            "phases".into(),
            Json::Array(rows.into_iter().map(Json::Object).collect()),
        );
        flown
    }

    /// A phase row whose name starts with a number must be that phase ("3 - First Stage ..."):
    /// a deleted or moved row would otherwise shift every phase after it.
    fn check_phase_numbers(&self, t: &Table, hit: &TableHit, c: &mut Collected) {
        let label_col = t
            .columns
            .iter()
            .find(|col| col.class == Class::Label)
            .and_then(|col| hit.columns.get(&col.id));
        let Some(&k) = label_col else {
            return;
        };
        let names = self.phase_names();
        for (i, id) in (0u32..).zip(PhaseId::all()) {
            let at = CellRef::new(hit.anchor.row, k).down(1 + i);
            let Some(text) = self.sheet.grid.text(at) else {
                continue;
            };
            let (number, named) = self.phase_named(text, &names);
            let shown = match number {
                Some(n) if n != id.0 => format!("phase {n}"),
                Some(_) => continue,
                None if !named.is_empty() && !named.contains(&id.0) => {
                    format!("the name of phase {}", named[0])
                }
                None => continue,
            };
            c.problems.push(
                self.problem(
                    &format!("phases[{}]", id.index()),
                    Some(at),
                    text,
                    CellProblem {
                        found: shown,
                        expected: format!("phase {id} in row {} of the phase table", id.0),
                        fix: Some(
                            "a deleted or moved row shifts every phase after it; put the 13 phase \
                         rows back in order"
                                .into(),
                        ),
                    },
                ),
            );
        }
    }

    /// A phase row's text: the phase number it starts with ("3 - First Stage ..."; an ordinal
    /// such as "1st Stage ..." is part of the name), and the phases whose name it carries, by
    /// its words (phases 1 and 5 share a name).
    fn phase_named(&self, text: &str, names: &[Vec<String>]) -> (Option<u8>, Vec<u8>) {
        let t = text.trim_start();
        let digits: String = t.chars().take_while(char::is_ascii_digit).collect();
        let rest = &t[digits.len()..];
        let ordinal = rest.starts_with(|c: char| c.is_alphabetic());
        let (number, name) = if digits.is_empty() || ordinal {
            (None, t)
        } else {
            (digits.parse::<u8>().ok(), rest)
        };
        let mine = self.canonical_words(name);
        let named = PhaseId::all()
            .zip(names)
            .filter(|(_, words)| !mine.is_empty() && **words == mine)
            .map(|(id, _)| id.0)
            .collect();
        (number, named)
    }

    /// A text's words, each as its synonym group names it.
    fn canonical_words(&self, text: &str) -> Vec<String> {
        let n = &self.sheet.layout.normalise;
        n.words(text)
            .iter()
            .map(|w| n.canonical(w).to_string())
            .collect()
    }

    /// The 13 phase names' words, phase 1 first.
    fn phase_names(&self) -> Vec<Vec<String>> {
        PhaseId::all()
            .map(|id| self.canonical_words(id.name()))
            .collect()
    }

    /// The phase table found by what it holds, for a sheet whose headers say something else
    /// ("Phase Logic", "T/F") or nothing: 13 rows of text in one column carrying the phase
    /// names in order (however numbered; at least 10 recognised, none naming another phase),
    /// the first column right of them holding 13 booleans (on/off) and the next holding numbers
    /// (durations).
    fn phase_table_by_content(&self, t: &Table) -> Option<TableHit> {
        let grid = self.sheet.grid;
        let names = self.phase_names();
        // A row carries its phase (by number or name), another phase, or nothing recognisable
        // (a name worded otherwise, or misspelled).
        let carries = |at: CellRef, id: PhaseId| -> Option<bool> {
            let text = grid.text(at)?;
            let (number, named) = self.phase_named(text, &names);
            match number {
                Some(n) => Some(n == id.0),
                None if named.is_empty() => None,
                None => Some(named.contains(&id.0)),
            }
        };
        let count = PHASE_COUNT as u32;
        let first = grid.cells.keys().copied().find(|at| {
            if carries(*at, PhaseId(1)) != Some(true)
                || !(0..count).all(|k| grid.text(at.down(k)).is_some())
            {
                return false;
            }
            let marks: Vec<Option<bool>> = (0u32..)
                .zip(PhaseId::all())
                .map(|(k, id)| carries(at.down(k), id))
                .collect();
            let right = marks.iter().filter(|m| **m == Some(true)).count();
            right >= 10 && !marks.contains(&Some(false))
        })?;
        let rows: Vec<u32> = (first.row..first.row.saturating_add(count)).collect();
        let columns = first.col.saturating_add(1)..=first.col.saturating_add(8);
        let enabled = columns.clone().find(|&col| {
            rows.iter().all(|&r| {
                matches!(
                    super::super::cell::boolean(&classify(grid.get(CellRef::new(r, col)))),
                    Ok(Some(_))
                )
            })
        })?;
        let duration = columns.filter(|&col| col > enabled).find(|&col| {
            let cells: Vec<Cell> = rows
                .iter()
                .map(|&r| classify(grid.get(CellRef::new(r, col))))
                .collect();
            cells
                .iter()
                .all(|c| matches!(c, Cell::Number(_) | Cell::Blank))
                && cells.iter().any(|c| matches!(c, Cell::Number(_)))
        })?;
        let anchor = CellRef::new(first.row.checked_sub(1)?, enabled);
        let mut found = HashMap::new();
        for (id, col) in [
            ("name", first.col),
            ("enabled", enabled),
            ("duration", duration),
        ] {
            if t.column(id).is_some() {
                found.insert(id.to_string(), col);
            }
        }
        Some(TableHit {
            anchor,
            columns: found,
            absent: Vec::new(),
        })
    }

    /// The wind input table (manual Figure 3b); absent means no profile. Found by its header
    /// row, or by what it holds (see `blocks`): the block of numbers under "Wind Table of Input"
    /// or under a header of one of its columns.
    fn read_wind(&self, c: &mut Collected) {
        let t = &self.sheet.layout.wind;
        let by_header = self.sheet.find_tables(t).into_iter().next();
        let complete = |h: &TableHit| t.input_columns().all(|col| h.columns.contains_key(&col.id));
        let what = "the wind table";
        let hit = match by_header {
            Some(h) if complete(&h) => Some(h),
            other => {
                let mut cells: Vec<CellRef> =
                    other.as_ref().map(|h| h.anchor).into_iter().collect();
                cells.extend(self.headings("windtableofinput", None));
                cells.extend(
                    self.header_cells(t, None)
                        .into_iter()
                        .filter(|at| !self.heads_resolved_wind(t, *at)),
                );
                let seeds = Self::seeds_below(cells);
                match self.table_by_content(t, &seeds, ("wind.profile", what)) {
                    Ok(Some((h, _))) => Some(h),
                    Ok(None) => other,
                    Err(p) => return c.problems.push(*p),
                }
            }
        };
        let Some(hit) = hit else {
            return;
        };
        let rows = self.read_table_rows(t, &hit, "wind.profile", "the wind table", c);
        self.record_table(t, &hit, "wind.profile", rows.len(), c);
        let profile = Json::Array(rows.into_iter().map(Json::Object).collect());
        set_path(&mut c.json, "wind.profile", profile);
    }

    /// A header cell of the resolved wind table (its altitude header reads as the input
    /// table's): the next cell right heads one of the table's computed columns.
    fn heads_resolved_wind(&self, t: &Table, at: CellRef) -> bool {
        let Some(right) = at.col.checked_add(1) else {
            return false;
        };
        let Some(text) = self.sheet.grid.text(CellRef::new(at.row, right)) else {
            return false;
        };
        let text = crate::label::squash(text);
        t.columns
            .iter()
            .filter(|c| c.class == Class::Computed && !c.header.is_empty())
            .any(|c| crate::label::squash(&c.header) == text)
    }

    /// The acknowledged warnings table (absent: none). Each code must be a warning code: a
    /// misspelt one would acknowledge nothing, silently.
    fn read_acknowledgements(&self, c: &mut Collected) {
        let t = &self.sheet.layout.acknowledgements;
        let Some(hit) = self.sheet.find_tables(t).into_iter().next() else {
            return;
        };
        let key = "acknowledged_warnings";
        let what = "the acknowledged warnings table";
        let mut rows = self.read_table_rows(t, &hit, key, what, c);
        for (i, row) in rows.iter_mut().enumerate() {
            let Some(text) = row.get("code").and_then(Json::as_str).map(str::to_string) else {
                continue;
            };
            match WarningCode::parse(&text) {
                Some(code) => {
                    row.insert("code".into(), Json::from(code.as_str()));
                }
                None => {
                    let field = format!("{key}[{i}].code");
                    let at = c
                        .origins
                        .get(&field)
                        .and_then(|o| o.split(['!', ' ']).nth(1))
                        .and_then(CellRef::parse);
                    c.problems.push(self.problem(
                        &field,
                        at,
                        &format!("Warning Code of {what}, row {}", i + 1),
                        CellProblem {
                            found: format!("{text:?}, which is not a warning code"),
                            expected: format!("one of {}", WarningCode::list()),
                            fix: Some(
                                "copy the code from the warning's `code` in `skyaero run --json`"
                                    .into(),
                            ),
                        },
                    ));
                }
            }
        }
        self.record_table(t, &hit, key, rows.len(), c);
        if !rows.is_empty() {
            let acks = Json::Array(rows.into_iter().map(Json::Object).collect());
            set_path(&mut c.json, key, acks);
        }
    }

    /// A table read: its origin (the header cell) and a found entry with its row count.
    pub(super) fn record_table(
        &self,
        t: &Table,
        hit: &TableHit,
        key: &str,
        rows: usize,
        c: &mut Collected,
    ) {
        let label = self.sheet.grid.text(hit.anchor).unwrap_or(&t.anchor);
        let cell = self.sheet.cell_name(hit.anchor);
        c.claimed.extend(Claimed::of(hit, rows));
        c.origins
            .insert(key.to_string(), format!("{cell} ({label})"));
        c.found.push(FoundInput {
            key: key.to_string(),
            label: label.to_string(),
            cell,
            value: format!("{rows} rows"),
        });
    }

    /// The data rows under a table's header: until the first empty row, or the fixed count.
    pub(super) fn read_table_rows(
        &self,
        t: &Table,
        hit: &TableHit,
        key: &str,
        what: &str,
        c: &mut Collected,
    ) -> Vec<Map<String, Json>> {
        let mut inputs = Vec::new();
        let mut defaults = Map::new();
        for col in t.input_columns() {
            match hit.columns.get(&col.id) {
                Some(&k) => inputs.push((col, k)),
                None if hit.absent.contains(&col.id) => {
                    if let (Some(f), Some(v)) = (&col.field, col.default) {
                        defaults.insert(f.clone(), Json::from(v));
                    }
                }
                None => {
                    let mut p = self.absent(
                        key,
                        Some(hit.anchor),
                        &format!("header row of {what}"),
                        format!("a column headed {:?} in this header row", col.header),
                        None,
                    );
                    p.candidates = self.header_candidates(col, Some(hit.anchor.row), None);
                    if p.candidates.is_empty() {
                        p.candidates = self.unassigned_headers(t, hit);
                    }
                    c.problems.push(p);
                }
            }
        }
        if inputs.len() + hit.absent.len() != t.input_columns().count() {
            return Vec::new();
        }
        let label_col = t
            .columns
            .iter()
            .find(|col| col.class == Class::Label && !col.is_spacer())
            .and_then(|col| hit.columns.get(&col.id).copied());
        let blank = |row: u32| {
            let mut cols = inputs.iter().map(|(_, k)| *k).chain(label_col);
            cols.all(|k| self.sheet.grid.is_blank(CellRef::new(row, k)))
        };
        // A blank row (or two) between the header row and the data is a spacer, not the end:
        // the table starts at its first row with a value.
        let mut start = hit.anchor.row.saturating_add(1);
        if t.rows.is_none() {
            if let Some(k) = (0..=2).find(|k| !blank(start.saturating_add(*k))) {
                start = start.saturating_add(k);
            }
        }
        let mut rows = Vec::new();
        for row in start..=self.sheet.grid.last_row {
            if t.rows.is_some_and(|n| rows.len() >= n) {
                break;
            }
            if blank(row) {
                if t.rows.is_none() && !rows.is_empty() {
                    self.check_gap(&inputs, row, (key, what), hit, c);
                }
                break;
            }
            let index = rows.len();
            let mut read = self.read_table_row(&inputs, row, index, (key, what), c);
            for (f, v) in &defaults {
                read.entry(f.clone()).or_insert_with(|| v.clone());
            }
            rows.push(read);
        }
        if let Some(n) = t.rows.filter(|n| rows.len() < *n) {
            c.problems.push(self.problem(
                key,
                Some(hit.anchor),
                &format!("header row of {what}"),
                CellProblem {
                    found: format!("{} rows under it", rows.len()),
                    expected: format!("{n}, one per row of the table"),
                    fix: None,
                },
            ));
        }
        rows
    }

    /// The texts on a table's header row, within its width of the anchor, that no column took:
    /// where a header worded otherwise probably is.
    fn unassigned_headers(&self, t: &Table, hit: &TableHit) -> Vec<LabelCandidate> {
        let width = t.columns.len() as u16;
        let taken: Vec<u16> = hit.columns.values().copied().collect();
        let from = hit.anchor.col.saturating_sub(width);
        (from..=hit.anchor.col.saturating_add(width))
            .filter(|c| !taken.contains(c))
            .map(|c| CellRef::new(hit.anchor.row, c))
            .filter_map(|at| {
                let text = self.sheet.grid.text(at)?;
                (!self.sheet.is_known_text(text)).then(|| LabelCandidate {
                    cell: self.sheet.cell_name(at),
                    text: text.to_string(),
                })
            })
            .take(3)
            .collect()
    }

    /// Numbers in the table's columns after the blank row that ends it: the table goes on past
    /// a gap (a row inserted across the sheet), so where it ends is ambiguous. Rows that start
    /// with text are another block and end the search.
    fn check_gap(
        &self,
        inputs: &[(&Column, u16)],
        blank: u32,
        (key, what): (&str, &str),
        hit: &TableHit,
        c: &mut Collected,
    ) {
        let grid = self.sheet.grid;
        let mut after = Vec::new();
        for row in blank.saturating_add(1)..=grid.last_row.min(blank.saturating_add(200)) {
            let cells: Vec<Cell> = inputs
                .iter()
                .map(|(_, k)| classify(grid.get(CellRef::new(row, *k))))
                .collect();
            if cells.iter().any(|c| matches!(c, Cell::Text(_))) {
                break;
            }
            if cells.iter().any(|c| matches!(c, Cell::Number(_))) {
                after.push(row);
            }
        }
        let (Some(first), Some(last)) = (after.first(), after.last()) else {
            return;
        };
        let rows = if first == last {
            format!("row {}", first + 1)
        } else {
            format!("rows {}-{}", first + 1, last + 1)
        };
        c.problems.push(self.problem(
            key,
            Some(CellRef::new(blank, hit.anchor.col)),
            what,
            CellProblem {
                found: format!("a blank row {} with data after it in {rows}", blank + 1),
                expected: "one block of rows, with no blank row inside".into(),
                fix: Some(format!(
                    "delete the blank row {} to join the rows after it to the table, or clear \
                     {rows} if they are not part of it",
                    blank + 1
                )),
            },
        ));
    }

    /// One data row; problems name the cell, the column and the row.
    fn read_table_row(
        &self,
        inputs: &[(&Column, u16)],
        row: u32,
        index: usize,
        (key, what): (&str, &str),
        c: &mut Collected,
    ) -> Map<String, Json> {
        let mut out = Map::new();
        let row_key = format!("{key}[{index}]");
        let first = inputs.iter().map(|(_, k)| *k).min().unwrap_or(0);
        let last = inputs.iter().map(|(_, k)| *k).max().unwrap_or(0);
        let span = if first == last {
            self.sheet.cell_name(CellRef::new(row, first))
        } else {
            format!(
                "{}:{}",
                self.sheet.cell_name(CellRef::new(row, first)),
                CellRef::new(row, last)
            )
        };
        c.origins.insert(
            row_key.clone(),
            format!("{span} ({what}, row {})", index + 1),
        );
        for (col, k) in inputs {
            let at = CellRef::new(row, *k);
            let cell = classify(self.sheet.grid.get(at));
            let label = format!("{} of {what}, row {}", col.header, index + 1);
            let field_key = format!("{row_key}.{}", col.field.as_deref().unwrap_or(""));
            match table_value(col, &cell) {
                Ok(v) => {
                    c.origins
                        .insert(field_key, format!("{} ({label})", self.sheet.cell_name(at)));
                    if let Some(f) = &col.field {
                        out.insert(f.clone(), v);
                    }
                }
                Err(m) => c
                    .problems
                    .push(self.problem(&field_key, Some(at), &label, m)),
            }
        }
        out
    }
}

/// Where a label found by its words is.
pub(super) enum Placed<'g> {
    /// One cell, unambiguously.
    One(Hit<'g>),
    /// Several cells, equally.
    Tie(Vec<Hit<'g>>),
    /// None.
    Nowhere,
}

/// The stage (1-based) of a stage key, `stages[1].thrust` → 2.
fn stage_of_key(key: &str) -> Option<usize> {
    let rest = key.strip_prefix("stages[")?;
    let i: usize = rest.split(']').next()?.parse().ok()?;
    Some(i + 1)
}

/// "label \"W_p\" (or \"Propellant Weight\")": what was searched for.
fn searched(r: &Row) -> String {
    let mut s = format!("label {:?}", r.label);
    if !r.alternatives.is_empty() {
        let alts: Vec<String> = r.alternatives.iter().map(|a| format!("{a:?}")).collect();
        s.push_str(&format!(" (or {})", alts.join(", ")));
    }
    s
}

/// The header row searched for.
pub(super) fn table_searched(t: &Table) -> String {
    let headers: Vec<&str> = t
        .columns
        .iter()
        .filter(|c| !c.is_spacer())
        .map(|c| c.header.as_str())
        .collect();
    format!("table with the header row \"{}\"", headers.join(" | "))
}

/// What a missing table expects: its anchor header.
pub(super) fn table_missing(t: &Table) -> String {
    let anchor = t.anchor_column().map_or("", |(_, c)| c.header.as_str());
    format!("a cell reading {anchor:?} (or an alternative) over the table")
}
