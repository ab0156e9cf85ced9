//! The stage blocks (manual Figures 9–10): each label and table given to the stage of the
//! nearest "Stage N" heading, stage 1 always read, the others when filled in.

use super::assemble::{table_missing, table_searched, Collected, Placed, SheetReader};
use super::blocks::{Block, Seed};
use super::search::{Hit, TableHit};
use crate::label::squash;
use crate::layout::{CellRef, Class, Row, Table};
use serde_json::Value as Json;
use std::collections::HashMap;

/// The stage blocks' labels and tables, each given to its stage.
#[derive(Default)]
struct StageHits<'g> {
    /// (stage 1..=3, row key) → label hits.
    rows: HashMap<(usize, String), Vec<Hit<'g>>>,
    /// (stage, table key) → header rows.
    tables: HashMap<(usize, String), Vec<CellRef>>,
    /// (stage, row key) → labels that match the row equally by their words.
    ties: HashMap<(usize, String), Vec<Hit<'g>>>,
}

impl<'a> SheetReader<'a> {
    /// Stage blocks 1–3 (manual Figures 9–10): stage 1 always, the others when filled in. A
    /// block that is incomplete but flies no phase is ignored with a warning, as are the blocks
    /// after an empty one.
    pub(super) fn read_stages(&self, flown: [bool; 3], c: &mut Collected) {
        let hits = self.stage_hits();
        let mut stages = Vec::new();
        for n in 1..=3 {
            if n > 1 && !self.stage_present(&hits, n) {
                if n < 3 && (n + 1..=3).any(|m| self.stage_present(&hits, m)) {
                    c.warnings.push(format!(
                        "{}: stage {} is filled in but stage {n} is empty; stages from {n} on \
                         are ignored",
                        self.sheet.grid.name,
                        n + 1
                    ));
                }
                break;
            }
            let mut sc = Collected::default();
            self.read_stage(&hits, n, &mut sc);
            if !sc.problems.is_empty() && !flown[n - 1] && n > 1 {
                c.warnings.push(format!(
                    "{}: stage {n} is incomplete and no phase of it is enabled, so it is \
                     ignored ({}, first: {})",
                    self.sheet.grid.name,
                    match sc.problems.len() {
                        1 => "1 problem".to_string(),
                        n => format!("{n} problems"),
                    },
                    sc.problems[0]
                ));
                // Its tables are still no wind table.
                c.claimed.append(&mut sc.claimed);
                break;
            }
            stages.push(Json::Object(std::mem::take(&mut sc.json)));
            c.absorb(sc);
        }
        c.json.insert("stages".into(), Json::Array(stages));
    }

