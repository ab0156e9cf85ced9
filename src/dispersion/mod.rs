//! Monte Carlo impact dispersion (`skyaero dispersion`): N flights of a deck with its declared
//! uncertainties varied, each a pure function of (deck, seed, run index), flown in parallel in
//! fixed-size chunks and streamed in index order into the statistics and the runs file, so the
//! results do not depend on thread count or sharding and memory does not grow with N.

mod runs_file;
mod sample;
mod sheet;
mod stats;
mod uncertainty;
mod workbook;

pub use crate::sim::flights_per_impact;
pub use runs_file::{RunsFileError, RunsReader, RunsWriter, StudyHeader};
use sample::apply_to;
pub use sample::{apply, draw, ApplyError};
pub use sheet::{read_dispersion_table, DispersionTableError};
pub use stats::{
    order_statistics, percentile_ranks, Accumulator, ApogeePercentiles, Covariance, Ellipse,
    Failure, FarthestImpact, ImpactExtent, ImpactPoint, RunCounts, RunOutcome, Statistics,
    PERCENTILES,
};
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
}

/// The impact of one run in the nominal launcher frame: the combined impact point of the runs
/// its wind selector asks for (Coriolis applied, `Prepared::fly`), which is in the frame of the
/// run's own azimuth, turned by that azimuth's error from the nominal. With no azimuth error the
/// point is the run's own, bit for bit.
pub fn impact_point(nominal: &Deck, run: &Run) -> ImpactPoint {
    let impact = run.impact();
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

    /// Fly run `index` (a pure function of the study and the index): every run the deck's wind
    /// selector asks for, combined into one impact point as `run` combines them.
    pub fn fly(&self, index: u64) -> RunRecord {
        let deltas = draw(&self.uncertainties, self.seed, index);
        let outcome = self.outcome(&deltas);
        RunRecord {
            run: index,
            deltas,
            outcome,
        }
    }

    /// The outcome of the run with perturbations `deltas`. The run's deck is prepared without
    /// the nominal's provenance (a copy of a hundred-odd strings per run would cost more than
    /// the rest of the copy); an invalid deck's error names the nominal's cells instead.
    fn outcome(&self, deltas: &[f64]) -> Result<RunOutcome, String> {
        let deck = apply_to(self.nominal.clone(), &self.uncertainties, deltas)
            .map_err(|e| e.to_string())?;
        let fidelity = if self.exact {
            Fidelity::Full
        } else {
            Fidelity::Fast
        };
        let run = Prepared::new(deck)
            .map_err(|e| RunError::Deck(e.locate(&self.provenance)))
            .and_then(|p| p.fly(fidelity))
            .map_err(|e| e.to_string())?;
        let impact = impact_point(&self.nominal, &run);
        let primary = run.primary();
        Ok(RunOutcome {
            apogee_ft: primary.apogee.altitude_ft,
            apogee_time_s: primary.apogee.time_s,
            downrange_ft: impact.downrange_ft,
            crossrange_ft: impact.crossrange_ft,
            impact_time_s: run.impact().predicted_time_s,
            impact_speed_fps: primary.impact.velocity_fps,
        })
    }

    /// Flights per run: the runs the nominal deck's wind selector asks for.
    pub fn flights_per_run(&self) -> u64 {
        crate::sim::flights_per_impact(self.nominal.wind.component)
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
        let fly = |runs: Range<u64>| -> Vec<RunRecord> {
            runs.into_par_iter().map(|i| self.fly(i)).collect()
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
