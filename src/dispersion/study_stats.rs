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
}

impl StudyAccumulator {
    /// Empty statistics of the study `header` describes, with the hazard figures of `options`.
    pub fn new(header: &StudyHeader, options: &HazardOptions) -> StudyAccumulator {
        let scenarios = header.scenarios();
        let bodies = 1 + header.boosters.len();
        StudyAccumulator {
            accs: vec![Accumulator::with_hazard(options.clone()); scenarios.len() * bodies],
            scenarios,
            boosters: header.boosters.clone(),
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
