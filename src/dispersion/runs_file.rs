//! The runs file of a study or shard (`OUT.runs.csv`): a `# skyaero-dispersion {...}` line
//! identifying the study, a header, then one row per run in index order — draws, apogee,
//! impact, or the error. It is both the user's table of every run and what `dispersion merge`
//! reads: numbers are written in Rust's shortest round-trip form, so a merge re-reads exactly
//! the values a single run accumulated and reproduces its statistics bit for bit.

use super::scenario::Scenario;
use super::stats::RunOutcome;
use super::uncertainty::Uncertainties;
use super::RunRecord;
use crate::deck::WindComponent;
use serde::{Deserialize, Serialize};
use std::io::{BufRead, BufReader, Read, Write};

/// The first line's marker.
const MARKER: &str = "# skyaero-dispersion ";

/// The fixed columns of a run, before the draws: the runs file's and the `Runs` sheet's.
pub(super) const FIXED: [&str; 13] = [
    "run",
    "status",
    "apogee_ft",
    "apogee_time_s",
    "impact_downrange_ft",
    "impact_crossrange_ft",
    "impact_time_s",
    "impact_speed_fps",
    "impact_weight_lb",
    "impact_energy_ftlbf",
    "impact_speed_mps",
    "impact_energy_j",
    "scenario",
];

/// The columns of a run's outcome (after run and status, before the scenario).
pub(super) const OUTCOME: std::ops::Range<usize> = 2..12;

/// The scenario's column.
const SCENARIO: usize = 12;

/// The columns of each dropped stage, after the draws: `stageN_booster_` and these.
pub(super) const BOOSTER: [&str; 6] = [
    "downrange_ft",
    "crossrange_ft",
    "time_s",
    "speed_fps",
    "weight_lb",
    "apogee_ft",
];

/// The column flagging a run whose impact lies outside the range boundary (`true`/`false`,
/// empty for a failed run), before the error, when the study has a boundary.
pub(super) const OUTSIDE_BOUNDARY: &str = "outside_boundary";

/// The columns after the draws and the boosters' and before the error: the boundary flag
/// when the study has one.
fn flag_columns(header: &StudyHeader) -> usize {
    usize::from(header.boundary)
}

/// A flag's text in the runs file.
pub(super) fn flag_text(flag: Option<bool>) -> &'static str {
    match flag {
        Some(true) => "true",
        Some(false) => "false",
        None => "",
    }
}

/// The values of a run's outcome columns ([`OUTCOME`]), the derived ones computed from the
/// others (so a file read back gives them bit for bit).
pub(super) fn outcome_values(o: &RunOutcome) -> [f64; 10] {
    let energy = o.impact_energy_ftlbf();
    [
        o.apogee_ft,
        o.apogee_time_s,
        o.downrange_ft,
        o.crossrange_ft,
        o.impact_time_s,
        o.impact_speed_fps,
        o.impact_weight_lb,
        energy,
        super::hazard::mps(o.impact_speed_fps),
        super::hazard::joules(energy),
    ]
}

/// The values of a booster's columns ([`BOOSTER`]).
pub(super) fn booster_values(o: &RunOutcome) -> [f64; 6] {
    [
        o.downrange_ft,
        o.crossrange_ft,
        o.impact_time_s,
        o.impact_speed_fps,
        o.impact_weight_lb,
        o.apogee_ft,
    ]
}

/// What identifies a study and which part of it a file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyHeader {
    /// The deck's title.
    pub title: String,
    /// FNV-1a hash of the nominal deck's JSON, hex: shards of one study share it.
    pub deck_hash: String,
    /// Seed.
    pub seed: u64,
    /// Runs of the whole study.
    pub runs: u64,
    /// This file's shard, 0-based.
    pub shard: u64,
    /// Number of shards.
    pub shards: u64,
    /// Flown with `run` itself rather than the fast path.
    #[serde(default)]
    pub exact: bool,
    /// The wind runs each run flew (the deck's selector or `--wind`).
    #[serde(default)]
    pub wind: WindComponent,
    /// The uncertainty model.
    pub uncertainties: Uncertainties,
    /// The scenarios each run flies, in the order of its rows (none named: the nominal deck).
    #[serde(default)]
    pub scenarios: Vec<Scenario>,
    /// The stages each run drops and flies to the ground, 1-based (their columns follow the
    /// draws).
    #[serde(default)]
    pub boosters: Vec<u8>,
    /// The rows carry an `outside_boundary` column: the study was given a range boundary.
    /// Not part of the study's identity ([`StudyHeader::same_study`]): a merge flags its runs
    /// against its own boundary, or none.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub boundary: bool,
}

