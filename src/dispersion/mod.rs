//! Monte Carlo impact dispersion (`skyaero dispersion`): N flights of a deck with its declared
//! uncertainties varied, each a pure function of (deck, seed, run index), flown in parallel in
//! fixed-size chunks and streamed in index order into the statistics and the runs file, so the
//! results do not depend on thread count or sharding and memory does not grow with N.

mod runs_file;
mod sample;
mod sheet;
mod stats;
mod uncertainty;

pub use runs_file::{RunsReader, RunsWriter, StudyHeader};
pub use sample::{apply, azimuth_error_deg, draw};
pub use sheet::read_dispersion_table;
pub use stats::{
    order_statistics, percentile_ranks, Accumulator, ApogeePercentiles, Covariance, Ellipse,
    Failure, FarthestImpact, ImpactPoint, RunCounts, RunOutcome, Statistics, PERCENTILES,
};
pub use uncertainty::{
    ChuteId, Distribution, Parameter, Uncertainties, Uncertainty, UncertaintyError,
};

use crate::{Deck, Flight};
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
    /// The uncertainty model (checked against the deck).
    pub uncertainties: Uncertainties,
    /// The seed of every run's generator.
    pub seed: u64,
    /// Total number of runs of the whole study (all shards).
    pub runs: u64,
    /// Fly every run with `run` itself (bit-identical to a nominal `run` when every δ is 0)
    /// instead of the fast path (`Prepared::fly_fast`: no Solution rows, tabulated
    /// troposphere, descent steps sized by the dynamics; within 1e-6 relative on apogee and
    /// 1 ft on impact of `run`).
    pub exact: bool,
}

/// One run's result: its draws and what it gave.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// Run index, 0-based.
    pub run: u64,
    /// δ of each uncertainty, in the model's order.
    pub deltas: Vec<f64>,
    /// Apogee and impact, or why the run failed.
    pub outcome: Result<RunOutcome, String>,
}

/// The impact of one flight in the launcher frame: the single-plane run's range measured from
/// the launch point, turned by the run's azimuth error. This is the one place a flight becomes
/// an impact point; when the engine flies both wind components (issue 8) this is where its
/// two-component impact point comes in.
pub fn impact_point(deck: &Deck, flight: &Flight, azimuth_error_deg: f64) -> ImpactPoint {
    let r = flight.impact.range_ft - deck.initial.range_ft;
    let (s, c) = azimuth_error_deg.to_radians().sin_cos();
    ImpactPoint {
        downrange_ft: r * c,
        crossrange_ft: r * s,
    }
}

impl Study {
    /// Fly run `index` (a pure function of the study and the index).
    pub fn fly(&self, index: u64) -> RunRecord {
        let deltas = draw(&self.uncertainties, self.seed, index);
        let outcome = apply(&self.nominal, &self.uncertainties, &deltas).and_then(|deck| {
            let prepared = crate::Prepared::new(deck).map_err(|e| e.to_string())?;
            let flight = if self.exact {
                prepared.fly()
            } else {
                prepared.fly_fast()
            }
            .map_err(|e| e.to_string())?;
            let impact = impact_point(
                &self.nominal,
                &flight,
                azimuth_error_deg(&self.uncertainties, &deltas),
            );
            Ok(RunOutcome {
                apogee_ft: flight.apogee.altitude_ft,
                apogee_time_s: flight.apogee.time_s,
                downrange_ft: impact.downrange_ft,
                crossrange_ft: impact.crossrange_ft,
                impact_time_s: flight.impact.time_s,
            })
        });
        RunRecord {
            run: index,
            deltas,
            outcome,
        }
    }

    /// Fly the runs of `range` on the current rayon pool, handing each record to `sink` in index
    /// order. Runs go in chunks, so at most a chunk of records is held at a time.
    pub fn fly_range<E>(
        &self,
        range: Range<u64>,
        mut sink: impl FnMut(RunRecord) -> Result<(), E>,
    ) -> Result<(), E> {
        let mut start = range.start;
        while start < range.end {
            let end = (start + CHUNK).min(range.end);
            let chunk: Vec<RunRecord> = (start..end).into_par_iter().map(|i| self.fly(i)).collect();
            for r in chunk {
                sink(r)?;
            }
            start = end;
        }
        Ok(())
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
