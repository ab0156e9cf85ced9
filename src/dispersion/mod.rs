//! Monte Carlo impact dispersion (`skyaero dispersion`): N flights of a deck with its declared
//! uncertainties varied, each a pure function of (deck, seed, run index), flown in parallel in
//! fixed-size chunks and streamed in index order into the statistics and the runs file, so the
//! results do not depend on thread count or sharding and memory does not grow with N.

mod hazard;
mod hazard_sheet;
mod runs_file;
mod sample;
mod scenario;
mod sheet;
mod stats;
mod study_stats;
mod uncertainty;
mod workbook;

pub use crate::sim::flights_per_impact;
pub use hazard::{
    clopper_pearson, joules, kinetic_energy_ftlbf, mps, runs_for_bound, Containment,
    DistancePercentiles, Exceedance, Hazard, HazardOptions, ImpactEnergy, ImpactSpeed,
    DISTANCE_PERCENTILES, IMPACT_PERCENTILES,
};
pub use runs_file::{RunsFileError, RunsReader, RunsWriter, StudyHeader};
use sample::apply_to;
pub use sample::{apply, draw, ApplyError};
pub use scenario::Scenario;
pub use sheet::{read_dispersion_table, DispersionTableError};
pub use stats::{
    order_statistics, order_statistics_many, percentile_ranks, Accumulator, ApogeePercentiles,
    Covariance, Ellipse, Failure, FarthestImpact, ImpactExtent, ImpactPoint, RunCounts, RunOutcome,
    Statistics, PERCENTILES, STREAMS,
};
pub use study_stats::{BoosterStatistics, ScenarioStatistics, StudyAccumulator, StudyStatistics};
pub use uncertainty::{
    ChuteId, Distribution, Parameter, Uncertainties, Uncertainty, UncertaintyError,
};
pub use workbook::{wind_runs, DispersionWorkbook, Outline, SaveError};

use crate::deck::{Deck, Provenance};
use crate::sim::{Fidelity, Prepared, Run, RunError};
use rayon::prelude::*;
use std::ops::Range;

/// The identity of a nominal deck in a runs file: FNV-1a of its JSON.
pub fn deck_hash(deck: &Deck) -> String {
    runs_file::fnv_hex(&deck.to_json())
}

/// A study: the nominal deck, what varies, the seed and the number of runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// The nominal deck (validated).
    pub nominal: Deck,
    /// Where the nominal deck's values came from: a run whose deck is invalid names its cells.
    pub provenance: Provenance,
    /// The uncertainty model (checked against the deck).
    pub uncertainties: Uncertainties,
    /// The seed of every run's generator.
    pub seed: u64,
    /// Total number of runs of the whole study (all shards).
    pub runs: u64,
    /// Fly every run with [`Fidelity::Full`] (bit-identical to a nominal `run` when every δ is
    /// 0) instead of [`Fidelity::Fast`] (no Solution rows, tabulated troposphere, descent steps
    /// sized by the dynamics; within 1e-6 relative on apogee and 1 ft on impact of `run`).
    pub exact: bool,
    /// The failure cases each run flies with the same draws, in order (empty: the nominal
    /// deck alone).
    pub scenarios: Vec<Scenario>,
    /// The dropped stages (1-based) each run also flies to the ground (`Run::boosters`): those
    /// the nominal flight drops ([`Study::boosters_of`]); empty flies none.
    pub boosters: Vec<u8>,
}

/// One run's result: its draws and what it gave.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RunRecord {
    /// Run index, 0-based.
    pub run: u64,
    /// δ of each uncertainty, in the model's order.
    pub deltas: Vec<f64>,
    /// Apogee and impact, or why the run failed.
    pub outcome: Result<RunOutcome, String>,
    /// The scenario flown.
    pub scenario: Scenario,
    /// Each of the study's boosters (in [`Study::boosters`] order): its impact (in the nominal
    /// launcher frame, `apogee_ft` its apogee after separation), or why it has none.
    pub boosters: Vec<Result<RunOutcome, String>>,
    /// Whether the impact lies outside the study's range boundary: decided once per run, as
    /// the run is written, and read back with it (`None`: no boundary, or no impact).
    pub outside_boundary: Option<bool>,
}

impl RunRecord {
    /// A record of run `run` in `scenario`: what a study's flight gives, or the same numbers
    /// kept elsewhere (a caller's arrays) handed back for the statistics. No boundary has
    /// judged it yet.
    pub fn new(
        run: u64,
        scenario: Scenario,
        deltas: Vec<f64>,
        outcome: Result<RunOutcome, String>,
        boosters: Vec<Result<RunOutcome, String>>,
    ) -> RunRecord {
        RunRecord {
            run,
            deltas,
            outcome,
            scenario,
            boosters,
            outside_boundary: None,
        }
    }

    /// The impact point of a run that flew.
    pub fn impact(&self) -> Option<ImpactPoint> {
        self.outcome.as_ref().ok().map(|o| ImpactPoint {
            downrange_ft: o.downrange_ft,
            crossrange_ft: o.crossrange_ft,
        })
    }