impl StudyHeader {
    /// The study a runs file's first line names, or `None` when the line is no study line
    /// (shared by the reader and the output policy, which recognises our runs files by it).
    pub fn from_line(line: &str) -> Option<serde_json::Result<StudyHeader>> {
        line.trim_end()
            .strip_prefix(MARKER)
            .map(serde_json::from_str)
    }

    /// True when `other` is another part of the same study.
    pub fn same_study(&self, other: &StudyHeader) -> bool {
        self.deck_hash == other.deck_hash
            && self.seed == other.seed
            && self.runs == other.runs
            && self.shards == other.shards
            && self.exact == other.exact
            && self.wind == other.wind
            && self.uncertainties == other.uncertainties
            && self.scenarios() == other.scenarios()
            && self.boosters == other.boosters
    }

    /// The scenarios each run flies: the nominal deck alone when none is named.
    pub fn scenarios(&self) -> Vec<Scenario> {
        if self.scenarios.is_empty() {
            vec![Scenario::Nominal]
        } else {
            self.scenarios.clone()
        }
    }
}

/// FNV-1a, 64 bit, of some text, as 16 hex digits.
pub fn fnv_hex(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Writes a runs file row by row.
pub struct RunsWriter<W: Write> {
    out: csv::Writer<W>,
    draws: usize,
    boosters: usize,
    flags: usize,
}

impl<W: Write> RunsWriter<W> {
    /// Start a runs file: the study line and the header.
    pub fn new(mut w: W, header: &StudyHeader) -> std::io::Result<RunsWriter<W>> {
        let line = serde_json::to_string(header).map_err(std::io::Error::other)?;
        writeln!(w, "{MARKER}{line}")?;
        let mut out = csv::Writer::from_writer(w);
        out.write_record(columns(header))?;
        Ok(RunsWriter {
            out,
            draws: header.uncertainties.uncertainty.len(),
            boosters: header.boosters.len(),
            flags: flag_columns(header),
        })
    }

    /// One run.
    pub fn push(&mut self, r: &RunRecord) -> std::io::Result<()> {
        let num = |v: f64| format!("{v}");
        let mut fields: Vec<String> = Vec::with_capacity(
            FIXED.len() + self.draws + BOOSTER.len() * self.boosters + self.flags + 1,
        );
        fields.push(r.run.to_string());
        match &r.outcome {
            Ok(o) => {
                fields.push("ok".into());
                fields.extend(outcome_values(o).map(num));
            }
            Err(_) => {
                fields.push("failed".into());
                fields.extend(std::iter::repeat_n(String::new(), OUTCOME.len()));
            }
        }
        fields.push(r.scenario.name().into());
        fields.extend(r.deltas.iter().map(|&d| num(d)));
        for j in 0..self.boosters {
            match r.boosters.get(j) {
                Some(Ok(b)) => fields.extend(booster_values(b).map(num)),
                _ => fields.extend(std::iter::repeat_n(String::new(), BOOSTER.len())),
            }
        }
        if self.flags > 0 {
            fields.push(flag_text(r.outside_boundary).into());
        }
        // The error of a run that failed, or of the first booster of a run that flew.
        let booster_error = r.boosters.iter().find_map(|b| b.as_ref().err());
        fields.push(
            r.outcome
                .as_ref()
                .err()
                .or(booster_error)
                .cloned()
                .unwrap_or_default(),
        );
        self.out.write_record(&fields)?;
        Ok(())
    }

    /// Flush and hand back the writer.
    pub fn finish(self) -> std::io::Result<W> {
        self.out.into_inner().map_err(|e| e.into_error())
    }
}

/// The columns of a study's runs: the fixed ones, one per uncertainty, and the error. The
/// runs file and the workbook's Runs sheet both have them.
pub(super) fn columns(header: &StudyHeader) -> Vec<String> {
    FIXED
        .iter()
        .map(|s| s.to_string())
        .chain(header.uncertainties.uncertainty.iter().map(|u| u.column()))
        .chain(
            header
                .boosters
                .iter()
                .flat_map(|n| BOOSTER.iter().map(move |c| format!("stage{n}_booster_{c}"))),
        )
        .chain(header.boundary.then(|| OUTSIDE_BOUNDARY.to_string()))
        .chain(["error".to_string()])
        .collect()
}

/// Why a runs file cannot be read back, naming the file (and the line of a bad row).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RunsFileError {
    /// The file or its CSV could not be read.
    #[error("{file}: {reason}")]
    Unreadable {
        /// The file, as the messages name it.
        file: String,
        /// The reader's reason.
        reason: String,
    },
    /// The first line is not a study line.
    #[error("{file}: not a skyaero dispersion runs file (no \"{MARKER}\" first line)")]
    NotARunsFile {
        /// The file.
        file: String,
    },
    /// The study line does not parse.
    #[error("{file}: study line: {reason}")]
    StudyLine {
        /// The file.
        file: String,
        /// What the JSON parser said.
        reason: String,
    },
    /// The header has the wrong number of columns for the study's uncertainties.
    #[error("{file}: {found} columns, expected {expected} for its uncertainties")]
    Columns {
        /// The file.
        file: String,
        /// Columns found.
        found: usize,
        /// Columns the study needs.
        expected: usize,
    },
    /// A row whose field cannot be read.
    #[error("{file}{}: bad {field}", line.map_or(String::new(), |l| format!(" line {l}")))]
    BadField {
        /// The file.
        file: String,
        /// The row's line in the file.
        line: Option<u64>,
        /// The column.
        field: &'static str,
    },
}