    /// Labels and tables of the stage blocks, each given to its stage.
    fn stage_hits(&self) -> StageHits<'a> {
        let s = &self.sheet.layout.stages;
        let mut out = StageHits::default();
        for r in &s.rows {
            for (n, hit) in self
                .sheet
                .assign(self.sheet.find_label(r.labels()), |h| h.at)
            {
                out.rows.entry((n, r.key.clone())).or_default().push(hit);
            }
            if r.is_required_input() {
                self.stage_word_hits(r, &mut out);
            }
        }
        for t in &s.tables {
            let anchors: Vec<CellRef> = self
                .sheet
                .find_tables(t)
                .into_iter()
                .map(|h| h.anchor)
                .collect();
            for (n, at) in self.sheet.assign(anchors, |a| *a) {
                out.tables.entry((n, t.key.clone())).or_default().push(at);
            }
        }
        out
    }

    /// A required stage input no cell of a stage spells as the layout does, found by its words
    /// among the cells of that stage's block.
    fn stage_word_hits(&self, r: &Row, out: &mut StageHits<'a>) {
        let missing: Vec<usize> = (1..=3)
            .filter(|n| !out.rows.contains_key(&(*n, r.key.clone())))
            .collect();
        if missing.is_empty() {
            return;
        }
        let all = self.sheet.word_hits(r);
        for n in missing {
            let mine = all
                .iter()
                .filter(|(h, _)| self.sheet.in_stage(h.at, n))
                .copied()
                .collect();
            match self.place_by_words(r, mine) {
                Placed::One(h) => {
                    out.rows.insert((n, r.key.clone()), vec![h]);
                }
                Placed::Tie(hs) => {
                    out.ties.insert((n, r.key.clone()), hs);
                }
                Placed::Nowhere => {}
            }
        }
    }

    /// The motor name as the manual's sheet carries it: the first text under the block's
    /// "Motor data here" heading, above the thrust table's header row.
    fn motor_name_under_heading(&self, n: usize) -> Option<(Hit<'a>, CellRef)> {
        let grid = self.sheet.grid;
        let heading = grid.cells.keys().find(|at| {
            grid.text(**at)
                .is_some_and(|t| squash(t).starts_with("motordatahere"))
                && self.sheet.in_stage(**at, n)
        })?;
        let text = grid.text(*heading)?;
        for k in 1..=4 {
            let at = heading.down(k);
            if grid.is_blank(at) {
                continue;
            }
            let name = grid.text(at)?;
            let numeric = name.trim().parse::<f64>().is_ok();
            return (!numeric && !self.sheet.is_known_text(name))
                .then_some((Hit { at: *heading, text }, at));
        }
        None
    }

    /// A stage block is filled in when an input of it holds a value or a table of it has rows.
    fn stage_present(&self, hits: &StageHits, n: usize) -> bool {
        let s = &self.sheet.layout.stages;
        let scalar = s.rows.iter().filter(|r| r.class == Class::Input).any(|r| {
            hits.rows.get(&(n, r.key.clone())).is_some_and(|hs| {
                hs.iter().any(|h| {
                    !self
                        .sheet
                        .grid
                        .is_blank(self.sheet.value_cell(h.at, &r.units))
                })
            })
        });
        let table = s.tables.iter().any(|t| {
            hits.tables
                .get(&(n, t.key.clone()))
                .is_some_and(|anchors| anchors.iter().any(|a| !self.sheet.grid.is_blank(a.down(1))))
        });
        scalar || table
    }

    /// One stage block into `sc.json` (a stage object).
    fn read_stage(&self, hits: &StageHits, n: usize, sc: &mut Collected) {
        let s = &self.sheet.layout.stages;
        let i = n - 1;
        for r in s.rows.iter().filter(|r| r.class == Class::Input) {
            let found = hits
                .rows
                .get(&(n, r.key.clone()))
                .map_or(&[][..], Vec::as_slice);
            let before = sc.problems.len();
            let key = format!("stages[{i}].{}", r.key);
            if let Some(place) = self.map.get(&key) {
                self.read_mapped(r, place, key, sc);
            } else if let (true, Some(tied)) =
                (found.is_empty(), hits.ties.get(&(n, r.key.clone())))
            {
                let label = format!("label {:?}", r.label);
                sc.problems.push(self.tie(&key, &label, r, tied));
            } else if let (true, "motor_name", Some((hit, at))) = (
                found.is_empty(),
                r.key.as_str(),
                self.motor_name_under_heading(n),
            ) {
                let name = self.sheet.grid.text(at).unwrap_or_default().to_string();
                self.record(r, &key, &hit, at, Some(Json::String(name)), sc);
            } else {
                self.read_row_at(r, found, key, sc);
            }
            for p in &mut sc.problems[before..] {
                p.label = format!("stage {n} {}", p.label);
            }
        }
        // The thrust table's block, for the drag table right of it.
        let mut thrust_block = None;
        for t in &s.tables {
            let key = format!("stages[{i}].{}", t.key);
            let what = format!("the stage {n} {} table", t.key);
            let anchors = hits.tables.get(&(n, t.key.clone()));
            let by_header = anchors.and_then(|a| a.first()).map(|&anchor| TableHit {
                anchor,
                columns: self.sheet.table_columns(t, anchor),
                absent: Vec::new(),
            });
            let complete = |h: &TableHit| t.input_columns().all(|c| h.columns.contains_key(&c.id));
            let hit = match by_header {
                Some(h) if complete(&h) => Some(h),
                other => {
                    let seeds = self.stage_seeds(t, n, other.as_ref(), thrust_block);
                    match self.table_by_content(t, &seeds, (&key, &what)) {
                        Ok(Some((h, b))) => {
                            if t.key == "thrust" {
                                thrust_block = Some(b);
                            }
                            Some(h)
                        }
                        Ok(None) => other,
                        Err(p) => {
                            sc.problems.push(*p);
                            continue;
                        }
                    }
                }
            };
            let Some(hit) = hit else {
                let label = format!("stage {n} {}", table_searched(t));
                let mut p = self.absent(&key, None, &label, table_missing(t), None);
                if let Some((_, col)) = t.anchor_column() {
                    p.candidates = self.header_candidates(col, None, Some(n));
                }
                sc.problems.push(p);
                continue;
            };
            if t.key == "thrust" && thrust_block.is_none() {
                thrust_block = self.block_under_header(&hit);
            }
            let rows = self.read_table_rows(t, &hit, &key, &what, sc);
            self.record_table(t, &hit, &key, rows.len(), sc);
            sc.json.insert(
                t.key.clone(),
                Json::Array(rows.into_iter().map(Json::Object).collect()),
            );
        }
    }

    /// Where a stage table's block may be, best first: under its header row (found, but
    /// without every column), under a header of any of its columns, under its heading ("Motor
    /// data here", "Drag data here"), and for the drag table right of the thrust table.
    fn stage_seeds(
        &self,
        t: &Table,
        n: usize,
        header: Option<&TableHit>,
        thrust: Option<Block>,
    ) -> Vec<Seed> {
        let mut cells: Vec<CellRef> = header.map(|h| h.anchor).into_iter().collect();
        cells.extend(self.header_cells(t, Some(n)));
        let heading = if t.key == "thrust" {
            "motordatahere"
        } else {
            "dragdatahere"
        };
        cells.extend(self.headings(heading, Some(n)));
        let mut seeds = Self::seeds_below(cells);
        if let (true, Some(b)) = (t.key != "thrust", thrust) {
            seeds.push(Self::seed_right_of(b));
        }
        seeds
    }

    /// The block of numbers under a table's header row.
    fn block_under_header(&self, hit: &TableHit) -> Option<Block> {
        let first = hit.columns.values().copied().min()?;
        self.block(&Seed::OnRow(
            hit.anchor.row.saturating_add(1),
            first..=first,
        ))
    }
}