    /// The impact point of booster `j` (in [`Study::boosters`] order), when it landed.
    pub fn booster_impact(&self, j: usize) -> Option<ImpactPoint> {
        self.boosters.get(j)?.as_ref().ok().map(|o| ImpactPoint {
            downrange_ft: o.downrange_ft,
            crossrange_ft: o.crossrange_ft,
        })
    }
}

/// A share as a percentage for a label, to 0.01 % at most and without trailing zeros:
/// 0.997 → "99.7", 0.95 → "95".
pub fn percent(share: f64) -> String {
    let s = format!("{:.2}", 100.0 * share);
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The records of one scenario from a study's records (a runs file read back, say), in run
/// order: what a map or a plot draws as the scenario's layer, one pass over the file each.
pub fn records_of<E>(
    records: impl IntoIterator<Item = Result<RunRecord, E>>,
    scenario: Scenario,
) -> impl Iterator<Item = Result<RunRecord, E>> {
    records
        .into_iter()
        .filter(move |r| r.as_ref().map_or(true, |r| r.scenario == scenario))
}

/// The impact of one run in the nominal launcher frame: the combined impact point of the runs
/// its wind selector asks for (Coriolis applied, `Prepared::fly`), which is in the frame of the
/// run's own azimuth, turned by that azimuth's error from the nominal. With no azimuth error the
/// point is the run's own, bit for bit.
pub fn impact_point(nominal: &Deck, run: &Run) -> ImpactPoint {
    in_nominal_frame(nominal, run.impact())
}

/// An impact point in the frame of its own azimuth, turned into the nominal launcher frame.
fn in_nominal_frame(nominal: &Deck, impact: &crate::sim::ImpactPoint) -> ImpactPoint {
    let p = impact.point;
    let error_deg = impact.azimuth_deg - nominal.initial.azimuth_deg;
    let (s, c) = error_deg.to_radians().sin_cos();
    ImpactPoint {
        downrange_ft: p.downrange_ft * c - p.crossrange_ft * s,
        crossrange_ft: p.downrange_ft * s + p.crossrange_ft * c,
    }
}

impl Study {
    /// The nominal deck prepared and flown in full, as `run` flies it: what the study's report
    /// shows beside its statistics (its impact, its warnings). An error here means every run
    /// of the study would start from a deck that cannot fly.
    pub fn fly_nominal(&self) -> Result<Run, RunError> {
        Prepared::with_provenance(self.nominal.clone(), self.provenance.clone())?
            .fly(Fidelity::Full)
    }

    /// Fly run `index` (a pure function of the study and the index) in the study's first
    /// scenario: every run the deck's wind selector asks for, combined into one impact point as
    /// `run` combines them.
    pub fn fly(&self, index: u64) -> RunRecord {
        let scenario = self.scenarios().first().copied().unwrap_or_default();
        self.fly_scenario(index, scenario)
    }

    /// Fly run `index` in `scenario`: the same draws in every scenario.
    pub fn fly_scenario(&self, index: u64, scenario: Scenario) -> RunRecord {
        let deltas = draw(&self.uncertainties, self.seed, index);
        let (outcome, boosters) = self.outcome(&deltas, scenario);
        RunRecord {
            run: index,
            deltas,
            outcome,
            scenario,
            boosters,
            outside_boundary: None,
        }
    }

    /// The scenarios each run flies: the nominal deck alone when none is named.
    pub fn scenarios(&self) -> Vec<Scenario> {
        if self.scenarios.is_empty() {
            vec![Scenario::Nominal]
        } else {
            self.scenarios.clone()
        }
    }

    /// The stages a run drops (1-based): those the study flies to the ground.
    pub fn boosters_of(run: &Run) -> Vec<u8> {
        run.primary().separations.iter().map(|s| s.stage).collect()
    }

    /// The outcome of the run with perturbations `deltas` in `scenario`, and its boosters'.
    /// The run's deck is prepared without the nominal's provenance (a copy of a hundred-odd
    /// strings per run would cost more than the rest of the copy); an invalid deck's error
    /// names the nominal's cells instead. A booster that does not land carries the run's error,
    /// or the first booster's (as the runs file keeps one error per row).
    fn outcome(
        &self,
        deltas: &[f64],
        scenario: Scenario,
    ) -> (Result<RunOutcome, String>, Vec<Result<RunOutcome, String>>) {
        let run = self.run_of(deltas, scenario);
        let run = match run {
            Ok(run) => run,
            Err(e) => return (Err(e.clone()), vec![Err(e); self.boosters.len()]),
        };
        let impact = impact_point(&self.nominal, &run);
        let primary = run.primary();
        let outcome = RunOutcome {
            apogee_ft: primary.apogee.altitude_ft,
            apogee_time_s: primary.apogee.time_s,
            downrange_ft: impact.downrange_ft,
            crossrange_ft: impact.crossrange_ft,
            impact_time_s: run.impact().predicted_time_s,
            impact_speed_fps: primary.impact.velocity_fps,
            impact_weight_lb: landing_weight_lb(primary),
        };
        let mut boosters = Vec::with_capacity(self.boosters.len());
        if !self.boosters.is_empty() {
            let flown = run.boosters().map_err(|e| e.to_string());
            for &n in &self.boosters {
                let b = match &flown {
                    Ok(all) => all
                        .iter()
                        .find(|b| b.stage == n)
                        .map(|b| {
                            let p = in_nominal_frame(&self.nominal, &b.impact);
                            RunOutcome {
                                apogee_ft: b.apogee_ft,
                                apogee_time_s: f64::NAN,
                                downrange_ft: p.downrange_ft,
                                crossrange_ft: p.crossrange_ft,
                                impact_time_s: b.impact.predicted_time_s,
                                impact_speed_fps: b.impact_speed_fps,
                                impact_weight_lb: b.weight_lb,
                            }
                        })
                        .ok_or_else(|| format!("stage {n} booster: the stage did not separate")),
                    Err(e) => Err(format!("stage {n} booster: {e}")),
                };
                boosters.push(b);
            }
            let first = boosters.iter().find_map(|b| b.as_ref().err()).cloned();
            if let Some(first) = first {
                for b in boosters.iter_mut().filter(|b| b.is_err()) {
                    *b = Err(first.clone());
                }
            }
        }
        (Ok(outcome), boosters)
    }

    fn run_of(&self, deltas: &[f64], scenario: Scenario) -> Result<Run, String> {
        let mut deck = apply_to(self.nominal.clone(), &self.uncertainties, deltas)
            .map_err(|e| e.to_string())?;
        scenario.apply(&mut deck);
        let fidelity = if self.exact {
            Fidelity::Full
        } else {
            Fidelity::Fast
        };
        Prepared::new(deck)
            .map_err(|e| RunError::Deck(e.locate(&self.provenance)))
            .and_then(|p| p.fly(fidelity))
            .map_err(|e| e.to_string())
    }

    /// Flights per run: the runs the nominal deck's wind selector asks for (one flight in the
    /// three-dimensional model, which flies the whole wind at once, model §13), for each
    /// scenario and for the vehicle and each booster.
    pub fn flights_per_run(&self) -> u64 {
        let per_impact = match self.nominal.options.model {
            crate::deck::FlightModel::Planar => {
                crate::sim::flights_per_impact(self.nominal.wind.component)
            }
            crate::deck::FlightModel::ThreeD => 1,
        };
        per_impact * self.scenarios().len() as u64 * (1 + self.boosters.len() as u64)
    }

    /// Fly the runs of `range` on the current rayon pool, handing each record to `sink` in index
    /// order. Runs go in chunks, so at most two chunks of records are held at a time: while one
    /// chunk's records go to the sink (on this thread), the next chunk flies (on the others, and
    /// on this one once the sink is done).
    pub fn fly_range<E: Send>(
        &self,
        range: Range<u64>,
        mut sink: impl FnMut(RunRecord) -> Result<(), E> + Send,
    ) -> Result<(), E> {
        let scenarios = self.scenarios();
        let fly = |runs: Range<u64>| -> Vec<RunRecord> {
            runs.into_par_iter()
                .flat_map_iter(|i| scenarios.iter().map(move |&s| self.fly_scenario(i, s)))
                .collect()
        };
        let mut start = range.start;
        let mut flown = Vec::new();
        loop {
            let end = (start + CHUNK).min(range.end);
            let (sunk, next) = rayon::join(
                || flown.drain(..).try_for_each(&mut sink),
                || fly(start..end),
            );
            sunk?;
            if start >= range.end {
                return Ok(());
            }
            flown = next;
            start = end;
        }
    }
}

/// Runs per parallel chunk: enough to keep every core busy, few enough to bound memory.
const CHUNK: u64 = 1024;

/// The weight that lands: the last flown phase's final weight (Figure 12), lb.
fn landing_weight_lb(flight: &crate::sim::Flight) -> f64 {
    flight
        .phases
        .iter()
        .rfind(|p| p.start_s.is_some())
        .and_then(|p| p.final_weight_lb)
        .unwrap_or(f64::NAN)
}

/// The run indices of shard `k` of `m` (0-based k): contiguous blocks, so the shards of a study
/// concatenate in index order.
pub fn shard_range(runs: u64, k: u64, m: u64) -> Range<u64> {
    let at = |j: u64| (u128::from(runs) * u128::from(j) / u128::from(m.max(1))) as u64;
    at(k)..at(k + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_share_prints_as_a_short_percentage() {
        assert_eq!(percent(0.997), "99.7");
        assert_eq!(percent(0.95), "95");
        assert_eq!(percent(0.9973), "99.73");
        assert_eq!(percent(1.0), "100");
    }

    #[test]
    fn shards_tile_the_runs() {
        for (runs, m) in [(10u64, 3u64), (20_000, 7), (5, 8), (0, 2)] {
            let mut next = 0;
            for k in 0..m {
                let r = shard_range(runs, k, m);
                assert_eq!(r.start, next);
                next = r.end;
            }
            assert_eq!(next, runs);
        }
    }
}