/// The line of a row in the file (the study line comes before the CSV).
fn line_of(r: &csv::StringRecord) -> Option<u64> {
    r.position().map(|p| p.line() + 1)
}

/// Reads a runs file back.
pub struct RunsReader<R: Read> {
    /// The study line.
    pub header: StudyHeader,
    /// The rows after the study line: their CSV line numbers are the file's less one.
    records: csv::StringRecordsIntoIter<BufReader<R>>,
    draws: usize,
    boosters: usize,
    flags: usize,
    shown: String,
}

impl<R: Read> RunsReader<R> {
    /// Open a runs file; `shown` names it in errors.
    pub fn new(r: R, shown: &str) -> Result<RunsReader<R>, RunsFileError> {
        let file = || shown.to_string();
        let unreadable = |e: &dyn std::fmt::Display| RunsFileError::Unreadable {
            file: file(),
            reason: e.to_string(),
        };
        let mut buf = BufReader::new(r);
        let mut first = String::new();
        buf.read_line(&mut first).map_err(|e| unreadable(&e))?;
        let header = StudyHeader::from_line(&first)
            .ok_or_else(|| RunsFileError::NotARunsFile { file: file() })?
            .map_err(|e| RunsFileError::StudyLine {
                file: file(),
                reason: e.to_string(),
            })?;
        let mut csv = csv::ReaderBuilder::new().from_reader(buf);
        let draws = header.uncertainties.uncertainty.len();
        let boosters = header.boosters.len();
        let flags = flag_columns(&header);
        let expected = FIXED.len() + draws + BOOSTER.len() * boosters + flags + 1;
        let columns = csv.headers().map_err(|e| unreadable(&e))?.len();
        if columns != expected {
            return Err(RunsFileError::Columns {
                file: file(),
                found: columns,
                expected,
            });
        }
        Ok(RunsReader {
            header,
            records: csv.into_records(),
            draws,
            boosters,
            flags,
            shown: shown.to_string(),
        })
    }
}

impl<R: Read> RunsReader<R> {
    /// The apogee of every run in order, `None` for a failed run: what the percentile passes
    /// read, four times over, without parsing the rest of each row.
    pub fn apogees(self) -> impl Iterator<Item = Result<Option<f64>, RunsFileError>> {
        let shown = self.shown;
        self.records.map(move |rec| {
            let r = rec.map_err(|e| RunsFileError::Unreadable {
                file: shown.clone(),
                reason: e.to_string(),
            })?;
            let bad = |field: &'static str| RunsFileError::BadField {
                file: shown.clone(),
                line: line_of(&r),
                field,
            };
            match r.get(1) {
                Some("ok") => r
                    .get(2)
                    .and_then(|s| s.parse().ok())
                    .map(Some)
                    .ok_or_else(|| bad(FIXED[2])),
                Some("failed") => Ok(None),
                _ => Err(bad("status")),
            }
        })
    }
}

