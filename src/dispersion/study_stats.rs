//! The statistics of a whole study: one [`Accumulator`] per scenario and body (the flight, then
//! each dropped stage), fed the runs in index order, and their order statistics found together
//! in the same passes over the runs file, so a study of many scenarios and boosters reads its
//! runs file as often as one of a single body does.

use super::hazard::HazardOptions;
use super::runs_file::StudyHeader;
use super::scenario::Scenario;
use super::stats::{order_statistics_many, Accumulator, Statistics, STREAMS};
use super::RunRecord;
use serde::Serialize;

/// The running statistics of every scenario and body of a study.
#[derive(Debug, Clone)]
pub struct StudyAccumulator {
    scenarios: Vec<Scenario>,
    boosters: Vec<u8>,
    /// Scenario-major, then the flight and each booster.
    accs: Vec<Accumulator>,
}

/// One dropped stage's statistics.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct BoosterStatistics {
    /// The stage, 1-based.
    pub stage: u8,
    /// Its impact statistics (`apogee` is its highest point after separation).
    #[serde(flatten)]
    pub statistics: Statistics,
}

/// One scenario's statistics: the flight's and each booster's.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ScenarioStatistics {
    /// The scenario.
    pub scenario: Scenario,
    /// The flight's statistics.
    #[serde(flatten)]
    pub statistics: Statistics,
    /// Each dropped stage's, in stage order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub boosters: Vec<BoosterStatistics>,
}

/// The statistics of every scenario of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct StudyStatistics {
    /// In the study's order.
    pub scenarios: Vec<ScenarioStatistics>,
}

impl StudyStatistics {
    /// The first scenario's flight statistics (the study's own when it has one scenario).
    pub fn first(&self) -> Option<&Statistics> {
        self.scenarios.first().map(|s| &s.statistics)
    }

    /// One scenario's statistics.
    pub fn scenario(&self, s: Scenario) -> Option<&ScenarioStatistics> {
        self.scenarios.iter().find(|x| x.scenario == s)
    }

    /// Runs that failed, over every scenario (the flights only).
    pub fn failed(&self) -> u64 {
        self.scenarios
            .iter()
            .map(|s| s.statistics.runs.failed)
            .sum()
    }

    /// Rows of the runs file: every run of every scenario.
    pub fn rows(&self) -> u64 {
        self.scenarios.iter().map(|s| s.statistics.runs.total).sum()
    }

    /// The statistics of a study's records held elsewhere than in a runs file (in memory, in
    /// a caller's arrays, in shards merged): `records` hands every record to its argument in
    /// the runs file's order, once to accumulate and again for each pass of the order
    /// statistics, the same records each time. The numbers are those of a runs file of the
    /// same records ([`StudyAccumulator::push`] then [`StudyAccumulator::finish`]).
    pub fn of_records<E>(
        scenarios: &[Scenario],
        boosters: &[u8],
        options: &HazardOptions,
        mut records: impl FnMut(&mut dyn FnMut(&RunRecord)) -> Result<(), E>,
    ) -> Result<StudyStatistics, E> {
        let mut acc = StudyAccumulator::of_study(scenarios, boosters, options);
        records(&mut |r: &RunRecord| acc.push(r))?;
        acc.finish(records)
    }
}

impl StudyAccumulator {
    /// Empty statistics of the study `header` describes, with the hazard figures of `options`.
    pub fn new(header: &StudyHeader, options: &HazardOptions) -> StudyAccumulator {
        StudyAccumulator::of_study(&header.scenarios, &header.boosters, options)
    }

    /// Empty statistics of a study flying `scenarios` (none: the nominal deck alone) and
    /// dropping `boosters` (1-based stages), with the hazard figures of `options`.
    pub fn of_study(
        scenarios: &[Scenario],
        boosters: &[u8],
        options: &HazardOptions,
    ) -> StudyAccumulator {
        let scenarios = if scenarios.is_empty() {
            vec![Scenario::Nominal]
        } else {
            scenarios.to_vec()
        };
        let bodies = 1 + boosters.len();
        StudyAccumulator {
            accs: vec![Accumulator::with_hazard(options.clone()); scenarios.len() * bodies],
            scenarios,
            boosters: boosters.to_vec(),
        }
    }

    fn bodies(&self) -> usize {
        1 + self.boosters.len()
    }

    /// The first accumulator of a record's scenario, if the study has it.
    fn base(&self, s: Scenario) -> Option<usize> {
        self.scenarios
            .iter()
            .position(|&x| x == s)
            .map(|i| i * self.bodies())
    }

    /// Add one record; call in the runs file's order.
    pub fn push(&mut self, r: &RunRecord) {
        let Some(base) = self.base(r.scenario) else {
            return;
        };
        self.accs[base].push(r.run, &r.outcome);
        for j in 0..self.boosters.len() {
            let b = r
                .boosters
                .get(j)
                .cloned()
                .unwrap_or_else(|| Err("no booster record".into()));
            self.accs[base + 1 + j].push(r.run, &b);
        }
    }

    /// The statistics, with every order statistic found exactly in the same passes over the
    /// runs: `pass` hands every record of the runs (the file read back) to its argument, and
    /// must hand the same records each time it is called.
    pub fn finish<E>(
        &self,
        mut pass: impl FnMut(&mut dyn FnMut(&RunRecord)) -> Result<(), E>,
    ) -> Result<StudyStatistics, E> {
        let ranks: Vec<Vec<u64>> = self.accs.iter().flat_map(|a| a.ranks()).collect();
        let values = order_statistics_many(
            |f| {
                pass(&mut |r: &RunRecord| {
                    let Some(base) = self.base(r.scenario) else {
                        return;
                    };
                    Accumulator::feed(&r.outcome, base * STREAMS, f);
                    for (j, b) in r.boosters.iter().enumerate().take(self.boosters.len()) {
                        Accumulator::feed(b, (base + 1 + j) * STREAMS, f);
                    }
                })
            },
            &ranks,
        )?;
        let stats =
            |i: usize| self.accs[i].statistics_with(&values[i * STREAMS..(i + 1) * STREAMS]);
        let scenarios = self
            .scenarios
            .iter()
            .enumerate()
            .map(|(k, &scenario)| {
                let base = k * self.bodies();
                ScenarioStatistics {
                    scenario,
                    statistics: stats(base),
                    boosters: self
                        .boosters
                        .iter()
                        .enumerate()
                        .map(|(j, &stage)| BoosterStatistics {
                            stage,
                            statistics: stats(base + 1 + j),
                        })
                        .collect(),
                }
            })
            .collect();
        Ok(StudyStatistics { scenarios })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dispersion::runs_file::{RunsReader, RunsWriter};
    use crate::dispersion::{Study, Uncertainties};

    /// Records kept in memory give the statistics of the same records written to a runs file
    /// and read back, which is how `dispersion` and `dispersion merge` compute them.
    #[test]
    fn records_in_memory_give_the_runs_file_statistics() {
        let model = Uncertainties::parse(
            "[[uncertainty]]\nparameter = \"cd_scale\"\nsigma = 0.05\n\
             [[uncertainty]]\nparameter = \"quadrant_elevation\"\nsigma = 0.5\n",
            "u.toml",
        )
        .unwrap();
        let nominal = crate::deck::example::two_stage_dart();
        let mut study = Study {
            nominal,
            provenance: Default::default(),
            uncertainties: model,
            seed: 5,
            runs: 40,
            exact: false,
            scenarios: vec![Scenario::Nominal, Scenario::Ballistic],
            boosters: Vec::new(),
        };
        study.boosters = Study::boosters_of(&study.fly_nominal().unwrap());
        assert_eq!(study.boosters, [1]);
        let mut records = Vec::new();
        study
            .fly_range(0..40, |r| {
                records.push(r);
                Ok::<(), ()>(())
            })
            .unwrap();
        let options = HazardOptions {
            radii_ft: vec![1000.0],
            ceiling_ft: Some(5000.0),
            ..HazardOptions::default()
        };
        let header = StudyHeader {
            title: "t".into(),
            deck_hash: crate::dispersion::deck_hash(&study.nominal),
            seed: 5,
            runs: 40,
            shard: 0,
            shards: 1,
            exact: false,
            wind: study.nominal.wind.component,
            uncertainties: study.uncertainties.clone(),
            scenarios: study.scenarios.clone(),
            boosters: study.boosters.clone(),
            boundary: false,
        };
        let mut file = RunsWriter::new(Vec::new(), &header).unwrap();
        let mut acc = StudyAccumulator::new(&header, &options);
        for r in &records {
            file.push(r).unwrap();
            acc.push(r);
        }
        let bytes = file.finish().unwrap();
        let from_file = acc
            .finish(|f: &mut dyn FnMut(&RunRecord)| {
                for r in RunsReader::new(&bytes[..], "runs.csv")? {
                    f(&r?);
                }
                Ok::<(), crate::dispersion::RunsFileError>(())
            })
            .unwrap();
        let in_memory = StudyStatistics::of_records(
            &study.scenarios,
            &study.boosters,
            &options,
            |f: &mut dyn FnMut(&RunRecord)| {
                records.iter().for_each(&mut *f);
                Ok::<(), ()>(())
            },
        )
        .unwrap();
        // As JSON, where a NaN (a figure with no data) compares equal to itself.
        let json = |s: &StudyStatistics| serde_json::to_string(s).unwrap();
        assert_eq!(json(&in_memory), json(&from_file));
        assert_eq!(in_memory.scenarios.len(), 2);
        assert_eq!(in_memory.scenarios[1].boosters[0].statistics.runs.total, 40);
        // The dropped booster lands short of the dart.
        let nominal = &in_memory.scenarios[0];
        assert!(
            nominal.boosters[0].statistics.mean_impact.downrange_ft
                < nominal.statistics.mean_impact.downrange_ft
        );
    }
}