impl<R: Read> Iterator for RunsReader<R> {
    type Item = Result<RunRecord, RunsFileError>;

    fn next(&mut self) -> Option<Self::Item> {
        let rec = self.records.next()?;
        Some(
            rec.map_err(|e| RunsFileError::Unreadable {
                file: self.shown.clone(),
                reason: e.to_string(),
            })
            .and_then(|r| {
                let bad = |field: &'static str| RunsFileError::BadField {
                    file: self.shown.clone(),
                    line: line_of(&r),
                    field,
                };
                let num = |i: usize| -> Result<f64, RunsFileError> {
                    r.get(i)
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| bad(FIXED.get(i).copied().unwrap_or("draw")))
                };
                let run: u64 = r
                    .get(0)
                    .and_then(|s| s.parse().ok())
                    .ok_or_else(|| bad("run"))?;
                let deltas = (0..self.draws)
                    .map(|j| num(FIXED.len() + j))
                    .collect::<Result<Vec<f64>, RunsFileError>>()?;
                let scenario = r
                    .get(SCENARIO)
                    .and_then(Scenario::from_name)
                    .ok_or_else(|| bad("scenario"))?;
                let flag_col = FIXED.len() + self.draws + BOOSTER.len() * self.boosters;
                let error_col = flag_col + self.flags;
                let error = || r.get(error_col).unwrap_or("").to_string();
                let outcome = match r.get(1) {
                    Some("ok") => Ok(RunOutcome {
                        apogee_ft: num(2)?,
                        apogee_time_s: num(3)?,
                        downrange_ft: num(4)?,
                        crossrange_ft: num(5)?,
                        impact_time_s: num(6)?,
                        impact_speed_fps: num(7)?,
                        impact_weight_lb: num(8)?,
                    }),
                    Some("failed") => Err(error()),
                    _ => return Err(bad("status")),
                };
                let boosters = (0..self.boosters)
                    .map(|j| {
                        let at = FIXED.len() + self.draws + BOOSTER.len() * j;
                        if r.get(at).is_none_or(str::is_empty) {
                            return Ok(Err(error()));
                        }
                        let v = |k: usize| -> Result<f64, RunsFileError> {
                            r.get(at + k)
                                .and_then(|s| s.parse().ok())
                                .ok_or_else(|| bad("booster"))
                        };
                        Ok(Ok(RunOutcome {
                            downrange_ft: v(0)?,
                            crossrange_ft: v(1)?,
                            impact_time_s: v(2)?,
                            impact_speed_fps: v(3)?,
                            impact_weight_lb: v(4)?,
                            apogee_ft: v(5)?,
                            apogee_time_s: f64::NAN,
                        }))
                    })
                    .collect::<Result<Vec<_>, RunsFileError>>()?;
                let outside_boundary = if self.flags == 0 {
                    None
                } else {
                    match r.get(flag_col) {
                        Some("true") => Some(true),
                        Some("false") => Some(false),
                        Some("") => None,
                        _ => return Err(bad(OUTSIDE_BOUNDARY)),
                    }
                };
                Ok(RunRecord {
                    run,
                    deltas,
                    outcome,
                    scenario,
                    boosters,
                    outside_boundary,
                })
            }),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dispersion::uncertainty::{Parameter, Uncertainty};

    #[test]
    fn records_round_trip_bit_for_bit() {
        let header = StudyHeader {
            title: "t".into(),
            deck_hash: fnv_hex("deck"),
            seed: 3,
            runs: 2,
            shard: 0,
            shards: 1,
            exact: false,
            wind: WindComponent::Both,
            uncertainties: Uncertainties {
                uncertainty: vec![Uncertainty {
                    parameter: Parameter::Azimuth,
                    sigma: 1.0,
                    distribution: Default::default(),
                    stage: None,
                    chute: None,
                }],
            },
            scenarios: vec![Scenario::Nominal, Scenario::Ballistic],
            boosters: vec![1],
            boundary: true,
        };
        let records = vec![
            RunRecord {
                run: 0,
                deltas: vec![0.1 + 0.2],
                outcome: Ok(RunOutcome {
                    apogee_ft: 17_324.561_199_258_154,
                    apogee_time_s: 1.0 / 3.0,
                    downrange_ft: -1e-300,
                    crossrange_ft: 2.5e17,
                    impact_time_s: f64::NAN,
                    impact_speed_fps: 1e-7,
                    impact_weight_lb: 12.5,
                }),
                scenario: Scenario::Nominal,
                boosters: vec![Ok(RunOutcome {
                    apogee_ft: f64::NAN,
                    apogee_time_s: f64::NAN,
                    downrange_ft: 1.0 / 7.0,
                    crossrange_ft: -2.0,
                    impact_time_s: 30.25,
                    impact_speed_fps: 250.0,
                    impact_weight_lb: 3.0,
                })],
                outside_boundary: Some(true),
            },
            RunRecord {
                run: 1,
                deltas: vec![-0.0],
                outcome: Err("no impact, \"quoted\",\nnew line".into()),
                scenario: Scenario::Ballistic,
                boosters: vec![Err("no impact, \"quoted\",\nnew line".into())],
                outside_boundary: None,
            },
        ];
        let mut w = RunsWriter::new(Vec::new(), &header).unwrap();
        for r in &records {
            w.push(r).unwrap();
        }
        let bytes = w.finish().unwrap();
        let reader = RunsReader::new(bytes.as_slice(), "x.csv").unwrap();
        assert_eq!(reader.header, header);
        let back: Vec<RunRecord> = reader.map(Result::unwrap).collect();
        assert_eq!(back.len(), 2);
        let (a, b) = (
            back[0].outcome.as_ref().unwrap(),
            records[0].outcome.as_ref().unwrap(),
        );
        assert_eq!(a.apogee_ft.to_bits(), b.apogee_ft.to_bits());
        assert_eq!(a.apogee_time_s.to_bits(), b.apogee_time_s.to_bits());
        assert_eq!(a.downrange_ft.to_bits(), b.downrange_ft.to_bits());
        assert!(a.impact_time_s.is_nan());
        assert_eq!(back[0].deltas[0].to_bits(), (0.1f64 + 0.2).to_bits());
        assert_eq!(back[1], records[1]);
        assert_eq!(back[0].scenario, Scenario::Nominal);
        assert_eq!(back[0].outside_boundary, Some(true));
        // The flag's column is named in the header, before the error.
        let text = String::from_utf8(bytes.clone()).unwrap();
        assert!(text.contains(",outside_boundary,error\n"), "{text}");
        let (ba, bb) = (
            back[0].boosters[0].as_ref().unwrap(),
            records[0].boosters[0].as_ref().unwrap(),
        );
        assert_eq!(ba.downrange_ft.to_bits(), bb.downrange_ft.to_bits());
        assert_eq!(ba.impact_weight_lb, 3.0);
        assert_eq!(a.impact_weight_lb, 12.5);
        assert_eq!(
            a.impact_energy_ftlbf().to_bits(),
            b.impact_energy_ftlbf().to_bits()
        );
        assert!(RunsReader::new(&b"run,status\n"[..], "y.csv").is_err());
        // The apogee-only pass reads the same apogees, and None for the failed run.
        let apogees: Vec<Option<f64>> = RunsReader::new(bytes.as_slice(), "x.csv")
            .unwrap()
            .apogees()
            .map(Result::unwrap)
            .collect();
        assert_eq!(apogees, vec![Some(b.apogee_ft), None]);
        // A damaged apogee or status is an error naming the file and line.
        let text = String::from_utf8(bytes.clone()).unwrap();
        let first_error = |from: &str, to: &str| {
            let damaged = text.replacen(from, to, 1);
            let error = RunsReader::new(damaged.as_bytes(), "x.csv")
                .unwrap()
                .apogees()
                .next()
                .unwrap()
                .unwrap_err();
            error
        };
        let e = first_error("17324.561199258154", "17x24");
        assert!(e.to_string().contains("x.csv line 3: bad apogee_ft"), "{e}");
        let e = first_error(",ok,", ",maybe,");
        assert!(e.to_string().contains("x.csv line 3: bad status"), "{e}");
    }
}
